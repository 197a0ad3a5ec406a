// Descriptive statistics of a list of errors, as reported for every metric (per-pose ATE, per-pair
// RPE, per-segment drift): count, mean, standard deviation, extremes, median and RMSE.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace sb::metrics {

// Statistics of n values x_1..x_n. The unit is that of the values (metres, degrees, ...).
//
// Conventions:
//   std    = sample standard deviation, sqrt(sum (x_i - mean)^2 / (n - 1)) (Bessel's correction):
//            the errors are a sample of the estimator's error distribution. NaN when n < 2.
//   median = middle value of the sorted values; the mean of the two middle ones when n is even.
//   rmse   = sqrt(sum x_i^2 / n).
// With n = 0 every statistic is NaN and count is 0.
struct Summary {
  std::size_t count = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();
  double rmse = std::numeric_limits<double>::quiet_NaN();
};

// Summary of the values (any order; the input is not modified). Throws std::invalid_argument
// naming the index when a value is NaN or infinite: a non-finite error means the estimator or the
// association failed, and averaging it away would hide that.
Summary summarize(const std::vector<double>& values);

// "MEAN ± STD (MAX)" with `decimals` digits after the point, e.g. "2.500 ± 1.291 (4.000)" for
// {1, 2, 3, 4}: the form used in reports and CLI tables. A NaN std (count 1) prints as "nan".
// Returns "n/a" when count is 0.
std::string format_mean_std_max(const Summary& summary, int decimals = 3);

}  // namespace sb::metrics
