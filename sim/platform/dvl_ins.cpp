#include "sim/platform/dvl_ins.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sb::sim {

namespace {

constexpr double kSecondsPerHour = 3600.0;

}  // namespace

Trajectory simulate_navigation(const Trajectory& truth, const DvlInsSpec& spec,
                               const RandomStream& rng) {
  if (truth.size() < 2) throw std::invalid_argument("navigation needs at least 2 true poses");
  if (!(spec.rate_hz > 0.0)) throw std::invalid_argument("navigation rate_hz must be > 0");
  if (!(spec.dvl_velocity_noise_mps >= 0.0) || !(spec.heading_random_walk_deg_per_sqrt_h >= 0.0) ||
      !(spec.depth_noise_m >= 0.0) || !(spec.attitude_noise_deg >= 0.0)) {
    throw std::invalid_argument("navigation noise standard deviations must be >= 0");
  }
  RandomStream dvl_rng = rng.substream("nav/dvl");
  RandomStream heading_rng = rng.substream("nav/heading");
  RandomStream depth_rng = rng.substream("nav/depth");
  RandomStream attitude_rng = rng.substream("nav/attitude");

  const double dt = 1.0 / spec.rate_hz;
  const double sigma_v = spec.dvl_velocity_noise_mps;
  const double sigma_w =
      geom::deg2rad(spec.heading_random_walk_deg_per_sqrt_h) / std::sqrt(kSecondsPerHour);
  const double bias = geom::deg2rad(spec.heading_bias_deg_per_h) / kSecondsPerHour;
  const double sigma_att = geom::deg2rad(spec.attitude_noise_deg);

  const double t0 = truth.stamps_s.front(), t1 = truth.stamps_s.back();
  const auto count = static_cast<std::size_t>(std::floor((t1 - t0) * spec.rate_hz + 1e-9)) + 1;
  Trajectory nav;
  nav.frame = truth.frame;
  nav.push_back(t0, truth.poses.front());
  Eigen::Vector2d xy = truth.poses.front().translation().head<2>();
  double heading_error = 0.0;
  geom::Pose prev = truth.poses.front();
  for (std::size_t k = 1; k < count; ++k) {
    const double t = std::min(t0 + static_cast<double>(k) * dt, t1);
    const geom::Pose now = truth.at(t);
    const Eigen::Matrix3d R_mid = truth.at(t - 0.5 * dt).linear();
    Eigen::Vector3d v = R_mid.transpose() * (now.translation() - prev.translation()) / dt;
    v *= 1.0 + spec.dvl_scale_error;
    if (sigma_v > 0.0) {
      for (int a = 0; a < 3; ++a) v[a] += dvl_rng.normal(0.0, sigma_v);
    }
    const double error_before = heading_error;
    heading_error += bias * dt;
    if (sigma_w > 0.0) heading_error += heading_rng.normal(0.0, sigma_w * std::sqrt(dt));
    const double e_mid = 0.5 * (error_before + heading_error);
    const Eigen::Vector3d step_world =
        Eigen::AngleAxisd(e_mid, Eigen::Vector3d::UnitZ()) * (R_mid * v) * dt;
    xy += step_world.head<2>();

    Eigen::Vector3d rpy = geom::euler_rpy(now.linear());
    if (sigma_att > 0.0) {
      rpy.x() += attitude_rng.normal(0.0, sigma_att);
      rpy.y() += attitude_rng.normal(0.0, sigma_att);
    }
    double z = now.translation().z();
    if (spec.depth_noise_m > 0.0) z += depth_rng.normal(0.0, spec.depth_noise_m);
    geom::Pose est = geom::Pose::Identity();
    est.linear() =
        (sigma_att > 0.0)
            ? geom::from_euler_rpy(rpy.x(), rpy.y(), rpy.z() + heading_error)
            : Eigen::Matrix3d(Eigen::AngleAxisd(heading_error, Eigen::Vector3d::UnitZ()) *
                              now.linear());
    est.translation() = Eigen::Vector3d(xy.x(), xy.y(), z);
    nav.push_back(t, est);
    prev = now;
  }
  return nav;
}

void add_navigation_schema(scenario::Section& n) {
  const DvlInsSpec d;
  n.add_float("rate_hz", d.rate_hz, "hz", "navigation output rate").range(1.0, 1000.0);
  n.add_float("dvl_velocity_noise_mps", d.dvl_velocity_noise_mps, "mps",
              "white noise per body axis per DVL reading")
      .range(0.0, 1.0);
  n.add_float("dvl_scale_error_pct", 100.0 * d.dvl_scale_error, "pct", "DVL scale error")
      .range(-20.0, 20.0);
  n.add_float("heading_random_walk_deg_per_sqrt_h", d.heading_random_walk_deg_per_sqrt_h,
              "deg_per_sqrt_h", "INS heading random walk")
      .range(0.0, 100.0);
  n.add_float("heading_bias_deg_per_h", d.heading_bias_deg_per_h, "deg_per_h",
              "constant INS heading drift")
      .range(-3600.0, 3600.0);
  n.add_float("depth_noise_m", d.depth_noise_m, "m", "depth sensor white noise").range(0.0, 10.0);
  n.add_float("attitude_noise_deg", d.attitude_noise_deg, "deg", "roll and pitch white noise")
      .range(0.0, 10.0);
}

DvlInsSpec dvl_ins_spec(const scenario::Value& b) {
  DvlInsSpec s;
  s.rate_hz = b.at("rate_hz").as_double();
  s.dvl_velocity_noise_mps = b.at("dvl_velocity_noise_mps").as_double();
  s.dvl_scale_error = b.at("dvl_scale_error_pct").as_double() / 100.0;
  s.heading_random_walk_deg_per_sqrt_h = b.at("heading_random_walk_deg_per_sqrt_h").as_double();
  s.heading_bias_deg_per_h = b.at("heading_bias_deg_per_h").as_double();
  s.depth_noise_m = b.at("depth_noise_m").as_double();
  s.attitude_noise_deg = b.at("attitude_noise_deg").as_double();
  return s;
}

}  // namespace sb::sim
