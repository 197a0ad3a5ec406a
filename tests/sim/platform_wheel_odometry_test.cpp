#include <gtest/gtest.h>

#include <cstring>

#include "sim/platform/waypoints.hpp"
#include "sim/platform/wheel_odometry.hpp"

namespace sb::sim {
namespace {

Trajectory route(const std::vector<Eigen::Vector3d>& points, double speed_mps) {
  WaypointPathSpec spec;
  for (const auto& p : points) {
    Waypoint w;
    w.position_m = p;
    w.speed_mps = speed_mps;
    spec.waypoints.push_back(w);
  }
  return WaypointTrajectory(spec).sample(100.0);
}

double final_error_m(const WheelOdometry& odo, const Trajectory& gt) {
  return (odo.dead_reckoned.poses.back().translation() -
          gt.at(odo.dead_reckoned.stamps_s.back()).translation())
      .norm();
}

TEST(SimPlatformWheelOdometry, ZeroErrorReproducesPathOver100m) {
  // An S-curve of about 100 m.
  const Trajectory gt = route({{0, 0, 0}, {25, 8, 0}, {50, -8, 0}, {75, 8, 0}, {95, 0, 0}}, 6.0);
  ASSERT_GT(gt.path_lengths_m().back(), 100.0);
  const WheelEncoderLog log = encoders_from_trajectory(gt, 0.3, 1.0);
  RandomStream rng(3);
  const WheelOdometry odo = simulate_wheel_odometry(log, gt.poses.front(), {}, rng);
  ASSERT_EQ(odo.increments.size() + 1, odo.dead_reckoned.size());
  for (std::size_t i = 1; i < odo.dead_reckoned.size(); ++i) {
    EXPECT_NEAR(odo.dead_reckoned.stamps_s[i] - odo.dead_reckoned.stamps_s[i - 1], 0.02, 1e-9);
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < odo.dead_reckoned.size(); ++i) {
    const Eigen::Vector3d p = gt.at(odo.dead_reckoned.stamps_s[i]).translation();
    worst = std::max(worst, (odo.dead_reckoned.poses[i].translation() - p).norm());
  }
  EXPECT_LT(worst, 0.01);
}

TEST(SimPlatformWheelOdometry, OnePercentRadiusErrorDriftsOnePercent) {
  const Trajectory gt = route({{0, 0, 0}, {100, 0, 0}}, 8.0);
  const WheelEncoderLog log = encoders_from_trajectory(gt, 0.3, 1.0);
  WheelOdometrySpec spec;
  spec.radius_error_pct = 1.0;
  RandomStream rng(3);
  const WheelOdometry odo = simulate_wheel_odometry(log, gt.poses.front(), spec, rng);
  EXPECT_NEAR(final_error_m(odo, gt) / 100.0, 0.01, 1e-4);
  // An imbalance turns a straight drive into an arc: heading drift.
  spec.radius_error_pct = 0.0;
  spec.radius_imbalance_pct = 1.0;
  const WheelOdometry bent = simulate_wheel_odometry(log, gt.poses.front(), spec, rng);
  EXPECT_GT(bent.dead_reckoned.poses.back().translation().y(), 10.0);
}

TEST(SimPlatformWheelOdometry, SlipNoiseIsSeeded) {
  const Trajectory gt = route({{0, 0, 0}, {20, 5, 0}, {40, 0, 0}}, 5.0);
  const WheelEncoderLog log = encoders_from_trajectory(gt, 0.3, 1.0);
  WheelOdometrySpec spec;
  spec.slip_noise_pct = 2.0;
  RandomStream a(9), b(9), c(10);
  const WheelOdometry oa = simulate_wheel_odometry(log, gt.poses.front(), spec, a);
  const WheelOdometry ob = simulate_wheel_odometry(log, gt.poses.front(), spec, b);
  const WheelOdometry oc = simulate_wheel_odometry(log, gt.poses.front(), spec, c);
  for (std::size_t i = 0; i < oa.dead_reckoned.size(); ++i) {
    ASSERT_EQ(std::memcmp(oa.dead_reckoned.poses[i].data(), ob.dead_reckoned.poses[i].data(),
                          16 * sizeof(double)),
              0);
  }
  EXPECT_GT(
      (oa.dead_reckoned.poses.back().translation() - oc.dead_reckoned.poses.back().translation())
          .norm(),
      1e-3);
  EXPECT_GT(final_error_m(oa, gt), 1e-3);
}

}  // namespace
}  // namespace sb::sim
