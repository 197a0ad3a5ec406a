#include "core/report/axis.hpp"

#include <algorithm>
#include <cmath>

#include "core/report/format.hpp"

namespace sb::report {

double nice_step(double span, int target_ticks) {
  const double raw = span / std::max(target_ticks, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / magnitude;  // in [1, 10)
  const double m = r < 1.5 ? 1.0 : r < 3.0 ? 2.0 : r < 7.0 ? 5.0 : 10.0;
  return m * magnitude;
}

std::vector<double> Axis::ticks() const {
  std::vector<double> out;
  // A tolerance of 1e-9 steps keeps a tick that lies on an end but lost a bit to rounding.
  const double first = std::ceil(lo / step - 1e-9);
  const double last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && out.size() < 1000; k += 1.0) out.push_back(k * step);
  return out;
}

std::string Axis::tick_label(double value) const {
  const double reach = std::max(std::abs(lo), std::abs(hi));
  if (reach >= 1e6 || step < 1e-4) {
    // Enough mantissa digits that neighbouring ticks differ.
    const int digits =
        static_cast<int>(std::floor(std::log10(reach)) - std::floor(std::log10(step)));
    return format_number(value, NumberFormat::kScientific, std::clamp(digits, 0, 6));
  }
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return format_number(value, NumberFormat::kFixed, decimals);
}

Axis fit_axis(double data_min, double data_max, double margin, int target_ticks) {
  Axis a;
  if (!std::isfinite(data_min) || !std::isfinite(data_max) || data_min > data_max) {
    a.lo = 0.0;
    a.hi = 1.0;
  } else {
    const double span = data_max - data_min;
    const double scale = std::max({std::abs(data_min), std::abs(data_max), 1e-300});
    if (span <= 1e-12 * scale) {
      const double half = data_min == 0.0 ? 0.5 : 0.1 * std::abs(data_min);
      a.lo = data_min - half;
      a.hi = data_max + half;
    } else {
      a.lo = data_min - margin * span;
      a.hi = data_max + margin * span;
    }
  }
  a.step = nice_step(a.hi - a.lo, target_ticks);
  return a;
}

}  // namespace sb::report
