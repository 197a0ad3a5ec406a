// The staged soft-arm simulator: one built arm (spec + manufacturing variation) in MuJoCo, its
// pneumatic board, pressure sensors and motion capture, stepped together at the physics rate.
//
// Each physics step: MuJoCo computes positions and velocities (mj_step1); the pneumatics advance
// with the valves and the bladder volumes at the actuators' strains; each segment's axial balance
// gives the common strain of its centre line (segment_extension.hpp), so actuator a's strain is
// e_a + c with e_a its tendon's bending strain; each tendon's motor gets ctrl = F(e_a + c, P) +
// E A_w e_a (the actuator law, plus the linear elastic part the hinges already carry, see
// mjcf_builder.hpp); the hinge friction is added to the applied forces; MuJoCo integrates
// (mj_step2, semi-implicit Euler with implicit damping); the segments' geometry is lengthened by
// their new axial strain. Sensors are sampled when their period is due.
//
// Frames: the mocap/world frame has the base plate at the origin, x along the unbent arm, z up;
// the arm bends in the x-z plane.
//
// Reproducibility: everything random comes from the stream handed in (manufacturing variation,
// pressure noise, marker noise and dropouts, each a named substream); same stream, same options
// and the same calls give the same samples bit for bit. Not thread-safe; use one simulator per
// thread (they share nothing).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/random/stream.hpp"
#include "core/types/arm_sample.hpp"
#include "sim/softarm/actuator_law.hpp"
#include "sim/softarm/arm_instance.hpp"
#include "sim/softarm/arm_model.hpp"
#include "sim/softarm/arm_spec.hpp"
#include "sim/softarm/hinge_friction.hpp"
#include "sim/softarm/mjcf_builder.hpp"
#include "sim/softarm/mocap.hpp"
#include "sim/softarm/mujoco_model.hpp"
#include "sim/softarm/pneumatics.hpp"
#include "sim/softarm/segment_extension.hpp"

namespace sb::sim {

// The ticks of a sensor running at rate_hz on the physics step grid: tick k falls on the step
// nearest k / rate_hz, the step that ArmSimulator::advance stops on for a time of k / rate_hz, so
// a sample taken there reads that very tick (a rate that is no whole number of steps keeps its
// average: 120 Hz at 1 kHz ticks after 8, 9 and 8 steps, not every 8). Tick 0 is step 0.
class SensorClock {
 public:
  SensorClock() = default;
  SensorClock(double rate_hz, double physics_dt_s)
      : steps_per_tick_(1.0 / (rate_hz * physics_dt_s)) {
    advance_past(0);
  }
  // Whether a tick falls on `step` (call with each step in turn, after step 0).
  bool ticks_at(long long step) {
    if (step < next_step_) return false;
    advance_past(step);
    return true;
  }

 private:
  void advance_past(long long step) {
    while (next_step_ <= step)
      next_step_ = std::llround(static_cast<double>(++tick_) * steps_per_tick_);
  }
  double steps_per_tick_ = 1.0;
  long long tick_ = 0;
  long long next_step_ = 0;
};

struct ArmSimOptions {
  // Physics step, s. Default 1e-3 (1 kHz).
  double physics_dt_s = 1e-3;
  // Rigid links per segment, >= 2. Default 10.
  int links_per_segment = 10;
  // Motion-capture frame rate, Hz. Default 120 (the seed's OptiTrack).
  double mocap_rate_hz = 120.0;
  // Pressure-sensor sampling rate, Hz. Default 1000.
  double pressure_rate_hz = 1000.0;
  // Draw the arm's manufacturing variation and sensor offsets from the stream (true) or build the
  // nominal arm (false). Default true.
  bool manufacturing_variation = true;
  // Pressure-sensor noise and marker noise. Quantisation of the pressure reading always applies.
  // Default true.
  bool sensor_noise = true;
  // Marker dropouts. Default true.
  bool marker_dropouts = true;
  // Dry hinge friction (Dahl model, hinge_friction.hpp). Default true.
  bool hinge_friction = true;
  // Use MuJoCo frictionloss constraints instead of the Dahl model for the hinge friction (slower;
  // only when hinge_friction is set). Default false.
  bool mujoco_frictionloss = false;
  // Spatial tendons through sites instead of fixed tendons (mjcf_builder.hpp). Default false.
  bool spatial_tendons = false;
  // Pneumatic substeps per physics step. Default 4.
  int pneumatic_substeps = 4;
  // Start at the static equilibrium of the vented arm (true) or straight and at rest (false).
  // Default true.
  bool start_settled = true;
  // Segments lengthen with their actuators (true, segment_extension.hpp), or keep an inextensible
  // centre line with the neutral axis midway between the actuators (false). Default true.
  bool axial_extension = true;
  // MuJoCo's Euler step treats the hinge damping D implicitly: it factorises the mass matrix M,
  // then M + h D, and solves with both. With h D given to MuJoCo as armature (and the damping
  // force -D qdot added to the passive forces by us) M is already M + h D and one factorisation
  // and one solve do: the same step, the same numbers bit for bit, about 20 % less time. false runs
  // MuJoCo's own implicit damping. Ignored when MuJoCo's constraint solver runs (hinge_friction
  // with mujoco_frictionloss): it must see M itself. Default true.
  bool damping_in_mass_matrix = true;
};

// Throws std::invalid_argument naming the first option out of range.
void check_arm_sim_options(const ArmSimOptions& options);

class ArmSimulator {
 public:
  // Builds and compiles the arm; its manufacturing variation comes from stream.substream("arm")
  // (or none, see ArmSimOptions::manufacturing_variation). Throws std::invalid_argument for bad
  // options, MujocoError when MuJoCo rejects the model.
  ArmSimulator(const ArmSpec& spec, const ArmSimOptions& options, const RandomStream& stream);
  // The same with a given built arm (draw_instance / nominal_instance for spec and
  // options.links_per_segment; manufacturing_variation is then ignored): many runs of one lab arm
  // with different noise streams.
  ArmSimulator(const ArmSpec& spec, const ArmSimOptions& options, const ArmInstance& instance,
               const RandomStream& stream);
  // The same on a compiled arm shared with other simulators (arm_model.hpp); `options` must be
  // the ones the model was compiled with (links, step, tendons, friction model).
  ArmSimulator(std::shared_ptr<const ArmModel> model, const ArmSimOptions& options,
               const RandomStream& stream);
  ~ArmSimulator();
  ArmSimulator(const ArmSimulator&) = delete;
  ArmSimulator& operator=(const ArmSimulator&) = delete;

  int segment_count() const { return arm_->spec().segment_count(); }
  int actuator_count() const { return arm_->spec().actuator_count(); }

  // Valve state of every actuator (one per actuator, std::invalid_argument otherwise); they stay
  // until changed. All start at kVent.
  void set_valves(const std::vector<ValveCommand>& valves);
  // The pressure goal per actuator; only recorded into the samples (the valves decide).
  void set_command_psi(const std::vector<double>& goal_psi);
  // Pump speed as a fraction of its full speed (the board's PWM), in [0, 1]; starts at 1.
  void set_pump_speed(double fraction);
  // Holds each actuator's board-side pressure, where its sensor sits, at gauge_psi (one per
  // actuator, each in [0, the relief's full pressure]; std::invalid_argument otherwise): an ideal
  // pressure source in place of the pump and the valve, with the tube and the bladder behind it
  // running as before. Replaying a log's recorded readings drives the arm this way. Stays until
  // changed; an empty vector hands every actuator back to its valve. fill_bladders: the bladders
  // take the same pressures at once (settle() then starts the arm at rest in them).
  void regulate_pressures(const std::vector<double>& gauge_psi, bool fill_bladders = false);

  // Advances by duration_s (>= 0) in whole physics steps: the simulator runs every step that ends
  // within the total requested time (rounded to the nearest step), so repeated calls of any
  // duration do not drift.
  void advance(double duration_s);
  double time_s() const;

  // Places the arm at the static equilibrium of the current pressures (Newton's method on the
  // generalised forces from the present state, then, where that does not converge, a
  // continuation in the weight from none; no time passes, velocities and friction deflections are
  // reset). Throws sb::InputError naming the arm's spec when neither converges: the arm cannot
  // hold itself up.
  void settle();

  // The latest readings: noisy, quantised pressures (psi), the latest mocap frame's markers and
  // visibility and the curvature fitted from them, the last goals, the configuration name, and
  // the current time as stamp.
  ArmSample sample() const;

  // Ground truth.
  // Per segment: the sum of its hinge angles over its current (lengthened) length, 1/m.
  std::vector<double> true_curvature_per_m() const;
  // Per segment: the axial strain of its centre line (0 without axial_extension).
  std::vector<double> true_axial_strain() const { return extension_.axial_strain(); }
  // Per segment: its bladders' gas stiffness over its tubes' at the relief's full pressure; at 1
  // or more the axial balance follows the bladders' gas within a step (segment_extension.hpp).
  double gas_spring_ratio(int segment) const { return extension_.gas_spring_ratio(segment); }
  // Per actuator: the bladder's gauge pressure, psi.
  std::vector<double> true_pressure_psi() const;
  // Per actuator: the strain of the actuator (its length over its rest length, minus 1), as of
  // the last physics step (or settle).
  std::vector<double> true_strain() const;
  // End of the last segment, in the mocap/world frame.
  Eigen::Vector3d tip_position_m() const;
  // The base plate (the origin), every hinge from the base, and the tip: links + 2 points.
  std::vector<Eigen::Vector3d> centre_line_m() const;

  const ArmSpec& spec() const { return arm_->spec(); }
  const ArmSimOptions& options() const { return options_; }
  const ArmInstance& instance() const { return arm_->instance(); }
  const ArmLayout& layout() const { return arm_->layout(); }
  const std::shared_ptr<const ArmModel>& arm_model() const { return arm_; }
  const std::vector<ValveCommand>& valves() const { return valves_; }

 private:
  void step();
  // Bending strains from the tendons, the axial balance, and the motors' ctrl. bladders_follow:
  // the bladders' pressures follow the axial strain within the step (the physics step; settle
  // balances the arm at fixed pressures).
  void apply_actuator_forces(bool bladders_follow = false);
  void sample_pressures();
  void capture_mocap();
  std::vector<Eigen::Vector3d> plate_points() const;

  std::shared_ptr<const ArmModel> arm_;
  ArmSimOptions options_;
  MjModelPtr model_;  // this simulator's copy: the segments' lengths change with their strain
  MjDataPtr data_;
  SegmentExtension extension_;
  std::vector<ActuatorLaw> laws_;
  Pneumatics pneumatics_;
  std::vector<PressureSensor> sensors_;
  RandomStream pressure_noise_;
  MocapSystem mocap_;
  HingeFriction friction_;
  bool dahl_ = false;
  std::vector<double> damping_;  // per dof, when it is in the mass matrix (damping_in_mass_matrix)

  std::vector<ValveCommand> valves_;
  std::vector<double> command_psi_;
  std::vector<double> readings_psi_;
  std::vector<double> strain_;           // per actuator, e + c
  std::vector<double> bending_strain_;   // per actuator, e
  std::vector<double> previous_strain_;  // at the previous step, for the bladder volume rate
  std::vector<double> pressure_psi_;     // scratch: the actuators' gauge pressures
  std::vector<double> volume_m3_;
  std::vector<double> volume_rate_m3_per_s_;
  std::vector<double> friction_torque_;

  long long steps_ = 0;
  double requested_s_ = 0.0;
  SensorClock pressure_clock_, mocap_clock_;
};

}  // namespace sb::sim
