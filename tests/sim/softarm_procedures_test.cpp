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
  // step by step (mocap noise allows small dips).
  std::vector<double> k;
  for (const auto& s : log.samples) {
    if (s.command_psi[0] == 12.0) k.push_back(s.curvature_per_m[0]);
  }
  ASSERT_GT(k.size(), 100u);
  int rising = 0;
  for (std::size_t i = 1; i < k.size(); ++i) rising += k[i] > k[i - 1] - 0.03 ? 1 : 0;
  EXPECT_GT(rising, 0.95 * static_cast<double>(k.size() - 1));
  EXPECT_LT(k.front(), -1.0);
  EXPECT_GT(k.back() - k.front(), 3.5);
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

}  // namespace
}  // namespace sb::sim
