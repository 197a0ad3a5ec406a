// Error between an estimated and a ground-truth relative motion: the building block of the
// relative pose error (RPE) and of per-pair reports.
#pragma once

#include <Eigen/Core>

#include "core/geometry/se3.hpp"

namespace sb::metrics {

// Error of one estimated relative transform against its ground truth.
//
// Convention: the error transform is E = gt^-1 * est (the estimate expressed in the frame of the
// ground truth; identity when they agree). The KITTI devkit uses est^-1 * gt = E^-1 instead; the
// translation norm (|t_est - t_gt|) and the rotation angle are the same under both conventions,
// only euler_deg changes (it describes E, not E^-1).
struct PoseError {
  // |translation of E|, metres: |t_est - t_gt| expressed in the ground-truth frame.
  double translation_m = 0.0;
  // Angle of the rotation of E, degrees, in [0, 180].
  double rotation_deg = 0.0;
  // Roll, pitch, yaw of the rotation of E (R_E = Rz(yaw) Ry(pitch) Rx(roll), geom::euler_rpy),
  // degrees; pitch in [-90, 90], roll and yaw in (-180, 180].
  Eigen::Vector3d euler_deg = Eigen::Vector3d::Zero();
};

// Error of the estimated relative transform `estimate_delta` against `ground_truth_delta`
// (both a^-1 * b for the same pair of instants a, b): E = ground_truth_delta^-1 * estimate_delta.
PoseError pose_error(const geom::Pose& estimate_delta, const geom::Pose& ground_truth_delta);

// Error of the motion from pose `from` to pose `to`: the relative transforms are
// est_from^-1 * est_to and gt_from^-1 * gt_to, then as above. Poses map body to world.
PoseError pose_error(const geom::Pose& estimate_from, const geom::Pose& estimate_to,
                     const geom::Pose& ground_truth_from, const geom::Pose& ground_truth_to);

}  // namespace sb::metrics
