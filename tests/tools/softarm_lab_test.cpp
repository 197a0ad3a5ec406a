// The simulated lab of the soft-arm experiments: one set of built segments staged into every
// configuration, as the seed's lab staged its arms.
#include <gtest/gtest.h>

#include "core/scenario/schema.hpp"
#include "tools/softarm/arm_setup.hpp"

namespace sb::tools {
namespace {

ArmLab lab_of(const std::string& yaml) {
  scenario::Section root;
  add_arm_lab_schema(root.add_section("softarm", "the lab"));
  const scenario::Value v =
      scenario::validate(scenario::parse_yaml(yaml, "lab.yaml"), root).at("softarm");
  return make_arm_lab(v, RandomStream(5));
}

TEST(SoftarmLab, EveryConfigurationIsStagedFromTheSameBuiltSegments) {
  const ArmLab lab = lab_of("softarm: {arm_seed: 3}\n");
  const sim::ArmInstance& a = lab.arms.at("80-65-50")->instance();
  const sim::ArmInstance& b = lab.arms.at("80-65-35")->instance();
  const sim::ArmInstance& c = lab.arms.at("80-50-35")->instance();
  // The 80 mm base, its two actuators, its hinges' friction and its valve channels' sensors are
  // one object in all three arms (a classifier cannot tell the arms apart by the base itself).
  for (const sim::ArmInstance* other : {&b, &c}) {
    EXPECT_EQ(a.stiffness_factor[0], other->stiffness_factor[0]);
    EXPECT_EQ(a.rest_curvature_per_m[0], other->rest_curvature_per_m[0]);
    EXPECT_EQ(a.area_factor[0], other->area_factor[0]);
    EXPECT_EQ(a.area_factor[1], other->area_factor[1]);
    EXPECT_EQ(a.friction_factor[4], other->friction_factor[4]);
    EXPECT_EQ(a.sensor_offset_psi[0], other->sensor_offset_psi[0]);
  }
  EXPECT_NE(a.stiffness_factor[0], 1.0);
  // The 65 mm segment of 80-65-50 is the middle of 80-65-35 too; the 50 mm one moves to the tip
  // of 80-50-35 and differs from the 65 mm one it replaces.
  EXPECT_EQ(a.stiffness_factor[1], b.stiffness_factor[1]);
  EXPECT_EQ(a.stiffness_factor[2], c.stiffness_factor[1]);
  EXPECT_EQ(b.stiffness_factor[2], c.stiffness_factor[2]);
  EXPECT_NE(a.stiffness_factor[1], c.stiffness_factor[1]);
  // Another arm_seed is another set of segments.
  const ArmLab other = lab_of("softarm: {arm_seed: 4}\n");
  EXPECT_NE(other.arms.at("80-65-50")->instance().stiffness_factor[0], a.stiffness_factor[0]);
}

}  // namespace
}  // namespace sb::tools
