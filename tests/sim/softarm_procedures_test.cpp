#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/softarm/procedures.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim {
namespace {

ArmSpec arm(const std::string& name) {
  return load_arm_spec(test::source_dir() / "models", name, "test");
}

TEST(SoftarmCalibrationSweep, CoversTheWholeRangeAndTheBaseRisesSteadily) {
  ArmSimulator sim(arm("80-65-50"), ArmSimOptions{}, RandomStream(21));
  const ArmLog log = calibration_sweep(sim, SweepOptions{});
  EXPECT_EQ(log.configuration, "80-65-50");
  EXPECT_EQ(log.segment_count, 3);
  EXPECT_EQ(log.markers_per_plate, 3);
  ASSERT_GT(log.samples.size(), 200u);
  const double duration = log.samples.back().stamp_s - log.samples.front().stamp_s;
  EXPECT_LT(duration, 5.0);  // a few seconds: 2,250 of them fit the time budget
  double top = 0.0;
  for (const auto& s : log.samples) {
    top = std::max(top, s.pressure_psi[0]);
    ASSERT_LE(s.pressure_psi[0], 12.0);
    EXPECT_EQ(s.pressure_psi.size(), 6u);
    EXPECT_NEAR(s.pressure_psi[2], 0.0, 0.1);  // every other actuator vents
  }
  EXPECT_GT(top, 11.5);
  EXPECT_LT(log.samples.front().pressure_psi[0], 0.2);
  EXPECT_LT(log.samples.back().pressure_psi[0], 0.5);
  // While inflating, the base curvature rises from its droop to well above zero, almost always
  // step by step (the noise of each frame's circle fit, about 0.02 1/m, allows small dips).
  std::vector<double> k;
  for (const auto& s : log.samples) {
    if (s.command_psi[0] == 12.0) k.push_back(s.curvature_per_m[0]);
  }
  ASSERT_GT(k.size(), 100u);
  int rising = 0;
  for (std::size_t i = 1; i < k.size(); ++i) rising += k[i] > k[i - 1] - 0.03 ? 1 : 0;
  EXPECT_GT(rising, 0.9 * static_cast<double>(k.size() - 1));
  EXPECT_LT(k.front(), -1.0);
  EXPECT_GT(k.back() - k.front(), 3.5);
}

// A slower pump still sweeps the whole range. While the bladder draws the air the accumulator
// took first, the line dips, and on its way up it comes back level with where it stood 0.25 s
// before: on the lab's segments (arm seed 1) at 0.5 and 0.6 of full speed that was taken for the
// relief, and the sweep vented again at about 5 psi.
TEST(SoftarmCalibrationSweep, ASlowerPumpStillSweepsTheWholeRange) {
  const ArmSpec spec = arm("80-65-50");
  const ArmSimOptions o;
  const auto model = std::make_shared<const ArmModel>(
      spec, o, draw_instance(spec, o.links_per_segment, RandomStream(1).substream("softarm/arm")));
  for (const double speed : {0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}) {
    for (const double lead : {0.2, 0.5}) {
      ArmSimulator sim(model, o, RandomStream(21));
      SweepOptions sweep;
      sweep.pump_speed = speed;
      sweep.lead_s = lead;
      const ArmLog log = calibration_sweep(sim, sweep);
      double top = 0.0;
      for (const auto& s : log.samples) top = std::max(top, s.pressure_psi[0]);
      EXPECT_GT(top, 11.5) << "pump speed " << speed << ", lead " << lead << " s";
      EXPECT_LT(log.samples.back().pressure_psi[0], 0.5);
    }
  }
}

TEST(SoftarmCalibrationSweep, BatchesAreTheSameOnAnyThreadCountAndSweepsDiffer) {
  ArmSimOptions o;
  o.links_per_segment = 4;
  const ArmSpec spec = arm("80-50-35");
  const auto model =
      std::make_shared<const ArmModel>(spec, o, draw_instance(spec, 4, RandomStream(5)));
  SweepBatchOptions b;
  b.threads = 1;
  const std::vector<ArmLog> one = calibration_sweeps(model, o, 3, b, RandomStream(9));
  b.threads = 2;
  const std::vector<ArmLog> two = calibration_sweeps(model, o, 3, b, RandomStream(9));
  ASSERT_EQ(one.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(one[i].samples.size(), two[i].samples.size());
    for (std::size_t j = 0; j < one[i].samples.size(); ++j) {
      ASSERT_EQ(one[i].samples[j].pressure_psi, two[i].samples[j].pressure_psi);
      ASSERT_EQ(one[i].samples[j].curvature_per_m, two[i].samples[j].curvature_per_m);
    }
  }
  EXPECT_NE(one[0].samples.size() == one[1].samples.size() &&
                one[0].samples[50].pressure_psi == one[1].samples[50].pressure_psi,
            true);
}

TEST(SoftarmCalibrationSweep, TheBaseSweepTellsTheConfigurationsApart) {
  // One lab: the same physical segments in every configuration. The base's droop before the
  // sweep differs between configurations by more than it varies between sweeps of one
  // configuration (halfway up the inflation the sweep-to-sweep spread of the pump speed already
  // matters as much as the load: the classifier needs the whole sequence).
  ArmSimOptions o;
  o.links_per_segment = 5;
  const RandomStream lab(13);
  std::vector<std::vector<Eigen::Vector2d>> features;
  for (const std::string name : {"80-65-50", "80-50-35"}) {
    const ArmSpec spec = arm(name);
    const auto model = std::make_shared<const ArmModel>(spec, o, draw_instance(spec, 5, lab));
    std::vector<Eigen::Vector2d> f;
    for (const ArmLog& log : calibration_sweeps(model, o, 3, SweepBatchOptions{}, lab)) {
      double droop = 0.0;
      int n = 0;
      double at_six = 0.0;
      for (const auto& s : log.samples) {
        if (s.command_psi[0] == 0.0 && s.pressure_psi[0] < 0.05 && n < 20) {
          droop += s.curvature_per_m[0];
          ++n;
        }
        if (s.command_psi[0] == 12.0 && at_six == 0.0 && s.pressure_psi[0] >= 6.0) {
          at_six = s.curvature_per_m[0];
        }
      }
      f.emplace_back(droop / n, at_six);
    }
    features.push_back(f);
  }
  for (int k = 0; k < 1; ++k) {
    double spread = 0.0;
    for (const auto& f : features) {
      for (const auto& a : f) {
        for (const auto& b : f) spread = std::max(spread, std::abs(a(k) - b(k)));
      }
    }
    const double gap = std::abs(features[0][0](k) - features[1][0](k));
    EXPECT_GT(gap, 2.0 * spread) << "feature " << k;
  }
}

TEST(SoftarmTrainingSweep, EverySegmentSweepsItsRangeUnderItsLoad) {
  ArmSimOptions o;
  o.links_per_segment = 4;
  ArmSimulator sim(arm("80-65-35"), o, RandomStream(2));
  TrainingSweepOptions t;
  t.cycles_per_segment = 1;
  const ArmLog log = training_sweep(sim, t, RandomStream(3));
  ASSERT_GT(log.samples.size(), 300u);
  for (int s = 0; s < 3; ++s) {
    const auto a = static_cast<std::size_t>(2 * s);
    double lo = 1e9;
    double hi = -1e9;
    double k_lo = 1e9;
    double k_hi = -1e9;
    for (const auto& x : log.samples) {
      if (x.command_psi[a] == 0.0) continue;  // another segment's turn
      lo = std::min(lo, x.pressure_psi[a]);
      hi = std::max(hi, x.pressure_psi[a]);
      k_lo = std::min(k_lo, x.curvature_per_m[static_cast<std::size_t>(s)]);
      k_hi = std::max(k_hi, x.curvature_per_m[static_cast<std::size_t>(s)]);
    }
    EXPECT_GT(hi - lo, 5.0) << s;
    EXPECT_GT(k_hi - k_lo, 2.0) << s;
  }
  for (const auto& x : log.samples) {
    for (const double p : x.pressure_psi) ASSERT_LE(p, 12.0);
  }
}

TEST(SoftarmTrainingSweep, TheOtherSegmentsHoldRandomPressuresWhenAsked) {
  ArmSimOptions o;
  o.links_per_segment = 4;
  TrainingSweepOptions t;
  t.cycles_per_segment = 2;
  // Samples with more than one lift actuator above 1 psi: none when the others vent.
  const auto together = [&](const TrainingSweepOptions& options) {
    ArmSimulator sim(arm("80-65-35"), o, RandomStream(2));
    const ArmLog log = training_sweep(sim, options, RandomStream(3));
    std::size_t n = 0;
    double top = 0.0;
    for (const auto& x : log.samples) {
      int up = 0;
      for (int s = 0; s < 3; ++s) up += x.pressure_psi[static_cast<std::size_t>(2 * s)] > 1.0;
      n += up > 1 ? 1 : 0;
      for (const double p : x.pressure_psi) top = std::max(top, p);
    }
    EXPECT_LE(top, 12.0);
    return std::make_pair(n, log.samples.size());
  };
  const auto alone = together(t);
  EXPECT_EQ(alone.first, 0u);
  t.others_max_psi = 8.0;
  const auto posed = together(t);
  EXPECT_GT(posed.first, posed.second / 2);
  t.others_max_psi = 13.0;  // over the actuators' rating
  ArmSimulator sim(arm("80-65-35"), o, RandomStream(2));
  EXPECT_THROW(training_sweep(sim, t, RandomStream(3)), std::invalid_argument);
}

// Root mean square of recorded minus replayed curvature of segment s over the log.
double curvature_rms(const ArmLog& a, const ArmLog& b, int s) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const double d = a.samples[i].curvature_per_m[static_cast<std::size_t>(s)] -
                     b.samples[i].curvature_per_m[static_cast<std::size_t>(s)];
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(a.samples.size()));
}

TEST(SoftarmLogReplay, ASweepReplayedOnItsOwnArmFollowsItAndOnAnotherArmDoesNot) {
  ArmSimOptions o;
  o.links_per_segment = 5;
  const ArmSpec spec = arm("80-65-50");
  const auto built =
      std::make_shared<const ArmModel>(spec, o, draw_instance(spec, 5, RandomStream(5)));
  const auto other =
      std::make_shared<const ArmModel>(spec, o, draw_instance(spec, 5, RandomStream(6)));
  ArmSimulator rig(built, o, RandomStream(21));
  const ArmLog recorded = calibration_sweep(rig, SweepOptions{});

  ArmSimulator same(built, o, RandomStream(22));
  const LogReplay replay = replay_log(same, recorded);
  ASSERT_EQ(replay.log.samples.size(), recorded.samples.size());
  EXPECT_EQ(replay.log.configuration, "80-65-50");
  double pressure_sq = 0.0;
  for (std::size_t i = 0; i < recorded.samples.size(); ++i) {
    ASSERT_EQ(replay.log.samples[i].stamp_s, recorded.samples[i].stamp_s);
    ASSERT_EQ(replay.log.samples[i].command_psi, recorded.samples[i].command_psi);
    const double d = replay.log.samples[i].pressure_psi[0] - recorded.samples[i].pressure_psi[0];
    pressure_sq += d * d;
  }
  // Two runs of one arm differ by their sensor noise only: each mocap frame's circle fit scatters
  // by a few hundredths of 1/m, each reading by the sensor's noise and quantisation.
  EXPECT_LT(std::sqrt(pressure_sq / static_cast<double>(recorded.samples.size())), 0.03);
  EXPECT_NEAR(replay.log.samples[0].pressure_psi[0], recorded.samples[0].pressure_psi[0], 0.05);
  for (int s = 0; s < 3; ++s) EXPECT_LT(curvature_rms(recorded, replay.log, s), 0.05) << s;
  // Vented lines read about 0 either way: those readings are held at 0.
  EXPECT_GT(replay.clamped_readings, 0u);
  EXPECT_LT(replay.max_clamp_psi, 0.1);
  // Afterwards the valves decide again: venting, the base's bladder empties.
  same.advance(1.0);
  EXPECT_LT(same.true_pressure_psi()[0], 0.2);

  // Another set of segments under the same pressures bends otherwise: its base segment, the one
  // the sweep inflates, is several times as far off.
  ArmSimulator elsewhere(other, o, RandomStream(22));
  const LogReplay foreign = replay_log(elsewhere, recorded);
  EXPECT_GT(curvature_rms(recorded, foreign.log, 0), 0.09);
  EXPECT_GT(curvature_rms(recorded, foreign.log, 0), 2.5 * curvature_rms(recorded, replay.log, 0));

  // Driven by valves instead: inflating the base while the log commanded it, venting otherwise
  // (the sweep's own valve sequence), decided every 10 ms on the latest recorded sample.
  ArmSimulator valved(built, o, RandomStream(23));
  ReplayOptions by_valves;
  std::size_t calls = 0, latest_seen = 0;
  bool in_order = true;
  by_valves.valves = [&](const ArmSample& now, std::size_t latest) {
    ++calls;
    in_order = in_order && latest >= latest_seen && latest < recorded.samples.size();
    latest_seen = latest;
    std::vector<ValveCommand> v(6, ValveCommand::kVent);
    if (recorded.samples[latest].command_psi[0] > 0.0) v[0] = ValveCommand::kInflate;
    EXPECT_EQ(now.pressure_psi.size(), 6u);
    return v;
  };
  const LogReplay valve_replay = replay_log(valved, recorded, by_valves);
  const double duration = recorded.samples.back().stamp_s - recorded.samples.front().stamp_s;
  EXPECT_NEAR(static_cast<double>(calls), duration / 0.01, 2.0);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(latest_seen, recorded.samples.size() - 2);
  EXPECT_LT(curvature_rms(recorded, valve_replay.log, 0), 0.07);
  by_valves.control_period_s = 0.0;
  EXPECT_THROW(replay_log(valved, recorded, by_valves), std::invalid_argument);

  ArmLog empty = recorded;
  empty.samples.clear();
  EXPECT_THROW(replay_log(same, empty), std::invalid_argument);
  ArmSimulator tip(arm("80-65-35"), o, RandomStream(3));
  EXPECT_THROW(replay_log(tip, recorded), std::invalid_argument);
  ReplayOptions bad;
  bad.lead_s = -1.0;
  EXPECT_THROW(replay_log(same, recorded, bad), std::invalid_argument);
}

}  // namespace
}  // namespace sb::sim
