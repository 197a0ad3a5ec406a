// Local surface geometry of a point from its k nearest neighbours: the surface normal used by
// point-to-plane ICP and the regularised covariance used by GICP.
//
// The sample covariance C of the neighbourhood (the point included) is decomposed as
// C = U diag(l1, l2, l3) U^T with l1 <= l2 <= l3. The normal is the eigenvector of l1. The GICP
// covariance replaces the eigenvalues by scale * (epsilon, 1, 1) (Segal, Haehnel and Thrun,
// "Generalized-ICP", RSS 2009, section III.B: every point is a sample of a locally flat surface,
// certain along its normal and uncertain within it), which also keeps it invertible on lines.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "estimators/lidar/registration/kdtree.hpp"

namespace sb::est {

struct PointGeometryOptions {
  // Neighbours used for the normal and covariance, the point itself included. Default 10. More
  // neighbours smooth noisy surfaces and blur edges. Clouds smaller than this use all points.
  int neighbours = 10;
  // Eigenvalue along the normal relative to the in-plane ones (GICP's epsilon). Default 1e-3.
  double covariance_epsilon = 1e-3;
  // In-plane eigenvalue of the regularised covariance, m^2. Default 1 (Segal et al.). Only the
  // units of the GICP cost depend on it, not its minimiser.
  double covariance_scale_m2 = 1.0;
};

struct PointGeometry {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();         // unit; sign arbitrary
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // regularised, m^2
};

// Geometry at `point` from its neighbours in tree (a point of the tree, or any point near the
// surface the tree samples). Allocates nothing.
PointGeometry estimate_point_geometry(const KdTree& tree, const Eigen::Vector3f& point,
                                      const PointGeometryOptions& options = {});

// Geometry of every point of the tree, computed on `threads` threads (results do not depend on
// the thread count).
std::vector<PointGeometry> estimate_geometry(const KdTree& tree,
                                             const PointGeometryOptions& options = {},
                                             int threads = 2);

}  // namespace sb::est
