// The parts of the registration loop: k-d tree, local geometry, robust kernels and IRLS scale.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "estimators/lidar/registration/kdtree.hpp"
#include "estimators/lidar/registration/point_geometry.hpp"
#include "estimators/lidar/registration/robust_kernel.hpp"
#include "tests/estimators/registration_support.hpp"

namespace sb::est {
namespace {

// n points uniform in [-half, half]^2 x [-1, 1] m.
std::vector<Eigen::Vector3f> random_slab(RandomStream& rng, int n, double half) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < n; ++i)
    pts.emplace_back(rng.uniform(-half, half), rng.uniform(-half, half), rng.uniform(-1, 1));
  return pts;
}

TEST(EstimatorsRegistrationParts, KdTreeMatchesBruteForce) {
  RandomStream rng(7);
  const std::vector<Eigen::Vector3f> pts = random_slab(rng, 2000, 5);
  const KdTree tree(pts);
  ASSERT_EQ(tree.size(), pts.size());
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3f query(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 1));
    std::vector<std::pair<float, std::uint32_t>> all;
    for (std::uint32_t i = 0; i < pts.size(); ++i)
      all.emplace_back((pts[i] - query).squaredNorm(), i);
    std::sort(all.begin(), all.end());
    std::uint32_t idx = 0;
    float d2 = 0;
    ASSERT_TRUE(tree.nearest(query, idx, d2));
    EXPECT_EQ(idx, all[0].second);
    EXPECT_FLOAT_EQ(d2, all[0].first);
    std::uint32_t k_idx[8];
    float k_d2[8];
    ASSERT_EQ(tree.knn(query, 8, k_idx, k_d2), 8u);
    for (int k = 0; k < 8; ++k) EXPECT_FLOAT_EQ(k_d2[k], all[static_cast<std::size_t>(k)].first);
  }
  const KdTree small(std::vector<Eigen::Vector3f>(3, Eigen::Vector3f::Zero()));
  std::uint32_t k_idx[8];
  float k_d2[8];
  EXPECT_EQ(small.knn(Eigen::Vector3f::Ones(), 8, k_idx, k_d2), 3u);
  const KdTree empty(std::vector<Eigen::Vector3f>{});
  EXPECT_FALSE(empty.nearest(Eigen::Vector3f::Zero(), k_idx[0], k_d2[0]));
}

// The bounded search of the ICP loop: the same nearest point as brute force when it lies within
// the bound (inclusive), none beyond it, whatever candidate it starts from.
TEST(EstimatorsRegistrationParts, BoundedNearestIsTheNearestWithinTheBound) {
  RandomStream rng(11);
  const std::vector<Eigen::Vector3f> pts = random_slab(rng, 3000, 10);
  const KdTree tree(pts);
  int within = 0, beyond = 0;
  for (int q = 0; q < 400; ++q) {
    const Eigen::Vector3f query(rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(-3, 3));
    std::uint32_t best = 0;
    float best_d2 = std::numeric_limits<float>::infinity();
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      const float d2 = (pts[i] - query).squaredNorm();
      if (d2 < best_d2) best = i, best_d2 = d2;
    }
    const float bound = 0.25f;
    // No candidate, the true nearest, and a far point (a stale match) as candidates.
    for (std::uint32_t candidate : {std::uint32_t(-1), best, std::uint32_t(q % 3000)}) {
      std::uint32_t idx = candidate;
      float d2 = -1;
      const bool found = tree.nearest_within(query, bound, idx, d2);
      ASSERT_EQ(found, best_d2 <= bound) << "query " << q;
      if (!found) {
        EXPECT_EQ(idx, candidate);  // untouched
        continue;
      }
      EXPECT_FLOAT_EQ(d2, best_d2);
      EXPECT_FLOAT_EQ((pts[idx] - query).squaredNorm(), best_d2);
    }
    (best_d2 <= bound ? within : beyond) += 1;
  }
  EXPECT_GT(within, 40);  // both branches are exercised
  EXPECT_GT(beyond, 40);
  // The bound is inclusive: a point exactly at it is found.
  const KdTree two(std::vector<Eigen::Vector3f>{{0, 0, 0}, {3, 0, 0}});
  std::uint32_t idx = std::uint32_t(-1);
  float d2 = 0;
  EXPECT_TRUE(two.nearest_within(Eigen::Vector3f(1, 0, 0), 1.0f, idx, d2));
  EXPECT_EQ(idx, 0u);
  EXPECT_FALSE(two.nearest_within(Eigen::Vector3f(1.5f, 0, 0), 1.0f, idx, d2));
  const KdTree empty(std::vector<Eigen::Vector3f>{});
  EXPECT_FALSE(empty.nearest_within(Eigen::Vector3f::Zero(), 1.0f, idx, d2));
}

TEST(EstimatorsRegistrationParts, KdTreeSurvivesMove) {
  std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  KdTree a(pts);
  KdTree b(std::move(a));
  std::uint32_t idx = 9;
  float d2 = 0;
  ASSERT_TRUE(b.nearest(Eigen::Vector3f(0.1f, 1.8f, 0), idx, d2));
  EXPECT_EQ(idx, 2u);
}

TEST(EstimatorsRegistrationParts, NormalsAndRegularisedCovariances) {
  RandomStream rng(3);
  // A plane through the origin with normal n, sampled on a 2 x 2 m patch.
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i)
    pts.push_back((rng.uniform(-1, 1) * u + rng.uniform(-1, 1) * v).cast<float>());
  const KdTree tree(pts);
  PointGeometryOptions options;
  options.covariance_scale_m2 = 2.0;
  const std::vector<PointGeometry> g = estimate_geometry(tree, options, 2);
  ASSERT_EQ(g.size(), pts.size());
  for (std::size_t i = 0; i < g.size(); i += 97) {
    EXPECT_NEAR(std::abs(g[i].normal.dot(n)), 1.0, 1e-5);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(g[i].covariance);
    EXPECT_NEAR(eig.eigenvalues()[0], 2.0 * options.covariance_epsilon, 1e-9);
    EXPECT_NEAR(eig.eigenvalues()[1], 2.0, 1e-9);
    EXPECT_NEAR(eig.eigenvalues()[2], 2.0, 1e-9);
    EXPECT_NEAR(std::abs(eig.eigenvectors().col(0).dot(n)), 1.0, 1e-5);
  }
}

TEST(EstimatorsRegistrationParts, KernelWeightsAndLosses) {
  const RobustKernel all[] = {RobustKernel::kNone,         RobustKernel::kHuber,
                              RobustKernel::kCauchy,       RobustKernel::kTukey,
                              RobustKernel::kGemanMcClure, RobustKernel::kWelsch};
  for (RobustKernel k : all) {
    EXPECT_EQ(parse_robust_kernel(robust_kernel_name(k)), k);
    EXPECT_DOUBLE_EQ(robust_weight(k, 0.0, 0.5), 1.0);
    // w = rho'(e) / e: check against a central difference of the loss.
    for (double e : {0.1, 0.3, 0.45, 0.7, 2.0}) {
      const double h = 1e-6;
      const double d = (robust_loss(k, e + h, 0.5) - robust_loss(k, e - h, 0.5)) / (2 * h);
      EXPECT_NEAR(robust_weight(k, e, 0.5), d / e, 1e-6) << robust_kernel_name(k) << " e=" << e;
    }
  }
  EXPECT_DOUBLE_EQ(robust_weight(RobustKernel::kHuber, 2.0, 0.5), 0.25);
  EXPECT_DOUBLE_EQ(robust_weight(RobustKernel::kCauchy, 0.5, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(robust_weight(RobustKernel::kTukey, 0.6, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(robust_weight(RobustKernel::kGemanMcClure, 0.5, 0.5), 0.25);
  EXPECT_DOUBLE_EQ(robust_weight(RobustKernel::kWelsch, 0.5, 0.5), std::exp(-1.0));
  EXPECT_THROW(parse_robust_kernel("l1"), std::invalid_argument);
}

TEST(EstimatorsRegistrationParts, MadScaleAndAnnealing) {
  std::vector<double> e = {0.01, 0.02, 0.03, 5.0, 0.02, 0.01, 9.0};
  EXPECT_DOUBLE_EQ(mad_sigma(e), 1.4826 * 0.02);  // the outliers do not move the median
  std::vector<double> none;
  EXPECT_EQ(mad_sigma(none), 0.0);
  const RobustScaleOptions s;  // 4, 2, 1, 1, ...
  const double kappa = robust_tuning_constant(RobustKernel::kCauchy);
  EXPECT_DOUBLE_EQ(irls_scale(RobustKernel::kCauchy, 0.02, 0, s), kappa * 0.02 * 4.0);
  EXPECT_DOUBLE_EQ(irls_scale(RobustKernel::kCauchy, 0.02, 1, s), kappa * 0.02 * 2.0);
  EXPECT_DOUBLE_EQ(irls_scale(RobustKernel::kCauchy, 0.02, 5, s), kappa * 0.02);
  EXPECT_DOUBLE_EQ(irls_scale(RobustKernel::kCauchy, 0.0, 5, s), kappa * s.min_sigma);
}

}  // namespace
}  // namespace sb::est
