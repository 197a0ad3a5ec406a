#include "sim/softarm/procedures.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sb::sim {

namespace {

ArmLog empty_log(const ArmSimulator& sim) {
  ArmLog log;
  log.configuration = sim.spec().configuration.name;
  log.segment_count = sim.segment_count();
  log.markers_per_plate = sim.spec().mocap.markers_per_plate();
  return log;
}

double record_period(const ArmSimulator& sim, double rate_hz) {
  return 1.0 / (rate_hz > 0.0 ? rate_hz : sim.options().mocap_rate_hz);
}

// True when actuator a's reading has moved by less than 0.01 psi over the last 0.25 s of the log
// and stands within 0.01 psi of `extreme`, the highest reading of the phase that began at
// phase_start_s (inflating) or its lowest (venting): the line has reached the relief or the
// atmosphere within the sensor's offset, so waiting longer for a threshold would not help. The
// reading must stand at the phase's extreme because a slower pump's line dips while the bladder
// draws the air the accumulator took first, and on its way up comes back level with where it
// stood 0.25 s before. The window stays within the phase.
bool stalled(const ArmLog& log, std::size_t a, double phase_start_s, double extreme) {
  constexpr double kWindow_s = 0.25;
  constexpr double kChange_psi = 0.01;
  const ArmSample& now = log.samples.back();
  const double p = now.pressure_psi[a];
  if (std::abs(p - extreme) >= kChange_psi) return false;
  for (auto it = log.samples.rbegin(); it != log.samples.rend(); ++it) {
    if (it->stamp_s < phase_start_s) return false;
    if (now.stamp_s - it->stamp_s >= kWindow_s) {
      return std::abs(p - it->pressure_psi[a]) < kChange_psi;
    }
  }
  return false;
}

}  // namespace

ArmLog calibration_sweep(ArmSimulator& sim, const SweepOptions& o) {
  if (!(o.top_psi > o.bottom_psi && o.bottom_psi >= 0.0) || o.lead_s < 0.0 || o.tail_s < 0.0 ||
      !(o.max_duration_s > 0.0) || !(o.pump_speed > 0.0 && o.pump_speed <= 1.0) ||
      o.record_rate_hz < 0.0) {
    throw std::invalid_argument("calibration_sweep: bad options");
  }
  const int actuators = sim.actuator_count();
  const double dt = record_period(sim, o.record_rate_hz);
  std::vector<ValveCommand> valves(static_cast<std::size_t>(actuators), ValveCommand::kVent);
  std::vector<double> goal(static_cast<std::size_t>(actuators), 0.0);
  sim.set_valves(valves);
  sim.set_command_psi(goal);
  sim.set_pump_speed(o.pump_speed);

  ArmLog log = empty_log(sim);
  const double start = sim.time_s();
  enum class Phase { kLead, kInflate, kVent, kTail } phase = Phase::kLead;
  double tail_start = 0.0;
  double phase_stamp_s = 0.0;  // the stamp of the phase's first sample
  double extreme = 0.0;        // the phase's highest reading (inflating) or lowest (venting)
  log.samples.push_back(sim.sample());
  while (sim.time_s() - start < o.max_duration_s) {
    const double t = sim.time_s() - start;
    const double reading = log.samples.back().pressure_psi[0];
    const double stamp = log.samples.back().stamp_s;
    extreme = phase == Phase::kInflate ? std::max(extreme, reading) : std::min(extreme, reading);
    if (phase == Phase::kLead && t >= o.lead_s) {
      phase = Phase::kInflate;
      phase_stamp_s = stamp;
      extreme = reading;
    } else if (phase == Phase::kInflate &&
               (reading >= o.top_psi || stalled(log, 0, phase_stamp_s, extreme))) {
      phase = Phase::kVent;
      phase_stamp_s = stamp;
      extreme = reading;
    } else if (phase == Phase::kVent &&
               (reading <= o.bottom_psi || stalled(log, 0, phase_stamp_s, extreme))) {
      phase = Phase::kTail;
      tail_start = t;
    } else if (phase == Phase::kTail && t >= tail_start + o.tail_s) {
      break;
    }
    valves[0] = phase == Phase::kInflate ? ValveCommand::kInflate : ValveCommand::kVent;
    goal[0] = phase == Phase::kInflate ? 12.0 : 0.0;
    sim.set_valves(valves);
    sim.set_command_psi(goal);
    sim.advance(dt);
    log.samples.push_back(sim.sample());
  }
  valves[0] = ValveCommand::kVent;
  sim.set_valves(valves);
  sim.set_pump_speed(1.0);
  return log;
}

LogReplay replay_log(ArmSimulator& sim, const ArmLog& recorded, const ReplayOptions& options) {
  if (recorded.samples.empty()) throw std::invalid_argument("replay_log: the log is empty");
  if (recorded.configuration != sim.spec().configuration.name) {
    throw std::invalid_argument("replay_log: a log of configuration " + recorded.configuration +
                                " on an arm of " + sim.spec().configuration.name);
  }
  if (!(options.lead_s >= 0.0)) throw std::invalid_argument("replay_log: negative lead");
  if (!(options.control_period_s > 0.0)) {
    throw std::invalid_argument("replay_log: the control period must be > 0 s");
  }
  const auto actuators = static_cast<std::size_t>(sim.actuator_count());
  for (const ArmSample& s : recorded.samples) {
    if (s.pressure_psi.size() != actuators) {
      throw std::invalid_argument(
          "replay_log: a sample with " + std::to_string(s.pressure_psi.size()) +
          " readings on an arm of " + std::to_string(actuators) + " actuators");
    }
  }
  LogReplay out;
  out.log = empty_log(sim);
  const double max_psi = sim.spec().pneumatics.relief_full_psi;
  // The readings as the source can hold them.
  std::vector<std::vector<double>> held(recorded.samples.size());
  for (std::size_t i = 0; i < held.size(); ++i) {
    held[i] = recorded.samples[i].pressure_psi;
    for (double& p : held[i]) {
      const double c = std::clamp(p, 0.0, max_psi);
      if (c != p) {
        ++out.clamped_readings;
        out.max_clamp_psi = std::max(out.max_clamp_psi, std::abs(c - p));
      }
      p = c;
    }
  }
  const bool by_valves = static_cast<bool>(options.valves);
  sim.regulate_pressures(held[0], true);
  sim.settle();
  if (by_valves) {
    // The board keeps the settled pressures on closed valves until the first decision.
    sim.regulate_pressures({});
    sim.set_valves(std::vector<ValveCommand>(actuators, ValveCommand::kHold));
  }
  sim.advance(options.lead_s);
  const double dt = sim.options().physics_dt_s;
  const double start = sim.time_s();
  const double t0 = recorded.samples[0].stamp_s;
  std::vector<double> psi(actuators);
  double next_decision = 0.0;
  for (std::size_t i = 0; i < held.size(); ++i) {
    const double t_i = recorded.samples[i].stamp_s - t0;
    while (sim.time_s() - start + 0.5 * dt <= t_i) {
      const double now = sim.time_s() - start;
      if (by_valves) {
        // Sample i - 1 is the latest recorded one at or before now.
        if (now + 0.5 * dt >= next_decision) {
          sim.set_valves(options.valves(sim.sample(), i - 1));
          next_decision += options.control_period_s;
        }
      } else {
        // The readings at the end of the next step, between samples i - 1 and i.
        const double t_prev = recorded.samples[i - 1].stamp_s - t0;
        const double w = std::clamp((now + dt - t_prev) / (t_i - t_prev), 0.0, 1.0);
        for (std::size_t a = 0; a < actuators; ++a)
          psi[a] = held[i - 1][a] + w * (held[i][a] - held[i - 1][a]);
        sim.regulate_pressures(psi);
      }
      sim.advance(dt);
    }
    ArmSample s = sim.sample();
    s.stamp_s = recorded.samples[i].stamp_s;
    s.command_psi = recorded.samples[i].command_psi;
    out.log.samples.push_back(std::move(s));
  }
  sim.regulate_pressures({});
  return out;
}

namespace {

void check_batch_options(const SweepBatchOptions& options) {
  if (!(options.pump_speed_min > 0.0 && options.pump_speed_min <= options.sweep.pump_speed) ||
      !(options.lead_jitter_s >= 0.0) || options.threads < 0) {
    throw std::invalid_argument("calibration_sweeps: bad batch options");
  }
}

}  // namespace

SweepOptions draw_sweep_options(const SweepBatchOptions& options, RandomStream& draws) {
  check_batch_options(options);
  SweepOptions o = options.sweep;
  o.pump_speed = draws.uniform(options.pump_speed_min, options.sweep.pump_speed);
  o.lead_s += draws.uniform(0.0, options.lead_jitter_s);
  return o;
}

std::vector<ArmLog> calibration_sweeps(const std::shared_ptr<const ArmModel>& arm,
                                       const ArmSimOptions& sim_options, int count,
                                       const SweepBatchOptions& options,
                                       const RandomStream& stream) {
  if (count < 0) throw std::invalid_argument("calibration_sweeps: count must be >= 0");
  check_batch_options(options);  // before any sweep runs
  std::vector<ArmLog> logs(static_cast<std::size_t>(count));
  const auto run = [&](int i) {
    RandomStream s = stream.substream("sweep/" + std::to_string(i));
    RandomStream draws = s.substream("procedure");
    const SweepOptions o = draw_sweep_options(options, draws);
    ArmSimulator sim(arm, sim_options, s.substream("sim"));
    logs[static_cast<std::size_t>(i)] = calibration_sweep(sim, o);
  };
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, count, 1), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i < r.end(); ++i) run(i);
    });
  });
  return logs;
}

ArmLog training_sweep(ArmSimulator& sim, const TrainingSweepOptions& o, RandomStream stream) {
  if (o.cycles_per_segment < 1 || !(o.min_top_psi > o.max_bottom_psi) || o.max_bottom_psi < 0.0 ||
      !(o.min_pump_speed > 0.0 && o.min_pump_speed <= 1.0) || !(o.pulse_s > 0.0) ||
      o.max_hold_s < 0.0 || o.record_rate_hz < 0.0 ||
      !(o.others_max_psi >= 0.0 && o.others_max_psi <= 12.0)) {
    throw std::invalid_argument("training_sweep: bad options");
  }
  // Reachable targets: the relief holds the line just under 12 psi, and a vented line reads
  // within the sensor's offset of 0.
  const double top_limit = 11.5;
  const double bottom_limit = 0.15;
  const int actuators = sim.actuator_count();
  const double dt = record_period(sim, o.record_rate_hz);
  std::vector<ValveCommand> valves(static_cast<std::size_t>(actuators), ValveCommand::kVent);
  std::vector<double> goal(static_cast<std::size_t>(actuators), 0.0);
  ArmLog log = empty_log(sim);
  sim.set_valves(valves);
  sim.set_command_psi(goal);
  log.samples.push_back(sim.sample());

  // Runs one valve at `actuator` towards `target` in pulses and random holds, recording.
  const auto drive = [&](int actuator, bool inflate, double target, double max_s) {
    const auto a = static_cast<std::size_t>(actuator);
    const double start = sim.time_s();
    const auto reached = [&] {
      const double p = log.samples.back().pressure_psi[a];
      return inflate ? p >= target : p <= target;
    };
    while (!reached() && sim.time_s() - start < max_s) {
      valves[a] = inflate ? ValveCommand::kInflate : ValveCommand::kVent;
      sim.set_valves(valves);
      const double pulse_end = sim.time_s() + o.pulse_s;
      while (sim.time_s() < pulse_end - 1e-9 && !reached()) {
        sim.advance(dt);
        log.samples.push_back(sim.sample());
      }
      valves[a] = ValveCommand::kHold;
      sim.set_valves(valves);
      const double hold_end = sim.time_s() + stream.uniform(0.0, o.max_hold_s);
      while (sim.time_s() < hold_end - 1e-9) {
        sim.advance(dt);
        log.samples.push_back(sim.sample());
      }
    }
  };
  // Drives every other segment's lift actuator to a random pressure and holds it there.
  const auto pose_others = [&](int swept) {
    for (int q = 0; q < sim.segment_count(); ++q) {
      if (q == swept) continue;
      const auto a = static_cast<std::size_t>(2 * q);
      const double target = std::min(top_limit, stream.uniform(0.0, o.others_max_psi));
      goal[a] = target;
      sim.set_command_psi(goal);
      const bool inflate = log.samples.back().pressure_psi[a] < target;
      drive(2 * q, inflate, inflate ? target : std::max(target, bottom_limit), 10.0);
      valves[a] = ValveCommand::kHold;
      sim.set_valves(valves);
    }
  };
  for (int s = 0; s < sim.segment_count(); ++s) {
    const int lift = 2 * s;
    for (int c = 0; c < o.cycles_per_segment; ++c) {
      if (o.others_max_psi > 0.0) pose_others(s);
      const double top = std::min(top_limit, stream.uniform(o.min_top_psi, 12.0));
      const double bottom = stream.uniform(0.0, o.max_bottom_psi);
      sim.set_pump_speed(stream.uniform(o.min_pump_speed, 1.0));
      goal[static_cast<std::size_t>(lift)] = top;
      sim.set_command_psi(goal);
      drive(lift, true, top, 10.0);
      goal[static_cast<std::size_t>(lift)] = bottom;
      sim.set_command_psi(goal);
      drive(lift, false, std::max(bottom, bottom_limit), 10.0);
    }
    if (o.others_max_psi <= 0.0) {  // else the next segment's cycles pose this one
      valves[static_cast<std::size_t>(lift)] = ValveCommand::kVent;
      goal[static_cast<std::size_t>(lift)] = 0.0;
      sim.set_valves(valves);
      sim.set_command_psi(goal);
    }
  }
  sim.set_pump_speed(1.0);
  return log;
}

}  // namespace sb::sim
