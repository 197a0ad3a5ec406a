#include "estimators/lidar/projection.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

namespace sb::est {

namespace {

// x / cell, as a multiplication where that is the same number: for a cell that is a power of
// two (0.25 m), 1 / cell is exact and so is scaling by it.
struct CellScale {
  explicit CellScale(double cell) : cell(cell) {
    int e = 0;
    exact = std::frexp(cell, &e) == 0.5;
    inverse = 1.0 / cell;
  }
  double operator()(double x) const { return exact ? x * inverse : x / cell; }
  double cell, inverse;
  bool exact;
};

// Pixel of (x, y) as projection_pixel. floor(r) lies in [0, n) exactly when r does (NaN never),
// and for r >= 0 floor is truncation: no call to floor.
inline bool pixel_of(const ProjectionParams& p, const CellScale& scale, int n, float x, float y,
                     int& row, int& col) {
  const double r = scale(p.range_m - y);
  const double c = scale(x + p.range_m);
  if (!(r >= 0 && r < n && c >= 0 && c < n)) return false;
  row = static_cast<int>(r);
  col = static_cast<int>(c);
  return true;
}

}  // namespace

bool projection_pixel(const ProjectionParams& p, float x, float y, int& row, int& col) {
  return pixel_of(p, CellScale(p.cell_m), p.size(), x, y, row, col);
}

TopDownProjection project_top_down(const PointCloud& cloud, const ProjectionParams& params) {
  if (!(params.cell_m > 0 && params.range_m > 0 && params.z_range_m > 0)) {
    throw std::invalid_argument("projection: range, cell and z range must be positive");
  }
  TopDownProjection out;
  out.params = params;
  out.size = params.size();
  const std::size_t pixels = static_cast<std::size_t>(out.size) * out.size;
  out.count.assign(pixels, 0);
  out.point_pixel.resize(cloud.size());
  std::uint32_t* count = out.count.data();
  std::int32_t* point_pixel = out.point_pixel.data();
  const CellScale scale(params.cell_m);
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Eigen::Vector3f& p = cloud.xyz[k];
    int row, col;
    if (!pixel_of(params, scale, out.size, p.x(), p.y(), row, col)) {
      point_pixel[k] = -1;
      continue;
    }
    const std::size_t i = static_cast<std::size_t>(row) * out.size + col;
    point_pixel[k] = static_cast<std::int32_t>(i);
    count[i] += 1;
  }
  // The occupied pixels in row-major order. Mostly empty: eight pixels are skipped at a time,
  // and the others listed without a branch (into the slot image, free until the next step).
  std::unique_ptr<std::int32_t[]> slot(new std::int32_t[pixels]);
  std::int32_t* listed = slot.get();
  std::size_t occupied = 0, i = 0;
  for (; i + 8 <= pixels; i += 8) {
    if ((count[i] | count[i + 1] | count[i + 2] | count[i + 3] | count[i + 4] | count[i + 5] |
         count[i + 6] | count[i + 7]) == 0) {
      continue;
    }
    for (std::size_t j = i; j < i + 8; ++j) {
      listed[occupied] = static_cast<std::int32_t>(j);
      occupied += count[j] != 0 ? 1 : 0;
    }
  }
  for (; i < pixels; ++i) {
    listed[occupied] = static_cast<std::int32_t>(i);
    occupied += count[i] != 0 ? 1 : 0;
  }
  out.occupied.assign(listed, listed + occupied);
  // The heights are summed in double over the occupied pixels alone (a few percent of the
  // image), each pixel's points in cloud order: a slot a pixel, written only where occupied,
  // so the slot image needs no clearing.
  for (std::size_t k = 0; k < out.occupied.size(); ++k) {
    slot[static_cast<std::size_t>(out.occupied[k])] = static_cast<std::int32_t>(k);
  }
  std::vector<double> sum(out.occupied.size(), 0.0);
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const std::int32_t i = point_pixel[k];
    if (i < 0) continue;
    sum[static_cast<std::size_t>(slot[static_cast<std::size_t>(i)])] +=
        std::clamp(cloud.xyz[k].z() / params.z_range_m, -1.0, 1.0);
  }
  out.height.assign(pixels, 0.0f);
  for (std::size_t k = 0; k < out.occupied.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(out.occupied[k]);
    out.height[i] = static_cast<float>(sum[k] / out.count[i]);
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
  // The slot of each kept occupied pixel (its square's, for cells > 1), written there only: the
  // points then find theirs without a division.
  std::unique_ptr<std::int32_t[]> slot(new std::int32_t[n]);
  std::int32_t slots = 0;
  if (cells == 1) {
    for (std::int32_t i : occupied) {
      if (keep[static_cast<std::size_t>(i)]) slot[static_cast<std::size_t>(i)] = slots++;
    }
  } else {
    // Each kept pixel's square, its row found by walking the rows (the list is row-major).
    std::vector<std::int32_t> square_of(occupied.size(), -1);
    std::vector<int> coarse_col(static_cast<std::size_t>(size));
    for (int c = 0; c < size; ++c) coarse_col[static_cast<std::size_t>(c)] = c / cells;
    const std::size_t squares = static_cast<std::size_t>(coarse_size) * coarse_size;
    std::vector<std::int32_t> square_slot(squares, 0);
    int row = 0;
    for (std::size_t k = 0; k < occupied.size(); ++k) {
      const std::int32_t i = occupied[k];
      if (i < row * size) row = i / size;  // (a list made by hand may not be sorted)
      while (i >= (row + 1) * size) ++row;
      if (!keep[static_cast<std::size_t>(i)]) continue;
      const std::int32_t q =
          (row / cells) * coarse_size + coarse_col[static_cast<std::size_t>(i - row * size)];
      square_of[k] = q;
      square_slot[static_cast<std::size_t>(q)] = 1;
    }
    // Squares numbered in row-major order; most are empty, skipped eight at a time.
    std::size_t c = 0;
    for (; c + 8 <= squares; c += 8) {
      const std::int32_t* q = square_slot.data() + c;
      if ((q[0] | q[1] | q[2] | q[3] | q[4] | q[5] | q[6] | q[7]) == 0) continue;
      for (std::size_t d = c; d < c + 8; ++d) {
        if (square_slot[d]) square_slot[d] = slots++;
      }
    }
    for (; c < squares; ++c) {
      if (square_slot[c]) square_slot[c] = slots++;
    }
    for (std::size_t k = 0; k < occupied.size(); ++k) {
      if (square_of[k] >= 0) {
        slot[static_cast<std::size_t>(occupied[k])] =
            square_slot[static_cast<std::size_t>(square_of[k])];
      }
    }
  }
  // Counting sort of the kept points by slot (stable: each slot's points in cloud order).
  std::vector<std::int32_t> point_slot(cloud.size(), -1);
  std::vector<std::uint32_t> start(static_cast<std::size_t>(slots) + 1, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t pixel = projection.point_pixel[i];
    if (pixel < 0 || !keep[static_cast<std::size_t>(pixel)]) continue;
    const std::int32_t s = slot[static_cast<std::size_t>(pixel)];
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
  const CellScale bin_scale(z_bin_m > 0 ? z_bin_m : 1.0);
  constexpr std::int64_t kDirectBins = 64;
  std::vector<Eigen::Vector3d> bin_sum(kDirectBins);
  std::vector<std::uint32_t> bin_count(kDirectBins);
  std::vector<std::pair<std::int64_t, std::uint32_t>> bins;  // (z bin, point) of one pixel
  for (std::size_t s = 0; s < static_cast<std::size_t>(slots); ++s) {
    bins.clear();
    for (std::uint32_t k = start[s]; k < start[s + 1]; ++k) {
      std::int64_t bin = 0;
      if (z_bin_m > 0) {  // floor(z / z_bin_m), z finite: truncation, one down below zero
        const double q = bin_scale(cloud.xyz[order[k]].z());
        bin = static_cast<std::int64_t>(q);
        bin -= static_cast<double>(bin) > q ? 1 : 0;
      }
      bins.emplace_back(bin, order[k]);
    }
    // Each bin's mean, bins ascending, each bin's points summed in index order (the order they
    // come in): deterministic sums. Bins of a slot span a few values: counted in place.
    std::int64_t lo = bins.empty() ? 0 : bins[0].first, hi = lo;
    for (const auto& b : bins) {
      lo = std::min(lo, b.first);
      hi = std::max(hi, b.first);
    }
    if (hi - lo < kDirectBins) {
      const std::size_t span = static_cast<std::size_t>(hi - lo) + 1;
      std::fill(bin_sum.begin(), bin_sum.begin() + static_cast<std::ptrdiff_t>(span),
                Eigen::Vector3d::Zero());
      std::fill(bin_count.begin(), bin_count.begin() + static_cast<std::ptrdiff_t>(span), 0u);
      for (const auto& b : bins) {
        const auto j = static_cast<std::size_t>(b.first - lo);
        bin_sum[j] += cloud.xyz[b.second].cast<double>();
        bin_count[j] += 1;
      }
      for (std::size_t j = 0; j < span; ++j) {
        if (bin_count[j] != 0) out.push_back((bin_sum[j] / bin_count[j]).cast<float>());
      }
      continue;
    }
    std::stable_sort(bins.begin(), bins.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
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
  const CellScale scale(params.cell_m);
  const int size = params.size();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    int row, col;
    if (pixel_of(params, scale, size, cloud.xyz[i].x(), cloud.xyz[i].y(), row, col) &&
        keep[static_cast<std::size_t>(row) * params.size() + col]) {
      idx.push_back(i);
    }
  }
  return idx;
}

}  // namespace sb::est
