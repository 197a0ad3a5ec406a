#include "tools/runners/odometry_figures.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "core/report/figure.hpp"
#include "estimators/lidar/dae.hpp"
#include "estimators/lidar/projection.hpp"

namespace sb::tools {

report::PngBytes dae_projection_figure(const PointCloud& cloud, const est::DaeFilter& dae) {
  const est::TopDownProjection proj = est::project_top_down(cloud, dae.projection());
  const std::vector<std::uint8_t> keep = dae.mask(proj);
  const int n = proj.size;
  const int gap = std::max(4, n / 60);
  const int cols = 2 * n + gap;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> img(static_cast<std::size_t>(n) * cols, nan);
  std::size_t occupied = 0, kept = 0;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * n + c;
      const std::size_t row = static_cast<std::size_t>(r) * cols;
      if (!proj.count[i]) {
        img[row + c] = img[row + n + gap + c] = -1.0f;
        continue;
      }
      ++occupied;
      img[row + c] = proj.height[i];
      if (keep[i]) {
        ++kept;
        img[row + n + gap + c] = proj.height[i];
      } else {
        img[row + n + gap + c] = -1.0f;
      }
    }
  }
  report::ImageFigureOptions o;
  o.title = "Projection (left, " + std::to_string(occupied) + " pixels) and DAE-masked (right, " +
            std::to_string(kept) + " kept)";
  o.colormap = report::Colormap::kViridis;
  o.value_min = -1.0;
  o.value_max = 0.5;
  o.nan_color = report::Rgb{255, 255, 255};
  o.colorbar = true;
  o.width_px = 1500;
  o.height_px = 800;
  return report::image_figure(img.data(), n, cols, o);
}

report::PngBytes registration_overlay_figure(const PointCloud& source, const PointCloud& target,
                                             const geom::Pose& estimate, const geom::Pose& truth,
                                             const std::string& method) {
  constexpr double kRadius = 40.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Series by index (series_color repeats every 10): 7 grey, 12 green, 21 orange, 23 red; the
  // others stay empty and unnamed. Later series lie on top, so the target is drawn first.
  std::vector<report::Series> series(24);
  series[7].name = "target";
  series[12].name = "source, error < 5 cm";
  series[21].name = "5-20 cm";
  series[23].name = "> 20 cm";
  const auto add = [&](report::Series& s, double x, double y) {
    s.x.push_back(x);
    s.y.push_back(y);
    s.x.push_back(nan);  // a point with no finite neighbour is drawn as a dot
    s.y.push_back(nan);
  };
  for (std::size_t i = 0; i < target.size(); ++i) {
    const auto& p = target.xyz[i];
    if (std::isfinite(p.x()) && std::hypot(p.x(), p.y()) < kRadius) add(series[7], p.x(), p.y());
  }
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d p = source.xyz[i].cast<double>();
    if (!p.allFinite()) continue;
    const Eigen::Vector3d e = estimate * p;
    if (std::hypot(e.x(), e.y()) >= kRadius) continue;
    const double err = (e - truth * p).norm();
    sum += err;
    ++count;
    add(series[err < 0.05 ? 12 : err < 0.20 ? 21 : 23], e.x(), e.y());
  }
  report::LinePlotOptions o;
  o.title =
      method + ": mean point error " +
      std::to_string(static_cast<int>(std::lround(100.0 * sum / std::max<std::size_t>(count, 1)))) +
      " cm";
  o.x_label = "x [m]";
  o.y_label = "y [m]";
  o.equal_aspect = true;
  o.line_width_px = 1;
  o.width_px = 900;
  o.height_px = 900;
  return report::line_plot(series, o);
}

}  // namespace sb::tools
