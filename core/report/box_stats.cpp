#include "core/report/box_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sb::report {

namespace {

// Type 7 quantile of sorted values: position p (n - 1), interpolated linearly.
double quantile(const std::vector<double>& sorted, double p) {
  const double pos = p * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= sorted.size()) return sorted.back();
  const double t = pos - static_cast<double>(i);
  return sorted[i] + t * (sorted[i + 1] - sorted[i]);
}

}  // namespace

BoxStats box_stats(const std::vector<double>& values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (const double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  BoxStats s;
  s.count = v.size();
  if (v.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.median = s.q1 = s.q3 = s.whisker_low = s.whisker_high = nan;
    return s;
  }
  std::sort(v.begin(), v.end());
  s.q1 = quantile(v, 0.25);
  s.median = quantile(v, 0.5);
  s.q3 = quantile(v, 0.75);
  const double fence = 1.5 * (s.q3 - s.q1);
  const double low_fence = s.q1 - fence;
  const double high_fence = s.q3 + fence;
  s.whisker_low = s.q1;
  s.whisker_high = s.q3;
  for (const double x : v) {
    if (x < low_fence || x > high_fence) {
      s.outliers.push_back(x);
    } else {
      s.whisker_low = std::min(s.whisker_low, x);
      s.whisker_high = std::max(s.whisker_high, x);
    }
  }
  return s;
}

}  // namespace sb::report
