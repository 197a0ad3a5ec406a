// Wheel odometry from wheel rotations: a differential pair of wheels (a Segway's two wheels, a
// car's rear axle) read by encoders, dead-reckoned in the plane with the errors that make wheel
// odometry drift: a wrong wheel radius, a left/right radius imbalance, a wrong track width and
// random slip. For initial guesses of the estimators, not as ground truth.
//
// Each increment (one encoder reading to the next, at the odometry's own rate):
//   d_l = r_l * dphi_l * (1 + n_l),  d_r = r_r * dphi_r * (1 + n_r),  n ~ N(0, slip^2)
//   ds = (d_l + d_r) / 2,  dtheta = (d_r - d_l) / b
// integrated as a circular arc (exact for constant wheel speeds): the chord ds * sinc(dtheta / 2)
// at heading theta + dtheta / 2. The estimate is planar (x, y, yaw); z stays at the start height.
#pragma once

#include <vector>

#include "core/geometry/se3.hpp"
#include "core/random/stream.hpp"
#include "core/types/trajectory.hpp"

namespace sb::sim {

// Encoder angles of a wheel pair over time, as the vehicle simulation (or a trajectory) gives them.
struct WheelEncoderLog {
  std::vector<double> stamps_s;
  std::vector<double> left_rad;   // accumulated rotation of the left wheel, radians (+ = forward)
  std::vector<double> right_rad;  // accumulated rotation of the right wheel
  double wheel_radius_m = 0.3;    // true radius of both wheels
  double track_m = 1.0;           // true distance between the two wheels' contact points
  // Position of the axle midpoint along the body x axis, metres (car: -wheelbase / 2 for the rear
  // axle with the body origin at the chassis centre; 0 when the body origin is on the axle).
  double axle_x_m = 0.0;
};

struct WheelOdometrySpec {
  double rate_hz = 50.0;  // output rate, Hz (default 50); encoders are interpolated to it
  // Fractional error of the believed wheel radius, both wheels, percent (1 = reads 1% long).
  double radius_error_pct = 0.0;
  // Right minus left radius error, percent: a heading drift while driving straight.
  double radius_imbalance_pct = 0.0;
  // Fractional error of the believed track width, percent (turns read short when positive).
  double track_error_pct = 0.0;
  // Standard deviation of the relative slip of each wheel on each increment, percent.
  double slip_noise_pct = 0.0;
};

struct WheelOdometry {
  // Dead-reckoned body poses at the odometry rate, starting at the given start pose (in yaw and
  // position; roll and pitch are not observed and stay zero).
  Trajectory dead_reckoned;
  // increments[i]: measured body motion from pose i to pose i + 1, in body frame i.
  std::vector<geom::Pose> increments;
};

// Dead reckoning of `log` from `start_pose` (the true body pose at log.stamps_s.front()).
// Throws std::invalid_argument on a log with fewer than 2 readings or non-increasing stamps.
WheelOdometry simulate_wheel_odometry(const WheelEncoderLog& log, const geom::Pose& start_pose,
                                      const WheelOdometrySpec& spec, RandomStream& rng);

// The encoder angles that a wheel pair on the body's y axis (axle at the body origin) would read
// while the body follows `trajectory` in the plane (no slip): the inverse of the dead reckoning.
WheelEncoderLog encoders_from_trajectory(const Trajectory& trajectory, double wheel_radius_m,
                                         double track_m);

}  // namespace sb::sim
