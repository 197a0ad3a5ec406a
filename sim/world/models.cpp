#include "sim/world/models.hpp"

#include <stdexcept>

#include "sim/world/mesh_io.hpp"
#include "sim/world/shapes.hpp"

namespace sb::sim::models {

namespace {

geom::Pose at(double x, double y, double z) {
  geom::Pose p = geom::Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

// A wheel: a cylinder with its axis along y, centred at (x, y, z).
geom::Pose wheel_pose(double x, double y, double z) {
  geom::Pose p = at(x, y - 0.11, z);
  p.linear() = Eigen::AngleAxisd(-geom::kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return p;
}

}  // namespace

Mesh car() {
  Mesh m;
  m.append(box_at({0.0f, 0.0f, 0.7f}, {4.5f, 1.8f, 0.75f}));    // body, 0.325..1.075 m
  m.append(box_at({-0.3f, 0.0f, 1.29f}, {2.4f, 1.6f, 0.43f}));  // cabin up to 1.5 m
  const Mesh wheel = cylinder(0.33f, 0.22f, 16);
  for (const double x : {-1.4, 1.4}) {
    for (const double y : {-0.8, 0.8}) m.append(wheel, wheel_pose(x, y, 0.33));
  }
  return m;
}

Mesh bench() {
  Mesh m;
  m.append(box_at({0.0f, 0.0f, 0.43f}, {0.45f, 1.8f, 0.05f}));    // seat
  m.append(box_at({-0.22f, 0.0f, 0.68f}, {0.05f, 1.8f, 0.35f}));  // backrest
  for (const float x : {-0.18f, 0.18f}) {
    for (const float y : {-0.8f, 0.8f}) m.append(box_at({x, y, 0.2025f}, {0.05f, 0.05f, 0.405f}));
  }
  return m;
}

Mesh pedestrian() {
  Mesh m;
  for (const double y : {-0.1, 0.1}) m.append(frustum(0.075f, 0.065f, 0.85f, 8), at(0, y, 0));
  m.append(box_at({0.0f, 0.0f, 1.15f}, {0.25f, 0.42f, 0.6f}));  // torso 0.85..1.45 m
  for (const double y : {-0.26, 0.26}) m.append(frustum(0.045f, 0.05f, 0.6f, 8), at(0, y, 0.83));
  m.append(icosphere(0.11f, 1), at(0, 0, 1.6));              // head up to 1.71 m
  m.append(box_at({0.0f, 0.0f, 1.5f}, {0.1f, 0.1f, 0.1f}));  // neck
  m.append(cone(0.12f, 0.04f, 8), at(0, 0, 1.71));           // hair, to 1.75 m
  return m;
}

Mesh tree_trunk() { return frustum(0.18f, 0.12f, 3.0f, 12); }

Mesh tree_crown() {
  Mesh m;
  m.append(icosphere(2.5f, 2), at(0, 0, 2.5));
  return m;
}

Mesh light_pole() {
  Mesh m = cylinder(0.08f, 6.0f, 12);
  m.append(box_at({0.75f, 0.0f, 5.95f}, {1.5f, 0.06f, 0.06f}));  // arm
  m.append(box_at({1.4f, 0.0f, 5.85f}, {0.5f, 0.25f, 0.12f}));   // lamp head
  return m;
}

const std::vector<std::string>& model_names() {
  static const std::vector<std::string> kNames = {"car",        "bench",      "pedestrian",
                                                  "tree_trunk", "tree_crown", "light_pole"};
  return kNames;
}

Mesh model(const std::string& name) {
  if (name == "car") return car();
  if (name == "bench") return bench();
  if (name == "pedestrian") return pedestrian();
  if (name == "tree_trunk") return tree_trunk();
  if (name == "tree_crown") return tree_crown();
  if (name == "light_pole") return light_pole();
  throw std::invalid_argument("unknown model mesh '" + name + "'");
}

void write_model_meshes(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const auto& name : model_names()) {
    save_obj(model(name), dir / (name + ".obj"),
             "statebench models::" + name +
                 "(), metres, z up, front +x; written by "
                 "write_model_meshes (sim/world/models.hpp)");
  }
}

}  // namespace sb::sim::models
