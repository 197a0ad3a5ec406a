#include <gtest/gtest.h>

#include <stdexcept>

#include "core/metrics/umeyama.hpp"

namespace sb::metrics {
namespace {

// Eight points, not coplanar, spread over a few metres.
Eigen::Matrix3Xd sample_points() {
  Eigen::Matrix3Xd p(3, 8);
  p << 0.0, 1.0, 0.0, 0.0, 2.0, -1.5, 3.0, 0.7,  //
      0.0, 0.0, 1.0, 0.0, 1.0, 2.5, -2.0, 0.3,   //
      0.0, 0.0, 0.0, 1.0, -0.5, 1.0, 4.0, -3.1;
  return p;
}

geom::Pose known_transform() {
  geom::Pose T = geom::Pose::Identity();
  T.linear() = geom::from_euler_rpy(0.3, -0.2, 1.1);
  T.translation() = Eigen::Vector3d(1.0, -2.0, 3.0);
  return T;
}

TEST(MetricsUmeyama, RecoversRigidTransformExactly) {
  const Eigen::Matrix3Xd x = sample_points();
  const geom::Pose T = known_transform();
  const Eigen::Matrix3Xd y = T * x;
  const Alignment a = umeyama_alignment(x, y, /*with_scale=*/false);
  EXPECT_TRUE(a.transform.linear().isApprox(T.linear(), 1e-12));
  EXPECT_LT((a.transform.translation() - T.translation()).norm(), 1e-9);
  EXPECT_EQ(a.scale, 1.0);
  for (int i = 0; i < x.cols(); ++i) EXPECT_LT((a.apply(x.col(i)) - y.col(i)).norm(), 1e-9);
}

TEST(MetricsUmeyama, RecoversSimilarityExactly) {
  // y = 2.5 R x + t: Umeyama with scale returns c = 2.5 and the same R and t.
  const Eigen::Matrix3Xd x = sample_points();
  const geom::Pose T = known_transform();
  const Eigen::Matrix3Xd y = (2.5 * (T.linear() * x)).colwise() + T.translation();
  const Alignment a = umeyama_alignment(x, y, /*with_scale=*/true);
  EXPECT_NEAR(a.scale, 2.5, 1e-12);
  EXPECT_TRUE(a.transform.linear().isApprox(T.linear(), 1e-12));
  EXPECT_LT((a.transform.translation() - T.translation()).norm(), 1e-9);
  for (int i = 0; i < x.cols(); ++i) EXPECT_LT((a.apply(x.col(i)) - y.col(i)).norm(), 1e-9);
}

TEST(MetricsUmeyama, SignFixTurnsReflectionIntoRotation) {
  // Four points in the plane z = 0, mirrored y -> -y. Sigma_xy = 1/4 sum y_i x_i^T =
  // diag(1/2, -1/2, 0) (rank 2), for which U V^T can be the reflection diag(1, -1, 1). Eq. (43)
  // sets S = diag(1, 1, -1) when det(U) det(V) = -1, giving R = diag(1, -1, -1) (180 deg about
  // x), a rotation that maps the plane points exactly onto their mirror images.
  Eigen::Matrix3Xd x(3, 4), y(3, 4);
  x << 1, 0, -1, 0,  //
      0, 1, 0, -1,   //
      0, 0, 0, 0;
  y << 1, 0, -1, 0,  //
      0, -1, 0, 1,   //
      0, 0, 0, 0;
  const Alignment a = umeyama_alignment(x, y, false);
  EXPECT_NEAR(a.transform.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(a.transform.linear().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(),
                                            1e-12));
  for (int i = 0; i < x.cols(); ++i) EXPECT_LT((a.apply(x.col(i)) - y.col(i)).norm(), 1e-12);
}

TEST(MetricsUmeyama, FullRankMirrorStillGivesRotation) {
  // A mirrored non-planar set has det(Sigma_xy) < 0 (eq. 39): the result must stay a rotation.
  const Eigen::Matrix3Xd x = sample_points();
  const Eigen::Matrix3Xd y = Eigen::Vector3d(1, 1, -1).asDiagonal() * x;
  const Alignment a = umeyama_alignment(x, y, true);
  EXPECT_NEAR(a.transform.linear().determinant(), 1.0, 1e-12);
  EXPECT_GT(a.scale, 0.0);
}

TEST(MetricsUmeyama, SinglePointIsTranslation) {
  Eigen::Matrix3Xd x(3, 1), y(3, 1);
  x << 1, 2, 3;
  y << 4, 4, 4;
  const Alignment a = umeyama_alignment(x, y, false);
  EXPECT_TRUE(a.transform.linear().isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_LT((a.apply(x.col(0)) - y.col(0)).norm(), 1e-12);
}

TEST(MetricsUmeyama, RejectsBadInput) {
  EXPECT_THROW(umeyama_alignment(Eigen::Matrix3Xd(3, 2), Eigen::Matrix3Xd(3, 3), false),
               std::invalid_argument);
  EXPECT_THROW(umeyama_alignment(Eigen::Matrix3Xd(3, 0), Eigen::Matrix3Xd(3, 0), false),
               std::invalid_argument);
  // Coincident source points: no scale can be estimated.
  const Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 4);
  EXPECT_THROW(umeyama_alignment(same, sample_points().leftCols(4), true), std::invalid_argument);
}

}  // namespace
}  // namespace sb::metrics
