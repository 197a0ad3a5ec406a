// The top-down projection of a scan used by the denoising autoencoder (dissertation eqs. 3.3-3.5):
// a square grid over x, y in the sensor frame; each pixel holds the mean normalised height of the
// points that fall in it, and 0 where none do.
//
//   row = floor((range - y) / cell),   col = floor((x + range) / cell),   h = z / z_range
//
// With the defaults (+-75 m, 25 cm) the image is 600 x 600; row 0 is +y (left of the sensor),
// column 0 is -x (behind it). Inverting keeps the pixel centre and its mean height, which both
// removes what the mask drops and shrinks the cloud to one point a pixel.
#pragma once

#include <cstdint>
#include <vector>

#include "core/types/point_cloud.hpp"

namespace sb::est {

struct ProjectionParams {
  double range_m = 75.0;  // half the side of the square, metres (x_range = y_range)
  double cell_m = 0.25;   // pixel size, metres (delta x = delta y)
  // Heights are divided by this (z_range) and clamped to [-1, 1]. The seed work does not state
  // its value; 3 m keeps a sensor-height ground (-1.7 m) and most of the street inside the range.
  double z_range_m = 3.0;

  int size() const { return static_cast<int>(2.0 * range_m / cell_m + 0.5); }
};

struct TopDownProjection {
  ProjectionParams params;
  int size = 0;                      // rows = cols
  std::vector<float> height;         // size * size, row-major: mean normalised height, 0 if empty
  std::vector<std::uint32_t> count;  // points in each pixel
  // The pixel (row * size + col) of each point of the projected cloud, -1 outside the square:
  // what the inversions below reuse instead of projecting every point again.
  std::vector<std::int32_t> point_pixel;
  // The pixels with count > 0, in row-major order (filled by project_top_down).
  std::vector<std::int32_t> occupied;

  float at(int row, int col) const { return height[static_cast<std::size_t>(row * size + col)]; }
};

// Pixel of (x, y), or false when outside the square.
bool projection_pixel(const ProjectionParams& p, float x, float y, int& row, int& col);

TopDownProjection project_top_down(const PointCloud& cloud, const ProjectionParams& params = {});

// One point a kept pixel (keep[i] != 0 and count > 0), at the pixel centre and its mean height.
PointCloud unproject(const TopDownProjection& projection, const std::vector<std::uint8_t>& keep);

// The points of `cloud` in kept pixels, replaced by their means: with z_bin_m = 0 one point a
// pixel (the DAE's `centroid` mode); with z_bin_m > 0 one point for each z bin
// [k z_bin_m, (k + 1) z_bin_m) that holds points, so that a wall keeps its height (the `voxel`
// mode, the mean of each voxel of the kept pixels). Row-major pixel order, z ascending within a
// pixel. Unlike unproject it does not put x, y on the pixel grid, and z is not clamped.
PointCloud pixel_centroids(const PointCloud& cloud, const ProjectionParams& params,
                           const std::vector<std::uint8_t>& keep, double z_bin_m = 0.0);
// The same from the projection of `cloud` itself (its point_pixel), without projecting again,
// and with the points of each square of cells x cells pixels (from row 0, column 0) taken
// together: cells = 2 gives the means of 0.5 m voxels with the defaults and z_bin_m = 0.5.
// Squares in row-major order. Throws std::invalid_argument for cells < 1.
PointCloud pixel_centroids(const PointCloud& cloud, const TopDownProjection& projection,
                           const std::vector<std::uint8_t>& keep, double z_bin_m = 0.0,
                           int cells = 1);

// Indices of the raw points whose pixel is kept (the DAE's `points` mode).
std::vector<std::size_t> points_in_kept_pixels(const PointCloud& cloud,
                                               const ProjectionParams& params,
                                               const std::vector<std::uint8_t>& keep);

}  // namespace sb::est
