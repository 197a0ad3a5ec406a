// Lab procedures on the simulated arm: the single-shot calibration sweep (section 4.2.1 of the
// seed), the training sweeps for the load models (section 4.2.2.2), and the blocked-force and
// free-strain characterisation of one actuator that the quasistatic model consumes.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/random/stream.hpp"
#include "core/types/actuator_characterisation.hpp"
#include "core/types/arm_sample.hpp"
#include "sim/softarm/arm_simulator.hpp"

namespace sb::sim {

struct SweepOptions {
  // Inflate the base segment's lift actuator until its reading reaches top_psi (the relief holds
  // the line just under 12 psi), then vent until the reading falls to bottom_psi; a phase also
  // ends when the reading has moved less than 0.01 psi in 0.25 s (relief reached, or vented to
  // within the sensor's offset). Defaults 11.8 and 0.1 psi.
  double top_psi = 11.8;
  double bottom_psi = 0.1;
  // Recorded before the inflation starts and after the vent reached bottom_psi (the arm is then
  // still swinging back to its droop), s. Defaults 0.2 and 0.5.
  double lead_s = 0.2;
  double tail_s = 0.5;
  // Hard limit on the sweep's length, s (a sweep that hits it ends there). Default 10.
  double max_duration_s = 10.0;
  // Pump speed during the sweep, fraction of full speed. Default 1.
  double pump_speed = 1.0;
  // Record rate, Hz; 0 = the simulator's mocap rate. Default 0.
  double record_rate_hz = 0.0;
};

// The single-shot calibration sweep: every valve venting, the base lift actuator (actuator 0)
// inflated through the whole pressure range and vented back, recording an ArmSample at the
// record rate from the simulator's current state (its time goes on). command_psi is 12 while
// inflating and 0 otherwise. Throws std::invalid_argument for bad options.
ArmLog calibration_sweep(ArmSimulator& sim, const SweepOptions& options);

struct SweepBatchOptions {
  SweepOptions sweep;
  // Per sweep, the pump speed is drawn uniformly from [pump_speed_min, sweep.pump_speed] and the
  // lead time from [sweep.lead_s, sweep.lead_s + lead_jitter_s] (the board's PWM and the
  // operator's timing differ from sweep to sweep). Defaults 0.9 and 0.1 s.
  double pump_speed_min = 0.9;
  double lead_jitter_s = 0.1;
  // Worker threads (TBB arena); 0 = TBB's default. Default 2.
  int threads = 2;
};

// One sweep's options in a batch: the pump speed and the lead drawn from `draws` as above (the pump
// speed first). Throws std::invalid_argument for bad batch options.
SweepOptions draw_sweep_options(const SweepBatchOptions& options, RandomStream& draws);

// `count` calibration sweeps of one built arm (compiled once, shared by all workers), sweep i
// with its own simulator on stream.substream("sweep/<i>") (noise, dropouts, the draws above).
// The result is the same for any thread count.
std::vector<ArmLog> calibration_sweeps(const std::shared_ptr<const ArmModel>& arm,
                                       const ArmSimOptions& sim_options, int count,
                                       const SweepBatchOptions& options,
                                       const RandomStream& stream);

struct TrainingSweepOptions {
  // Sweep cycles (inflate to a random top, vent to a random bottom) per segment. Default 3.
  int cycles_per_segment = 3;
  // Each cycle's top is drawn from [min_top_psi, 12] (capped by the relief) and its bottom from
  // [0, max_bottom_psi]. Defaults 6 and 2 psi.
  double min_top_psi = 6.0;
  double max_bottom_psi = 2.0;
  // Pump speed per cycle drawn from [min_pump_speed, 1]: the inflation rate. Default 0.3.
  double min_pump_speed = 0.3;
  // The valve is pulsed (open for pulse_s, then held for a random delay in [0, max_hold_s]) so
  // the rate varies within a cycle and the arm gets time to settle. Defaults 0.05 s and 0.3 s.
  double pulse_s = 0.05;
  double max_hold_s = 0.3;
  // Record rate, Hz; 0 = the simulator's mocap rate. Default 0.
  double record_rate_hz = 0.0;
  // The other segments during a segment's cycles. 0: vented, each segment swept alone. > 0:
  // before each cycle every other segment's lift actuator is driven to a pressure drawn from
  // [0, others_max_psi] and held, so the swept segment carries the load of the other segments
  // in many poses, as in whole-arm use; those held samples are data of the other segments too.
  // Default 0.
  double others_max_psi = 0.0;
};

// A training sweep for the load models: each segment in turn (base first) sweeps its lift
// actuator through cycles of seeded random tops, bottoms, rates and hold delays while the other
// segments vent or, with others_max_psi, hold random pressures, so each segment meets many
// (pressure, curvature) pairs under its load. Records
// ArmSamples at the record rate; command_psi holds the cycle's current goal. Throws
// std::invalid_argument for bad options.
ArmLog training_sweep(ArmSimulator& sim, const TrainingSweepOptions& options, RandomStream stream);

struct ReplayOptions {
  // The arm is settled in the log's first readings and held in them this long before the log's
  // first sample, so that its readings and its mocap frame are fresh from the start, s.
  // Default 0.1.
  double lead_s = 0.1;
  // Empty: the log's readings drive the board-side pressures (below). Otherwise the pump and the
  // valves drive the arm: every control_period_s from the log's first sample on, the valves are
  // set to valves(the simulator's latest sample, the index of the latest recorded sample at or
  // before that time), a controller fed the log's commands, say; during the lead they hold.
  std::function<std::vector<ValveCommand>(const ArmSample&, std::size_t)> valves;
  double control_period_s = 0.01;  // > 0; default 0.01 (the board's 100 Hz)
};

struct LogReplay {
  // The simulated run, one sample at each of the recorded log's times, with the recorded stamps
  // and commands and the simulator's readings, curvatures and markers.
  ArmLog log;
  // Readings outside 0 .. the relief's full pressure (a vented line's noise about 0, or a rig's
  // sensor offset), moved to the nearer end before they drove the arm, and the farthest move.
  std::size_t clamped_readings = 0;
  double max_clamp_psi = 0.0;
};

// Replays a recorded log on the arm, from the arm settled at the log's first readings (the board
// and bladders at those pressures). With options.valves empty, the log's pressure readings drive
// it: every actuator's board-side pressure (ArmSimulator::regulate_pressures) follows the log's
// reading, linearly between its samples, and the tubes, bladders and arm respond as they would to
// the pump and valves; the comparison of a rig's log with its replay is then the simulator's error
// on that rig, apart from the pneumatics. With options.valves, the valves it returns drive the
// pump's air instead, and the comparison includes the board. What the simulator reads and fits
// is recorded at the log's times (to the nearest physics step). Afterwards every actuator is on
// its valve. Throws std::invalid_argument for an empty log, another configuration than the
// simulator's, samples of another actuator count, a negative lead or a control period that is
// not positive; what options.valves throws passes through.
LogReplay replay_log(ArmSimulator& sim, const ArmLog& recorded, const ReplayOptions& options = {});

struct CharacterisationOptions {
  // Pressure grid, psi, ascending from 0. Default 0, 1, ..., 12.
  std::vector<double> pressure_psi = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  // Strain grid of the blocked-force test, ascending. Default -0.30 to 0.50 in steps of 0.025.
  std::vector<double> strain = [] {
    std::vector<double> s;
    for (int i = -12; i <= 20; ++i) s.push_back(0.025 * i);
    return s;
  }();
  // The plate is held at each strain by a stiff position servo (N/m) and the force read once the
  // rig has settled (settle_s) as the mean over average_s. Defaults 2e5 N/m, 0.3 s, 0.05 s.
  double servo_stiffness_n_per_m = 2e5;
  double settle_s = 0.3;
  double average_s = 0.05;
  // Free-strain test: the plate is released at each pressure and the strain read after
  // free_settle_s. Default 3 s.
  double free_settle_s = 3.0;
  // Load-cell noise, N (standard deviation per reading, drawn from a stream seeded with
  // noise_seed; 0 = exact). Default 0.
  double load_cell_noise_n = 0.0;
  std::uint64_t noise_seed = 0;
  // Mass of the sliding plate and its carriage, kg. Default 0.2.
  double carriage_mass_kg = 0.2;
  // Physics step of the rig, s. Default 1e-3.
  double physics_dt_s = 1e-3;
};

// The simulated lab test of one nominal actuator in MuJoCo: the actuator (a tendon whose motor
// carries the actuator law at the tendon's strain, as in the arm) between a fixed plate and a
// plate on a slide joint. Blocked force: at each pressure and strain of the grids, the servo
// holds the plate and the table records the force the actuator exerts on it (what the servo's
// load cell reads). Free strain: with the plate released, the strain where it comes to rest at
// each pressure. The result's force_n is pressure x strain; free strains are returned through
// `free_strain` (one per pressure) when it is not null. Throws std::invalid_argument for bad
// grids (not ascending, pressures not starting at 0).
ActuatorCharacterisation characterise_actuator(const ArmSpec& spec,
                                               const CharacterisationOptions& options,
                                               std::vector<double>* free_strain = nullptr);

}  // namespace sb::sim
