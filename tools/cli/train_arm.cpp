#include "tools/cli/train_arm.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "core/error.hpp"
#include "core/io/actuator_table.hpp"
#include "core/io/arm_log.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"
#include "core/metrics/classification.hpp"
#include "core/random/stream.hpp"
#include "core/types/arm_configuration.hpp"
#include "estimators/softarm/actuator_curves.hpp"
#include "estimators/softarm/config_classifier.hpp"
#include "estimators/softarm/load_model.hpp"
#include "estimators/softarm/quasistatic.hpp"
#include "estimators/softarm/sweep_augment.hpp"
#include "estimators/softarm/sweep_features.hpp"
#include "tools/cli/progress.hpp"
#include "tools/cli/train_common.hpp"
#include "tools/generate/arm_dataset.hpp"
#include "tools/generate/manifest.hpp"
#include "tools/softarm/arm_log_folders.hpp"
#include "tools/softarm/arm_models.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

namespace {

// DATA/<kind>/<C>/*.csv, as statebench generate writes them.
ArmLogFolders read_dataset_logs(const fs::path& data, const char* kind) {
  return read_arm_log_folders(data / kind, std::string(kind) +
                                               "/<configuration>/*.csv arm logs "
                                               "(docs/arm-log.md), as statebench generate "
                                               "writes them");
}

// The runner holds out a validation_fraction of 0.2 as every 5th tuple (control_experiments).
constexpr std::size_t kLoadValidationEvery = 5;

// The folders of `dir` that do not exist yet, made on construction and removed again (when still
// empty) on destruction unless keep() was called: a failed write leaves no folder of its own.
class NewFolders {
 public:
  explicit NewFolders(const fs::path& dir) {
    std::error_code missing;
    for (fs::path p = dir; !p.empty() && !fs::exists(p, missing); p = p.parent_path()) {
      made_.insert(made_.begin(), p);
      if (p.parent_path() == p) break;
    }
    for (const fs::path& p : made_) {
      std::error_code ec;
      fs::create_directory(p, ec);
      if (ec) throw InputError::in_file(p.string(), "cannot make the folder: " + ec.message());
    }
  }
  ~NewFolders() {
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) {
      std::error_code ec;
      fs::remove(*it, ec);  // only an empty folder goes
    }
  }
  NewFolders(const NewFolders&) = delete;
  NewFolders& operator=(const NewFolders&) = delete;
  void keep() { made_.clear(); }

 private:
  std::vector<fs::path> made_;
};

// Written files not yet renamed into place: removed on destruction.
struct PartialFiles {
  std::vector<fs::path> paths;
  ~PartialFiles() {
    for (const fs::path& p : paths) {
      std::error_code ec;
      fs::remove(p, ec);
    }
  }
};

}  // namespace

int train_arm_classifier_command(const TrainArmClassifierArgs& a) {
  check_output_file(a.out, "--out " + a.out, a.force);
  const est::ClassifierKind kind = est::parse_classifier_kind(a.kind, "--kind");
  const fs::path data = a.data;
  const ArmLogFolders recorded = read_dataset_logs(data, kArmCalibrationDir);
  const ArmLogFolders checking = read_dataset_logs(data, kArmValidationDir);
  for (const ArmLogFolders* logs : {&recorded, &checking}) {
    refuse_input_as_output(a.out, "--out " + a.out, all_files(*logs), "an arm log of --data");
  }
  const std::vector<std::string>& names = recorded.configurations;
  if (names.size() < 2) {
    throw InputError::in_file(
        (data / kArmCalibrationDir).string(),
        "holds one configuration (" + names.front() + "); the classifier tells at least 2 apart");
  }
  if (checking.configurations != names) {
    std::string want, got;
    for (const auto& n : names) want += (want.empty() ? "" : ", ") + n;
    for (const auto& n : checking.configurations) got += (got.empty() ? "" : ", ") + n;
    throw InputError::in_file(
        (data / kArmValidationDir).string(),
        "holds configurations " + got + "; expected those of " + kArmCalibrationDir + ": " + want);
  }

  // The runner's calls (classification_experiment): features of every recorded sweep, then
  // Algorithm 1 per configuration from one stream, in class order.
  const est::SweepFeatureOptions features;
  const RandomStream root(a.seed);
  RandomStream aug = root.substream("softarm/augment");
  est::LabelledSweeps train, validation;
  std::size_t recorded_count = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::vector<est::SweepSequence> sweeps;
    for (std::size_t i = 0; i < recorded.logs[k].size(); ++i) {
      sweeps.push_back(
          est::sweep_features(recorded.logs[k][i], features, recorded.files[k][i].string()));
    }
    recorded_count += sweeps.size();
    for (auto& s : est::augment_sweeps(sweeps, static_cast<std::size_t>(a.train_sweeps), aug)) {
      train.sweeps.push_back(std::move(s));
      train.labels.push_back(static_cast<int>(k));
    }
    for (std::size_t i = 0; i < checking.logs[k].size(); ++i) {
      validation.sweeps.push_back(
          est::sweep_features(checking.logs[k][i], features, checking.files[k][i].string()));
      validation.labels.push_back(static_cast<int>(k));
    }
  }
  std::vector<fs::path> files = all_files(recorded);
  for (const auto& f : all_files(checking)) files.push_back(f);

  const auto arch = kind == est::ClassifierKind::lstm ? est::ConfigClassifierArchitecture::lstm()
                                                      : est::ConfigClassifierArchitecture::fc();
  est::ConfigClassifier clf(arch, names, features, a.seed);
  est::ConfigTrainOptions o;
  o.epochs = a.epochs;
  o.patience = a.patience;
  o.seed = root.substream("softarm/train/" + a.kind).seed();
  o.threads = a.threads;
  o.data_hash = data_hash(data, files);
  spdlog::info(
      "training the {} classifier on {} sweeps stitched from {} recorded ones ({} "
      "validation sweeps)",
      a.kind, train.sweeps.size(), recorded_count, validation.sweeps.size());
  std::unique_ptr<Progress> bar;
  const est::ConfigTrainResult r = clf.train(train, validation, o, epoch_progress(a.kind, bar));

  std::vector<int> predicted;
  for (const auto& p : clf.predict(validation.sweeps)) predicted.push_back(p.class_index);
  const metrics::ConfusionMatrix cm =
      metrics::confusion_matrix(validation.labels, predicted, static_cast<int>(names.size()));
  const auto scores = metrics::class_scores(cm);
  std::printf("%s classifier: %d epochs (best %d); on %zu validation sweeps: accuracy %s\n",
              a.kind.c_str(), r.epochs_run, r.best_epoch, validation.sweeps.size(),
              percent(metrics::accuracy(cm)).c_str());
  std::printf("  %-14s %10s %10s %7s\n", "configuration", "precision", "recall", "sweeps");
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::printf("  %-14s %10s %10s %7zu\n", names[k].c_str(), percent(scores[k].precision).c_str(),
                percent(scores[k].recall).c_str(), scores[k].support);
  }
  NewFolders folders(fs::path(a.out).parent_path());
  clf.save(a.out);
  folders.keep();
  std::printf("weights: %s (data SHA-256 %s)\n", a.out.c_str(), o.data_hash.c_str());
  std::fflush(stdout);
  return 0;
}

double TrainArmLoadArgs::effective_steady_window_s() const {
  return steady_window_s.value_or(posed ? kPosedSteadyWindow_s
                                        : LoadTupleOptions{}.steady_window_s);
}

int train_arm_load_command(const TrainArmLoadArgs& a) {
  check_output_folder(a.out_dir, "--out-dir " + a.out_dir);
  const fs::path data = a.data;
  const est::softarm::QuasistaticModel qs = read_quasistatic_model(
      data / kArmCharacterisationFile, "the actuator's characterisation table (docs/arm-log.md)");
  const ArmLogFolders sweeps = read_dataset_logs(data, kArmTrainingDir);
  std::vector<ArmConfiguration> configurations;
  std::vector<ArmLog> logs;
  for (std::size_t k = 0; k < sweeps.configurations.size(); ++k) {
    configurations.push_back(parse_arm_configuration(sweeps.configurations[k], "configuration"));
    logs.insert(logs.end(), sweeps.logs[k].begin(), sweeps.logs[k].end());
  }

  // The runner's calls (build_arm_models): tuples of every lifted segment, every 5th held out,
  // targets u - P_qs(kappa, t).
  const est::LoadModelInputs inputs =
      a.posed ? est::LoadModelInputs::kLoadStateAndPose : est::LoadModelInputs::kLoadState;
  LoadTupleOptions select;
  select.steady_window_s = a.effective_steady_window_s();
  select.steady_band_psi = a.steady_band_psi;
  const std::vector<LoadTuple> tuples = load_tuples(logs, select);
  std::map<int, std::vector<est::LoadSample>> train, validation;
  for (std::size_t i = 0; i < tuples.size(); ++i) {
    const LoadTuple& t = tuples[i];
    auto& set = i % kLoadValidationEvery == 0 ? validation : train;
    if (a.posed && !pose_is_finite(t.pose)) continue;
    set[t.width_mm].push_back(load_sample(qs, t));
  }
  std::vector<int> widths;
  for (const ArmConfiguration& c : configurations) {
    for (int w : c.segment_width_mm) {
      if (std::find(widths.begin(), widths.end(), w) == widths.end()) widths.push_back(w);
    }
  }
  std::sort(widths.begin(), widths.end(), std::greater<int>());
  // Every width without a tuple to train on or one to validate on, and what made a sample a tuple.
  std::string short_widths;
  for (int w : widths) {
    if (!train[w].empty() && !validation[w].empty()) continue;
    const std::string count = std::to_string(train[w].size() + validation[w].size());
    short_widths += short_widths.empty() ? "the " + std::to_string(w) + " mm segments have " +
                                               count + " (u, kappa) tuples"
                                         : ", the " + std::to_string(w) + " mm segments " + count;
  }
  if (!short_widths.empty()) {
    std::string rule = "the lift actuator above 0.2 psi";
    if (select.steady_window_s > 0.0) {
      rule += ", its reading held within " + io::detail::to_text(select.steady_band_psi) +
              " psi over the " + io::detail::to_text(select.steady_window_s) +
              " s before it (--steady-window-s, --steady-band-psi)";
    }
    if (a.posed) rule += " and every other segment's curvature known (--posed)";
    throw InputError::in_file((data / kArmTrainingDir).string(),
                              short_widths +
                                  "; expected at least 2 a width (one to train on, "
                                  "one to validate), a tuple being a sample with " +
                                  rule);
  }
  std::map<int, fs::path> outputs;
  for (int w : widths) {
    outputs[w] = fs::path(a.out_dir) / load_network_file(inputs, w);
    check_output_file(outputs[w], "--out-dir " + a.out_dir + ": " + outputs[w].string(), a.force);
    // Each network is staged as "<file>.partial" until all of them are put in place (below). A
    // path of that name that is already there is somebody's: it is never replaced.
    const fs::path staged = outputs[w].string() + ".partial";
    if (fs::symlink_status(staged).type() != fs::file_type::not_found) {
      throw InputError::in_file(staged.string(),
                                "exists, where train arm-load stages its network: move it away");
    }
  }
  std::vector<fs::path> files = all_files(sweeps);
  files.push_back(data / kArmCharacterisationFile);
  const std::string hash = data_hash(data, files);

  // Every width is trained before any file is written, so a failure leaves OUT_DIR as it was.
  const RandomStream root(a.seed);
  std::vector<est::LoadModel> models;
  std::vector<std::string> reports;
  for (int w : widths) {
    const std::vector<std::string> states = est::load_states_for_width(configurations, w);
    est::LoadModelArchitecture arch;
    arch.inputs = inputs;
    const std::string stream = load_network_stream(inputs);
    est::LoadModel m(w, states, arch, {},
                     root.substream(stream + "-init/" + std::to_string(w)).seed());
    est::LoadModelTrainOptions o;
    o.epochs = a.epochs;
    o.patience = a.patience;
    o.seed = root.substream(stream + "-train/" + std::to_string(w)).seed();
    o.threads = a.threads;
    o.data_hash = hash;
    std::unique_ptr<Progress> bar;
    const std::string what = std::to_string(w) + " mm";
    const est::LoadModelTrainResult r =
        m.train(train[w], validation[w], o, epoch_progress(what, bar));
    double qs_sum = 0.0;
    for (const auto& s : validation[w]) qs_sum += s.delta_psi * s.delta_psi;
    std::string st;
    for (const auto& s : states) st += (st.empty() ? "" : ", ") + s;
    char scores[256];
    std::snprintf(scores, sizeof(scores),
                  "%zu / %zu tuples, %d epochs (best %d), validation RMS %.3f psi (quasistatic "
                  "model alone %.3f psi)",
                  train[w].size(), validation[w].size(), r.epochs_run, r.best_epoch,
                  r.validation_rms_psi,
                  std::sqrt(qs_sum / static_cast<double>(validation[w].size())));
    reports.push_back(std::to_string(w) + " mm (load states " + st + "): " + scores + " -> " +
                      outputs[w].string() + "\n");
    models.push_back(std::move(m));
  }

  // Each network to "<file>.partial" (itself written atomically), then all renamed into place or
  // none.
  NewFolders folders(a.out_dir);
  PartialFiles partials;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    const fs::path partial = outputs[widths[i]].string() + ".partial";
    models[i].save(partial.string());
    partials.paths.push_back(partial);  // a save that failed left nothing (AtomicFile)
  }
  std::vector<io::StagedFile> staged;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    staged.push_back({partials.paths[i], outputs[widths[i]]});
  }
  io::rename_all_or_none(staged);
  partials.paths.clear();
  folders.keep();
  for (const std::string& line : reports) std::fputs(line.c_str(), stdout);
  std::printf("data SHA-256 %s\n", hash.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace sb::tools
