#include "tools/generate/lidar_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/geometry/se3.hpp"
#include "core/report/figure.hpp"
#include "estimators/lidar/projection.hpp"

namespace sb::tools {

std::vector<std::uint8_t> top_down_png(const PointCloud& cloud) {
  const est::TopDownProjection proj = est::project_top_down(cloud);
  std::vector<float> img(proj.height.size());
  for (std::size_t i = 0; i < img.size(); ++i) {
    img[i] = proj.count[i] ? proj.height[i] : std::numeric_limits<float>::quiet_NaN();
  }
  report::ImageFigureOptions o;
  o.title = "Top-down projection (mean normalised height)";
  o.x_label = "x [m]";
  o.y_label = "y [m]";
  o.colormap = report::Colormap::kViridis;
  o.value_min = -1.0;
  o.value_max = 0.5;
  o.x_left = -proj.params.range_m;
  o.x_right = proj.params.range_m;
  o.y_top = proj.params.range_m;
  o.y_bottom = -proj.params.range_m;
  o.nan_color = report::Rgb{0, 0, 0};
  o.width_px = 760;
  o.height_px = 700;
  return report::image_figure(img.data(), proj.size, proj.size, o);
}

std::vector<std::uint8_t> range_image_png(const PointCloud& cloud,
                                          const std::vector<double>& elevations_rad,
                                          int azimuth_bins) {
  // Rows: lasers from the highest elevation down.
  std::vector<int> order(elevations_rad.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return elevations_rad[a] > elevations_rad[b]; });
  std::vector<int> row_of(elevations_rad.size());
  for (std::size_t r = 0; r < order.size(); ++r) row_of[order[r]] = static_cast<int>(r);
  const int rows = static_cast<int>(elevations_rad.size());
  std::vector<float> img(static_cast<std::size_t>(rows) * azimuth_bins,
                         std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.ring[i] >= row_of.size()) continue;
    const auto& p = cloud.xyz[i];
    const double az = std::atan2(p.y(), p.x());  // -pi..pi, 0 ahead
    int col = static_cast<int>((geom::kPi - az) / (2 * geom::kPi) * azimuth_bins);
    col = std::clamp(col, 0, azimuth_bins - 1);
    img[static_cast<std::size_t>(row_of[cloud.ring[i]]) * azimuth_bins + col] = p.norm();
  }
  report::ImageFigureOptions o;
  o.title = "Range image [m] (lasers by elevation, azimuth from behind, left to right)";
  o.colormap = report::Colormap::kTurbo;
  o.value_min = 0.0;
  o.value_max = 60.0;
  o.keep_aspect = false;
  o.nan_color = report::Rgb{0, 0, 0};
  o.width_px = 1100;
  o.height_px = 300;
  return report::image_figure(img.data(), rows, azimuth_bins, o);
}

}  // namespace sb::tools
