#include "tools/softarm/arm_models.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/actuator_table.hpp"
#include "estimators/softarm/actuator_curves.hpp"
#include "estimators/softarm/bracketed_root.hpp"

namespace sb::tools {

namespace {

const std::vector<std::pair<ArmMethod, std::string>>& method_table() {
  static const std::vector<std::pair<ArmMethod, std::string>> t = {
      {ArmMethod::kCurvatureControl, "curvature-control"},
      {ArmMethod::kQuasistatic, "quasistatic"},
      {ArmMethod::kQuasistaticLoad, "quasistatic+load"},
      {ArmMethod::kIndividualFit, "individual-fit"},
      {ArmMethod::kSurfaceFit, "surface-fit"},
      {ArmMethod::kQuasistaticPosedLoad, "quasistatic+posed-load"},
  };
  return t;
}

}  // namespace

std::string arm_method_name(ArmMethod m) {
  for (const auto& [k, n] : method_table())
    if (k == m) return n;
  return "?";
}

std::vector<std::string> arm_method_names() {
  std::vector<std::string> names;
  for (const auto& [k, n] : method_table()) names.push_back(n);
  return names;
}

ArmMethod parse_arm_method(const std::string& name, const std::string& where) {
  for (const auto& [k, n] : method_table())
    if (n == name) return k;
  std::string known;
  for (const auto& n : arm_method_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(where + ": unknown arm control method '" + name + "'; known: " + known);
}

SegmentPose segment_pose(const std::vector<double>& curvature_per_m, int segment) {
  SegmentPose p;
  const auto s = static_cast<std::size_t>(segment);
  for (std::size_t j = 0; j < s && j < curvature_per_m.size(); ++j)
    p.proximal_curvature_per_m += curvature_per_m[j];
  for (std::size_t j = s + 1; j < curvature_per_m.size(); ++j)
    p.distal_curvature_per_m.push_back(curvature_per_m[j]);
  return p;
}

bool pose_is_finite(const SegmentPose& pose) {
  if (!std::isfinite(pose.proximal_curvature_per_m)) return false;
  for (double k : pose.distal_curvature_per_m)
    if (!std::isfinite(k)) return false;
  return true;
}

std::vector<LoadTuple> load_tuples(const std::vector<ArmLog>& logs, const LoadTupleOptions& o) {
  if (!(o.min_psi >= 0.0) || !(o.steady_window_s >= 0.0) || !(o.steady_band_psi >= 0.0))
    throw std::invalid_argument("load_tuples: options must be >= 0");
  constexpr double kStampSlack_s = 1e-6;  // stamps are written with finite precision
  std::vector<LoadTuple> out;
  for (const ArmLog& log : logs) {
    if (log.configuration == kUnknownArmConfiguration) {
      throw InputError(
          "arm log of the unknown configuration: load data needs the configuration of the arm");
    }
    const ArmConfiguration c = parse_arm_configuration(log.configuration, "arm log");
    std::vector<std::string> states;
    for (int s = 0; s < c.segment_count(); ++s) states.push_back(arm_load_state(c, s));
    // Whether the reading of lift actuator a at sample i held still over the window before it.
    const auto steady = [&](std::size_t i, std::size_t a) {
      if (o.steady_window_s <= 0.0) return true;
      const double t = log.samples[i].stamp_s, u = log.samples[i].pressure_psi[a];
      for (std::size_t j = i; j-- > 0;) {
        const ArmSample& x = log.samples[j];
        if (std::fabs(x.pressure_psi[a] - u) > o.steady_band_psi) return false;
        if (t - x.stamp_s >= o.steady_window_s - kStampSlack_s) return true;
      }
      return false;  // the log starts inside the window
    };
    for (std::size_t i = 0; i < log.samples.size(); ++i) {
      const ArmSample& x = log.samples[i];
      for (int s = 0; s < c.segment_count(); ++s) {
        const auto a = static_cast<std::size_t>(2 * s);
        const double u = x.pressure_psi[a];
        const double k = x.curvature_per_m[static_cast<std::size_t>(s)];
        if (!(u > o.min_psi) || !std::isfinite(k) || !steady(i, a)) continue;
        out.push_back({c.segment_width_mm[static_cast<std::size_t>(s)],
                       states[static_cast<std::size_t>(s)], k, u,
                       segment_pose(x.curvature_per_m, s)});
      }
    }
  }
  return out;
}

double signed_qs_psi(const est::softarm::QuasistaticModel& qs, double curvature_per_m,
                     double width_m) {
  const double p = qs.pressure_psi(std::fabs(curvature_per_m), width_m);
  return curvature_per_m >= 0.0 ? p : -p;
}

double load_pressure_psi(const est::softarm::QuasistaticModel& qs, const LoadTuple& t) {
  return t.pressure_psi - signed_qs_psi(qs, t.curvature_per_m, t.width_mm * 1e-3);
}

est::softarm::QuasistaticModel read_quasistatic_model(const std::filesystem::path& table,
                                                      const std::string& what) {
  if (std::filesystem::is_directory(table)) {
    throw InputError::in_file(table.string(), "is a folder; expected " + what);
  }
  if (!std::filesystem::is_regular_file(table)) {
    throw InputError::in_file(table.string(), "no such file; expected " + what);
  }
  const ActuatorCharacterisation curves = io::read_actuator_table(table);
  try {
    return est::softarm::QuasistaticModel(est::softarm::ActuatorCurves(curves));
  } catch (const InputError& e) {
    throw InputError::in_file(table.string(), e.what());
  }
}

std::string load_network_file(est::LoadModelInputs inputs, int width_mm) {
  const bool posed = inputs == est::LoadModelInputs::kLoadStateAndPose;
  return (posed ? "arm_posed_load_" : "arm_load_") + std::to_string(width_mm) + "mm.pt";
}

std::string load_network_stream(est::LoadModelInputs inputs) {
  return inputs == est::LoadModelInputs::kLoadStateAndPose ? "softarm/posed-load" : "softarm/load";
}

est::LoadSample load_sample(const est::softarm::QuasistaticModel& qs, const LoadTuple& t) {
  return {t.load_state, t.curvature_per_m, load_pressure_psi(qs, t), t.pose};
}

double ArmModels::pressure_psi(ArmMethod method, int width_mm, const std::string& load_state,
                               double curvature_per_m, const SegmentPose& pose) const {
  if (!qs) throw InputError("arm models: the quasistatic model is missing");
  const double base = signed_qs_psi(*qs, curvature_per_m, width_mm * 1e-3);
  const std::string which = std::to_string(width_mm) + " mm segment, load state " + load_state;
  switch (method) {
    case ArmMethod::kQuasistatic:
      return base;
    case ArmMethod::kQuasistaticLoad: {
      const auto it = load.find(width_mm);
      if (it == load.end()) throw InputError("arm models: no load model for the " + which);
      return base + it->second.predict_psi(load_state, curvature_per_m);
    }
    case ArmMethod::kQuasistaticPosedLoad: {
      const auto it = posed_load.find(width_mm);
      if (it == posed_load.end())
        throw InputError("arm models: no posed load model for the " + which);
      const est::LoadSample q{load_state, curvature_per_m, 0.0, pose};
      return base + it->second.predict_psi(std::vector<est::LoadSample>{q}).front();
    }
    case ArmMethod::kIndividualFit: {
      const auto it = curves.find({width_mm, load_state});
      if (it == curves.end()) throw InputError("arm models: no curve fit for the " + which);
      return base + it->second(curvature_per_m);
    }
    case ArmMethod::kSurfaceFit: {
      const auto it = surfaces.find(width_mm);
      if (it == surfaces.end()) throw InputError("arm models: no surface fit for the " + which);
      return base + it->second(est::softarm::load_state_number(load_state), curvature_per_m);
    }
    case ArmMethod::kCurvatureControl:
      break;
  }
  throw InputError("arm models: curvature control has no pressure model");
}

std::vector<double> ArmModels::expected_curvatures_per_m(
    ArmMethod method, const ArmConfiguration& configuration,
    const std::vector<double>& goal_curvature_per_m, const std::vector<bool>& active) const {
  const auto n = static_cast<std::size_t>(configuration.segment_count());
  if (goal_curvature_per_m.size() != n || (!active.empty() && active.size() != n))
    throw std::invalid_argument("arm models: one goal and one active flag per segment");
  std::vector<double> k = goal_curvature_per_m;
  if (method != ArmMethod::kQuasistaticPosedLoad || !qs) return k;
  // A goal beyond the model's reach is one the segment stops short of, at best at the reach:
  // the pose that the other segments' networks read is no farther.
  for (std::size_t s = 0; s < n; ++s) {
    const double reach = qs->max_curvature_per_m(configuration.segment_width_mm[s] * 1e-3);
    k[s] = std::clamp(k[s], -reach, reach);
  }
  const auto vented = [&](std::size_t s) { return !active.empty() && !active[s]; };
  // A vented segment's resting curvature depends on the others' (through its pose) and theirs
  // on it; the coupling is weak, so a few Gauss-Seidel sweeps from straight settle it.
  constexpr int kMaxSweeps = 6;
  constexpr double kSettled_per_m = 1e-4;
  for (std::size_t s = 0; s < n; ++s)
    if (vented(s)) k[s] = 0.0;
  double change = 1.0;
  for (int sweep = 0; sweep < kMaxSweeps && change > kSettled_per_m; ++sweep) {
    change = 0.0;
    for (std::size_t s = 0; s < n; ++s) {
      if (!vented(s)) continue;
      const int width_mm = configuration.segment_width_mm[s];
      const std::string state = arm_load_state(configuration, static_cast<int>(s));
      // The pose around s leaves out s itself, so it is fixed during the search.
      const SegmentPose pose = segment_pose(k, static_cast<int>(s));
      const auto u = [&](double kappa) {
        return pressure_psi(method, width_mm, state, kappa, pose);
      };
      const double reach = qs->max_curvature_per_m(width_mm * 1e-3);
      const double rest =
          est::softarm::root_or_closest_end(u, -reach, reach, u(-reach), u(reach), {1e-6, 200});
      change = std::max(change, std::fabs(rest - k[s]));
      k[s] = rest;
    }
  }
  return k;
}

std::vector<double> ArmModels::segment_pressures_psi(
    ArmMethod method, const ArmConfiguration& configuration,
    const std::vector<double>& goal_curvature_per_m, const std::vector<bool>& active) const {
  const std::vector<double> pose =
      expected_curvatures_per_m(method, configuration, goal_curvature_per_m, active);
  std::vector<double> u(static_cast<std::size_t>(configuration.segment_count()), 0.0);
  for (int s = 0; s < configuration.segment_count(); ++s) {
    const auto i = static_cast<std::size_t>(s);
    if (!active.empty() && !active[i]) continue;
    u[i] = pressure_psi(method, configuration.segment_width_mm[i], arm_load_state(configuration, s),
                        goal_curvature_per_m[i], segment_pose(pose, s));
  }
  return u;
}

std::vector<double> ArmModels::actuator_goals_psi(ArmMethod method,
                                                  const ArmConfiguration& configuration,
                                                  const std::vector<double>& goal_curvature_per_m,
                                                  const est::softarm::PressureControlOptions& o,
                                                  const std::vector<bool>& active) const {
  return actuator_goals_from_pressures(
      segment_pressures_psi(method, configuration, goal_curvature_per_m, active), o, active);
}

std::vector<double> actuator_goals_from_pressures(const std::vector<double>& segment_pressure_psi,
                                                  const est::softarm::PressureControlOptions& o,
                                                  const std::vector<bool>& active) {
  std::vector<double> u = segment_pressure_psi;
  for (std::size_t i = 0; i < u.size() && !active.empty(); ++i) {
    if (!active[i]) u[i] = 0.0;
  }
  std::vector<double> goals = est::softarm::model_goals_to_actuator_psi(u, o);
  for (std::size_t i = 0; i < u.size() && !active.empty(); ++i) {
    if (!active[i]) goals[2 * i] = goals[2 * i + 1] = 0.0;
  }
  return goals;
}

void fit_polynomial_baselines(const std::vector<LoadTuple>& tuples, ArmModels& models, int order) {
  if (!models.qs) throw InputError("arm models: the quasistatic model is missing");
  struct Data {
    std::vector<double> s, k, dp;
  };
  std::map<std::pair<int, std::string>, Data> by_state;
  std::map<int, Data> by_width;
  for (const LoadTuple& t : tuples) {
    const double dp = load_pressure_psi(*models.qs, t);
    Data& a = by_state[{t.width_mm, t.load_state}];
    a.k.push_back(t.curvature_per_m);
    a.dp.push_back(dp);
    Data& b = by_width[t.width_mm];
    b.s.push_back(est::softarm::load_state_number(t.load_state));
    b.k.push_back(t.curvature_per_m);
    b.dp.push_back(dp);
  }
  for (const auto& [key, d] : by_state)
    models.curves[key] = est::softarm::PolynomialCurve::fit(d.k, d.dp, order);
  for (const auto& [w, d] : by_width)
    models.surfaces[w] = est::softarm::PolynomialSurface::fit(d.s, d.k, d.dp, order);
}

}  // namespace sb::tools
