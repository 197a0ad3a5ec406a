// The indoor world: a corridor along x through y = 0 with room_count / 2 rooms on each side.
// Walls are 0.15 m thick; each room opens onto the corridor through a door opening (2.1 m high)
// with an open door leaf, and holds tables, cabinets and chairs. The floor is a flat height field
// (class wall, as the ObjectClass enum files floors and ceilings); the ceiling a slab on top.
#include <cmath>

#include "core/random/stream.hpp"
#include "sim/world/ground.hpp"
#include "sim/world/shapes.hpp"
#include "sim/world/world_builder.hpp"

namespace sb::sim {

namespace {

constexpr float kWallM = 0.15f;
constexpr float kDoorHeightM = 2.1f;

struct Extent {
  double half_x, half_y;
};

Extent extent_of(const IndoorParams& p) {
  const int per_side = (p.room_count + 1) / 2;
  return {0.5 * per_side * p.room_width_m, 0.5 * p.corridor_width_m + p.room_depth_m};
}

// An axis-aligned wall from (x0, y0) to (x1, y1) (one of them constant), z0..z1.
Mesh wall(double x0, double y0, double x1, double y1, double z0, double z1) {
  const Eigen::Vector3f c(static_cast<float>(0.5 * (x0 + x1)), static_cast<float>(0.5 * (y0 + y1)),
                          static_cast<float>(0.5 * (z0 + z1)));
  const float lx = static_cast<float>(std::abs(x1 - x0)) + kWallM;
  const float ly = static_cast<float>(std::abs(y1 - y0)) + kWallM;
  return box_at(c, {lx, ly, static_cast<float>(z1 - z0)});
}

}  // namespace

std::vector<Eigen::Vector2d> indoor_route(const WorldParams& params) {
  const double end = extent_of(params.indoor).half_x - 1.0;
  return {Eigen::Vector2d(-end, 0.0), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(end, 0.0)};
}

void build_indoor(const WorldParams& params, World& world, BuiltWorld& out) {
  const IndoorParams& p = params.indoor;
  const Extent e = extent_of(p);
  const double h = p.ceiling_height_m, cy = 0.5 * p.corridor_width_m;
  const RandomStream root(params.seed);
  WorldBuilder b(world, out);

  GroundParams flat = params.ground;
  flat.amplitude_m = 0.0;
  out.ground =
      make_ground(flat, -e.half_x, -e.half_y, e.half_x, e.half_y, root.substream("indoor/floor"));
  b.add_ground(terrain_mesh(out.ground), "floor", ObjectClass::kWall, materials::kFloor);
  b.add_static(box_at({0.0f, 0.0f, static_cast<float>(h + 0.1)},
                      {static_cast<float>(2 * e.half_x + kWallM),
                       static_cast<float>(2 * e.half_y + kWallM), 0.2f}),
               geom::Pose::Identity(), "ceiling", ObjectClass::kWall, materials::kCeiling);

  Mesh walls;
  walls.append(wall(-e.half_x, -e.half_y, e.half_x, -e.half_y, 0, h));  // outer walls
  walls.append(wall(-e.half_x, e.half_y, e.half_x, e.half_y, 0, h));
  walls.append(wall(-e.half_x, -e.half_y, -e.half_x, e.half_y, 0, h));
  walls.append(wall(e.half_x, -e.half_y, e.half_x, e.half_y, 0, h));

  RandomStream rng = root.substream("indoor/rooms");
  const int per_side = (p.room_count + 1) / 2;
  const double half_door = 0.5 * p.door_width_m;
  int room = 0;
  for (const double side : {-1.0, 1.0}) {
    for (int k = 0; k < per_side && room < p.room_count; ++k, ++room) {
      const double x0 = -e.half_x + k * p.room_width_m, x1 = x0 + p.room_width_m;
      if (k > 0) walls.append(wall(x0, side * cy, x0, side * e.half_y, 0, h));
      // Corridor wall of this room with its door opening and the lintel above it.
      const double door_x = rng.uniform(x0 + 0.4 + half_door, x1 - 0.4 - half_door);
      const double y = side * cy;
      walls.append(wall(x0, y, door_x - half_door - 0.5 * kWallM, y, 0, h));
      walls.append(wall(door_x + half_door + 0.5 * kWallM, y, x1, y, 0, h));
      walls.append(box_at(
          {static_cast<float>(door_x), static_cast<float>(y),
           static_cast<float>(0.5 * (kDoorHeightM + h))},
          {static_cast<float>(p.door_width_m), kWallM, static_cast<float>(h - kDoorHeightM)}));
      // The door leaf, hinged at the opening's -x edge, swung open into the room.
      const double swing = rng.uniform(1.0, 1.6);
      const geom::Pose hinge =
          yaw_pose(door_x - half_door, y + side * 0.5 * kWallM, 0.0, side * swing);
      b.add_static(box_at({static_cast<float>(half_door), 0.0f, 0.5f * 2.05f},
                          {static_cast<float>(p.door_width_m - 0.05), 0.04f, 2.05f}),
                   hinge, "door " + std::to_string(room), ObjectClass::kWall, materials::kWood);
      // Furniture away from the door swing (the first 1.2 m of the room).
      const double ry0 = cy + 1.2 + 0.5, ry1 = e.half_y - 0.6;
      for (int f = 0; f < p.furniture_per_room; ++f) {
        const double fx = rng.uniform(x0 + 0.8, x1 - 0.8),
                     fy = side * rng.uniform(ry0, std::max(ry0, ry1));
        const double yaw = rng.uniform(0.0, geom::kPi);
        const std::string name = "room " + std::to_string(room) + " furniture " + std::to_string(f);
        Mesh m;
        switch (rng.uniform_index(3)) {
          case 0:  // table: top and four legs
            m.append(box_at({0.0f, 0.0f, 0.73f}, {1.2f, 0.7f, 0.04f}));
            for (const float lx : {-0.55f, 0.55f}) {
              for (const float ly : {-0.3f, 0.3f})
                m.append(box_at({lx, ly, 0.355f}, {0.05f, 0.05f, 0.71f}));
            }
            break;
          case 1:  // cabinet
            m = box(0.8f, 0.45f, static_cast<float>(rng.uniform(0.8, 2.0)));
            break;
          default:  // chair: seat, back, one pedestal
            m.append(box_at({0.0f, 0.0f, 0.46f}, {0.45f, 0.45f, 0.04f}));
            m.append(box_at({-0.2f, 0.0f, 0.72f}, {0.04f, 0.45f, 0.5f}));
            m.append(box(0.06f, 0.06f, 0.44f));
            break;
        }
        b.add_static(m, yaw_pose(fx, fy, 0.0, yaw), name, ObjectClass::kFurniture,
                     materials::kFurniture);
      }
    }
  }
  b.add_static(walls, geom::Pose::Identity(), "walls", ObjectClass::kWall, materials::kIndoorWall);
}

}  // namespace sb::sim
