#include "core/metrics/sonar_realism.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace sb::metrics {

namespace {

// Beyond this shape the K distribution is indistinguishable from Rayleigh at any sample size
// used here, and its CDF is evaluated as Rayleigh (cyl_bessel_k loses range for large orders).
constexpr double kRayleighLimitShape = 200.0;

double rayleigh_cdf(double a, double sigma) {
  return a <= 0.0 ? 0.0 : 1.0 - std::exp(-a * a / (2.0 * sigma * sigma));
}

// K-distributed amplitude, shape nu, E[A^2] = mu (see the header).
double k_cdf(double a, double nu, double mu) {
  if (a <= 0.0) return 0.0;
  const double x = 2.0 * std::sqrt(nu / mu) * a;
  const double bessel = std::cyl_bessel_k(nu, x);
  if (bessel == 0.0) return 1.0;           // far tail: K_nu underflows
  if (!std::isfinite(bessel)) return 0.0;  // a -> 0: the tail term tends to 1
  const double log_tail =
      std::log(2.0) - std::lgamma(nu) + nu * std::log(0.5 * x) + std::log(bessel);
  return std::clamp(1.0 - std::exp(log_tail), 0.0, 1.0);
}

// Kolmogorov-Smirnov distance of sorted samples to a CDF (ties handled: the statistic compares
// the model with the empirical CDF just before and at each value).
double ks_distance(const std::vector<double>& sorted, const std::function<double(double)>& cdf) {
  const double n = static_cast<double>(sorted.size());
  double d = 0.0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double f = cdf(sorted[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  return d;
}

void check_ping(const SonarPing& p, std::size_t k) {
  if (!p.consistent()) {
    throw std::invalid_argument("ping " + std::to_string(k) +
                                ": bearings/ranges do not match the image size");
  }
}

}  // namespace

IntensityHistogram intensity_histogram(const std::vector<SonarPing>& pings) {
  IntensityHistogram h;
  std::array<std::size_t, 256> counts{};
  for (std::size_t k = 0; k < pings.size(); ++k) {
    const SonarPing::Image& img = pings[k].intensity;
    for (Eigen::Index i = 0; i < img.rows(); ++i) {
      for (Eigen::Index j = 0; j < img.cols(); ++j) {
        const float v = img(i, j);
        if (std::isnan(v)) {
          throw std::invalid_argument("ping " + std::to_string(k) + ": intensity NaN at row " +
                                      std::to_string(i) + ", column " + std::to_string(j));
        }
        const int bin = v < 0.0f ? 0 : v >= 255.0f ? 255 : static_cast<int>(v);
        ++counts[static_cast<std::size_t>(bin)];
        ++h.count;
      }
    }
  }
  if (h.count > 0) {
    for (std::size_t b = 0; b < 256; ++b) {
      h.fraction[b] = static_cast<double>(counts[b]) / static_cast<double>(h.count);
    }
  }
  return h;
}

double histogram_distance(const IntensityHistogram& a, const IntensityHistogram& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < 256; ++k) d += std::abs(a.fraction[k] - b.fraction[k]);
  return 0.5 * d;
}

SpeckleFit fit_speckle(const std::vector<double>& amplitudes) {
  if (amplitudes.size() < 2) {
    throw std::invalid_argument("speckle fit needs at least 2 amplitudes, got " +
                                std::to_string(amplitudes.size()));
  }
  SpeckleFit fit;
  fit.count = amplitudes.size();
  double m1 = 0.0, m2 = 0.0, m4 = 0.0;
  for (std::size_t i = 0; i < amplitudes.size(); ++i) {
    const double a = amplitudes[i];
    if (!(std::isfinite(a) && a >= 0.0)) {
      throw std::invalid_argument("amplitude " + std::to_string(i) + " is " + std::to_string(a) +
                                  "; expected a finite value >= 0");
    }
    const double a2 = a * a;
    m1 += a;
    m2 += a2;
    m4 += a2 * a2;
  }
  const double n = static_cast<double>(fit.count);
  m1 /= n;
  m2 /= n;
  m4 /= n;
  if (m2 == 0.0) throw std::invalid_argument("all amplitudes are 0; nothing to fit");
  fit.mean = m1;
  fit.second_moment = m2;
  fit.rayleigh_sigma = std::sqrt(m2 / 2.0);
  const double ratio = m4 / (m2 * m2);
  fit.k_shape = ratio > 2.0 ? 2.0 / (ratio - 2.0) : std::numeric_limits<double>::infinity();

  std::vector<double> sorted = amplitudes;
  std::sort(sorted.begin(), sorted.end());
  const double sigma = fit.rayleigh_sigma;
  fit.rayleigh_ks = ks_distance(sorted, [sigma](double a) { return rayleigh_cdf(a, sigma); });
  if (fit.k_shape > kRayleighLimitShape) {
    fit.k_ks = fit.rayleigh_ks;  // same second moment: the K limit is this Rayleigh
  } else {
    const double nu = fit.k_shape;
    fit.k_ks = ks_distance(sorted, [nu, m2](double a) { return k_cdf(a, nu, m2); });
  }
  return fit;
}

SpeckleFit fit_speckle(const std::vector<SonarPing>& pings, const ImageRegion& region) {
  std::vector<double> values;
  for (std::size_t k = 0; k < pings.size(); ++k) {
    const SonarPing::Image& img = pings[k].intensity;
    const auto rows = static_cast<std::size_t>(img.rows());
    const auto cols = static_cast<std::size_t>(img.cols());
    const std::size_t r1 = region.rows == 0 ? rows : region.row + region.rows;
    const std::size_t c1 = region.cols == 0 ? cols : region.col + region.cols;
    if (region.row >= rows || region.col >= cols || r1 > rows || c1 > cols) {
      throw std::invalid_argument("ping " + std::to_string(k) + ": speckle region rows " +
                                  std::to_string(region.row) + ".." + std::to_string(r1) +
                                  ", columns " + std::to_string(region.col) + ".." +
                                  std::to_string(c1) + " lies outside its " + std::to_string(rows) +
                                  " x " + std::to_string(cols) + " image");
    }
    for (std::size_t i = region.row; i < r1; ++i) {
      for (std::size_t j = region.col; j < c1; ++j) {
        values.push_back(img(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
      }
    }
  }
  return fit_speckle(values);
}

RangeProfile mean_intensity_by_range(const std::vector<SonarPing>& pings, std::size_t bands) {
  if (pings.empty()) throw std::invalid_argument("range profile of no pings");
  for (std::size_t k = 0; k < pings.size(); ++k) check_ping(pings[k], k);
  RangeProfile profile;
  if (bands == 0) {
    const std::size_t bins = pings[0].range_bins();
    for (std::size_t k = 0; k < pings.size(); ++k) {
      if (pings[k].range_bins() != bins) {
        throw std::invalid_argument("ping " + std::to_string(k) + " has " +
                                    std::to_string(pings[k].range_bins()) +
                                    " range bins, ping 0 has " + std::to_string(bins) +
                                    "; per-bin profiles need one bin count (or use bands)");
      }
    }
    profile.range_m.assign(pings[0].ranges_m.begin(), pings[0].ranges_m.end());
    std::vector<double> sum(bins, 0.0);
    profile.count.assign(bins, 0);
    for (const SonarPing& p : pings) {
      for (std::size_t i = 0; i < bins; ++i) {
        sum[i] += p.intensity.row(static_cast<Eigen::Index>(i)).cast<double>().sum();
        profile.count[i] += p.beams();
      }
    }
    for (std::size_t i = 0; i < bins; ++i) {
      profile.mean_intensity.push_back(profile.count[i] > 0
                                           ? sum[i] / static_cast<double>(profile.count[i])
                                           : std::numeric_limits<double>::quiet_NaN());
    }
    return profile;
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const SonarPing& p : pings) {
    for (float r : p.ranges_m) {
      lo = std::min(lo, static_cast<double>(r));
      hi = std::max(hi, static_cast<double>(r));
    }
  }
  if (!(hi >= lo)) throw std::invalid_argument("range profile of pings without range bins");
  const double width = hi > lo ? (hi - lo) / static_cast<double>(bands) : 1.0;
  std::vector<double> sum(bands, 0.0);
  profile.count.assign(bands, 0);
  for (const SonarPing& p : pings) {
    for (std::size_t i = 0; i < p.range_bins(); ++i) {
      const double t = (static_cast<double>(p.ranges_m[i]) - lo) / width;
      const auto band = std::min(bands - 1, static_cast<std::size_t>(std::max(0.0, t)));
      sum[band] += p.intensity.row(static_cast<Eigen::Index>(i)).cast<double>().sum();
      profile.count[band] += p.beams();
    }
  }
  for (std::size_t b = 0; b < bands; ++b) {
    profile.range_m.push_back(lo + (static_cast<double>(b) + 0.5) * width);
    profile.mean_intensity.push_back(profile.count[b] > 0
                                         ? sum[b] / static_cast<double>(profile.count[b])
                                         : std::numeric_limits<double>::quiet_NaN());
  }
  return profile;
}

RealismStats realism_stats(const std::vector<SonarPing>& pings, const RealismOptions& options) {
  RealismStats stats;
  stats.histogram = intensity_histogram(pings);
  stats.speckle = fit_speckle(pings, options.speckle_region);
  stats.range_profile = mean_intensity_by_range(pings, options.range_bands);
  return stats;
}

}  // namespace sb::metrics
