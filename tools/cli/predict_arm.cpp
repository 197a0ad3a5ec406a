#include "tools/cli/predict_arm.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/io/arm_log.hpp"
#include "core/io/csv.hpp"
#include "core/io/parse_util.hpp"
#include "core/metrics/classification.hpp"
#include "core/types/arm_configuration.hpp"
#include "estimators/softarm/config_classifier.hpp"
#include "estimators/softarm/controllers.hpp"
#include "estimators/softarm/load_model.hpp"
#include "estimators/softarm/quasistatic.hpp"
#include "estimators/softarm/sweep_features.hpp"
#include "tools/cli/train_common.hpp"
#include "tools/softarm/arm_models.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

namespace {

// The files named, and the *.csv files under the folders named (recursively, sorted).
std::vector<fs::path> log_files(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const std::string& a : args) {
    const fs::path p = a;
    if (fs::is_directory(p)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::recursive_directory_iterator(p)) {
        if (e.is_regular_file() && e.path().extension() == ".csv") found.push_back(e.path());
      }
      if (found.empty()) {
        throw InputError::in_file(p.string(), "holds no .csv arm logs (docs/arm-log.md)");
      }
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::exists(p)) {
      out.push_back(p);
    } else {
      throw InputError::in_file(p.string(), "no such file or folder; expected an arm log (.csv)");
    }
  }
  if (out.empty()) throw UsageError("predict arm-configuration needs arm logs");
  return out;
}

std::string fixed(double x, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, x);
  return buf;
}

std::string signed_fixed(double x, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%+.*f", digits, x);
  return buf;
}

ArmMethod parse_pressure_method(const std::string& name) {
  const ArmMethod m = parse_arm_method(name, "--method");
  if (m != ArmMethod::kQuasistatic && m != ArmMethod::kQuasistaticLoad &&
      m != ArmMethod::kQuasistaticPosedLoad) {
    throw UsageError("--method " + name +
                     ": expected quasistatic, quasistatic+load or quasistatic+posed-load (the "
                     "methods that need no motion capture and no fitted curves)");
  }
  return m;
}

// The load network of `width_mm` from DIR, checked against what the goals ask of it.
est::LoadModel read_load_network(const fs::path& dir, est::LoadModelInputs inputs, int width_mm,
                                 const std::string& load_state) {
  const fs::path file = dir / load_network_file(inputs, width_mm);
  if (!fs::is_regular_file(file)) {
    throw InputError::in_file(
        file.string(), "no such file; expected the load network of the " +
                           std::to_string(width_mm) + " mm segments (statebench train arm-load" +
                           (inputs == est::LoadModelInputs::kLoadStateAndPose ? " --posed" : "") +
                           " writes it)");
  }
  est::LoadModel m = est::LoadModel::load(file.string());
  if (m.width_mm() != width_mm) {
    throw InputError::in_file(file.string(), "a network of the " + std::to_string(m.width_mm()) +
                                                 " mm segments; expected one of the " +
                                                 std::to_string(width_mm) + " mm segments");
  }
  if (m.architecture().inputs != inputs) {
    throw InputError::in_file(
        file.string(), "its network reads " + est::load_model_inputs_name(m.architecture().inputs) +
                           ", not " + est::load_model_inputs_name(inputs));
  }
  m.load_state_index(load_state);  // its error names the file
  return m;
}

// One goal: a curvature per segment, and where it came from (for messages).
struct Goal {
  std::vector<double> curvature_per_m;
  std::string where;
};

// --curvatures K0,K1,...: every item a decimal number (nan and inf are read, to be refused with
// the segment named), none empty.
std::vector<double> parse_curvatures(const std::string& text) {
  std::vector<io::detail::Token> items;
  io::detail::split_delimited(text, ',', items);
  std::vector<double> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    double v = 0.0;
    if (!io::detail::parse_double(items[i].text, v)) {
      throw UsageError(
          "--curvatures " + io::detail::quoted(text) + ": item " + std::to_string(i + 1) + " " +
          (items[i].text.empty() ? "is empty"
                                 : io::detail::quoted(items[i].text) + " is not a decimal number") +
          "; expected one curvature (1/m) a segment, base first, comma-separated");
    }
    out.push_back(v);
  }
  return out;
}

// A goals file of `config`: a curvature_per_m_<s> column for each of its segments and none beyond
// them (a goals file of an arm with more segments is another arm's).
std::vector<Goal> read_goals(const fs::path& file, const ArmConfiguration& config) {
  const int segments = config.segment_count();
  const io::CsvTable t = io::read_csv(file);
  const std::string prefix = "curvature_per_m_";
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    if (h.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string index = h.substr(prefix.size());
    std::uint64_t s = 0;
    if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos ||
        !io::detail::parse_uint64(index, s) || s >= static_cast<std::uint64_t>(segments)) {
      throw InputError::at_line(
          file.string(), t.header_line, c + 1,
          "column " + io::detail::quoted(h) + " is no segment of --configuration " + config.name +
              " (curvature_per_m_0 .. curvature_per_m_" + std::to_string(segments - 1) +
              "); are these the goals of another arm?");
    }
  }
  std::vector<std::size_t> cols;
  for (int s = 0; s < segments; ++s)
    cols.push_back(t.column("curvature_per_m_" + std::to_string(s)));  // refuses a name twice
  if (t.row_count() == 0) {
    throw InputError::at_line(file.string(), t.header_line, 1,
                              "a header and no goals; expected a row per goal");
  }
  std::vector<Goal> goals;
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    Goal g;
    g.where = file.string() + ":" + std::to_string(t.row_lines[r]);
    for (std::size_t c : cols) g.curvature_per_m.push_back(t.number(r, c));
    goals.push_back(std::move(g));
  }
  return goals;
}

// One goal's pressure per segment (u, signed: a negative one goes to the opposite actuator) and
// actuator commands.
struct GoalPressures {
  std::vector<double> u_psi;
  std::vector<double> commands_psi;
};

// ArmModels::actuator_goals_psi in two steps, to show each segment's pressure. A segment whose
// models give no finite pressure, and every InputError of the models, is named with the goal's
// file and line (or --curvatures).
GoalPressures goal_pressures(const ArmModels& models, ArmMethod method, const std::string& name,
                             const ArmConfiguration& config, const Goal& g,
                             const est::softarm::PressureControlOptions& range) {
  GoalPressures p;
  try {
    p.u_psi = models.segment_pressures_psi(method, config, g.curvature_per_m);
  } catch (const InputError& e) {
    throw InputError(g.where + ": " + e.what());
  }
  for (std::size_t s = 0; s < p.u_psi.size(); ++s) {
    if (!std::isfinite(p.u_psi[s])) {
      throw InputError(g.where + ": segment " + std::to_string(s) + " (" +
                       std::to_string(config.segment_width_mm[s]) + " mm, curvature " +
                       io::detail::to_text(g.curvature_per_m[s]) + " 1/m): " + name + " gives " +
                       io::detail::to_text(p.u_psi[s]) +
                       " psi; expected a finite pressure (is the goal far outside what the "
                       "networks were trained on?)");
    }
  }
  try {
    p.commands_psi = actuator_goals_from_pressures(p.u_psi, range);
  } catch (const InputError& e) {
    throw InputError(g.where + ": " + e.what());
  }
  return p;
}

// A calibration sweep ramps the base's lift actuator to the relief and vents it while every other
// actuator stays vented (sim::calibration_sweep, the seed's single-shot calibration). The
// classifier knows nothing else, so a log that is something else is named: its prediction means
// little.
void warn_unless_calibration_sweep(const ArmLog& log, const fs::path& file) {
  constexpr double kRampedToPsi = 10.0;  // the relief is at 12 psi
  constexpr double kVentedBelowPsi = 1.0;
  double base = 0.0, others = 0.0;
  for (const ArmSample& s : log.samples) {
    base = std::max(base, s.pressure_psi[0]);
    for (std::size_t i = 1; i < s.pressure_psi.size(); ++i)
      others = std::max(others, s.pressure_psi[i]);
  }
  if (base < kRampedToPsi) {
    spdlog::warn(
        "{}: the base's lift actuator peaks at {:.2f} psi; a calibration sweep ramps it to the "
        "relief (12 psi), so this prediction means little",
        file.string(), base);
  } else if (others > kVentedBelowPsi) {
    spdlog::warn(
        "{}: another actuator reaches {:.2f} psi; in a calibration sweep only the base's lift "
        "actuator is pressurised, so this prediction means little",
        file.string(), others);
  }
}

}  // namespace

int predict_arm_configuration_command(const PredictArmConfigurationArgs& a) {
  if (!a.out.empty()) check_output_file(a.out, "--out " + a.out, a.force);
  const est::ConfigClassifier clf = est::ConfigClassifier::load(a.weights);
  const std::vector<fs::path> files = log_files(a.logs);
  if (!a.out.empty()) {
    refuse_input_as_output(a.out, "--out " + a.out, {a.weights}, "the --weights file");
    refuse_input_as_output(a.out, "--out " + a.out, files, "an arm log");
  }
  const std::vector<std::string>& classes = clf.class_names();

  std::vector<est::SweepSequence> sweeps;
  std::vector<std::string> logged;
  for (const fs::path& f : files) {
    const ArmLog log = io::read_arm_log(f);
    warn_unless_calibration_sweep(log, f);
    sweeps.push_back(est::sweep_features(log, clf.features(), f.string()));
    logged.push_back(log.configuration);
  }
  const std::vector<est::ConfigPrediction> predictions = clf.predict(sweeps);

  std::string names;
  for (const auto& c : classes) names += (names.empty() ? "" : ", ") + c;
  std::printf("%s: classes %s\n", a.weights.c_str(), names.c_str());
  std::size_t width = 3;
  for (const auto& f : files) width = std::max(width, f.string().size());
  std::printf("  %-*s  %-10s", static_cast<int>(width), "log", "predicted");
  for (const auto& c : classes) std::printf("  %11s", ("p " + c).c_str());
  std::printf("  %s\n", "logged");
  std::size_t labelled = 0, right = 0;
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const est::ConfigPrediction& p = predictions[i];
    const bool known = std::find(classes.begin(), classes.end(), logged[i]) != classes.end();
    labelled += known ? 1 : 0;
    right += known && logged[i] == p.configuration ? 1 : 0;
    std::printf("  %-*s  %-10s", static_cast<int>(width), files[i].string().c_str(),
                p.configuration.c_str());
    for (double x : p.probabilities) std::printf("  %11s", fixed(x, 4).c_str());
    std::printf("  %s%s\n", logged[i].c_str(),
                logged[i] == kUnknownArmConfiguration ? ""
                : !known                              ? " (not a class)"
                : logged[i] == p.configuration        ? ""
                                                      : " (differs)");
    std::vector<std::string> row{files[i].string(), logged[i], p.configuration};
    for (double x : p.probabilities) row.push_back(io::detail::to_text(x));
    rows.push_back(std::move(row));
  }
  if (labelled > 0) {
    std::printf("%zu of the %zu logs of a known configuration are classified as it\n", right,
                labelled);
    // Experiment 1's scores over those logs: precision and recall per configuration.
    std::vector<int> truth, predicted;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const auto it = std::find(classes.begin(), classes.end(), logged[i]);
      if (it == classes.end()) continue;
      truth.push_back(static_cast<int>(it - classes.begin()));
      predicted.push_back(predictions[i].class_index);
    }
    const auto scores = metrics::class_scores(
        metrics::confusion_matrix(truth, predicted, static_cast<int>(classes.size())));
    std::printf("  %-14s %10s %10s %6s\n", "configuration", "precision", "recall", "logs");
    for (std::size_t k = 0; k < classes.size(); ++k) {
      std::printf("  %-14s %10s %10s %6zu\n", classes[k].c_str(),
                  percent(scores[k].precision).c_str(), percent(scores[k].recall).c_str(),
                  scores[k].support);
    }
  } else {
    std::printf("no log names one of the classifier's configurations\n");
  }
  if (!a.out.empty()) {
    std::vector<std::string> header{"log", "logged", "predicted"};
    for (const auto& c : classes) header.push_back("p_" + c);
    io::write_csv(a.out, header, rows);
    std::printf("predictions: %s\n", a.out.c_str());
  }
  std::fflush(stdout);
  return 0;
}

int predict_arm_pressures_command(const PredictArmPressuresArgs& a) {
  if (!a.out.empty()) check_output_file(a.out, "--out " + a.out, a.force);
  const ArmMethod method = parse_pressure_method(a.method);
  const bool loaded = method != ArmMethod::kQuasistatic;
  if (loaded && a.load_dir.empty()) {
    throw UsageError("--method " + a.method +
                     " needs --load-dir, the folder of the load networks (the shipped ones are "
                     "in models/weights)");
  }
  if (!loaded && !a.load_dir.empty()) {
    throw UsageError("--load-dir is read only by the load methods, not by --method quasistatic");
  }
  if (a.curvatures.empty() == a.goals_file.empty()) {
    throw UsageError("give the goal as --curvatures K0,K1,... or the goals as --goals FILE.csv");
  }
  if (!(a.max_psi > 0.0 && a.max_psi <= 12.0)) {
    throw UsageError("--max-psi " + io::detail::to_text(a.max_psi) +
                     ": expected a pressure in (0, 12] psi, the valves' range");
  }
  const ArmConfiguration config = parse_arm_configuration(a.configuration, "--configuration");
  const int segments = config.segment_count();

  std::vector<Goal> goals;
  if (!a.curvatures.empty()) {
    const std::vector<double> curvatures = parse_curvatures(a.curvatures);
    if (static_cast<int>(curvatures.size()) != segments) {
      throw UsageError("--curvatures: " + std::to_string(curvatures.size()) + " values for the " +
                       std::to_string(segments) + " segments of " + config.name +
                       "; expected one curvature (1/m) a segment, base first");
    }
    goals.push_back({curvatures, "--curvatures"});
  } else {
    goals = read_goals(a.goals_file, config);
  }
  for (const Goal& g : goals) {
    for (int s = 0; s < segments; ++s) {
      const double k = g.curvature_per_m[static_cast<std::size_t>(s)];
      if (!std::isfinite(k)) {
        throw InputError(g.where + ": segment " + std::to_string(s) + ": curvature " +
                         io::detail::to_text(k) + "; expected a finite number (1/m)");
      }
    }
  }

  ArmModels models;
  models.qs.emplace(read_quasistatic_model(a.actuators, "an actuator table (docs/arm-log.md)"));
  const est::LoadModelInputs inputs = method == ArmMethod::kQuasistaticPosedLoad
                                          ? est::LoadModelInputs::kLoadStateAndPose
                                          : est::LoadModelInputs::kLoadState;
  std::vector<fs::path> networks;
  if (loaded) {
    if (!fs::is_directory(a.load_dir)) {
      throw InputError::in_file(
          a.load_dir, std::string(fs::exists(a.load_dir) ? "is not a folder" : "no such folder") +
                          "; expected --load-dir to name the folder of the load networks "
                          "(statebench train arm-load writes them)");
    }
    auto& into =
        inputs == est::LoadModelInputs::kLoadStateAndPose ? models.posed_load : models.load;
    for (int s = 0; s < segments; ++s) {
      const int w = config.segment_width_mm[static_cast<std::size_t>(s)];
      if (into.count(w) > 0) continue;
      into.emplace(w, read_load_network(a.load_dir, inputs, w, arm_load_state(config, s)));
      networks.push_back(fs::path(a.load_dir) / load_network_file(inputs, w));
    }
  }
  if (!a.out.empty()) {
    const std::string out = "--out " + a.out;
    refuse_input_as_output(a.out, out, {a.actuators}, "the --actuators table");
    if (!a.goals_file.empty())
      refuse_input_as_output(a.out, out, {a.goals_file}, "the --goals file");
    refuse_input_as_output(a.out, out, networks, "a load network of --load-dir");
  }

  est::softarm::PressureControlOptions range;
  range.max_pressure_psi = a.max_psi;
  // Every goal is answered before any is printed: a goal the models cannot answer stops the
  // command with nothing shown or written.
  std::vector<GoalPressures> answers;
  for (const Goal& g : goals) {
    answers.push_back(goal_pressures(models, method, a.method, config, g, range));
  }
  std::printf("%s, %s, actuators %s%s%s\n", config.name.c_str(), a.method.c_str(),
              a.actuators.c_str(), loaded ? ", load networks " : "",
              loaded ? a.load_dir.c_str() : "");
  std::vector<std::string> header{"goal"};
  for (int s = 0; s < segments; ++s) header.push_back("curvature_per_m_" + std::to_string(s));
  for (int s = 0; s < segments; ++s) header.push_back("quasistatic_psi_" + std::to_string(s));
  for (int s = 0; s < segments; ++s) header.push_back("load_psi_" + std::to_string(s));
  for (int i = 0; i < 2 * segments; ++i) header.push_back("command_psi_" + std::to_string(i));
  std::vector<std::vector<std::string>> rows;
  std::size_t clamped = 0;
  for (std::size_t gi = 0; gi < goals.size(); ++gi) {
    const Goal& g = goals[gi];
    const std::vector<double>& u_psi = answers[gi].u_psi;
    const std::vector<double>& commands = answers[gi].commands_psi;
    std::printf("goal %zu (%s)\n", gi, g.where.c_str());
    std::printf("  %-8s %-6s %-10s %12s %10s %12s %9s %14s\n", "segment", "width", "load state",
                "kappa (1/m)", "P_qs (psi)", "P_load (psi)", "actuator", "command (psi)");
    std::vector<std::string> row{std::to_string(gi)};
    std::vector<std::string> qs_col, load_col;
    for (int s = 0; s < segments; ++s) {
      const auto i = static_cast<std::size_t>(s);
      const int w = config.segment_width_mm[i];
      const std::string state = arm_load_state(config, s);
      const double k = g.curvature_per_m[i];
      const double u = u_psi[i];
      const double qs = signed_qs_psi(*models.qs, k, config.width_m(s));
      const std::size_t act = static_cast<std::size_t>(2 * s + (u >= 0.0 ? 0 : 1));
      // Beyond the quasistatic model's reach its pressure stops at 12 psi (the actuator table's
      // range), so a goal there is clamped even where u itself is not above max_psi.
      const double reach = models.qs->max_curvature_per_m(config.width_m(s));
      const bool beyond = std::fabs(k) > reach;
      const bool clamp = beyond || std::fabs(u) > a.max_psi;
      if (beyond) {
        ++clamped;
        spdlog::warn(
            "{}: segment {} ({} mm): {} 1/m is beyond what 12 psi bends an unloaded segment to "
            "({:.3f} 1/m); commanded {:.3f} psi",
            g.where, s, w, io::detail::to_text(k), reach, commands[act]);
      } else if (clamp) {
        ++clamped;
        spdlog::warn(
            "{}: segment {} ({} mm) needs {:.2f} psi for {} 1/m by {}; commanded {} psi, the "
            "most the actuators take",
            g.where, s, w, std::fabs(u), io::detail::to_text(k), a.method,
            io::detail::to_text(a.max_psi));
      }
      std::printf("  %-8d %-6s %-10s %12s %10s %12s %9s %14s%s\n", s,
                  (std::to_string(w) + " mm").c_str(), state.c_str(), fixed(k, 3).c_str(),
                  signed_fixed(qs, 3).c_str(), loaded ? signed_fixed(u - qs, 3).c_str() : "-",
                  (std::to_string(act) + (u >= 0.0 ? " lift" : " down")).c_str(),
                  fixed(commands[act], 3).c_str(), clamp ? "  (clamped)" : "");
      row.push_back(io::detail::to_text(k));
      qs_col.push_back(io::detail::to_text(qs));
      load_col.push_back(io::detail::to_text(u - qs));
    }
    std::string line;
    for (double c : commands) line += (line.empty() ? "" : " ") + fixed(c, 3);
    std::printf("  commands (psi, actuators 0..%d): %s\n", 2 * segments - 1, line.c_str());
    row.insert(row.end(), qs_col.begin(), qs_col.end());
    row.insert(row.end(), load_col.begin(), load_col.end());
    for (double c : commands) row.push_back(io::detail::to_text(c));
    rows.push_back(std::move(row));
  }
  if (clamped > 0) {
    std::printf("%zu segment goal(s) out of reach were clamped to the actuators' range\n", clamped);
  }
  if (!a.out.empty()) {
    io::write_csv(a.out, header, rows);
    std::printf("commands: %s\n", a.out.c_str());
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace sb::tools
