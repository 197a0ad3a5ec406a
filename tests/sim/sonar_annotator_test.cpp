#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/error.hpp"
#include "core/geometry/sonar_polar.hpp"
#include "sim/sonar/annotator.hpp"

namespace sb::sim {
namespace {

// A frame whose truth is set by hand: 128 beams over +-0.5 rad, 400 bins from 1 m in 1 cm steps,
// background 10 counts.
SonarFrame frame_with(std::vector<SonarFeatureTruth> features, bool informative) {
  SonarFrame f;
  f.ping.intensity = SonarPing::Image::Constant(400, 128, 10.0f);
  for (int b = 0; b < 128; ++b) f.ping.bearings_rad.push_back(-0.5f + b / 127.0f);
  for (int r = 0; r < 400; ++r) f.ping.ranges_m.push_back(1.0f + 0.01f * static_cast<float>(r));
  f.has_truth = true;
  f.labelled = true;
  f.informative = informative;
  f.features = std::move(features);
  for (std::size_t i = 0; i < f.features.size(); ++i) f.features[i].feature = static_cast<int>(i);
  return f;
}

// A feature at pixel (beam, bin) of frame_with's grid.
SonarFeatureTruth at_pixel(double beam, double bin, bool in_view, bool visible) {
  SonarFeatureTruth t;
  t.bearing_rad = -0.5 + beam / 127.0;
  t.range_m = 1.0 + 0.01 * bin;
  t.in_view = in_view;
  t.visible = visible;
  return t;
}

TEST(SonarAnnotator, ClickNoiseAndDurationMatchTheOptions) {
  const SonarFrame frame =
      frame_with({at_pixel(40.0, 120.0, true, true), at_pixel(90.0, 300.0, true, true)}, true);
  AnnotatorOptions o;
  o.click_sigma_px = 1.5;
  RandomStream rng(17);
  const int n = 4000;
  double sum_d = 0, sum_d2 = 0, sum_e = 0, sum_e2 = 0;
  for (int i = 0; i < n; ++i) {
    const SonarAnnotation a = annotate(frame, static_cast<std::size_t>(i), o, rng);
    ASSERT_EQ(a.clicks.size(), 2u);
    EXPECT_EQ(a.frame, static_cast<std::size_t>(i));
    sum_d += a.duration_s;
    sum_d2 += a.duration_s * a.duration_s;
    for (const SonarClick& c : a.clicks) {
      const double beam = c.feature == 0 ? 40.0 : 90.0, bin = c.feature == 0 ? 120.0 : 300.0;
      for (double e : {c.beam - beam, c.bin - bin}) {
        sum_e += e;
        sum_e2 += e * e;
      }
      // Range and bearing are the ping's tables at the clicked pixel.
      EXPECT_NEAR(c.range_m, geom::range_of_bin(frame.ping, c.bin), 1e-9);
      EXPECT_NEAR(c.bearing_rad, geom::bearing_of_beam(frame.ping, c.beam), 1e-9);
    }
  }
  const double m = 4.0 * n;
  const double mean_e = sum_e / m, std_e = std::sqrt(sum_e2 / m - mean_e * mean_e);
  EXPECT_NEAR(mean_e, 0.0, 0.05);
  EXPECT_NEAR(std_e, o.click_sigma_px, 0.1 * o.click_sigma_px);
  const double mean_d = sum_d / n, std_d = std::sqrt(sum_d2 / n - mean_d * mean_d);
  EXPECT_NEAR(mean_d, 2.63, 0.02);
  EXPECT_NEAR(std_d, 0.23, 0.023);
}

TEST(SonarAnnotator, SameSeedSameClicks) {
  const SonarFrame frame =
      frame_with({at_pixel(10.5, 50.0, true, true), at_pixel(60.0, 200.0, true, false),
                  at_pixel(100.0, 350.0, true, true)},
                 true);
  RandomStream a(5), b(5), c(6);
  const SonarAnnotation x = annotate(frame, 3, {}, a);
  const SonarAnnotation y = annotate(frame, 3, {}, b);
  const SonarAnnotation z = annotate(frame, 3, {}, c);
  ASSERT_EQ(x.clicks.size(), 2u);  // informative: the invisible feature is not clicked
  ASSERT_EQ(y.clicks.size(), 2u);
  EXPECT_EQ(x.clicks[1].feature, 2);
  EXPECT_EQ(std::memcmp(&x.duration_s, &y.duration_s, sizeof(double)), 0);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(std::memcmp(&x.clicks[i].beam, &y.clicks[i].beam, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&x.clicks[i].bin, &y.clicks[i].bin, sizeof(double)), 0);
  }
  EXPECT_NE(x.clicks[0].beam, z.clicks[0].beam);
  EXPECT_NE(x.duration_s, z.duration_s);
}

TEST(SonarAnnotator, MisclicksLandOnTheBrightestPixelNearby) {
  SonarFrame frame = frame_with({at_pixel(60.0, 200.0, true, true),      // visible
                                 at_pixel(30.0, 100.0, true, false),     // in view, not visible
                                 at_pixel(100.0, 300.0, false, false)},  // out of view
                                false);
  frame.ping.intensity(92, 36) = 250.0f;    // 10 px from feature 1: inside the 15 px disc
  frame.ping.intensity(100, 48) = 255.0f;   // 18 px away: outside it
  frame.ping.intensity(96, 30) = 120.0f;    // nearer but dimmer
  frame.ping.intensity(308, 100) = 255.0f;  // beside the out-of-view feature
  RandomStream rng(9);
  const SonarAnnotation a = annotate(frame, 0, {}, rng);
  ASSERT_EQ(a.clicks.size(), 2u);  // never the out-of-view feature
  EXPECT_EQ(a.clicks[0].feature, 0);
  EXPECT_LT(std::abs(a.clicks[0].beam - 60.0), 5.0);
  const SonarClick& m = a.clicks[1];
  EXPECT_EQ(m.feature, 1);
  EXPECT_DOUBLE_EQ(m.beam, 36.0);
  EXPECT_DOUBLE_EQ(m.bin, 92.0);
  EXPECT_FLOAT_EQ(static_cast<float>(m.range_m), frame.ping.ranges_m[92]);
  EXPECT_FLOAT_EQ(static_cast<float>(m.bearing_rad), frame.ping.bearings_rad[36]);
  // The same frame labelled informative: no mis-click.
  frame.informative = true;
  EXPECT_EQ(annotate(frame, 0, {}, rng).clicks.size(), 1u);
}

TEST(SonarAnnotator, ClicksStayInsideTheImage) {
  const SonarFrame frame = frame_with({at_pixel(0.0, 399.0, true, true)}, true);
  AnnotatorOptions o;
  o.click_sigma_px = 20.0;
  RandomStream rng(3);
  for (int i = 0; i < 200; ++i) {
    for (const SonarClick& c : annotate(frame, 0, o, rng).clicks) {
      ASSERT_GE(c.beam, 0.0);
      ASSERT_LE(c.beam, 127.0);
      ASSERT_GE(c.bin, 0.0);
      ASSERT_LE(c.bin, 399.0);
    }
  }
}

TEST(SonarAnnotator, RejectsAFrameWithoutTruth) {
  SonarFrame frame = frame_with({at_pixel(5, 5, true, true)}, true);
  frame.has_truth = false;
  RandomStream rng(1);
  try {
    annotate(frame, 42, {}, rng);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 42 has no ground truth"), std::string::npos)
        << e.what();
  }
  frame.has_truth = true;
  AnnotatorOptions bad;
  bad.click_sigma_px = -1.0;
  EXPECT_THROW(annotate(frame, 0, bad, rng), std::invalid_argument);
}

}  // namespace
}  // namespace sb::sim
