#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/metrics/classification.hpp"
#include "core/report/format.hpp"
#include "estimators/softarm/sweep_augment.hpp"
#include "estimators/softarm/sweep_features.hpp"
#include "tools/softarm/arm_experiments.hpp"
#include "tools/softarm/arm_log_folders.hpp"

namespace sb::tools {

void add_arm_experiment_schema(scenario::Section& a) {
  scenario::Section& c = a.add_section("classification", "Experiment 1: configuration classifier");
  c.add_int("recorded_sweeps", 60, "calibration sweeps simulated per configuration for training")
      .range(1, 100000);
  c.add_int("train_sweeps", 600,
            "training sweeps per configuration, stitched from the recorded ones (Algorithm 1)")
      .range(1, 1000000);
  c.add_int("validation_sweeps", 150, "calibration sweeps simulated per configuration to validate")
      .range(1, 100000);
  c.add_int("segment_sets", 1,
            "sets of built segments the classifier trains and validates on: those of arm seeds "
            "softarm.arm_seed, arm_seed + 1, ...; the sweep counts are per configuration and set")
      .range(1, 1000);
  c.add_int("held_out_segment_sets", 0,
            "further sets (the next arm seeds) whose calibration sweeps are only classified, "
            "after training: how the classifier carries to segments it never saw")
      .range(0, 1000);
  c.add_int("held_out_sweeps", 150, "calibration sweeps per configuration and held-out set")
      .range(1, 100000);
  c.add_string_list("classifiers", {"lstm", "fc"}, {"lstm", "fc"}, "networks to train and compare")
      .distinct_names();
  c.add_path("weights", "", "a trained classifier to evaluate instead of training one");
  c.add_path("logs", "",
             "a folder of recorded calibration sweeps, <configuration>/*.csv arm logs "
             "(docs/arm-log.md): Experiment 1 also scores every classifier on them, as on the "
             "validation sweeps");
  c.add_int("epochs", 500, "upper bound of training epochs").range(1, 100000);
  c.add_int("patience", 60, "early stopping: epochs without a better validation loss")
      .range(1, 10000);
  c.add_int("batch_size", 8, "sweeps per Adam step").range(1, 100000);
  c.add_float("learning_rate", 3e-4, "",
              "Adam step size (1e-3 with batches of 32 stalls the LSTM on one pair of classes)")
      .range(1e-6, 1.0);
  c.add_float("curvature_scale_per_m", 1.0, "per_m",
              "the network sees the base curvature divided by this (pressure by 12 psi)")
      .range(1e-3, 1e3);
  scenario::Section& l = a.add_section("load_model", "Experiment 2: the load models");
  l.add_int("training_sweeps", 12, "load-model training sweeps simulated per configuration")
      .range(1, 100000);
  l.add_int("goals", 25, "curvature goals per loaded segment and load state").range(1, 10000);
  l.add_string_list("methods",
                    {"curvature-control", "individual-fit", "surface-fit", "quasistatic+load"},
                    arm_method_names(), "control methods compared")
      .distinct_names();
  l.add_path("weights_dir", "",
             "a folder with trained load models arm_load_<width>mm.pt (and arm_posed_load_"
             "<width>mm.pt when a method is quasistatic+posed-load) to use instead of training");
  l.add_int("epochs", 200, "upper bound of training epochs").range(1, 100000);
  l.add_int("patience", 20, "early stopping patience").range(1, 10000);
  l.add_float("validation_fraction", 0.2, "", "share of the tuples held out").range(0.01, 0.9);
  l.add_float("training_others_max_psi", 11.0, "psi",
              "during a segment's training cycles every other segment holds a random pressure "
              "up to this (0: the others vent, each segment swept alone)")
      .range(0.0, 12.0);
  l.add_float("steady_window_s", 0.0, "s",
              "a sweep sample is a tuple only when its lift actuator's reading held within "
              "steady_band_psi over this long before it (0: every sample, as the seed)")
      .range(0.0, 10.0);
  l.add_float("posed_steady_window_s", kPosedSteadyWindow_s, "s",
              "the same for the posed networks' tuples (0: every sample)")
      .range(0.0, 10.0);
  l.add_float("steady_band_psi", 0.05, "psi", "the band of both steady windows").range(0.0, 12.0);
  l.add_int("tuples_per_load_state", 1200,
            "sweep samples kept per segment width and load state, evenly spaced (the seed: 1000 "
            "for training and 200 for validation)")
      .range(10, 100000000);
  scenario::Section& e = a.add_section("end_effector", "Experiment 3: whole-arm control");
  e.add_int("goals", 25, "random reachable arm states per configuration").range(1, 10000);
  e.add_choice("goal_poses", {"held-pressures", "curvature-ranges"}, "held-pressures",
               "held-pressures: each goal is the state the arm settles in with every lift "
               "actuator held at a random pressure in [goal_min_psi, goal_max_psi]; "
               "curvature-ranges: one uniform curvature per segment within the range the "
               "training sweeps reached (not every such combination is reachable)");
  e.add_float("goal_min_psi", 1.0, "psi", "lowest pressure of a held-pressure goal")
      .range(0.0, 12.0);
  e.add_float("goal_max_psi", 11.0, "psi", "highest pressure of a held-pressure goal")
      .range(0.0, 12.0);
  e.add_string_list("methods", {"curvature-control", "quasistatic", "quasistatic+load"},
                    arm_method_names(), "control methods compared")
      .distinct_names();
  add_arm_replay_schema(a);
  a.add_bool("save_models", true, "write the trained networks and fits into the run folder");
}

namespace {

std::string percent(double x) {
  return std::isfinite(x) ? report::format_number(100.0 * x, report::NumberFormat::kFixed, 2) + " %"
                          : "n/a";
}

// The calibration sweeps of one purpose and configuration on a set of segments, as the
// classifier's inputs. The lab's own segments keep the plain purpose, so a scenario of one set
// makes the sweeps it always made; another set's sweeps take their noise from streams of their own.
std::vector<est::SweepSequence> set_sweeps(const ArmLab& set, const ArmLab& lab,
                                           const std::string& configuration,
                                           const std::string& purpose, std::size_t count,
                                           const est::SweepFeatureOptions& features) {
  const std::string p = set.arm_seed == lab.arm_seed
                            ? purpose
                            : purpose + "/segments-" + std::to_string(set.arm_seed);
  std::vector<est::SweepSequence> out;
  for (const ArmLog& log : simulate_calibration_sweeps(set, configuration, p, 0, count))
    out.push_back(est::sweep_features(log, features));
  return out;
}

// The same for every configuration, labelled by its index in `names`.
void add_sweeps(const ArmLab& set, const ArmLab& lab, const std::vector<std::string>& names,
                const std::string& purpose, std::size_t count,
                const est::SweepFeatureOptions& features, est::LabelledSweeps& out) {
  for (std::size_t k = 0; k < names.size(); ++k) {
    for (auto& s : set_sweeps(set, lab, names[k], purpose, count, features)) {
      out.sweeps.push_back(std::move(s));
      out.labels.push_back(static_cast<int>(k));
    }
  }
}

struct Scores {
  double mean_precision = 0, mean_recall = 0;
  std::vector<metrics::ClassScores> per_class;
  nlohmann::json json;  // mean_precision, mean_recall, accuracy, per_configuration, confusion
};

Scores score(const est::ConfigClassifier& clf, const est::LabelledSweeps& sweeps,
             const std::vector<std::string>& names) {
  std::vector<int> predicted;
  // Labels are indices into the scenario's configurations; the classifier may order its classes
  // differently (a weights file trained elsewhere).
  for (const auto& p : clf.predict(sweeps.sweeps)) {
    predicted.push_back(
        static_cast<int>(std::find(names.begin(), names.end(), p.configuration) - names.begin()));
  }
  const metrics::ConfusionMatrix cm =
      metrics::confusion_matrix(sweeps.labels, predicted, static_cast<int>(names.size()));
  Scores out;
  out.per_class = metrics::class_scores(cm);
  nlohmann::json per;
  for (std::size_t k = 0; k < names.size(); ++k) {
    out.mean_precision += out.per_class[k].precision / static_cast<double>(names.size());
    out.mean_recall += out.per_class[k].recall / static_cast<double>(names.size());
    per[names[k]] = {{"precision", out.per_class[k].precision},
                     {"recall", out.per_class[k].recall},
                     {"support", out.per_class[k].support}};
  }
  nlohmann::json confusion = nlohmann::json::array();
  for (std::size_t a = 0; a < names.size(); ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t b = 0; b < names.size(); ++b)
      row.push_back(cm.at(static_cast<int>(a), static_cast<int>(b)));
    confusion.push_back(row);
  }
  out.json = {{"mean_precision", out.mean_precision},
              {"mean_recall", out.mean_recall},
              {"accuracy", metrics::accuracy(cm)},
              {"per_configuration", per},
              {"confusion", confusion}};
  return out;
}

report::Table scores_table(const std::string& title, const std::vector<std::string>& names) {
  report::Table t(title);
  t.add_column("classifier", report::NumberFormat::kFixed, 0)
      .add_column("mean precision", report::NumberFormat::kFixed, 0)
      .add_column("mean recall", report::NumberFormat::kFixed, 0);
  for (const auto& n : names) t.add_column("precision " + n, report::NumberFormat::kFixed, 0);
  for (const auto& n : names) t.add_column("recall " + n, report::NumberFormat::kFixed, 0);
  return t;
}

std::vector<report::Cell> scores_row(const std::string& kind, const Scores& s) {
  std::vector<report::Cell> row;
  row.emplace_back(kind);
  row.emplace_back(percent(s.mean_precision));
  row.emplace_back(percent(s.mean_recall));
  for (const auto& c : s.per_class) row.push_back(percent(c.precision));
  for (const auto& c : s.per_class) row.push_back(percent(c.recall));
  return row;
}

}  // namespace

est::ConfigClassifier read_scenario_classifier(const scenario::Value& c,
                                               const std::vector<std::string>& names) {
  const std::string weights = c.at("weights").as_string();
  est::ConfigClassifier classifier = est::ConfigClassifier::load(weights);
  if (classifier.class_names() != names) {
    const auto joined = [](const std::vector<std::string>& v) {
      std::string out;
      for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
      return out;
    };
    throw InputError::in_file(weights, "the classifier's classes (" +
                                           joined(classifier.class_names()) +
                                           ") do not match softarm.configurations of the "
                                           "scenario (" +
                                           joined(names) + "), in order");
  }
  return classifier;
}

est::ConfigClassifier run_classification_experiment(const ArmLab& lab, const scenario::Value& c,
                                                    RunContext& ctx, bool report) {
  std::vector<std::string> names;
  for (const auto& cfg : lab.configurations) names.push_back(cfg.name);
  const auto n_rec = static_cast<std::size_t>(c.at("recorded_sweeps").as_int());
  const auto n_val = static_cast<std::size_t>(c.at("validation_sweeps").as_int());
  const auto n_train = static_cast<std::size_t>(c.at("train_sweeps").as_int());
  const auto n_sets = static_cast<std::size_t>(c.at("segment_sets").as_int());
  const auto n_held_out = static_cast<std::size_t>(c.at("held_out_segment_sets").as_int());
  const std::string weights = c.at("weights").as_string();
  est::SweepFeatureOptions features;
  features.curvature_scale_per_m = c.at("curvature_scale_per_m").as_double();

  // Recorded logs to score on, read before anything is simulated or trained so that a bad folder
  // stops the run at once.
  const std::string logs_dir = report ? c.at("logs").as_string() : std::string();
  ArmLogFolders logs;
  std::vector<int> labels;
  std::size_t count = 0;
  if (!logs_dir.empty()) {
    logs = read_arm_log_folders(logs_dir,
                                "<configuration>/*.csv calibration sweeps (docs/arm-log.md)");
    const std::vector<std::size_t> listed = listed_configurations(logs, logs_dir, names);
    for (std::size_t k = 0; k < logs.configurations.size(); ++k) {
      for (std::size_t i = 0; i < logs.logs[k].size(); ++i)
        labels.push_back(static_cast<int>(listed[k]));
      count += logs.logs[k].size();
    }
  }

  // The sets of segments: the lab's own (arm seed s), then s + 1, s + 2, ...; the held-out sets
  // after the training sets.
  std::vector<ArmLab> sets;
  nlohmann::json set_seeds = nlohmann::json::array(), held_out_seeds = nlohmann::json::array();
  for (std::size_t j = 1; j < n_sets + n_held_out; ++j)
    sets.push_back(with_arm_seed(lab, lab.arm_seed + j));
  const auto set = [&](std::size_t j) -> const ArmLab& { return j == 0 ? lab : sets[j - 1]; };
  for (std::size_t j = 0; j < n_sets + n_held_out; ++j)
    (j < n_sets ? set_seeds : held_out_seeds).push_back(set(j).arm_seed);

  // The shipped classifier is read, and checked against the scenario, before anything is
  // simulated.
  std::vector<est::ConfigClassifier> classifiers;
  std::vector<est::ConfigTrainResult> results;
  if (!weights.empty()) {
    classifiers.push_back(read_scenario_classifier(c, names));
    results.emplace_back();
  }

  est::LabelledSweeps validation;
  for (std::size_t j = 0; j < n_sets; ++j)
    add_sweeps(set(j), lab, names, "validation", n_val, features, validation);

  if (weights.empty()) {
    // Algorithm 1 stitches the sweeps of one set of segments and one configuration only.
    est::LabelledSweeps train;
    RandomStream aug = ctx.rng.substream("softarm/augment");
    for (std::size_t j = 0; j < n_sets; ++j) {
      for (std::size_t k = 0; k < names.size(); ++k) {
        const auto recorded = set_sweeps(set(j), lab, names[k], "recorded", n_rec, features);
        for (auto& s : est::augment_sweeps(recorded, n_train, aug)) {
          train.sweeps.push_back(std::move(s));
          train.labels.push_back(static_cast<int>(k));
        }
      }
    }
    std::size_t kind_index = 0;
    for (const auto& kind_value : c.at("classifiers").items()) {
      const est::ClassifierKind kind =
          est::parse_classifier_kind(kind_value.text(), kind_value.where());
      const auto arch = kind == est::ClassifierKind::lstm
                            ? est::ConfigClassifierArchitecture::lstm()
                            : est::ConfigClassifierArchitecture::fc();
      est::ConfigClassifier clf(arch, names, features, ctx.rng.seed() + kind_index++);
      est::ConfigTrainOptions o;
      o.epochs = static_cast<int>(c.at("epochs").as_int());
      o.patience = static_cast<int>(c.at("patience").as_int());
      o.batch_size = static_cast<int>(c.at("batch_size").as_int());
      o.learning_rate = c.at("learning_rate").as_double();
      o.seed = ctx.rng.substream("softarm/train/" + kind_value.text()).seed();
      o.threads = lab.threads;
      o.data_hash = "scenario-seed-" + std::to_string(ctx.rng.seed());
      if (n_sets > 1) o.data_hash += "-segment-sets-" + std::to_string(n_sets);
      spdlog::info("training the {} classifier on {} sweeps ({} validation)", kind_value.text(),
                   train.sweeps.size(), validation.sweeps.size());
      results.push_back(clf.train(train, validation, o, [&](const learn::FitProgress& p) {
        if (p.epoch_done && (p.epoch % 10 == 0 || p.improved))
          spdlog::debug("{} epoch {}: train {:.4f} validation {:.4f}", kind_value.text(), p.epoch,
                        p.train_loss, p.validation_loss);
      }));
      if (ctx.scenario.at("softarm").at("save_models").as_bool()) {
        std::filesystem::create_directories(ctx.dir / "models");
        clf.save((ctx.dir / "models" / ("arm_classifier_" + kind_value.text() + ".pt")).string());
      }
      classifiers.push_back(std::move(clf));
    }
  }

  if (report) {
    report::Table t = scores_table("Configuration classification on the validation sweeps", names);
    t.add_column("parameters", report::NumberFormat::kFixed, 0)
        .add_column("epochs (best)", report::NumberFormat::kFixed, 0);
    for (std::size_t i = 0; i < classifiers.size(); ++i) {
      const est::ConfigClassifier& clf = classifiers[i];
      const std::string kind = est::classifier_kind_name(clf.architecture().kind);
      const Scores s = score(clf, validation, names);
      nlohmann::json m = s.json;
      m["parameters"] = clf.parameter_count();
      m["epochs_run"] = results[i].epochs_run;
      m["best_epoch"] = results[i].best_epoch;
      m["validation_sweeps"] = validation.sweeps.size();
      if (n_sets > 1) m["arm_seeds"] = set_seeds;
      ctx.metrics["classification"][kind] = m;
      std::vector<report::Cell> row = scores_row(kind, s);
      row.push_back(static_cast<double>(clf.parameter_count()));
      row.push_back(weights.empty() ? std::to_string(results[i].epochs_run) + " (" +
                                          std::to_string(results[i].best_epoch) + ")"
                                    : std::string("trained before"));
      t.add_row(row);
      spdlog::info("{}: precision {:.2f} %, recall {:.2f} % on {} sweeps", kind,
                   100 * s.mean_precision, 100 * s.mean_recall, validation.sweeps.size());
    }
    ctx.tables.push_back(t);
  }

  if (report && n_held_out > 0) {
    est::LabelledSweeps held_out;
    const auto n_sweeps = static_cast<std::size_t>(c.at("held_out_sweeps").as_int());
    for (std::size_t j = n_sets; j < n_sets + n_held_out; ++j)
      add_sweeps(set(j), lab, names, "held-out", n_sweeps, features, held_out);
    report::Table t = scores_table("Configuration classification on segments it never saw (" +
                                       std::to_string(n_held_out) + " held-out sets)",
                                   names);
    for (const est::ConfigClassifier& clf : classifiers) {
      const std::string kind = est::classifier_kind_name(clf.architecture().kind);
      const Scores s = score(clf, held_out, names);
      nlohmann::json m = s.json;
      m["sweeps"] = held_out.sweeps.size();
      m["arm_seeds"] = held_out_seeds;
      ctx.metrics["classification"][kind]["held_out"] = m;
      t.add_row(scores_row(kind, s));
      spdlog::info("{} on held-out segments: precision {:.2f} %, recall {:.2f} % on {} sweeps",
                   kind, 100 * s.mean_precision, 100 * s.mean_recall, held_out.sweeps.size());
    }
    ctx.tables.push_back(t);
  }
  if (!logs_dir.empty()) {
    report::Table t = scores_table("Configuration classification on the recorded logs", names);
    ctx.notes.push_back("The recorded logs are the " + std::to_string(count) +
                        " calibration sweeps of " + logs_dir +
                        " (softarm.classification.logs), each labelled by its folder.");
    for (const est::ConfigClassifier& clf : classifiers) {
      // Each classifier resamples the logs with its own feature options.
      est::LabelledSweeps recorded;
      recorded.labels = labels;
      for (std::size_t k = 0; k < logs.configurations.size(); ++k) {
        for (std::size_t i = 0; i < logs.logs[k].size(); ++i) {
          recorded.sweeps.push_back(
              est::sweep_features(logs.logs[k][i], clf.features(), logs.files[k][i].string()));
        }
      }
      const std::string kind = est::classifier_kind_name(clf.architecture().kind);
      const Scores s = score(clf, recorded, names);
      nlohmann::json m = s.json;
      m["logs"] = count;
      ctx.metrics["classification"][kind]["recorded_logs"] = m;
      t.add_row(scores_row(kind, s));
      spdlog::info("{} on the recorded logs: precision {:.2f} %, recall {:.2f} % on {} logs", kind,
                   100 * s.mean_precision, 100 * s.mean_recall, count);
    }
    ctx.tables.push_back(t);
  }
  return std::move(classifiers.front());
}

}  // namespace sb::tools
