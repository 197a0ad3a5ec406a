#include "estimators/lidar/registration/kdtree.hpp"

#include <cmath>
#include <limits>
#include <nanoflann.hpp>

namespace sb::est {
namespace {

// nanoflann's dataset interface over the tree's own points.
struct PointsAdaptor {
  const std::vector<Eigen::Vector3f>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                 PointsAdaptor, 3, std::uint32_t>;

// nanoflann result set for one nearest point under a bound: the bound prunes every branch that
// cannot hold a closer point, and only strictly closer points replace the best one.
struct BoundedNearest {
  float best_sq;
  std::uint32_t best;
  bool found;
  float worstDist() const { return best_sq; }
  bool full() const { return found; }
  bool addPoint(float dist, std::uint32_t index) {
    if (dist < best_sq) {
      best_sq = dist;
      best = index;
      found = true;
    }
    return true;
  }
};

}  // namespace

struct KdTree::Index {
  PointsAdaptor adaptor;
  Tree tree;
  Index(const std::vector<Eigen::Vector3f>* points, std::size_t leaf_size)
      : adaptor{points}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size)) {}
};

KdTree::KdTree(std::vector<Eigen::Vector3f> points, std::size_t leaf_size)
    : points_(std::move(points)) {
  index_ = std::make_unique<Index>(&points_, leaf_size);
}

KdTree::KdTree(const PointCloud& cloud, std::size_t leaf_size) : KdTree(cloud.xyz, leaf_size) {}

KdTree::~KdTree() = default;

// Moving a std::vector keeps its buffer, but the adaptor points at the vector object itself.
KdTree::KdTree(KdTree&& other) noexcept
    : points_(std::move(other.points_)), index_(std::move(other.index_)) {
  if (index_) index_->adaptor.points = &points_;
}

KdTree& KdTree::operator=(KdTree&& other) noexcept {
  points_ = std::move(other.points_);
  index_ = std::move(other.index_);
  if (index_) index_->adaptor.points = &points_;
  return *this;
}

bool KdTree::nearest(const Eigen::Vector3f& query, std::uint32_t& index, float& sq_distance) const {
  return knn(query, 1, &index, &sq_distance) == 1;
}

bool KdTree::nearest_within(const Eigen::Vector3f& query, float bound_sq, std::uint32_t& index,
                            float& sq_distance) const {
  if (points_.empty()) return false;
  // Only strictly closer points are taken: the next float up makes the bound inclusive.
  BoundedNearest result{std::nextafter(bound_sq, std::numeric_limits<float>::infinity()), 0, false};
  if (index < points_.size()) {
    const float d = (points_[index] - query).squaredNorm();
    if (d <= bound_sq) result = {d, index, true};
  }
  index_->tree.findNeighbors(result, query.data(), nanoflann::SearchParams());
  if (!result.found) return false;
  index = result.best;
  sq_distance = result.best_sq;
  return true;
}

std::size_t KdTree::knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices,
                        float* sq_distances) const {
  if (points_.empty() || k == 0) return 0;
  nanoflann::KNNResultSet<float, std::uint32_t> result(k);
  result.init(indices, sq_distances);
  index_->tree.findNeighbors(result, query.data(), nanoflann::SearchParams());
  return result.size();
}

}  // namespace sb::est
