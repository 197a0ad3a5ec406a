#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "sim/lidar/sensor_spec.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim {
namespace {

std::filesystem::path models_dir() { return test::source_dir() / "models"; }

LidarSpec load(const std::string& name) {
  return load_lidar_spec(find_lidar_spec(name, models_dir()));
}

TEST(SimLidarSpec, Hdl32eMatchesTheDesignTable) {
  // DESIGN.md section 4, by laser id.
  const double table_deg[32] = {-30.67, -9.33, -29.33, -8.00, -28.00, -6.67, -26.67, -5.33,
                                -25.33, -4.00, -24.00, -2.67, -22.67, -1.33, -21.33, 0.00,
                                -20.00, 1.33,  -18.67, 2.67,  -17.33, 4.00,  -16.00, 5.33,
                                -14.67, 6.67,  -13.33, 8.00,  -12.00, 9.33,  -10.67, 10.67};
  const LidarSpec s = load("hdl32e");
  EXPECT_EQ(s.name, "hdl32e");
  ASSERT_EQ(s.laser_count(), 32);
  for (int i = 0; i < 32; ++i) {
    EXPECT_DOUBLE_EQ(s.elevation_rad[i], geom::deg2rad(table_deg[i])) << "laser " << i;
    EXPECT_NEAR(s.firing_offset_s[i], i * 1.152e-6, 1e-15) << "laser " << i;
    EXPECT_EQ(s.azimuth_offset_rad[i], 0.0);
  }
  EXPECT_NEAR(s.firing_cycle_s, 46.08e-6, 1e-15);
  EXPECT_DOUBLE_EQ(s.rotation_rate_hz, 10.0);
  EXPECT_EQ(s.firings_per_revolution(), 2170);  // 1 / (10 Hz * 46.08 us) = 2170.1
  // About 694k points/s.
  EXPECT_NEAR(s.laser_count() / s.firing_cycle_s, 694e3, 1e3);
  EXPECT_DOUBLE_EQ(s.min_range_m, 0.05);
  EXPECT_DOUBLE_EQ(s.max_range_m, 100.0);
  EXPECT_DOUBLE_EQ(s.range_resolution_m, 0.002);
}

TEST(SimLidarSpec, Hdl64eS2BlocksAndTiming) {
  const LidarSpec s = load("hdl64e_s2");
  ASSERT_EQ(s.laser_count(), 64);
  EXPECT_NEAR(geom::rad2deg(s.elevation_rad[0]), 2.0, 1e-9);
  EXPECT_NEAR(geom::rad2deg(s.elevation_rad[31]), -8.33, 0.01);
  EXPECT_NEAR(geom::rad2deg(s.elevation_rad[32]), -8.83, 1e-9);
  EXPECT_NEAR(geom::rad2deg(s.elevation_rad[63]), -24.33, 1e-9);
  for (int i = 1; i < 32; ++i) {
    EXPECT_NEAR(geom::rad2deg(s.elevation_rad[i - 1] - s.elevation_rad[i]), 1.0 / 3.0, 1e-3);
    EXPECT_NEAR(geom::rad2deg(s.elevation_rad[32 + i - 1] - s.elevation_rad[32 + i]), 0.5, 1e-9);
    EXPECT_DOUBLE_EQ(s.firing_offset_s[i], s.firing_offset_s[32 + i]);  // blocks in parallel
  }
  EXPECT_EQ(s.firings_per_revolution(), 2083);
  EXPECT_NEAR(s.laser_count() / s.firing_cycle_s, 1.333e6, 1e3);
  EXPECT_DOUBLE_EQ(s.max_range_m, 120.0);
  EXPECT_NEAR(s.beam_divergence_rad, 2e-3, 1e-12);
}

TEST(SimLidarSpec, Vlp16TableAndTiming) {
  const LidarSpec s = load("vlp16");
  ASSERT_EQ(s.laser_count(), 16);
  std::vector<double> el = s.elevation_rad;
  std::sort(el.begin(), el.end());
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(geom::rad2deg(el[i]), -15.0 + 2.0 * i, 1e-9);
  EXPECT_NEAR(s.firing_cycle_s, 55.296e-6, 1e-15);
  EXPECT_NEAR(s.firing_offset_s[15], 15 * 2.304e-6, 1e-15);
  EXPECT_DOUBLE_EQ(s.max_range_m, 100.0);
  EXPECT_DOUBLE_EQ(s.range_resolution_m, 0.003);
}

// The message of the InputError that loading `text` as a spec file raises, from the file name on.
std::string error_of(const std::string& text) {
  const auto path = test::scratch_dir("lidar-spec") / "bad.yaml";
  std::ofstream(path) << text;
  try {
    load_lidar_spec(path);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    return msg.substr(msg.find("bad.yaml"));
  }
  return "no error";
}

TEST(SimLidarSpec, TypoKeyNamesFileLineColumnAndNearestKey) {
  EXPECT_EQ(error_of("name: x\nlasers:\n  elevaton_deg: [0, 1]\n"),
            "bad.yaml:3:3: unknown key 'elevaton_deg' in 'lasers'; did you mean 'elevation_deg'?");
}

TEST(SimLidarSpec, InconsistentTablesAreRejectedWithTheirLine) {
  EXPECT_EQ(error_of("name: x\nlasers:\n  elevation_deg: [0, 1]\n  azimuth_offset_deg: [0]\n")
                .substr(0, 14),
            "bad.yaml:4:23:");
  const std::string slow = error_of(
      "name: x\nlasers:\n  elevation_deg: [0, 1, 2]\ntiming:\n  laser_spacing_us: 20\n"
      "  firing_cycle_us: 50\n");
  EXPECT_EQ(slow.substr(0, 13), "bad.yaml:6:20") << slow;
  EXPECT_NE(error_of("name: x\n").find("'elevation_deg' must list"), std::string::npos);
  EXPECT_NE(error_of("name: x\nlasers:\n  elevation_deg: [0, 95]\n").find("bad.yaml:3:"),
            std::string::npos);
}

TEST(SimLidarSpec, UnknownSensorNameListsTheKnownOnes) {
  try {
    find_lidar_spec("hdl32", models_dir());
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown LIDAR 'hdl32'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean 'hdl32e'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("vlp16"), std::string::npos) << msg;
  }
  const auto names = lidar_spec_names(models_dir());
  EXPECT_EQ(names, (std::vector<std::string>{"hdl32e", "hdl64e_s2", "vlp16"}));
}

}  // namespace
}  // namespace sb::sim
