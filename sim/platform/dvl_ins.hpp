// Vehicle navigation from a Doppler velocity log (DVL) and an inertial navigation system (INS),
// simulated from the true body trajectory: the dead-reckoned pose the sonar frames are tagged with.
//
// At each output sample k (rate_hz, from the truth's first stamp):
//   DVL      the mean body-frame velocity over the last interval, v = R_mid^T (p_k - p_{k-1}) / dt,
//            read as (1 + scale_error) v + n, n ~ N(0, dvl_velocity_noise_mps^2) per axis;
//   heading  the INS yaw error e is a Wiener process with a drift:
//            e_k = e_{k-1} + b dt + sigma_w sqrt(dt) n  (b = heading_bias, sigma_w = random walk);
//   position x, y += (Rz(e_mid) R_mid v_meas dt).xy, R_mid the true attitude at mid-interval;
//   depth    z = true z + N(0, depth_noise_m^2) (a pressure sensor: no drift);
//   attitude roll, pitch = true + N(0, attitude_noise_rad^2) each; yaw = true yaw + e_k.
// The estimate starts at the true pose and, with every noise term zero, reproduces the truth.
// For a straight run at speed s the expected errors after T seconds are, per horizontal axis,
// sigma_v sqrt(dt T) from the DVL noise, scale_error s T along the track, and across it
// s b T^2 / 2 from the bias and s sigma_w sqrt(T^3 / 3) from the random walk.
#pragma once

#include "core/random/stream.hpp"
#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"
#include "core/types/trajectory.hpp"

namespace sb::sim {

struct DvlInsSpec {
  double rate_hz = 20.0;  // output rate of the navigation solution (default 20 Hz)
  // White noise on each body-frame axis of each DVL velocity reading, m/s (default 0.005).
  double dvl_velocity_noise_mps = 0.005;
  // Fractional DVL scale error, the same on every axis (0.002 reads 0.2% fast; default 0).
  double dvl_scale_error = 0.0;
  // INS heading random walk, degrees per sqrt(hour) (default 0.1 deg/sqrt(h), a good FOG).
  double heading_random_walk_deg_per_sqrt_h = 0.1;
  // Constant INS heading (gyro bias) drift, degrees per hour (default 0).
  double heading_bias_deg_per_h = 0.0;
  double depth_noise_m = 0.01;       // pressure depth sensor white noise (default 1 cm)
  double attitude_noise_deg = 0.05;  // roll and pitch white noise each (default 0.05 deg)
};

// The dead-reckoned body -> world poses at spec.rate_hz over the span of `truth` (at least two
// poses, strictly increasing stamps). Noise draws from rng.substream("nav/dvl"), "nav/heading",
// "nav/depth" and "nav/attitude", so switching one term off leaves the others' numbers alone.
// Throws std::invalid_argument on a truth with fewer than 2 poses, a rate <= 0 or negative noise.
Trajectory simulate_navigation(const Trajectory& truth, const DvlInsSpec& spec,
                               const RandomStream& rng);

// The `navigation` block of a scenario, every key optional with the defaults above:
//
//   navigation:
//     rate_hz: 20
//     dvl_velocity_noise_mps: 0.005
//     dvl_scale_error_pct: 0.0              # percent (the spec holds the fraction)
//     heading_random_walk_deg_per_sqrt_h: 0.1
//     heading_bias_deg_per_h: 0.0
//     depth_noise_m: 0.01
//     attitude_noise_deg: 0.05
void add_navigation_schema(scenario::Section& navigation_section);
DvlInsSpec dvl_ins_spec(const scenario::Value& resolved_navigation_block);

}  // namespace sb::sim
