// Statistics that compare simulated sonar frames with real ones: the intensity histogram, the
// speckle fit of a region (Rayleigh and K-distribution), and mean intensity against range.
//
// The values are the pings' intensities as they are (0..255 after log compression for both the
// simulator and the readers), so the speckle fits describe the displayed images; pass linear
// amplitudes to fit_speckle() to fit the echo itself.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "core/types/sonar_ping.hpp"

namespace sb::metrics {

// Normalised 256-bin histogram: bin k counts values in [k, k + 1) (values below 0 go to bin 0,
// 255 and above to bin 255); the bins sum to 1 (all 0 when count is 0).
struct IntensityHistogram {
  std::array<double, 256> fraction{};
  std::size_t count = 0;
};

// Histogram of every pixel of every ping. Throws std::invalid_argument naming the ping, row and
// column of a NaN intensity.
IntensityHistogram intensity_histogram(const std::vector<SonarPing>& pings);

// Total variation distance 0.5 sum_k |a_k - b_k|, in [0, 1] (0: same histogram).
double histogram_distance(const IntensityHistogram& a, const IntensityHistogram& b);

// Pixels of a ping: rows [row, row + rows) and columns [col, col + cols); rows or cols = 0 means
// up to the edge of the image.
struct ImageRegion {
  std::size_t row = 0, col = 0;
  std::size_t rows = 0, cols = 0;
};

// Speckle statistics of amplitudes A (>= 0).
//   Rayleigh, p(a) = a / s^2 exp(-a^2 / 2 s^2): maximum likelihood s^2 = sum a^2 / (2 n).
//   K distribution (compound: intensity A^2 exponential with a gamma-distributed mean of shape
//   nu and mean mu = E[A^2]): method of moments from the normalised fourth moment,
//   E[A^4] / E[A^2]^2 = 2 (1 + 1 / nu), so nu = 2 / (m4 / m2^2 - 2); a ratio <= 2 (no more
//   spread than Rayleigh) gives nu = +inf, the Rayleigh limit.
//   CDF of the K amplitude: F(a) = 1 - 2 / Gamma(nu) (b a / 2)^nu K_nu(b a), b = 2 sqrt(nu / mu).
// Goodness of fit: Kolmogorov-Smirnov distance sup |F_empirical - F_model| (0 = perfect; for
// samples from the model it is of order 1 / sqrt(n)).
struct SpeckleFit {
  std::size_t count = 0;
  double mean = 0.0;           // E[A]
  double second_moment = 0.0;  // E[A^2] (the K distribution's mu)
  double rayleigh_sigma = 0.0;
  double rayleigh_ks = 0.0;
  double k_shape = std::numeric_limits<double>::infinity();  // nu; +inf: Rayleigh limit
  double k_ks = 0.0;
};

// Fits amplitudes. Throws std::invalid_argument when there are fewer than 2 values, a value is
// negative or not finite, or all are 0.
SpeckleFit fit_speckle(const std::vector<double>& amplitudes);
// Fits the intensities of a region of each ping (the same region in every ping). Throws
// std::invalid_argument when the region lies outside a ping's image, as well as the above.
SpeckleFit fit_speckle(const std::vector<SonarPing>& pings, const ImageRegion& region = {});

// Mean intensity against range, averaged over beams and pings. bands = 0: one entry per range bin
// of the first ping (every ping must then have as many bins); bands > 0: that many equal range
// intervals from the nearest to the farthest bin centre of all pings, each bin counted in the band
// holding its centre (the last band includes its far edge).
struct RangeProfile {
  std::vector<double> range_m;         // band centre (or bin centre)
  std::vector<double> mean_intensity;  // NaN for a band no bin falls into
  std::vector<std::size_t> count;      // pixels averaged
};
// Throws std::invalid_argument for no pings, an inconsistent ping, or (bands = 0) pings with
// different bin counts.
RangeProfile mean_intensity_by_range(const std::vector<SonarPing>& pings, std::size_t bands = 0);

// The three together, for the side-by-side realism report.
struct RealismOptions {
  ImageRegion speckle_region;  // default: the whole image
  std::size_t range_bands = 32;
};
struct RealismStats {
  IntensityHistogram histogram;
  SpeckleFit speckle;
  RangeProfile range_profile;
};
RealismStats realism_stats(const std::vector<SonarPing>& pings, const RealismOptions& options = {});

}  // namespace sb::metrics
