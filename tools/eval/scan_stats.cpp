#include "tools/eval/scan_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/geometry/se3.hpp"

namespace sb::tools {

ScanStats scan_stats(const std::vector<PointCloud>& scans, const ScanStatsOptions& o) {
  ScanStats s;
  s.scans = scans.size();
  const auto ne = static_cast<std::size_t>(
      std::ceil((o.elevation_max_deg - o.elevation_min_deg) / o.elevation_bin_deg));
  const auto nr = static_cast<std::size_t>(std::ceil(o.range_max_m / o.range_bin_m));
  s.elevation_hist.assign(ne, 0.0);
  s.range_hist.assign(nr, 0.0);
  std::size_t total = 0, ground = 0;
  double range_sum = 0.0;
  for (const auto& c : scans) {
    for (const auto& p : c.xyz) {
      const double r = p.cast<double>().norm();
      if (r <= 0.0) continue;
      ++total;
      range_sum += r;
      const double el = geom::rad2deg(std::asin(std::clamp(p.z() / r, -1.0, 1.0)));
      const double eb = std::floor((el - o.elevation_min_deg) / o.elevation_bin_deg);
      if (eb >= 0 && eb < static_cast<double>(ne))
        s.elevation_hist[static_cast<std::size_t>(eb)] += 1;
      const double rb = std::floor(r / o.range_bin_m);
      if (rb < static_cast<double>(nr)) s.range_hist[static_cast<std::size_t>(rb)] += 1;
      if (p.z() < -o.ground_below_m) ++ground;
    }
  }
  if (total > 0) {
    for (auto& h : s.elevation_hist) h /= static_cast<double>(total);
    for (auto& h : s.range_hist) h /= static_cast<double>(total);
    s.ground_fraction = static_cast<double>(ground) / static_cast<double>(total);
    s.mean_range_m = range_sum / static_cast<double>(total);
  }
  s.points_per_scan = s.scans ? static_cast<double>(total) / static_cast<double>(s.scans) : 0.0;
  return s;
}

double histogram_distance(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("histograms of different sizes");
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d += std::abs(a[i] - b[i]);
  return 0.5 * d;
}

}  // namespace sb::tools
