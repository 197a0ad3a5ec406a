#include "estimators/lidar/projection.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

namespace sb::est {

bool projection_pixel(const ProjectionParams& p, float x, float y, int& row, int& col) {
  const int n = p.size();
  const double r = std::floor((p.range_m - y) / p.cell_m);
  const double c = std::floor((x + p.range_m) / p.cell_m);
  if (!(r >= 0 && r < n && c >= 0 && c < n)) return false;
  row = static_cast<int>(r);
  col = static_cast<int>(c);
  return true;
}

TopDownProjection project_top_down(const PointCloud& cloud, const ProjectionParams& params) {
  if (!(params.cell_m > 0 && params.range_m > 0 && params.z_range_m > 0)) {
    throw std::invalid_argument("projection: range, cell and z range must be positive");
  }
  TopDownProjection out;
  out.params = params;
  out.size = params.size();
  const std::size_t pixels = static_cast<std::size_t>(out.size) * out.size;
  std::vector<double> sum(pixels, 0.0);
  out.count.assign(pixels, 0);
  out.point_pixel.resize(cloud.size());
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Eigen::Vector3f& p = cloud.xyz[k];
    int row, col;
    if (!projection_pixel(params, p.x(), p.y(), row, col)) {
      out.point_pixel[k] = -1;
      continue;
    }
    const std::size_t i = static_cast<std::size_t>(row) * out.size + col;
    out.point_pixel[k] = static_cast<std::int32_t>(i);
    sum[i] += std::clamp(p.z() / params.z_range_m, -1.0, 1.0);
    out.count[i] += 1;
  }
  out.height.assign(pixels, 0.0f);
  for (std::size_t i = 0; i < pixels; ++i) {
    if (out.count[i] == 0) continue;
    out.height[i] = static_cast<float>(sum[i] / out.count[i]);
    out.occupied.push_back(static_cast<std::int32_t>(i));
  }
  return out;
}

PointCloud unproject(const TopDownProjection& proj, const std::vector<std::uint8_t>& keep) {
  if (keep.size() != proj.height.size()) {
    throw std::invalid_argument("unproject: the mask has " + std::to_string(keep.size()) +
                                " pixels, the projection " + std::to_string(proj.height.size()));
  }
  const ProjectionParams& p = proj.params;
  PointCloud out;
  for (int row = 0; row < proj.size; ++row) {
    for (int col = 0; col < proj.size; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * proj.size + col;
      if (!keep[i] || proj.count[i] == 0) continue;
      const double x = (col + 0.5) * p.cell_m - p.range_m;
      const double y = p.range_m - (row + 0.5) * p.cell_m;
      const double z = proj.height[i] * p.z_range_m;
      out.push_back(Eigen::Vector3d(x, y, z).cast<float>());
    }
  }
  return out;
}

PointCloud pixel_centroids(const PointCloud& cloud, const ProjectionParams& params,
                           const std::vector<std::uint8_t>& keep, double z_bin_m) {
  const std::size_t n = static_cast<std::size_t>(params.size()) * params.size();
  if (keep.size() != n) throw std::invalid_argument("pixel_centroids: mask size mismatch");
  return pixel_centroids(cloud, project_top_down(cloud, params), keep, z_bin_m);
}

PointCloud pixel_centroids(const PointCloud& cloud, const TopDownProjection& projection,
                           const std::vector<std::uint8_t>& keep, double z_bin_m, int cells) {
  const std::size_t n = static_cast<std::size_t>(projection.size) * projection.size;
  if (keep.size() != n) throw std::invalid_argument("pixel_centroids: mask size mismatch");
  if (!(z_bin_m >= 0)) throw std::invalid_argument("pixel_centroids: z bin must be >= 0");
  if (cells < 1) throw std::invalid_argument("pixel_centroids: cells must be >= 1");
  if (projection.point_pixel.size() != cloud.size()) {
    throw std::invalid_argument("pixel_centroids: the projection is not the cloud's");
  }
  // Slots in row-major order of the kept occupied pixels (of the squares holding one, for
  // cells > 1), so the output order does not depend on the order of the points. Only those
  // slots are ever read.
  std::vector<std::int32_t> listed;  // for a projection built by hand, without the list
  if (projection.occupied.empty()) {
    for (std::size_t i = 0; i < n; ++i)
      if (projection.count[i] > 0) listed.push_back(static_cast<std::int32_t>(i));
  }
  const std::vector<std::int32_t>& occupied =
      projection.occupied.empty() ? listed : projection.occupied;
  const int size = projection.size;
  const int coarse_size = (size + cells - 1) / cells;
  const auto coarse = [&](std::int32_t pixel) {
    return static_cast<std::size_t>(pixel / size / cells) * coarse_size + (pixel % size) / cells;
  };
  const std::size_t slot_count =
      cells == 1 ? n : static_cast<std::size_t>(coarse_size) * coarse_size;
  std::unique_ptr<std::int32_t[]> slot(new std::int32_t[slot_count]);
  std::int32_t slots = 0;
  if (cells == 1) {
    for (std::int32_t i : occupied) {
      if (keep[static_cast<std::size_t>(i)]) slot[static_cast<std::size_t>(i)] = slots++;
    }
  } else {
    std::vector<std::uint8_t> used(slot_count, 0);
    for (std::int32_t i : occupied) {
      if (keep[static_cast<std::size_t>(i)]) used[coarse(i)] = 1;
    }
    for (std::size_t c = 0; c < slot_count; ++c) {
      if (used[c]) slot[c] = slots++;
    }
  }
  // Counting sort of the kept points by slot (stable: each slot's points in cloud order).
  std::vector<std::int32_t> point_slot(cloud.size(), -1);
  std::vector<std::uint32_t> start(static_cast<std::size_t>(slots) + 1, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t pixel = projection.point_pixel[i];
    if (pixel < 0 || !keep[static_cast<std::size_t>(pixel)]) continue;
    const std::int32_t s = slot[cells == 1 ? static_cast<std::size_t>(pixel) : coarse(pixel)];
    point_slot[i] = s;
    start[static_cast<std::size_t>(s) + 1] += 1;
  }
  for (std::size_t s = 0; s < static_cast<std::size_t>(slots); ++s) start[s + 1] += start[s];
  std::vector<std::uint32_t> order(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (point_slot[i] >= 0) order[fill[static_cast<std::size_t>(point_slot[i])]++] = i;
  }
  PointCloud out;
  out.reserve(static_cast<std::size_t>(slots));
  std::vector<std::pair<std::int64_t, std::uint32_t>> bins;  // (z bin, point) of one pixel
  for (std::size_t s = 0; s < static_cast<std::size_t>(slots); ++s) {
    bins.clear();
    for (std::uint32_t k = start[s]; k < start[s + 1]; ++k) {
      const float z = cloud.xyz[order[k]].z();
      const auto bin = z_bin_m > 0 ? static_cast<std::int64_t>(std::floor(z / z_bin_m)) : 0;
      bins.emplace_back(bin, order[k]);
    }
    // By bin, then by point index: deterministic sums. The points come in index order, so for
    // the few points of a pixel an insertion sort on the bin alone does it.
    if (bins.size() > 16) {
      std::sort(bins.begin(), bins.end());
    } else {
      for (std::size_t a = 1; a < bins.size(); ++a) {
        const auto item = bins[a];
        std::size_t b = a;
        for (; b > 0 && bins[b - 1].first > item.first; --b) bins[b] = bins[b - 1];
        bins[b] = item;
      }
    }
    for (std::size_t a = 0; a < bins.size();) {
      std::size_t b = a;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (; b < bins.size() && bins[b].first == bins[a].first; ++b) {
        sum += cloud.xyz[bins[b].second].cast<double>();
      }
      out.push_back((sum / static_cast<double>(b - a)).cast<float>());
      a = b;
    }
  }
  return out;
}

std::vector<std::size_t> points_in_kept_pixels(const PointCloud& cloud,
                                               const ProjectionParams& params,
                                               const std::vector<std::uint8_t>& keep) {
  const std::size_t n = static_cast<std::size_t>(params.size()) * params.size();
  if (keep.size() != n) throw std::invalid_argument("points_in_kept_pixels: mask size mismatch");
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    int row, col;
    if (projection_pixel(params, cloud.xyz[i].x(), cloud.xyz[i].y(), row, col) &&
        keep[static_cast<std::size_t>(row) * params.size() + col]) {
      idx.push_back(i);
    }
  }
  return idx;
}

}  // namespace sb::est
