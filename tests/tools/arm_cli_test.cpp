// The soft-arm data path of the CLI: `statebench generate` on a softarm scenario writes arm logs
// and their manifest, `statebench train arm-classifier` and `train arm-load` train from such logs,
// and a log on disk goes through the same estimator calls as a simulated one (the committed
// fixture of tests/data/softarm, and a simulated sweep against the same sweep written and read).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/io/actuator_table.hpp"
#include "core/io/arm_log.hpp"
#include "core/io/atomic_file.hpp"
#include "estimators/softarm/actuator_curves.hpp"
#include "estimators/softarm/config_classifier.hpp"
#include "estimators/softarm/load_model.hpp"
#include "estimators/softarm/quasistatic.hpp"
#include "estimators/softarm/sweep_features.hpp"
#include "sim/softarm/procedures.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/cli/train_arm.hpp"
#include "tools/generate/manifest.hpp"
#include "tools/softarm/arm_models.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
fs::path fixture_dir() { return test::source_dir() / "tests" / "data" / "softarm"; }

// Two configurations, a few short sweeps on a coarse arm: a dataset in about two seconds.
constexpr const char* kTinyScenario = R"(name: arm-cli-tiny
runner: softarm
seed: 3
softarm:
  experiment: classification
  configurations: [80-65-50, 80-50-35]
  classification:
    recorded_sweeps: 2
    validation_sweeps: 2
  load_model:
    training_sweeps: 1
  simulation:
    links_per_segment: 4
    mocap_rate_hz: 30
)";

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void write_lines(const fs::path& p, const std::vector<std::string>& lines) {
  std::ofstream out(p, std::ios::trunc);
  for (const auto& l : lines) out << l << "\n";
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  return f;
}

std::string join(const std::vector<std::string>& f) {
  std::string out;
  for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
  return out;
}

// Removes the column named `name` from every line of a CSV file without quoting.
void drop_column(const fs::path& p, const std::string& name) {
  std::vector<std::string> lines = lines_of(p);
  const std::vector<std::string> header = split(lines[0]);
  const auto col =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  ASSERT_LT(col, header.size()) << name;
  for (auto& l : lines) {
    std::vector<std::string> f = split(l);
    f.erase(f.begin() + static_cast<std::ptrdiff_t>(col));
    l = join(f);
  }
  write_lines(p, lines);
}

// Gives field `col` (from 0) of line `line` (from 1) the value of line `line - 2`: a time or
// strain column no longer increases there.
void rewind(const fs::path& p, std::size_t line, std::size_t col = 0) {
  std::vector<std::string> lines = lines_of(p);
  std::vector<std::string> f = split(lines[line - 1]);
  f[col] = split(lines[line - 3])[col];
  lines[line - 1] = join(f);
  write_lines(p, lines);
}

// The data hash the trainers record: the SHA-256 of "<path relative to data> <SHA-256>\n" for
// every file read, sorted; `read` names the files and the folders whose *.csv logs are read.
std::string files_hash(const fs::path& data, const std::vector<std::string>& read) {
  std::vector<std::string> lines;
  const auto add = [&](const fs::path& f) {
    lines.push_back(fs::relative(f, data).generic_string() + " " + tools::sha256_file(f) + "\n");
  };
  for (const std::string& r : read) {
    if (!fs::is_directory(data / r)) {
      add(data / r);
      continue;
    }
    for (const auto& e : fs::recursive_directory_iterator(data / r)) {
      if (e.is_regular_file() && e.path().extension() == ".csv") add(e.path());
    }
  }
  std::sort(lines.begin(), lines.end());
  std::string list;
  for (const auto& l : lines) list += l;
  return tools::sha256_hex(list);
}

class ArmCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::scratch_dir("arm-cli"));
    std::ofstream(*dir_ / "tiny.yaml") << kTinyScenario;
    generated_ = new test::CommandResult(
        test::run_command(exe() + " generate " + q(*dir_ / "tiny.yaml") + " --out " + q(data())));
  }
  static void TearDownTestSuite() {
    delete generated_;
    delete dir_;
  }
  static fs::path data() { return *dir_ / "data"; }
  static const fs::path& dir() { return *dir_; }

  static fs::path* dir_;
  static test::CommandResult* generated_;
};
fs::path* ArmCli::dir_ = nullptr;
test::CommandResult* ArmCli::generated_ = nullptr;

TEST_F(ArmCli, GenerateWritesTheArmLogLayoutWithAManifest) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  EXPECT_NE(generated_->out.find("generated 10 sweeps"), std::string::npos) << generated_->out;
  EXPECT_FALSE(fs::exists(dir() / "data.partial"));

  std::set<std::string> expected = {"characterisation.csv", "scenario.resolved.yaml"};
  for (const char* c : {"80-65-50", "80-50-35"}) {
    for (const char* kind : {"calibration", "validation"}) {
      for (const char* n : {"sweep_0000.csv", "sweep_0001.csv"}) {
        expected.insert(std::string(kind) + "/" + c + "/" + n);
      }
    }
    expected.insert(std::string("training/") + c + "/sweep_0000.csv");
  }
  // One record per sweep: the unit records of --resume and merge (docs/scaling.md).
  for (int u = 0; u < 10; ++u) expected.insert(".units/00000" + std::to_string(u) + ".json");
  std::set<std::string> on_disk;
  for (const auto& e : fs::recursive_directory_iterator(data())) {
    if (e.is_regular_file() && e.path().filename() != "manifest.json") {
      on_disk.insert(fs::relative(e.path(), data()).generic_string());
    }
  }
  EXPECT_EQ(on_disk, expected);

  const auto manifest = nlohmann::json::parse(io::read_file(data() / "manifest.json"));
  EXPECT_EQ(manifest["seed"], 3);
  EXPECT_EQ(manifest["runner"], "softarm");
  EXPECT_EQ(manifest["configurations"], (nlohmann::json{"80-65-50", "80-50-35"}));
  EXPECT_EQ(manifest["sweeps_per_configuration"]["calibration"], 2);
  EXPECT_EQ(manifest["sweeps_per_configuration"]["training"], 1);
  EXPECT_EQ(manifest["marker_columns"], false);
  std::set<std::string> listed;
  for (const auto& f : manifest["files"]) {
    const std::string path = f["path"];
    listed.insert(path);
    EXPECT_EQ(f["sha256"], tools::sha256_file(data() / path)) << path;
    EXPECT_EQ(f["bytes"], fs::file_size(data() / path)) << path;
  }
  EXPECT_EQ(listed, expected);

  // Every log is of its folder's configuration, without marker columns; a calibration sweep
  // takes the base lift actuator up to the relief (11.8 psi) and back.
  for (const char* c : {"80-65-50", "80-50-35"}) {
    const ArmLog sweep = io::read_arm_log(data() / "calibration" / c / "sweep_0001.csv");
    EXPECT_EQ(sweep.configuration, c);
    EXPECT_EQ(sweep.markers_per_plate, 0);
    double top = 0.0;
    for (const auto& s : sweep.samples) top = std::max(top, s.pressure_psi[0]);
    EXPECT_GT(top, 11.5) << c;
    EXPECT_LT(sweep.samples.back().pressure_psi[0], 0.5) << c;
    const ArmLog training = io::read_arm_log(data() / "training" / c / "sweep_0000.csv");
    EXPECT_EQ(training.configuration, c);
    EXPECT_GT(training.samples.back().stamp_s, 20.0);  // every segment swept 3 times
  }
  // The characterisation is the simulated test stand's default grid and feeds the model.
  const ActuatorCharacterisation table = io::read_actuator_table(data() / "characterisation.csv");
  EXPECT_EQ(table.pressure_psi.size(), 13u);
  EXPECT_EQ(table.strain.size(), 33u);
  EXPECT_DOUBLE_EQ(table.length_m, 0.24);
  const est::softarm::QuasistaticModel qs{est::softarm::ActuatorCurves(table)};
  EXPECT_GT(qs.max_curvature_per_m(0.05), qs.max_curvature_per_m(0.08));

  // No overwriting, and LIDAR-only options are refused.
  const auto again =
      test::run_command(exe() + " generate " + q(dir() / "tiny.yaml") + " --out " + q(data()));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find(data().string() + " exists"), std::string::npos) << again.err;
  const auto ply = test::run_command(exe() + " generate " + q(dir() / "tiny.yaml") + " --out " +
                                     q(dir() / "other") + " --ply");
  EXPECT_EQ(ply.exit_code, 2);
  EXPECT_NE(ply.err.find("apply to lidar scenarios"), std::string::npos) << ply.err;
  EXPECT_FALSE(fs::exists(dir() / "other"));
  // --figures serves lidar and sonar scenarios, and the message says so.
  const auto figures = test::run_command(exe() + " generate " + q(dir() / "tiny.yaml") + " --out " +
                                         q(dir() / "other") + " --figures");
  EXPECT_EQ(figures.exit_code, 2);
  EXPECT_NE(figures.err.find("--figures to lidar and sonar scenarios"), std::string::npos)
      << figures.err;
  EXPECT_FALSE(fs::exists(dir() / "other"));
  // A dataset without markers is not continued with them, nor are markers asked of a lidar
  // scenario.
  const auto markers = test::run_command(exe() + " generate " + q(dir() / "tiny.yaml") + " --out " +
                                         q(data()) + " --resume --markers");
  EXPECT_EQ(markers.exit_code, 2);
  EXPECT_NE(markers.err.find("header.marker_columns differs"), std::string::npos) << markers.err;
  const auto lidar = test::run_command(
      exe() + " generate " + q(test::source_dir() / "scenarios/ci/lidar_hdl32e_campus.yaml") +
      " --out " + q(dir() / "other") + " --markers");
  EXPECT_EQ(lidar.exit_code, 2);
  EXPECT_NE(lidar.err.find("--markers applies to softarm scenarios"), std::string::npos)
      << lidar.err;
  EXPECT_FALSE(fs::exists(dir() / "other"));
}

TEST_F(ArmCli, TheClassifierTrainsOnTheGeneratedLogs) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path out = dir() / "classifier.pt";
  const std::string cmd = exe() + " train arm-classifier --data " + q(data()) + " --out " + q(out) +
                          " --epochs 2 --train-sweeps 8";
  const auto r = test::run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("on 4 validation sweeps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  80-50-35"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  80-65-50"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("on 16 sweeps stitched from 4 recorded ones"), std::string::npos) << r.err;

  const est::ConfigClassifier clf = est::ConfigClassifier::load(out.string());
  EXPECT_EQ(clf.class_names(), (std::vector<std::string>{"80-50-35", "80-65-50"}));  // sorted
  EXPECT_EQ(clf.architecture().kind, est::ClassifierKind::lstm);
  EXPECT_EQ(clf.data_hash(), files_hash(data(), {"calibration", "validation"}));
  EXPECT_NE(r.out.find("data SHA-256 " + clf.data_hash()), std::string::npos) << r.out;
  const est::ConfigPrediction p =
      clf.predict(io::read_arm_log(data() / "validation" / "80-65-50" / "sweep_0000.csv"));
  ASSERT_EQ(p.probabilities.size(), 2u);
  EXPECT_NEAR(p.probabilities[0] + p.probabilities[1], 1.0, 1e-6);

  const auto refused = test::run_command(cmd);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--out " + out.string() + " exists; pass --force"), std::string::npos)
      << refused.err;
  const auto fc = test::run_command(cmd + " --kind fc --force");
  ASSERT_EQ(fc.exit_code, 0) << fc.err;
  EXPECT_EQ(est::ConfigClassifier::load(out.string()).architecture().kind, est::ClassifierKind::fc);
}

TEST_F(ArmCli, TheLoadModelsTrainOnTheGeneratedLogs) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path out = dir() / "load";
  const std::string cmd =
      exe() + " train arm-load --data " + q(data()) + " --out-dir " + q(out) + " --epochs 2";
  const auto r = test::run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string hash = files_hash(data(), {"training", "characterisation.csv"});
  EXPECT_NE(r.out.find("data SHA-256 " + hash), std::string::npos) << r.out;
  // Load states in the sorted configuration order: 80-50-35 before 80-65-50.
  const std::pair<int, std::vector<std::string>> widths[] = {
      {80, {"50-35", "65-50"}}, {65, {"50"}}, {50, {"35", "none"}}, {35, {"none"}}};
  for (const auto& [w, states] : widths) {
    const fs::path file = out / ("arm_load_" + std::to_string(w) + "mm.pt");
    const est::LoadModel m = est::LoadModel::load(file.string());
    EXPECT_EQ(m.width_mm(), w);
    EXPECT_EQ(m.load_states(), states);
    EXPECT_EQ(m.data_hash(), hash);
    EXPECT_TRUE(std::isfinite(m.predict_psi(states.front(), 2.0)));
    EXPECT_NE(r.out.find(std::to_string(w) + " mm (load states"), std::string::npos) << r.out;
  }
  const auto refused = test::run_command(cmd);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find((out / "arm_load_80mm.pt").string() + " exists; pass --force"),
            std::string::npos)
      << refused.err;
  // --posed: the networks that also read the pose, beside the seed's in the same folder.
  const auto posed = test::run_command(cmd + " --posed");
  ASSERT_EQ(posed.exit_code, 0) << posed.err;
  for (const auto& [w, states] : widths) {
    const est::LoadModel m =
        est::LoadModel::load((out / ("arm_posed_load_" + std::to_string(w) + "mm.pt")).string());
    EXPECT_EQ(m.architecture().inputs, est::LoadModelInputs::kLoadStateAndPose);
    EXPECT_EQ(m.load_states(), states);
    EXPECT_EQ(m.distal_inputs(), w == 80 ? 2 : w == 35 ? 0 : 1);
  }
  // They train on the steady samples unless told otherwise: fewer tuples than every sample.
  const auto every = test::run_command(cmd + " --posed --force --steady-window-s 0");
  ASSERT_EQ(every.exit_code, 0) << every.err;
  const auto tuples_80mm = [](const std::string& out) {
    const std::size_t at = out.find("80 mm (load states");
    const std::size_t colon = out.find("): ", at);
    return at == std::string::npos || colon == std::string::npos ? 0L
                                                                 : std::stol(out.substr(colon + 3));
  };
  EXPECT_GT(tuples_80mm(posed.out), 0L) << posed.out;
  EXPECT_LT(tuples_80mm(posed.out), tuples_80mm(every.out)) << posed.out << every.out;
}

TEST_F(ArmCli, TheDataHashDescribesTheLogsReadNotTheManifest) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  // The generated dataset, manifest and all, with a training log added after generate wrote it.
  const fs::path edited = dir() / "edited";
  fs::create_directories(edited / "training");
  fs::copy(data() / "training", edited / "training", fs::copy_options::recursive);
  fs::copy_file(data() / "characterisation.csv", edited / "characterisation.csv");
  fs::copy_file(data() / "manifest.json", edited / "manifest.json");
  fs::copy_file(edited / "training" / "80-65-50" / "sweep_0000.csv",
                edited / "training" / "80-65-50" / "sweep_0001.csv");
  const auto r = test::run_command(exe() + " -q train arm-load --data " + q(edited) +
                                   " --out-dir " + q(dir() / "edited_load") + " --epochs 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string hash =
      est::LoadModel::load((dir() / "edited_load" / "arm_load_80mm.pt").string()).data_hash();
  EXPECT_EQ(hash, files_hash(edited, {"training", "characterisation.csv"}));
  EXPECT_NE(hash, files_hash(data(), {"training", "characterisation.csv"}));
  EXPECT_NE(hash, tools::sha256_file(edited / "manifest.json"));
}

TEST_F(ArmCli, UnwritableOutputsAreRefusedBeforeTraining) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path afile = dir() / "afile";
  io::write_file_atomic(afile, "a user's file\n");
  const fs::path a_folder = dir() / "a_folder";
  fs::create_directories(a_folder);
  io::write_file_atomic(a_folder / "kept.txt", "kept\n");
  const std::string clf =
      exe() + " train arm-classifier --data " + q(data()) + " --epochs 2 --train-sweeps 4 --out ";
  const std::string load = exe() + " train arm-load --data " + q(data()) + " --epochs 1 --out-dir ";
  const auto expect_refused = [&](const std::string& cmd, const std::string& message) {
    const auto r = test::run_command(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << cmd << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    // Refused before any training: no epoch was logged.
    EXPECT_EQ(r.err.find("training the"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("epoch 1"), std::string::npos) << r.err;
  };
  // A weights file under a regular file, and a folder given as the weights file.
  expect_refused(clf + q(afile / "clf.pt"), "--out " + (afile / "clf.pt").string() + ": " +
                                                afile.string() + " is not a folder");
  expect_refused(clf + q(a_folder) + " --force",
                 "--out " + a_folder.string() + " is a folder; name the file to write");
  // --out-dir a regular file, or a folder under one.
  expect_refused(load + q(afile),
                 "--out-dir " + afile.string() + ": " + afile.string() + " is not a folder");
  expect_refused(load + q(afile / "w"), "--out-dir " + (afile / "w").string() + ": " +
                                            afile.string() + " is not a folder");
  // --out-dir a symbolic link to nothing: it could not be made after the training.
  const fs::path dangling = dir() / "dangling";
  fs::create_symlink(dir() / "nowhere", dangling);
  expect_refused(load + q(dangling), "--out-dir " + dangling.string() + ": " + dangling.string() +
                                         " is a link to " + (dir() / "nowhere").string() +
                                         ", which does not exist");
  EXPECT_TRUE(fs::is_symlink(dangling));
  // An output file of --out-dir that is a folder.
  fs::create_directories(a_folder / "arm_load_80mm.pt");
  expect_refused(load + q(a_folder) + " --force",
                 (a_folder / "arm_load_80mm.pt").string() + " is a folder");
  // A path through a file that a command only finds when it makes its folder (std::filesystem
  // throws): a user's error naming the path, not an internal one.
  const auto gen = test::run_command(exe() + " -q generate " + q(dir() / "tiny.yaml") + " --out " +
                                     q(afile / "ds"));
  EXPECT_EQ(gen.exit_code, 2) << gen.err;
  EXPECT_NE(gen.err.find("statebench: error: " + (afile / "ds").string()), std::string::npos)
      << gen.err;
  EXPECT_NE(gen.err.find("Not a directory"), std::string::npos) << gen.err;
  EXPECT_EQ(gen.err.find("internal error"), std::string::npos) << gen.err;
  // Nothing of the user's was touched, nothing new was made.
  EXPECT_EQ(io::read_file(afile), "a user's file\n");
  EXPECT_EQ(io::read_file(a_folder / "kept.txt"), "kept\n");
  EXPECT_TRUE(fs::is_empty(a_folder / "arm_load_80mm.pt"));
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(a_folder)) entries += e.exists() ? 1 : 0;
  EXPECT_EQ(entries, 2u);
}

TEST_F(ArmCli, BadTrainingOptionsAreRefusedBeforeTrainingAndNoLogIsReplaced) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const std::string clf = exe() + " train arm-classifier --data " + q(data()) + " --epochs 1 ";
  const std::string load = exe() + " train arm-load --data " + q(data()) + " --epochs 1 ";
  const auto expect_refused = [&](const std::string& cmd, const std::string& message) {
    const auto r = test::run_command(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << cmd << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("epoch 1"), std::string::npos) << r.err;
  };
  // --out onto a log the classifier reads: refused with --force too, the log kept.
  const fs::path log = data() / "calibration" / "80-65-50" / "sweep_0000.csv";
  const std::string bytes = io::read_file(log);
  const fs::path roundabout =
      data() / "validation" / ".." / "calibration" / "80-65-50" / "sweep_0000.csv";
  expect_refused(clf + "--out " + q(roundabout) + " --force",
                 "--out " + roundabout.string() + " would replace " + log.string() +
                     ", which this command reads (an arm log of --data)");
  EXPECT_EQ(io::read_file(log), bytes);
  // Numbers beyond what the options take: named, not clamped, not run out of memory or threads.
  const fs::path out = dir() / "never_trained.pt";
  expect_refused(clf + "--out " + q(out) + " --seed 18446744073709551616",
                 "--seed: 18446744073709551616 is above the largest allowed, 18446744073709551615");
  expect_refused(clf + "--out " + q(out) + " --train-sweeps 2000000000",
                 "--train-sweeps: 2000000000 is above the largest allowed, 100000");
  expect_refused(clf + "--out " + q(out) + " --threads 100000",
                 "--threads: 100000 is above the largest allowed, 1024");
  expect_refused(load + "--out-dir " + q(dir() / "never_load") + " --threads 100000",
                 "--threads: 100000 is above the largest allowed, 1024");
  expect_refused(load + "--out-dir " + q(dir() / "never_load") + " --steady-window-s 0x1",
                 "--steady-window-s: '0x1' is not a number in [0, 10]");
  EXPECT_FALSE(fs::exists(out));
  // No width has a sample steady over 10 s: every width is named, and the rule that left them
  // out.
  expect_refused(load + "--out-dir " + q(dir() / "never_load") + " --steady-window-s 10",
                 "the 80 mm segments have 0 (u, kappa) tuples, the 65 mm segments 0, the 50 mm "
                 "segments 0, the 35 mm segments 0; expected at least 2 a width");
  expect_refused(load + "--out-dir " + q(dir() / "never_load") + " --steady-window-s 10 --posed",
                 "over the 10 s before it (--steady-window-s, --steady-band-psi) and every other "
                 "segment's curvature known (--posed)");
  EXPECT_FALSE(fs::exists(dir() / "never_load"));
}

TEST_F(ArmCli, AFailedLoadRunLeavesTheOutDirAsItWas) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  // Files of an earlier run, and a folder where the third width's (50 mm) network would be
  // staged: the run is refused before it trains, and nothing of the folder's is touched.
  const fs::path out = dir() / "load_all_or_nothing";
  fs::create_directories(out / "arm_load_50mm.pt.partial");
  io::write_file_atomic(out / "arm_load_50mm.pt.partial" / "in_the_way.txt", "x\n");
  for (const char* f : {"arm_load_80mm.pt", "arm_load_65mm.pt"}) {
    io::write_file_atomic(out / f, std::string("earlier ") + f + "\n");
  }
  const auto r = test::run_command(exe() + " -q train arm-load --data " + q(data()) +
                                   " --out-dir " + q(out) + " --epochs 1 --force");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((out / "arm_load_50mm.pt.partial").string()), std::string::npos) << r.err;
  // All or nothing: the earlier files are as they were, no new network and no partial file.
  for (const char* f : {"arm_load_80mm.pt", "arm_load_65mm.pt"}) {
    EXPECT_TRUE(io::read_file(out / f) == std::string("earlier ") + f + "\n") << f << " replaced";
  }
  std::set<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    left.insert(fs::relative(e.path(), out).generic_string());
  }
  EXPECT_EQ(left, (std::set<std::string>{"arm_load_50mm.pt.partial",
                                         "arm_load_50mm.pt.partial/in_the_way.txt",
                                         "arm_load_65mm.pt", "arm_load_80mm.pt"}));
  EXPECT_EQ(r.out.find(" mm (load states"), std::string::npos) << r.out;

  // Without the obstacle the same run writes all four, and a new nested --out-dir is made.
  fs::remove_all(out / "arm_load_50mm.pt.partial");
  const fs::path nested = out / "new" / "deeper";
  const auto ok = test::run_command(exe() + " -q train arm-load --data " + q(data()) +
                                    " --out-dir " + q(nested) + " --epochs 1");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  for (int w : {80, 65, 50, 35}) {
    const fs::path f = nested / ("arm_load_" + std::to_string(w) + "mm.pt");
    EXPECT_EQ(est::LoadModel::load(f.string()).width_mm(), w);
    EXPECT_FALSE(fs::exists(f.string() + ".partial")) << f;
  }
}

TEST(ArmCliFixture, TheCommittedLogsGoThroughTheEstimatorCalls) {
  // The calibration sweep: the classifier's input, finite, from the vented start to the relief.
  const ArmLog sweep =
      io::read_arm_log(fixture_dir() / "calibration" / "80-65-50" / "sweep_0000.csv");
  EXPECT_EQ(sweep.configuration, "80-65-50");
  EXPECT_GT(sweep.samples.size(), 300u);
  const est::SweepSequence f = est::sweep_features(sweep);
  ASSERT_EQ(f.steps, 100);
  float top = 0.0f, k_min = 1e9f, k_max = -1e9f;
  for (int i = 0; i < f.steps; ++i) {
    ASSERT_TRUE(std::isfinite(f.pressure(i)) && std::isfinite(f.curvature(i))) << i;
    top = std::max(top, f.pressure(i));
    k_min = std::min(k_min, f.curvature(i));
    k_max = std::max(k_max, f.curvature(i));
  }
  EXPECT_LT(f.pressure(0), 0.02f);
  EXPECT_GT(top, 0.95f);           // 11.8 psi of 12
  EXPECT_GT(k_max - k_min, 0.3f);  // the base bends by more than 1.5 1/m over the sweep

  // The training sweep: (u, kappa) tuples of every segment in its load state, and finite load
  // pressures against the quasistatic model of the committed characterisation.
  const ArmLog training =
      io::read_arm_log(fixture_dir() / "training" / "80-65-50" / "sweep_0000.csv");
  const std::vector<tools::LoadTuple> tuples = tools::load_tuples({training});
  const est::softarm::QuasistaticModel qs{est::softarm::ActuatorCurves(
      io::read_actuator_table(fixture_dir() / "characterisation.csv"))};
  std::map<std::pair<int, std::string>, int> count;
  for (const auto& t : tuples) {
    ASSERT_TRUE(std::isfinite(t.curvature_per_m));
    ASSERT_GT(t.pressure_psi, 0.2);
    ASSERT_LE(t.pressure_psi, 12.5);
    ASSERT_TRUE(std::isfinite(tools::load_pressure_psi(qs, t)));
    count[{t.width_mm, t.load_state}]++;
  }
  EXPECT_EQ(count.size(), 3u);
  // The steady samples are a part of the sweep: its holds between the valve's pulses.
  tools::LoadTupleOptions held;
  held.steady_window_s = 0.025;
  std::map<std::pair<int, std::string>, int> steady;
  for (const auto& t : tools::load_tuples({training}, held)) steady[{t.width_mm, t.load_state}]++;
  for (const auto& key : {std::pair<int, std::string>{80, "65-50"}, {65, "50"}, {50, "none"}}) {
    EXPECT_GT(count[key], 50) << key.first << " mm, " << key.second;
    EXPECT_GT(steady[key], 20) << key.first << " mm, " << key.second;
    EXPECT_LT(steady[key], count[key] / 2) << key.first << " mm, " << key.second;
  }
}

TEST(ArmLoadTuples, OnlyStepsWhereTheLiftPressureHeldBecomeTuples) {
  // A 120 Hz log of 80-65-50 whose base lift actuator ramps from 0 to 5 psi in 0.5 s, holds
  // (with 0.01 psi of sensor noise) for 0.2 s and vents; every other line stays at 0.
  ArmLog log;
  log.configuration = "80-65-50";
  log.segment_count = 3;
  const double dt = 1.0 / 120.0;
  std::vector<double> psi;
  for (int i = 0; i <= 60; ++i) psi.push_back(5.0 * i / 60.0);
  for (int i = 0; i < 24; ++i) psi.push_back(5.0 + (i % 2 == 0 ? 0.01 : -0.01));
  for (int i = 1; i <= 60; ++i) psi.push_back(5.0 - 5.0 * i / 60.0);
  for (std::size_t i = 0; i < psi.size(); ++i) {
    ArmSample x;
    x.stamp_s = static_cast<double>(i) * dt;
    x.configuration = log.configuration;
    x.command_psi.assign(6, 0.0);
    x.pressure_psi.assign(6, 0.0);
    x.pressure_psi[0] = psi[i];
    x.curvature_per_m = {0.4 * psi[i], 1.5, -0.5};
    log.samples.push_back(x);
  }
  // Steady: the 24 hold samples and the ramp's last one, less the first three, whose window
  // still reaches into the ramp (one ramp step is 0.083 psi, over the 0.05 psi band).
  tools::LoadTupleOptions held;
  held.steady_window_s = 0.025;  // three frames
  const auto steady = tools::load_tuples({log}, held);
  ASSERT_EQ(steady.size(), 24u - 3u + 1u);
  for (const auto& t : steady) {
    EXPECT_EQ(t.width_mm, 80);
    EXPECT_EQ(t.load_state, "65-50");
    EXPECT_NEAR(t.pressure_psi, 5.0, 0.011);
    // The pose a posed load network reads, from the same sample.
    EXPECT_EQ(t.pose.proximal_curvature_per_m, 0.0);
    EXPECT_EQ(t.pose.distal_curvature_per_m, (std::vector<double>{1.5, -0.5}));
  }
  // The pose around a middle and a tip segment: the curvatures below summed, those beyond it.
  const tools::SegmentPose middle = tools::segment_pose({1.0, 2.0, 4.0}, 1);
  EXPECT_EQ(middle.proximal_curvature_per_m, 1.0);
  EXPECT_EQ(middle.distal_curvature_per_m, (std::vector<double>{4.0}));
  const tools::SegmentPose tip = tools::segment_pose({1.0, 2.0, 4.0}, 2);
  EXPECT_EQ(tip.proximal_curvature_per_m, 3.0);
  EXPECT_TRUE(tip.distal_curvature_per_m.empty());
  // A segment mocap lost spoils the others' poses, not its own.
  EXPECT_FALSE(tools::pose_is_finite(tools::segment_pose({1.0, NAN, 4.0}, 0)));
  EXPECT_TRUE(tools::pose_is_finite(tools::segment_pose({1.0, NAN, 4.0}, 1)));
  // The default, window 0: every sample above 0.2 psi, as the seed used whole sweeps.
  std::size_t above = 0;
  for (double p : psi) above += p > 0.2 ? 1 : 0;
  EXPECT_EQ(tools::load_tuples({log}).size(), above);
  // A band wider than three ramp steps (0.25 psi) keeps the ramps too.
  tools::LoadTupleOptions wide = held;
  wide.steady_band_psi = 0.3;
  EXPECT_EQ(tools::load_tuples({log}, wide).size(), above);
  tools::LoadTupleOptions bad;
  bad.steady_window_s = -1.0;
  EXPECT_THROW(tools::load_tuples({log}, bad), std::invalid_argument);
  // `statebench train arm-load` selects as the runner does.
  tools::TrainArmLoadArgs args;
  EXPECT_EQ(args.effective_steady_window_s(), tools::LoadTupleOptions{}.steady_window_s);
  args.posed = true;  // the posed networks train on steady samples unless told otherwise
  EXPECT_EQ(args.effective_steady_window_s(), tools::kPosedSteadyWindow_s);
  args.steady_window_s = 0.0;
  EXPECT_EQ(args.effective_steady_window_s(), 0.0);
  EXPECT_EQ(tools::TrainArmLoadArgs{}.steady_band_psi, tools::LoadTupleOptions{}.steady_band_psi);
}

TEST(ArmCliFixture, ASimulatedSweepAndTheSameSweepReadFromDiskGiveTheSameInputs) {
  // The same estimator calls on the simulator's log in memory and on that log written and read
  // back: bit-identical features and tuples.
  sim::ArmSimOptions o;
  o.links_per_segment = 4;
  const sim::ArmSpec spec = sim::load_arm_spec(test::source_dir() / "models", "80-50-35", "test");
  const auto dir = test::scratch_dir("arm-cli-same");
  sim::ArmSimulator arm(spec, o, RandomStream(17));
  const ArmLog sweep = sim::calibration_sweep(arm, sim::SweepOptions{});
  io::write_arm_log(dir / "sweep.csv", sweep);
  const est::SweepSequence a = est::sweep_features(sweep);
  const est::SweepSequence b = est::sweep_features(io::read_arm_log(dir / "sweep.csv"));
  EXPECT_EQ(a.values, b.values);

  sim::ArmSimulator arm2(spec, o, RandomStream(18));
  sim::TrainingSweepOptions t;
  t.cycles_per_segment = 1;
  const ArmLog training = sim::training_sweep(arm2, t, RandomStream(19));
  io::write_arm_log(dir / "training.csv", training);
  const auto x = tools::load_tuples({training});
  const auto y = tools::load_tuples({io::read_arm_log(dir / "training.csv")});
  ASSERT_EQ(x.size(), y.size());
  ASSERT_GT(x.size(), 100u);
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(x[i].width_mm, y[i].width_mm);
    ASSERT_EQ(x[i].load_state, y[i].load_state);
    ASSERT_EQ(x[i].curvature_per_m, y[i].curvature_per_m);
    ASSERT_EQ(x[i].pressure_psi, y[i].pressure_psi);
  }
}

TEST(ArmCliFixture, TheLoadTrainerRunsOnTheCommittedLogs) {
  const auto dir = test::scratch_dir("arm-cli-fixture-train");
  const auto r = test::run_command(exe() + " train arm-load --data " + q(fixture_dir()) +
                                   " --out-dir " + q(dir / "w") + " --epochs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // No manifest: the data hash is that of the list of files read with their hashes.
  const fs::path d = fixture_dir();
  const std::string list =
      "characterisation.csv " + tools::sha256_file(d / "characterisation.csv") + "\n" +
      "training/80-65-50/sweep_0000.csv " +
      tools::sha256_file(d / "training" / "80-65-50" / "sweep_0000.csv") + "\n";
  for (const auto& [w, state] :
       {std::pair<int, std::string>{80, "65-50"}, {65, "50"}, {50, "none"}}) {
    const est::LoadModel m =
        est::LoadModel::load((dir / "w" / ("arm_load_" + std::to_string(w) + "mm.pt")).string());
    EXPECT_EQ(m.load_states(), std::vector<std::string>{state});
    EXPECT_EQ(m.data_hash(), tools::sha256_hex(list));
  }
}

TEST(ArmCliFixture, MalformedLogsStopTheLoadTrainerNamingFileAndLine) {
  const auto dir = test::scratch_dir("arm-cli-bad-load");
  const auto copy_fixture = [&](const std::string& name) {
    const fs::path d = dir / name;
    fs::create_directories(d / "training" / "80-65-50");
    fs::copy_file(fixture_dir() / "characterisation.csv", d / "characterisation.csv");
    fs::copy_file(fixture_dir() / "training" / "80-65-50" / "sweep_0000.csv",
                  d / "training" / "80-65-50" / "sweep_0000.csv");
    return d;
  };
  const auto train_load = [&](const fs::path& d) {
    return test::run_command(exe() + " train arm-load --data " + q(d) + " --out-dir " + q(d / "w") +
                             " --epochs 2");
  };

  const fs::path missing = copy_fixture("missing");
  const fs::path log1 = missing / "training" / "80-65-50" / "sweep_0000.csv";
  drop_column(log1, "curvature_per_m_1");
  auto r = train_load(missing);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(log1.string() + ":1: missing column 'curvature_per_m_1'"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(missing / "w"));

  const fs::path rewound = copy_fixture("rewound");
  const fs::path log2 = rewound / "training" / "80-65-50" / "sweep_0000.csv";
  rewind(log2, 11);
  r = train_load(rewound);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(log2.string() + ":11:1: field 1 ('time_s')"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("on line 10; expected strictly increasing times"), std::string::npos)
      << r.err;

  const fs::path table = copy_fixture("table");
  rewind(table / "characterisation.csv", 6, 1);  // the strain column of the wide layout
  r = train_load(table);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((table / "characterisation.csv").string() + ":6:2: field 2 ('strain')"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("expected strictly ascending strains"), std::string::npos) << r.err;
}

TEST(ArmCliFixture, MalformedLogsStopTheClassifierTrainerNamingFileAndLine) {
  // A log in another configuration's folder, and a non-monotonic validation sweep. The 80-50-35
  // logs are the fixture relabelled (three segments as well).
  const fs::path cal = test::scratch_dir("arm-cli-bad-classifier");
  const std::string text =
      io::read_file(fixture_dir() / "calibration" / "80-65-50" / "sweep_0000.csv");
  std::string relabelled = text;
  for (std::size_t at = 0; (at = relabelled.find("80-65-50", at)) != std::string::npos;) {
    relabelled.replace(at, 8, "80-50-35");
  }
  for (const char* kind : {"calibration", "validation"}) {
    io::write_file_atomic(cal / kind / "80-65-50" / "sweep_0000.csv", text);
    io::write_file_atomic(cal / kind / "80-50-35" / "sweep_0000.csv", relabelled);
  }
  const fs::path misplaced = cal / "calibration" / "80-50-35" / "sweep_0001.csv";
  io::write_file_atomic(misplaced, text);
  const auto train_clf = [&] {
    return test::run_command(exe() + " train arm-classifier --data " + q(cal) + " --out " +
                             q(cal / "c.pt") + " --epochs 2 --train-sweeps 4");
  };
  auto r = train_clf();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(misplaced.string() +
                       ":2: a log of configuration 80-65-50 in the folder of configuration "
                       "80-50-35; expected only logs of 80-50-35 there: move it to the folder of "
                       "80-65-50"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(cal / "c.pt"));
  fs::remove(misplaced);
  const fs::path bad = cal / "validation" / "80-50-35" / "sweep_0000.csv";
  rewind(bad, 40);
  r = train_clf();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad.string() + ":40:1: field 1 ('time_s')"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(cal / "c.pt"));
}

}  // namespace
}  // namespace sb
