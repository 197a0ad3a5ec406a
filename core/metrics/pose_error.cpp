#include "core/metrics/pose_error.hpp"

namespace sb::metrics {

PoseError pose_error(const geom::Pose& estimate_delta, const geom::Pose& ground_truth_delta) {
  const geom::Pose E = geom::between(ground_truth_delta, estimate_delta);
  PoseError e;
  e.translation_m = E.translation().norm();
  e.rotation_deg = geom::rad2deg(geom::rotation_angle(E.linear()));
  e.euler_deg = geom::euler_rpy(E.linear()) * geom::rad2deg(1.0);
  return e;
}

PoseError pose_error(const geom::Pose& estimate_from, const geom::Pose& estimate_to,
                     const geom::Pose& ground_truth_from, const geom::Pose& ground_truth_to) {
  return pose_error(geom::between(estimate_from, estimate_to),
                    geom::between(ground_truth_from, ground_truth_to));
}

}  // namespace sb::metrics
