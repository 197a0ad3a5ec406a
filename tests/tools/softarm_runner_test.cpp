// The soft-arm runner end to end through the CLI: a small end-effector experiment (train the
// classifier and the load networks, calibrate, classify, drive), its safety limit, its figures,
// reproducibility, and the rejected inputs of the issue.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

std::filesystem::path only_subfolder(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> found;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_directory()) found.push_back(e.path());
  EXPECT_EQ(found.size(), 1u) << dir;
  return found.empty() ? dir : found.front();
}

const char* kSmall = R"(name: softarm-small
runner: softarm
seed: 3
softarm:
  experiment: end-effector
  configurations: [80-65-50, 80-50-35]
  control: {duration_s: 12}
  classification:
    recorded_sweeps: 4
    train_sweeps: 24
    validation_sweeps: 3
    classifiers: [lstm]
    epochs: 3
  load_model:
    training_sweeps: 1
    epochs: 20
  end_effector:
    goals: 2
)";

TEST(SoftarmRunner, SmallEndEffectorRunStaysInTheSafeRangeAndReproduces) {
  const auto dir = test::scratch_dir("softarm-small");
  std::ofstream(dir / "small.yaml") << kSmall;
  nlohmann::json m[2];
  for (int k = 0; k < 2; ++k) {
    const auto out = dir / ("runs" + std::to_string(k));
    const auto r = test::run_command(exe() + " run " + q(dir / "small.yaml") + " --out " + q(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto sc = only_subfolder(out) / "softarm-small";
    for (const char* f : {"metrics.json", "report.html", "end_effector_error.png", "arm_pose.png",
                          "models/arm_classifier_lstm.pt", "models/arm_load_80mm.pt"}) {
      EXPECT_TRUE(std::filesystem::exists(sc / f)) << f;
    }
    m[k] = nlohmann::json::parse(io::read_file(sc / "metrics.json"));
  }
  const nlohmann::json& e = m[0]["end_effector"];
  // No commanded pressure leaves the actuators' 0-12 psi rating.
  EXPECT_LE(e["max_commanded_psi"].get<double>(), 12.0);
  EXPECT_GT(e["max_commanded_psi"].get<double>(), 0.5);
  // The load matters: the quasistatic model alone leaves the segments far from their goal
  // curvatures (19-90 times curvature control's error on this seed) and the tip farther from the
  // target, and from the held goal state's own tip (15-56 times); every method's error is a
  // finite distance of the order of the arm's size.
  for (const char* c : {"80-65-50", "80-50-35"}) {
    const double cc = e[c]["curvature-control"]["mean"].get<double>();
    const double qs = e[c]["quasistatic"]["mean"].get<double>();
    const double cc_k = e[c]["curvature-control"]["curvature_error_per_m"]["mean"].get<double>();
    const double qs_k = e[c]["quasistatic"]["curvature_error_per_m"]["mean"].get<double>();
    EXPECT_GT(cc, 0.0) << c;
    EXPECT_LT(cc, 30.0) << c;
    EXPECT_GT(qs, cc) << c;
    EXPECT_GT(qs_k, 4.0 * cc_k) << c;
    const double cc_tip = e[c]["curvature-control"]["goal_tip_error_cm"]["mean"].get<double>();
    const double qs_tip = e[c]["quasistatic"]["goal_tip_error_cm"]["mean"].get<double>();
    EXPECT_LT(cc_tip, 2.0) << c;
    EXPECT_GT(qs_tip, 4.0 * cc_tip) << c;
    // The targets' comparisons, as the scenarios gate them.
    const nlohmann::json& q = e[c]["quasistatic"];
    EXPECT_DOUBLE_EQ(q["minus_curvature_control_cm"].get<double>(), qs - cc) << c;
    EXPECT_DOUBLE_EQ(q["over_curvature_control"].get<double>(), qs / cc) << c;
    EXPECT_DOUBLE_EQ(q["goal_tip_error_cm"]["over_curvature_control"].get<double>(),
                     qs_tip / cc_tip)
        << c;
    EXPECT_FALSE(e[c]["curvature-control"].contains("over_curvature_control")) << c;
  }
  // Same scenario and seed, same numbers (the run's timing lives outside metrics.json).
  EXPECT_EQ(m[0]["end_effector"].dump(), m[1]["end_effector"].dump());
  EXPECT_EQ(m[0]["load_fit"].dump(), m[1]["load_fit"].dump());
}

TEST(SoftarmRunner, HeldPressureGoalsAreStatesCurvatureControlReaches) {
  // Each goal is the state the arm settled in under random held pressures, so curvature control
  // comes close to it; so it does to goals drawn per segment from the sweeps' curvature ranges,
  // now that its inner pressure loop lets the valves settle (on this seed, 4-link arms: 0.13 and
  // 0.11 1/m; deciding on each reading alone starves the pump and leaves 0.41 on the latter).
  const auto dir = test::scratch_dir("softarm-goals");
  const std::string base =
      R"(runner: softarm
seed: 5
softarm:
  experiment: end-effector
  simulation: {links_per_segment: 4}
  control: {duration_s: 12}
  classification: {weights: )" +
      (test::source_dir() / "models" / "weights" / "arm_classifier_lstm.pt").string() +
      R"(, validation_sweeps: 1}
  load_model: {training_sweeps: 1, weights_dir: )" +
      (test::source_dir() / "models" / "weights").string() + R"(}
  end_effector:
    goals: 2
    methods: [curvature-control]
)";
  double k[2] = {0.0, 0.0};  // the mean over the configurations
  int i = 0;
  for (const char* poses : {"held-pressures", "curvature-ranges"}) {
    const auto file = dir / (std::string(poses) + ".yaml");
    std::ofstream(file) << "name: goals\n" << base << "    goal_poses: " << poses << "\n";
    const auto out = dir / (std::string("runs-") + poses);
    const auto r = test::run_command(exe() + " run " + q(file) + " --out " + q(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto m =
        nlohmann::json::parse(io::read_file(only_subfolder(out) / "goals" / "metrics.json"));
    for (const char* c : {"80-65-50", "80-65-35", "80-50-35"}) {
      k[i] +=
          m["end_effector"][c]["curvature-control"]["curvature_error_per_m"]["mean"].get<double>() /
          3.0;
    }
    ++i;
  }
  EXPECT_LT(k[0], 0.25);
  EXPECT_LT(k[1], 0.25);
  std::ofstream(dir / "psi.yaml") << "name: psi\n"
                                  << base << "    goal_min_psi: 9\n    goal_max_psi: 4\n";
  const auto r = test::run_command(exe() + " validate " + q(dir / "psi.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("psi.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("goal_min_psi must be below goal_max_psi"), std::string::npos) << r.err;
}

TEST(SoftarmRunner, AClassifierIsScoredOnSegmentsItNeverSaw) {
  // The shipped LSTM knows the lab's own segments (arm seed 1) and scores their sweeps; another
  // lab's segments (arm seed 2) move the calibration sweep more than the load does, and it puts
  // them all in one class. A classifier trained on two sets of segments validates on both.
  const auto dir = test::scratch_dir("softarm-segment-sets");
  std::ofstream(dir / "shipped.yaml")
      << "name: shipped\nrunner: softarm\nseed: 4\nsoftarm:\n  experiment: classification\n"
      << "  classification:\n    weights: "
      << (test::source_dir() / "models" / "weights" / "arm_classifier_lstm.pt").string()
      << "\n    validation_sweeps: 2\n    held_out_segment_sets: 1\n    held_out_sweeps: 2\n";
  auto r = test::run_command(exe() + " run " + q(dir / "shipped.yaml") + " --out " +
                             q(dir / "runs-shipped"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto m = nlohmann::json::parse(
      io::read_file(only_subfolder(dir / "runs-shipped") / "shipped" / "metrics.json"));
  EXPECT_EQ(m["classification"]["lstm"]["accuracy"].get<double>(), 1.0);
  EXPECT_EQ(m["classification"]["lstm"]["validation_sweeps"], 6);
  const auto& held = m["classification"]["lstm"]["held_out"];
  EXPECT_EQ(held["arm_seeds"], nlohmann::json::array({2}));
  EXPECT_EQ(held["sweeps"], 6);
  EXPECT_LT(held["accuracy"].get<double>(), 0.5);

  std::ofstream(dir / "two.yaml")
      << "name: two\nrunner: softarm\nseed: 4\nsoftarm:\n  experiment: classification\n"
      << "  simulation: {links_per_segment: 4}\n  save_models: false\n  classification:\n"
      << "    classifiers: [fc]\n    segment_sets: 2\n    recorded_sweeps: 2\n"
      << "    train_sweeps: 4\n    validation_sweeps: 1\n    epochs: 2\n";
  r = test::run_command(exe() + " run " + q(dir / "two.yaml") + " --out " + q(dir / "runs-two"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  m = nlohmann::json::parse(
      io::read_file(only_subfolder(dir / "runs-two") / "two" / "metrics.json"));
  EXPECT_EQ(m["classification"]["fc"]["arm_seeds"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(m["classification"]["fc"]["validation_sweeps"], 6);
  EXPECT_FALSE(m["classification"]["fc"].contains("held_out"));
}

TEST(SoftarmRunner, BadConfigurationsAreRejectedWithTheirLine) {
  const auto dir = test::scratch_dir("softarm-bad");
  std::ofstream(dir / "wider.yaml") << "name: wider\nrunner: softarm\nsoftarm:\n"
                                       "  configurations: [80-65-50, 65-80-35]\n";
  auto r = test::run_command(exe() + " validate " + q(dir / "wider.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("wider.yaml:4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wider than the segment below it"), std::string::npos) << r.err;
  std::ofstream(dir / "unknown.yaml") << "name: unknown\nrunner: softarm\nsoftarm:\n"
                                         "  configurations: [80-65-45]\n";
  r = test::run_command(exe() + " validate " + q(dir / "unknown.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("45"), std::string::npos) << r.err;
  std::ofstream(dir / "method.yaml") << "name: method\nrunner: softarm\nsoftarm:\n"
                                        "  end_effector:\n    methods: [quasistatic, magic]\n";
  r = test::run_command(exe() + " validate " + q(dir / "method.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("method.yaml:5"), std::string::npos) << r.err;
}

// What makes a run impossible is named before anything is simulated: a classifier to train on
// one configuration, or weights whose classes are not the scenario's configurations. Generating
// the scenario's data trains nothing and is not refused.
TEST(SoftarmRunner, ClassifiersThatCannotServeTheRunAreRejectedBeforeSimulating) {
  const auto dir = test::scratch_dir("softarm-classes");
  std::ofstream(dir / "one.yaml") << "name: one\nrunner: softarm\nsoftarm:\n"
                                     "  experiment: classification\n"
                                     "  configurations: [80-65-50]\n"
                                     "  simulation: {links_per_segment: 4}\n"
                                     "  classification: {recorded_sweeps: 1, train_sweeps: 1, "
                                     "validation_sweeps: 1}\n";
  auto r = test::run_command(exe() + " run " + q(dir / "one.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("one.yaml:5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("needs at least two in softarm.configurations"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(only_subfolder(dir / "runs") / "one"));
  r = test::run_command(exe() + " generate " + q(dir / "one.yaml") + " --out " + q(dir / "data"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "data" / "validation" / "80-65-50"));
  const auto weights = test::source_dir() / "models" / "weights" / "arm_classifier_lstm.pt";
  std::ofstream(dir / "two.yaml") << "name: two\nrunner: softarm\nsoftarm:\n"
                                     "  configurations: [80-65-50, 80-50-35]\n"
                                     "  classification: {weights: "
                                  << q(weights) << "}\n";
  r = test::run_command(exe() + " run " + q(dir / "two.yaml") + " --out " + q(dir / "runs2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("arm_classifier_lstm.pt: the classifier's classes (80-65-50, 80-65-35, "
                       "80-50-35) do not match softarm.configurations of the scenario "
                       "(80-65-50, 80-50-35)"),
            std::string::npos)
      << r.err;
}

// An arm that cannot be swept (pressure sensors of 0.1 psi full scale never read a lift actuator
// above the 0.2 psi the load data needs) stops with the segment named, exit 2, not an internal
// error.
TEST(SoftarmRunner, TrainingSweepsWithoutSamplesOfASegmentAreAnError) {
  const auto models = test::copy_of_arm_specs("softarm-unswept");
  const auto dir = test::scratch_dir("softarm-unswept-run");
  {
    const auto path = models / "arms" / "pneumatics.yaml";
    std::string text = io::read_file(path);
    const std::string from = "range_psi: 15.0";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "range_psi: 0.1");
    io::write_file_atomic(path, text);
  }
  std::ofstream(dir / "unswept.yaml") << "name: unswept\nrunner: softarm\nsoftarm:\n"
                                         "  experiment: load-model\n"
                                         "  configurations: [80-65-50]\n"
                                         "  simulation: {links_per_segment: 4}\n"
                                         "  load_model: {training_sweeps: 1}\n";
  const auto r = test::run_command("STATEBENCH_MODELS=" + q(models) + " " + exe() + " run " +
                                   q(dir / "unswept.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("unswept.yaml:7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("give no sample of its 80 mm segment (load state 65-50)"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

// A list that names something twice is refused at the repeat, with the first place named, by
// validate, run and generate alike: a repeated method made a table row of twice the columns (an
// internal error), a repeated configuration a classifier of two equal classes (another) and a
// dataset whose second copy overwrote the first.
TEST(SoftarmRunner, ListsThatNameSomethingTwiceAreRejectedAtTheRepeat) {
  const auto dir = test::scratch_dir("softarm-twice");
  const auto scenario = [&](const std::string& name, const std::string& body) {
    std::ofstream(dir / (name + ".yaml")) << "name: " << name << "\nrunner: softarm\nsoftarm:\n"
                                          << body;
    return q(dir / (name + ".yaml"));
  };
  const std::string methods =
      scenario("methods", "  end_effector:\n    methods: [quasistatic,\n      quasistatic]\n");
  auto r = test::run_command(exe() + " validate " + methods);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("methods.yaml:6:7: softarm.end_effector.methods lists 'quasistatic' twice "
                       "(first at "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("methods.yaml:5:15); name each once"), std::string::npos) << r.err;
  r = test::run_command(exe() + " run " + methods + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;

  const std::string configurations =
      scenario("configurations",
               "  experiment: classification\n  configurations: [80-65-50, 80-65-50]\n"
               "  classification: {recorded_sweeps: 1, train_sweeps: 1, validation_sweeps: 1}\n"
               "  load_model: {training_sweeps: 1}\n");
  for (const std::string& command :
       {" validate " + configurations, " run " + configurations + " --out " + q(dir / "runs"),
        " generate " + configurations + " --out " + q(dir / "data")}) {
    r = test::run_command(exe() + command);
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("configurations.yaml:5:30: softarm.configurations lists '80-65-50' twice"),
              std::string::npos)
        << command << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "data"));
  EXPECT_FALSE(std::filesystem::exists(dir / "data.partial"));

  for (const std::string& key :
       {std::string("classification.classifiers=[lstm,fc,lstm]"),
        std::string("load_model.methods=[quasistatic,surface-fit,quasistatic]")}) {
    r = test::run_command(exe() + " validate " + methods + " --set softarm." + key +
                          " --set softarm.end_effector.methods=[quasistatic]");
    EXPECT_EQ(r.exit_code, 2) << key << ": " << r.err;
    EXPECT_NE(r.err.find("--set softarm." + key.substr(0, key.find('=')) + ":1:"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("twice"), std::string::npos) << r.err;
  }
}

// An experiment with nothing to train or drive is refused by validate: a classification
// experiment without classifiers or weights crashed after simulating its sweeps, and an empty
// method list ran and reported nothing.
TEST(SoftarmRunner, AnExperimentWithNothingToTrainOrDriveIsRejected) {
  const auto dir = test::scratch_dir("softarm-nothing");
  std::ofstream(dir / "none.yaml") << "name: none\nrunner: softarm\nsoftarm:\n"
                                      "  experiment: classification\n"
                                      "  configurations: [80-65-50, 80-50-35]\n"
                                      "  simulation: {links_per_segment: 4}\n"
                                      "  classification:\n"
                                      "    recorded_sweeps: 1\n"
                                      "    train_sweeps: 1\n"
                                      "    validation_sweeps: 1\n"
                                      "    classifiers: []\n";
  auto r = test::run_command(exe() + " run " + q(dir / "none.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("none.yaml:11:18: the classification experiment needs a classifier to "
                       "train in classification.classifiers, or classification.weights"),
            std::string::npos)
      << r.err;
  for (const std::string& experiment : {std::string("load-model"), std::string("end-effector")}) {
    const std::string section = experiment == "load-model" ? "load_model" : "end_effector";
    r = test::run_command(exe() + " validate " + q(dir / "none.yaml") +
                          " --set softarm.experiment=" + experiment + " --set softarm." + section +
                          ".methods=[] --set 'softarm.classification.classifiers=[lstm]'");
    EXPECT_EQ(r.exit_code, 2) << experiment << ": " << r.err;
    EXPECT_NE(r.err.find("--set softarm." + section + ".methods:1:1: the " + experiment +
                         " experiment needs at least one method in " + section + ".methods"),
              std::string::npos)
        << r.err;
  }
}

// Clocks no run can keep: motion-capture frames faster than the physics steps (each frame needs
// a step of its own; the sweep stopped with two samples of one time), and a drive shorter than
// one valve decision (it drove nothing and reported the arm's start). Validate names the key the
// scenario gives.
TEST(SoftarmRunner, ClocksNoRunCanKeepAreRejectedAtTheirKey) {
  const auto dir = test::scratch_dir("softarm-clocks");
  std::ofstream(dir / "clocks.yaml") << "name: clocks\nrunner: softarm\nsoftarm:\n"
                                        "  experiment: classification\n"
                                        "  simulation:\n"
                                        "    physics_dt_s: 0.01\n";
  auto r = test::run_command(exe() + " validate " + q(dir / "clocks.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("clocks.yaml:6:5: softarm.simulation.mocap_rate_hz (120 hz) is faster "
                       "than the physics steps of softarm.simulation.physics_dt_s (0.01 s, 100 "
                       "hz)"),
            std::string::npos)
      << r.err;
  r = test::run_command(exe() + " validate " + q(dir / "clocks.yaml") +
                        " --set softarm.simulation.mocap_rate_hz=1000");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--set softarm.simulation.mocap_rate_hz:1:1: "), std::string::npos) << r.err;
  // As fast as the steps is the fastest allowed.
  r = test::run_command(exe() + " validate " + q(dir / "clocks.yaml") +
                        " --set softarm.simulation.mocap_rate_hz=100");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = test::run_command(exe() + " validate " + q(dir / "clocks.yaml") +
                        " --set softarm.simulation.physics_dt_s=0.001"
                        " --set softarm.control.rate_hz=10 --set softarm.control.duration_s=0.05");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--set softarm.control.duration_s:1:1: softarm.control.duration_s (0.05 "
                       "s) is shorter than one valve decision of softarm.control.rate_hz (10 hz)"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace sb
