#include "sim/platform/inspection_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.hpp"

namespace sb::sim {

namespace {

using scenario::Section;
using scenario::Value;

// A pass must keep this far from its target for the heading towards it to stay defined.
constexpr double kMinTargetClearanceM = 0.1;

geom::Pose level_pose(const Eigen::Vector2d& xy, double z, double yaw) {
  geom::Pose p = geom::Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(xy.x(), xy.y(), z);
  return p;
}

void check_path(const InspectionPathParams& path) {
  if (!(path.depth_period_s > 0.0) || !(path.depth_amplitude_m >= 0.0)) {
    throw std::invalid_argument(
        "inspection path: depth_period_s must be > 0 and "
        "depth_amplitude_m >= 0");
  }
  if (path.kind == InspectionKind::Orbit && !(path.orbit_radius_m > 0.0)) {
    throw std::invalid_argument("inspection orbit: radius_m must be > 0");
  }
  if (path.kind == InspectionKind::Pass) {
    if (!(path.pass_speed_mps > 0.0)) {
      throw std::invalid_argument("inspection pass: speed_mps must be > 0");
    }
    if ((path.pass_end_m - path.pass_start_m).norm() < 1e-6) {
      throw std::invalid_argument("inspection pass: start_m and end_m coincide");
    }
  }
}

// Distance from q to the segment a-b.
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& q) {
  const Eigen::Vector2d d = b - a;
  const double s = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + s * d - q).norm();
}

// The origin of v, or of `fallback` when v came from a default (no line).
InputError error_at(const Value& v, const Value& fallback, const std::string& message) {
  const scenario::Origin& o = v.origin().line > 0 ? v.origin() : fallback.origin();
  return InputError::at_line(o.file, o.line, o.column, message);
}

Eigen::Vector2d point_of(const Value& block, const std::string& key, const std::string& where,
                         const Value& fallback) {
  const Value& v = block.at(key);
  const std::vector<double> xy = v.as_doubles();
  if (xy.size() != 2) {
    throw error_at(v, fallback,
                   "'" + where + "." + key + "' must be two numbers [x, y] (metres), got " +
                       std::to_string(xy.size()));
  }
  return {xy[0], xy[1]};
}

}  // namespace

double inspection_height_m(const InspectionPathParams& path) {
  return path.surface_z_m - path.depth_m;
}

double inspection_height_m(const InspectionPathParams& path, double t_s) {
  return inspection_height_m(path) -
         path.depth_amplitude_m * std::sin(2.0 * geom::kPi * t_s / path.depth_period_s);
}

geom::Pose inspection_reference(const InspectionPathParams& path, double t_s) {
  check_path(path);
  const double t = std::max(t_s, 0.0);
  const double z = inspection_height_m(path, t);
  switch (path.kind) {
    case InspectionKind::Orbit: {
      const double a = path.orbit_start_angle_rad + path.orbit_angular_speed_rad_s * t;
      const Eigen::Vector2d p =
          path.orbit_centre_m + path.orbit_radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
      return level_pose(p, z, a + geom::kPi);
    }
    case InspectionKind::Pass: {
      const Eigen::Vector2d d = path.pass_end_m - path.pass_start_m;
      const double s = std::min(path.pass_speed_mps * t, d.norm());
      const Eigen::Vector2d p = path.pass_start_m + s * d.normalized();
      Eigen::Vector2d look = d;
      if (path.pass_facing == PassFacing::Target && (path.pass_target_m - p).norm() > 1e-9) {
        look = path.pass_target_m - p;
      }
      return level_pose(p, z, std::atan2(look.y(), look.x()));
    }
    case InspectionKind::Hover:
      break;
  }
  return level_pose(path.hover_point_m, z, path.hover_heading_rad);
}

double inspection_duration_s(const InspectionPathParams& path) {
  check_path(path);
  switch (path.kind) {
    case InspectionKind::Orbit:
      return std::abs(path.orbit_angular_speed_rad_s) > 0.0
                 ? 2.0 * geom::kPi / std::abs(path.orbit_angular_speed_rad_s)
                 : 0.0;
    case InspectionKind::Pass:
      return (path.pass_end_m - path.pass_start_m).norm() / path.pass_speed_mps;
    case InspectionKind::Hover:
      break;
  }
  return 0.0;
}

void add_inspection_schema(Section& s) {
  s.add_choice("kind", {"orbit", "pass", "hover"}, "hover",
               "orbit: circle facing the centre; pass: straight line A to B; hover: hold a point");
  s.add_float("depth_m", 2.0, "m", "vehicle depth below the surface").range(0.0, 11000.0);
  s.add_float("depth_amplitude_m", 0.0, "m", "amplitude of a sinusoidal bob about depth_m")
      .range(0.0, 1000.0);
  s.add_float("depth_period_s", 20.0, "s", "period of the bob").range(0.1, 1e6);
  s.add_float("surface_z_m", 0.0, "m", "world z of the water surface").range(-1e4, 1e4);

  Section& orbit = s.add_section("orbit", "kind orbit");
  orbit.add_float_list("centre_m", {0.0, 0.0}, "m", "world [x, y] of the orbit centre")
      .length(2, 2);
  orbit.add_float("radius_m", 3.0, "m", "orbit radius").range(0.1, 1000.0);
  orbit.add_float("angular_speed_deg_s", 6.0, "deg_s", "signed, positive counter-clockwise")
      .range(-90.0, 90.0);
  orbit.add_float("start_angle_deg", -90.0, "deg", "bearing from the centre at t = 0, from east")
      .range(-360.0, 360.0);

  Section& pass = s.add_section("pass", "kind pass");
  pass.add_float_list("start_m", {-5.0, -3.0}, "m", "world [x, y] of the start A").length(2, 2);
  pass.add_float_list("end_m", {5.0, -3.0}, "m", "world [x, y] of the end B").length(2, 2);
  pass.add_float("speed_mps", 0.25, "mps", "speed along the line").range(0.01, 5.0);
  pass.add_choice("facing", {"along", "target"}, "along",
                  "along: bow along A to B; target: bow towards target_m");
  pass.add_float_list("target_m", {0.0, 0.0}, "m", "world [x, y] looked at (facing target)")
      .length(2, 2);

  Section& hover = s.add_section("hover", "kind hover");
  hover.add_float_list("point_m", {0.0, -3.0}, "m", "world [x, y] held").length(2, 2);
  hover.add_float("heading_deg", 90.0, "deg", "yaw held, counter-clockwise from east")
      .range(-360.0, 360.0);
}

InspectionPathParams inspection_params(const Value& b, const std::string& key_path) {
  InspectionPathParams p;
  const std::string kind = b.at("kind").as_string();
  p.kind = kind == "orbit"  ? InspectionKind::Orbit
           : kind == "pass" ? InspectionKind::Pass
                            : InspectionKind::Hover;
  p.depth_m = b.at("depth_m").as_double();
  p.depth_amplitude_m = b.at("depth_amplitude_m").as_double();
  p.depth_period_s = b.at("depth_period_s").as_double();
  p.surface_z_m = b.at("surface_z_m").as_double();

  const Value& orbit = b.at("orbit");
  p.orbit_centre_m = point_of(orbit, "centre_m", key_path + ".orbit", b);
  p.orbit_radius_m = orbit.at("radius_m").as_double();
  p.orbit_angular_speed_rad_s = geom::deg2rad(orbit.at("angular_speed_deg_s").as_double());
  p.orbit_start_angle_rad = geom::deg2rad(orbit.at("start_angle_deg").as_double());

  const Value& pass = b.at("pass");
  p.pass_start_m = point_of(pass, "start_m", key_path + ".pass", b);
  p.pass_end_m = point_of(pass, "end_m", key_path + ".pass", b);
  p.pass_speed_mps = pass.at("speed_mps").as_double();
  p.pass_facing =
      pass.at("facing").as_string() == "target" ? PassFacing::Target : PassFacing::Along;
  p.pass_target_m = point_of(pass, "target_m", key_path + ".pass", b);

  const Value& hover = b.at("hover");
  p.hover_point_m = point_of(hover, "point_m", key_path + ".hover", b);
  p.hover_heading_rad = geom::deg2rad(hover.at("heading_deg").as_double());

  if (p.kind == InspectionKind::Pass) {
    if ((p.pass_end_m - p.pass_start_m).norm() < 1e-3) {
      throw error_at(pass.at("end_m"), b,
                     "'" + key_path +
                         ".pass.end_m' coincides with start_m: a pass needs two distinct "
                         "points; use kind hover to hold one point");
    }
    if (p.pass_facing == PassFacing::Target &&
        segment_distance(p.pass_start_m, p.pass_end_m, p.pass_target_m) < kMinTargetClearanceM) {
      throw error_at(
          pass.at("target_m"), b,
          "'" + key_path +
              ".pass.target_m' lies on the pass (closer than 0.1 m to the line "
              "from start_m to end_m): the heading towards it is undefined there; move the "
              "line past the target");
    }
  }
  return p;
}

}  // namespace sb::sim
