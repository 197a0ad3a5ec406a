#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.hpp"
#include "core/scenario/schema.hpp"
#include "sim/world/pipe_targets.hpp"
#include "sim/world/underwater.hpp"

namespace sb::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

UnderwaterParams pool_with(const std::string& shape, double x, double y, double yaw_rad, double arm,
                           double leg = 0.0) {
  UnderwaterParams p;
  p.kind = "pool";
  p.pool.targets = {PipeTargetParams{shape, x, y, yaw_rad, arm, 0.05, leg}};
  return p;
}

// The world position of a target-frame point (px, py) at height z for a target at (x, y, yaw).
Eigen::Vector3d placed(double x, double y, double yaw, double px, double py, double z) {
  const Eigen::Vector2d q = Eigen::Rotation2Dd(yaw) * Eigen::Vector2d(px, py);
  return {x + q.x(), y + q.y(), z};
}

RayHit cast(const World& world, const Eigen::Vector3d& from, const Eigen::Vector3d& dir) {
  const Eigen::Vector3f o = from.cast<float>(), d = dir.normalized().cast<float>();
  const double t = 0.0;
  RayHit hit;
  world.intersect(&o, &d, &t, 1, 0.0f, 500.0f, &hit);
  return hit;
}

TEST(UnderwaterScene, PipeTargetFeaturesSitWhereTheShapeSays) {
  const double x = 2.0, y = -1.5, yaw = 30.0 * kPi / 180.0, a = 1.2, depth = 3.0;
  const double top = -depth + 0.05;  // top of a 5 cm pipe lying on the floor
  struct Case {
    std::string shape;
    std::vector<Eigen::Vector2d> points;  // target frame, in feature order
  };
  const double h = 0.5 * a, c45 = std::sqrt(0.5) * h, R = a / std::sqrt(3.0);
  const std::vector<Case> cases = {
      {"x", {{c45, c45}, {-c45, c45}, {-c45, -c45}, {c45, -c45}, {0, 0}}},
      {"square", {{h, h}, {-h, h}, {-h, -h}, {h, -h}}},
      {"triangle",
       {{R, 0},
        {R * std::cos(2 * kPi / 3), R * std::sin(2 * kPi / 3)},
        {R * std::cos(4 * kPi / 3), R * std::sin(4 * kPi / 3)}}},
      {"t", {{h, h}, {h, -h}, {h, 0}, {-h, 0}}}};
  for (const Case& c : cases) {
    World world;
    const UnderwaterScene s = build_underwater(pool_with(c.shape, x, y, yaw, a), world);
    ASSERT_EQ(s.features.size(), c.points.size()) << c.shape;
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const Eigen::Vector3d want = placed(x, y, yaw, c.points[i].x(), c.points[i].y(), top);
      EXPECT_LT((s.features[i] - want).norm(), 1e-12) << c.shape << " feature " << i;
      EXPECT_EQ(s.feature_target[i], 0);
    }
    EXPECT_EQ(s.feature_names[0].rfind(c.shape + "0/", 0), 0u) << s.feature_names[0];
    EXPECT_NEAR((s.target_centre - Eigen::Vector3d(x, y, -depth)).norm(), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.floor_z_m, -depth);
    EXPECT_DOUBLE_EQ(s.surface_z_m, 0.0);
  }
}

TEST(UnderwaterScene, TrueDistancesAreTheObjectDimensions) {
  const double a = 1.0;
  World wx, ws, wt, wT;
  const UnderwaterScene x = build_underwater(pool_with("x", 0, 0, 0.3, a), wx);
  EXPECT_NEAR(x.distance_m(0, 1), a / std::sqrt(2.0), 1e-12);  // adjacent ends
  EXPECT_NEAR(x.distance_m(0, 2), a, 1e-12);                   // opposite ends: one pipe
  EXPECT_NEAR(x.distance_m(1, 4), 0.5 * a, 1e-12);             // end to centre
  const UnderwaterScene sq = build_underwater(pool_with("square", 0, 0, 1.0, a), ws);
  EXPECT_NEAR(sq.distance_m(0, 1), a, 1e-12);
  EXPECT_NEAR(sq.distance_m(0, 2), a * std::sqrt(2.0), 1e-12);
  const UnderwaterScene tr = build_underwater(pool_with("triangle", 0, 0, -0.4, a), wt);
  for (auto [i, j] : {std::pair{0, 1}, {1, 2}, {0, 2}}) EXPECT_NEAR(tr.distance_m(i, j), a, 1e-12);
  const UnderwaterScene t = build_underwater(pool_with("t", 0, 0, 2.0, a), wT);
  EXPECT_NEAR(t.distance_m(0, 1), a, 1e-12);                    // bar
  EXPECT_NEAR(t.distance_m(2, 3), a, 1e-12);                    // stem
  EXPECT_NEAR(t.distance_m(0, 3), std::sqrt(1.25) * a, 1e-12);  // bar end to stem end
  EXPECT_EQ(t.dimension_pairs().size(), 6u);

  // A reconstruction scaled by k about any point misses every dimension by (k - 1) d.
  std::vector<Eigen::Vector3d> scaled;
  for (const auto& f : sq.features) scaled.push_back(Eigen::Vector3d(5, 5, 5) + 1.1 * f);
  const double want = 0.01 * (4 * a * a + 2 * 2 * a * a);
  EXPECT_NEAR(dimension_sse_m2(sq, scaled), want, 1e-12);
  EXPECT_NEAR(dimension_sse_m2(sq, sq.features), 0.0, 1e-20);
  // Only the pairs with both features present count: corners 0, 1 and 2 give two sides and a
  // diagonal.
  EXPECT_NEAR(dimension_sse_m2(sq, scaled, {true, true, true, false}), 0.01 * 4 * a * a, 1e-12);
  EXPECT_THROW(dimension_sse_m2(sq, {Eigen::Vector3d::Zero()}), std::invalid_argument);
}

TEST(UnderwaterScene, SeveralTargetsKeepTheirOwnDimensions) {
  UnderwaterParams p;
  p.pool.targets = {PipeTargetParams{"x", -3, 0, 0, 1, 0.05, 0.0},
                    PipeTargetParams{"triangle", 3, 1, 0.5, 0.8, 0.04, 0.3}};
  World world;
  const UnderwaterScene s = build_underwater(p, world);
  ASSERT_EQ(s.features.size(), 8u);
  ASSERT_EQ(s.target_names, (std::vector<std::string>{"x0", "triangle1"}));
  EXPECT_EQ(s.feature_target[5], 1);
  EXPECT_NEAR(s.features[5].z(), -3.0 + 0.3 + 0.04, 1e-12);  // on legs
  EXPECT_EQ(s.dimension_pairs().size(), 10u + 3u);
  EXPECT_NEAR((s.target_centre - Eigen::Vector3d(0, 0.5, -3)).norm(), 0, 1e-12);
}

TEST(UnderwaterScene, PoolHasFloorWallsMirrorSurfaceAndSmoothPipes) {
  UnderwaterParams p = pool_with("x", 0, 0, 0, 1.0, 0.4);
  World world;
  const UnderwaterScene s = build_underwater(p, world);
  world.prepare(0, 0.1);
  const double depth = p.pool.depth_m;
  // Straight down beside the target: the floor.
  RayHit hit = cast(world, {3, 2, -1}, {0, 0, -1});
  EXPECT_EQ(hit.object, s.floor_object);
  EXPECT_NEAR(hit.range_m, depth - 1, 1e-4);
  // Straight up: the surface, a mirror.
  hit = cast(world, {3, 2, -1}, {0, 0, 1});
  ASSERT_EQ(hit.object, s.surface_object);
  EXPECT_NEAR(hit.range_m, 1.0, 1e-4);
  EXPECT_FLOAT_EQ(world.object(hit.object).material.specular, 1.0f);
  EXPECT_FLOAT_EQ(world.object(hit.object).material.reflectivity, 0.0f);
  // East: the wall at x = length / 2.
  hit = cast(world, {0, 2, -1}, {1, 0, 0});
  ASSERT_EQ(s.wall_objects.size(), 4u);
  EXPECT_EQ(hit.object, s.wall_objects[0]);
  EXPECT_NEAR(hit.range_m, 0.5 * p.pool.length_m, 1e-4);
  // Down onto a pipe end on its leg: the pipe top, the feature's height.
  const Eigen::Vector3d end = s.features[0];
  hit = cast(world, end + Eigen::Vector3d(0, 0, 1), {0, 0, -1});
  ASSERT_EQ(hit.object, s.target_objects[0]);
  EXPECT_NEAR(hit.range_m, 1.0, 2e-3);
  const Material pvc = world.object(hit.object).material;
  EXPECT_GT(pvc.specular, 0.5f);
  EXPECT_LT(pvc.reflectivity, 0.3f);
}

TEST(UnderwaterScene, CinderBlockRestsOnTheSlopingMud) {
  UnderwaterParams p;
  p.kind = "bay";
  p.seed = 4;
  p.bay.block_x_m = 1.0;
  p.bay.block_y_m = 2.0;
  World world;
  const UnderwaterScene s = build_underwater(p, world);
  world.prepare(0, 0.1);
  ASSERT_EQ(s.features.size(), 8u);
  EXPECT_EQ(s.target_names[0], "cinder_block");
  // Block dimensions.
  EXPECT_NEAR(s.distance_m(0, 1), kCinderLengthM, 1e-9);
  EXPECT_NEAR(s.distance_m(1, 2), kCinderWidthM, 1e-9);
  EXPECT_NEAR(s.distance_m(0, 4), kCinderHeightM, 1e-9);
  EXPECT_NEAR(s.distance_m(0, 6),
              std::sqrt(kCinderLengthM * kCinderLengthM + kCinderWidthM * kCinderWidthM +
                        kCinderHeightM * kCinderHeightM),
              1e-9);
  EXPECT_EQ(s.dimension_pairs().size(), 28u);
  // The floor rises tan(slope) per metre to the north, within the roughness.
  const double rise = s.floor.at(0, 6) - s.floor.at(0, -6);
  EXPECT_NEAR(rise, std::tan(p.bay.slope_rad) * 12.0, 2 * p.bay.roughness_m + 1e-6);
  EXPECT_NEAR(s.floor_z_m, -p.bay.depth_m + std::tan(p.bay.slope_rad) * 2.0,
              p.bay.roughness_m + 1e-6);
  // The block's bottom corners lie on the mud, its top 19 cm above it, tilted with the slope.
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& c = s.features[static_cast<std::size_t>(i)];
    EXPECT_NEAR(c.z(), s.floor.at(c.x(), c.y()), 0.03) << i;
  }
  const Eigen::Vector3d up = (s.features[4] - s.features[0]).normalized();
  EXPECT_NEAR(std::acos(up.z()), p.bay.slope_rad, 1e-9);
  // Straight down onto the block's centre: a web at the top; beside it: the mud.
  const Eigen::Vector3d top =
      0.25 * (s.features[4] + s.features[5] + s.features[6] + s.features[7]);
  RayHit hit = cast(world, top + Eigen::Vector3d(0, 0, 2), {0, 0, -1});
  EXPECT_EQ(hit.object, s.target_objects[0]);
  EXPECT_NEAR(hit.range_m, 2.0, 0.01);
  hit = cast(world, {-5, -5, -1}, {0, 0, -1});
  EXPECT_EQ(hit.object, s.floor_object);
  EXPECT_NEAR(hit.range_m, -1.0 - s.floor.at(-5, -5), 1e-3);
  EXPECT_LT(world.object(hit.object).material.reflectivity, 0.2f);

  // Same seed, same mud; another seed, other mud.
  World w2, w3;
  const UnderwaterScene again = build_underwater(p, w2);
  EXPECT_EQ(again.floor.z_m, s.floor.z_m);
  p.seed = 5;
  const UnderwaterScene other = build_underwater(p, w3);
  EXPECT_NE(other.floor.z_m, s.floor.z_m);
}

TEST(UnderwaterScene, MooredObjectHangsFarAboveTheFloor) {
  UnderwaterParams p;
  p.kind = "moored";
  World world;
  const UnderwaterScene s = build_underwater(p, world);
  world.prepare(0, 0.1);
  ASSERT_EQ(s.features.size(), 8u);
  EXPECT_NEAR(s.distance_m(0, 1), p.moored.length_m, 1e-12);
  EXPECT_NEAR(s.target_centre.z(), -p.moored.object_depth_m, 1e-12);
  EXPECT_DOUBLE_EQ(s.floor_z_m, -p.moored.floor_depth_m);
  ASSERT_EQ(s.other_objects.size(), 2u);  // anchor and line
  // Down onto the object: its top; down a metre beside it: nothing until the floor 30 m down.
  RayHit hit = cast(world, {0.1, 0.1, -1}, {0, 0, -1});
  EXPECT_EQ(hit.object, s.target_objects[0]);
  EXPECT_NEAR(hit.range_m, p.moored.object_depth_m - 0.5 * p.moored.height_m - 1.0, 1e-4);
  hit = cast(world, {1.5, 0, -1}, {0, 0, -1});
  EXPECT_EQ(hit.object, s.floor_object);
  EXPECT_NEAR(hit.range_m, p.moored.floor_depth_m - 1.0, 1e-3);
  // Across the line between the object and the anchor: the line.
  hit = cast(world, {-3, 0, -15}, {1, 0, 0});
  EXPECT_EQ(hit.object, s.other_objects[1]);
  EXPECT_NEAR(hit.range_m, 3.0 - 0.5 * p.moored.line_diameter_m, 1e-3);

  p.moored.shape = "cylinder";
  World wc;
  const UnderwaterScene c = build_underwater(p, wc);
  ASSERT_EQ(c.features.size(), 6u);
  EXPECT_NEAR(c.distance_m(0, 3), p.moored.length_m, 1e-12);  // the two rim tops
  EXPECT_NEAR(c.distance_m(1, 2), p.moored.diameter_m, 1e-12);
}

scenario::Value resolve(const std::string& yaml) {
  scenario::Section root;
  add_underwater_schema(root.add_section("underwater", "underwater scene"));
  return scenario::validate(scenario::parse_yaml(yaml, "test.yaml"), root).at("underwater");
}

std::string error_of(const std::string& yaml) {
  try {
    underwater_params(resolve(yaml));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(UnderwaterScene, SchemaResolvesDefaultsAndTargets) {
  const UnderwaterParams d = underwater_params(resolve("underwater: {}\n"));
  EXPECT_EQ(d.kind, "pool");
  ASSERT_EQ(d.pool.targets.size(), 1u);
  EXPECT_EQ(d.pool.targets[0].shape, "x");
  EXPECT_DOUBLE_EQ(d.bay.slope_rad, 5.0 * kPi / 180.0);

  const UnderwaterParams p = underwater_params(resolve(R"(underwater:
  kind: pool
  pool:
    length_m: 12
    targets:
      - {shape: square, x_m: 2, y_m: 1, yaw_deg: 90, arm_m: 0.8}
      - {shape: t, x_m: -2, leg_height_m: 0.2}
)"));
  ASSERT_EQ(p.pool.targets.size(), 2u);
  EXPECT_EQ(p.pool.targets[0].shape, "square");
  EXPECT_DOUBLE_EQ(p.pool.targets[0].yaw_rad, 0.5 * kPi);
  EXPECT_DOUBLE_EQ(p.pool.targets[0].arm_m, 0.8);
  EXPECT_DOUBLE_EQ(p.pool.targets[1].leg_height_m, 0.2);
  EXPECT_DOUBLE_EQ(p.pool.length_m, 12.0);
  World world;
  EXPECT_EQ(build_underwater(p, world).features.size(), 8u);
}

TEST(UnderwaterScene, SchemaRejectsBadValuesWithTheirLine) {
  EXPECT_THAT(error_of("underwater:\n  pool:\n    targets:\n      - {shape: hexagon}\n"),
              HasSubstr("test.yaml:4"));
  EXPECT_THAT(error_of("underwater:\n  pool:\n    targets:\n      - {shape: hexagon}\n"),
              HasSubstr("must be one of x, square, triangle, t; got 'hexagon'"));
  EXPECT_THAT(error_of("underwater:\n  pool:\n    targets:\n      - {arm_m: -1}\n"),
              HasSubstr("test.yaml:4:17: 'underwater.pool.targets[0].arm_m' = -1 is out of range "
                        "[0.1, 10]"));
  EXPECT_THAT(error_of("underwater:\n  pool:\n    depth_m: -3\n"), HasSubstr("test.yaml:3"));
  EXPECT_THAT(error_of("underwater:\n  pool:\n    targets:\n      - {x_m: 9.8}\n"),
              HasSubstr("targets[0]: target at x_m 9.8"));
  EXPECT_THAT(error_of("underwater:\n  pool:\n    targets:\n      - {arm_m: 0.1, "
                       "pipe_diameter_m: 0.05}\n"),
              HasSubstr("more than a quarter of arm_m"));
  EXPECT_THAT(error_of("underwater:\n  kind: bay\n  bay: {depth_m: 2, slope_deg: 20}\n"),
              HasSubstr("the floor reaches the surface"));
  EXPECT_THAT(error_of("underwater:\n  kind: moored\n  moored: {floor_depth_m: 7}\n"),
              HasSubstr("less than 1 m of line"));
  EXPECT_THAT(error_of("underwater:\n  kind: lake\n"), HasSubstr("one of pool, bay, moored"));
  // The same checks guard the typed parameters.
  World world;
  EXPECT_THROW(build_underwater(pool_with("hexagon", 0, 0, 0, 1), world), std::invalid_argument);
  EXPECT_THROW(build_underwater(pool_with("x", 0, 0, 0, -1), world), std::invalid_argument);
}

}  // namespace
}  // namespace sb::sim
