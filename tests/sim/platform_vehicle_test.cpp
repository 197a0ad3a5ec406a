#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sim/platform/vehicle.hpp"

namespace sb::sim {
namespace {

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

std::vector<Eigen::Vector3d> circle_points(int n, double r) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * geom::kPi * i / n - 0.5 * geom::kPi;
    p.emplace_back(r * std::cos(a), r * (std::sin(a) + 1.0), 0.0);  // starts at the origin
  }
  return p;
}

double max_abs_tilt_deg(const Trajectory& t, int axis) {
  double m = 0.0;
  for (const auto& p : t.poses) m = std::max(m, std::abs(geom::euler_rpy(p.linear())[axis]));
  return geom::rad2deg(m);
}

TEST(SimPlatformVehicle, CarFollowsStraightLineOnFlatGround) {
  const WaypointTrajectory route(spec_from({{0, 0, 0}, {40, 0, 0}}, 5.0));
  const VehicleRun run = simulate_car(route, HeightField{}, CarSpec{});
  EXPECT_LT(run.max_cross_track_m, 0.01);
  EXPECT_LT(max_abs_tilt_deg(run.ground_truth, 0), 0.5);  // roll
  EXPECT_LT(max_abs_tilt_deg(run.ground_truth, 1), 1.0);  // pitch under acceleration only
  // Recorded at 100 Hz, and it got to the end (rear axle at 40 m, centre 1.35 m further).
  for (std::size_t i = 1; i < run.ground_truth.size(); ++i) {
    EXPECT_NEAR(run.ground_truth.stamps_s[i] - run.ground_truth.stamps_s[i - 1], 0.01, 1e-9);
  }
  EXPECT_NEAR(run.ground_truth.poses.back().translation().x(), 40.0 + 1.35, 0.5);
  // Its rear-wheel odometry without errors measures the distance within 1%.
  RandomStream rng(1);
  const WheelOdometry odo =
      simulate_wheel_odometry(run.encoders, run.ground_truth.poses.front(), {}, rng);
  const double err = (odo.dead_reckoned.poses.back().translation() -
                      run.ground_truth.at(odo.dead_reckoned.stamps_s.back()).translation())
                         .norm();
  EXPECT_LT(err, 0.4);
}

TEST(SimPlatformVehicle, CarFollowsCircleOnFlatGround) {
  WaypointPathSpec spec = spec_from(circle_points(12, 12.0), 4.0);
  spec.loop = true;
  const WaypointTrajectory route(spec);
  const VehicleRun run = simulate_car(route, HeightField{}, CarSpec{});
  EXPECT_LT(run.rms_cross_track_m, 0.06);
  EXPECT_LT(run.max_cross_track_m, 0.15);
  EXPECT_LT(max_abs_tilt_deg(run.ground_truth, 0), 2.0);
  EXPECT_LT(max_abs_tilt_deg(run.ground_truth, 1), 1.0);
}

TEST(SimPlatformVehicle, CarPitchFollowsSinusoidalGround) {
  const double amplitude = 0.25, wavelength = 16.0;
  HeightField ground;
  ground.x0_m = -10;
  ground.y0_m = -10;
  ground.cell_m = 0.5;
  ground.nx = 141;
  ground.ny = 41;
  for (int iy = 0; iy < ground.ny; ++iy) {
    for (int ix = 0; ix < ground.nx; ++ix) {
      const double x = ground.x0_m + ix * ground.cell_m;
      ground.z_m.push_back(
          static_cast<float>(amplitude * std::sin(2 * geom::kPi * x / wavelength)));
    }
  }
  const WaypointTrajectory route(spec_from({{0, 0, 0}, {45, 0, 0}}, 4.0), &ground);
  const VehicleRun run = simulate_car(route, ground, CarSpec{});
  // Chassis pitch against the ground slope under its centre (nose up = negative pitch).
  std::vector<double> pitch, expected;
  for (std::size_t i = 0; i < run.ground_truth.size(); ++i) {
    const double x = run.ground_truth.poses[i].translation().x();
    if (x < 5.0 || x > 40.0) continue;
    pitch.push_back(geom::euler_rpy(run.ground_truth.poses[i].linear()).y());
    expected.push_back(-std::atan(amplitude * 2 * geom::kPi / wavelength *
                                  std::cos(2 * geom::kPi * x / wavelength)));
  }
  ASSERT_GT(pitch.size(), 300u);
  double sab = 0, saa = 0, sbb = 0, ma = 0, mb = 0;
  for (std::size_t i = 0; i < pitch.size(); ++i) {
    ma += pitch[i] / pitch.size();
    mb += expected[i] / pitch.size();
  }
  for (std::size_t i = 0; i < pitch.size(); ++i) {
    sab += (pitch[i] - ma) * (expected[i] - mb);
    saa += (pitch[i] - ma) * (pitch[i] - ma);
    sbb += (expected[i] - mb) * (expected[i] - mb);
  }
  EXPECT_GT(sab / std::sqrt(saa * sbb), 0.9);
  EXPECT_NEAR(std::sqrt(saa / sbb), 1.0, 0.3);  // amplitude ratio
  EXPECT_LT(run.max_cross_track_m, 0.1);
}

TEST(SimPlatformVehicle, SegwayFollowsPath) {
  const WaypointTrajectory route(spec_from({{0, 0, 0}, {10, 0, 0}, {15, 5, 0}, {15, 15, 0}}, 1.5));
  const VehicleRun run = simulate_segway(route, HeightField{}, SegwaySpec{});
  EXPECT_LT(run.max_cross_track_m, 0.2);
  EXPECT_LT(run.rms_cross_track_m, 0.08);
  EXPECT_LT(max_abs_tilt_deg(run.ground_truth, 0), 1e-3);  // flat: no roll
  EXPECT_GT(max_abs_tilt_deg(run.ground_truth, 1), 1.0);   // leans into acceleration
  EXPECT_LT((run.ground_truth.poses.back().translation() - Eigen::Vector3d(15, 15, 0.24)).norm(),
            0.3);
  // Its wheels without errors reproduce its path.
  RandomStream rng(1);
  const WheelOdometry odo =
      simulate_wheel_odometry(run.encoders, run.ground_truth.poses.front(), {}, rng);
  for (std::size_t i = 0; i < odo.dead_reckoned.size(); i += 10) {
    const Eigen::Vector3d gt = run.ground_truth.at(odo.dead_reckoned.stamps_s[i]).translation();
    EXPECT_LT((odo.dead_reckoned.poses[i].translation() - gt).head<2>().norm(), 0.01);
  }
}

TEST(SimPlatformVehicle, SameInputsGiveSameBytes) {
  const WaypointTrajectory route(spec_from({{0, 0, 0}, {10, 2, 0}, {20, 0, 0}}, 4.0));
  VehicleSimSpec sim;
  sim.tail_s = 0.5;
  const VehicleRun a = simulate_car(route, HeightField{}, CarSpec{}, {}, sim);
  const VehicleRun b = simulate_car(route, HeightField{}, CarSpec{}, {}, sim);
  ASSERT_EQ(a.ground_truth.size(), b.ground_truth.size());
  for (std::size_t i = 0; i < a.ground_truth.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.ground_truth.poses[i].data(), b.ground_truth.poses[i].data(),
                          16 * sizeof(double)),
              0)
        << i;
  }
  EXPECT_EQ(a.encoders.left_rad, b.encoders.left_rad);
}

}  // namespace
}  // namespace sb::sim
