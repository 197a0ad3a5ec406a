#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/random/stream.hpp"
#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"
#include "sim/world/procedural.hpp"

namespace sb::sim {
namespace {

WorldParams small(const std::string& kind, std::uint64_t seed) {
  WorldParams p;
  p.kind = kind;
  p.seed = seed;
  p.size_m = 80.0;
  p.ground.cell_m = 1.0;
  p.campus.tree_count = 15;
  p.campus.crown_subdivisions = 1;
  return p;
}

TEST(SimWorldProcedural, DefaultCampusIsLargeAndBuildsFast) {
  World world(WorldOptions{0});
  const BuiltWorld built = build_world(WorldParams{}, world);
  EXPECT_GE(world.triangle_count(), 200000u);
  EXPECT_EQ(built.triangle_count, world.triangle_count());
  world.prepare(0.0, 0.1);
  EXPECT_LT(world.static_build_s(), 1.0);
  const CampusParams c;
  EXPECT_EQ(built.objects_per_class.at(ObjectClass::kPedestrian), c.pedestrian_count);
  EXPECT_EQ(built.objects_per_class.at(ObjectClass::kPole), c.light_pole_count);
  EXPECT_EQ(built.objects_per_class.at(ObjectClass::kCar), c.parked_car_count);
  EXPECT_EQ(built.objects_per_class.at(ObjectClass::kTrunk), c.tree_count);
  EXPECT_EQ(built.objects_per_class.at(ObjectClass::kVegetation), c.tree_count);
  EXPECT_EQ(built.objects_per_class.at(ObjectClass::kBuilding), 2 * c.building_count);
  EXPECT_EQ(built.ground_objects.size(), 3u);
  EXPECT_TRUE(built.route_closed);
  EXPECT_GT(built.route.size(), 8u);
}

TEST(SimWorldProcedural, SameSeedSameWorldOtherSeedOther) {
  for (const std::string kind : {"campus", "residential", "indoor"}) {
    World a, b, c;
    const BuiltWorld wa = build_world(small(kind, 7), a);
    const BuiltWorld wb = build_world(small(kind, 7), b);
    const BuiltWorld wc = build_world(small(kind, 8), c);
    EXPECT_EQ(wa.triangle_count, wb.triangle_count) << kind;
    EXPECT_EQ(wa.geometry_hash, wb.geometry_hash) << kind;
    EXPECT_EQ(a.object_count(), b.object_count()) << kind;
    EXPECT_NE(wa.geometry_hash, wc.geometry_hash) << kind;
    EXPECT_EQ(wa.ground.z_m, wb.ground.z_m) << kind;
  }
}

TEST(SimWorldProcedural, RayDownHitsTheGroundAtTheHeightFieldHeight) {
  for (const std::string kind : {"campus", "residential"}) {
    World world(WorldOptions{1});
    WorldParams p = small(kind, 3);
    p.ground.amplitude_m = 0.3;
    p.ground.wavelength_m = 15.0;
    const BuiltWorld built = build_world(p, world);
    world.prepare(0.0, 0.1);
    const HeightField& hf = built.ground;
    float lo = 1e9f, hi = -1e9f;
    for (float z : hf.z_m) lo = std::min(lo, z), hi = std::max(hi, z);
    EXPECT_GT(hi - lo, 0.1f) << kind << ": the ground is uneven";
    EXPECT_LE(std::max(hi, -lo), 0.3f + 1e-6f);

    RandomStream rng(11);
    const double x1 = hf.x0_m + (hf.nx - 1) * hf.cell_m, y1 = hf.y0_m + (hf.ny - 1) * hf.cell_m;
    const int n = 500;
    std::vector<Eigen::Vector3f> o(n), d(n, Eigen::Vector3f(0, 0, -1));
    std::vector<double> t(n, 0.0);
    for (auto& q : o) {
      q = Eigen::Vector3f(static_cast<float>(rng.uniform(hf.x0_m, x1)),
                          static_cast<float>(rng.uniform(hf.y0_m, y1)), 100.0f);
    }
    std::vector<RayHit> hits(n);
    world.intersect(o.data(), d.data(), t.data(), n, 0.0f, 200.0f, hits.data());
    int on_ground = 0;
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(hits[i].hit()) << kind << " " << i;
      const bool ground = std::find(built.ground_objects.begin(), built.ground_objects.end(),
                                    hits[i].object) != built.ground_objects.end();
      if (!ground) continue;  // under a tree, roof, car, ...
      ++on_ground;
      EXPECT_NEAR(100.0f - hits[i].range_m, hf.at(o[i].x(), o[i].y()), 0.01f) << kind << " " << i;
      EXPECT_EQ(world.object(hits[i].object).object_class, ObjectClass::kGround);
    }
    EXPECT_GT(on_ground, n / 2) << kind;
  }
}

TEST(SimWorldProcedural, PedestriansAndCarsMove) {
  for (const std::string kind : {"campus", "residential"}) {
    World world(WorldOptions{1});
    const BuiltWorld built = build_world(small(kind, 5), world);
    ASSERT_FALSE(built.actors.empty()) << kind;
    world.prepare(0.0, 2.0);
    const double speed = kind == "campus" ? 0.8 * 1.3 : 0.9 * 8.0;
    for (const auto& actor : built.actors) {
      const Eigen::Vector3d p0 = actor.motion(0.0).translation();
      const Eigen::Vector3d p2 = actor.motion(2.0).translation();
      EXPECT_GT((p2 - p0).head<2>().norm(), 0.9 * 2.0 * speed) << kind;
      // A ray down onto the actor's head at t = 0 hits it; at t = 2 s it no longer does.
      const Eigen::Vector3f o = (p0 + Eigen::Vector3d(0, 0, 30)).cast<float>();
      const Eigen::Vector3f d(0, 0, -1);
      RayHit h0, h2;
      const double t0 = 0.0, t2 = 2.0;
      world.intersect(&o, &d, &t0, 1, 0.0f, 100.0f, &h0);
      world.intersect(&o, &d, &t2, 1, 0.0f, 100.0f, &h2);
      EXPECT_EQ(h0.object, actor.object) << kind;
      EXPECT_NE(h2.object, actor.object) << kind;
    }
  }
}

TEST(SimWorldProcedural, IndoorHasRoomsFloorAndCeiling) {
  World world(WorldOptions{1});
  const BuiltWorld built = build_world(small("indoor", 2), world);
  world.prepare(0.0, 0.1);
  const IndoorParams ip;
  EXPECT_EQ(built.objects_per_class.at(ObjectClass::kFurniture),
            ip.room_count * ip.furniture_per_room);
  // From the corridor: the floor 1.5 m down, the ceiling 1.5 m up, the corridor walls to the sides.
  const Eigen::Vector3f o(0, 0, 1.5f);
  const Eigen::Vector3f dirs[3] = {{0, 0, -1}, {0, 0, 1}, {0, 1, 0}};
  const double t = 0.0;
  RayHit h[3];
  for (int i = 0; i < 3; ++i) world.intersect(&o, &dirs[i], &t, 1, 0.0f, 100.0f, &h[i]);
  EXPECT_NEAR(h[0].range_m, 1.5f, 1e-4f);
  EXPECT_EQ(h[0].object, built.ground_objects.at(0));
  EXPECT_NEAR(h[1].range_m, 1.5f, 1e-4f);
  ASSERT_TRUE(h[2].hit());
  EXPECT_EQ(world.object(h[2].object).object_class, ObjectClass::kWall);
  EXPECT_LE(h[2].range_m, ip.corridor_width_m / 2 + ip.room_depth_m + 0.1);
  EXPECT_FALSE(built.route_closed);
}

scenario::Section schema() {
  scenario::Section top;
  add_world_schema(top.add_section("world", "the world"));
  return top;
}

TEST(SimWorldProcedural, SchemaResolvesDefaultsAndRejectsATypo) {
  const scenario::Value v = scenario::validate(
      scenario::parse_yaml("world:\n  kind: residential\n  seed: 4\n  residential:\n"
                           "    moving_car_count: 5\n",
                           "w.yaml"),
      schema());
  const WorldParams p = world_params(v.at("world"));
  EXPECT_EQ(p.kind, "residential");
  EXPECT_EQ(p.seed, 4u);
  EXPECT_EQ(p.residential.moving_car_count, 5);
  EXPECT_DOUBLE_EQ(p.residential.street_width_m, ResidentialParams{}.street_width_m);
  EXPECT_EQ(p.campus.tree_count, CampusParams{}.tree_count);
  EXPECT_DOUBLE_EQ(p.ground.cell_m, GroundParams{}.cell_m);

  try {
    scenario::validate(
        scenario::parse_yaml("world:\n  kind: campus\n  campus:\n    tre_count: 3\n", "w.yaml"),
        schema());
    FAIL() << "a typo was accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("w.yaml:4:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean 'tree_count'"), std::string::npos) << msg;
  }
  EXPECT_THROW(
      scenario::validate(scenario::parse_yaml("world:\n  kind: forest\n", "w.yaml"), schema()),
      InputError);
}

TEST(SimWorldProcedural, InconsistentHeightsAreRejected) {
  WorldParams p = small("campus", 1);
  p.campus.building_height_min_m = 30.0;
  World world;
  EXPECT_THROW(build_world(p, world), std::invalid_argument);
}

}  // namespace
}  // namespace sb::sim
