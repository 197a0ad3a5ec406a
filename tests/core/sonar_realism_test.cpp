#include "core/metrics/sonar_realism.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/geometry/se3.hpp"
#include "core/io/oculus.hpp"
#include "core/random/stream.hpp"
#include "tests/support/test_paths.hpp"

namespace {

// Rayleigh amplitude by inversion: sigma sqrt(-2 ln U).
double rayleigh(sb::RandomStream& rng, double sigma) {
  return sigma * std::sqrt(-2.0 * std::log(1.0 - rng.uniform()));
}

// Gamma(shape, 1) by Marsaglia and Tsang (shape >= 1).
double gamma_variate(sb::RandomStream& rng, double shape) {
  const double d = shape - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    const double x = rng.normal();
    const double v = std::pow(1.0 + c * x, 3.0);
    if (v <= 0.0) continue;
    if (std::log(1.0 - rng.uniform()) < 0.5 * x * x + d - d * v + d * std::log(v)) return d * v;
  }
}

// K amplitude with shape nu and E[A^2] = mu: the intensity is exponential with a gamma mean.
double k_amplitude(sb::RandomStream& rng, double nu, double mu) {
  const double texture = gamma_variate(rng, nu) / nu;
  const double exponential = -std::log(1.0 - rng.uniform());
  return std::sqrt(mu * texture * exponential);
}

TEST(SonarRealism, RayleighFitRecoversSigma) {
  sb::RandomStream rng = sb::RandomStream(3).substream("rayleigh");
  std::vector<double> a(100000);
  for (double& x : a) x = rayleigh(rng, 20.0);
  const sb::metrics::SpeckleFit fit = sb::metrics::fit_speckle(a);
  EXPECT_EQ(fit.count, 100000u);
  EXPECT_NEAR(fit.rayleigh_sigma, 20.0, 0.01 * 20.0);
  EXPECT_NEAR(fit.mean, 20.0 * std::sqrt(sb::geom::kPi / 2.0), 0.01 * 25.0);
  EXPECT_LT(fit.rayleigh_ks, 0.006);  // of order 1 / sqrt(n) for the true model
  // Rayleigh data is the K distribution's limit: a large (or infinite) shape, an equally good fit.
  EXPECT_GT(fit.k_shape, 20.0);
  EXPECT_LT(fit.k_ks, 0.01);
}

TEST(SonarRealism, KShapeByMomentsRecoversNu) {
  for (const double nu : {1.5, 4.0}) {
    sb::RandomStream rng = sb::RandomStream(5).substream("k" + std::to_string(nu));
    std::vector<double> a(200000);
    for (double& x : a) x = k_amplitude(rng, nu, 400.0);
    const sb::metrics::SpeckleFit fit = sb::metrics::fit_speckle(a);
    EXPECT_NEAR(fit.k_shape, nu, 0.05 * nu) << "nu " << nu;
    EXPECT_NEAR(fit.second_moment, 400.0, 0.02 * 400.0) << "nu " << nu;
    EXPECT_LT(fit.k_ks, 0.006) << "nu " << nu;
    // Heavier tails than Rayleigh: the Rayleigh fit is visibly worse.
    EXPECT_GT(fit.rayleigh_ks, 2.0 * fit.k_ks) << "nu " << nu;
  }
}

sb::SonarPing ping_of(const sb::SonarPing::Image& img) {
  sb::SonarPing p;
  p.intensity = img;
  for (Eigen::Index c = 0; c < img.cols(); ++c) p.bearings_rad.push_back(0.01f * c);
  for (Eigen::Index r = 0; r < img.rows(); ++r) p.ranges_m.push_back(1.0f + 0.5f * r);
  return p;
}

TEST(SonarRealism, HistogramAndRangeProfileOfAKnownImage) {
  // 8 range bins x 4 beams, row i holds the value 10 i everywhere.
  sb::SonarPing::Image img(8, 4);
  for (Eigen::Index i = 0; i < 8; ++i) img.row(i).setConstant(10.0f * i);
  img(7, 3) = 300.0f;  // clipped into bin 255
  const std::vector<sb::SonarPing> pings = {ping_of(img)};
  const auto h = sb::metrics::intensity_histogram(pings);
  EXPECT_EQ(h.count, 32u);
  EXPECT_DOUBLE_EQ(h.fraction[0], 4.0 / 32.0);
  EXPECT_DOUBLE_EQ(h.fraction[70], 3.0 / 32.0);
  EXPECT_DOUBLE_EQ(h.fraction[255], 1.0 / 32.0);
  EXPECT_DOUBLE_EQ(std::accumulate(h.fraction.begin(), h.fraction.end(), 0.0), 1.0);
  EXPECT_DOUBLE_EQ(sb::metrics::histogram_distance(h, h), 0.0);
  sb::SonarPing::Image other = img;
  other.row(0).setConstant(255.0f);
  EXPECT_DOUBLE_EQ(
      sb::metrics::histogram_distance(h, sb::metrics::intensity_histogram({ping_of(other)})),
      4.0 / 32.0);

  const auto per_bin = sb::metrics::mean_intensity_by_range(pings);
  ASSERT_EQ(per_bin.range_m.size(), 8u);
  EXPECT_EQ(per_bin.range_m[2], 2.0);
  EXPECT_DOUBLE_EQ(per_bin.mean_intensity[2], 20.0);
  EXPECT_DOUBLE_EQ(per_bin.mean_intensity[7], (3 * 70.0 + 300.0) / 4.0);
  // 4 bands over 1 .. 4.5 m: two bins each.
  const auto banded = sb::metrics::mean_intensity_by_range(pings, 4);
  ASSERT_EQ(banded.range_m.size(), 4u);
  EXPECT_DOUBLE_EQ(banded.range_m[0], 1.0 + 3.5 / 8.0);
  EXPECT_EQ(banded.count[1], 8u);
  EXPECT_DOUBLE_EQ(banded.mean_intensity[1], 25.0);

  // A region: rows 2..3, columns 1..2 hold 20 and 30.
  const auto fit = sb::metrics::fit_speckle(pings, {2, 1, 2, 2});
  EXPECT_EQ(fit.count, 4u);
  EXPECT_DOUBLE_EQ(fit.mean, 25.0);
  EXPECT_THROW(sb::metrics::fit_speckle(pings, {6, 0, 3, 0}), std::invalid_argument);
  EXPECT_THROW(sb::metrics::fit_speckle(std::vector<double>{1.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(sb::metrics::fit_speckle(std::vector<double>{0.0, 0.0}), std::invalid_argument);
}

// The real M1200d ping, pinned: a regression anchor for the realism report.
TEST(SonarRealism, RealOculusPingStatistics) {
  const auto real =
      sb::io::read_oculus_file(sb::test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw");
  const std::vector<sb::SonarPing> pings = {real[0].ping};
  const sb::metrics::RealismStats s = sb::metrics::realism_stats(pings, {{}, 8});
  double mean = 0.0;
  for (std::size_t k = 0; k < 256; ++k) mean += static_cast<double>(k) * s.histogram.fraction[k];
  EXPECT_NEAR(mean, 10052524.0 / (256.0 * 703.0), 1e-9);
  EXPECT_NEAR(s.speckle.mean, mean, 1e-9);
  ASSERT_EQ(s.range_profile.mean_intensity.size(), 8u);
  double weighted = 0.0;
  std::size_t n = 0;
  for (std::size_t b = 0; b < 8; ++b) {
    weighted += s.range_profile.mean_intensity[b] * static_cast<double>(s.range_profile.count[b]);
    n += s.range_profile.count[b];
  }
  EXPECT_EQ(n, 256u * 703u);
  EXPECT_NEAR(weighted / static_cast<double>(n), mean, 1e-9);
  // The displayed 8-bit image is far from Rayleigh; the K distribution with a small shape
  // (heavy tails: bright returns on a dark background) fits it much better.
  EXPECT_NEAR(s.speckle.rayleigh_sigma, 53.9975, 1e-3);
  EXPECT_NEAR(s.speckle.k_shape, 0.77825, 1e-4);
  EXPECT_NEAR(s.speckle.rayleigh_ks, 0.2378, 1e-3);
  EXPECT_NEAR(s.speckle.k_ks, 0.0890, 1e-3);
  // Dark near field, the bright band of the scene at 0.75 .. 1.25 m, a floor beyond.
  const double bands[8] = {9.6414, 11.9154, 32.2633, 129.4018, 112.6031, 47.4281, 47.1407, 57.1092};
  for (std::size_t b = 0; b < 8; ++b) {
    EXPECT_NEAR(s.range_profile.mean_intensity[b], bands[b], 1e-3) << "band " << b;
  }
}

}  // namespace
