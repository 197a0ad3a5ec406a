#include "estimators/lidar/filters.hpp"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sb::est {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void require_consistent(const PointCloud& cloud, const char* where) {
  if (cloud.consistent()) return;
  std::ostringstream msg;
  msg << where << ": point cloud attributes are not aligned with xyz (" << cloud.xyz.size()
      << " points, " << cloud.intensity.size() << " intensity, " << cloud.time_s.size()
      << " time_s, " << cloud.ring.size() << " ring, " << cloud.label.size()
      << " label); every attribute needs one entry per point";
  throw std::invalid_argument(msg.str());
}

bool finite(const Eigen::Vector3f& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

// The points at `indices` (any integer type), attributes following.
template <typename Index>
PointCloud gather(const PointCloud& cloud, const std::vector<Index>& indices) {
  PointCloud out;
  out.reserve(indices.size());
  for (const Index i : indices) {
    const auto k = static_cast<std::size_t>(i);
    out.push_back(cloud.xyz[k], cloud.intensity[k], cloud.time_s[k], cloud.ring[k], cloud.label[k]);
  }
  return out;
}

// A copy without the non-finite points, and how many were dropped.
PointCloud finite_copy(const PointCloud& cloud, std::size_t& removed) {
  PointCloud out = cloud;
  removed = remove_non_finite(out);
  return out;
}

// 21 bits per axis, offset to unsigned, packed into one 64-bit key.
constexpr std::int64_t kVoxelHalfRange = std::int64_t{1} << 20;

std::uint64_t voxel_key(const Eigen::Vector3f& p, double inv_leaf, double leaf_m) {
  std::uint64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double v = std::floor(static_cast<double>(p[axis]) * inv_leaf);
    if (!(v >= -static_cast<double>(kVoxelHalfRange) && v < static_cast<double>(kVoxelHalfRange))) {
      std::ostringstream msg;
      msg << "voxel_grid: point (" << p.x() << ", " << p.y() << ", " << p.z()
          << ") m is outside the voxel range of leaf_m = " << leaf_m
          << " (|p / leaf_m| < 2^20 = " << kVoxelHalfRange << "); use a larger leaf_m";
      throw std::invalid_argument(msg.str());
    }
    key = (key << 21) | static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + kVoxelHalfRange);
  }
  return key;
}

}  // namespace

std::size_t remove_non_finite(PointCloud& cloud) {
  require_consistent(cloud, "remove_non_finite");
  const std::size_t n = cloud.size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(cloud.xyz[i])) continue;
    if (kept != i) {
      cloud.xyz[kept] = cloud.xyz[i];
      cloud.intensity[kept] = cloud.intensity[i];
      cloud.time_s[kept] = cloud.time_s[i];
      cloud.ring[kept] = cloud.ring[i];
      cloud.label[kept] = cloud.label[i];
    }
    ++kept;
  }
  cloud.resize(kept);
  return n - kept;
}

FilterResult statistical_outlier_removal(const PointCloud& cloud, const SorOptions& options) {
  const auto start = Clock::now();
  if (options.mean_k < 1) {
    throw std::invalid_argument("statistical_outlier_removal: mean_k = " +
                                std::to_string(options.mean_k) + ", expected >= 1");
  }
  if (!std::isfinite(options.std_multiplier)) {
    throw std::invalid_argument("statistical_outlier_removal: std_multiplier = " +
                                std::to_string(options.std_multiplier) + ", expected finite");
  }
  require_consistent(cloud, "statistical_outlier_removal");

  FilterResult result;
  PointCloud clean = finite_copy(cloud, result.non_finite_removed);
  if (clean.empty()) {
    result.time_s = seconds_since(start);
    return result;
  }
  if (clean.size() <= static_cast<std::size_t>(options.mean_k)) {
    throw std::invalid_argument(
        "statistical_outlier_removal: the cloud has " + std::to_string(clean.size()) +
        " finite points, expected more than mean_k = " + std::to_string(options.mean_k) +
        "; lower mean_k for small clouds");
  }

  // Only xyz goes to PCL: attributes follow through the kept indices.
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl_cloud->resize(clean.size());
  for (std::size_t i = 0; i < clean.size(); ++i) {
    (*pcl_cloud)[i] = pcl::PointXYZ(clean.xyz[i].x(), clean.xyz[i].y(), clean.xyz[i].z());
  }
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(pcl_cloud);
  sor.setMeanK(options.mean_k);
  sor.setStddevMulThresh(options.std_multiplier);
  sor.setNegative(false);
  pcl::Indices kept;
  sor.filter(kept);

  result.cloud = gather(clean, kept);
  result.time_s = seconds_since(start);
  return result;
}

FilterResult voxel_grid(const PointCloud& cloud, const VoxelOptions& options) {
  const auto start = Clock::now();
  if (!(std::isfinite(options.leaf_m) && options.leaf_m > 0.0)) {
    throw std::invalid_argument("voxel_grid: leaf_m = " + std::to_string(options.leaf_m) +
                                " m, expected finite and > 0");
  }
  require_consistent(cloud, "voxel_grid");

  FilterResult result;
  const PointCloud clean = finite_copy(cloud, result.non_finite_removed);
  const std::size_t n = clean.size();
  const double inv_leaf = 1.0 / options.leaf_m;
  if (n > UINT32_MAX) {
    throw std::invalid_argument("voxel_grid: " + std::to_string(n) +
                                " points, expected at most 2^32 - 1");
  }

  // Sorting (key, index) pairs groups each voxel's points in input order, deterministically.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    keyed[i] = {voxel_key(clean.xyz[i], inv_leaf, options.leaf_m), static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());

  std::vector<std::uint32_t> chosen;       // representative (or first) index per voxel
  std::vector<Eigen::Vector3f> centroids;  // only for VoxelPoint::centroid
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin + 1;
    while (end < n && keyed[end].first == keyed[begin].first) ++end;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = begin; k < end; ++k) sum += clean.xyz[keyed[k].second].cast<double>();
    const Eigen::Vector3d centroid = sum / static_cast<double>(end - begin);
    if (options.representative == VoxelPoint::centroid) {
      chosen.push_back(keyed[begin].second);
      centroids.push_back(centroid.cast<float>());
    } else {
      std::uint32_t best = keyed[begin].second;
      double best_d2 = (clean.xyz[best].cast<double>() - centroid).squaredNorm();
      for (std::size_t k = begin + 1; k < end; ++k) {
        const double d2 = (clean.xyz[keyed[k].second].cast<double>() - centroid).squaredNorm();
        if (d2 < best_d2) {  // strict: ties keep the earlier point
          best = keyed[k].second;
          best_d2 = d2;
        }
      }
      chosen.push_back(best);
    }
    begin = end;
  }

  // Output in input order of the chosen points.
  std::vector<std::size_t> order(chosen.size());
  for (std::size_t v = 0; v < order.size(); ++v) order[v] = v;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return chosen[a] < chosen[b]; });
  std::vector<std::uint32_t> indices(order.size());
  for (std::size_t v = 0; v < order.size(); ++v) indices[v] = chosen[order[v]];
  result.cloud = gather(clean, indices);
  if (options.representative == VoxelPoint::centroid) {
    for (std::size_t v = 0; v < order.size(); ++v) result.cloud.xyz[v] = centroids[order[v]];
  }
  result.time_s = seconds_since(start);
  return result;
}

}  // namespace sb::est
