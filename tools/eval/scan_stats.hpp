// Summary statistics of LIDAR scans, used to compare simulated scans with real ones side by side:
// points per scan, the histogram of elevation angles (the ring structure), the range histogram and
// the fraction of ground points.
#pragma once

#include <vector>

#include "core/types/point_cloud.hpp"

namespace sb::tools {

struct ScanStatsOptions {
  double elevation_min_deg = -30.0, elevation_max_deg = 12.0, elevation_bin_deg = 0.5;
  double range_max_m = 120.0, range_bin_m = 5.0;
  // A point is ground when it lies more than this far below the sensor (KITTI's HDL-64E is 1.73 m
  // above the road; 1.4 m leaves room for slope and noise).
  double ground_below_m = 1.4;
};

struct ScanStats {
  std::size_t scans = 0;
  double points_per_scan = 0.0;
  std::vector<double> elevation_hist;  // fraction of points per bin, sums to 1
  std::vector<double> range_hist;      // fraction of points per bin, sums to 1
  double ground_fraction = 0.0;
  double mean_range_m = 0.0;
};

ScanStats scan_stats(const std::vector<PointCloud>& scans, const ScanStatsOptions& options = {});

// Total variation distance between two histograms (0 identical, 1 disjoint).
double histogram_distance(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace sb::tools
