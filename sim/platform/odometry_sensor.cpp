#include "sim/platform/odometry_sensor.hpp"

#include <stdexcept>

namespace sb::sim {

std::vector<geom::Pose> simulate_odometry(const Trajectory& gt, const OdometryDriftSpec& spec,
                                          RandomStream& rng) {
  if (spec.up_axis.norm() < 1e-9) throw std::invalid_argument("odometry up_axis must be non-zero");
  const Eigen::Vector3d up = spec.up_axis.normalized();
  std::vector<geom::Pose> increments;
  if (gt.size() < 2) return increments;
  increments.reserve(gt.size() - 1);
  for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
    const geom::Pose& a = gt.poses[i];
    const geom::Pose& b = gt.poses[i + 1];
    geom::Pose delta = geom::between(a, b);
    const double step_m = delta.translation().norm();

    delta.translation() *= 1.0 + spec.scale_error;
    // World-up displacement expressed in body frame i (the sensor's own gravity estimate).
    delta.translation() += spec.vertical_drift_m_per_m * step_m * (a.linear().transpose() * up);
    const double yaw = geom::deg2rad(spec.yaw_drift_deg_per_m) * step_m;
    delta.linear() = delta.linear() * Eigen::AngleAxisd(yaw, up).toRotationMatrix();

    if (spec.noise_translation_m > 0.0) {
      delta.translation() += Eigen::Vector3d(rng.normal(0.0, spec.noise_translation_m),
                                             rng.normal(0.0, spec.noise_translation_m),
                                             rng.normal(0.0, spec.noise_translation_m));
    }
    if (spec.noise_rotation_deg > 0.0) {
      const double s = geom::deg2rad(spec.noise_rotation_deg);
      const Eigen::Vector3d w(rng.normal(0.0, s), rng.normal(0.0, s), rng.normal(0.0, s));
      delta.linear() = delta.linear() * geom::exp_so3(w);
    }
    increments.push_back(delta);
  }
  return increments;
}

}  // namespace sb::sim
