#include "sim/sonar/sonar_spec.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "sim/sonar/sonar_renderer.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim {
namespace {

SonarSpec load(const std::string& name) {
  return load_sonar_spec(test::source_dir() / "models" / "sensors" / (name + ".yaml"));
}

TEST(SimSonarSpec, Gemini720iMatchesTheDataSheet) {
  const SonarSpec s = load("gemini_720i");
  EXPECT_EQ(s.name, "gemini_720i");
  EXPECT_EQ(s.model, "Tritech Gemini 720i");
  EXPECT_DOUBLE_EQ(s.frequency_hz, 720e3);
  EXPECT_EQ(s.beams, 256);
  EXPECT_NEAR(s.horizontal_fov_rad, geom::deg2rad(120.0), 1e-12);
  EXPECT_NEAR(s.vertical_aperture_rad, geom::deg2rad(20.0), 1e-12);
  EXPECT_NEAR(s.tilt_rad, geom::deg2rad(10.0), 1e-12);
  EXPECT_EQ(s.range_bins, 1000);
  EXPECT_DOUBLE_EQ(s.max_range_m, 30.0);
  EXPECT_DOUBLE_EQ(s.absorption_db_per_m, 0.22);
  EXPECT_NEAR(s.pulse_length_s, 50e-6, 1e-15);
  // 20 Hz as logged by the seed; the round trip to 30 m would allow 25 Hz.
  EXPECT_DOUBLE_EQ(s.round_trip_rate_hz(), 25.0);
  EXPECT_DOUBLE_EQ(max_ping_rate_hz(s), 20.0);
  // DESIGN.md: about 53 dB two-way absorption at the unit's 120 m.
  EXPECT_NEAR(2.0 * s.absorption_db_per_m * 120.0, 53.0, 0.5);
}

TEST(SimSonarSpec, OculusAndArisFiles) {
  const SonarSpec o = load("oculus_m1200d");
  EXPECT_DOUBLE_EQ(o.frequency_hz, 1.2e6);
  EXPECT_EQ(o.beams, 512);
  EXPECT_NEAR(o.horizontal_fov_rad, geom::deg2rad(130.0), 1e-12);
  EXPECT_DOUBLE_EQ(o.max_range_m, 30.0);
  const SonarSpec a = load("aris_3000");
  EXPECT_DOUBLE_EQ(a.frequency_hz, 3e6);
  EXPECT_EQ(a.beams, 128);
  EXPECT_NEAR(a.horizontal_fov_rad, geom::deg2rad(30.0), 1e-12);
  EXPECT_NEAR(a.vertical_aperture_rad, geom::deg2rad(14.0), 1e-12);
  EXPECT_DOUBLE_EQ(a.max_range_m, 15.0);
  EXPECT_DOUBLE_EQ(max_ping_rate_hz(a), 15.0);  // the unit, under the 50 Hz round trip
}

// The message of the InputError that loading `text` raises, from the file name on.
std::string error_of(const std::string& text) {
  const auto path = test::scratch_dir("sonar-spec") / "bad.yaml";
  std::ofstream(path) << text;
  try {
    load_sonar_spec(path);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    return msg.substr(msg.find("bad.yaml"));
  }
  return "no error";
}

TEST(SimSonarSpec, BadFilesNameFileLineAndValue) {
  EXPECT_EQ(error_of("name: x\narray:\n  beam: 256\n"),
            "bad.yaml:3:3: unknown key 'beam' in 'array'; did you mean 'beams'?");
  const std::string window = error_of("name: x\nrange:\n  min_range_m: 5\n  max_range_m: 2\n");
  EXPECT_EQ(window.substr(0, 14), "bad.yaml:4:16:") << window;
  EXPECT_NE(window.find("'max_range_m' is 2 but must exceed 'min_range_m' (5)"), std::string::npos)
      << window;
  const std::string beams = error_of("name: x\narray:\n  beams: 0\n");
  EXPECT_EQ(beams.substr(0, 14), "bad.yaml:3:10:") << beams;
  const std::string wide =
      error_of("name: x\narray:\n  horizontal_fov_deg: 10\n  beam_width_deg: 12\n");
  EXPECT_EQ(wide.substr(0, 14), "bad.yaml:4:19:") << wide;
  EXPECT_NE(wide.find("wider than the whole sector"), std::string::npos) << wide;
  EXPECT_NE(error_of("array:\n  beams: 10\n").find("name"), std::string::npos);
  EXPECT_NE(error_of("name: x\nping:\n  frequency_khz: fast\n").find("bad.yaml:3:"),
            std::string::npos);
}

TEST(SimSonarSpec, MissingFileIsAnInputError) {
  EXPECT_THROW(load_sonar_spec(test::scratch_dir("sonar-spec") / "none.yaml"), InputError);
}

}  // namespace
}  // namespace sb::sim
