// A relative-motion (odometry) sensor simulated from a ground-truth trajectory.
//
// Each measurement is the motion between two consecutive ground-truth poses, corrupted the way
// wheel or visual odometry drifts: a scale error on the travelled distance, a heading error that
// grows with distance, a vertical error that grows with distance (a tilted gravity estimate), and
// white noise on every increment. Dead reckoning of the increments gives a drifting trajectory
// whose drift is known exactly, which is what metric tests need.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/random/stream.hpp"
#include "core/types/trajectory.hpp"

namespace sb::sim {

struct OdometryDriftSpec {
  // Fractional error of every translation increment (0.01 reads 1% long).
  double scale_error = 0.0;
  // Extra rotation about the body up axis, degrees per metre travelled.
  double yaw_drift_deg_per_m = 0.0;
  // Extra displacement along the world up axis, metres per metre travelled (0.01 = 1 %).
  double vertical_drift_m_per_m = 0.0;
  // Standard deviation of white noise added to each increment, per axis.
  double noise_translation_m = 0.0;
  double noise_rotation_deg = 0.0;
  // Up direction, in the body frame and in the world frame (bodies are assumed near level).
  // KITTI camera frames have y pointing down: use (0, -1, 0) there.
  Eigen::Vector3d up_axis = Eigen::Vector3d::UnitZ();
};

// One increment per consecutive pair of ground-truth poses: increments[i] is the measured motion
// from pose i to pose i + 1 (T_i^-1 * T_{i+1} plus the errors above), expressed in body frame i.
std::vector<geom::Pose> simulate_odometry(const Trajectory& ground_truth,
                                          const OdometryDriftSpec& spec, RandomStream& rng);

}  // namespace sb::sim
