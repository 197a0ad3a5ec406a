// On/off valve control of a staged soft arm (dissertation section 4.3.1): every actuator is
// inflated from the pump, vented to the atmosphere or held, decided per sample from a goal and a
// measurement with a deadband. Two loops:
//  - pressure control, the method proposed by the seed: per-actuator pressure goals (from
//    u = P_qs(kappa, t) + P_load, or given by a user) against the measured pressures;
//  - curvature control, the seed's baseline with motion-capture feedback: per-segment curvature
//    goals against the measured curvatures.
// Actuators follow ArmSample's convention: 2s lifts segment s (kappa > 0), 2s+1 bends it down.
// Only one actuator of a segment is pressurised at a time; the other is vented.
#pragma once

#include <vector>

#include "core/types/arm_sample.hpp"

namespace sb::est::softarm {

struct PressureControlOptions {
  // Half-width of the hold band around a goal, psi: inflate below goal - deadband, vent above
  // goal + deadband, hold inside. Must be > 0. Widen it when the valves chatter.
  double deadband_psi = 0.1;
  // The safe range of the actuators, psi. Goals outside it given by a user are errors; goals from
  // a model are clamped into it (clamp_goal_psi). A goal of exactly 0 (vent the actuator) is
  // always allowed: min_pressure_psi is the least goal of a pressurised actuator.
  double min_pressure_psi = 0.0;
  double max_pressure_psi = 12.0;
};

struct CurvatureControlOptions {
  // Half-width of the hold band around a curvature goal, 1/m. Must be > 0.
  double deadband_per_m = 0.05;
  // An actuator is never inflated at or above this measured pressure (psi), whatever the
  // curvature error: the loop holds there instead.
  double max_pressure_psi = 12.0;
};

// Valve commands that drive each actuator to goal_psi[i] (one goal per actuator, psi, with
// measured.pressure_psi of the same size). An actuator with a goal of 0 psi (the unpressurised
// one of its segment) is vented. Throws InputError naming the actuator, the value and the range
// when a goal other than 0 lies outside [min_pressure_psi, max_pressure_psi] or is not finite,
// when both
// actuators of a segment have goals above 0, when the sizes differ or a measured pressure is not
// finite, and when the deadband is not positive.
std::vector<ValveCommand> pressure_control(const std::vector<double>& goal_psi,
                                           const ArmSample& measured,
                                           const PressureControlOptions& options = {});

// Valve commands that drive each segment s to goal_curvature_per_m[s] (measured.curvature_per_m
// of the same size, measured.pressure_psi two per segment). The actuator on the goal's side (2s
// for a goal >= 0, the lift side also for a straight goal; 2s+1 for a goal < 0) is inflated while
// the segment bends less than goal - deadband towards that side, vented while it bends more than
// goal + deadband, held inside; the other actuator is vented. Throws InputError naming the
// segment and the value for sizes that differ, non-finite goals or measurements, or a deadband
// that is not positive.
std::vector<ValveCommand> curvature_control(const std::vector<double>& goal_curvature_per_m,
                                            const ArmSample& measured,
                                            const CurvatureControlOptions& options = {});

// A model's pressure goal (u = P_qs + P_load, psi) clamped into the safe range. Throws
// InputError for a non-finite value.
double clamp_goal_psi(double model_psi, const PressureControlOptions& options = {});

// The pressure loop as the board runs it, sample after sample. Its sensor reads the board side of
// the accumulator tube, which runs ahead of the bladder while air flows and relaxes towards it for
// a tube lag after the valve closes. Deciding every sample on such a reading alone
// (pressure_control) overshoots the hold band in one sample, reverses the valve the next, and each
// reversal dumps air the pump has to replace: the other actuators starve. The settling loop keeps
// pressure_control's decisions, except that a valve that was inflating or venting is held, never
// reversed, when the reading leaves its direction's side of the band, and a held actuator is only
// inflated or vented again once its reading has settled.
struct PressureLoopOptions {
  // false: pressure_control's decision on each sample alone (the loop of earlier versions).
  bool settling = true;
  // A held actuator whose reading moved faster than this since the last sample (psi/s) is still
  // settling and stays held. Must be > 0.
  double settle_psi_per_s = 2.0;
};

class PressureLoop {
 public:
  // Throws InputError for a settle rate that is not positive, or a deadband that is not.
  explicit PressureLoop(const PressureControlOptions& pressure = {},
                        const PressureLoopOptions& options = {});
  // Valve commands for goal_psi against the measurement, dt_s after the previous call, with
  // pressure_control's checks and errors; successive calls are successive samples of one arm.
  // Throws InputError for a negative or non-finite dt_s, or a number of goals that changed.
  std::vector<ValveCommand> step(const std::vector<double>& goal_psi, const ArmSample& measured,
                                 double dt_s);

 private:
  PressureControlOptions pressure_;
  PressureLoopOptions options_;
  std::vector<ValveCommand> last_;
  std::vector<double> last_psi_;
};

// Curvature control through the pressure loop (a cascade): per segment, a PI law on the
// curvature error sets a signed pressure goal, on the lift actuator 2s when positive and on 2s+1
// when negative, and a PressureLoop (settling unless options.loop says not) drives that actuator
// to it with its deadband; the other actuator is vented. The sign follows the law, not the goal's
// sign: a segment that droops under its load below a goal curvature < 0 is lifted back to it.
// The integral takes out what the arm's load, friction and tube lag would leave, and each valve
// decision is as small as the pressure loop's, whatever the curvature per psi of the segment.
struct CascadedCurvatureOptions {
  // The pressure goal is the integral of gain_psi_per_m_s times the error (psi a second per 1/m)
  // plus proportional_psi_per_m times the error (psi per 1/m); gain > 0, proportional >= 0. On
  // the simulated arms the defaults settle every width to about 0.015 1/m within 4 s of 100 Hz
  // control; half the gain, or no proportional part, does not settle in that time
  // (docs/softarm.md, Experiment 2).
  double gain_psi_per_m_s = 6.0;
  double proportional_psi_per_m = 3.0;
  // Inner loop; its safe range bounds the pressure goal (the integral stops there).
  PressureControlOptions pressure;
  PressureLoopOptions loop;
};

class CascadedCurvatureControl {
 public:
  // Throws InputError naming the segment for a goal that is not finite, and for a gain or
  // deadband that is not positive or a negative proportional gain.
  CascadedCurvatureControl(std::vector<double> goal_curvature_per_m,
                           const CascadedCurvatureOptions& options = {});
  // Valve commands for the measurement (curvature per segment, pressure per actuator), dt_s after
  // the previous call. The first call starts each pressure goal at the measured pressure.
  // Throws InputError as curvature_control does for sizes or values.
  std::vector<ValveCommand> step(const ArmSample& measured, double dt_s);
  // The pressure goal per actuator after the last step (psi).
  const std::vector<double>& goal_psi() const { return goal_psi_; }

 private:
  std::vector<double> goal_curvature_per_m_;
  CascadedCurvatureOptions options_;
  std::vector<double> goal_psi_;
  std::vector<double> integral_psi_;  // per segment, signed as the goal above
  bool started_ = false;
  PressureLoop loop_;
};

// Per-actuator goals from signed per-segment goals given by a user: goal > 0 pressurises the lift
// actuator 2s to goal psi, goal < 0 the actuator 2s+1 to |goal| psi; the other actuator of the
// segment gets 0. Throws InputError naming the segment, the value and the range when |goal| is
// beyond max_pressure_psi or not finite.
std::vector<double> segment_goals_to_actuator_psi(const std::vector<double>& signed_goal_psi,
                                                  const PressureControlOptions& options = {});

// Per-actuator goals for the signed per-segment pressures of a model (u = P_qs + P_load, psi, as
// in estimators/softarm/quasistatic.hpp: the quasistatic part carries the sign of the goal
// curvature, and the load part may turn it): u >= 0 goes to the lift actuator 2s, u < 0 as |u| to
// the actuator 2s+1, clamped into the safe range (clamp_goal_psi); the other actuator gets 0.
// Throws InputError naming the segment for a value that is not finite.
std::vector<double> model_goals_to_actuator_psi(const std::vector<double>& signed_model_psi,
                                                const PressureControlOptions& options = {});

}  // namespace sb::est::softarm
