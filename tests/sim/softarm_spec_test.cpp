#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "sim/softarm/arm_spec.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim {
namespace {

std::filesystem::path models_dir() { return test::source_dir() / "models"; }

TEST(SoftarmSpec, TheSeedConfigurationsLoadWithTheirSegments) {
  const std::vector<std::string> names = arm_configuration_names(models_dir());
  ASSERT_EQ(names, (std::vector<std::string>{"80-65-50", "80-65-35", "80-50-35"}));
  const std::vector<std::vector<int>> widths = {{80, 65, 50}, {80, 65, 35}, {80, 50, 35}};
  for (std::size_t c = 0; c < names.size(); ++c) {
    const ArmSpec spec = load_arm_spec(models_dir(), names[c], "test");
    EXPECT_EQ(spec.configuration.name, names[c]);
    ASSERT_EQ(spec.segment_count(), 3);
    EXPECT_EQ(spec.actuator_count(), 6);
    for (int s = 0; s < 3; ++s) {
      const SegmentSpec& seg = spec.segments[static_cast<std::size_t>(s)];
      EXPECT_EQ(seg.width_mm, widths[c][static_cast<std::size_t>(s)]);
      EXPECT_DOUBLE_EQ(seg.length_m, 0.240);
      EXPECT_EQ(seg.plate_count, 6);
      EXPECT_GT(seg.plate_mass_kg, 0.0);
    }
  }
}

TEST(SoftarmSpec, ActuatorValuesOfTheSeed) {
  const ArmSpec spec = load_arm_spec(models_dir(), "80-65-50", "test");
  const ActuatorSpec& a = spec.actuator;
  // Section 4.3: EcoFlex 00-30, 240 mm long, 6 mm inner diameter, 1.5 mm wall; 0-12 psi.
  EXPECT_DOUBLE_EQ(a.length_m, 0.240);
  EXPECT_DOUBLE_EQ(a.inner_diameter_m, 0.006);
  EXPECT_DOUBLE_EQ(a.wall_thickness_m, 0.0015);
  EXPECT_DOUBLE_EQ(a.max_pressure_psi, 12.0);
  EXPECT_DOUBLE_EQ(a.density_kg_per_m3, 1070.0);
  // Wall pi (4.5^2 - 3^2) mm^2; the tube alone weighs about 9 g.
  EXPECT_NEAR(a.wall_area_m2(), 35.34e-6, 0.01e-6);
  EXPECT_NEAR(a.density_kg_per_m3 * a.wall_area_m2() * a.length_m, 9.08e-3, 0.01e-3);
  // McKibben extensor: the force vanishes at the braid's lock strain.
  const double c = std::cos(a.braid_angle_rad);
  EXPECT_NEAR(3.0 * c * c * std::pow(1.0 + a.lock_strain(), 2), 1.0, 1e-12);
  EXPECT_GT(a.effective_area_m2(), 0.0);
  EXPECT_DOUBLE_EQ(spec.pneumatics.relief_full_psi, 12.0);
  EXPECT_EQ(spec.mocap.markers_per_plate(), 3);
}

TEST(SoftarmSpec, ConfigurationErrorsNameWhereTheConfigurationCameFrom) {
  const auto message = [](const std::string& name) {
    try {
      load_arm_spec(models_dir(), name, "scenario.yaml:7:16");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string wider = message("80-35-50");
  EXPECT_EQ(wider.rfind("scenario.yaml:7:16: ", 0), 0u) << wider;
  EXPECT_NE(wider.find("wider than the segment below it"), std::string::npos) << wider;
  const std::string unknown = message("80-45-35");
  EXPECT_EQ(unknown.rfind("scenario.yaml:7:16: ", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("no segment type 45 mm wide"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("35, 50, 65, 80"), std::string::npos) << unknown;
  EXPECT_NE(message("80-x-35").find("'x' is not a width in mm"), std::string::npos);
}

// A copy of models/arms in a scratch folder with one file's text replaced.
std::filesystem::path models_with(const std::string& file, const std::string& from,
                                  const std::string& to) {
  const auto dir = test::copy_of_arm_specs("softarm-spec");
  const auto path = dir / "arms" / file;
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  std::string s = text.str();
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  std::ofstream(path, std::ios::trunc) << s;
  return dir;
}

std::string load_error(const std::filesystem::path& dir) {
  try {
    load_arm_spec(dir, "80-65-50", "test");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// "FILE:LINE" of a message, from the file name on.
std::string location(const std::string& message, const std::string& file) {
  const std::size_t at = message.find(file + ":");
  if (at == std::string::npos) return message;
  const std::size_t digits = at + file.size() + 1;
  const std::size_t end = message.find_first_not_of("0123456789", digits);
  return message.substr(at, end - at);
}

TEST(SoftarmSpec, AListedConfigurationThatDoesNotTaperIsRejectedAtItsLine) {
  const auto dir =
      models_with("arm.yaml", "[80-65-50, 80-65-35, 80-50-35]", "[80-65-50, 80-35-50, 80-50-35]");
  const std::string e = load_error(dir);
  EXPECT_EQ(location(e, "arm.yaml"), "arm.yaml:10") << e;
  EXPECT_NE(e.find("wider than the segment below it"), std::string::npos) << e;
}

TEST(SoftarmSpec, BadKeysAndValuesNameFileAndLine) {
  {
    const std::string e = load_error(models_with("segment_65mm.yaml", "  mass_kg:", "  mas_kg:"));
    EXPECT_EQ(location(e, "segment_65mm.yaml"), "segment_65mm.yaml:11") << e;
    EXPECT_NE(e.find("did you mean 'mass_kg'"), std::string::npos) << e;
  }
  {
    const std::string e =
        load_error(models_with("actuator.yaml", "braid_angle_deg: 70.0", "braid_angle_deg: 40"));
    EXPECT_NE(e.find("actuator.yaml:"), std::string::npos) << e;
    EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  }
  {
    const std::string e = load_error(models_with("pneumatics.yaml", "  full_psi: 12.0", ""));
    EXPECT_NE(e.find("missing 'full_psi'"), std::string::npos) << e;
  }
  {
    // Two files of the same width.
    const std::string e =
        load_error(models_with("segment_50mm.yaml", "width_mm: 50", "width_mm: 65"));
    EXPECT_EQ(location(e, "arm.yaml"), "arm.yaml:8") << e;
    EXPECT_NE(e.find("each width once"), std::string::npos) << e;
  }
}

TEST(SoftarmSpec, SegmentsOfOneArmWithOtherPlateCountsAreRejectedAtBothLines) {
  const std::string e = load_error(models_with("segment_65mm.yaml", "count: 6", "count: 5"));
  EXPECT_EQ(location(e, "segment_65mm.yaml"), "segment_65mm.yaml:8") << e;
  EXPECT_LT(e.find("segment_65mm.yaml"), e.find("segment_80mm.yaml")) << e;  // it starts there
  EXPECT_EQ(location(e, "segment_80mm.yaml"), "segment_80mm.yaml:8") << e;
  EXPECT_NE(e.find("the 65 mm segment has 5 plates, the base's 80 mm segment 6"), std::string::npos)
      << e;
  // The circle fit of a segment's curvature needs three plates.
  const std::string two = load_error(models_with("segment_80mm.yaml", "count: 6", "count: 2"));
  EXPECT_EQ(location(two, "segment_80mm.yaml"), "segment_80mm.yaml:8") << two;
  EXPECT_NE(two.find("out of range [3, 50]"), std::string::npos) << two;
}

TEST(SoftarmSpec, AReliefAboveTheActuatorsLimitNamesBothValues) {
  const std::string e = load_error(models_with("actuator.yaml", "max_psi: 12.0", "max_psi: 10"));
  EXPECT_NE(e.find("relief 'full_psi' (12 psi) exceeds the actuator's max_psi (10 psi, "),
            std::string::npos)
      << e;
  EXPECT_EQ(location(e, "pneumatics.yaml"), "pneumatics.yaml:20") << e;
  EXPECT_EQ(location(e, "actuator.yaml"), "actuator.yaml:42") << e;
}

// A marker that is lost and never recovers leaves the motion capture blind within seconds; with
// no dropouts at all (both chances 0) the recovery does not matter.
TEST(SoftarmSpec, MarkersThatNeverRecoverAreRejectedAtTheirLine) {
  const std::string e =
      load_error(models_with("mocap.yaml", "recover_probability: 0.25", "recover_probability: 0"));
  EXPECT_EQ(location(e, "mocap.yaml"), "mocap.yaml:16") << e;
  EXPECT_NE(e.find("'recover_probability' is 0 while 'start_probability' is 0.004"),
            std::string::npos)
      << e;
  const auto none = models_with("mocap.yaml", "start_probability: 0.004", "start_probability: 0");
  {
    const auto path = none / "arms" / "mocap.yaml";
    std::stringstream text;
    text << std::ifstream(path).rdbuf();
    std::string s = text.str();
    s.replace(s.find("recover_probability: 0.25"), 25, "recover_probability: 0");
    std::ofstream(path, std::ios::trunc) << s;
  }
  EXPECT_EQ(load_error(none), "no error");
}

TEST(SoftarmSpec, ASegmentOfAnotherLengthThanItsActuatorsNamesBothLines) {
  const std::string e =
      load_error(models_with("segment_65mm.yaml", "length_m: 0.240", "length_m: 0.300"));
  EXPECT_EQ(location(e, "segment_65mm.yaml"), "segment_65mm.yaml:6") << e;
  EXPECT_EQ(location(e, "actuator.yaml"), "actuator.yaml:7") << e;
  EXPECT_NE(e.find("the 65 mm segment is 0.3 m long, its actuators 0.24 m"), std::string::npos)
      << e;
}

TEST(SoftarmSpec, TheMountVariationAndFrictionOfTheArmMustBeGiven) {
  // A missing physical value is an error, not a default (1 would carry the arm's whole weight).
  const std::string e = load_error(models_with("arm.yaml", "  weight_fraction: 0.2\n", ""));
  EXPECT_NE(e.find("arm.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("missing 'weight_fraction'"), std::string::npos) << e;
  const std::string f = load_error(models_with("arm.yaml", "  sigma: 0.25\n", ""));
  EXPECT_NE(f.find("missing 'sigma'"), std::string::npos) << f;
}

}  // namespace
}  // namespace sb::sim
