// The simulated lab of the soft-arm experiments: one set of built segments staged into every
// configuration, as the seed's lab staged its arms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/scenario/schema.hpp"
#include "estimators/softarm/actuator_curves.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/softarm/arm_drive.hpp"
#include "tools/softarm/arm_experiments.hpp"
#include "tools/softarm/arm_models.hpp"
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

TEST(SoftarmLab, TheRunRecordsEveryBuiltSegmentOnceByWidth) {
  scenario::Section root;
  add_arm_lab_schema(root.add_section("softarm", "the lab"));
  const scenario::Value v =
      scenario::validate(scenario::parse_yaml("softarm: {arm_seed: 3}\n", "lab.yaml"), root);
  const ArmLab lab = make_arm_lab(v.at("softarm"), RandomStream(5));
  RunContext ctx(v, "unused", RandomStream(5));
  record_built_segments(lab, ctx);
  const nlohmann::json& m = ctx.metrics.at("built_segments");
  const sim::ArmInstance& a = lab.arms.at("80-65-50")->instance();
  const sim::ArmInstance& c = lab.arms.at("80-50-35")->instance();
  EXPECT_EQ(m.at("arm_seed").get<int>(), 3);
  // Segment s of an arm has the lift actuator 2s and the opposite one 2s + 1.
  EXPECT_EQ(m.at("80mm").at("stiffness_factor").get<double>(), a.stiffness_factor[0]);
  EXPECT_EQ(m.at("65mm").at("rest_curvature_per_m").get<double>(), a.rest_curvature_per_m[1]);
  EXPECT_EQ(m.at("50mm").at("lift_area_factor").get<double>(), a.area_factor[4]);
  EXPECT_EQ(m.at("50mm").at("opposite_area_factor").get<double>(), a.area_factor[5]);
  EXPECT_EQ(m.at("35mm").at("lift_area_factor").get<double>(), c.area_factor[4]);
  double friction = 0.0;  // the 35 mm tip's hinges: the last 10 of 80-50-35
  for (std::size_t k = 20; k < 30; ++k) friction += c.friction_factor[k] / 10.0;
  EXPECT_NEAR(m.at("35mm").at("mean_friction_factor").get<double>(), friction, 1e-12);
  EXPECT_EQ(m.at("sensor_offset_psi").get<std::vector<double>>(), a.sensor_offset_psi);
  // One row a width, base first.
  ASSERT_EQ(ctx.tables.size(), 1u);
  const auto& rows = ctx.tables.front().rows();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(std::get<std::string>(rows[0][0]), "80 mm");
  EXPECT_EQ(std::get<std::string>(rows[3][0]), "35 mm");
  EXPECT_EQ(std::get<double>(rows[3][3]), c.area_factor[4]);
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

// The quasistatic model of the lab's actuator and the shipped posed networks of 80-65-50's widths.
ArmModels shipped_posed_models(const ArmLab& lab) {
  ArmModels models;
  const sim::ArmSpec& spec = lab.spec("80-65-50");
  models.qs.emplace(est::softarm::ActuatorCurves(
      sim::characterise_actuator(spec, sim::CharacterisationOptions{})));
  for (int w : {80, 65, 50})
    models.posed_load.emplace(
        w, est::LoadModel::load((test::source_dir() / "models" / "weights" /
                                 load_network_file(est::LoadModelInputs::kLoadStateAndPose, w))
                                    .string()));
  return models;
}

TEST(SoftarmLab, APosedNetworkExpectsAVentedLoadedSegmentToDroopWhereTheArmDoes) {
  // Only the 65 mm segment of 80-65-50 has a goal; the base and the tip are vented. The posed
  // network reads the base's curvature as the tilt under the 65 mm segment, so it must expect the
  // base's droop, not the straight line of a zero goal. The lab's default arms are the ones the
  // shipped networks were trained on.
  const ArmLab lab = lab_of("softarm: {}\n");
  const ArmModels models = shipped_posed_models(lab);
  const ArmConfiguration c = parse_arm_configuration("80-65-50", "test");
  const std::vector<double> goal = {0.0, 1.5, 0.0};
  const std::vector<bool> active = {false, true, false};
  const ArmMethod posed = ArmMethod::kQuasistaticPosedLoad;

  const std::vector<double> expected = models.expected_curvatures_per_m(posed, c, goal, active);
  ASSERT_EQ(expected.size(), 3u);
  EXPECT_EQ(expected[1], 1.5);
  EXPECT_LT(expected[0], -0.5);  // the base droops under the two segments it carries
  // A vented segment rests where the model asks for no pressure.
  EXPECT_NEAR(
      models.pressure_psi(posed, 80, arm_load_state(c, 0), expected[0], segment_pose(expected, 0)),
      0.0, 1e-3);
  // The other methods read no pose: the goals come back as they are.
  EXPECT_EQ(models.expected_curvatures_per_m(ArmMethod::kQuasistatic, c, goal, active), goal);
  EXPECT_THROW(models.expected_curvatures_per_m(posed, c, goal, {true, false}),
               std::invalid_argument);

  // Driven: the vented actuators get no pressure, and the base droops where the model expected.
  const std::vector<double> psi =
      models.actuator_goals_psi(posed, c, goal, lab.drive.pressure, active);
  EXPECT_EQ(psi[0] + psi[1] + psi[4] + psi[5], 0.0);
  EXPECT_GT(psi[2], 0.0);
  ArmDriveOptions options = lab.drive;
  options.duration_s = 12.0;
  const auto arm = lab.simulator("vented-pose-test", "80-65-50", 0);
  const ArmDriveResult r = drive_to_pressures(*arm, psi, options);
  EXPECT_NEAR(r.curvature_per_m[0], expected[0], 0.1);
  EXPECT_NEAR(r.curvature_per_m[2], expected[2], 0.1);
  EXPECT_NEAR(r.curvature_per_m[1], 1.5, 0.05);
  // Read as straight (every segment active, the vented ones' goals 0), the base's droop is
  // missing from the pose, and the 65 mm segment lands farther from its goal.
  std::vector<double> straight = models.actuator_goals_psi(posed, c, goal, lab.drive.pressure);
  straight[0] = straight[1] = straight[4] = straight[5] = 0.0;
  const auto arm2 = lab.simulator("vented-pose-test", "80-65-50", 0);
  const ArmDriveResult s = drive_to_pressures(*arm2, straight, options);
  EXPECT_LT(std::fabs(r.curvature_per_m[1] - 1.5), std::fabs(s.curvature_per_m[1] - 1.5));
  std::printf(
      "vented base: expected %.3f 1/m, arm %.3f; 65 mm segment %.3f for 1.5 (read as "
      "straight: %.3f)\n",
      expected[0], r.curvature_per_m[0], r.curvature_per_m[1], s.curvature_per_m[1]);
}

TEST(SoftarmLab, AGoalBeyondTheReachPosesTheOthersNoFartherThanTheReach) {
  // A base goal of 100 1/m is out of reach: the base stops short of it, so the posed networks of
  // the other segments read it at most at the quasistatic reach, and their commands are those of
  // a base goal at the reach (not full pressure on the wrong actuator).
  const ArmLab lab = lab_of("softarm: {}\n");
  const ArmModels models = shipped_posed_models(lab);
  const ArmConfiguration c = parse_arm_configuration("80-65-50", "test");
  const ArmMethod posed = ArmMethod::kQuasistaticPosedLoad;
  const double reach = models.qs->max_curvature_per_m(0.080);
  const std::vector<double> far = {100.0, 2.0, 1.0}, at_reach = {reach, 2.0, 1.0};
  const std::vector<double> pose = models.expected_curvatures_per_m(posed, c, far, {});
  EXPECT_EQ(pose[0], reach);
  EXPECT_EQ(pose[1], 2.0);
  const std::vector<double> a = models.actuator_goals_psi(posed, c, far, lab.drive.pressure);
  const std::vector<double> b = models.actuator_goals_psi(posed, c, at_reach, lab.drive.pressure);
  for (std::size_t i = 2; i < 6; ++i) EXPECT_EQ(a[i], b[i]) << i;
  EXPECT_GT(a[2], 0.0);  // the 65 mm segment's lift actuator, for a goal of 2 1/m
  EXPECT_EQ(a[3], 0.0);
  EXPECT_EQ(a[0], 12.0);  // the base's own goal is clamped
}

// softarm.calibration_sweep draws each sweep's pump speed and lead from a stream of its own: a
// slower pump inflates longer, the lead moves the inflation's start, and the sensors' noise is the
// noise of the same sweep without the draws.
TEST(SoftarmLab, CalibrationSweepsDrawTheirPumpSpeedAndLeadWhenAsked) {
  const std::string cfg = "80-65-50";
  const ArmLab alike = lab_of("softarm: {configurations: [80-65-50]}\n");
  const ArmLab varied = lab_of(
      "softarm: {configurations: [80-65-50], calibration_sweep: {pump_speed_min: 0.4, "
      "lead_jitter_s: 0.3}}\n");
  const std::size_t n = 4;
  const std::vector<ArmLog> a = simulate_calibration_sweeps(alike, cfg, "test", 0, n);
  const std::vector<ArmLog> b = simulate_calibration_sweeps(varied, cfg, "test", 0, n);
  // The time of the first sample that inflates, and how long the inflation lasts.
  const auto inflation = [](const ArmLog& log) {
    double start = -1.0;
    double end = -1.0;
    for (const ArmSample& s : log.samples) {
      if (s.command_psi[0] > 0.0) {
        if (start < 0.0) start = s.stamp_s;
        end = s.stamp_s;
      }
    }
    return std::pair<double, double>(start - log.samples.front().stamp_s, end - start);
  };
  const double frame = 1.0 / 120.0;
  std::vector<std::pair<double, double>> speed_and_length;
  for (std::size_t i = 0; i < n; ++i) {
    RandomStream draws = varied.stream("test", cfg, i).substream("calibration_sweep");
    const double speed = draws.uniform(0.4, 1.0);
    const double lead = 0.2 + draws.uniform(0.0, 0.3);
    const auto [start_a, length_a] = inflation(a[i]);
    const auto [start_b, length_b] = inflation(b[i]);
    // The phase turns on the first sample at or after the lead; the next sample carries its
    // command.
    EXPECT_GE(start_a, 0.2) << i;
    EXPECT_LE(start_a, 0.2 + 2.0 * frame) << i;
    EXPECT_GE(start_b, lead) << i;
    EXPECT_LE(start_b, lead + 2.0 * frame) << i;
    speed_and_length.emplace_back(speed, length_b);
    if (speed < 0.9) {
      EXPECT_GT(length_b, 1.05 * length_a) << i << " at pump speed " << speed;
    }
    EXPECT_EQ(a[i].samples.front().pressure_psi, b[i].samples.front().pressure_psi) << i;
  }
  std::sort(speed_and_length.begin(), speed_and_length.end());
  for (std::size_t i = 1; i < n; ++i) {
    EXPECT_GE(speed_and_length[i - 1].second, speed_and_length[i].second)
        << "a slower pump inflates at least as long";
  }
  EXPECT_LT(speed_and_length.front().first, 0.9);  // the draws include a slow pump
}

}  // namespace
}  // namespace sb::tools
