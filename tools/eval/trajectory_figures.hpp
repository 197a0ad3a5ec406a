// Figures of a trajectory evaluation: the path seen from above, the ATE along the path, and the
// KITTI segment errors by length.
#pragma once

#include <vector>

#include "core/metrics/kitti_drift.hpp"
#include "core/metrics/trajectory_error.hpp"
#include "core/types/trajectory.hpp"
#include "tools/runners/runner.hpp"

namespace sb::tools {

std::vector<Figure> trajectory_figures(const Trajectory& estimate, const Trajectory& ground_truth,
                                       const metrics::AteResult& ate, const metrics::RpeResult& rpe,
                                       const metrics::KittiDrift& drift);

}  // namespace sb::tools
