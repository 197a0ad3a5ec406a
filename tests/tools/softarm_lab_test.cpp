// The simulated lab of the soft-arm experiments: one set of built segments staged into every
// configuration, as the seed's lab staged its arms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/scenario/schema.hpp"
#include "tools/softarm/arm_drive.hpp"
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

TEST(SoftarmLab, TheSettlingPressureLoopBringsEveryActuatorOfTheArmToItsGoal) {
  // Three lift actuators inflated together from one pump for 12 s. Deciding on each board-side
  // reading alone, the tube lag makes two valves flip between inflate and vent, each flip dumps
  // air, and the third actuator starves far below its goal; the settling loop brings all three
  // inside the hold band (plus the sensors' offsets).
  const ArmLab lab = lab_of("softarm: {arm_seed: 3}\n");
  const std::vector<double> goal = {6.1, 0.0, 7.9, 0.0, 6.1, 0.0};
  const auto worst_error = [&](bool settling) {
    ArmDriveOptions options = lab.drive;
    options.duration_s = 12.0;
    options.pressure_loop.settling = settling;
    const auto arm = lab.simulator("pressure-loop-test", "80-65-50", 0);
    const ArmDriveResult r = drive_to_pressures(*arm, goal, options);
    double worst = 0.0;
    for (std::size_t i = 0; i < goal.size(); i += 2)
      worst = std::max(worst, std::abs(r.pressure_psi[i] - goal[i]));
    return worst;
  };
  const double direct = worst_error(false);
  const double settling = worst_error(true);
  EXPECT_GT(direct, 1.0);
  EXPECT_LT(settling, 0.15);
  std::printf("whole-arm pressure drive: worst actuator error %.3f psi direct, %.3f settling\n",
              direct, settling);
}

}  // namespace
}  // namespace sb::tools
