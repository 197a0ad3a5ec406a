#include <gtest/gtest.h>

#include "core/geometry/se3.hpp"
#include "core/random/stream.hpp"
#include "core/types/trajectory.hpp"

namespace sb::geom {
namespace {

Pose make(double roll_deg, double pitch_deg, double yaw_deg, double x, double y, double z) {
  Pose T = Pose::Identity();
  T.linear() = from_euler_rpy(deg2rad(roll_deg), deg2rad(pitch_deg), deg2rad(yaw_deg));
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(GeometrySe3, ComposeAndInverse) {
  const Pose a = make(10, -20, 30, 1, 2, 3);
  const Pose b = make(-5, 15, 100, -4, 0.5, 2);
  const Eigen::Vector3d p(0.3, -0.7, 2.0);
  EXPECT_TRUE(compose(a, b) * p == compose(a, b) * p);
  EXPECT_LT(((compose(a, b) * p) - (a * (b * p))).norm(), 1e-12);
  EXPECT_LT((compose(inverse(a), a).matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  EXPECT_LT((between(a, b).matrix() - (a.inverse() * b).matrix()).norm(), 1e-12);
}

TEST(GeometrySe3, ExpLogRoundTrip) {
  RandomStream rng(42);
  for (int i = 0; i < 200; ++i) {
    Vector6d xi;
    for (int k = 0; k < 6; ++k) xi(k) = rng.uniform(-2.0, 2.0);
    if (xi.tail<3>().norm() >= kPi) xi.tail<3>() *= 3.0 / xi.tail<3>().norm();
    const Pose T = exp_se3(xi);
    EXPECT_LT((log_se3(T) - xi).norm(), 1e-9) << "sample " << i;
  }
  // Small angles and the identity.
  Vector6d tiny;
  tiny << 1e-3, 0, 0, 1e-10, 0, 0;
  EXPECT_LT((log_se3(exp_se3(tiny)) - tiny).norm(), 1e-15);
  EXPECT_LT(log_se3(Pose::Identity()).norm(), 1e-15);
}

TEST(GeometrySe3, ExpOfPureTranslationAndKnownRotation) {
  Vector6d xi;
  xi << 1, 2, 3, 0, 0, 0;
  EXPECT_LT((exp_se3(xi).translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
  // A quarter turn about z moving along a quarter circle: rho = (pi/2, 0, 0) ends at (1, 1, 0).
  xi << kPi / 2, 0, 0, 0, 0, kPi / 2;
  const Pose T = exp_se3(xi);
  EXPECT_LT((T.translation() - Eigen::Vector3d(1, 1, 0)).norm(), 1e-12);
  EXPECT_NEAR(rad2deg(rotation_angle(T.linear())), 90.0, 1e-12);
}

TEST(GeometrySe3, RotationAngleNearPi) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(kPi - 1e-9, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(rotation_angle(R), kPi - 1e-9, 1e-7);
  EXPECT_NEAR(log_so3(Eigen::Matrix3d(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))).norm(),
              kPi, 1e-12);
}

TEST(GeometrySe3, EulerDecomposition) {
  const Eigen::Vector3d rpy = euler_rpy(from_euler_rpy(deg2rad(10), deg2rad(-20), deg2rad(30)));
  EXPECT_NEAR(rad2deg(rpy.x()), 10.0, 1e-12);
  EXPECT_NEAR(rad2deg(rpy.y()), -20.0, 1e-12);
  EXPECT_NEAR(rad2deg(rpy.z()), 30.0, 1e-12);
  // Gimbal lock keeps the rotation: recomposing gives the same matrix.
  const Eigen::Matrix3d locked = from_euler_rpy(0.3, kPi / 2, -0.2);
  const Eigen::Vector3d e = euler_rpy(locked);
  EXPECT_LT((from_euler_rpy(e.x(), e.y(), e.z()) - locked).norm(), 1e-9);
}

TEST(GeometrySe3, InterpolationIsSlerpPlusLinear) {
  const Pose a = make(0, 0, 0, 0, 0, 0);
  const Pose b = make(0, 0, 90, 2, 4, 0);
  const Pose m = interpolate(a, b, 0.5);
  EXPECT_NEAR(rad2deg(euler_rpy(m.linear()).z()), 45.0, 1e-12);
  EXPECT_LT((m.translation() - Eigen::Vector3d(1, 2, 0)).norm(), 1e-15);
  EXPECT_LT((interpolate(a, b, 1.0).matrix() - b.matrix()).norm(), 1e-12);
}

TEST(GeometrySe3, ThreeByFourRoundTrip) {
  const Pose T = make(1, 2, 3, 4, 5, 6);
  double m[12];
  to_3x4(T, m);
  EXPECT_DOUBLE_EQ(m[3], 4.0);
  EXPECT_DOUBLE_EQ(m[11], 6.0);
  EXPECT_LT((from_3x4(m).matrix() - T.matrix()).norm(), 1e-15);
}

TEST(TypesTrajectory, InterpolatesAndMeasuresPathLength) {
  Trajectory t;
  t.push_back(0.0, make(0, 0, 0, 0, 0, 0));
  t.push_back(1.0, make(0, 0, 90, 3, 4, 0));
  t.push_back(2.0, make(0, 0, 90, 3, 4, 12));
  EXPECT_LT((t.at(0.5).translation() - Eigen::Vector3d(1.5, 2, 0)).norm(), 1e-12);
  EXPECT_THROW(t.at(2.5), std::out_of_range);
  const auto d = t.path_lengths_m();
  EXPECT_DOUBLE_EQ(d[1], 5.0);
  EXPECT_DOUBLE_EQ(d[2], 17.0);
}

TEST(TypesTrajectory, ConjugationChangesBodyFrame) {
  // A body moving 1 m along its own x, seen from a sensor mounted with yaw 90: moves along -y.
  Trajectory t;
  t.push_back(0.0, Pose::Identity());
  t.push_back(1.0, make(0, 0, 0, 1, 0, 0));
  const Trajectory s = t.conjugated(make(0, 0, 90, 0, 0, 0));
  EXPECT_LT((s.poses[1].translation() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
}

}  // namespace
}  // namespace sb::geom
