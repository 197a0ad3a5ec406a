#include "tools/eval/scan_stats.hpp"

#include <gtest/gtest.h>

#include "core/io/kitti.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::tools {
namespace {

TEST(ToolsScanStats, HandMadeCloud) {
  PointCloud c;
  c.push_back(Eigen::Vector3f(10, 0, 0));    // elevation 0, range 10
  c.push_back(Eigen::Vector3f(10, 0, -10));  // elevation -45 (outside), range 14.1, ground
  c.push_back(Eigen::Vector3f(3, 4, 0));     // elevation 0, range 5
  const ScanStats s = scan_stats({c});
  EXPECT_DOUBLE_EQ(s.points_per_scan, 3.0);
  EXPECT_NEAR(s.ground_fraction, 1.0 / 3.0, 1e-12);
  // Bin of elevation 0: (0 - -30) / 0.5 = 60.
  EXPECT_NEAR(s.elevation_hist[60], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.range_hist[1], 1.0 / 3.0, 1e-12);  // 5 m
  EXPECT_NEAR(s.range_hist[2], 2.0 / 3.0, 1e-12);  // 10 and 14.1 m
  EXPECT_DOUBLE_EQ(histogram_distance(s.range_hist, s.range_hist), 0.0);
}

TEST(ToolsScanStats, RealKittiScansHaveTheHdl64Structure) {
  std::vector<PointCloud> scans;
  for (const char* f : {"0000000000.bin", "0000000001.bin"}) {
    scans.push_back(io::read_kitti_scan(test::real_data_dir() / "kitti_seq07" / f));
  }
  const ScanStats s = scan_stats(scans);
  EXPECT_NEAR(s.points_per_scan, (122626 + 1961904 / 16) / 2.0, 1e-9);
  // The HDL-64E looks from +2 down to about -24.8 degrees: nearly nothing above +3 or below -26.
  double outside = 0.0;
  for (std::size_t b = 0; b < s.elevation_hist.size(); ++b) {
    const double el = -30.0 + 0.5 * static_cast<double>(b);
    if (el > 3.0 || el < -26.0) outside += s.elevation_hist[b];
  }
  EXPECT_LT(outside, 0.01);
  EXPECT_GT(s.ground_fraction, 0.2);
  EXPECT_LT(s.ground_fraction, 0.8);
}

}  // namespace
}  // namespace sb::tools
