#include "sim/platform/platform_schema.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

#include "core/error.hpp"

namespace sb::sim {
namespace {

using ::testing::HasSubstr;

scenario::Value resolve(const std::string& yaml) {
  scenario::Section root;
  add_platform_schema(root.add_section("platform", "platform motion"));
  return scenario::validate(scenario::parse_yaml(yaml, "test.yaml"), root).at("platform");
}

// The message of the InputError that validating and simulating `yaml` raises.
std::string error_of(const std::string& yaml) {
  try {
    simulate_platform(resolve(yaml), HeightField{}, RandomStream(1));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SimPlatformSchema, WaypointRouteSimulates) {
  const auto v = resolve(R"(platform:
  kind: waypoints
  rate_hz: 200
  waypoints:
    - {x_m: 0, y_m: 0, speed_mps: 3}
    - {x_m: 20, y_m: 5, speed_mps: 3, stop_s: 1}
    - {x_m: 30, y_m: 20}
  odometry: {rate_hz: 25, slip_noise_pct: 1}
)");
  const PlatformTrajectory a = simulate_platform(v, HeightField{}, RandomStream(7));
  ASSERT_GT(a.ground_truth.size(), 1000u);
  EXPECT_NEAR(a.ground_truth.stamps_s[1] - a.ground_truth.stamps_s[0], 0.005, 1e-12);
  EXPECT_NEAR(a.odometry.dead_reckoned.stamps_s[1], 0.04, 1e-12);
  EXPECT_LT((a.ground_truth.poses.back().translation() - Eigen::Vector3d(30, 20, 0)).norm(), 1e-3);
  // Same seed, same bytes.
  const PlatformTrajectory b = simulate_platform(v, HeightField{}, RandomStream(7));
  ASSERT_EQ(a.odometry.dead_reckoned.size(), b.odometry.dead_reckoned.size());
  for (std::size_t i = 0; i < a.odometry.dead_reckoned.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.odometry.dead_reckoned.poses[i].data(),
                          b.odometry.dead_reckoned.poses[i].data(), 16 * sizeof(double)),
              0);
  }
}

TEST(SimPlatformSchema, CarAndSegwayKindsDrive) {
  for (const std::string kind : {"car", "segway"}) {
    const auto v = resolve("platform:\n  kind: " + kind +
                           "\n  waypoints:\n    - {x_m: 0, y_m: 0, speed_mps: 3}\n"
                           "    - {x_m: 15, y_m: 0}\n  control: {tail_s: 1}\n");
    const PlatformTrajectory p = simulate_platform(v, HeightField{}, RandomStream(1));
    EXPECT_NEAR(p.ground_truth.stamps_s[1], 0.01, 1e-12) << kind;
    const double x_end = p.ground_truth.poses.back().translation().x();
    EXPECT_NEAR(x_end, kind == "car" ? 15.0 + 1.35 : 15.0, 0.5) << kind;
    EXPECT_LT((p.odometry.dead_reckoned.poses.back().translation() -
               p.ground_truth.at(p.odometry.dead_reckoned.stamps_s.back()).translation())
                  .norm(),
              0.2)
        << kind;
  }
}

TEST(SimPlatformSchema, OneWaypointIsRejectedWithItsLocation) {
  const std::string msg = error_of(R"(platform:
  waypoints:
    - {x_m: 0, y_m: 0}
)");
  EXPECT_THAT(msg, HasSubstr("test.yaml:3:5"));
  EXPECT_THAT(msg, HasSubstr("has 1 waypoint; a route needs at least 2"));
  EXPECT_THAT(error_of("platform:\n  kind: car\n"), HasSubstr("test.yaml:2:3"));
}

TEST(SimPlatformSchema, NegativeSpeedIsRejectedWithItsLocation) {
  const std::string msg = error_of(R"(platform:
  waypoints:
    - {x_m: 0, y_m: 0}
    - {x_m: 5, y_m: 0, speed_mps: -1}
)");
  EXPECT_THAT(msg, HasSubstr("test.yaml:4:35"));
  EXPECT_THAT(msg, HasSubstr("speed_mps"));
  EXPECT_THAT(msg, HasSubstr("out of range"));
}

TEST(SimPlatformSchema, ZeroSpeedAndCoincidentWaypointsAreRejected) {
  EXPECT_THAT(error_of(R"(platform:
  waypoints:
    - {x_m: 0, y_m: 0, speed_mps: 0}
    - {x_m: 5, y_m: 0, speed_mps: 0}
)"),
              HasSubstr("test.yaml:3:35: every waypoint has speed_mps 0"));
  EXPECT_THAT(error_of(R"(platform:
  waypoints:
    - {x_m: 0, y_m: 0}
    - {x_m: 5, y_m: 0, speed_mps: 0}
    - {x_m: 9, y_m: 0}
)"),
              HasSubstr("test.yaml:4:35: speed_mps 0 at waypoint 1"));
  EXPECT_THAT(error_of(R"(platform:
  waypoints:
    - {x_m: 0, y_m: 0}
    - {x_m: 5, y_m: 0}
    - {x_m: 5, y_m: 0}
)"),
              HasSubstr("test.yaml:5:13: waypoint 2 (5, 0, 0) coincides with waypoint 1"));
  EXPECT_THAT(error_of(R"(platform:
  waypoints:
    - {x_m: 0, y_m: 0}
    - {y_m: 3}
)"),
              HasSubstr("test.yaml:4:7: waypoint 1 has no 'x_m'"));
}

}  // namespace
}  // namespace sb::sim
