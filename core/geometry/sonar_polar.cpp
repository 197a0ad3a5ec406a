#include "core/geometry/sonar_polar.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace sb::geom {

SonarPolar sonar_polar(const Eigen::Vector3d& p) {
  SonarPolar out;
  out.range_m = p.norm();
  if (out.range_m <= 0.0) return out;
  out.bearing_rad = std::atan2(p.y(), p.x());
  out.elevation_rad = std::asin(std::clamp(p.z() / out.range_m, -1.0, 1.0));
  return out;
}

Eigen::Vector3d sonar_point(double range_m, double bearing_rad, double elevation_rad) {
  const double c = std::cos(elevation_rad);
  return range_m * Eigen::Vector3d(c * std::cos(bearing_rad), c * std::sin(bearing_rad),
                                   std::sin(elevation_rad));
}

namespace {

// Fractional index of `value` in a strictly monotonic table (linear between entries, linear
// extrapolation past the ends).
double index_of(const std::vector<float>& table, double value) {
  const std::size_t n = table.size();
  if (n == 0) throw std::invalid_argument("sonar ping has an empty bearing or range table");
  if (n == 1) return 0.0;
  const bool rising = table.back() > table.front();
  auto before = [&](float a, double v) { return rising ? a < v : a > v; };
  std::size_t hi = static_cast<std::size_t>(
      std::lower_bound(table.begin(), table.end(), value, before) - table.begin());
  hi = std::clamp<std::size_t>(hi, 1, n - 1);
  const double a = table[hi - 1], b = table[hi];
  return static_cast<double>(hi - 1) + (value - a) / (b - a);
}

double value_at(const std::vector<float>& table, double index) {
  const std::size_t n = table.size();
  if (n == 0) throw std::invalid_argument("sonar ping has an empty bearing or range table");
  if (n == 1) return table[0];
  const double clamped = std::clamp(std::floor(index), 0.0, static_cast<double>(n - 2));
  const auto lo = static_cast<std::size_t>(clamped);
  const double frac = index - clamped;
  return table[lo] + frac * (static_cast<double>(table[lo + 1]) - table[lo]);
}

}  // namespace

double beam_of_bearing(const SonarPing& ping, double bearing_rad) {
  return index_of(ping.bearings_rad, bearing_rad);
}
double bin_of_range(const SonarPing& ping, double range_m) {
  return index_of(ping.ranges_m, range_m);
}
double bearing_of_beam(const SonarPing& ping, double beam) {
  return value_at(ping.bearings_rad, beam);
}
double range_of_bin(const SonarPing& ping, double bin) { return value_at(ping.ranges_m, bin); }

bool in_image(const SonarPing& ping, double beam, double bin) {
  return std::isfinite(beam) && std::isfinite(bin) && beam >= -0.5 &&
         beam <= static_cast<double>(ping.beams()) - 0.5 && bin >= -0.5 &&
         bin <= static_cast<double>(ping.range_bins()) - 0.5;
}

}  // namespace sb::geom
