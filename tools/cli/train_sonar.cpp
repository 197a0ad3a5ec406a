#include "tools/cli/train_sonar.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "core/io/csv.hpp"
#include "core/io/sonar_image_log.hpp"
#include "estimators/sonar/frame_scorer.hpp"
#include "tools/cli/train_common.hpp"
#include "tools/generate/sonar_dataset.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

namespace {

struct LogSet {
  std::vector<SonarPing> pings;
  std::vector<int> labels;
  std::vector<fs::path> files;  // for the data hash
  std::vector<fs::path> logs;   // the log folders, for messages
  std::vector<const SonarPing*> pointers() const {
    std::vector<const SonarPing*> p;
    for (const auto& ping : pings) p.push_back(&ping);
    return p;
  }
};

std::vector<fs::path> subfolders(const fs::path& dir) {
  if (!fs::is_directory(dir)) {
    throw InputError::in_file(dir.string(),
                              "no such folder; expected the layout `statebench "
                              "generate` writes for sonar scenarios");
  }
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

void read_log(const fs::path& dir, LogSet& set) {
  // The labels come from frames.csv alone: a log without them is refused before any image is
  // decoded.
  const fs::path csv = dir / "frames.csv";
  if (fs::is_directory(dir) && !fs::exists(csv)) {
    throw InputError::in_file(dir.string(),
                              "has no frames.csv, so no `informative` labels; a scorer trains on "
                              "labelled logs (the layout `statebench generate` writes)");
  }
  if (fs::is_regular_file(csv)) {
    const io::CsvTable t = io::read_csv(csv);
    if (std::find(t.header.begin(), t.header.end(), "informative") == t.header.end()) {
      std::string names;
      for (const auto& h : t.header) names += (names.empty() ? "" : ", ") + h;
      throw InputError::at_line(t.source, t.header_line, 0,
                                "no column named 'informative' (the header has " + names +
                                    "); a scorer trains on labels: add a column `informative` "
                                    "of 0 and 1, comma-separated like the others");
    }
  }
  const std::vector<SonarFrame> frames = io::read_sonar_image_log(dir);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (!frames[k].labelled) {
      throw InputError::in_file(
          (dir / "frames.csv").string(),
          "frame " + std::to_string(k) + " has no `informative` label; a scorer trains on labels");
    }
    set.pings.push_back(frames[k].ping);
    set.labels.push_back(frames[k].informative ? 1 : 0);
  }
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) set.files.push_back(e.path());
  set.logs.push_back(dir);
}

void check_both_labels(const LogSet& set, const std::string& what) {
  const auto pos = std::count(set.labels.begin(), set.labels.end(), 1);
  if (pos == 0 || pos == static_cast<long>(set.labels.size())) {
    std::string logs;
    for (const auto& l : set.logs) logs += (logs.empty() ? "" : ", ") + l.string();
    throw InputError("the " + what + " frames are " + std::to_string(pos) + " informative of " +
                     std::to_string(set.labels.size()) + " (logs " + logs +
                     "); a scorer needs both kinds");
  }
}

}  // namespace

int train_sonar_scorer_command(const TrainSonarScorerArgs& a) {
  // Checked before the logs are read and the scorer trained: a path that cannot take the weights
  // (a folder, say) would otherwise fail only at the end.
  check_output_file(a.out, "--out " + a.out, a.force);
  const est::ScorerKind kind = est::parse_scorer_kind(a.kind, "--kind");
  LogSet train, validation;
  for (const auto& d : a.data) {
    for (const auto& log : subfolders(fs::path(d) / kSonarTrainDir)) read_log(log, train);
    for (const auto& log : subfolders(fs::path(d) / kSonarValidationDir)) read_log(log, validation);
  }
  for (const auto& log : a.train) read_log(log, train);
  for (const auto& log : a.validation) read_log(log, validation);
  if (train.pings.empty() || validation.pings.empty()) {
    throw UsageError("give training and validation logs: --data DIR, or --train and --validation");
  }
  check_both_labels(train, "training");
  // Average precision needs positives and negatives: a one-class validation set gives NaN.
  check_both_labels(validation, "validation");
  std::vector<fs::path> files = train.files;
  files.insert(files.end(), validation.files.begin(), validation.files.end());
  refuse_input_as_output(a.out, "--out " + a.out, files, "a file of the sonar logs");
  const fs::path root = a.data.size() == 1 ? fs::path(a.data.front()) : fs::current_path();

  est::ScorerTrainOptions o;
  o.epochs = a.epochs;
  o.patience = a.patience;
  o.batch_size = a.batch_size;
  o.learning_rate = a.learning_rate;
  o.seed = a.seed;
  o.threads = a.threads;
  o.data_hash = data_hash(root, files);
  spdlog::info("training a {} scorer on {} frames, validating on {}", a.kind, train.pings.size(),
               validation.pings.size());
  std::unique_ptr<Progress> bar;
  const est::FrameScorer scorer =
      est::FrameScorer::train(kind, train.pointers(), train.labels, validation.pointers(),
                              validation.labels, o, epoch_progress(a.kind, bar));
  scorer.save(a.out);
  const auto& s = scorer.summary();
  std::printf(
      "%s scorer: %lld parameters, %d epochs (best %d), validation average precision %.4f\n",
      a.kind.c_str(), static_cast<long long>(scorer.parameter_count()), s.epochs_run, s.best_epoch,
      s.validation_average_precision);
  std::printf("weights: %s (data SHA-256 %s)\n", a.out.c_str(), o.data_hash.c_str());
  return 0;
}

}  // namespace sb::tools
