// The five-number summary a box plot draws.
#pragma once

#include <cstddef>
#include <vector>

namespace sb::report {

struct BoxStats {
  std::size_t count = 0;  // finite values used; the fields below are NaN when it is 0
  double median = 0.0;
  double q1 = 0.0;  // first and third quartiles, linear interpolation between order statistics
  double q3 = 0.0;  // (Hyndman & Fan type 7, the default of numpy.percentile and R's quantile)
  // Tukey's whiskers: the smallest and largest values inside [q1 - 1.5 IQR, q3 + 1.5 IQR].
  double whisker_low = 0.0;
  double whisker_high = 0.0;
  std::vector<double> outliers;  // values outside the whiskers, ascending
};

// Summary of the finite values in values; NaN and infinite values are skipped.
BoxStats box_stats(const std::vector<double>& values);

}  // namespace sb::report
