#include "estimators/common/dead_reckoning.hpp"

#include <gtest/gtest.h>

namespace sb::est {
namespace {

geom::Pose pose(double yaw_deg, double x, double y) {
  geom::Pose p = geom::Pose::Identity();
  p.linear() = geom::from_euler_rpy(0, 0, geom::deg2rad(yaw_deg));
  p.translation() = Eigen::Vector3d(x, y, 0);
  return p;
}

TEST(EstimatorsDeadReckoning, IntegratingIncrementsRebuildsTheTrajectory) {
  Trajectory t;
  t.push_back(0.0, pose(0, 0, 0));
  t.push_back(0.1, pose(30, 1, 0.5));
  t.push_back(0.2, pose(75, 1.5, 2));
  t.push_back(0.3, pose(-10, 4, 3));
  const Trajectory back = integrate(t.poses.front(), increments_of(t), t.stamps_s);
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_LT((back.poses[i].matrix() - t.poses[i].matrix()).norm(), 1e-12);
  }
  EXPECT_THROW(integrate(t.poses.front(), increments_of(t), {0.0}), std::invalid_argument);
}

TEST(EstimatorsDeadReckoning, ConstantVelocityScalesWithTime) {
  // A quarter-turn arc in 0.1 s predicts a half-turn arc in 0.2 s: exp(2 log T) = T * T.
  const geom::Pose inc = pose(90, 1, 1);
  const geom::Pose guess = constant_velocity_guess(inc, 0.1, 0.2);
  EXPECT_LT((guess.matrix() - (inc * inc).matrix()).norm(), 1e-12);
  EXPECT_LT((constant_velocity_guess(inc, 0.1, 0.1).matrix() - inc.matrix()).norm(), 1e-12);
}

}  // namespace
}  // namespace sb::est
