// Dead reckoning: a trajectory from a start pose and a chain of relative motions, and the
// constant-velocity prediction that odometry front ends use as their initial guess.
#pragma once

#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/trajectory.hpp"

namespace sb::est {

// Pose k+1 = pose k * increments[k]. stamps_s holds one stamp per pose (increments.size() + 1).
// Throws std::invalid_argument when the sizes disagree.
Trajectory integrate(const geom::Pose& start, const std::vector<geom::Pose>& increments,
                     const std::vector<double>& stamps_s);

// The relative motions of a trajectory: T_i^-1 * T_{i+1}.
std::vector<geom::Pose> increments_of(const Trajectory& trajectory);

// Constant-velocity guess for the next increment: the last increment, scaled in time when the
// frame intervals differ (dt_next / dt_last, on the SE(3) tangent).
geom::Pose constant_velocity_guess(const geom::Pose& last_increment, double dt_last_s,
                                   double dt_next_s);

}  // namespace sb::est
