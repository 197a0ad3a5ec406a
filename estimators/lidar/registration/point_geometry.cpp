#include "estimators/lidar/registration/point_geometry.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>

namespace sb::est {

namespace {
constexpr int kMaxNeighbours = 64;
}

PointGeometry estimate_point_geometry(const KdTree& tree, const Eigen::Vector3f& point,
                                      const PointGeometryOptions& options) {
  std::array<std::uint32_t, kMaxNeighbours> indices;
  std::array<float, kMaxNeighbours> sq_distances;
  const std::size_t k = static_cast<std::size_t>(std::clamp(options.neighbours, 3, kMaxNeighbours));
  const std::size_t found = tree.knn(point, k, indices.data(), sq_distances.data());
  PointGeometry g;
  if (found < 3) return g;  // a plane needs three points; keep the isotropic default

  // Two-pass mean and covariance in double: KITTI coordinates reach 100 m, the surfaces are cm.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < found; ++i) mean += tree.points()[indices[i]].cast<double>();
  mean /= static_cast<double>(found);
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < found; ++i) {
    const Eigen::Vector3d d = tree.points()[indices[i]].cast<double>() - mean;
    c.noalias() += d * d.transpose();
  }
  c /= static_cast<double>(found);

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);  // eigenvalues ascending
  const Eigen::Matrix3d& u = eig.eigenvectors();
  g.normal = u.col(0).normalized();
  const Eigen::Vector3d values(options.covariance_epsilon, 1.0, 1.0);
  g.covariance = options.covariance_scale_m2 * (u * values.asDiagonal() * u.transpose());
  return g;
}

std::vector<PointGeometry> estimate_geometry(const KdTree& tree,
                                             const PointGeometryOptions& options, int threads) {
  std::vector<PointGeometry> out(tree.size());
  tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tree.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i)
                          out[i] = estimate_point_geometry(tree, tree.points()[i], options);
                      });
  });
  return out;
}

}  // namespace sb::est
