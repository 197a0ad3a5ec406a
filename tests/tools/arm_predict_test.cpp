// `statebench predict arm-configuration` and `predict arm-pressures`: the shipped networks applied
// to logs on disk and to goal poses, as a rig without the simulator would use them. The lab's
// sweeps are written by `statebench generate`; the commands the CLI prints are driven on the lab's
// simulated arm to see that they hold it at the goal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/actuator_table.hpp"
#include "core/io/arm_log.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/io/parse_util.hpp"
#include "core/scenario/schema.hpp"
#include "estimators/softarm/actuator_curves.hpp"
#include "estimators/softarm/load_model.hpp"
#include "estimators/softarm/quasistatic.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/softarm/arm_drive.hpp"
#include "tools/softarm/arm_setup.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
fs::path weights_dir() { return test::source_dir() / "models" / "weights"; }

// The default lab (arm seed 1, the shipped networks' segments, 10 links a segment): one recorded
// and two validation calibration sweeps of each configuration, and one training sweep.
constexpr const char* kLabScenario = R"(name: arm-predict-lab
runner: softarm
seed: 7
softarm:
  experiment: classification
  classification:
    recorded_sweeps: 1
    validation_sweeps: 2
  load_model:
    training_sweeps: 1
)";

class ArmPredict : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::scratch_dir("arm-predict"));
    std::ofstream(*dir_ / "lab.yaml") << kLabScenario;
    generated_ = new test::CommandResult(
        test::run_command(exe() + " -q generate " + q(*dir_ / "lab.yaml") + " --out " + q(data())));
  }
  static void TearDownTestSuite() {
    delete generated_;
    delete dir_;
  }
  static fs::path data() { return *dir_ / "data"; }
  static const fs::path& dir() { return *dir_; }
  static fs::path table() { return data() / "characterisation.csv"; }
  static std::string pressures(const std::string& args) {
    return exe() + " -q predict arm-pressures --actuators " + q(table()) + " " + args;
  }

  static fs::path* dir_;
  static test::CommandResult* generated_;
};
fs::path* ArmPredict::dir_ = nullptr;
test::CommandResult* ArmPredict::generated_ = nullptr;

// The command_psi_<i> columns of row `row` of a commands file.
std::vector<double> commands_of(const fs::path& file, std::size_t row = 0) {
  const io::CsvTable t = io::read_csv(file);
  std::vector<double> out;
  for (int i = 0;; ++i) {
    const auto it = std::find(t.header.begin(), t.header.end(), "command_psi_" + std::to_string(i));
    if (it == t.header.end()) break;
    out.push_back(t.number(row, static_cast<std::size_t>(it - t.header.begin())));
  }
  return out;
}

TEST_F(ArmPredict, TheShippedClassifierNamesTheArmOfEveryGeneratedSweep) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path out = dir() / "configurations.csv";
  const std::string cmd = exe() + " predict arm-configuration --weights " +
                          q(weights_dir() / "arm_classifier_lstm.pt") + " " +
                          q(data() / "calibration") + " " + q(data() / "validation") + " --out " +
                          q(out);
  const auto r = test::run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("9 of the 9 logs of a known configuration are classified as it"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.err.find("means little"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("  80-65-35         100.00 %   100.00 %      3"), std::string::npos)
      << r.out;
  // A training sweep is no calibration sweep: it is classified, and named as such.
  const auto training = test::run_command(exe() + " predict arm-configuration --weights " +
                                          q(weights_dir() / "arm_classifier_lstm.pt") + " " +
                                          q(data() / "training" / "80-65-50" / "sweep_0000.csv"));
  ASSERT_EQ(training.exit_code, 0) << training.err;
  EXPECT_NE(training.err.find("sweep_0000.csv: another actuator reaches"), std::string::npos)
      << training.err;

  // One row a sweep, in sorted order, each classified as the arm it was simulated on, with
  // probabilities that sum to 1.
  const io::CsvTable t = io::read_csv(out);
  ASSERT_EQ(t.header, (std::vector<std::string>{"log", "logged", "predicted", "p_80-65-50",
                                                "p_80-65-35", "p_80-50-35"}));
  ASSERT_EQ(t.row_count(), 9u);
  std::map<std::string, int> per_configuration;
  for (std::size_t i = 0; i < t.row_count(); ++i) {
    EXPECT_EQ(t.rows[i][2], t.rows[i][1]) << t.rows[i][0];
    EXPECT_NE(t.rows[i][0].find("/" + t.rows[i][1] + "/sweep_"), std::string::npos);
    double sum = 0.0, top = 0.0;
    for (std::size_t c = 3; c < 6; ++c) {
      sum += t.number(i, c);
      top = std::max(top, t.number(i, c));
    }
    EXPECT_NEAR(sum, 1.0, 1e-5) << t.rows[i][0];
    EXPECT_GT(top, 0.9) << t.rows[i][0];
    per_configuration[t.rows[i][1]]++;
  }
  EXPECT_EQ(per_configuration.size(), 3u);
  EXPECT_LT(t.rows[0][0], t.rows[8][0]);

  // An existing --out is refused and left as it was; --force replaces it with the same bytes.
  const std::string before = io::read_file(out);
  const auto refused = test::run_command(cmd);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--out " + out.string() + " exists; pass --force"), std::string::npos)
      << refused.err;
  EXPECT_EQ(io::read_file(out), before);
  const auto forced = test::run_command(cmd + " --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(io::read_file(out), before);
}

TEST_F(ArmPredict, BadLogsAndWeightsStopTheClassifierNamingTheFile) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path good = data() / "validation" / "80-65-50" / "sweep_0000.csv";
  const std::string clf = " --weights " + q(weights_dir() / "arm_classifier_lstm.pt");
  const fs::path bad = dir() / "bad";
  fs::create_directories(bad);

  // A log without the base's pressure column: the header line is named.
  std::ifstream in(good);
  std::string header, rest;
  std::getline(in, header);
  for (std::string l; std::getline(in, l);) rest += l + "\n";
  const auto column = header.find("pressure_psi_0,");
  ASSERT_NE(column, std::string::npos);
  std::string no_column = header;
  no_column.replace(column, 15, "pressure_psx_0,");
  io::write_file_atomic(bad / "unknown_column.csv", no_column + "\n" + rest);
  const fs::path out = dir() / "never.csv";
  const auto r1 = test::run_command(exe() + " predict arm-configuration" + clf + " " + q(good) +
                                    " " + q(bad / "unknown_column.csv") + " --out " + q(out));
  EXPECT_EQ(r1.exit_code, 2);
  EXPECT_NE(r1.err.find((bad / "unknown_column.csv").string() + ":1:"), std::string::npos)
      << r1.err;
  EXPECT_FALSE(fs::exists(out));  // no half of the predictions

  // A time that does not increase: its line is named.
  std::vector<std::string> lines;
  {
    std::ifstream again(good);
    for (std::string l; std::getline(again, l);) lines.push_back(l);
  }
  lines[5] = lines[3].substr(0, lines[3].find(',')) + lines[5].substr(lines[5].find(','));
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  io::write_file_atomic(bad / "time.csv", text);
  const auto r2 =
      test::run_command(exe() + " predict arm-configuration" + clf + " " + q(bad / "time.csv"));
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find((bad / "time.csv").string() + ":6:"), std::string::npos) << r2.err;

  // Weights that are not a classifier, a log that is not there, a folder without logs.
  const auto r3 = test::run_command(exe() + " predict arm-configuration --weights " +
                                    q(weights_dir() / "arm_load_80mm.pt") + " " + q(good));
  EXPECT_EQ(r3.exit_code, 2);
  EXPECT_NE(r3.err.find("arm_load_80mm.pt"), std::string::npos) << r3.err;
  const auto r4 = test::run_command(exe() + " predict arm-configuration" + clf + " " +
                                    q(dir() / "missing.csv"));
  EXPECT_EQ(r4.exit_code, 2);
  EXPECT_NE(r4.err.find("missing.csv: no such file"), std::string::npos) << r4.err;
  fs::create_directories(dir() / "empty");
  const auto r5 =
      test::run_command(exe() + " predict arm-configuration" + clf + " " + q(dir() / "empty"));
  EXPECT_EQ(r5.exit_code, 2);
  EXPECT_NE(r5.err.find("holds no .csv arm logs"), std::string::npos) << r5.err;
}

// An --out that names a file the command reads is refused, --force or not, and the file is kept;
// a value too large for the classifier's float inputs is named by its line.
TEST_F(ArmPredict, AnOutputOntoAnInputIsRefusedAndAHugeValueNamesItsLine) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path inputs = dir() / "inputs";
  fs::create_directories(inputs);
  const fs::path log = inputs / "sweep.csv", weights = inputs / "classifier.pt";
  const fs::path table_copy = inputs / "characterisation.csv", goals = inputs / "goals.csv";
  fs::copy_file(data() / "validation" / "80-65-50" / "sweep_0000.csv", log);
  fs::copy_file(weights_dir() / "arm_classifier_lstm.pt", weights);
  fs::copy_file(table(), table_copy);
  io::write_file_atomic(goals, "curvature_per_m_0,curvature_per_m_1,curvature_per_m_2\n1,2,3\n");
  const fs::path networks = inputs / "networks";
  fs::create_directories(networks);
  for (const char* w : {"80", "65", "50"}) {
    const std::string f = std::string("arm_posed_load_") + w + "mm.pt";
    fs::copy_file(weights_dir() / f, networks / f);
  }
  std::map<fs::path, std::string> before;
  for (const auto& e : fs::recursive_directory_iterator(inputs)) {
    if (e.is_regular_file()) before[e.path()] = io::read_file(e.path());
  }
  const auto expect_refused = [&](const std::string& cmd, const fs::path& target,
                                  const std::string& what) {
    const auto r = test::run_command(cmd + " --out " + q(target) + " --force");
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("--out " + target.string() + " would replace " + target.string() +
                         ", which this command reads (" + what + ")"),
              std::string::npos)
        << cmd << "\n"
        << r.err;
  };
  const std::string classify = exe() + " -q predict arm-configuration --weights " + q(weights);
  expect_refused(classify + " " + q(log), log, "an arm log");
  expect_refused(classify + " " + q(inputs), log, "an arm log");  // found in a folder
  expect_refused(classify + " " + q(log), weights, "the --weights file");
  const std::string drive = exe() + " -q predict arm-pressures --configuration 80-65-50 ";
  const std::string posed = " --load-dir " + q(networks);
  expect_refused(drive + "--actuators " + q(table_copy) + " --curvatures 1,2,3" + posed, table_copy,
                 "the --actuators table");
  expect_refused(drive + "--actuators " + q(table_copy) + " --goals " + q(goals) + posed, goals,
                 "the --goals file");
  expect_refused(drive + "--actuators " + q(table_copy) + " --curvatures 1,2,3" + posed,
                 networks / "arm_posed_load_65mm.pt", "a load network of --load-dir");
  for (const auto& [path, bytes] : before) EXPECT_EQ(io::read_file(path), bytes) << path;

  // A pressure beyond a float once scaled: the line and the value, not a neighbour's.
  std::vector<std::string> lines;
  {
    std::ifstream in(log);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  const std::size_t col = 8;  // pressure_psi_0
  std::vector<std::string> fields;
  {
    std::stringstream ss(lines[6]);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
  }
  ASSERT_GT(fields.size(), col);
  fields[col] = "1e300";
  lines[6].clear();
  for (std::size_t i = 0; i < fields.size(); ++i) lines[6] += (i ? "," : "") + fields[i];
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  const fs::path huge = dir() / "huge_pressure.csv";
  io::write_file_atomic(huge, text);
  const auto r = test::run_command(classify + " " + q(huge));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(huge.string() + ":7: sample 5: pressure 1e+300 psi is too large for the "
                                       "network's inputs"),
            std::string::npos)
      << r.err;
}

// --curvatures items, --max-psi, a goals file of another arm, a --load-dir that is no folder.
TEST_F(ArmPredict, MalformedGoalOptionsAreRefusedNamingTheItem) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path never = dir() / "never_goal_commands.csv";
  const auto expect_error = [&](const std::string& args, const std::string& message) {
    const auto e = test::run_command(pressures(args + " --out " + q(never)));
    EXPECT_EQ(e.exit_code, 2) << args << "\n" << e.err;
    EXPECT_NE(e.err.find(message), std::string::npos) << args << "\n" << e.err;
    EXPECT_EQ(e.err.find("internal error"), std::string::npos) << e.err;
    EXPECT_FALSE(fs::exists(never)) << args;
  };
  const std::string qs = "--configuration 80-65-50 --method quasistatic ";
  expect_error(qs + "--curvatures 1,,2,3", "--curvatures '1,,2,3': item 2 is empty");
  expect_error(qs + "--curvatures 1,2,3,", "--curvatures '1,2,3,': item 4 is empty");
  expect_error(qs + "--curvatures 0x10,2,3", "item 1 '0x10' is not a decimal number");
  expect_error(qs + "--curvatures '1;2;3'", "item 1 '1;2;3' is not a decimal number");
  expect_error(qs + "--curvatures 1e400,2,3", "item 1 '1e400' is not a decimal number");
  expect_error(qs + "--curvatures 1,2,3 --max-psi 0x5", "--max-psi: '0x5' is not a decimal number");
  expect_error(qs + "--curvatures 1,2,3 --max-psi 0",
               "--max-psi 0: expected a pressure in (0, 12]");
  expect_error(qs + "--curvatures 1,2,3 --max-psi 12.5", "--max-psi 12.5: expected a pressure");
  expect_error(qs + "--curvatures 1,2,3 --max-psi nan", "--max-psi nan: expected a pressure");
  const fs::path wider = dir() / "four_segment_goals.csv";
  io::write_file_atomic(wider,
                        "curvature_per_m_0,curvature_per_m_1,curvature_per_m_2,curvature_per_m_3\n"
                        "1,2,3,4\n");
  expect_error(qs + "--goals " + q(wider), wider.string() +
                                               ":1:4: column 'curvature_per_m_3' is no segment of "
                                               "--configuration 80-65-50");
  expect_error("--configuration 80-65-50 --curvatures 1,2,3 --load-dir " + q(dir() / "no_networks"),
               (dir() / "no_networks").string() + ": no such folder; expected --load-dir");
  expect_error("--configuration 80-65-50 --curvatures 1,2,3 --load-dir " + q(table()),
               table().string() + ": is not a folder; expected --load-dir");
  // The network's own error names its file once.
  const auto unknown_state = test::run_command(
      pressures("--configuration 80-65-50-35 --curvatures 1,2,3,4 --load-dir " + q(weights_dir())));
  EXPECT_EQ(unknown_state.exit_code, 2) << unknown_state.err;
  const std::string net = (weights_dir() / "arm_posed_load_80mm.pt").string();
  EXPECT_NE(unknown_state.err.find("error: " + net + ": unknown load state '65-50-35'"),
            std::string::npos)
      << unknown_state.err;
  // Spaces around the items are fine.
  const auto spaced = test::run_command(pressures(qs + "--curvatures ' 1, 2 ,3'"));
  EXPECT_EQ(spaced.exit_code, 0) << spaced.err;
}

// softarm.classification.logs: Experiment 1 scores the classifier on recorded sweeps, the
// scenario's way to gate a classifier on a rig's logs.
TEST_F(ArmPredict, AClassificationScenarioScoresTheClassifierOnRecordedLogs) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const auto scenario = [&](const fs::path& logs) {
    return "name: recorded-logs\nrunner: softarm\nseed: 3\nsoftarm:\n  experiment: "
           "classification\n  classification:\n    weights: " +
           (weights_dir() / "arm_classifier_lstm.pt").string() +
           "\n    validation_sweeps: 1\n    logs: " + logs.string() +
           "\nevaluate:\n  gates:\n    - {metric: "
           "classification.lstm.recorded_logs.mean_recall, min: 0.97}\n";
  };
  io::write_file_atomic(dir() / "recorded.yaml", scenario(data() / "validation"));
  const fs::path runs = dir() / "runs";
  const auto r =
      test::run_command(exe() + " -q run " + q(dir() / "recorded.yaml") + " --out " + q(runs));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  fs::path metrics;
  for (const auto& e : fs::recursive_directory_iterator(runs))
    if (e.path().filename() == "metrics.json") metrics = e.path();
  ASSERT_FALSE(metrics.empty());
  const auto m = nlohmann::json::parse(io::read_file(metrics))["classification"]["lstm"];
  const auto& logs = m["recorded_logs"];
  EXPECT_EQ(logs["logs"], 6);
  EXPECT_EQ(logs["mean_precision"], 1.0);
  EXPECT_EQ(logs["mean_recall"], 1.0);
  EXPECT_EQ(logs["confusion"], (nlohmann::json{{2, 0, 0}, {0, 2, 0}, {0, 0, 2}}));
  EXPECT_EQ(m["validation_sweeps"], 3);  // the simulated ones, scored apart

  // A folder of another configuration than the scenario's is an error naming it.
  const fs::path bad = dir() / "recorded_bad";
  fs::create_directories(bad / "80-65-36");
  io::write_file_atomic(dir() / "recorded_bad.yaml", scenario(bad));
  std::string log = io::read_file(data() / "validation" / "80-65-50" / "sweep_0000.csv");
  for (std::size_t at = log.find(",80-65-50,"); at != std::string::npos;
       at = log.find(",80-65-50,", at))
    log.replace(at, 10, ",80-65-36,");
  io::write_file_atomic(bad / "80-65-36" / "sweep_0000.csv", log);
  const auto e =
      test::run_command(exe() + " -q run " + q(dir() / "recorded_bad.yaml") + " --out " + q(runs));
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find((bad / "80-65-36").string() +
                       ": logs of configuration 80-65-36, which softarm.configurations does not "
                       "name"),
            std::string::npos)
      << e.err;
}

// The committed fixture is a log on disk as a rig would write it (tests/data/softarm/README.md).
TEST(ArmPredictFixture, TheCommittedCalibrationSweepIsClassifiedAsItsArm) {
  const auto r =
      test::run_command(exe() + " -q predict arm-configuration --weights " +
                        q(weights_dir() / "arm_classifier_lstm.pt") + " " +
                        q(test::source_dir() / "tests" / "data" / "softarm" / "calibration"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 of the 1 logs of a known configuration are classified as it"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("sweep_0000.csv  80-65-50"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;  // a calibration sweep: no warning
}

// The same sweep as a rig records it before it knows the arm: configuration 'unknown'. It is
// classified as before and counted as no known configuration; a trainer refuses it.
TEST(ArmPredictFixture, ASweepOfAnUnknownArmIsClassified) {
  const auto dir = test::scratch_dir("arm-predict-unknown");
  const auto fixture =
      test::source_dir() / "tests" / "data" / "softarm" / "calibration" / "80-65-50";
  std::string text = io::read_file(fixture / "sweep_0000.csv");
  std::size_t n = 0;
  for (std::size_t at = text.find(",80-65-50,"); at != std::string::npos;
       at = text.find(",80-65-50,", at)) {
    text.replace(at, 10, ",unknown,");
    ++n;
  }
  ASSERT_GT(n, 100u);
  std::filesystem::create_directories(dir / "rig");
  io::write_file_atomic(dir / "rig" / "sweep.csv", text);
  const auto r = test::run_command(exe() + " -q predict arm-configuration --weights " +
                                   q(weights_dir() / "arm_classifier_lstm.pt") + " " +
                                   q(dir / "rig" / "sweep.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("sweep.csv  80-65-50"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("not a class"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no log names one of the classifier's configurations"), std::string::npos)
      << r.out;
  // As a training log it is refused, named.
  std::filesystem::create_directories(dir / "data" / "calibration" / "80-65-50");
  io::write_file_atomic(dir / "data" / "calibration" / "80-65-50" / "sweep.csv", text);
  const auto t = test::run_command(exe() + " -q train arm-classifier --data " + q(dir / "data") +
                                   " --out " + q(dir / "c.pt"));
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("sweep.csv:2: a log of the unknown configuration in the folder of "
                       "configuration 80-65-50; write 80-65-50 in its configuration column if "
                       "that arm recorded it, or take the log out of the folder"),
            std::string::npos)
      << t.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "c.pt"));
}

tools::ArmLab default_lab() {
  scenario::Section root;
  tools::add_arm_lab_schema(root.add_section("softarm", "the lab"));
  const scenario::Value v =
      scenario::validate(scenario::parse_yaml("softarm: {}\n", "lab.yaml"), root).at("softarm");
  tools::ArmLab lab = tools::make_arm_lab(v, RandomStream(7));
  lab.drive.duration_s = 12.0;  // as the end-effector scenarios give a drive
  return lab;
}

// The mean |kappa - goal| over the segments after driving the lab's 80-65-50 arm to `commands`.
double curvature_error_per_m(const tools::ArmLab& lab, const std::vector<double>& commands,
                             const std::vector<double>& goal, std::size_t run) {
  auto sim = lab.simulator("predict-test", "80-65-50", run);
  const tools::ArmDriveResult r = tools::drive_to_pressures(*sim, commands, lab.drive);
  double sum = 0.0;
  for (std::size_t s = 0; s < goal.size(); ++s) sum += std::fabs(r.curvature_per_m[s] - goal[s]);
  return sum / static_cast<double>(goal.size());
}

TEST_F(ArmPredict, ThePosedNetworksCommandsHoldTheLabsArmAtTheGoal) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const tools::ArmLab lab = default_lab();
  // A reachable goal: the state the arm settles in with its lift actuators held at 7, 8, 5 psi.
  auto sim = lab.simulator("predict-goal", "80-65-50", 0);
  const tools::ArmDriveResult held =
      tools::drive_to_pressures(*sim, {7.0, 0.0, 8.0, 0.0, 5.0, 0.0}, lab.drive);
  const std::vector<double> goal = held.curvature_per_m;
  std::string list;
  for (double k : goal) list += (list.empty() ? "" : ",") + io::detail::to_text(k);

  const fs::path posed = dir() / "posed.csv", qs = dir() / "qs.csv";
  const auto rp =
      test::run_command(pressures("--configuration 80-65-50 --curvatures " + list + " --load-dir " +
                                  q(weights_dir()) + " --out " + q(posed)));
  ASSERT_EQ(rp.exit_code, 0) << rp.err;
  const auto rq = test::run_command(pressures(
      "--configuration 80-65-50 --method quasistatic --curvatures " + list + " --out " + q(qs)));
  ASSERT_EQ(rq.exit_code, 0) << rq.err;
  const std::vector<double> posed_cmd = commands_of(posed), qs_cmd = commands_of(qs);
  ASSERT_EQ(posed_cmd.size(), 6u);
  ASSERT_EQ(qs_cmd.size(), 6u);
  // Lift actuators only, within the valves' range; the segments that carry others need more than
  // the model of an unloaded segment gives.
  for (int s = 0; s < 3; ++s) {
    if (s < 2) {
      EXPECT_GT(posed_cmd[2 * s], qs_cmd[2 * s] + 0.5) << s;
    }
    EXPECT_LE(posed_cmd[2 * s], 12.0);
    EXPECT_EQ(posed_cmd[2 * s + 1], 0.0);
  }
  // Driven on the arm: the posed network's commands bring every segment near its goal, the
  // quasistatic model's alone leave it far below (here 0.022 and 0.28 1/m).
  const double e_posed = curvature_error_per_m(lab, posed_cmd, goal, 1);
  const double e_qs = curvature_error_per_m(lab, qs_cmd, goal, 2);
  std::printf("mean curvature error: posed network %.3f 1/m, quasistatic model alone %.3f 1/m\n",
              e_posed, e_qs);
  EXPECT_LT(e_posed, 0.1);
  EXPECT_GT(e_qs, 0.2);
  EXPECT_GT(e_qs, 4.0 * e_posed);
}

TEST_F(ArmPredict, PressureCommandsFollowTheModelsAndBadGoalsAreErrors) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const est::softarm::QuasistaticModel model{
      est::softarm::ActuatorCurves(io::read_actuator_table(table()))};

  // The quasistatic model alone: each command bends an unloaded segment exactly to its goal; a
  // negative goal goes to the opposite actuator.
  const fs::path qs = dir() / "round_trip.csv";
  const auto r = test::run_command(pressures(
      "--configuration 80-65-50 --method quasistatic --curvatures 1.5,2,-0.5 --out " + q(qs)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> c = commands_of(qs);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_NEAR(model.curvature_per_m(c[0], 0.08), 1.5, 1e-9);
  EXPECT_NEAR(model.curvature_per_m(c[2], 0.065), 2.0, 1e-9);
  EXPECT_NEAR(model.curvature_per_m(c[5], 0.05), 0.5, 1e-9);
  EXPECT_EQ(c[1], 0.0);
  EXPECT_EQ(c[3], 0.0);
  EXPECT_EQ(c[4], 0.0);

  // A goals file gives, row by row, what --curvatures gives for each goal.
  const fs::path goals = dir() / "goals.csv";
  io::write_file_atomic(goals,
                        "name,curvature_per_m_0,curvature_per_m_1,curvature_per_m_2\n"
                        "a,1.5,2,-0.5\nb,0.5,1,3\n");
  const fs::path from_file = dir() / "from_file.csv", one = dir() / "one.csv";
  const std::string load = " --load-dir " + q(weights_dir());
  ASSERT_EQ(test::run_command(pressures("--configuration 80-65-50 --goals " + q(goals) + load +
                                        " --out " + q(from_file)))
                .exit_code,
            0);
  ASSERT_EQ(test::run_command(pressures("--configuration 80-65-50 --curvatures 0.5,1,3" + load +
                                        " --out " + q(one)))
                .exit_code,
            0);
  EXPECT_EQ(commands_of(from_file, 1), commands_of(one));
  EXPECT_NE(commands_of(from_file, 0), commands_of(one));

  // A goal beyond what 12 psi reaches is clamped to 12 psi and said so.
  const auto far = test::run_command(pressures("--configuration 80-65-50 --curvatures 1,9,1" +
                                               load + " --out " + q(dir() / "far.csv")));
  ASSERT_EQ(far.exit_code, 0) << far.err;
  EXPECT_NE(far.out.find("(clamped)"), std::string::npos) << far.out;
  EXPECT_NE(far.err.find("9 1/m is beyond what 12 psi bends"), std::string::npos) << far.err;
  EXPECT_EQ(commands_of(dir() / "far.csv")[2], 12.0);

  // Bad goals and options: exit 2, the reason named, no file written.
  const fs::path never = dir() / "never_commands.csv";
  const auto expect_error = [&](const std::string& args, const std::string& message) {
    const auto e = test::run_command(pressures(args + " --out " + q(never)));
    EXPECT_EQ(e.exit_code, 2) << args;
    EXPECT_NE(e.err.find(message), std::string::npos) << args << "\n" << e.err;
    EXPECT_FALSE(fs::exists(never)) << args;
  };
  expect_error("--configuration 80-65-50 --curvatures 1,2" + load,
               "--curvatures: 2 values for the 3 segments of 80-65-50");
  expect_error("--configuration 50-65 --curvatures 1,2" + load, "wider than");
  expect_error("--configuration 80-65-50 --curvatures 1,nan,2" + load,
               "--curvatures: segment 1: curvature nan");
  expect_error("--configuration 80-65-50 --curvatures 1,2,3", "needs --load-dir");
  expect_error("--configuration 80-65-50 --curvatures 1,2,3 --method curvature-control" + load,
               "--method curvature-control: expected quasistatic");
  expect_error("--configuration 80-65-50" + load, "--curvatures K0,K1,... or the goals");
  expect_error("--configuration 80-65-50 --curvatures 1,2,3 --load-dir " + q(dir()),
               (dir() / "arm_posed_load_80mm.pt").string() + ": no such file");
  io::write_file_atomic(dir() / "short_goals.csv", "curvature_per_m_0,curvature_per_m_1\n1,2\n");
  expect_error("--configuration 80-65-50 --goals " + q(dir() / "short_goals.csv") + load,
               (dir() / "short_goals.csv").string() + ":1");
  io::write_file_atomic(dir() / "text_goals.csv",
                        "curvature_per_m_0,curvature_per_m_1,curvature_per_m_2\n1,2,3\n1,x,3\n");
  expect_error("--configuration 80-65-50 --goals " + q(dir() / "text_goals.csv") + load,
               (dir() / "text_goals.csv").string() + ":3:2");
  // A configuration whose load state the networks never saw (a 35 mm base carries nothing known).
  expect_error("--configuration 80-65-50-35 --curvatures 1,1,1,1" + load, "80mm.pt");
  // A goal that is not a number is named by file, line and segment.
  io::write_file_atomic(dir() / "inf_goals.csv",
                        "curvature_per_m_0,curvature_per_m_1,curvature_per_m_2\n1,2,3\n1,inf,3\n");
  expect_error("--configuration 80-65-50 --goals " + q(dir() / "inf_goals.csv") + load,
               (dir() / "inf_goals.csv").string() + ":3: segment 1: curvature inf");
  // A segment's curvature given twice: which one is the goal is not guessed.
  io::write_file_atomic(dir() / "twice_goals.csv",
                        "curvature_per_m_0,curvature_per_m_1,curvature_per_m_1,curvature_per_m_2\n"
                        "1,2,5,3\n");
  expect_error("--configuration 80-65-50 --goals " + q(dir() / "twice_goals.csv") + load,
               (dir() / "twice_goals.csv").string() +
                   ":1: column 'curvature_per_m_1' is given twice (fields 2 and 3)");
}

TEST_F(ArmPredict, AGoalTheNetworksCannotAnswerIsNamedAndNothingIsPrinted) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  // Load networks whose 65 mm one scales a curvature of 1 1/m to an input of 1e300 (infinite as
  // a float): its pressure is not finite for any goal that bends that segment.
  const fs::path nets = dir() / "unanswering_networks";
  fs::create_directories(nets);
  for (const char* f : {"arm_load_80mm.pt", "arm_load_50mm.pt"}) {
    fs::copy_file(weights_dir() / f, nets / f, fs::copy_options::overwrite_existing);
  }
  est::LoadModelScales tiny;
  tiny.curvature_scale_per_m = 1e-300;
  est::LoadModel(65, {"50"}, {}, tiny, 1).save((nets / "arm_load_65mm.pt").string());
  // The first goal leaves the 65 mm segment straight (an input of 0), the second bends it.
  const fs::path goals = dir() / "unanswered_goals.csv";
  io::write_file_atomic(goals,
                        "curvature_per_m_0,curvature_per_m_1,curvature_per_m_2\n"
                        "0.5,0,1\n0.5,1,1\n");
  const fs::path out = dir() / "unanswered_commands.csv";
  const auto r =
      test::run_command(pressures("--configuration 80-65-50 --method quasistatic+load "
                                  "--load-dir " +
                                  q(nets) + " --goals " + q(goals) + " --out " + q(out)));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(goals.string() + ":3: segment 1 (65 mm, curvature 1 1/m): quasistatic+load"
                                        " gives "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(" psi; expected a finite pressure"), std::string::npos) << r.err;
  // Nothing of the first goal was shown, no file written.
  EXPECT_EQ(r.out.find("goal 0"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  // --curvatures names itself the same way.
  const auto c =
      test::run_command(pressures("--configuration 80-65-50 --method quasistatic+load "
                                  "--load-dir " +
                                  q(nets) + " --curvatures 0.5,-2,1"));
  EXPECT_EQ(c.exit_code, 2) << c.err;
  EXPECT_NE(c.err.find("--curvatures: segment 1 (65 mm, curvature -2 1/m)"), std::string::npos)
      << c.err;
  // The same networks answer the goal that leaves that segment straight.
  const auto straight =
      test::run_command(pressures("--configuration 80-65-50 --method "
                                  "quasistatic+load --load-dir " +
                                  q(nets) + " --curvatures 0.5,0,1"));
  EXPECT_EQ(straight.exit_code, 0) << straight.err;
}

}  // namespace
}  // namespace sb
