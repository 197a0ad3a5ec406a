// Procedural worlds, each a scenario block with its own parameters and a seed:
//   campus       NCLT-like: buildings with windows, trees (trunk and crown), light poles, a
//                parking lot with parked cars, benches, paths on uneven grass, walking pedestrians
//   residential  KITTI-like street: road, curbs, sidewalks, houses with gable roofs and windows,
//                front fences, trees and bushes, parked cars and cars driving along the lanes
//   indoor       a corridor with rooms on both sides: floor, ceiling, walls with door openings,
//                open doors, furniture
//
// Everything random comes from RandomStream(seed) sub-streams, so one seed gives one world on any
// machine. Units: metres, seconds, radians inside (degrees nowhere here).
//
// The world block of a scenario (add_world_schema adds these keys; defaults in brackets):
//   kind: campus | residential | indoor [campus]
//   seed [1]
//   size_m [200]        campus: side of the square area; residential: street length;
//                       indoor: ignored (the building follows from indoor.room_count)
//   ground:      amplitude_m [0.1], wavelength_m [20], cell_m [0.5]
//   campus:      building_count [10], building_height_min_m [6], building_height_max_m [20],
//                tree_count [80], crown_subdivisions [3], light_pole_count [24],
//                parked_car_count [16], bench_count [12], pedestrian_count [10],
//                pedestrian_speed_mps [1.3], path_width_m [4]
//   residential: street_width_m [8], sidewalk_width_m [2], lot_width_m [18],
//                parked_car_count [12], moving_car_count [3], moving_car_speed_mps [8],
//                tree_count [24], fence_height_m [1.2]
//   indoor:      room_count [8], room_width_m [4], room_depth_m [5], corridor_width_m [2.5],
//                ceiling_height_m [3], door_width_m [1], furniture_per_room [3]
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"
#include "sim/world/height_field.hpp"
#include "sim/world/world.hpp"

namespace sb::sim {

struct GroundParams {
  double amplitude_m = 0.1;    // peak height of the smooth seeded noise (0: flat)
  double wavelength_m = 20.0;  // size of the largest bumps (two finer octaves are added)
  double cell_m = 0.5;         // height-field and ground-mesh spacing
};

struct CampusParams {
  int building_count = 10;
  double building_height_min_m = 6.0;
  double building_height_max_m = 20.0;
  int tree_count = 80;
  int crown_subdivisions = 3;  // icosphere level of each crown: 20 * 4^n triangles (1280 at 3)
  int light_pole_count = 24;   // along the path loop
  int parked_car_count = 16;   // in the parking lot east of the loop
  int bench_count = 12;        // beside the path loop
  int pedestrian_count = 10;   // actors walking along the path loop
  double pedestrian_speed_mps = 1.3;
  double path_width_m = 4.0;  // concrete paths (the loop and the east-west path)
};

struct ResidentialParams {
  double street_width_m = 8.0;  // asphalt, two lanes, along x through y = 0
  double sidewalk_width_m = 2.0;
  double lot_width_m = 18.0;  // one house per lot on each side
  int parked_car_count = 12;  // along both road edges
  int moving_car_count = 3;   // actors driving the lanes (a loop with U-turns at the ends)
  double moving_car_speed_mps = 8.0;
  int tree_count = 24;
  double fence_height_m = 1.2;  // front fences between sidewalk and lawn
};

struct IndoorParams {
  int room_count = 8;  // rooms, half on each side of the corridor
  double room_width_m = 4.0;
  double room_depth_m = 5.0;
  double corridor_width_m = 2.5;
  double ceiling_height_m = 3.0;
  double door_width_m = 1.0;
  int furniture_per_room = 3;
};

struct WorldParams {
  std::string kind = "campus";  // campus | residential | indoor
  std::uint64_t seed = 1;
  double size_m = 200.0;
  GroundParams ground;
  CampusParams campus;
  ResidentialParams residential;
  IndoorParams indoor;
};

// A moving object of a built world: its object id and where it is at time t.
struct BuiltActor {
  int object = -1;
  MotionFn motion;
};

struct BuiltWorld {
  HeightField ground;               // the ground (indoor: the flat floor), for vehicle dynamics
  std::vector<int> ground_objects;  // object ids of the ground (or floor) meshes
  std::vector<BuiltActor> actors;   // pedestrians, moving cars
  std::map<ObjectClass, int> objects_per_class;
  std::size_t triangle_count = 0;      // static and actor triangles added
  std::uint64_t geometry_hash = 0;     // FNV-1a of every placed vertex and triangle (actors at t=0)
  std::vector<Eigen::Vector2d> route;  // suggested_route(params)
  bool route_closed = false;
};

// Adds the world keys above to `world_section` (the `world:` block of a scenario).
void add_world_schema(scenario::Section& world_section);
// The typed parameters of a validated world block (as add_world_schema resolves it).
WorldParams world_params(const scenario::Value& resolved_world_block);

// Builds the world described by `params` into `world` (which may already hold objects) and
// returns what the platform needs. Throws std::invalid_argument for inconsistent parameters
// (e.g. building_height_min_m > building_height_max_m).
BuiltWorld build_world(const WorldParams& params, World& world);
BuiltWorld build_world(const scenario::Value& resolved_world_block, World& world);

// A centreline the platform can follow, in world x, y (metres): campus: the path loop (closed);
// residential: the right-hand lane from one end of the street to the other (open); indoor: the
// corridor (open). Depends on the parameters only, not on the seed.
std::vector<Eigen::Vector2d> suggested_route(const WorldParams& params, bool* closed = nullptr);

}  // namespace sb::sim
