#include <gtest/gtest.h>

#include "core/metrics/pose_error.hpp"

namespace sb::metrics {
namespace {

using geom::deg2rad;
using geom::Pose;

Pose make_pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Eigen::Matrix3d rz(double deg) {
  return Eigen::AngleAxisd(deg2rad(deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

TEST(MetricsPoseError, KnownYawAndOffset) {
  // est = (Rz(10 deg), (1, 0, 0)), gt = I: E = gt^-1 est = est, so |t| = 1 m, angle 10 deg and
  // (roll, pitch, yaw) = (0, 0, 10) deg.
  const PoseError e = pose_error(make_pose(rz(10), {1, 0, 0}), Pose::Identity());
  EXPECT_NEAR(e.translation_m, 1.0, 1e-12);
  EXPECT_NEAR(e.rotation_deg, 10.0, 1e-9);
  EXPECT_NEAR(e.euler_deg.x(), 0.0, 1e-9);
  EXPECT_NEAR(e.euler_deg.y(), 0.0, 1e-9);
  EXPECT_NEAR(e.euler_deg.z(), 10.0, 1e-9);
}

TEST(MetricsPoseError, ConventionIsGroundTruthInverseTimesEstimate) {
  // gt = Rz(10 deg), est = I: E = Rz(-10 deg). The angle is 10 deg either way; the yaw of E is -10.
  const PoseError e = pose_error(Pose::Identity(), make_pose(rz(10), {0, 0, 0}));
  EXPECT_NEAR(e.rotation_deg, 10.0, 1e-9);
  EXPECT_NEAR(e.euler_deg.z(), -10.0, 1e-9);
  // gt = (Rz(90 deg), 0), est = (Rz(90 deg), (1, 0, 0)): E = (I, Rz(-90) (1, 0, 0)), |t| = 1.
  const PoseError f = pose_error(make_pose(rz(90), {1, 0, 0}), make_pose(rz(90), {0, 0, 0}));
  EXPECT_NEAR(f.translation_m, 1.0, 1e-12);
  EXPECT_NEAR(f.rotation_deg, 0.0, 1e-9);
}

TEST(MetricsPoseError, EulerOfCombinedRotation) {
  // E = Rz(20) Ry(-3) Rx(5) (degrees) decomposes back into roll 5, pitch -3, yaw 20.
  const Eigen::Matrix3d R = geom::from_euler_rpy(deg2rad(5), deg2rad(-3), deg2rad(20));
  const PoseError e = pose_error(make_pose(R, {0, 0, 0}), Pose::Identity());
  EXPECT_NEAR(e.euler_deg.x(), 5.0, 1e-9);
  EXPECT_NEAR(e.euler_deg.y(), -3.0, 1e-9);
  EXPECT_NEAR(e.euler_deg.z(), 20.0, 1e-9);
  // Its angle is that of the axis-angle form.
  EXPECT_NEAR(e.rotation_deg, geom::rad2deg(Eigen::AngleAxisd(R).angle()), 1e-9);
}

TEST(MetricsPoseError, FourPoseFormUsesRelativeMotions) {
  // The estimate moves by D = (Rz(10), (1, 0, 0)) from an arbitrary start P; the ground truth
  // stays at Q. The relative motions are D and I, so the error is that of the first test,
  // whatever P and Q are.
  const Pose P = make_pose(geom::from_euler_rpy(0.3, -0.4, 2.0), {5, -7, 2});
  const Pose Q = make_pose(rz(-30), {100, 0, 1});
  const Pose D = make_pose(rz(10), {1, 0, 0});
  const PoseError e = pose_error(P, P * D, Q, Q);
  EXPECT_NEAR(e.translation_m, 1.0, 1e-9);
  EXPECT_NEAR(e.rotation_deg, 10.0, 1e-7);
  EXPECT_NEAR(e.euler_deg.z(), 10.0, 1e-7);
}

TEST(MetricsPoseError, IdenticalMotionsGiveZero) {
  const Pose D = make_pose(geom::from_euler_rpy(0.1, 0.2, 0.3), {3, 4, 5});
  const PoseError e = pose_error(D, D);
  EXPECT_NEAR(e.translation_m, 0.0, 1e-12);
  EXPECT_NEAR(e.rotation_deg, 0.0, 1e-9);
}

}  // namespace
}  // namespace sb::metrics
