// Closed-loop driving of a simulated staged arm to a goal: the control loops of the seed's lab
// (section 4.3.1) run against the simulator at the board's rate. The controllers themselves live
// in estimators/softarm/controllers; this file only joins them to sim/softarm.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimators/softarm/controllers.hpp"
#include "sim/softarm/arm_simulator.hpp"

namespace sb::tools {

// How curvature control closes its loop on the mocap curvature.
enum class CurvatureLoop {
  kDirect,   // on/off valves on the curvature error (est::softarm::curvature_control)
  kCascade,  // a PI law on the error sets the pressure loop's goal
             // (est::softarm::CascadedCurvatureControl)
};

// "direct" or "cascade"; throws InputError naming `where` for anything else.
CurvatureLoop parse_curvature_loop(const std::string& name, const std::string& where);

struct ArmDriveOptions {
  double control_rate_hz = 100.0;  // valve decisions per second (the board's loop)
  double duration_s = 4.0;         // time given to reach a goal; the state is read at its end
  // Curvature control feeds back the mean curvature of the last this many control ticks' mocap
  // readings (1 = the latest frame only): the circle fit of noisy markers scatters by several
  // hundredths of 1/m per frame, which makes on/off valves chatter.
  int curvature_filter_ticks = 1;
  // Pump speed during a drive, fraction of full speed (the board sets it, as the seed's Arduino
  // did): a slower pump makes each 1/control_rate_hz inflation step smaller than the hold band.
  double pump_speed = 1.0;
  est::softarm::PressureControlOptions pressure;
  // How the pressure loop decides, sample after sample (also the cascade's inner loop).
  est::softarm::PressureLoopOptions pressure_loop;
  CurvatureLoop curvature_loop = CurvatureLoop::kCascade;
  est::softarm::CurvatureControlOptions curvature;  // the direct loop
  // The cascade's gains; its inner loop runs with `pressure` and `pressure_loop` above
  // (cascade.pressure and cascade.loop are unused).
  est::softarm::CascadedCurvatureOptions cascade;
};

// What the arm did at the end of a drive, from the simulator's ground truth.
struct ArmDriveResult {
  std::vector<double> curvature_per_m;  // per segment, the simulator's ground truth
  // Per segment, as the lab measures it: the motion-capture circle fit, averaged over the last
  // 0.1 s of the drive.
  std::vector<double> measured_curvature_per_m;
  std::vector<double> pressure_psi;  // per actuator (true bladder pressure)
  Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> centre_line_m;
  double max_commanded_psi = 0.0;  // the highest goal handed to the valves
};

// Pressure control to per-actuator goals (psi, clamped by the caller into the safe range).
ArmDriveResult drive_to_pressures(sim::ArmSimulator& sim, const std::vector<double>& goal_psi,
                                  const ArmDriveOptions& options);

// Curvature control with motion-capture feedback to per-segment goals (1/m). Segments whose
// `active` entry is false are left vented (an empty `active` drives every segment).
ArmDriveResult drive_to_curvatures(sim::ArmSimulator& sim,
                                   const std::vector<double>& goal_curvature_per_m,
                                   const ArmDriveOptions& options,
                                   const std::vector<bool>& active = {});

}  // namespace sb::tools
