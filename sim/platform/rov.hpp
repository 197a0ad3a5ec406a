// An inspection ROV in Bullet: a Seabotix vLBV300-class vehicle flying an inspection path.
//
// The hull is one btRigidBody (a box for the inertia) in a world without gravity. Every fixed step
// the simulator applies, as central forces and torques about the centre of gravity (CG):
//   weight W = m g down at the CG and buoyancy B = W + net_buoyancy_n up at the centre of
//     buoyancy (CB) BG above it, so the vehicle floats up slowly and rights itself (moment
//     B * BG * sin(tilt));
//   drag per body axis on the velocity relative to the water, -(D_lin + D_quad |nu|) nu, for
//     surge, sway, heave, roll, pitch and yaw (Fossen's diagonal damping);
//   the thrusters' forces and moments (each a first-order lag on its command, saturated);
//   added mass, approximated by scaling each body-axis force by m / (m + m_a) (and each torque
//     by I / (I + I_a)): the diagonal added-mass matrix without its Coriolis terms.
// A slowly varying water current (a mean plus a first-order Gauss-Markov variation per horizontal
// axis, from the seeded stream) carries the vehicle, so even hovering drifts until the
// controller's integral term catches up.
//
// The autopilot reads the true state (the simulator's controller, not an estimator): a PID on
// position in the world frame and on yaw, with the reference's velocity and acceleration, the
// drag at the reference velocity and the known net buoyancy fed forward; body-frame force and yaw
// moment are allocated to the four vectored horizontal thrusters and the heave force to the
// vertical ones by the pseudo-inverse, then scaled down together when one saturates. Roll and
// pitch are not controlled: the buoyancy moment keeps the hull level.
//
// Body frame: origin at the CG, x forward, y left, z up. World frame: x east, y north, z up.
// The water surface is the path's surface_z_m: the buoyancy falls with the submerged fraction of
// the hull height (tilt ignored), so a vehicle without thrust rises and floats there. There is no
// floor and no tether.
//
// Assumed vehicle (the data sheet gives mass, size and thruster count, not hydrodynamics): mass
// 11.3 kg, hull 0.625 x 0.39 x 0.254 m, 2 N net buoyancy, BG 5 cm; drag and added mass close to
// those published for the similar-sized BlueROV2 Heavy (Wu 2018), with more rotational damping
// (an open frame with skids); four horizontal thrusters at +-45 deg and two vertical ones, 30 N
// each way, 0.1 s time constant.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/random/stream.hpp"
#include "core/types/trajectory.hpp"
#include "sim/platform/inspection_path.hpp"

namespace sb::sim {

struct RovThruster {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // body frame, from the CG
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit thrust direction, body frame
};

// Four vectored horizontal thrusters at (+-0.2, +-0.12, -0.02) m pointing forward at +-45 deg (so
// that surge, sway and yaw are all reachable), slightly below the CG: surging pitches the hull a
// little against the buoyancy moment.
std::vector<RovThruster> vlbv300_horizontal_thrusters();
// Two vertical thrusters at (0, +-0.12, 0) m pushing up.
std::vector<RovThruster> vlbv300_vertical_thrusters();

struct WaterCurrentSpec {
  double speed_mps = 0.0;      // mean horizontal current (default 0: still water)
  double direction_rad = 0.0;  // where the water flows to, counter-clockwise from east
  // Stationary standard deviation of the slow variation of each horizontal component (default 0).
  double variation_mps = 0.0;
  double variation_time_constant_s = 60.0;  // correlation time of the variation (default 60 s)
};

struct RovControllerSpec {
  bool enabled = true;  // false: thrusters stay off (the vehicle floats up and drifts)
  // Position loop: kp = w^2, kd = 2 zeta w, ki = kp / integral_time (per unit effective mass).
  double position_natural_freq_rad_s = 1.0;   // default 1 rad/s
  double position_damping_ratio = 1.0;        // default 1 (critically damped)
  double position_integral_time_s = 8.0;      // default 8 s; 0 turns the integral off
  double max_position_integral_m_s = 5.0;     // anti-windup clamp of each integral component
  double max_yaw_integral_rad_s = 1.0;        // anti-windup clamp of the yaw integral
  double yaw_natural_freq_rad_s = 1.5;        // default 1.5 rad/s
  double yaw_damping_ratio = 1.0;             // default 1
  double yaw_integral_time_s = 8.0;           // default 8 s; 0 turns it off
  double reference_derivative_step_s = 0.05;  // central differences of the reference path
};

struct RovSpec {
  double mass_kg = 11.3;  // dry mass (default 11.3 kg)
  // Hull box, length x width x height, for the rigid-body inertia (default 0.625 x 0.39 x 0.254).
  Eigen::Vector3d hull_size_m = Eigen::Vector3d(0.625, 0.39, 0.254);
  double net_buoyancy_n = 2.0;               // buoyancy minus weight; > 0 floats up (default 2 N)
  double buoyancy_centre_above_cg_m = 0.05;  // BG, righting arm (default 5 cm)
  double gravity_mps2 = 9.81;  // weight = mass_kg * gravity_mps2; buoyancy = weight + net
  // Diagonal damping on the velocity relative to the water (body frame).
  Eigen::Vector3d linear_drag_n_per_mps = Eigen::Vector3d(4.03, 6.22, 5.18);  // surge, sway, heave
  Eigen::Vector3d quadratic_drag_n_per_mps2 = Eigen::Vector3d(18.18, 21.66, 36.99);
  Eigen::Vector3d linear_drag_nm_per_rad_s = Eigen::Vector3d(0.5, 0.5, 0.5);  // roll, pitch, yaw
  Eigen::Vector3d quadratic_drag_nm_per_rad2_s2 = Eigen::Vector3d(1.55, 1.55, 1.55);
  Eigen::Vector3d added_mass_kg = Eigen::Vector3d(5.5, 12.7, 14.57);
  Eigen::Vector3d added_inertia_kg_m2 = Eigen::Vector3d(0.12, 0.12, 0.12);
  std::vector<RovThruster> horizontal_thrusters = vlbv300_horizontal_thrusters();
  std::vector<RovThruster> vertical_thrusters = vlbv300_vertical_thrusters();
  double max_thrust_n = 30.0;             // per thruster, forward and reverse (default 30 N)
  double thruster_time_constant_s = 0.1;  // first-order lag of each thruster (default 0.1 s)
  double step_hz = 200.0;                 // physics and controller rate (default 200 Hz)
  // Where the sonar head sits in the body frame (default 0.3 m ahead, 0.1 m below the CG, at the
  // front skid); its tilt comes from the sonar spec (sonar_mount_pose).
  Eigen::Vector3d sonar_offset_m = Eigen::Vector3d(0.3, 0.0, -0.1);
  RovControllerSpec controller;
  WaterCurrentSpec current;
};

struct RovRun {
  Trajectory truth;      // body (CG) -> world at the output rate, from t = 0
  Trajectory reference;  // the inspection path's reference pose at the same stamps
  std::vector<Eigen::Vector3d> current_mps;  // water velocity (world) at the same stamps
};

// Flies `path` for duration_s from rest at the reference pose of t = 0 (level), recording the
// pose at output_rate_hz (interpolated between physics steps). The current's variation draws from
// rng.substream("rov/current"). Deterministic: the same inputs give the same bytes. Throws
// std::invalid_argument on non-positive mass, sizes, rates or duration, or on thrusters that
// cannot produce surge, sway and yaw (horizontal) or heave (vertical).
RovRun simulate_rov(const RovSpec& spec, const InspectionPathParams& path, double duration_s,
                    double output_rate_hz, const RandomStream& rng);

// The sonar frame (x forward, y starboard, z down; core/types/sonar_frame.hpp) relative to the
// body frame (sonar -> body): its origin at offset_m in the body frame, its boresight turned down
// by tilt_down_rad about the sonar's y axis, so that it points along (cos t, 0, -sin t) in the
// body frame. The sonar's pose in the world is body_pose * sonar_mount_pose(...).
geom::Pose sonar_mount_pose(const Eigen::Vector3d& offset_m, double tilt_down_rad);

// The trajectory of a frame rigidly mounted on the body: each pose is body_pose * mount (with
// mount = sonar_mount_pose(...), body truth or navigation becomes the sonar's).
Trajectory mounted_trajectory(const Trajectory& body, const geom::Pose& mount);

// The `rov` block of a scenario (every key optional, defaults as in RovSpec):
//
//   rov:
//     mass_kg: 11.3
//     net_buoyancy_n: 2.0              # buoyancy minus weight
//     buoyancy_centre_above_cg_m: 0.05
//     max_thrust_n: 30                 # per thruster
//     thruster_time_constant_s: 0.1
//     step_hz: 200
//     sonar_offset_m: [0.3, 0, -0.1]   # body frame
//     current: {speed_mps: 0.1, direction_deg: 30, variation_mps: 0.02,
//               variation_time_constant_s: 60}
//     control: {enabled: true, position_natural_freq_rad_s: 1.0, position_damping_ratio: 1.0,
//               position_integral_time_s: 8, yaw_natural_freq_rad_s: 1.5,
//               yaw_damping_ratio: 1.0, yaw_integral_time_s: 8}
//
// Drag, added mass and the thruster layout keep the vLBV300 defaults above.
void add_rov_schema(scenario::Section& rov_section);
// The spec of a validated `rov` block (degrees converted to radians).
RovSpec rov_spec(const scenario::Value& resolved_rov_block);

}  // namespace sb::sim
