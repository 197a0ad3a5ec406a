#include "sim/world/pipe_targets.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/world/shapes.hpp"

namespace sb::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

Eigen::Vector2d polar2(double radius, double angle_rad) {
  return radius * Eigen::Vector2d(std::cos(angle_rad), std::sin(angle_rad));
}

// The outline of a pipe frame in x, y: the feature points, which of them get a leg, and the
// straight pipes between points (by index), each extended past both ends by `extend_m`.
struct Outline {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::string> names;
  std::vector<bool> leg;
  struct Segment {
    int a, b;
    double extend_m;
  };
  std::vector<Segment> pipes;
};

Outline outline(PipeShape shape, double a, double r) {
  Outline o;
  auto add = [&o](const Eigen::Vector2d& p, const std::string& name, bool leg) {
    o.points.push_back(p);
    o.names.push_back(name);
    o.leg.push_back(leg);
  };
  switch (shape) {
    case PipeShape::kX:
      for (int k = 0; k < 4; ++k) {
        add(polar2(0.5 * a, kPi / 4 + k * kPi / 2), "end_" + std::to_string(k + 1), true);
      }
      add(Eigen::Vector2d::Zero(), "centre", false);
      o.pipes = {{0, 2, 0.0}, {1, 3, 0.0}};
      break;
    case PipeShape::kSquare:
      for (int k = 0; k < 4; ++k) {
        add(polar2(a / std::sqrt(2.0), kPi / 4 + k * kPi / 2), "corner_" + std::to_string(k + 1),
            true);
      }
      // Each side runs a radius past the corner, so the corners are closed.
      o.pipes = {{0, 1, r}, {1, 2, r}, {2, 3, r}, {3, 0, r}};
      break;
    case PipeShape::kTriangle:
      for (int k = 0; k < 3; ++k) {
        add(polar2(a / std::sqrt(3.0), k * 2 * kPi / 3), "corner_" + std::to_string(k + 1), true);
      }
      // At a 60 deg corner the outer wall of a pipe meets the other pipe r / tan(30 deg) past it.
      o.pipes = {
          {0, 1, r * std::sqrt(3.0)}, {1, 2, r * std::sqrt(3.0)}, {2, 0, r * std::sqrt(3.0)}};
      break;
    case PipeShape::kT:
      add({0.5 * a, 0.5 * a}, "bar_end_1", true);
      add({0.5 * a, -0.5 * a}, "bar_end_2", true);
      add({0.5 * a, 0.0}, "joint", false);
      add({-0.5 * a, 0.0}, "stem_end", true);
      o.pipes = {{0, 1, 0.0}, {2, 3, 0.0}};
      break;
  }
  return o;
}

void add_box(Mesh& m, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  m.append(box_at(centre.cast<float>(), size.cast<float>()));
}

// The eight corners of a box [-hx, hx] x [-hy, hy] x [z0, z1], bottom four then top four, each
// counter-clockwise from (+x, +y).
void add_box_corners(TargetModel& t, double hx, double hy, double z0, double z1) {
  const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
  for (int level = 0; level < 2; ++level) {
    for (int k = 0; k < 4; ++k) {
      t.features.emplace_back(sx[k] * hx, sy[k] * hy, level == 0 ? z0 : z1);
      t.feature_names.push_back(std::string(level == 0 ? "bottom_" : "top_") +
                                std::to_string(k + 1));
    }
  }
}

}  // namespace

PipeShape pipe_shape(const std::string& name) {
  if (name == "x") return PipeShape::kX;
  if (name == "square") return PipeShape::kSquare;
  if (name == "triangle") return PipeShape::kTriangle;
  if (name == "t") return PipeShape::kT;
  throw std::invalid_argument("unknown pipe target shape '" + name +
                              "'; expected x, square, triangle or t");
}

const char* pipe_shape_name(PipeShape shape) {
  switch (shape) {
    case PipeShape::kX:
      return "x";
    case PipeShape::kSquare:
      return "square";
    case PipeShape::kTriangle:
      return "triangle";
    case PipeShape::kT:
      return "t";
  }
  return "";
}

Mesh pipe_mesh(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, double diameter_m,
               int segments) {
  const Eigen::Vector3d d = b_m - a_m;
  const double length = d.norm();
  require(length > 0.0 && diameter_m > 0.0, "pipe: length and diameter must be > 0");
  geom::Pose pose = geom::Pose::Identity();
  pose.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / length).toRotationMatrix();
  pose.translation() = a_m;
  Mesh out;
  out.append(cylinder(static_cast<float>(0.5 * diameter_m), static_cast<float>(length), segments),
             pose);
  return out;
}

TargetModel pipe_target(PipeShape shape, double arm_m, double pipe_diameter_m, double leg_height_m,
                        int segments) {
  require(arm_m > 0.0, "pipe target: arm_m must be > 0, got " + std::to_string(arm_m));
  require(pipe_diameter_m > 0.0 && pipe_diameter_m <= 0.25 * arm_m,
          "pipe target: pipe_diameter_m must be in (0, arm_m / 4], got " +
              std::to_string(pipe_diameter_m) + " with arm_m " + std::to_string(arm_m));
  require(leg_height_m >= 0.0,
          "pipe target: leg_height_m must be >= 0, got " + std::to_string(leg_height_m));
  const double r = 0.5 * pipe_diameter_m;
  const double axis_z = leg_height_m + r;
  const Outline o = outline(shape, arm_m, r);

  TargetModel t;
  auto at = [&](const Eigen::Vector2d& p, double z) { return Eigen::Vector3d(p.x(), p.y(), z); };
  for (const auto& s : o.pipes) {
    const Eigen::Vector2d pa = o.points[static_cast<std::size_t>(s.a)];
    const Eigen::Vector2d pb = o.points[static_cast<std::size_t>(s.b)];
    const Eigen::Vector2d u = (pb - pa).normalized();
    t.mesh.append(pipe_mesh(at(pa - s.extend_m * u, axis_z), at(pb + s.extend_m * u, axis_z),
                            pipe_diameter_m, segments));
  }
  for (std::size_t i = 0; i < o.points.size(); ++i) {
    if (leg_height_m > 0.0 && o.leg[i]) {
      t.mesh.append(
          pipe_mesh(at(o.points[i], 0.0), at(o.points[i], axis_z), pipe_diameter_m, segments));
    }
    t.features.push_back(at(o.points[i], axis_z + r));
    t.feature_names.push_back(o.names[i]);
  }
  return t;
}

double pipe_target_radius_m(PipeShape shape, double arm_m, double pipe_diameter_m) {
  const double r = 0.5 * pipe_diameter_m;
  switch (shape) {
    case PipeShape::kX:
      return 0.5 * arm_m + r;
    case PipeShape::kSquare:
    case PipeShape::kT:
      return arm_m / std::sqrt(2.0) + 2.0 * r;
    case PipeShape::kTriangle:
      return arm_m / std::sqrt(3.0) + 3.0 * r;
  }
  return 0.0;
}

TargetModel cinder_block() {
  constexpr double kShellM = 0.03;
  const double L = kCinderLengthM, W = kCinderWidthM, H = kCinderHeightM;
  TargetModel t;
  // Two face shells along the length, three webs across between them: two cores.
  for (double sy : {-1.0, 1.0}) {
    add_box(t.mesh, {0.0, sy * 0.5 * (W - kShellM), 0.5 * H}, {L, kShellM, H});
  }
  const double inner_w = W - 2 * kShellM;
  for (double x : {-0.5 * (L - kShellM), 0.0, 0.5 * (L - kShellM)}) {
    add_box(t.mesh, {x, 0.0, 0.5 * H}, {kShellM, inner_w, H});
  }
  add_box_corners(t, 0.5 * L, 0.5 * W, 0.0, H);
  return t;
}

TargetModel box_target(double length_m, double width_m, double height_m) {
  require(length_m > 0.0 && width_m > 0.0 && height_m > 0.0, "box target: sizes must be > 0");
  TargetModel t;
  add_box(t.mesh, Eigen::Vector3d::Zero(), {length_m, width_m, height_m});
  add_box_corners(t, 0.5 * length_m, 0.5 * width_m, -0.5 * height_m, 0.5 * height_m);
  return t;
}

TargetModel cylinder_target(double length_m, double diameter_m, int segments) {
  require(length_m > 0.0 && diameter_m > 0.0, "cylinder target: sizes must be > 0");
  const double r = 0.5 * diameter_m;
  TargetModel t;
  t.mesh = pipe_mesh({0.5 * length_m, 0.0, 0.0}, {-0.5 * length_m, 0.0, 0.0}, diameter_m, segments);
  for (int end = 0; end < 2; ++end) {
    const double x = end == 0 ? 0.5 * length_m : -0.5 * length_m;
    const std::string e = "end_" + std::to_string(end + 1);
    t.features.emplace_back(x, 0.0, r);
    t.feature_names.push_back(e + "_top");
    t.features.emplace_back(x, r, 0.0);
    t.feature_names.push_back(e + "_side_1");
    t.features.emplace_back(x, -r, 0.0);
    t.feature_names.push_back(e + "_side_2");
  }
  return t;
}

}  // namespace sb::sim
