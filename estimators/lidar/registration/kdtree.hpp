// A static k-d tree over 3D points (nanoflann underneath) for nearest and k-nearest queries.
//
// The tree keeps its own copy of the points, so it stays valid when the cloud it was built from
// goes away. Queries are const and safe to run from many threads at once. Indices refer to the
// vector given to the constructor. All points must be finite (registration filters them first).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/types/point_cloud.hpp"

namespace sb::est {

class KdTree {
 public:
  // Builds the tree. leaf_size: points per leaf (nanoflann's leaf_max_size), default 10; larger
  // leaves build faster and query a little slower.
  explicit KdTree(std::vector<Eigen::Vector3f> points, std::size_t leaf_size = 10);
  explicit KdTree(const PointCloud& cloud, std::size_t leaf_size = 10);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  const std::vector<Eigen::Vector3f>& points() const { return points_; }

  // Nearest point to query: false only for an empty tree. sq_distance in m^2.
  bool nearest(const Eigen::Vector3f& query, std::uint32_t& index, float& sq_distance) const;

  // The nearest point at most sqrt(bound_sq) away, or false when there is none. A candidate
  // (index < size() on entry, for example the previous iteration's match) at or under the bound
  // tightens it before the search, which then visits far fewer leaves; the answer is the same
  // nearest point, ties going to the candidate. index and sq_distance are written only on true.
  bool nearest_within(const Eigen::Vector3f& query, float bound_sq, std::uint32_t& index,
                      float& sq_distance) const;

  // The min(k, size()) nearest points, closest first, written to indices and sq_distances (both
  // must hold k entries). Returns how many were found. Allocates nothing.
  std::size_t knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices,
                  float* sq_distances) const;

 private:
  struct Index;
  std::vector<Eigen::Vector3f> points_;
  std::unique_ptr<Index> index_;
};

}  // namespace sb::est
