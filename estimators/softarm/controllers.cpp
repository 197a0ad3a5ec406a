#include "estimators/softarm/controllers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace sb::est::softarm {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string range(const PressureControlOptions& o) {
  return num(o.min_pressure_psi) + " .. " + num(o.max_pressure_psi) + " psi";
}

void check_size(std::size_t got, std::size_t expected, const char* what, const char* of) {
  if (got != expected) {
    throw InputError(std::string(what) + ": " + std::to_string(got) + " " + of + ", expected " +
                     std::to_string(expected));
  }
}

// On/off decision for a signed error (goal - measured, along the actuator's direction).
ValveCommand on_off(double error, double deadband) {
  if (error > deadband) return ValveCommand::kInflate;
  if (error < -deadband) return ValveCommand::kVent;
  return ValveCommand::kHold;
}

}  // namespace

std::vector<ValveCommand> pressure_control(const std::vector<double>& goal_psi,
                                           const ArmSample& measured,
                                           const PressureControlOptions& options) {
  const char* what = "pressure control";
  if (!(options.deadband_psi > 0.0)) {
    throw InputError(std::string(what) + ": deadband " + num(options.deadband_psi) +
                     " psi; expected > 0");
  }
  check_size(measured.pressure_psi.size(), goal_psi.size(), what,
             "measured pressures for the pressure goals");
  if (goal_psi.size() % 2 != 0) {
    throw InputError(std::string(what) + ": " + std::to_string(goal_psi.size()) +
                     " pressure goals; expected two per segment");
  }
  for (std::size_t i = 0; i < goal_psi.size(); ++i) {
    const double g = goal_psi[i];
    if (!std::isfinite(g) || (g != 0.0 && g < options.min_pressure_psi) ||
        g > options.max_pressure_psi) {
      throw InputError(std::string(what) + ": goal " + num(g) + " psi of actuator " +
                       std::to_string(i) + " is outside the safe " + range(options));
    }
    if (!std::isfinite(measured.pressure_psi[i])) {
      throw InputError(std::string(what) + ": measured pressure of actuator " + std::to_string(i) +
                       " is not finite");
    }
  }
  for (std::size_t s = 0; s < goal_psi.size() / 2; ++s) {
    if (goal_psi[2 * s] > 0.0 && goal_psi[2 * s + 1] > 0.0) {
      throw InputError(std::string(what) + ": segment " + std::to_string(s) + " has goals " +
                       num(goal_psi[2 * s]) + " and " + num(goal_psi[2 * s + 1]) +
                       " psi on both actuators; only one actuator of a segment is pressurised");
    }
  }
  std::vector<ValveCommand> out(goal_psi.size(), ValveCommand::kVent);
  for (std::size_t i = 0; i < goal_psi.size(); ++i) {
    if (goal_psi[i] <= 0.0) continue;  // the unpressurised actuator: vented
    out[i] = on_off(goal_psi[i] - measured.pressure_psi[i], options.deadband_psi);
  }
  return out;
}

std::vector<ValveCommand> curvature_control(const std::vector<double>& goal_curvature_per_m,
                                            const ArmSample& measured,
                                            const CurvatureControlOptions& options) {
  const char* what = "curvature control";
  if (!(options.deadband_per_m > 0.0)) {
    throw InputError(std::string(what) + ": deadband " + num(options.deadband_per_m) +
                     " 1/m; expected > 0");
  }
  const std::size_t segments = goal_curvature_per_m.size();
  check_size(measured.curvature_per_m.size(), segments, what,
             "measured curvatures for the curvature goals");
  check_size(measured.pressure_psi.size(), 2 * segments, what,
             "measured pressures for two actuators a segment");
  std::vector<ValveCommand> out(2 * segments, ValveCommand::kVent);
  for (std::size_t s = 0; s < segments; ++s) {
    const double goal = goal_curvature_per_m[s];
    const double k = measured.curvature_per_m[s];
    if (!std::isfinite(goal)) {
      throw InputError(std::string(what) + ": goal of segment " + std::to_string(s) + " is " +
                       num(goal) + " 1/m; expected a finite curvature");
    }
    if (!std::isfinite(k)) {
      throw InputError(std::string(what) + ": measured curvature of segment " + std::to_string(s) +
                       " is not finite");
    }
    const double side = goal < 0.0 ? -1.0 : 1.0;
    const std::size_t a = 2 * s + (goal < 0.0 ? 1 : 0);
    const double p = measured.pressure_psi[a];
    if (!std::isfinite(p)) {
      throw InputError(std::string(what) + ": measured pressure of actuator " + std::to_string(a) +
                       " is not finite");
    }
    ValveCommand c = on_off(side * (goal - k), options.deadband_per_m);
    if (c == ValveCommand::kInflate && p >= options.max_pressure_psi) c = ValveCommand::kHold;
    out[a] = c;
  }
  return out;
}

CascadedCurvatureControl::CascadedCurvatureControl(std::vector<double> goal_curvature_per_m,
                                                   const CascadedCurvatureOptions& options)
    : goal_curvature_per_m_(std::move(goal_curvature_per_m)),
      options_(options),
      loop_(options.pressure, options.loop) {
  const char* what = "cascaded curvature control";
  if (!(options_.gain_psi_per_m_s > 0.0) || !std::isfinite(options_.gain_psi_per_m_s)) {
    throw InputError(std::string(what) + ": gain " + num(options_.gain_psi_per_m_s) +
                     " psi/(1/m s); expected > 0");
  }
  // The deadband is checked by loop_, constructed before this body.
  for (std::size_t s = 0; s < goal_curvature_per_m_.size(); ++s) {
    if (!std::isfinite(goal_curvature_per_m_[s])) {
      throw InputError(std::string(what) + ": goal of segment " + std::to_string(s) + " is " +
                       num(goal_curvature_per_m_[s]) + " 1/m; expected a finite curvature");
    }
  }
  if (!(options_.proportional_psi_per_m >= 0.0) ||
      !std::isfinite(options_.proportional_psi_per_m)) {
    throw InputError(std::string(what) + ": proportional gain " +
                     num(options_.proportional_psi_per_m) + " psi/(1/m); expected >= 0");
  }
  goal_psi_.assign(2 * goal_curvature_per_m_.size(), 0.0);
  integral_psi_.assign(goal_curvature_per_m_.size(), 0.0);
}

std::vector<ValveCommand> CascadedCurvatureControl::step(const ArmSample& measured, double dt_s) {
  const char* what = "cascaded curvature control";
  const std::size_t segments = goal_curvature_per_m_.size();
  check_size(measured.curvature_per_m.size(), segments, what,
             "measured curvatures for the curvature goals");
  check_size(measured.pressure_psi.size(), 2 * segments, what,
             "measured pressures for two actuators a segment");
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s)) {
    throw InputError(std::string(what) + ": time step " + num(dt_s) + " s; expected >= 0");
  }
  const PressureControlOptions& p = options_.pressure;
  for (std::size_t s = 0; s < segments; ++s) {
    const double goal = goal_curvature_per_m_[s];
    const double k = measured.curvature_per_m[s];
    if (!std::isfinite(k)) {
      throw InputError(std::string(what) + ": measured curvature of segment " + std::to_string(s) +
                       " is not finite");
    }
    // One signed pressure per segment: on the lift actuator 2s when positive, on 2s+1 when
    // negative. A goal the segment holds only with some lift (one that droops under the load,
    // kappa_goal < 0) is reached from above as from below.
    double& integral = integral_psi_[s];
    if (!started_) {
      for (std::size_t a = 2 * s; a < 2 * s + 2; ++a) {
        if (!std::isfinite(measured.pressure_psi[a])) {
          throw InputError(std::string(what) + ": measured pressure of actuator " +
                           std::to_string(a) + " is not finite");
        }
      }
      integral = measured.pressure_psi[2 * s] - measured.pressure_psi[2 * s + 1];
    }
    const double error = goal - k;
    const double max = p.max_pressure_psi;
    integral = std::clamp(integral + options_.gain_psi_per_m_s * error * dt_s, -max, max);
    const double u = std::clamp(integral + options_.proportional_psi_per_m * error, -max, max);
    goal_psi_[2 * s] = u > 0.0 ? std::max(u, p.min_pressure_psi) : 0.0;
    goal_psi_[2 * s + 1] = u < 0.0 ? std::max(-u, p.min_pressure_psi) : 0.0;
  }
  started_ = true;
  // The other actuator's goal is 0: the pressure loop vents it.
  return loop_.step(goal_psi_, measured, dt_s);
}

PressureLoop::PressureLoop(const PressureControlOptions& pressure,
                           const PressureLoopOptions& options)
    : pressure_(pressure), options_(options) {
  if (!(pressure_.deadband_psi > 0.0)) {
    throw InputError("pressure control: deadband " + num(pressure_.deadband_psi) +
                     " psi; expected > 0");
  }
  if (!(options_.settle_psi_per_s > 0.0) || !std::isfinite(options_.settle_psi_per_s)) {
    throw InputError("pressure control: settle rate " + num(options_.settle_psi_per_s) +
                     " psi/s; expected > 0");
  }
}

std::vector<ValveCommand> PressureLoop::step(const std::vector<double>& goal_psi,
                                             const ArmSample& measured, double dt_s) {
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s)) {
    throw InputError("pressure control: time step " + num(dt_s) + " s; expected >= 0");
  }
  std::vector<ValveCommand> out = pressure_control(goal_psi, measured, pressure_);
  if (!options_.settling) return out;
  if (!last_.empty()) {
    if (last_.size() != out.size()) {
      throw InputError("pressure control: " + std::to_string(out.size()) +
                       " pressure goals after " + std::to_string(last_.size()) +
                       " in the last sample");
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (goal_psi[i] <= 0.0) continue;  // the unpressurised actuator: vented
      const ValveCommand was = last_[i];
      if (was != ValveCommand::kHold) {
        // Flowing: keep on while the reading is on this side of the band, else hold.
        if (out[i] != was) out[i] = ValveCommand::kHold;
      } else if (std::abs(measured.pressure_psi[i] - last_psi_[i]) >
                 options_.settle_psi_per_s * dt_s) {
        out[i] = ValveCommand::kHold;  // still relaxing through the tube
      }
    }
  }
  last_ = out;
  last_psi_ = measured.pressure_psi;
  return out;
}

double clamp_goal_psi(double model_psi, const PressureControlOptions& options) {
  if (!std::isfinite(model_psi)) {
    throw InputError("pressure goal from a model is " + num(model_psi) +
                     " psi; expected a finite pressure");
  }
  return std::clamp(model_psi, options.min_pressure_psi, options.max_pressure_psi);
}

std::vector<double> segment_goals_to_actuator_psi(const std::vector<double>& signed_goal_psi,
                                                  const PressureControlOptions& options) {
  std::vector<double> out(2 * signed_goal_psi.size(), 0.0);
  for (std::size_t s = 0; s < signed_goal_psi.size(); ++s) {
    const double g = signed_goal_psi[s];
    const double m = std::abs(g);
    if (!std::isfinite(g) || (m != 0.0 && m < options.min_pressure_psi) ||
        m > options.max_pressure_psi) {
      throw InputError("segment " + std::to_string(s) + " pressure goal " + num(g) +
                       " psi: its magnitude is outside the safe " + range(options) +
                       " (the sign picks the actuator)");
    }
    out[2 * s + (g < 0.0 ? 1 : 0)] = m;
  }
  return out;
}

std::vector<double> model_goals_to_actuator_psi(const std::vector<double>& signed_model_psi,
                                                const PressureControlOptions& options) {
  std::vector<double> out(2 * signed_model_psi.size(), 0.0);
  for (std::size_t s = 0; s < signed_model_psi.size(); ++s) {
    const double u = signed_model_psi[s];
    if (!std::isfinite(u)) {
      throw InputError("model pressure of segment " + std::to_string(s) + " is " + num(u) +
                       " psi; expected a finite pressure");
    }
    out[2 * s + (u < 0.0 ? 1 : 0)] = clamp_goal_psi(std::abs(u), options);
  }
  return out;
}

}  // namespace sb::est::softarm
