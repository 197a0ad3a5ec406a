#include "sim/platform/odometry_sensor.hpp"

#include <gtest/gtest.h>

#include "core/geometry/se3.hpp"

namespace sb::sim {
namespace {

Trajectory straight_line(std::size_t n, double step_m) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    geom::Pose p = geom::Pose::Identity();
    p.translation() = Eigen::Vector3d(step_m * static_cast<double>(i), 0, 0);
    t.push_back(0.1 * static_cast<double>(i), p);
  }
  return t;
}

TEST(SimOdometry, ExactWithoutErrors) {
  RandomStream rng(1);
  const auto inc = simulate_odometry(straight_line(5, 2.0), OdometryDriftSpec{}, rng);
  ASSERT_EQ(inc.size(), 4u);
  for (const auto& d : inc) {
    EXPECT_LT((d.translation() - Eigen::Vector3d(2, 0, 0)).norm(), 1e-15);
    EXPECT_LT(geom::rotation_angle(d.linear()), 1e-15);
  }
}

TEST(SimOdometry, DriftTermsScaleWithDistance) {
  OdometryDriftSpec spec;
  spec.scale_error = 0.02;
  spec.vertical_drift_m_per_m = 0.01;
  spec.yaw_drift_deg_per_m = 0.5;
  RandomStream rng(1);
  const auto inc = simulate_odometry(straight_line(3, 2.0), spec, rng);
  // 2 m steps: 2.04 m forward, 2 cm up, 1 degree of yaw.
  EXPECT_NEAR(inc[0].translation().x(), 2.04, 1e-12);
  EXPECT_NEAR(inc[0].translation().z(), 0.02, 1e-12);
  EXPECT_NEAR(geom::rad2deg(geom::euler_rpy(inc[0].linear()).z()), 1.0, 1e-12);
}

TEST(SimOdometry, NoiseIsSeededAndReproducible) {
  OdometryDriftSpec spec;
  spec.noise_translation_m = 0.1;
  spec.noise_rotation_deg = 1.0;
  RandomStream a(5), b(5), c(6);
  const auto ia = simulate_odometry(straight_line(50, 1.0), spec, a);
  const auto ib = simulate_odometry(straight_line(50, 1.0), spec, b);
  const auto ic = simulate_odometry(straight_line(50, 1.0), spec, c);
  double spread = 0;
  for (std::size_t i = 0; i < ia.size(); ++i) {
    EXPECT_EQ(ia[i].matrix(), ib[i].matrix());
    spread += (ia[i].translation() - ic[i].translation()).norm();
  }
  EXPECT_GT(spread, 1.0);
}

}  // namespace
}  // namespace sb::sim
