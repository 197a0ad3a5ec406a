#include "sim/world/world_builder.hpp"

#include <cstring>

namespace sb::sim {

namespace {

constexpr std::uint64_t kFnvPrime = 1099511628211ull;

std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * kFnvPrime;
  return h;
}

}  // namespace

geom::Pose yaw_pose(double x_m, double y_m, double z_m, double yaw_rad) {
  geom::Pose p = geom::Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return p;
}

void WorldBuilder::hash(const Mesh& mesh, const geom::Pose& pose) {
  if (out_.geometry_hash == 0) out_.geometry_hash = 14695981039346656037ull;
  const Eigen::Matrix3f R = pose.linear().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3f p = R * v + t;
    out_.geometry_hash = fnv(out_.geometry_hash, p.data(), 3 * sizeof(float));
  }
  for (const auto& tri : mesh.triangles) {
    out_.geometry_hash = fnv(out_.geometry_hash, tri.data(), 3 * sizeof(int));
  }
  out_.triangle_count += mesh.triangles.size();
}

int WorldBuilder::add_static(const Mesh& mesh, const geom::Pose& pose, const std::string& name,
                             ObjectClass cls, const Material& material) {
  hash(mesh, pose);
  ++out_.objects_per_class[cls];
  return world_.add_static(mesh, pose, ObjectInfo{name, cls, material});
}

int WorldBuilder::add_actor(const Mesh& mesh, MotionFn motion, const std::string& name,
                            ObjectClass cls, const Material& material) {
  hash(mesh, motion(0.0));
  ++out_.objects_per_class[cls];
  const int id = world_.add_actor(mesh, motion, ObjectInfo{name, cls, material});
  out_.actors.push_back(BuiltActor{id, std::move(motion)});
  return id;
}

int WorldBuilder::add_ground(const Mesh& mesh, const std::string& name, ObjectClass cls,
                             const Material& material) {
  const int id = add_static(mesh, geom::Pose::Identity(), name, cls, material);
  out_.ground_objects.push_back(id);
  return id;
}

}  // namespace sb::sim
