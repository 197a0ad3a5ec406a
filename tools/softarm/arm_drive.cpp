#include "tools/softarm/arm_drive.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <stdexcept>

#include "core/error.hpp"

namespace sb::tools {

CurvatureLoop parse_curvature_loop(const std::string& name, const std::string& where) {
  if (name == "direct") return CurvatureLoop::kDirect;
  if (name == "cascade") return CurvatureLoop::kCascade;
  throw InputError(where + ": curvature loop '" + name + "'; expected direct or cascade");
}

namespace {

ArmDriveResult run_loop(sim::ArmSimulator& sim, const ArmDriveOptions& options,
                        const std::vector<double>& command_psi,
                        const std::function<std::vector<ValveCommand>(const ArmSample&)>& control) {
  if (!(options.control_rate_hz > 0.0) || !(options.duration_s >= 0.0)) {
    throw std::invalid_argument("arm drive: control_rate_hz must be > 0 and duration_s >= 0");
  }
  const double period_s = 1.0 / options.control_rate_hz;
  const long long ticks = std::llround(options.duration_s / period_s);
  const long long tail = std::max<long long>(1, std::llround(0.1 / period_s));
  sim.set_command_psi(command_psi);
  sim.set_pump_speed(options.pump_speed);
  std::vector<double> measured(static_cast<std::size_t>(sim.segment_count()), 0.0);
  long long measured_n = 0;
  for (long long k = 0; k < ticks; ++k) {
    const ArmSample s = sim.sample();
    if (k >= ticks - tail) {
      for (std::size_t seg = 0; seg < measured.size(); ++seg)
        measured[seg] += s.curvature_per_m[seg];
      ++measured_n;
    }
    sim.set_valves(control(s));
    sim.advance(period_s);
  }
  ArmDriveResult r;
  for (double& m : measured) m /= static_cast<double>(std::max<long long>(1, measured_n));
  r.measured_curvature_per_m = measured;
  r.curvature_per_m = sim.true_curvature_per_m();
  r.pressure_psi = sim.true_pressure_psi();
  r.tip_m = sim.tip_position_m();
  r.centre_line_m = sim.centre_line_m();
  r.max_commanded_psi =
      command_psi.empty() ? 0.0 : *std::max_element(command_psi.begin(), command_psi.end());
  return r;
}

}  // namespace

ArmDriveResult drive_to_pressures(sim::ArmSimulator& sim, const std::vector<double>& goal_psi,
                                  const ArmDriveOptions& options) {
  est::softarm::PressureLoop loop(options.pressure, options.pressure_loop);
  const double period_s = 1.0 / options.control_rate_hz;
  return run_loop(sim, options, goal_psi,
                  [&](const ArmSample& s) { return loop.step(goal_psi, s, period_s); });
}

ArmDriveResult drive_to_curvatures(sim::ArmSimulator& sim,
                                   const std::vector<double>& goal_curvature_per_m,
                                   const ArmDriveOptions& options,
                                   const std::vector<bool>& active) {
  // Recorded as the goal: the segment's curvature goal has no pressure; the safe limit is.
  const std::vector<double> none(static_cast<std::size_t>(sim.actuator_count()), 0.0);
  const std::size_t window = static_cast<std::size_t>(std::max(1, options.curvature_filter_ticks));
  std::deque<std::vector<double>> recent;
  const double period_s = 1.0 / options.control_rate_hz;
  est::softarm::CascadedCurvatureOptions cascade_options = options.cascade;
  cascade_options.pressure = options.pressure;
  cascade_options.loop = options.pressure_loop;
  est::softarm::CascadedCurvatureControl cascade(goal_curvature_per_m, cascade_options);
  const bool cascaded = options.curvature_loop == CurvatureLoop::kCascade;
  double max_goal_psi = 0.0;
  ArmDriveResult r = run_loop(sim, options, none, [&](const ArmSample& s) {
    recent.push_back(s.curvature_per_m);
    if (recent.size() > window) recent.pop_front();
    ArmSample filtered = s;
    for (std::size_t seg = 0; seg < filtered.curvature_per_m.size(); ++seg) {
      double sum = 0.0;
      for (const auto& k : recent) sum += k[seg];
      filtered.curvature_per_m[seg] = sum / static_cast<double>(recent.size());
    }
    std::vector<ValveCommand> v = cascaded ? cascade.step(filtered, period_s)
                                           : est::softarm::curvature_control(
                                                 goal_curvature_per_m, filtered, options.curvature);
    for (std::size_t seg = 0; seg < v.size() / 2; ++seg) {
      if (seg >= active.size() || active[seg]) {
        // The pressure goals handed to the valves: those of the driven segments.
        if (cascaded) {
          max_goal_psi = std::max(
              {max_goal_psi, cascade.goal_psi()[2 * seg], cascade.goal_psi()[2 * seg + 1]});
        }
        continue;
      }
      v[2 * seg] = ValveCommand::kVent;
      v[2 * seg + 1] = ValveCommand::kVent;
    }
    return v;
  });
  r.max_commanded_psi = std::max(r.max_commanded_psi, max_goal_psi);
  return r;
}

}  // namespace sb::tools
