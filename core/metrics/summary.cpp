#include "core/metrics/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sb::metrics {

Summary summarize(const std::vector<double>& values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) return s;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument("summarize: value " + std::to_string(i) + " is " +
                                  std::to_string(values[i]) + "; expected a finite number");
    }
  }
  const double n = static_cast<double>(values.size());

  // Two passes (mean, then squared deviations) rather than sum of squares minus square of sum,
  // which cancels catastrophically for errors with a large mean and a small spread.
  double sum = 0.0;
  double sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  if (values.size() >= 2) {
    double dev_sq = 0.0;
    for (double v : values) dev_sq += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(dev_sq / (n - 1.0));
  }

  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  const std::size_t mid = sorted.size() / 2;
  s.median = sorted.size() % 2 == 1 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  return s;
}

std::string format_mean_std_max(const Summary& summary, int decimals) {
  if (summary.count == 0) return "n/a";
  const int d = std::max(0, decimals);
  const char* format = "%.*f \u00b1 %.*f (%.*f)";
  const int size =
      std::snprintf(nullptr, 0, format, d, summary.mean, d, summary.std, d, summary.max);
  std::string out(static_cast<std::size_t>(size) + 1, '\0');
  std::snprintf(out.data(), out.size(), format, d, summary.mean, d, summary.std, d, summary.max);
  out.resize(static_cast<std::size_t>(size));
  return out;
}

}  // namespace sb::metrics
