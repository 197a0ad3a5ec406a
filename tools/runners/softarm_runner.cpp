#include "tools/runners/softarm_runner.hpp"

#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/io/parse_util.hpp"
#include "tools/softarm/arm_experiments.hpp"

namespace sb::tools {

void SoftarmRunner::add_schema(scenario::Section& top) const {
  scenario::Section& a = top.add_section("softarm", "staged soft-arm experiments");
  a.add_choice(
      "experiment", {"classification", "load-model", "end-effector", "replay"}, "end-effector",
      "classification: Experiment 1; load-model: Experiment 2; end-effector: "
      "Experiment 3 (calibrate, classify, drive whole arms); replay: recorded arm logs "
      "(replay.logs) driven into the simulated arms by their pressure readings or commands");
  add_arm_lab_schema(a);
  add_arm_experiment_schema(a);
}

namespace {

// The place to name for a check of two keys: the one the scenario gives (a default has no line).
const scenario::Value& given(const scenario::Value& first, const scenario::Value& second) {
  return first.origin().line > 0 || second.origin().line == 0 ? first : second;
}

// Rates and times that no run can use, refused before the arms are built.
void check_clocks(const scenario::Value& a) {
  const scenario::Value& s = a.at("simulation");
  const scenario::Value& dt = s.at("physics_dt_s");
  const scenario::Value& mocap = s.at("mocap_rate_hz");
  // Each motion-capture frame is taken on the physics step nearest its time, and each row of a
  // log is a frame of its own, so frames cannot come faster than the steps.
  if (mocap.as_double() * dt.as_double() > 1.0 + 1e-9) {
    throw scenario::error_at(
        given(mocap, dt),
        "softarm.simulation.mocap_rate_hz (" + mocap.text() +
            " hz) is faster than the physics steps of softarm.simulation.physics_dt_s (" +
            dt.text() + " s, " + io::detail::to_text(1.0 / dt.as_double()) +
            " hz); each motion-capture frame needs a step of its own");
  }
  const scenario::Value& c = a.at("control");
  const scenario::Value& rate = c.at("rate_hz");
  const scenario::Value& duration = c.at("duration_s");
  if (duration.as_double() * rate.as_double() < 1.0) {
    throw scenario::error_at(
        given(duration, rate),
        "softarm.control.duration_s (" + duration.text() +
            " s) is shorter than one valve decision of softarm.control.rate_hz (" + rate.text() +
            " hz); a drive needs at least one");
  }
}

}  // namespace

void SoftarmRunner::check(const scenario::Value& resolved) const {
  const scenario::Value& a = resolved.at("softarm");
  check_clocks(a);
  // Loads every configuration's spec: a bad configuration or spec file stops validation.
  const ArmLab lab = make_arm_lab(a, RandomStream(0));
  const std::string experiment = a.at("experiment").as_string();
  if (experiment == "classification" && a.at("classification").at("weights").as_string().empty() &&
      a.at("classification").at("classifiers").items().empty()) {
    throw scenario::error_at(a.at("classification").at("classifiers"),
                             "the classification experiment needs a classifier to train in "
                             "classification.classifiers, or classification.weights");
  }
  for (const auto& [section, name] :
       {std::pair<std::string, std::string>{"load_model", "load-model"},
        {"end_effector", "end-effector"}}) {
    const scenario::Value& methods = a.at(section).at("methods");
    if (experiment == name && methods.items().empty()) {
      throw scenario::error_at(
          methods,
          "the " + name + " experiment needs at least one method in " + section + ".methods");
    }
  }
  if (experiment == "replay" && a.at("replay").at("logs").as_string().empty()) {
    const auto& o = a.at("experiment").origin();
    throw InputError::at_line(o.file, o.line, o.column,
                              "the replay experiment needs replay.logs, a folder of "
                              "<configuration>/*.csv arm logs");
  }
  if (experiment == "end-effector" && a.at("classification").at("weights").as_string().empty() &&
      a.at("classification").at("classifiers").items().empty()) {
    const auto& o = a.at("classification").origin();
    throw InputError::at_line(o.file, o.line, o.column,
                              "the end-effector experiment needs classification.weights or a "
                              "classifier to train");
  }
  // Recorded logs are read, with the run's checks, so that validate finds what the run would.
  if (experiment == "replay") read_replay_logs(lab, a.at("replay"));
  const std::string logs = a.at("classification").at("logs").as_string();
  if (experiment == "classification" && !logs.empty()) {
    std::vector<std::string> names;
    for (const auto& cfg : lab.configurations) names.push_back(cfg.name);
    listed_configurations(
        read_arm_log_folders(logs, "<configuration>/*.csv calibration sweeps (docs/arm-log.md)"),
        logs, names);
  }
  const scenario::Value& e = a.at("end_effector");
  if (e.at("goal_poses").as_string() == "held-pressures" &&
      !(e.at("goal_min_psi").as_double() < e.at("goal_max_psi").as_double())) {
    const auto& o = e.at("goal_min_psi").origin();
    throw InputError::at_line(o.file, o.line, o.column,
                              "end_effector.goal_min_psi must be below goal_max_psi");
  }
}

namespace {

// The classifier a run uses or trains must serve its configurations; checked before anything is
// simulated. Not part of check(): `statebench generate` reads the same scenario and trains
// nothing.
void check_classifier(const ArmLab& lab, const scenario::Value& a) {
  const std::string experiment = a.at("experiment").as_string();
  if (experiment == "load-model" || experiment == "replay") return;
  const scenario::Value& c = a.at("classification");
  std::vector<std::string> names;
  for (const auto& cfg : lab.configurations) names.push_back(cfg.name);
  if (!c.at("weights").as_string().empty()) {
    read_scenario_classifier(c, names);
  } else if (names.size() < 2 && !c.at("classifiers").items().empty()) {
    const auto& o = a.at("configurations").origin();
    throw InputError::at_line(o.file, o.line, o.column,
                              "a configuration classifier tells configurations apart and needs "
                              "at least two in softarm.configurations to train; give "
                              "classification.weights to use a trained one");
  }
}

}  // namespace

void SoftarmRunner::run(RunContext& ctx) const {
  const scenario::Value& a = ctx.scenario.at("softarm");
  const ArmLab lab = make_arm_lab(a, ctx.rng);
  check_classifier(lab, a);
  record_built_segments(lab, ctx);
  const std::string experiment = a.at("experiment").as_string();
  if (experiment == "classification") {
    run_classification_experiment(lab, a.at("classification"), ctx);
    return;
  }
  if (experiment == "replay") {
    run_replay_experiment(lab, a.at("replay"), ctx);
    return;
  }
  // The posed load networks are built when the experiment compares them.
  bool posed = false;
  const std::string methods = experiment == "load-model" ? "load_model" : "end_effector";
  for (const auto& m : a.at(methods).at("methods").items())
    posed = posed || parse_arm_method(m.text(), m.where()) == ArmMethod::kQuasistaticPosedLoad;
  const ArmModels models = build_arm_models(lab, a.at("load_model"), ctx, posed);
  if (experiment == "load-model") {
    run_load_model_experiment(lab, models, a.at("load_model"), ctx);
    return;
  }
  const est::ConfigClassifier classifier =
      run_classification_experiment(lab, a.at("classification"), ctx);
  run_end_effector_experiment(lab, models, classifier, a.at("end_effector"), ctx);
}

}  // namespace sb::tools
