#include "estimators/lidar/projection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "core/random/stream.hpp"

namespace sb::est {
namespace {

TEST(EstimatorsProjection, PixelsFollowTheSeedEquations) {
  const ProjectionParams p;
  EXPECT_EQ(p.size(), 600);
  int row, col;
  ASSERT_TRUE(projection_pixel(p, 0.0f, 0.0f, row, col));
  EXPECT_EQ(row, 300);  // floor((75 - 0) / 0.25)
  EXPECT_EQ(col, 300);
  ASSERT_TRUE(projection_pixel(p, -74.9f, 74.9f, row, col));
  EXPECT_EQ(row, 0);
  EXPECT_EQ(col, 0);
  ASSERT_TRUE(projection_pixel(p, 10.1f, -3.3f, row, col));
  EXPECT_EQ(row, 313);  // floor(78.3 / 0.25) = 313
  EXPECT_EQ(col, 340);  // floor(85.1 / 0.25) = 340
  EXPECT_FALSE(projection_pixel(p, 75.0f, 0.0f, row, col));
  EXPECT_FALSE(projection_pixel(p, 0.0f, 80.0f, row, col));
}

// The projection takes x / cell as x * (1 / cell) when the cell is a power of two, truncates
// instead of calling floor, and sums heights over its list of occupied pixels: against the seed
// equations in double, with floor, and a dense image of sums, for cells of both kinds and points
// on and next to the pixel edges.
TEST(EstimatorsProjection, ProjectionIsTheDenseFloorComputation) {
  for (const double cell : {0.25, 0.3, 0.5, 0.2}) {
    ProjectionParams p;
    p.range_m = 30.0;
    p.cell_m = cell;
    const int n = p.size();
    RandomStream rng(11);
    PointCloud c;
    for (int k = 0; k < 20000; ++k) {
      double x = rng.uniform(-32, 32), y = rng.uniform(-32, 32);
      if (k % 4 == 0) {  // on an edge, or one float step either side of it
        x = std::round(x / cell) * cell;
        y = std::round(y / cell) * cell;
      }
      float fx = static_cast<float>(x), fy = static_cast<float>(y);
      if (k % 4 == 1) fx = std::nextafter(static_cast<float>(std::round(x / cell) * cell), 1e9f);
      if (k % 4 == 2) fy = std::nextafter(static_cast<float>(std::round(y / cell) * cell), -1e9f);
      c.push_back(Eigen::Vector3f(fx, fy, static_cast<float>(rng.uniform(-4, 4))));
    }
    const TopDownProjection proj = project_top_down(c, p);
    std::vector<double> sum(static_cast<std::size_t>(n) * n, 0.0);
    std::vector<std::uint32_t> count(sum.size(), 0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      const double r = std::floor((p.range_m - c.xyz[k].y()) / cell);
      const double q = std::floor((c.xyz[k].x() + p.range_m) / cell);
      const bool inside = r >= 0 && r < n && q >= 0 && q < n;
      int row = -1, col = -1;
      ASSERT_EQ(projection_pixel(p, c.xyz[k].x(), c.xyz[k].y(), row, col), inside) << cell;
      if (!inside) {
        EXPECT_EQ(proj.point_pixel[k], -1);
        continue;
      }
      EXPECT_EQ(row, static_cast<int>(r));
      EXPECT_EQ(col, static_cast<int>(q));
      const std::size_t i = static_cast<std::size_t>(r) * n + static_cast<std::size_t>(q);
      ASSERT_EQ(proj.point_pixel[k], static_cast<std::int32_t>(i));
      sum[i] += std::clamp(c.xyz[k].z() / p.z_range_m, -1.0, 1.0);
      count[i] += 1;
    }
    EXPECT_EQ(proj.count, count);
    std::vector<std::int32_t> occupied;
    for (std::size_t i = 0; i < sum.size(); ++i) {
      if (count[i] == 0) {
        EXPECT_EQ(proj.height[i], 0.0f);
        continue;
      }
      occupied.push_back(static_cast<std::int32_t>(i));
      EXPECT_EQ(proj.height[i], static_cast<float>(sum[i] / count[i]));
    }
    EXPECT_EQ(proj.occupied, occupied);
    EXPECT_GT(occupied.size(), 5000u);
  }
}

TEST(EstimatorsProjection, MeanNormalisedHeightAndEmptyPixels) {
  PointCloud c;
  c.push_back(Eigen::Vector3f(10.1f, -3.3f, -1.5f));
  c.push_back(Eigen::Vector3f(10.2f, -3.4f, -0.9f));  // same pixel
  c.push_back(Eigen::Vector3f(0.0f, 0.0f, 9.0f));     // clamped to 1
  c.push_back(Eigen::Vector3f(100.0f, 0.0f, 0.0f));   // outside
  const TopDownProjection proj = project_top_down(c);
  EXPECT_FLOAT_EQ(proj.at(313, 340), -0.4f);  // mean(-0.5, -0.3)
  EXPECT_EQ(proj.count[313 * 600 + 340], 2u);
  EXPECT_FLOAT_EQ(proj.at(300, 300), 1.0f);
  EXPECT_FLOAT_EQ(proj.at(0, 0), 0.0f);
  std::size_t occupied = 0;
  for (auto n : proj.count) occupied += n > 0;
  EXPECT_EQ(occupied, 2u);
}

TEST(EstimatorsProjection, UnprojectKeepsPixelCentresAndMaskedPoints) {
  PointCloud c;
  c.push_back(Eigen::Vector3f(10.1f, -3.3f, -1.5f));
  c.push_back(Eigen::Vector3f(10.2f, -3.4f, -0.9f));
  c.push_back(Eigen::Vector3f(-20.0f, 5.0f, 0.3f));
  const TopDownProjection proj = project_top_down(c);
  std::vector<std::uint8_t> keep(proj.height.size(), 1);
  int row, col;
  ASSERT_TRUE(projection_pixel(proj.params, -20.0f, 5.0f, row, col));
  keep[static_cast<std::size_t>(row) * 600 + col] = 0;  // the mask drops the third point
  const PointCloud back = unproject(proj, keep);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_FLOAT_EQ(back.xyz[0].x(), 10.125f);  // centre of column 340: 340.5 * 0.25 - 75
  EXPECT_FLOAT_EQ(back.xyz[0].y(), -3.375f);  // 75 - 313.5 * 0.25
  EXPECT_NEAR(back.xyz[0].z(), -1.2f, 1e-6f);
  const auto idx = points_in_kept_pixels(c, proj.params, keep);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 1}));
}

TEST(EstimatorsProjection, CentroidsAreTheMeanOfTheKeptPixelsPoints) {
  PointCloud c;
  c.push_back(Eigen::Vector3f(-20.0f, 5.0f, 0.3f));   // row 280, dropped below
  c.push_back(Eigen::Vector3f(10.2f, -3.4f, -0.9f));  // row 313
  c.push_back(Eigen::Vector3f(10.1f, -3.3f, -7.5f));  // same pixel; z outside the z range
  c.push_back(Eigen::Vector3f(0.01f, 30.2f, 1.0f));   // row 179, first in row-major order
  const TopDownProjection proj = project_top_down(c);
  std::vector<std::uint8_t> keep(proj.height.size(), 1);
  int row, col;
  ASSERT_TRUE(projection_pixel(proj.params, -20.0f, 5.0f, row, col));
  keep[static_cast<std::size_t>(row) * 600 + col] = 0;
  const PointCloud back = pixel_centroids(c, proj.params, keep);
  ASSERT_EQ(back.size(), 2u);  // kept pixels without points give nothing
  EXPECT_FLOAT_EQ(back.xyz[0].x(), 0.01f);
  EXPECT_FLOAT_EQ(back.xyz[0].y(), 30.2f);
  EXPECT_NEAR(back.xyz[1].x(), 10.15f, 1e-6f);  // not the pixel centre 10.125
  EXPECT_NEAR(back.xyz[1].y(), -3.35f, 1e-6f);  // not -3.375
  EXPECT_NEAR(back.xyz[1].z(), -4.2f, 1e-6f);   // unclamped mean
  EXPECT_THROW(pixel_centroids(c, proj.params, std::vector<std::uint8_t>(10, 1)),
               std::invalid_argument);
  // With 25 cm z bins the two points of row 313 (z -0.9 and -7.5) stay apart, lower first.
  const PointCloud voxels = pixel_centroids(c, proj.params, keep, 0.25);
  ASSERT_EQ(voxels.size(), 3u);
  EXPECT_FLOAT_EQ(voxels.xyz[1].z(), -7.5f);
  EXPECT_FLOAT_EQ(voxels.xyz[2].z(), -0.9f);
  EXPECT_FLOAT_EQ(voxels.xyz[2].x(), 10.2f);
}

// Squares of 2 x 2 pixels (0.5 m voxels with 0.5 m z bins): the means of brute-force voxel groups
// of the kept pixels' points, squares in row-major order, and more than the 16 points a pixel the
// insertion sort handles.
TEST(EstimatorsProjection, SquareVoxelsAreTheMeansOfTheirPoints) {
  RandomStream rng(5);
  PointCloud c;
  for (int i = 0; i < 4000; ++i) {
    c.push_back(
        Eigen::Vector3d(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-2, 2)).cast<float>());
  }
  const TopDownProjection proj = project_top_down(c);
  std::vector<std::uint8_t> keep(proj.height.size(), 0);
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = i % 3 != 0;  // drop a third
  const PointCloud voxels = pixel_centroids(c, proj, keep, 0.5, 2);
  // Brute force: (square row, square column, z bin) -> sum, count.
  std::map<std::tuple<int, int, long>, std::pair<Eigen::Vector3d, int>> groups;
  for (const auto& p : c.xyz) {
    int row, col;
    ASSERT_TRUE(projection_pixel(proj.params, p.x(), p.y(), row, col));
    if (!keep[static_cast<std::size_t>(row) * 600 + col]) continue;
    const std::tuple<int, int, long> key{row / 2, col / 2,
                                         static_cast<long>(std::floor(p.z() / 0.5))};
    auto& g = groups.try_emplace(key, Eigen::Vector3d::Zero(), 0).first->second;
    g.first += p.cast<double>();
    g.second += 1;
  }
  ASSERT_EQ(voxels.size(), groups.size());
  std::size_t k = 0;
  std::map<std::pair<int, int>, int> per_square;
  for (const auto& [key, g] : groups) {  // std::map order: square row, column, then z bin
    const Eigen::Vector3f mean = (g.first / g.second).cast<float>();
    EXPECT_LT((voxels.xyz[k] - mean).norm(), 1e-5f) << k;
    per_square[{std::get<0>(key), std::get<1>(key)}] += g.second;
    ++k;
  }
  int largest = 0;
  for (const auto& [square, n] : per_square) largest = std::max(largest, n);
  EXPECT_GT(largest, 16);
  // cells 1 is the pixel mode; cells 0 is refused.
  EXPECT_EQ(pixel_centroids(c, proj, keep, 0.25, 1).size(),
            pixel_centroids(c, proj.params, keep, 0.25).size());
  EXPECT_THROW(pixel_centroids(c, proj, keep, 0.5, 0), std::invalid_argument);
}

}  // namespace
}  // namespace sb::est
