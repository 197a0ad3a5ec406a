#include "sim/platform/wheel_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sb::sim {

namespace {

double sinc(double x) { return std::abs(x) < 1e-9 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

double wrap_pi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double yaw_of(const geom::Pose& p) {
  const Eigen::Vector3d x = p.linear().col(0);
  return std::atan2(x.y(), x.x());
}

// Linear interpolation of an encoder channel at time t.
double interpolate(const std::vector<double>& stamps, const std::vector<double>& values, double t) {
  const auto it = std::upper_bound(stamps.begin(), stamps.end(), t);
  std::size_t j = static_cast<std::size_t>(it - stamps.begin());
  j = std::clamp<std::size_t>(j, 1, stamps.size() - 1) - 1;
  const double f = std::clamp((t - stamps[j]) / (stamps[j + 1] - stamps[j]), 0.0, 1.0);
  return values[j] + f * (values[j + 1] - values[j]);
}

geom::Pose planar_pose(double x, double y, double z, double yaw) {
  geom::Pose p = geom::Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

}  // namespace

WheelOdometry simulate_wheel_odometry(const WheelEncoderLog& log, const geom::Pose& start_pose,
                                      const WheelOdometrySpec& spec, RandomStream& rng) {
  const std::size_t n = log.stamps_s.size();
  if (n < 2 || log.left_rad.size() != n || log.right_rad.size() != n) {
    throw std::invalid_argument("wheel odometry needs at least 2 encoder readings per wheel");
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (!(log.stamps_s[i + 1] > log.stamps_s[i])) {
      throw std::invalid_argument("wheel encoder stamps must be strictly increasing");
    }
  }
  if (!(spec.rate_hz > 0.0)) throw std::invalid_argument("wheel odometry rate_hz must be > 0");

  const double r_left = log.wheel_radius_m *
                        (1.0 + (spec.radius_error_pct - 0.5 * spec.radius_imbalance_pct) / 100.0);
  const double r_right = log.wheel_radius_m *
                         (1.0 + (spec.radius_error_pct + 0.5 * spec.radius_imbalance_pct) / 100.0);
  const double track = log.track_m * (1.0 + spec.track_error_pct / 100.0);
  const double slip = spec.slip_noise_pct / 100.0;

  // The axle midpoint is dead-reckoned; the body origin sits at -axle_x along the heading.
  const geom::Pose axle_to_body(Eigen::Translation3d(-log.axle_x_m, 0.0, 0.0));
  const geom::Pose start_axle =
      planar_pose(start_pose.translation().x(), start_pose.translation().y(),
                  start_pose.translation().z(), yaw_of(start_pose)) *
      geom::Pose(Eigen::Translation3d(log.axle_x_m, 0.0, 0.0));
  double x = start_axle.translation().x(), y = start_axle.translation().y();
  const double z = start_pose.translation().z();
  double theta = yaw_of(start_pose);

  WheelOdometry out;
  const double t0 = log.stamps_s.front(), t1 = log.stamps_s.back();
  const auto count = static_cast<std::size_t>(std::floor((t1 - t0) * spec.rate_hz + 1e-9)) + 1;
  double prev_l = log.left_rad.front(), prev_r = log.right_rad.front();
  out.dead_reckoned.push_back(t0, planar_pose(x, y, z, theta) * axle_to_body);
  for (std::size_t k = 1; k < count; ++k) {
    const double t = t0 + static_cast<double>(k) / spec.rate_hz;
    const double l = interpolate(log.stamps_s, log.left_rad, t);
    const double r = interpolate(log.stamps_s, log.right_rad, t);
    double d_l = r_left * (l - prev_l), d_r = r_right * (r - prev_r);
    if (slip > 0.0) {
      d_l *= 1.0 + rng.normal(0.0, slip);
      d_r *= 1.0 + rng.normal(0.0, slip);
    }
    prev_l = l;
    prev_r = r;
    const double ds = 0.5 * (d_l + d_r), dtheta = (d_r - d_l) / track;
    const double chord = ds * sinc(0.5 * dtheta);
    x += chord * std::cos(theta + 0.5 * dtheta);
    y += chord * std::sin(theta + 0.5 * dtheta);
    theta = wrap_pi(theta + dtheta);
    const geom::Pose body = planar_pose(x, y, z, theta) * axle_to_body;
    out.increments.push_back(geom::between(out.dead_reckoned.poses.back(), body));
    out.dead_reckoned.push_back(t, body);
  }
  return out;
}

WheelEncoderLog encoders_from_trajectory(const Trajectory& trajectory, double wheel_radius_m,
                                         double track_m) {
  if (!(wheel_radius_m > 0.0) || !(track_m > 0.0)) {
    throw std::invalid_argument("wheel radius and track must be > 0");
  }
  WheelEncoderLog log;
  log.wheel_radius_m = wheel_radius_m;
  log.track_m = track_m;
  if (trajectory.empty()) return log;
  log.stamps_s = trajectory.stamps_s;
  log.left_rad.assign(trajectory.size(), 0.0);
  log.right_rad.assign(trajectory.size(), 0.0);
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    const geom::Pose& a = trajectory.poses[i - 1];
    const geom::Pose& b = trajectory.poses[i];
    const double theta = yaw_of(a), dtheta = wrap_pi(yaw_of(b) - theta);
    const Eigen::Vector2d d = (b.translation() - a.translation()).head<2>();
    // Signed chord along the mid heading, then the arc length that gives this chord.
    const double mid = theta + 0.5 * dtheta;
    const double chord = d.dot(Eigen::Vector2d(std::cos(mid), std::sin(mid)));
    const double ds = chord / sinc(0.5 * dtheta);
    log.left_rad[i] = log.left_rad[i - 1] + (ds - 0.5 * track_m * dtheta) / wheel_radius_m;
    log.right_rad[i] = log.right_rad[i - 1] + (ds + 0.5 * track_m * dtheta) / wheel_radius_m;
  }
  return log;
}

}  // namespace sb::sim
