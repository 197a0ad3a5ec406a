// Point cloud pre-processing before registration: non-finite removal, the statistical outlier
// removal (SOR) of the seed work through PCL, and a voxel grid.
//
// Every filter takes and returns an sb::PointCloud and keeps its per-point attributes (intensity,
// time_s, ring, label) aligned with xyz: a kept point keeps its own attributes. NaN and infinite
// points are removed first (counted in FilterResult::non_finite_removed) and never reach PCL. An
// empty input gives an empty output, not an error. An input whose attributes are not aligned with
// xyz (PointCloud::consistent() false) throws std::invalid_argument.
#pragma once

#include <cstddef>

#include "core/types/point_cloud.hpp"

namespace sb::est {

struct FilterResult {
  PointCloud cloud;                    // the kept points, in input order
  std::size_t non_finite_removed = 0;  // points dropped for a NaN or infinite coordinate
  double time_s = 0.0;                 // wall time of the whole call, seconds
};

// Removes the points with a NaN or infinite x, y or z (attributes follow); returns how many.
// Throws std::invalid_argument when the cloud is not consistent().
std::size_t remove_non_finite(PointCloud& cloud);

// pcl::StatisticalOutlierRemoval (Rusu et al. 2008): for each point the mean distance d_i to its
// mean_k nearest neighbours (the point itself excluded); points with d_i > mean(d) +
// std_multiplier * std(d) are removed. The defaults are the seed work's values, set explicitly
// rather than taken from PCL. Cost: one k-d tree plus a mean_k-nearest search per point, so it
// grows with mean_k (see bench/pcl_bench.cpp for a full KITTI scan).
struct SorOptions {
  // Neighbours per point for the mean distance (count, default 500, >= 1). Larger k smooths the
  // statistic over a wider area: 500 on a 100k-point scan spans metres, so whole sparse regions
  // (far ground, isolated poles) count as outliers, not only single stray points.
  int mean_k = 500;
  // Threshold in standard deviations above the mean of the mean distances (unitless, default 0.25,
  // finite; negative values are allowed and remove more). Measured on KITTI seq 07 scan 0: 122,626
  // points in, 103,546 out (16% removed, mostly sparse far returns), about 8.6 s on one core.
  double std_multiplier = 0.25;
};

// Statistical outlier removal. Throws std::invalid_argument when the options are out of range, or
// when the cloud holds between 1 and mean_k finite points (PCL would read past its neighbour
// lists; lower mean_k for small clouds).
FilterResult statistical_outlier_removal(const PointCloud& cloud, const SorOptions& options = {});

// Which point stands for a voxel.
enum class VoxelPoint {
  // The measured point nearest the centroid of its voxel, with its own attributes: the output is a
  // subset of the input (in input order), so intensity, time, ring and label stay true values.
  nearest_to_centroid,
  // The centroid of the voxel (less noise for registration, what pcl::VoxelGrid returns) with the
  // attributes of the voxel's first point in input order; voxels come in the order of their first
  // point.
  centroid,
};

// Voxel grid on integer voxel coordinates floor(p / leaf_m), packed into one 64-bit key per point
// and sorted (deterministic, O(n log n)); our own rather than
// pcl::VoxelGrid because: pcl::VoxelGrid keeps only the fields of its point type (no time, ring or
// label), returns the input unchanged with a warning when the grid's voxel count overflows int32
// (a small leaf over a large scan), and its headers add compile time for ~60 lines of code.
struct VoxelOptions {
  // Voxel edge length, metres (default 0.2, finite, > 0). Voxel coordinates must fit 21 bits each
  // (|p / leaf_m| < 2^20, e.g. +-209 km at 0.2 m).
  double leaf_m = 0.2;
  // Representative point of each voxel (default: the measured point nearest the centroid).
  VoxelPoint representative = VoxelPoint::nearest_to_centroid;
};

// Voxel grid filter: one point per occupied voxel. Throws std::invalid_argument when leaf_m is
// out of range or a point lies outside the 21-bit voxel range (naming the point and the leaf).
FilterResult voxel_grid(const PointCloud& cloud, const VoxelOptions& options = {});

}  // namespace sb::est
