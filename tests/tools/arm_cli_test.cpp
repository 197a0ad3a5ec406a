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
  EXPECT_EQ(clf.data_hash(), tools::sha256_file(data() / "manifest.json"));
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
  const std::string hash = tools::sha256_file(data() / "manifest.json");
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
                       ": a log of configuration 80-65-50 in the folder of configuration "
                       "80-50-35"),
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
