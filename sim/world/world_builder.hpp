// What the procedural worlds share: the materials they paint objects with, and a builder that
// adds objects to a World while counting them and hashing their geometry (the fingerprint that
// tells whether a seed reproduces its world).
#pragma once

#include <cstdint>
#include <string>

#include "sim/world/procedural.hpp"
#include "sim/world/world.hpp"

namespace sb::sim {

// Near-infrared (905 nm) reflectances, assumed from published LIDAR intensity studies and
// typical values, not measured: dark asphalt ~0.1, grass 0.2-0.3 (chlorophyll reflects NIR but
// the blades are sparse), concrete 0.3-0.4, foliage ~0.45 (strong NIR plateau), painted plaster
// ~0.7. `specular` is the mirror-like fraction: glass and car paint are mostly specular, so they
// return little at oblique incidence.
namespace materials {
inline constexpr Material kAsphalt{0.10f, 0.02f};
inline constexpr Material kGrass{0.25f, 0.0f};
inline constexpr Material kConcrete{0.35f, 0.02f};
inline constexpr Material kFacade{0.35f, 0.05f};   // brick and concrete walls
inline constexpr Material kPlaster{0.60f, 0.05f};  // house walls
inline constexpr Material kGlass{0.08f, 0.90f};
inline constexpr Material kBark{0.25f, 0.0f};
inline constexpr Material kFoliage{0.45f, 0.0f};
inline constexpr Material kPaintedMetal{0.30f, 0.30f};  // poles
inline constexpr Material kCarPaint{0.40f, 0.50f};
inline constexpr Material kClothing{0.30f, 0.0f};
inline constexpr Material kWood{0.30f, 0.05f};  // benches, fences, doors
inline constexpr Material kIndoorWall{0.70f, 0.05f};
inline constexpr Material kFloor{0.40f, 0.10f};
inline constexpr Material kCeiling{0.75f, 0.02f};
inline constexpr Material kFurniture{0.45f, 0.10f};
}  // namespace materials

class WorldBuilder {
 public:
  WorldBuilder(World& world, BuiltWorld& out) : world_(world), out_(out) {}

  int add_static(const Mesh& mesh, const geom::Pose& pose, const std::string& name, ObjectClass cls,
                 const Material& material);
  int add_actor(const Mesh& mesh, MotionFn motion, const std::string& name, ObjectClass cls,
                const Material& material);
  // A ground mesh: added as static and recorded in BuiltWorld::ground_objects.
  int add_ground(const Mesh& mesh, const std::string& name, ObjectClass cls,
                 const Material& material);

 private:
  void hash(const Mesh& mesh, const geom::Pose& pose);
  World& world_;
  BuiltWorld& out_;
};

// A pose: yaw (radians, about +z) and a position.
geom::Pose yaw_pose(double x_m, double y_m, double z_m, double yaw_rad);

// The three worlds (campus.cpp, residential.cpp, indoor.cpp).
void build_campus(const WorldParams& params, World& world, BuiltWorld& out);
void build_residential(const WorldParams& params, World& world, BuiltWorld& out);
void build_indoor(const WorldParams& params, World& world, BuiltWorld& out);
std::vector<Eigen::Vector2d> campus_route(const WorldParams& params);
std::vector<Eigen::Vector2d> residential_route(const WorldParams& params);
std::vector<Eigen::Vector2d> indoor_route(const WorldParams& params);

}  // namespace sb::sim
