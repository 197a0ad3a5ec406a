// Vehicle dynamics for the platforms that carry sensors, driven along a waypoint route.
//
// Car: a Bullet btRaycastVehicle (chassis box, four ray-cast wheels with spring-damper
// suspension, rear-wheel drive, front steering) on a btHeightfieldTerrainShape built from the
// HeightField (a static plane at z = 0 when it is empty), so that uneven ground gives real pitch
// and roll. Body frame: origin at the chassis box centre, x forward, y left, z up.
//
// Segway (the NCLT platform): a kinematic differential-drive model, not a balancing multibody.
// The two wheels touch the Bullet terrain (a ray cast under each wheel gives the axle height and
// the roll), the wheel speeds follow the commands through an acceleration limit, and the body
// pitch is the lean of a balanced inverted pendulum, atan(a / g) (forward lean when speeding up).
// Body frame: origin at the axle midpoint, x forward, y left, z up.
//
// Both follow the route with pure pursuit (steering towards the path point one look-ahead
// distance ahead of the rear axle / the axle) and a speed PID on the route's speed profile plus a
// progress term (the route's arc length at time t minus the vehicle's), so that stops are kept.
// Fixed physics step, single-threaded Bullet world: the same inputs give the same bytes.
#pragma once

#include "core/types/trajectory.hpp"
#include "sim/platform/waypoints.hpp"
#include "sim/platform/wheel_odometry.hpp"
#include "sim/world/height_field.hpp"

namespace sb::sim {

struct CarSpec {
  double mass_kg = 1500.0;        // chassis mass (default 1500 kg)
  double wheelbase_m = 2.7;       // front to rear axle (default 2.7 m)
  double track_m = 1.6;           // left to right wheel contact (default 1.6 m)
  double wheel_radius_m = 0.35;   // default 0.35 m
  double chassis_length_m = 4.2;  // collision box, default 4.2 x 1.8 x 0.6 m
  double chassis_width_m = 1.8;
  double chassis_height_m = 0.6;
  double suspension_rest_m = 0.3;         // spring rest length below the chassis (default 0.3 m)
  double suspension_travel_m = 0.2;       // maximum travel either way (default 0.2 m)
  double suspension_frequency_hz = 1.5;   // heave natural frequency (default 1.5 Hz)
  double suspension_damping_ratio = 0.4;  // heave damping ratio (default 0.4)
  double tyre_friction = 1.0;             // tyre-road friction coefficient mu (default 1.0)
  // Bullet's roll influence: scales the height at which side forces act, 0..1 (default 0.1;
  // 1 = physical, rolls more).
  double roll_influence = 0.1;
  double max_steer_deg = 35.0;  // steering angle limit (default 35 deg)
};

struct SegwaySpec {
  double track_m = 0.56;              // wheel to wheel (default 0.56 m, Segway RMP)
  double wheel_radius_m = 0.24;       // default 0.24 m
  double max_accel_mps2 = 2.0;        // wheel acceleration limit (default 2 m/s^2)
  double max_yaw_rate_deg_s = 90.0;   // turning rate limit (default 90 deg/s)
  double lean_time_constant_s = 0.3;  // low-pass of the lean into acceleration (default 0.3 s)
};

struct PathFollowerSpec {
  double lookahead_min_m = 2.0;      // pure-pursuit look-ahead at standstill (default 2 m)
  double lookahead_time_s = 0.6;     // look-ahead grows by speed x this (default 0.6 s)
  double speed_kp_per_s = 2.0;       // speed PID: acceleration per m/s of error (default 2 /s)
  double speed_ki_per_s2 = 0.5;      // integral gain (default 0.5 /s^2)
  double progress_gain_per_s = 0.5;  // speed added per metre behind the route (default 0.5 /s)
};

struct VehicleSimSpec {
  double step_hz = 240.0;    // physics and controller rate (default 240 Hz)
  double record_hz = 100.0;  // ground-truth rate (default 100 Hz), interpolated between steps
  double settle_s = 1.0;     // car: time to settle on its suspension before t = 0 (default 1 s)
  double tail_s = 2.0;       // time simulated after the route ends (default 2 s)
};

struct VehicleRun {
  Trajectory ground_truth;   // body poses at record_hz from t = 0
  WheelEncoderLog encoders;  // the car's rear wheels / the Segway's wheels, at record_hz
  // Horizontal distance of the rear axle (car) / axle (Segway) from the path, metres.
  double max_cross_track_m = 0.0;
  double rms_cross_track_m = 0.0;
};

// Throws std::invalid_argument on non-positive dimensions or rates.
VehicleRun simulate_car(const WaypointTrajectory& route, const HeightField& ground,
                        const CarSpec& car, const PathFollowerSpec& follower = {},
                        const VehicleSimSpec& sim = {});

VehicleRun simulate_segway(const WaypointTrajectory& route, const HeightField& ground,
                           const SegwaySpec& segway, const PathFollowerSpec& follower = {},
                           const VehicleSimSpec& sim = {});

}  // namespace sb::sim
