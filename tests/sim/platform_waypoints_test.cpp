#include <gtest/gtest.h>

#include <cmath>

#include "sim/platform/waypoints.hpp"

namespace sb::sim {
namespace {

std::vector<Eigen::Vector3d> circle_points(int n, double r) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * geom::kPi * i / n;
    p.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
  }
  return p;
}

WaypointPathSpec spec_from(const std::vector<Eigen::Vector3d>& points, double speed_mps) {
  WaypointPathSpec spec;
  for (const auto& p : points) {
    Waypoint w;
    w.position_m = p;
    w.speed_mps = speed_mps;
    spec.waypoints.push_back(w);
  }
  return spec;
}

double yaw_of(const geom::Pose& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); }

TEST(SimPlatformWaypoints, SplinePassesThroughItsWaypoints) {
  const std::vector<Eigen::Vector3d> pts = {
      {0, 0, 0}, {5, 1, 0.5}, {9, -3, 1}, {14, 2, 0}, {20, 0, -1}};
  for (bool closed : {false, true}) {
    const WaypointSpline s(pts, closed);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_LT((s.position(s.waypoint_s(i)) - pts[i]).norm(), 1e-9) << i << " closed " << closed;
    }
  }
}

TEST(SimPlatformWaypoints, ArcLengthOfCircleAndLine) {
  const double r = 10.0;
  for (int n : {8, 12}) {
    const WaypointSpline circle(circle_points(n, r), true);
    EXPECT_NEAR(circle.length_m() / (2 * geom::kPi * r), 1.0, 0.01) << n << " waypoints";
    // Every point of the path stays near the circle.
    for (double s = 0; s < circle.length_m(); s += 0.5) {
      EXPECT_NEAR(circle.position(s).norm(), r, 0.02 * r);
    }
  }
  const WaypointSpline line({{0, 0, 0}, {4, 0, 0}, {10, 0, 0}, {11, 0, 0}}, false);
  EXPECT_NEAR(line.length_m(), 11.0, 1e-9);
  EXPECT_NEAR(line.position(7.25).x(), 7.25, 1e-6);
  EXPECT_NEAR(line.position(7.25).y(), 0.0, 1e-12);
}

TEST(SimPlatformWaypoints, SpeedProfileRespectsItsLimits) {
  // A long straight then a tight curve: the profile must brake for the curve.
  WaypointPathSpec spec =
      spec_from({{0, 0, 0}, {60, 0, 0}, {70, 10, 0}, {60, 20, 0}, {0, 20, 0}}, 8.0);
  spec.max_accel_mps2 = 1.0;
  spec.max_decel_mps2 = 2.0;
  spec.max_lateral_accel_mps2 = 1.5;
  const WaypointTrajectory traj(spec);
  const double dt = 0.01;
  double v_top = 0.0, lat_max = 0.0;
  for (double t = 0; t + dt <= traj.duration_s(); t += dt) {
    const double v0 = traj.speed_at(t), v1 = traj.speed_at(t + dt);
    v_top = std::max(v_top, v0);
    EXPECT_LE(v0, 8.0 + 1e-9);
    EXPECT_LE((v1 - v0) / dt, 1.0 + 1e-6) << t;
    EXPECT_GE((v1 - v0) / dt, -2.0 - 1e-6) << t;
    // Lateral acceleration from the samples: speed times heading rate.
    const double dyaw =
        std::remainder(yaw_of(traj.pose_at(t + dt)) - yaw_of(traj.pose_at(t)), 2 * geom::kPi);
    lat_max = std::max(lat_max, std::abs(dyaw / dt) * 0.5 * (v0 + v1));
  }
  EXPECT_GT(v_top, 7.99);
  EXPECT_LT(lat_max, 1.5 * 1.05);
  EXPECT_GT(lat_max, 1.0);  // the curve is driven at the limit, not crawled
  // Travelled distance equals the path length.
  EXPECT_NEAR(traj.arc_length_at(traj.duration_s()), traj.spline().length_m(), 1e-9);
}

TEST(SimPlatformWaypoints, StopsDwellForTheirTime) {
  WaypointPathSpec spec = spec_from({{0, 0, 0}, {10, 0, 0}, {20, 0, 0}}, 3.0);
  spec.waypoints[1].stop_s = 3.0;
  const WaypointTrajectory traj(spec);
  const double s_stop = traj.spline().waypoint_s(1);
  const double dt = 1e-3;
  double dwell = 0.0;
  for (double t = 0; t < traj.duration_s(); t += dt) {
    if (std::abs(traj.arc_length_at(t) - s_stop) < 1e-12) dwell += dt;
  }
  EXPECT_NEAR(dwell, 3.0, 2e-3);
  // Without the stop it is faster by the dwell plus the braking and starting.
  spec.waypoints[1].stop_s = 0.0;
  const WaypointTrajectory no_stop(spec);
  EXPECT_GT(traj.duration_s() - no_stop.duration_s(), 3.0);
}

TEST(SimPlatformWaypoints, LoopsCloseAndCountLaps) {
  WaypointPathSpec spec = spec_from(circle_points(8, 12.0), 4.0);
  spec.loop = true;
  spec.laps = 2;
  spec.max_lateral_accel_mps2 = 4.0;
  const WaypointTrajectory traj(spec);
  EXPECT_NEAR(traj.route_length_m(), 2 * traj.spline().length_m(), 1e-9);
  const geom::Pose a = traj.pose_at(0.0), b = traj.pose_at(traj.duration_s());
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9);
  EXPECT_LT(geom::rotation_angle(a.linear().transpose() * b.linear()), 1e-4);
  // The route passes waypoint 0 at full speed between the laps.
  EXPECT_NEAR(traj.speed_at_arc(traj.spline().length_m()), 4.0, 1e-9);
}

TEST(SimPlatformWaypoints, SampledAtItsRateAndContinuous) {
  WaypointPathSpec spec = spec_from({{0, 0, 0}, {20, 5, 0}, {30, 20, 0}}, 5.0);
  const WaypointTrajectory traj(spec);
  const Trajectory gt = traj.sample(200.0);
  ASSERT_GT(gt.size(), 100u);
  for (std::size_t i = 1; i < gt.size(); ++i) {
    EXPECT_NEAR(gt.stamps_s[i] - gt.stamps_s[i - 1], 1.0 / 200.0, 1e-12);
  }
  EXPECT_GE(gt.stamps_s.back(), traj.duration_s() - 1.0 / 200.0);
  // Interpolation between samples is continuous and close to the exact pose.
  const double h = 1e-4;
  geom::Pose prev = gt.at(0.0);
  for (double t = h; t < gt.stamps_s.back(); t += h) {
    const geom::Pose p = gt.at(t);
    EXPECT_LT((p.translation() - prev.translation()).norm(), 5.0 * h * 1.01 + 1e-12);
    EXPECT_LT((p.translation() - traj.pose_at(t).translation()).norm(), 1e-3);
    prev = p;
  }
}

TEST(SimPlatformWaypoints, FollowsGroundHeightAndSlope) {
  HeightField ground;
  ground.x0_m = -10;
  ground.y0_m = -10;
  ground.cell_m = 0.25;
  ground.nx = 241;
  ground.ny = 81;
  for (int iy = 0; iy < ground.ny; ++iy)
    for (int ix = 0; ix < ground.nx; ++ix)
      ground.z_m.push_back(static_cast<float>(0.1 * (ground.x0_m + ix * ground.cell_m)));
  WaypointPathSpec spec = spec_from({{0, 0, 0.5}, {40, 0, 0.5}}, 4.0);
  const WaypointTrajectory traj(spec, &ground);
  const geom::Pose p = traj.pose_at(0.5 * traj.duration_s());
  EXPECT_NEAR(p.translation().z(), 0.1 * p.translation().x() + 0.5, 1e-4);
  const Eigen::Vector3d rpy = geom::euler_rpy(p.linear());
  EXPECT_NEAR(rpy.y(), -std::atan(0.1), 1e-4);  // nose up on the climb
  EXPECT_NEAR(rpy.x(), 0.0, 1e-6);
  spec.attitude = Attitude::Level;
  const WaypointTrajectory level(spec, &ground);
  EXPECT_NEAR(geom::euler_rpy(level.pose_at(1.0).linear()).y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace sb::sim
