#include "sim/world/procedural.hpp"

#include <stdexcept>

#include "sim/world/world_builder.hpp"

namespace sb::sim {

void add_world_schema(scenario::Section& w) {
  const WorldParams d;
  w.add_choice("kind", {"campus", "residential", "indoor"}, d.kind, "which procedural world");
  w.add_int("seed", static_cast<std::int64_t>(d.seed), "seed of every random choice of the world")
      .range(0, 9.0e15);
  w.add_float("size_m", d.size_m, "m",
              "campus: side of the square area; residential: street length; indoor: ignored")
      .range(40.0, 2000.0);
  scenario::Section& g = w.add_section("ground", "uneven ground (smooth seeded noise)");
  g.add_float("amplitude_m", d.ground.amplitude_m, "m", "peak ground height, 0 = flat")
      .range(0.0, 2.0);
  g.add_float("wavelength_m", d.ground.wavelength_m, "m", "size of the largest bumps")
      .range(1.0, 500.0);
  g.add_float("cell_m", d.ground.cell_m, "m", "height-field and ground-mesh spacing")
      .range(0.1, 10.0);

  const CampusParams c;
  scenario::Section& cs = w.add_section("campus", "NCLT-like campus (kind: campus)");
  cs.add_int("building_count", c.building_count, "buildings").range(0, 200);
  cs.add_float("building_height_min_m", c.building_height_min_m, "m", "lowest building")
      .range(2.0, 200.0);
  cs.add_float("building_height_max_m", c.building_height_max_m, "m", "highest building")
      .range(2.0, 200.0);
  cs.add_int("tree_count", c.tree_count, "trees (trunk and crown)").range(0, 5000);
  cs.add_int("crown_subdivisions", c.crown_subdivisions,
             "icosphere level of a crown: 20 * 4^n triangles")
      .range(0, 5);
  cs.add_int("light_pole_count", c.light_pole_count, "street lights along the path loop")
      .range(0, 1000);
  cs.add_int("parked_car_count", c.parked_car_count, "cars in the parking lot").range(0, 500);
  cs.add_int("bench_count", c.bench_count, "benches beside the path loop").range(0, 1000);
  cs.add_int("pedestrian_count", c.pedestrian_count, "people walking the path loop").range(0, 500);
  cs.add_float("pedestrian_speed_mps", c.pedestrian_speed_mps, "mps", "walking speed")
      .range(0.0, 5.0);
  cs.add_float("path_width_m", c.path_width_m, "m", "width of the concrete paths").range(1.0, 20.0);

  const ResidentialParams r;
  scenario::Section& rs =
      w.add_section("residential", "KITTI-like residential street (kind: residential)");
  rs.add_float("street_width_m", r.street_width_m, "m", "road width, two lanes").range(4.0, 30.0);
  rs.add_float("sidewalk_width_m", r.sidewalk_width_m, "m", "sidewalk on each side")
      .range(0.5, 10.0);
  rs.add_float("lot_width_m", r.lot_width_m, "m", "frontage of one house").range(8.0, 100.0);
  rs.add_int("parked_car_count", r.parked_car_count, "cars along the road edges").range(0, 500);
  rs.add_int("moving_car_count", r.moving_car_count, "cars driving the lanes").range(0, 50);
  rs.add_float("moving_car_speed_mps", r.moving_car_speed_mps, "mps", "their speed")
      .range(0.0, 40.0);
  rs.add_int("tree_count", r.tree_count, "trees on the lawns").range(0, 2000);
  rs.add_float("fence_height_m", r.fence_height_m, "m", "front fences, 0 = none").range(0.0, 3.0);

  const IndoorParams i;
  scenario::Section& is = w.add_section("indoor", "corridor with rooms (kind: indoor)");
  is.add_int("room_count", i.room_count, "rooms, half on each side").range(2, 200);
  is.add_float("room_width_m", i.room_width_m, "m", "along the corridor").range(2.0, 30.0);
  is.add_float("room_depth_m", i.room_depth_m, "m", "away from the corridor").range(2.0, 30.0);
  is.add_float("corridor_width_m", i.corridor_width_m, "m", "corridor width").range(1.0, 10.0);
  is.add_float("ceiling_height_m", i.ceiling_height_m, "m", "floor to ceiling").range(2.2, 10.0);
  is.add_float("door_width_m", i.door_width_m, "m", "door openings").range(0.6, 3.0);
  is.add_int("furniture_per_room", i.furniture_per_room, "tables, cabinets, chairs").range(0, 20);
}

WorldParams world_params(const scenario::Value& v) {
  WorldParams p;
  p.kind = v.at("kind").as_string();
  p.seed = static_cast<std::uint64_t>(v.at("seed").as_int());
  p.size_m = v.at("size_m").as_double();
  const auto& g = v.at("ground");
  p.ground.amplitude_m = g.at("amplitude_m").as_double();
  p.ground.wavelength_m = g.at("wavelength_m").as_double();
  p.ground.cell_m = g.at("cell_m").as_double();
  const auto& c = v.at("campus");
  const auto as_int = [](const scenario::Value& s, const char* key) {
    return static_cast<int>(s.at(key).as_int());
  };
  p.campus.building_count = as_int(c, "building_count");
  p.campus.building_height_min_m = c.at("building_height_min_m").as_double();
  p.campus.building_height_max_m = c.at("building_height_max_m").as_double();
  p.campus.tree_count = as_int(c, "tree_count");
  p.campus.crown_subdivisions = as_int(c, "crown_subdivisions");
  p.campus.light_pole_count = as_int(c, "light_pole_count");
  p.campus.parked_car_count = as_int(c, "parked_car_count");
  p.campus.bench_count = as_int(c, "bench_count");
  p.campus.pedestrian_count = as_int(c, "pedestrian_count");
  p.campus.pedestrian_speed_mps = c.at("pedestrian_speed_mps").as_double();
  p.campus.path_width_m = c.at("path_width_m").as_double();
  const auto& r = v.at("residential");
  p.residential.street_width_m = r.at("street_width_m").as_double();
  p.residential.sidewalk_width_m = r.at("sidewalk_width_m").as_double();
  p.residential.lot_width_m = r.at("lot_width_m").as_double();
  p.residential.parked_car_count = as_int(r, "parked_car_count");
  p.residential.moving_car_count = as_int(r, "moving_car_count");
  p.residential.moving_car_speed_mps = r.at("moving_car_speed_mps").as_double();
  p.residential.tree_count = as_int(r, "tree_count");
  p.residential.fence_height_m = r.at("fence_height_m").as_double();
  const auto& i = v.at("indoor");
  p.indoor.room_count = as_int(i, "room_count");
  p.indoor.room_width_m = i.at("room_width_m").as_double();
  p.indoor.room_depth_m = i.at("room_depth_m").as_double();
  p.indoor.corridor_width_m = i.at("corridor_width_m").as_double();
  p.indoor.ceiling_height_m = i.at("ceiling_height_m").as_double();
  p.indoor.door_width_m = i.at("door_width_m").as_double();
  p.indoor.furniture_per_room = as_int(i, "furniture_per_room");
  return p;
}

BuiltWorld build_world(const WorldParams& params, World& world) {
  BuiltWorld out;
  if (params.kind == "campus") {
    build_campus(params, world, out);
  } else if (params.kind == "residential") {
    build_residential(params, world, out);
  } else if (params.kind == "indoor") {
    build_indoor(params, world, out);
  } else {
    throw std::invalid_argument("unknown world kind '" + params.kind +
                                "'; expected campus, residential or indoor");
  }
  out.route = suggested_route(params, &out.route_closed);
  return out;
}

BuiltWorld build_world(const scenario::Value& resolved_world_block, World& world) {
  return build_world(world_params(resolved_world_block), world);
}

std::vector<Eigen::Vector2d> suggested_route(const WorldParams& params, bool* closed) {
  if (closed) *closed = params.kind == "campus";
  if (params.kind == "campus") return campus_route(params);
  if (params.kind == "residential") return residential_route(params);
  if (params.kind == "indoor") return indoor_route(params);
  throw std::invalid_argument("unknown world kind '" + params.kind + "'");
}

}  // namespace sb::sim
