#include "sim/platform/rov.hpp"

#include <btBulletDynamicsCommon.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sb::sim {

namespace {

using Eigen::Vector3d;

btVector3 to_bt(const Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}
Vector3d to_eigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

geom::Pose to_pose(const btTransform& t) {
  geom::Pose p = geom::Pose::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.linear()(r, c) = b[r][c];
  p.linear() = geom::orthonormalize(p.linear());
  p.translation() = to_eigen(t.getOrigin());
  return p;
}

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }
double wrap_pi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Fossen's diagonal damping force on body velocity nu: -(D_lin + D_quad |nu|) nu.
Vector3d drag(const Vector3d& lin, const Vector3d& quad, const Vector3d& nu) {
  return -(lin + quad.cwiseProduct(nu.cwiseAbs())).cwiseProduct(nu);
}

// Right pseudo-inverse of a full-row-rank allocation matrix B (rows: wrenches, cols: thrusters).
Eigen::MatrixXd allocation_inverse(const Eigen::MatrixXd& B, const char* what) {
  const Eigen::MatrixXd BBt = B * B.transpose();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(BBt);
  if (lu.rank() < BBt.rows()) {
    throw std::invalid_argument(std::string("rov: the ") + what +
                                " thrusters cannot produce every controlled force");
  }
  return B.transpose() * BBt.inverse();
}

// Scales a thrust vector so that no thruster exceeds max_n, keeping the wrench's direction.
void saturate(Eigen::VectorXd& u, double max_n) {
  const double peak = u.cwiseAbs().maxCoeff();
  if (peak > max_n) u *= max_n / peak;
}

void check_spec(const RovSpec& s, double duration_s, double output_rate_hz) {
  if (!(s.mass_kg > 0.0) || !(s.hull_size_m.minCoeff() > 0.0)) {
    throw std::invalid_argument("rov: mass_kg and hull_size_m must be > 0");
  }
  if (!(s.step_hz > 0.0) || !(output_rate_hz > 0.0) || !(duration_s > 0.0)) {
    throw std::invalid_argument("rov: step_hz, output_rate_hz and duration_s must be > 0");
  }
  if (!(s.max_thrust_n > 0.0) || !(s.thruster_time_constant_s >= 0.0) || !(s.gravity_mps2 > 0.0)) {
    throw std::invalid_argument(
        "rov: max_thrust_n and gravity_mps2 must be > 0, the thruster time constant >= 0");
  }
  if ((s.linear_drag_n_per_mps.array() < 0).any() ||
      (s.quadratic_drag_n_per_mps2.array() < 0).any() ||
      (s.linear_drag_nm_per_rad_s.array() < 0).any() ||
      (s.quadratic_drag_nm_per_rad2_s2.array() < 0).any() || (s.added_mass_kg.array() < 0).any() ||
      (s.added_inertia_kg_m2.array() < 0).any()) {
    throw std::invalid_argument("rov: drag coefficients and added masses must be >= 0");
  }
  const RovControllerSpec& c = s.controller;
  if (!(c.position_natural_freq_rad_s > 0.0) || !(c.yaw_natural_freq_rad_s > 0.0) ||
      !(c.position_damping_ratio >= 0.0) || !(c.yaw_damping_ratio >= 0.0) ||
      !(c.position_integral_time_s >= 0.0) || !(c.yaw_integral_time_s >= 0.0) ||
      !(c.max_position_integral_m_s >= 0.0) || !(c.max_yaw_integral_rad_s >= 0.0) ||
      !(c.reference_derivative_step_s > 0.0)) {
    throw std::invalid_argument(
        "rov controller: natural frequencies and the derivative step must be > 0, damping "
        "ratios, integral times and clamps >= 0");
  }
  if (!(s.current.variation_mps >= 0.0) || !(s.current.variation_time_constant_s >= 0.0)) {
    throw std::invalid_argument("rov current: variation_mps and its time constant must be >= 0");
  }
}

// The autopilot: PID on world position and yaw with feed-forward, and thrust allocation.
class RovAutopilot {
 public:
  RovAutopilot(const RovSpec& spec, const InspectionPathParams& path, const Vector3d& mass_eff,
               const Vector3d& inertia_eff)
      : spec_(spec), path_(path), mass_eff_(mass_eff), inertia_eff_(inertia_eff) {
    const auto& h = spec.horizontal_thrusters;
    const auto& v = spec.vertical_thrusters;
    if (h.empty() || v.empty()) {
      throw std::invalid_argument("rov: needs horizontal and vertical thrusters");
    }
    Eigen::MatrixXd Bh(3, static_cast<Eigen::Index>(h.size()));
    for (std::size_t i = 0; i < h.size(); ++i) {
      const Vector3d d = h[i].direction.normalized();
      Bh.col(static_cast<Eigen::Index>(i)) << d.x(), d.y(), h[i].position_m.cross(d).z();
    }
    Eigen::MatrixXd Bv(1, static_cast<Eigen::Index>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      Bv(0, static_cast<Eigen::Index>(i)) = v[i].direction.normalized().z();
    }
    horizontal_inv_ = allocation_inverse(Bh, "horizontal");
    vertical_inv_ = allocation_inverse(Bv, "vertical");
    const auto& c = spec.controller;
    const double w = c.position_natural_freq_rad_s, wy = c.yaw_natural_freq_rad_s;
    kp_ = w * w;
    kd_ = 2.0 * c.position_damping_ratio * w;
    ki_ = c.position_integral_time_s > 0.0 ? kp_ / c.position_integral_time_s : 0.0;
    kp_yaw_ = wy * wy;
    kd_yaw_ = 2.0 * c.yaw_damping_ratio * wy;
    ki_yaw_ = c.yaw_integral_time_s > 0.0 ? kp_yaw_ / c.yaw_integral_time_s : 0.0;
  }

  // Thruster commands (horizontal then vertical), newtons, for the state at time t_s.
  Eigen::VectorXd command(double t_s, const geom::Pose& pose, const Vector3d& v_world,
                          const Vector3d& w_body, double dt) {
    const double h = spec_.controller.reference_derivative_step_s;
    const geom::Pose r0 = inspection_reference(path_, t_s - h);
    const geom::Pose r1 = inspection_reference(path_, t_s);
    const geom::Pose r2 = inspection_reference(path_, t_s + h);
    const double t_lo = std::max(t_s - h, 0.0), span = t_s + h - t_lo;
    const Vector3d v_ref = (r2.translation() - r0.translation()) / span;
    const Vector3d a_ref = (r2.translation() - 2.0 * r1.translation() + r0.translation()) / (h * h);
    const double y0 = yaw_of(r0.linear()), y1 = yaw_of(r1.linear()), y2 = yaw_of(r2.linear());
    const double yaw_rate_ref = wrap_pi(y2 - y0) / span;
    const double yaw_acc_ref = (wrap_pi(y2 - y1) - wrap_pi(y1 - y0)) / (h * h);

    const Eigen::Matrix3d& R = pose.linear();
    const Vector3d e = r1.translation() - pose.translation();
    const double max_i = spec_.controller.max_position_integral_m_s;
    integral_ = (integral_ + e * dt).cwiseMax(-max_i).cwiseMin(max_i);
    const Vector3d a_cmd = a_ref + kp_ * e + kd_ * (v_ref - v_world) + ki_ * integral_;
    const Vector3d v_ref_body = R.transpose() * v_ref;
    const Vector3d net_buoyancy_body = R.transpose() * Vector3d(0.0, 0.0, spec_.net_buoyancy_n);
    const Vector3d force_body =
        mass_eff_.cwiseProduct(R.transpose() * a_cmd) -
        drag(spec_.linear_drag_n_per_mps, spec_.quadratic_drag_n_per_mps2, v_ref_body) -
        net_buoyancy_body;

    const double e_yaw = wrap_pi(yaw_of(r1.linear()) - yaw_of(R));
    const double max_yaw_i = spec_.controller.max_yaw_integral_rad_s;
    yaw_integral_ = std::clamp(yaw_integral_ + e_yaw * dt, -max_yaw_i, max_yaw_i);
    const double yaw_acc = yaw_acc_ref + kp_yaw_ * e_yaw + kd_yaw_ * (yaw_rate_ref - w_body.z()) +
                           ki_yaw_ * yaw_integral_;
    const double yaw_drag = (spec_.linear_drag_nm_per_rad_s.z() +
                             spec_.quadratic_drag_nm_per_rad2_s2.z() * std::abs(yaw_rate_ref)) *
                            yaw_rate_ref;
    const double torque_z = inertia_eff_.z() * yaw_acc + yaw_drag;

    Eigen::VectorXd uh = horizontal_inv_ * Vector3d(force_body.x(), force_body.y(), torque_z);
    Eigen::VectorXd uv = vertical_inv_ * Eigen::VectorXd::Constant(1, force_body.z());
    saturate(uh, spec_.max_thrust_n);
    saturate(uv, spec_.max_thrust_n);
    Eigen::VectorXd u(uh.size() + uv.size());
    u << uh, uv;
    return u;
  }

 private:
  const RovSpec& spec_;
  const InspectionPathParams& path_;
  Vector3d mass_eff_, inertia_eff_;
  Eigen::MatrixXd horizontal_inv_, vertical_inv_;
  double kp_ = 0, kd_ = 0, ki_ = 0, kp_yaw_ = 0, kd_yaw_ = 0, ki_yaw_ = 0;
  Vector3d integral_ = Vector3d::Zero();
  double yaw_integral_ = 0.0;
};

// Mean current plus a first-order Gauss-Markov variation per horizontal axis, sampled exactly:
// c <- phi c + sigma sqrt(1 - phi^2) n, phi = exp(-dt / tau), started from its stationary law.
class WaterCurrent {
 public:
  WaterCurrent(const WaterCurrentSpec& spec, double dt, RandomStream rng)
      : rng_(rng), sigma_(spec.variation_mps) {
    mean_ =
        spec.speed_mps * Vector3d(std::cos(spec.direction_rad), std::sin(spec.direction_rad), 0);
    phi_ =
        spec.variation_time_constant_s > 0.0 ? std::exp(-dt / spec.variation_time_constant_s) : 0.0;
    if (sigma_ > 0.0) variation_ = Vector3d(rng_.normal(0.0, sigma_), rng_.normal(0.0, sigma_), 0);
  }
  Vector3d velocity() const { return mean_ + variation_; }
  void step() {
    if (!(sigma_ > 0.0)) return;
    const double s = sigma_ * std::sqrt(1.0 - phi_ * phi_);
    variation_.x() = phi_ * variation_.x() + rng_.normal(0.0, s);
    variation_.y() = phi_ * variation_.y() + rng_.normal(0.0, s);
  }

 private:
  RandomStream rng_;
  double sigma_ = 0.0, phi_ = 0.0;
  Vector3d mean_ = Vector3d::Zero(), variation_ = Vector3d::Zero();
};

}  // namespace

std::vector<RovThruster> vlbv300_horizontal_thrusters() {
  const double c = std::sqrt(0.5);
  return {{Vector3d(0.2, -0.12, -0.02), Vector3d(c, c, 0)},
          {Vector3d(0.2, 0.12, -0.02), Vector3d(c, -c, 0)},
          {Vector3d(-0.2, -0.12, -0.02), Vector3d(c, -c, 0)},
          {Vector3d(-0.2, 0.12, -0.02), Vector3d(c, c, 0)}};
}

std::vector<RovThruster> vlbv300_vertical_thrusters() {
  return {{Vector3d(0.0, 0.12, 0.0), Vector3d::UnitZ()},
          {Vector3d(0.0, -0.12, 0.0), Vector3d::UnitZ()}};
}

RovRun simulate_rov(const RovSpec& spec, const InspectionPathParams& path, double duration_s,
                    double output_rate_hz, const RandomStream& rng) {
  check_spec(spec, duration_s, output_rate_hz);
  const double dt = 1.0 / spec.step_hz;
  const double m = spec.mass_kg;
  const Vector3d& L = spec.hull_size_m;
  const Vector3d inertia(m / 12.0 * (L.y() * L.y() + L.z() * L.z()),
                         m / 12.0 * (L.x() * L.x() + L.z() * L.z()),
                         m / 12.0 * (L.x() * L.x() + L.y() * L.y()));
  const Vector3d mass_eff = Vector3d::Constant(m) + spec.added_mass_kg;
  const Vector3d inertia_eff = inertia + spec.added_inertia_kg_m2;
  const Vector3d force_scale = Vector3d::Constant(m).cwiseQuotient(mass_eff);
  const Vector3d torque_scale = inertia.cwiseQuotient(inertia_eff);
  const double weight_n = m * spec.gravity_mps2;
  const double buoyancy_n = weight_n + spec.net_buoyancy_n;
  const Vector3d cb_body(0.0, 0.0, spec.buoyancy_centre_above_cg_m);

  std::vector<RovThruster> thrusters = spec.horizontal_thrusters;
  thrusters.insert(thrusters.end(), spec.vertical_thrusters.begin(), spec.vertical_thrusters.end());
  for (auto& t : thrusters) t.direction.normalize();
  RovAutopilot autopilot(spec, path, mass_eff, inertia_eff);
  WaterCurrent current(spec.current, dt, rng.substream("rov/current"));

  // A single-threaded world without gravity: weight and buoyancy are applied as forces.
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, 0));
  btBoxShape hull(to_bt(0.5 * L));
  const geom::Pose start = inspection_reference(path, 0.0);
  btTransform t0;
  t0.setIdentity();
  t0.setOrigin(to_bt(start.translation()));
  t0.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(yaw_of(start.linear()))));
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(m), nullptr, &hull,
                                                to_bt(inertia));
  info.m_startWorldTransform = t0;
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  btRigidBody body(info);
  body.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body);

  RovRun run;
  Eigen::VectorXd thrust = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(thrusters.size()));
  const double lag = spec.thruster_time_constant_s > 0.0
                         ? 1.0 - std::exp(-dt / spec.thruster_time_constant_s)
                         : 1.0;
  geom::Pose pose = to_pose(body.getCenterOfMassTransform());
  Vector3d water = current.velocity();
  std::size_t next_out = 0;
  const auto steps = static_cast<long>(std::ceil(duration_s * spec.step_hz - 1e-9));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Eigen::Matrix3d R = pose.linear();
    const Vector3d v = to_eigen(body.getLinearVelocity());
    const Vector3d w_body = R.transpose() * to_eigen(body.getAngularVelocity());
    if (spec.controller.enabled) {
      thrust += lag * (autopilot.command(t, pose, v, w_body, dt) - thrust);
    }
    const Vector3d nu = R.transpose() * (v - water);
    const double submerged =
        std::clamp((path.surface_z_m - pose.translation().z()) / L.z() + 0.5, 0.0, 1.0);
    const double buoyancy = submerged * buoyancy_n;
    Vector3d force = drag(spec.linear_drag_n_per_mps, spec.quadratic_drag_n_per_mps2, nu) +
                     R.transpose() * Vector3d(0.0, 0.0, buoyancy - weight_n);
    Vector3d torque =
        drag(spec.linear_drag_nm_per_rad_s, spec.quadratic_drag_nm_per_rad2_s2, w_body) +
        cb_body.cross(R.transpose() * Vector3d(0.0, 0.0, buoyancy));
    for (std::size_t i = 0; i < thrusters.size(); ++i) {
      const double u = thrust(static_cast<Eigen::Index>(i));
      force += u * thrusters[i].direction;
      torque += u * thrusters[i].position_m.cross(thrusters[i].direction);
    }
    body.clearForces();
    body.applyCentralForce(to_bt(R * force.cwiseProduct(force_scale)));
    body.applyTorque(to_bt(R * torque.cwiseProduct(torque_scale)));
    world.stepSimulation(static_cast<btScalar>(dt), 0);
    current.step();
    const geom::Pose next = to_pose(body.getCenterOfMassTransform());
    const Vector3d next_water = current.velocity();
    for (;; ++next_out) {
      const double ts = static_cast<double>(next_out) / output_rate_hz;
      if (ts > t + dt + 1e-12 || ts > duration_s + 1e-9) break;
      const double a = std::clamp((ts - t) / dt, 0.0, 1.0);
      run.truth.push_back(ts, geom::interpolate(pose, next, a));
      run.reference.push_back(ts, inspection_reference(path, ts));
      run.current_mps.push_back(water + a * (next_water - water));
    }
    pose = next;
    water = next_water;
  }
  world.removeRigidBody(&body);
  return run;
}

geom::Pose sonar_mount_pose(const Eigen::Vector3d& offset_m, double tilt_down_rad) {
  // FRD from FLU is a half turn about x; in FRD a positive turn about y raises the bow, so the
  // downward tilt is the negative one.
  geom::Pose p = geom::Pose::Identity();
  p.linear() = Eigen::Matrix3d(Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal()) *
               Eigen::AngleAxisd(-tilt_down_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  p.translation() = offset_m;
  return p;
}

Trajectory mounted_trajectory(const Trajectory& body, const geom::Pose& mount) {
  Trajectory out;
  out.frame = body.frame;
  out.stamps_s = body.stamps_s;
  out.poses.reserve(body.size());
  for (const auto& p : body.poses) out.poses.push_back(geom::compose(p, mount));
  return out;
}

void add_rov_schema(scenario::Section& r) {
  const RovSpec d;
  r.add_float("mass_kg", d.mass_kg, "kg", "dry mass").range(0.5, 5000.0);
  r.add_float("net_buoyancy_n", d.net_buoyancy_n, "n", "buoyancy minus weight (> 0 floats)")
      .range(-500.0, 500.0);
  r.add_float("buoyancy_centre_above_cg_m", d.buoyancy_centre_above_cg_m, "m", "righting arm BG")
      .range(0.0, 2.0);
  r.add_float("max_thrust_n", d.max_thrust_n, "n", "per thruster, each way").range(0.1, 1e4);
  r.add_float("thruster_time_constant_s", d.thruster_time_constant_s, "s", "thrust lag")
      .range(0.0, 5.0);
  r.add_float("step_hz", d.step_hz, "hz", "physics and controller rate").range(50.0, 5000.0);
  r.add_vector3("sonar_offset_m", d.sonar_offset_m.x(), d.sonar_offset_m.y(), d.sonar_offset_m.z(),
                "m", "sonar head position in the body frame")
      .range(-5.0, 5.0);
  scenario::Section& cur = r.add_section("current", "water current drifting the vehicle");
  cur.add_float("speed_mps", 0.0, "mps", "mean horizontal current").range(0.0, 5.0);
  cur.add_float("direction_deg", 0.0, "deg", "where the water flows to, from east")
      .range(-360.0, 360.0);
  cur.add_float("variation_mps", 0.0, "mps", "std of the slow variation per axis").range(0.0, 2.0);
  cur.add_float("variation_time_constant_s", 60.0, "s", "correlation time of the variation")
      .range(0.0, 1e5);
  scenario::Section& ctl = r.add_section("control", "autopilot gains");
  const RovControllerSpec& c = d.controller;
  ctl.add_bool("enabled", true, "false: thrusters off");
  ctl.add_float("position_natural_freq_rad_s", c.position_natural_freq_rad_s, "rad_s",
                "position loop bandwidth")
      .range(0.01, 20.0);
  ctl.add_float("position_damping_ratio", c.position_damping_ratio, "", "position loop damping")
      .range(0.0, 10.0);
  ctl.add_float("position_integral_time_s", c.position_integral_time_s, "s", "0 = no integral")
      .range(0.0, 1e4);
  ctl.add_float("yaw_natural_freq_rad_s", c.yaw_natural_freq_rad_s, "rad_s", "yaw loop bandwidth")
      .range(0.01, 20.0);
  ctl.add_float("yaw_damping_ratio", c.yaw_damping_ratio, "", "yaw loop damping").range(0.0, 10.0);
  ctl.add_float("yaw_integral_time_s", c.yaw_integral_time_s, "s", "0 = no integral")
      .range(0.0, 1e4);
}

RovSpec rov_spec(const scenario::Value& b) {
  const auto num = [](const scenario::Value& v, const char* key) { return v.at(key).as_double(); };
  RovSpec s;
  s.mass_kg = num(b, "mass_kg");
  s.net_buoyancy_n = num(b, "net_buoyancy_n");
  s.buoyancy_centre_above_cg_m = num(b, "buoyancy_centre_above_cg_m");
  s.max_thrust_n = num(b, "max_thrust_n");
  s.thruster_time_constant_s = num(b, "thruster_time_constant_s");
  s.step_hz = num(b, "step_hz");
  s.sonar_offset_m = b.at("sonar_offset_m").as_vector3();
  const scenario::Value& cur = b.at("current");
  s.current.speed_mps = num(cur, "speed_mps");
  s.current.direction_rad = geom::deg2rad(num(cur, "direction_deg"));
  s.current.variation_mps = num(cur, "variation_mps");
  s.current.variation_time_constant_s = num(cur, "variation_time_constant_s");
  const scenario::Value& ctl = b.at("control");
  s.controller.enabled = ctl.at("enabled").as_bool();
  s.controller.position_natural_freq_rad_s = num(ctl, "position_natural_freq_rad_s");
  s.controller.position_damping_ratio = num(ctl, "position_damping_ratio");
  s.controller.position_integral_time_s = num(ctl, "position_integral_time_s");
  s.controller.yaw_natural_freq_rad_s = num(ctl, "yaw_natural_freq_rad_s");
  s.controller.yaw_damping_ratio = num(ctl, "yaw_damping_ratio");
  s.controller.yaw_integral_time_s = num(ctl, "yaw_integral_time_s");
  return s;
}

}  // namespace sb::sim
