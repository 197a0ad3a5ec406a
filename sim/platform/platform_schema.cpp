#include "sim/platform/platform_schema.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "sim/platform/vehicle.hpp"
#include "sim/platform/waypoints.hpp"

namespace sb::sim {

namespace {

using scenario::Section;
using scenario::Value;

// The origin of v, or of `fallback` when v came from a default (no line).
InputError error_at(const Value& v, const Value& fallback, const std::string& message) {
  const scenario::Origin& o = v.origin().line > 0 ? v.origin() : fallback.origin();
  return InputError::at_line(o.file, o.line, o.column, message);
}

double num(const Value& block, const std::string& key) { return block.at(key).as_double(); }

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

}  // namespace

void add_platform_schema(Section& p) {
  p.add_choice("kind", {"waypoints", "car", "segway"}, "waypoints",
               "waypoints: the spline trajectory itself; car, segway: a vehicle drives it");
  Section& wp = p.add_list("waypoints", "route points, in order (at least 2; 3 for a loop)");
  wp.add_optional_float("x_m", "m", "world x (required)");
  wp.add_optional_float("y_m", "m", "world y (required)");
  wp.add_optional_float("z_m", "m", "height (above the ground when the world has one; default 0)");
  wp.add_float("speed_mps", 2.0, "mps", "target speed on the segment leaving this waypoint")
      .range(0.0, 100.0);
  wp.add_float("stop_s", 0.0, "s", "dwell time at this waypoint").range(0.0, 3600.0);
  p.add_bool("loop", false, "closed route back to the first waypoint");
  p.add_int("laps", 1, "times round a loop").range(1, 1000);
  p.add_float("rate_hz", 100.0, "hz", "ground-truth sample rate").range(100.0, 10000.0);
  p.add_float("max_accel_mps2", 1.0, "mps2", "speed profile: acceleration limit").range(0.01, 20.0);
  p.add_float("max_decel_mps2", 2.0, "mps2", "speed profile: braking limit").range(0.01, 20.0);
  p.add_float("max_lateral_accel_mps2", 2.0, "mps2", "speed profile: v^2 * curvature limit")
      .range(0.01, 20.0);
  p.add_choice("attitude", {"ground", "level"}, "ground",
               "ground: z axis along the ground normal (or path slope); level: roll = pitch = 0");

  Section& car = p.add_section("car", "kind car: btRaycastVehicle parameters");
  car.add_float("mass_kg", 1500.0, "kg", "chassis mass").range(1.0, 1e5);
  car.add_float("wheelbase_m", 2.7, "m", "front to rear axle").range(0.1, 20.0);
  car.add_float("track_m", 1.6, "m", "left to right wheel").range(0.1, 5.0);
  car.add_float("wheel_radius_m", 0.35, "m", "wheel radius").range(0.05, 2.0);
  car.add_float("suspension_rest_m", 0.3, "m", "spring rest length").range(0.01, 2.0);
  car.add_float("suspension_travel_m", 0.2, "m", "suspension travel either way").range(0.01, 2.0);
  car.add_float("suspension_frequency_hz", 1.5, "hz", "heave natural frequency").range(0.2, 20.0);
  car.add_float("suspension_damping_ratio", 0.4, "", "heave damping ratio").range(0.0, 5.0);
  car.add_float("tyre_friction", 1.0, "", "tyre-road friction coefficient").range(0.05, 5.0);
  car.add_float("roll_influence", 0.1, "", "Bullet roll influence (1 = physical)").range(0.0, 1.0);
  car.add_float("max_steer_deg", 35.0, "deg", "steering angle limit").range(1.0, 80.0);

  Section& seg = p.add_section("segway", "kind segway: two-wheeled platform (NCLT)");
  seg.add_float("track_m", 0.56, "m", "wheel to wheel").range(0.1, 5.0);
  seg.add_float("wheel_radius_m", 0.24, "m", "wheel radius").range(0.02, 2.0);
  seg.add_float("max_accel_mps2", 2.0, "mps2", "wheel acceleration limit").range(0.01, 20.0);
  seg.add_float("max_yaw_rate_deg_s", 90.0, "deg_s", "turning rate limit").range(1.0, 1000.0);
  seg.add_float("lean_time_constant_s", 0.3, "s", "low-pass of the lean").range(0.0, 10.0);

  Section& ctl = p.add_section("control", "car and segway: path follower and physics step");
  ctl.add_float("lookahead_min_m", 2.0, "m", "pure-pursuit look-ahead at rest").range(0.1, 100.0);
  ctl.add_float("lookahead_time_s", 0.6, "s", "look-ahead added per m/s").range(0.0, 10.0);
  ctl.add_float("speed_kp_per_s", 2.0, "per_s", "speed PID proportional gain").range(0.0, 100.0);
  ctl.add_float("speed_ki_per_s2", 0.5, "per_s2", "speed PID integral gain").range(0.0, 100.0);
  ctl.add_float("progress_gain_per_s", 0.5, "per_s", "speed per metre behind the route")
      .range(0.0, 10.0);
  ctl.add_float("step_hz", 240.0, "hz", "physics and controller rate").range(60.0, 5000.0);
  ctl.add_float("tail_s", 2.0, "s", "time simulated after the route ends").range(0.0, 60.0);

  Section& odo = p.add_section("odometry", "wheel odometry for initial guesses");
  odo.add_float("rate_hz", 50.0, "hz", "output rate").range(1.0, 1000.0);
  odo.add_float("wheel_radius_m", 0.3, "m", "kind waypoints: virtual wheel radius")
      .range(0.02, 2.0);
  odo.add_float("track_m", 1.0, "m", "kind waypoints: virtual wheel track").range(0.1, 5.0);
  odo.add_float("radius_error_pct", 0.0, "pct", "believed radius error, both wheels")
      .range(-50.0, 50.0);
  odo.add_float("radius_imbalance_pct", 0.0, "pct", "right minus left radius error")
      .range(-50.0, 50.0);
  odo.add_float("track_error_pct", 0.0, "pct", "believed track width error").range(-50.0, 50.0);
  odo.add_float("slip_noise_pct", 0.0, "pct", "per-increment wheel slip std").range(0.0, 50.0);
}

void check_platform(const Value& p) {
  const Value& list = p.at("waypoints");
  const bool loop = p.at("loop").as_bool();
  const std::size_t n = list.items().size();
  const std::size_t need = loop ? 3 : 2;
  if (n < need) {
    throw error_at(list, p,
                   "'platform.waypoints' has " + std::to_string(n) + " waypoint" +
                       (n == 1 ? "" : "s") + "; a " + (loop ? "loop" : "route") +
                       " needs at least " + std::to_string(need));
  }
  std::vector<Eigen::Vector3d> pos;
  for (std::size_t i = 0; i < n; ++i) {
    const Value& w = list.items()[i];
    for (const char* key : {"x_m", "y_m"}) {
      if (!w.has(key)) {
        throw error_at(w, p,
                       "waypoint " + std::to_string(i) + " has no '" + key + "'; give x_m and y_m");
      }
    }
    pos.emplace_back(num(w, "x_m"), num(w, "y_m"), w.has("z_m") ? num(w, "z_m") : 0.0);
  }
  for (std::size_t i = 1; i < n + (loop ? 1 : 0); ++i) {
    const std::size_t j = i % n;
    if ((pos[j] - pos[i - 1]).norm() < 1e-3) {
      const Value& w = list.items()[j];
      throw error_at(w.at("x_m"), p,
                     "waypoint " + std::to_string(j) + " (" + fmt(pos[j].x()) + ", " +
                         fmt(pos[j].y()) + ", " + fmt(pos[j].z()) + ") coincides with waypoint " +
                         std::to_string(i - 1) +
                         (loop && j == 0 ? "; a loop closes by itself, drop the repeated point"
                                         : "; use stop_s to wait at a point"));
    }
  }
  bool any_moving = false;
  for (const auto& w : list.items()) any_moving = any_moving || num(w, "speed_mps") > 0.0;
  if (!any_moving) {
    throw error_at(list.items()[0].at("speed_mps"), p,
                   "every waypoint has speed_mps 0: the route never moves; give speeds > 0");
  }
  for (std::size_t i = 0; i < (loop ? n : n - 1); ++i) {
    const Value& v = list.items()[i].at("speed_mps");
    if (v.as_double() <= 0.0) {
      throw error_at(v, p,
                     "speed_mps 0 at waypoint " + std::to_string(i) +
                         ": the route never leaves it; give a speed > 0 and use stop_s to wait");
    }
  }
}

PlatformTrajectory simulate_platform(const Value& p, const HeightField& ground, RandomStream rng) {
  check_platform(p);
  WaypointPathSpec path;
  for (const auto& w : p.at("waypoints").items()) {
    Waypoint wp;
    wp.position_m = Eigen::Vector3d(num(w, "x_m"), num(w, "y_m"), w.has("z_m") ? num(w, "z_m") : 0);
    wp.speed_mps = num(w, "speed_mps");
    wp.stop_s = num(w, "stop_s");
    path.waypoints.push_back(wp);
  }
  path.loop = p.at("loop").as_bool();
  path.laps = static_cast<int>(p.at("laps").as_int());
  path.max_accel_mps2 = num(p, "max_accel_mps2");
  path.max_decel_mps2 = num(p, "max_decel_mps2");
  path.max_lateral_accel_mps2 = num(p, "max_lateral_accel_mps2");
  path.attitude = p.at("attitude").as_string() == "level" ? Attitude::Level : Attitude::Ground;
  const double rate_hz = num(p, "rate_hz");

  std::unique_ptr<WaypointTrajectory> route;
  try {
    route = std::make_unique<WaypointTrajectory>(path, &ground);
  } catch (const std::invalid_argument& e) {
    throw error_at(p.at("waypoints"), p, e.what());
  }

  PlatformTrajectory out;
  const std::string kind = p.at("kind").as_string();
  const Value& ctl = p.at("control");
  PathFollowerSpec follower;
  follower.lookahead_min_m = num(ctl, "lookahead_min_m");
  follower.lookahead_time_s = num(ctl, "lookahead_time_s");
  follower.speed_kp_per_s = num(ctl, "speed_kp_per_s");
  follower.speed_ki_per_s2 = num(ctl, "speed_ki_per_s2");
  follower.progress_gain_per_s = num(ctl, "progress_gain_per_s");
  VehicleSimSpec sim;
  sim.step_hz = num(ctl, "step_hz");
  sim.record_hz = rate_hz;
  sim.tail_s = num(ctl, "tail_s");
  const Value& odo = p.at("odometry");
  if (kind == "car") {
    const Value& c = p.at("car");
    CarSpec car;
    car.mass_kg = num(c, "mass_kg");
    car.wheelbase_m = num(c, "wheelbase_m");
    car.track_m = num(c, "track_m");
    car.wheel_radius_m = num(c, "wheel_radius_m");
    car.suspension_rest_m = num(c, "suspension_rest_m");
    car.suspension_travel_m = num(c, "suspension_travel_m");
    car.suspension_frequency_hz = num(c, "suspension_frequency_hz");
    car.suspension_damping_ratio = num(c, "suspension_damping_ratio");
    car.tyre_friction = num(c, "tyre_friction");
    car.roll_influence = num(c, "roll_influence");
    car.max_steer_deg = num(c, "max_steer_deg");
    VehicleRun run = simulate_car(*route, ground, car, follower, sim);
    out.ground_truth = std::move(run.ground_truth);
    out.encoders = std::move(run.encoders);
  } else if (kind == "segway") {
    const Value& s = p.at("segway");
    SegwaySpec seg;
    seg.track_m = num(s, "track_m");
    seg.wheel_radius_m = num(s, "wheel_radius_m");
    seg.max_accel_mps2 = num(s, "max_accel_mps2");
    seg.max_yaw_rate_deg_s = num(s, "max_yaw_rate_deg_s");
    seg.lean_time_constant_s = num(s, "lean_time_constant_s");
    VehicleRun run = simulate_segway(*route, ground, seg, follower, sim);
    out.ground_truth = std::move(run.ground_truth);
    out.encoders = std::move(run.encoders);
  } else {
    out.ground_truth = route->sample(rate_hz);
    out.encoders =
        encoders_from_trajectory(out.ground_truth, num(odo, "wheel_radius_m"), num(odo, "track_m"));
  }

  WheelOdometrySpec spec;
  spec.rate_hz = num(odo, "rate_hz");
  spec.radius_error_pct = num(odo, "radius_error_pct");
  spec.radius_imbalance_pct = num(odo, "radius_imbalance_pct");
  spec.track_error_pct = num(odo, "track_error_pct");
  spec.slip_noise_pct = num(odo, "slip_noise_pct");
  RandomStream odo_rng = rng.substream("platform/wheel_odometry");
  out.odometry =
      simulate_wheel_odometry(out.encoders, out.ground_truth.poses.front(), spec, odo_rng);
  return out;
}

}  // namespace sb::sim
