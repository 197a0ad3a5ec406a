// The `platform` block of a scenario: how the sensor platform moves, and its wheel odometry.
//
//   platform:
//     kind: car                 # waypoints | car | segway
//     waypoints:                # >= 2 (>= 3 for a loop), consecutive ones distinct
//       - {x_m: 0, y_m: 0, speed_mps: 5}
//       - {x_m: 50, y_m: 0, speed_mps: 5, stop_s: 3}
//       - {x_m: 50, y_m: 40}
//     loop: false               # closed route back to the first waypoint
//     laps: 1                   # loops only
//     rate_hz: 100              # ground-truth rate (>= 100)
//     max_accel_mps2: 1.0       # speed profile limits
//     max_decel_mps2: 2.0
//     max_lateral_accel_mps2: 2.0
//     attitude: ground          # ground (normal of the ground / path slope) | level
//     car: {mass_kg: 1500, wheelbase_m: 2.7, ...}     # kind car, see CarSpec
//     segway: {track_m: 0.56, wheel_radius_m: 0.24, ...}  # kind segway, see SegwaySpec
//     control: {lookahead_min_m: 2, step_hz: 240, ...}  # path follower and physics step
//     odometry: {rate_hz: 50, radius_error_pct: 0, ...}  # wheel odometry errors
//
// kind waypoints: the ground truth is the waypoint trajectory itself (no dynamics) and the wheel
// odometry reads a virtual wheel pair (odometry.wheel_radius_m, odometry.track_m) at the body
// origin. car / segway: the vehicle drives the waypoint route (vehicle.hpp) and the odometry reads
// its real wheels (the car's rear axle).
#pragma once

#include "core/random/stream.hpp"
#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"
#include "core/types/trajectory.hpp"
#include "sim/platform/wheel_odometry.hpp"
#include "sim/world/height_field.hpp"

namespace sb::sim {

struct PlatformTrajectory {
  Trajectory ground_truth;   // body poses at platform.rate_hz from t = 0
  WheelEncoderLog encoders;  // wheel angles at the ground-truth stamps
  WheelOdometry odometry;    // dead-reckoned wheel odometry at odometry.rate_hz
};

// Adds the keys above to `platform_section` (the schema of the block, not its parent).
void add_platform_schema(scenario::Section& platform_section);

// Checks what the schema cannot: the number of waypoints, coincident consecutive waypoints,
// missing x_m / y_m, a route that never moves (all speeds zero) or a waypoint the route must leave
// at zero speed. Throws InputError naming file:line:column of the offending value. Call it right
// after scenario::validate, before any simulation.
void check_platform(const scenario::Value& resolved_platform_block);

// The ground-truth trajectory and wheel odometry of a validated `platform` block (runs
// check_platform first). `ground` may be empty (flat ground at z = 0). The odometry noise draws
// from rng.substream("platform/wheel_odometry").
PlatformTrajectory simulate_platform(const scenario::Value& resolved_platform_block,
                                     const HeightField& ground, RandomStream rng);

}  // namespace sb::sim
