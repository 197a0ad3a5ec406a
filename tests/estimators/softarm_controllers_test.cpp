// On/off valve controllers driving a toy pneumatic plant.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "estimators/softarm/controllers.hpp"
#include "estimators/softarm/quasistatic.hpp"
#include "tests/estimators/softarm_tables.hpp"

namespace {

using sb::ArmSample;
using sb::ValveCommand;
namespace softarm = sb::est::softarm;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const sb::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an sb::InputError";
  return {};
}

// Toy pneumatics, first order per actuator: inflating, the pressure relaxes towards the pump's
// 15 psi (above the 12 psi rating, so only the controller keeps it safe) with a 0.4 s time
// constant; venting, towards 0 psi with 0.3 s; holding, it stays. Steps of 10 ms.
struct ToyPlant {
  std::vector<double> pressure_psi;
  double max_seen_psi = 0.0;

  void step(const std::vector<ValveCommand>& commands) {
    const double dt = 0.01;
    for (std::size_t i = 0; i < pressure_psi.size(); ++i) {
      double& p = pressure_psi[i];
      if (commands[i] == ValveCommand::kInflate) p += (15.0 - p) * (1.0 - std::exp(-dt / 0.4));
      if (commands[i] == ValveCommand::kVent) p += (0.0 - p) * (1.0 - std::exp(-dt / 0.3));
      max_seen_psi = std::max(max_seen_psi, p);
    }
  }
};

TEST(SoftarmControllers, PressureControlSettlesInsideTheDeadbandAndStaysSafe) {
  const softarm::PressureControlOptions options;  // 0.1 psi deadband, 0 .. 12 psi
  const std::vector<double> goal =
      softarm::segment_goals_to_actuator_psi({7.5, -11.95, 12.0}, options);
  ASSERT_EQ(goal, (std::vector<double>{7.5, 0.0, 0.0, 11.95, 12.0, 0.0}));
  ToyPlant plant{{0.0, 6.0, 3.0, 0.0, 0.0, 2.0}};  // some actuators start full and must vent
  ArmSample measured;
  std::vector<ValveCommand> commands;
  for (int k = 0; k < 1500; ++k) {
    measured.pressure_psi = plant.pressure_psi;
    commands = softarm::pressure_control(goal, measured, options);
    plant.step(commands);
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < goal.size(); ++i) {
    if (goal[i] > 0.0) {
      worst = std::max(worst, std::abs(plant.pressure_psi[i] - goal[i]));
      EXPECT_EQ(commands[i], ValveCommand::kHold) << i;
    } else {
      EXPECT_LT(plant.pressure_psi[i], 1e-6) << i;  // the unpressurised actuator is vented
      EXPECT_EQ(commands[i], ValveCommand::kVent) << i;
    }
  }
  EXPECT_LE(worst, options.deadband_psi);
  EXPECT_LE(plant.max_seen_psi, 12.0);
  std::printf(
      "pressure control: worst final error %.4f psi (deadband 0.1), highest pressure "
      "%.4f psi\n",
      worst, plant.max_seen_psi);
}

// Toy pneumatics with the board's tube: the sensor reads a small accumulator that the valve fills
// from the pump (towards 15 psi, 40 ms time constant) or vents (30 ms), and a laminar tube (50 ms)
// feeds the bladder, six times the accumulator's volume, so the reading runs ahead of the bladder
// while air flows and relaxes towards it afterwards. Euler substeps of 1 ms in 10 ms ticks.
struct TubePlant {
  std::vector<double> accumulator_psi;
  std::vector<double> bladder_psi;
  std::vector<double> vented_psi_s;  // air dumped per actuator (the integral of the vent flow)

  explicit TubePlant(std::size_t n)
      : accumulator_psi(n, 0.0), bladder_psi(n, 0.0), vented_psi_s(n, 0.0) {}
  void step(const std::vector<ValveCommand>& commands) {
    const double dt = 1e-3;
    for (int sub = 0; sub < 10; ++sub) {
      for (std::size_t i = 0; i < accumulator_psi.size(); ++i) {
        double& a = accumulator_psi[i];
        double& b = bladder_psi[i];
        double valve = 0.0;
        if (commands[i] == ValveCommand::kInflate) valve = (15.0 - a) / 0.04;
        if (commands[i] == ValveCommand::kVent) valve = -a / 0.03;
        if (valve < 0.0) vented_psi_s[i] -= valve * dt;
        const double tube = (a - b) / 0.05;
        a += (valve - tube) * dt;
        b += tube / 6.0 * dt;
      }
    }
  }
};

TEST(SoftarmControllers, TheSettlingLoopReachesTheBladderThroughTheTubeWithoutReversing) {
  const std::vector<double> goal = {6.0, 0.0, 3.0, 0.0, 9.0, 0.0};
  const auto drive = [&](bool settling, int& reversals, TubePlant& plant) {
    softarm::PressureLoopOptions loop_options;
    loop_options.settling = settling;
    softarm::PressureLoop loop({}, loop_options);  // 0.1 psi band, 2 psi/s settle rate
    std::vector<ValveCommand> last(goal.size(), ValveCommand::kHold);  // the first decision
    ArmSample measured;
    reversals = 0;
    for (int k = 0; k < 1500; ++k) {  // 15 s
      measured.pressure_psi = plant.accumulator_psi;
      const std::vector<ValveCommand> c = loop.step(goal, measured, 0.01);
      for (std::size_t i = 0; i < c.size(); ++i) {
        const bool flip = (c[i] == ValveCommand::kInflate && last[i] == ValveCommand::kVent) ||
                          (c[i] == ValveCommand::kVent && last[i] == ValveCommand::kInflate);
        reversals += flip && goal[i] > 0.0 ? 1 : 0;
      }
      last = c;
      plant.step(c);
    }
  };
  int direct_reversals = 0;
  int settling_reversals = 0;
  TubePlant direct(goal.size());
  TubePlant settling(goal.size());
  drive(false, direct_reversals, direct);
  drive(true, settling_reversals, settling);
  double direct_worst = 0.0;
  double settling_worst = 0.0;
  double direct_vented = 0.0;
  double settling_vented = 0.0;
  for (std::size_t i = 0; i < goal.size(); i += 2) {
    direct_worst = std::max(direct_worst, std::abs(direct.bladder_psi[i] - goal[i]));
    settling_worst = std::max(settling_worst, std::abs(settling.bladder_psi[i] - goal[i]));
    direct_vented += direct.vented_psi_s[i];
    settling_vented += settling.vented_psi_s[i];
  }
  // Deciding on each reading alone, the valves flip between inflate and vent nearly every tick
  // and the bladders end off by up to a psi; the settling loop never flips a valve, dumps almost
  // no air, and leaves every bladder inside the hold band.
  EXPECT_GT(direct_reversals, 1000);
  EXPECT_GT(direct_worst, 0.8);
  EXPECT_EQ(settling_reversals, 0);
  EXPECT_LE(settling_worst, 0.1);
  EXPECT_LT(settling_vented, 0.01 * direct_vented);
  std::printf(
      "tube plant: direct loop %d reversals, worst bladder error %.3f psi; settling loop %d, "
      "%.3f psi, %.1f%% of the vented air\n",
      direct_reversals, direct_worst, settling_reversals, settling_worst,
      100.0 * settling_vented / direct_vented);
}

TEST(SoftarmControllers, ThePressureLoopRejectsBadOptionsAndSteps) {
  softarm::PressureLoopOptions bad;
  bad.settle_psi_per_s = 0.0;
  EXPECT_NE(
      error_of([&] { softarm::PressureLoop({}, bad); }).find("settle rate 0 psi/s; expected > 0"),
      std::string::npos);
  softarm::PressureControlOptions no_band;
  no_band.deadband_psi = -0.1;
  EXPECT_NE(error_of([&] {
              softarm::PressureLoop loop(no_band);
            }).find("deadband -0.1 psi; expected > 0"),
            std::string::npos);
  softarm::PressureLoop loop;
  ArmSample m;
  m.pressure_psi = {5.0, 0.0};
  EXPECT_EQ(loop.step({4.0, 0.0}, m, 0.01),
            (std::vector<ValveCommand>{ValveCommand::kVent, ValveCommand::kVent}));
  EXPECT_NE(error_of([&] {
              loop.step({4.0, 0.0}, m, -0.01);
            }).find("time step -0.01 s"),
            std::string::npos);
  m.pressure_psi = {5.0, 0.0, 0.0, 0.0};
  EXPECT_NE(error_of([&] {
              loop.step({4.0, 0.0, 0.0, 0.0}, m, 0.01);
            }).find("4 pressure goals after 2 in the last sample"),
            std::string::npos);
  // Venting, the reading crosses the band to below it: held, not inflated.
  m.pressure_psi = {3.5, 0.0};
  EXPECT_EQ(loop.step({4.0, 0.0}, m, 0.01)[0], ValveCommand::kHold);
  // Held, the reading still rising through the tube (0.05 psi in 10 ms): held.
  m.pressure_psi = {3.55, 0.0};
  EXPECT_EQ(loop.step({4.0, 0.0}, m, 0.01)[0], ValveCommand::kHold);
  // Settled (0.01 psi in 10 ms, under 2 psi/s) and below the band: inflated.
  m.pressure_psi = {3.56, 0.0};
  EXPECT_EQ(loop.step({4.0, 0.0}, m, 0.01)[0], ValveCommand::kInflate);
  // The goal checks are pressure_control's.
  EXPECT_NE(error_of([&] {
              loop.step({12.5, 0.0}, m, 0.01);
            }).find("goal 12.5 psi of actuator 0 is outside the safe 0 .. 12 psi"),
            std::string::npos);
}

TEST(SoftarmControllers, QuasistaticGoalsReachTheCurvatureOfAnUnloadedPlant) {
  // The plant's segments obey the quasistatic model itself; the goals come from its inverse.
  const softarm::QuasistaticModel q(
      softarm::ActuatorCurves(sb::test::tabulate(sb::test::linear_force_n)));
  const std::vector<double> width_m = {0.080, 0.065, 0.050};
  const std::vector<double> goal_k = {1.5, -2.0, 3.0};
  std::vector<double> model_psi;
  for (std::size_t s = 0; s < 3; ++s) {
    model_psi.push_back(std::copysign(q.pressure_psi(goal_k[s], width_m[s]), goal_k[s]));
  }
  const std::vector<double> goal = softarm::model_goals_to_actuator_psi(model_psi);
  ToyPlant plant{std::vector<double>(6, 0.0)};
  ArmSample measured;
  for (int k = 0; k < 1500; ++k) {
    measured.pressure_psi = plant.pressure_psi;
    plant.step(softarm::pressure_control(goal, measured));
  }
  for (std::size_t s = 0; s < 3; ++s) {
    const double p = plant.pressure_psi[2 * s] + plant.pressure_psi[2 * s + 1];
    const double k = (goal_k[s] < 0 ? -1.0 : 1.0) * q.curvature_per_m(p, width_m[s]);
    // Within the deadband's worth of curvature: 0.1 psi times dkappa/dP at this width.
    const double slope = q.max_curvature_per_m(width_m[s]) / 12.0;
    EXPECT_NEAR(k, goal_k[s], 0.1 * slope * 1.0001) << s;
  }
}

TEST(SoftarmControllers, CurvatureControlSettlesAndNeverInflatesAtTheRating) {
  // Toy segments: kappa = 0.5 (P_lift - P_down) - 0.3 1/m (0.3 1/m of droop). The last goal needs
  // 20.6 psi: the loop must stop inflating at 12 psi and hold.
  const std::vector<double> goal_k = {2.0, -1.5, 0.0, 10.0};
  ToyPlant plant{std::vector<double>(8, 0.0)};
  ArmSample measured;
  const softarm::CurvatureControlOptions options;  // 0.05 1/m
  std::vector<ValveCommand> commands;
  const auto curvatures = [&] {
    std::vector<double> k;
    for (std::size_t s = 0; s < goal_k.size(); ++s) {
      k.push_back(0.5 * (plant.pressure_psi[2 * s] - plant.pressure_psi[2 * s + 1]) - 0.3);
    }
    return k;
  };
  for (int k = 0; k < 2000; ++k) {
    measured.pressure_psi = plant.pressure_psi;
    measured.curvature_per_m = curvatures();
    commands = softarm::curvature_control(goal_k, measured, options);
    plant.step(commands);
  }
  const std::vector<double> k = curvatures();
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_LE(std::abs(k[s] - goal_k[s]), options.deadband_per_m) << s;
  }
  // Goal sides: lift for 2.0, 0.0 and 10.0; the opposite actuator for -1.5. Others vented.
  EXPECT_GT(plant.pressure_psi[0], 4.0);
  EXPECT_LT(plant.pressure_psi[2], 1e-6);
  EXPECT_GT(plant.pressure_psi[3], 2.0);
  EXPECT_GT(plant.pressure_psi[4], 0.4);
  EXPECT_EQ(commands[1], ValveCommand::kVent);
  EXPECT_EQ(commands[7], ValveCommand::kVent);
  // The unreachable goal: held at the rating, never inflated from 12 psi or above (one 10 ms
  // inflation step from just below 12 psi adds at most 0.075 psi).
  EXPECT_EQ(commands[6], ValveCommand::kHold);
  EXPECT_GE(plant.pressure_psi[6], 12.0);
  EXPECT_LT(plant.max_seen_psi, 12.075);
  std::printf(
      "curvature control: errors %.4f %.4f %.4f 1/m (deadband 0.05); unreachable goal "
      "held at %.4f psi\n",
      k[0] - goal_k[0], k[1] - goal_k[1], k[2] - goal_k[2], plant.pressure_psi[6]);
}

TEST(SoftarmControllers, CascadedCurvatureControlSettlesThroughTheLagAndStaysSafe) {
  // Toy segments with a tube: the curvature follows g (P_lift - P_down) - 0.3 1/m with a 0.15 s
  // lag, at g = 0.3 and 1.0 1/m per psi (a stiff and a soft width). The unreachable last goal
  // needs 20.6 psi at g = 0.5: the pressure goal must stop at 12 psi and the plant stay there.
  const std::vector<double> goal_k = {2.0, -1.5, 0.5, 10.0};
  const std::vector<double> g = {0.3, 1.0, 1.0, 0.5};
  ToyPlant plant{std::vector<double>(8, 0.0)};
  plant.pressure_psi[3] = 2.0;  // segment 1 starts bent down: the loop starts from there
  std::vector<double> k(goal_k.size(), -0.3);
  k[1] = 1.0 * (0.0 - 2.0) - 0.3;
  softarm::CascadedCurvatureControl control(goal_k);  // gain 6, proportional 3, 0.1 psi band
  ArmSample measured;
  std::vector<double> mean_error(goal_k.size(), 0.0);
  const int ticks = 400;  // 4 s at 100 Hz, the experiments' drive
  for (int t = 0; t < ticks; ++t) {
    measured.pressure_psi = plant.pressure_psi;
    measured.curvature_per_m = k;
    plant.step(control.step(measured, 0.01));
    for (std::size_t s = 0; s < k.size(); ++s) {
      const double target =
          g[s] * (plant.pressure_psi[2 * s] - plant.pressure_psi[2 * s + 1]) - 0.3;
      k[s] += (target - k[s]) * (1.0 - std::exp(-0.01 / 0.15));
      if (t >= ticks - 50) mean_error[s] += (k[s] - goal_k[s]) / 50.0;
    }
  }
  // Over the last 0.5 s each reachable segment is within 0.03 1/m of its goal on average: about
  // one 10 ms inflation step of the toy valve (0.1-0.2 psi) times the stiff segment's slope.
  for (std::size_t s = 0; s < 3; ++s) EXPECT_LT(std::abs(mean_error[s]), 0.03) << s;
  // Each loop works its goal's side; the other actuator is vented.
  EXPECT_LT(plant.pressure_psi[1], 1e-6);
  EXPECT_LT(plant.pressure_psi[2], 1e-6);
  EXPECT_GT(plant.pressure_psi[3], 1.0);
  EXPECT_EQ(control.goal_psi()[2], 0.0);
  // The unreachable goal: the integral stops at the rating, the plant holds within one step of it.
  EXPECT_EQ(control.goal_psi()[6], 12.0);
  EXPECT_GE(plant.pressure_psi[6], 11.9);
  EXPECT_LT(plant.max_seen_psi, 12.1 + 0.075);
  std::printf("cascaded curvature control: mean errors %.4f %.4f %.4f 1/m over the last 0.5 s\n",
              mean_error[0], mean_error[1], mean_error[2]);
}

TEST(SoftarmControllers, CascadedCurvatureControlLiftsADroopingSegmentToItsGoal) {
  // A segment that droops to -0.3 1/m under its load, vented: a goal of -0.1 1/m needs 0.67 psi
  // on the lift actuator (0.3 1/m per psi), though the goal bends down. Choosing the actuator by
  // the goal's sign would only ever pressurise the other one and leave it at -0.3.
  const std::vector<double> goal_k = {-0.1};
  ToyPlant plant{std::vector<double>(2, 0.0)};
  double k = -0.3;
  softarm::CascadedCurvatureControl control(goal_k);
  ArmSample measured;
  double mean_error = 0.0;
  const int ticks = 400;
  for (int t = 0; t < ticks; ++t) {
    measured.pressure_psi = plant.pressure_psi;
    measured.curvature_per_m = {k};
    plant.step(control.step(measured, 0.01));
    const double target = 0.3 * (plant.pressure_psi[0] - plant.pressure_psi[1]) - 0.3;
    k += (target - k) * (1.0 - std::exp(-0.01 / 0.15));
    if (t >= ticks - 50) mean_error += (k - goal_k[0]) / 50.0;
  }
  EXPECT_LT(std::abs(mean_error), 0.03);
  EXPECT_GT(plant.pressure_psi[0], 0.4);
  EXPECT_LT(plant.pressure_psi[1], 1e-6);
  std::printf("drooping segment: mean error %.4f 1/m with %.3f psi on the lift actuator\n",
              mean_error, plant.pressure_psi[0]);
}

TEST(SoftarmControllers, CascadedCurvatureControlRejectsBadGainsAndInputs) {
  softarm::CascadedCurvatureOptions bad;
  bad.gain_psi_per_m_s = 0.0;
  EXPECT_NE(error_of([&] {
              softarm::CascadedCurvatureControl({1.0}, bad);
            }).find("gain 0 psi/(1/m s); expected > 0"),
            std::string::npos);
  bad = {};
  bad.proportional_psi_per_m = -1.0;
  EXPECT_NE(error_of([&] {
              softarm::CascadedCurvatureControl({1.0}, bad);
            }).find("proportional gain -1 psi/(1/m); expected >= 0"),
            std::string::npos);
  bad = {};
  bad.pressure.deadband_psi = 0.0;
  EXPECT_NE(error_of([&] {
              softarm::CascadedCurvatureControl({1.0}, bad);
            }).find("deadband 0 psi; expected > 0"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              softarm::CascadedCurvatureControl({1.0, std::nan("")});
            }).find("goal of segment 1 is nan 1/m"),
            std::string::npos);
  softarm::CascadedCurvatureControl control({1.0, -1.0});
  ArmSample m;
  m.pressure_psi = {0, 0, 0, 0};
  m.curvature_per_m = {0.0};
  EXPECT_NE(error_of([&] {
              control.step(m, 0.01);
            }).find("1 measured curvatures for the curvature goals, expected 2"),
            std::string::npos);
  m.curvature_per_m = {0.0, std::nan("")};
  EXPECT_NE(error_of([&] {
              control.step(m, 0.01);
            }).find("measured curvature of segment 1 is not finite"),
            std::string::npos);
  m.curvature_per_m = {0.0, 0.0};
  m.pressure_psi = {0, 0, 0, std::nan("")};
  EXPECT_NE(error_of([&] {
              control.step(m, 0.01);
            }).find("measured pressure of actuator 3 is not finite"),
            std::string::npos);
  m.pressure_psi = {0, 0, 0, 0};
  EXPECT_NE(error_of([&] { control.step(m, -0.01); }).find("time step -0.01 s; expected >= 0"),
            std::string::npos);
}

TEST(SoftarmControllers, GoalsOutsideTheSafeRangeAreRejected) {
  ArmSample m;
  m.pressure_psi = {0, 0, 0, 0};
  EXPECT_NE(error_of([&] {
              softarm::pressure_control({0, 0, 0, 12.5}, m);
            })
                .find("pressure control: goal 12.5 psi of actuator 3 is outside the safe "
                      "0 .. 12 psi"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              softarm::pressure_control({-1, 0, 0, 0}, m);
            }).find("goal -1 psi of actuator 0 is outside the safe 0 .. 12 psi"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              softarm::pressure_control({0, 0, 3, 4}, m);
            }).find("segment 1 has goals 3 and 4 psi on both actuators"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              softarm::pressure_control({0, 0}, m);
            }).find("4 measured pressures for the pressure goals, expected 2"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              softarm::segment_goals_to_actuator_psi({3.0, -13.0});
            })
                .find("segment 1 pressure goal -13 psi: its magnitude is outside the safe "
                      "0 .. 12 psi"),
            std::string::npos);
  softarm::PressureControlOptions bad;
  bad.deadband_psi = 0.0;
  EXPECT_NE(error_of([&] {
              softarm::pressure_control({0, 0, 0, 0}, m, bad);
            }).find("deadband 0 psi; expected > 0"),
            std::string::npos);
  m.curvature_per_m = {0.0};
  EXPECT_NE(error_of([&] {
              softarm::curvature_control({0.0, 1.0}, m);
            }).find("1 measured curvatures for the curvature goals, expected 2"),
            std::string::npos);
}

TEST(SoftarmControllers, ModelGoalsAreClampedOntoTheirActuator) {
  // The sign of u picks the actuator: a loaded segment whose straight goal needs lift gets it on
  // the lift actuator, one held below its droop on the other.
  EXPECT_EQ(softarm::model_goals_to_actuator_psi({14.0, -3.5, 0.0, 2.25, -12.5}),
            (std::vector<double>{12.0, 0.0, 0.0, 3.5, 0.0, 0.0, 2.25, 0.0, 0.0, 12.0}));
  EXPECT_NE(error_of([] {
              softarm::model_goals_to_actuator_psi({1.0, std::nan("")});
            }).find("model pressure of segment 1 is nan psi"),
            std::string::npos);
  // A vent goal (0) stays allowed when the safe range starts above 0.
  softarm::PressureControlOptions from_one;
  from_one.min_pressure_psi = 1.0;
  EXPECT_EQ(softarm::segment_goals_to_actuator_psi({0.0, -4.0}, from_one),
            (std::vector<double>{0.0, 0.0, 0.0, 4.0}));
  EXPECT_NE(error_of([&] {
              softarm::segment_goals_to_actuator_psi({0.5}, from_one);
            }).find("magnitude is outside the safe 1 .. 12 psi"),
            std::string::npos);
  EXPECT_EQ(softarm::clamp_goal_psi(-0.4), 0.0);
  EXPECT_EQ(softarm::clamp_goal_psi(12.0001), 12.0);
  EXPECT_EQ(softarm::clamp_goal_psi(6.25), 6.25);
  EXPECT_NE(error_of([] { softarm::clamp_goal_psi(std::nan("")); }).find("nan psi"),
            std::string::npos);
}

}  // namespace
