// Least-squares similarity or rigid transform between two corresponding point sets: Umeyama,
// "Least-Squares Estimation of Transformation Parameters Between Two Point Patterns", IEEE PAMI
// 13(4), 1991. Used to align an estimated trajectory to ground truth before the ATE.
#pragma once

#include <Eigen/Core>

#include "core/geometry/se3.hpp"

namespace sb::metrics {

// p -> scale * R * p + t. `transform` holds R and t; scale is 1 for a rigid (SE(3)) alignment.
struct Alignment {
  geom::Pose transform = geom::Pose::Identity();
  double scale = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    return scale * (transform.linear() * p) + transform.translation();
  }
};

// The R (a rotation, det +1), t and, with `with_scale`, c that minimise
//   e^2(R, t, c) = 1/n sum_i |target_i - (c R source_i + t)|^2
// over corresponding columns of `source` and `target` (3 x n, the same n). Without scale, c = 1
// (the rigid, SE(3) problem; the optimal R does not depend on c, eq. 40).
//
// Needs n >= 1. With fewer than 3 non-collinear points the rotation is not unique (any rotation
// about the line leaves collinear points in place): one minimiser is returned. Throws
// std::invalid_argument when the column counts differ, n is 0, or `with_scale` is set and the
// source points all coincide (the scale is then undefined).
// (Not called `umeyama`: argument-dependent lookup would make calls with Eigen arguments
// ambiguous with Eigen::umeyama.)
Alignment umeyama_alignment(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                            bool with_scale);

}  // namespace sb::metrics
