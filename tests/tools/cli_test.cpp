// End-to-end tests of the statebench executable: exit codes, messages, and the numbers it reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "core/io/atomic_file.hpp"
#include "core/io/kitti.hpp"
#include "estimators/common/dead_reckoning.hpp"
#include "sim/platform/odometry_sensor.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
std::filesystem::path kitti07() { return test::real_data_dir() / "kitti_poses" / "07.txt"; }

nlohmann::json read_json(const std::filesystem::path& p) {
  return nlohmann::json::parse(io::read_file(p));
}

std::filesystem::path only_subfolder(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> found;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_directory()) found.push_back(e.path());
  EXPECT_EQ(found.size(), 1u) << dir;
  return found.empty() ? dir : found.front();
}

TEST(CliBasics, VersionAndUsageErrors) {
  auto r = test::run_command(exe() + " --version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "statebench 0.1.0\n");
  r = test::run_command(exe() + " frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
  r = test::run_command(exe() + " eval traj --gt only.txt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--est"), std::string::npos) << r.err;
}

// The help names --seed beside --set only where the command takes --seed (run, generate), and
// --figures says it serves sonar scenarios too (their fan images).
TEST(CliBasics, HelpOfSetAndFiguresMatchesWhatTheCommandTakes) {
  for (const char* command : {"validate", "eval gates"}) {
    const auto r = test::run_command(exe() + " " + command + " --help");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.out.find("--set KEY=VALUE"), std::string::npos) << command << "\n" << r.out;
    EXPECT_EQ(r.out.find("--seed"), std::string::npos) << command << "\n" << r.out;
  }
  for (const char* command : {"run", "generate"}) {
    const auto r = test::run_command(exe() + " " + command + " --help");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.out.find("applied in order before --seed"), std::string::npos) << command << "\n"
                                                                               << r.out;
  }
  const auto g = test::run_command(exe() + " generate --help");
  EXPECT_NE(g.out.find("or the sonar stream's fan images"), std::string::npos) << g.out;
}

TEST(CliValidate, EveryShippedScenarioIsValid) {
  std::string files;
  for (const char* dir : {"scenarios/ci", "scenarios/demo", "scenarios/lidar", "scenarios/softarm",
                          "scenarios/sonar"}) {
    for (const auto& e : std::filesystem::directory_iterator(test::source_dir() / dir))
      if (e.path().extension() == ".yaml") files += " " + q(e.path());
  }
  const auto r = test::run_command(exe() + " validate" + files);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(": ok (scenario 'kitti07-identity', runner 'trajectory')"),
            std::string::npos)
      << r.out;
}

TEST(CliValidate, TypoNamesFileLineColumnAndNearestKey) {
  const auto dir = test::scratch_dir("cli-typo");
  std::ofstream(dir / "bad.yaml") << "name: typo\nrunner: trajectory\ntrajectory:\n"
                                     "  ground_truth:\n    poses: x.txt\n  first_frme: 3\n";
  const auto r = test::run_command(exe() + " validate " + q(dir / "bad.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:6:3: unknown key 'first_frme' in 'trajectory'; did you mean "
                       "'first_frame'?"),
            std::string::npos)
      << r.err;
  std::ofstream(dir / "runner.yaml") << "name: x\nrunner: trajectroy\n";
  const auto r2 = test::run_command(exe() + " validate " + q(dir / "runner.yaml"));
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("runner.yaml:2:9: 'runner' must be one of trajectory, lidar, odometry, "
                        "softarm, sonar; got 'trajectroy' "
                        "(did you mean 'trajectory'?)"),
            std::string::npos)
      << r2.err;
}

TEST(CliEvalTraj, GroundTruthAgainstItselfIsZero) {
  const auto dir = test::scratch_dir("cli-eval-self");
  const auto out = dir / "metrics.json";
  const auto r = test::run_command(exe() + " eval traj --gt " + q(kitti07()) + " --est " +
                                   q(kitti07()) + " --format kitti --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("KITTI drift"), std::string::npos) << r.out;
  const auto m = read_json(out);
  EXPECT_EQ(m["frames"]["matched"], 1101);
  EXPECT_LT(m["ate"]["rmse_m"].get<double>(), 1e-9);
  EXPECT_LT(m["rpe"]["translation_m"]["max"].get<double>(), 1e-9);
  EXPECT_EQ(m["kitti"]["translation_pct"].get<double>(), 0.0);
  EXPECT_LT(m["kitti"]["rotation_deg_per_100m"].get<double>(), 1e-6);
  EXPECT_GT(m["kitti"]["segments"].get<int>(), 100);
}

TEST(CliEvalTraj, ReportsAnInjectedDriftWithinOnePercent) {
  // A copy of sequence 07 that climbs 2 cm for every metre driven (2 % of the distance).
  const auto dir = test::scratch_dir("cli-eval-drift");
  const Trajectory gt = io::read_kitti_trajectory(kitti07());
  sim::OdometryDriftSpec spec;
  spec.vertical_drift_m_per_m = 0.02;
  spec.up_axis = Eigen::Vector3d(0, -1, 0);
  RandomStream rng(1);
  const Trajectory drifted =
      est::integrate(gt.poses.front(), sim::simulate_odometry(gt, spec, rng), gt.stamps_s);
  io::write_kitti_poses(dir / "drifted.txt", drifted.poses);

  const auto r = test::run_command(exe() + " eval traj --gt " + q(kitti07()) + " --est " +
                                   q(dir / "drifted.txt") + " --out " + q(dir / "m.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double reported = read_json(dir / "m.json")["kitti"]["translation_pct"].get<double>();
  EXPECT_NEAR(reported, 2.0, 0.02) << "reported " << reported << " % for 2 % injected";
  EXPECT_NE(reported, 2.0);  // segment ends overshoot their length a little; never exactly equal
}

TEST(CliEvalTraj, BadEstimateFileIsExitTwoWithLineAndNoOutput) {
  const auto dir = test::scratch_dir("cli-eval-bad");
  std::ofstream(dir / "bad.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 zero 0 0 1 0\n";
  const auto r = test::run_command(exe() + " eval traj --gt " + q(kitti07()) + " --est " +
                                   q(dir / "bad.txt") + " --out " + q(dir / "m.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.txt:2:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
}

TEST(CliEvalTraj, RefusesToOverwriteMetrics) {
  const auto dir = test::scratch_dir("cli-eval-overwrite");
  std::ofstream(dir / "m.json") << "mine";
  const std::string cmd = exe() + " eval traj --gt " + q(kitti07()) + " --est " + q(kitti07()) +
                          " --out " + q(dir / "m.json");
  auto r = test::run_command(cmd);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists; pass --force"), std::string::npos) << r.err;
  EXPECT_EQ(io::read_file(dir / "m.json"), "mine");
  r = test::run_command(cmd + " --force");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(io::read_file(dir / "m.json"), "mine");
}

// eval traj never replaces what it reads, not even with --force, and refuses a symbolic link to
// nothing without --force.
TEST(CliEvalTraj, NeverReplacesAnInputOrALinkToNothing) {
  const auto dir = test::scratch_dir("cli-eval-inputs");
  const std::string poses = io::read_file(kitti07());
  io::write_file_atomic(dir / "gt.txt", poses);
  const std::string cmd =
      exe() + " eval traj --gt " + q(dir / "gt.txt") + " --est " + q(kitti07()) + " --out ";
  auto r = test::run_command(cmd + q(dir / "." / "gt.txt") + " --force");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(" would replace " + (dir / "gt.txt").string() +
                       ", which this command reads (a trajectory, times or calib file)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(io::read_file(dir / "gt.txt"), poses);
  std::filesystem::create_symlink(dir / "elsewhere.json", dir / "link.json");
  r = test::run_command(cmd + q(dir / "link.json"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + (dir / "link.json").string() + " exists; pass --force"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.json"));
}

class CliRun : public ::testing::Test {
 protected:
  std::filesystem::path scenario(const std::string& name) {
    return test::source_dir() / "scenarios" / "ci" / name;
  }
};

TEST_F(CliRun, PassingScenarioWritesTheWholeRunFolder) {
  const auto out = test::scratch_dir("cli-run-pass");
  const auto r = test::run_command(exe() + " run " + q(scenario("kitti07_vertical_drift.yaml")) +
                                   " --out " + q(out) + " --junit " + q(out / "j.xml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto run_dir = only_subfolder(out);
  EXPECT_NE(r.out.find("run folder: " + run_dir.string()), std::string::npos) << r.out;
  const auto sc = run_dir / "kitti07-vertical-drift";
  for (const char* f :
       {"scenario.resolved.yaml", "metrics.json", "report.html", "trajectory-error.csv",
        "trajectory-error.md", "trajectory.png", "kitti_drift.png"}) {
    EXPECT_TRUE(std::filesystem::exists(sc / f)) << f;
  }
  for (const char* f : {"summary.md", "summary.csv", "junit.xml"}) {
    EXPECT_TRUE(std::filesystem::exists(run_dir / f)) << f;
  }
  const auto m = read_json(sc / "metrics.json");
  EXPECT_NEAR(m["kitti"]["translation_pct"].get<double>(), 1.0, 0.01);
  EXPECT_TRUE(m["gates"][0]["passed"].get<bool>());
  // The resolved scenario holds the defaults the file left out and validates again.
  const std::string resolved = io::read_file(sc / "scenario.resolved.yaml");
  EXPECT_NE(resolved.find("rpe_step_m: 100"), std::string::npos) << resolved;
  const auto v = test::run_command(exe() + " validate " + q(sc / "scenario.resolved.yaml"));
  EXPECT_EQ(v.exit_code, 0) << v.err;
  const std::string html = io::read_file(sc / "report.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(io::read_file(out / "j.xml"), io::read_file(run_dir / "junit.xml"));
  EXPECT_NE(io::read_file(out / "j.xml").find("failures=\"0\""), std::string::npos);

  // The estimate the run wrote evaluates to the same drift through `statebench eval traj`.
  const auto e = test::run_command(exe() + " eval traj --gt " + q(kitti07()) + " --est " +
                                   q(sc / "estimate.txt") + " --out " + q(out / "again.json"));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NEAR(read_json(out / "again.json")["kitti"]["translation_pct"].get<double>(),
              m["kitti"]["translation_pct"].get<double>(), 1e-6);
}

// A run is made in <stamp>.partial and renamed once its summary is written: a finished run leaves
// no .partial, and one that was interrupted never looks finished (it had a folder with only
// scenario.resolved.yaml in it, beside the finished ones).
TEST_F(CliRun, AnInterruptedRunIsLeftAsAPartialFolder) {
  namespace fs = std::filesystem;
  const auto out = test::scratch_dir("cli-run-partial");
  auto r = test::run_command(exe() + " -q run " + q(scenario("kitti07_identity.yaml")) + " --out " +
                             q(out / "done"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out / "done")) names.push_back(e.path().filename());
  ASSERT_EQ(names.size(), 1u);
  EXPECT_EQ(names[0].find(".partial"), std::string::npos) << names[0];
  EXPECT_TRUE(fs::exists(out / "done" / names[0] / "summary.csv"));
  // The soft-arm classification simulates for minutes; SIGINT stops it a few seconds in.
  r = test::run_command("timeout -s INT 6 " + exe() + " -q run " +
                        q(test::source_dir() / "scenarios" / "softarm" / "classification.yaml") +
                        " --out " + q(out / "cut"));
  EXPECT_NE(r.exit_code, 0);
  names.clear();
  for (const auto& e : fs::directory_iterator(out / "cut")) names.push_back(e.path().filename());
  ASSERT_EQ(names.size(), 1u);
  const std::string suffix = ".partial";
  ASSERT_GT(names[0].size(), suffix.size());
  EXPECT_EQ(names[0].substr(names[0].size() - suffix.size()), suffix) << names[0];
  EXPECT_FALSE(fs::exists(out / "cut" / names[0] / "summary.csv"));
}

TEST_F(CliRun, FailedGateIsExitOne) {
  const auto dir = test::scratch_dir("cli-run-fail");
  std::ofstream(dir / "strict.yaml")
      << "include: " << scenario("kitti07_vertical_drift.yaml").string() << "\n"
      << "name: too-strict\nevaluate:\n  gates:\n    - metric: kitti.translation_pct\n"
      << "      max: 0.5\n";
  const auto r =
      test::run_command(exe() + " run " + q(dir / "strict.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("FAIL  too-strict: kitti.translation_pct = 1.00"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("<= 0.5"), std::string::npos) << r.out;
}

TEST_F(CliRun, BadScenarioStopsBeforeWritingAnything) {
  const auto dir = test::scratch_dir("cli-run-bad");
  std::ofstream(dir / "bad.yaml") << "name: bad\nrunner: trajectory\nseed: -3\n";
  const auto r = test::run_command(exe() + " run " + q(scenario("kitti07_identity.yaml")) + " " +
                                   q(dir / "bad.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:3:7: 'seed' = -3 is out of range"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "runs"));
}

// The simulated odometry's up axis is checked by validate as by run, before the run folder is
// made: a zero axis was refused only by run, inside a new run folder, and an axis whose length
// overflows a double ran and lost the vertical drift (1 % read as 1e-12 %).
TEST_F(CliRun, AnUpAxisOfNoDirectionIsRefusedBeforeTheRun) {
  const auto dir = test::scratch_dir("cli-run-up-axis");
  const auto sc = q(scenario("kitti07_vertical_drift.yaml"));
  const std::pair<std::string, std::string> cases[] = {
      {"trajectory.estimate.odometry.up_axis=[0,0,0]",
       "--set trajectory.estimate.odometry.up_axis:1:1: 'up_axis' must not be zero"},
      {"trajectory.estimate.odometry.up_axis=[1e300,1e300,0]",
       "--set trajectory.estimate.odometry.up_axis:1:2: "
       "'trajectory.estimate.odometry.up_axis' = 1e300 is out of range"},
      // One frame failed inside the run folder naming no key; no drift length left the KITTI
      // metrics undefined.
      {"trajectory.frames=1",
       "--set trajectory.frames:1:1: trajectory.frames 1 leaves a single pose; give 0"},
      {"evaluate.drift_lengths_m=[]",
       "--set evaluate.drift_lengths_m:1:1: 'evaluate.drift_lengths_m' must be a list of at least "
       "1 number, got 0"}};
  for (const auto& [key, message] : cases) {
    const std::string set = " --set '" + key + "'";
    auto r = test::run_command(exe() + " -q validate " + sc + set);
    EXPECT_EQ(r.exit_code, 2) << key << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << key << ": " << r.err;
    r = test::run_command(exe() + " -q run " + sc + set + " --out " + q(dir / "runs"));
    EXPECT_EQ(r.exit_code, 2) << key << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << key << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "runs")) << key;
  }
}

// The ground truth's range is read by validate as by run, before the run folder is made: a
// first_frame past the end of the pose file (or at its last pose) was found only inside a new run
// folder, the last pose naming no key. A count of frames past the end takes the poses to the end,
// and says so at validate, in the run's log and in its report.
TEST_F(CliRun, AGroundTruthRangeThePoseFileDoesNotHoldIsFoundBeforeTheRun) {
  namespace fs = std::filesystem;
  const auto dir = test::scratch_dir("cli-run-first-frame");
  const std::string base = "include: " + scenario("kitti07_vertical_drift.yaml").string() +
                           "\ntrajectory:\n  first_frame: ";
  std::ofstream(dir / "past.yaml") << base << "1101\n";
  std::ofstream(dir / "last.yaml") << base << "1100\n";
  const std::string holds = "07.txt', which holds 1101 poses (0 to 1100); give at most 1099";
  const std::pair<std::string, std::string> cases[] = {
      {"past.yaml",
       "past.yaml:3:16: trajectory.first_frame 1101 is past the end of the ground "
       "truth '"},
      {"last.yaml",
       "last.yaml:3:16: trajectory.first_frame 1100 leaves 1 pose of the ground "
       "truth '"}};
  for (const auto& [file, message] : cases) {
    auto r = test::run_command(exe() + " -q validate " + q(dir / file));
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << file << ": " << r.err;
    EXPECT_NE(r.err.find(holds), std::string::npos) << file << ": " << r.err;
    r = test::run_command(exe() + " -q run " + q(dir / file) + " --out " + q(dir / "runs"));
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << file << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "runs")) << file;
  }

  std::ofstream(dir / "long.yaml") << base << "1000\n  frames: 500\n";
  const std::string cut =
      "long.yaml:4:11: trajectory.frames 500 from first_frame 1000 runs past "
      "the end of the ground truth '";
  const std::string uses =
      "07.txt', which holds 1101 poses: the run uses the 101 poses 1000 to "
      "1100";
  auto r = test::run_command(exe() + " -q validate " + q(dir / "long.yaml"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.rfind("[warning] ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(cut), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(uses), std::string::npos) << r.err;
  // Without the gates, which 101 frames (a 100 m path) cannot pass.
  r = test::run_command(exe() + " -q run " + q(dir / "long.yaml") + " --set 'evaluate.gates=[]' " +
                        "--out " + q(dir / "long"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(cut), std::string::npos) << r.err;
  const fs::path run = only_subfolder(only_subfolder(dir / "long"));
  EXPECT_NE(io::read_file(run / "report.html").find("the run uses the 101 poses 1000 to 1100."),
            std::string::npos);
  std::size_t estimate_lines = 0;
  for (char c : io::read_file(run / "estimate.txt")) estimate_lines += c == '\n';
  EXPECT_EQ(estimate_lines, 101u);
}

// The rows of NaN an NCLT ground truth starts with are told once by a run (check and run both
// read the file; it was told twice), and the report says so too.
TEST_F(CliRun, NcltRowsOfNanAreToldOnceAndInTheReport) {
  const auto dir = test::scratch_dir("cli-run-nclt-nan");
  const std::string poses =
      "1326030975726043,0,0,0,0,0,0\n"
      "1326030975826043,1,0,0,0,0,0.1\n"
      "1326030975926043,2,0.1,0,0,0,0.2\n";
  std::ofstream(dir / "gt.csv") << "1326030975626043,nan,nan,nan,nan,nan,nan\n" << poses;
  std::ofstream(dir / "est.csv") << poses;
  std::ofstream(dir / "s.yaml") << "name: nclt-nan\nrunner: trajectory\ntrajectory:\n"
                                   "  ground_truth: {format: nclt, poses: gt.csv}\n"
                                   "  estimate: {source: file, format: nclt, poses: est.csv}\n";
  const auto r =
      test::run_command(exe() + " -q run " + q(dir / "s.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string told =
      (dir / "gt.csv").string() + ": skipped 1 row holding NaN (line 1); 3 poses read";
  const std::size_t first = r.err.find("[warning] " + told);
  EXPECT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(told, first + told.size()), std::string::npos) << r.err;
  const auto run = only_subfolder(only_subfolder(dir / "runs"));
  EXPECT_NE(io::read_file(run / "report.html").find(told + "."), std::string::npos);
}

TEST_F(CliRun, UnknownGateMetricIsBadInputThatKeepsTheFinishedRun) {
  const auto dir = test::scratch_dir("cli-run-metric");
  std::ofstream(dir / "g.yaml") << "include: " << scenario("kitti07_identity.yaml").string()
                                << "\nname: gate-typo\nevaluate:\n  gates:\n"
                                << "    - metric: kitti.translaton_pct\n      max: 1\n"
                                << "    - metric: kitti.translation_pct\n      max: 1\n";
  const auto r =
      test::run_command(exe() + " run " + q(dir / "g.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2);
  const std::string msg =
      "g.yaml:5:15: gate metric 'kitti.translaton_pct' is not a metric of this run; did you mean "
      "'kitti.translation_pct'?";
  EXPECT_NE(r.err.find(msg), std::string::npos) << r.err;
  // The run itself finished, so its outputs are kept: a typo in a gate costs no experiment. The
  // other gate is still evaluated, and the bad one is an error, neither passed nor failed.
  const auto run_dir = only_subfolder(dir / "runs");
  const auto metrics = nlohmann::json::parse(io::read_file(run_dir / "gate-typo" / "metrics.json"));
  ASSERT_EQ(metrics.at("gates").size(), 2u);
  EXPECT_NE(metrics["gates"][0].at("error").get<std::string>().find(msg), std::string::npos);
  EXPECT_FALSE(metrics["gates"][0].at("passed").get<bool>());
  EXPECT_TRUE(metrics["gates"][1].at("passed").get<bool>());
  EXPECT_FALSE(metrics["gates"][1].contains("error"));
  EXPECT_NE(io::read_file(run_dir / "gate-typo" / "report.html").find("did you mean"),
            std::string::npos);
  EXPECT_NE(r.out.find("  error gate-typo: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  pass  gate-typo: kitti.translation_pct"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("report: "), std::string::npos) << r.out;
  const std::string junit = io::read_file(run_dir / "junit.xml");
  EXPECT_NE(junit.find("tests=\"2\" failures=\"0\" errors=\"1\""), std::string::npos) << junit;
  EXPECT_NE(io::read_file(run_dir / "summary.md").find("| error  | 1/2"), std::string::npos);

  // The corrected gates apply to the kept metrics.json without running the scenario again.
  const auto metrics_file = run_dir / "gate-typo" / "metrics.json";
  const std::string eval = exe() + " eval gates " + q(dir / "g.yaml") + " --metrics ";
  const auto fixed = test::run_command(
      eval + q(metrics_file) + " --set 'evaluate.gates=[{metric: kitti.translation_pct, max: 1}]'");
  EXPECT_EQ(fixed.exit_code, 0) << fixed.err;
  EXPECT_NE(fixed.out.find("  pass  gate-typo: kitti.translation_pct = 0 <= 1"), std::string::npos)
      << fixed.out;
  const auto failing = test::run_command(
      eval + q(metrics_file) + " --set 'evaluate.gates=[{metric: kitti.translation_pct, min: 1}]'");
  EXPECT_EQ(failing.exit_code, 1) << failing.err;
  const auto still_typo = test::run_command(eval + q(metrics_file));
  EXPECT_EQ(still_typo.exit_code, 2);
  EXPECT_NE(still_typo.err.find(msg), std::string::npos) << still_typo.err;
  std::ofstream(dir / "cut.json") << "{\"scenario\": {\"runner\": ";
  const auto cut = test::run_command(eval + q(dir / "cut.json"));
  EXPECT_EQ(cut.exit_code, 2);
  EXPECT_NE(cut.err.find("cut.json: byte 25: not valid JSON"), std::string::npos) << cut.err;
  std::ofstream(dir / "other.json") << "{\"scenario\": {\"runner\": \"softarm\"}}";
  const auto other = test::run_command(eval + q(dir / "other.json"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("other.json: is of a run of runner 'softarm'"), std::string::npos)
      << other.err;
}

TEST_F(CliRun, GatesThatCanNeverPassAreRejectedBeforeTheRun) {
  const auto dir = test::scratch_dir("cli-run-gate-bounds");
  const std::string base = "include: " + scenario("kitti07_identity.yaml").string() +
                           "\nname: gate-bounds\nevaluate:\n  gates:\n" +
                           "    - metric: kitti.translation_pct\n";
  std::ofstream(dir / "inverted.yaml") << base << "      min: 2\n      max: 1\n";
  std::ofstream(dir / "unbounded.yaml") << base;
  const auto inverted =
      test::run_command(exe() + " run " + q(dir / "inverted.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(inverted.exit_code, 2);
  EXPECT_NE(inverted.err.find("inverted.yaml:7:12: gate on 'kitti.translation_pct': 'max' 1 is "
                              "below 'min' 2, so it can never pass"),
            std::string::npos)
      << inverted.err;
  const auto unbounded = test::run_command(exe() + " validate " + q(dir / "unbounded.yaml"));
  EXPECT_EQ(unbounded.exit_code, 2);
  EXPECT_NE(unbounded.err.find("unbounded.yaml:5:7: gate on 'kitti.translation_pct' needs 'min', "
                               "'max' or both"),
            std::string::npos)
      << unbounded.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "runs"));
}

TEST_F(CliRun, SameScenarioAndSeedGiveTheSameBytes) {
  const auto dir = test::scratch_dir("cli-run-repro");
  std::ofstream(dir / "noisy.yaml")
      << "include: " << (test::source_dir() / "scenarios/demo/kitti07_noisy_odometry.yaml").string()
      << "\ntrajectory:\n  frames: 300\n";
  const std::string cmd = exe() + " run " + q(dir / "noisy.yaml") + " --out ";
  ASSERT_EQ(test::run_command(cmd + q(dir / "a")).exit_code, 0);
  ASSERT_EQ(test::run_command(cmd + q(dir / "b")).exit_code, 0);
  const auto a = only_subfolder(dir / "a") / "kitti07-noisy-odometry";
  const auto b = only_subfolder(dir / "b") / "kitti07-noisy-odometry";
  for (const char* f : {"metrics.json", "trajectory.png", "report.html", "trajectory-error.csv"}) {
    EXPECT_EQ(io::read_file(a / f), io::read_file(b / f)) << f;
  }
  // A different seed gives different noise.
  std::ofstream(dir / "other.yaml") << "include: noisy.yaml\nseed: 1\n";
  ASSERT_EQ(test::run_command(exe() + " run " + q(dir / "other.yaml") + " --out " + q(dir / "c"))
                .exit_code,
            0);
  const auto c = only_subfolder(dir / "c") / "kitti07-noisy-odometry";
  EXPECT_NE(io::read_file(a / "metrics.json"), io::read_file(c / "metrics.json"));

  // `--seed` in place of the file's seed gives the same run, and the resolved scenario says so.
  ASSERT_EQ(test::run_command(cmd + q(dir / "d") + " --seed 1").exit_code, 0);
  const auto d = only_subfolder(dir / "d") / "kitti07-noisy-odometry";
  EXPECT_EQ(io::read_file(c / "metrics.json"), io::read_file(d / "metrics.json"));
  EXPECT_NE(io::read_file(d / "scenario.resolved.yaml").find("\nseed: 1\n"), std::string::npos);
  const auto bad = test::run_command(cmd + q(dir / "e") + " --seed -1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--seed"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "e"));
}

TEST_F(CliRun, SetReplacesAKeyAsTheFileWould) {
  const auto dir = test::scratch_dir("cli-run-set");
  const std::string demo =
      (test::source_dir() / "scenarios/demo/kitti07_noisy_odometry.yaml").string();
  std::ofstream(dir / "noisy.yaml") << "include: " << demo << "\ntrajectory:\n  frames: 300\n";
  std::ofstream(dir / "shorter.yaml") << "include: noisy.yaml\ntrajectory:\n  frames: 200\n";
  const auto run = [&](const std::string& args, const char* out) {
    return test::run_command(exe() + " run " + args + " --out " + q(dir / out));
  };
  ASSERT_EQ(run(q(dir / "shorter.yaml"), "file").exit_code, 0);
  const auto file = only_subfolder(dir / "file") / "kitti07-noisy-odometry";
  const std::string expected = io::read_file(file / "metrics.json");
  // One key, or a map merged into its section key by key: the same run as the edited file.
  ASSERT_EQ(run(q(dir / "noisy.yaml") + " --set trajectory.frames=200", "key").exit_code, 0);
  const auto key = only_subfolder(dir / "key") / "kitti07-noisy-odometry";
  EXPECT_EQ(io::read_file(key / "metrics.json"), expected);
  ASSERT_EQ(run("--set 'trajectory={frames: 200}' " + q(dir / "noisy.yaml"), "map").exit_code, 0);
  EXPECT_EQ(io::read_file(only_subfolder(dir / "map") / "kitti07-noisy-odometry" / "metrics.json"),
            expected);
  // The run folder's resolved scenario holds the value and runs again as it is.
  const std::string resolved = io::read_file(key / "scenario.resolved.yaml");
  EXPECT_NE(resolved.find("frames: 200"), std::string::npos) << resolved;
  ASSERT_EQ(run(q(key / "scenario.resolved.yaml"), "again").exit_code, 0);
  EXPECT_EQ(
      io::read_file(only_subfolder(dir / "again") / "kitti07-noisy-odometry" / "metrics.json"),
      expected);
  // Bad overrides exit 2 naming the --set, and write nothing.
  for (const auto& [set, says] : std::vector<std::pair<std::string, std::string>>{
           {"trajectory.frams=200",
            "--set trajectory.frams:1: unknown key 'frams' in "
            "'trajectory'; did you mean 'frames'?"},
           {"trajectory.frames=-5", "--set trajectory.frames:1:1:"},
           {"trajectory.frames", "expected KEY=VALUE"},
           {"trajectory.frames=", "no value after '='"},
           {"name.x=1", "'name' is not a section (" + demo + ":3:7)"},
           {"trajectory..frames=1", "KEY must be names joined by '.'"}}) {
    const auto r = run(q(dir / "noisy.yaml") + " --set '" + set + "'", "bad");
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_NE(r.err.find(says), std::string::npos) << set << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad")) << set;
  }
}

TEST(CliEvalTraj, TrajectoriesOfDifferentLengthsOrBadOptionsAreBadInput) {
  const auto dir = test::scratch_dir("cli-eval-lengths");
  const std::string lines = io::read_file(kitti07());
  std::ofstream(dir / "three.txt")
      << lines.substr(0, lines.find('\n', lines.find('\n', lines.find('\n') + 1) + 1) + 1);
  std::ofstream(dir / "two.txt") << lines.substr(0, lines.find('\n', lines.find('\n') + 1) + 1);
  // Paired by index, 2 poses against 3 was an internal error (exit 3) naming no file.
  auto r = test::run_command(exe() + " eval traj --gt " + q(dir / "three.txt") + " --est " +
                             q(dir / "two.txt") + " --out " + q(dir / "m.json"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "two.txt").string() + " has 2 poses and " +
                       (dir / "three.txt").string() + " 3"),
            std::string::npos)
      << r.err;
  // Numbers the metrics cannot use are usage errors, before anything is read.
  for (const std::string& bad :
       {std::string("--by-stamp --max-dt-s -1"), std::string("--max-dt-s nan"),
        std::string("--rpe-step-m nan"), std::string("--rpe-step-frames 0")}) {
    r = test::run_command(exe() + " eval traj --gt " + q(kitti07()) + " --est " + q(kitti07()) +
                          " " + bad + " --out " + q(dir / "m.json"));
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(bad.substr(bad.rfind("--"), bad.rfind(' ') - bad.rfind("--"))),
              std::string::npos)
        << bad << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
}

TEST(CliEvalTraj, StampsOfAnotherUnitNameBothRangesWhenNothingMatches) {
  const auto dir = test::scratch_dir("cli-eval-units");
  // The ground truth in seconds, the estimate as ORB-SLAM3 writes EuRoC runs: nanoseconds.
  std::ofstream(dir / "gt.tum") << "1403636579.5 0 0 0 0 0 0 1\n"
                                   "1403636579.6 1 0 0 0 0 0 1\n"
                                   "1403636579.7 2 0 0 0 0 0 1\n";
  std::ofstream(dir / "est.tum") << "1403636579500000000 0 0 0 0 0 0 1\n"
                                    "1403636579600000000 1 0 0 0 0 0 1\n"
                                    "1403636579700000000 2 0 0 0 0 0 1\n";
  const auto r =
      test::run_command(exe() + " eval traj --format tum --by-stamp --gt " + q(dir / "gt.tum") +
                        " --est " + q(dir / "est.tum") + " --out " + q(dir / "m.json"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("only 0 poses of the estimate match the ground truth within 0.02 s of a "
                       "stamp; need at least 2. The estimate's stamps run from "
                       "1.4036365795e+18 to 1.4036365797e+18 s, the ground truth's from "
                       "1403636579.5 to 1403636579.7 s: the ranges do not overlap; are both in "
                       "seconds of the same clock"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
}

TEST(CliEvalTraj, NcltRowsOfNanAreSkippedWithAWarningThatCountsThem) {
  const auto dir = test::scratch_dir("cli-eval-nclt-nan");
  // As groundtruth_<date>.csv starts: rows of NaN before the first fix.
  const std::string poses =
      "1326030975726043,0,0,0,0,0,0\n"
      "1326030975826043,1,0,0,0,0,0.1\n"
      "1326030975926043,2,0.1,0,0,0,0.2\n";
  std::ofstream(dir / "gt.csv") << "1326030975526043,nan,nan,nan,nan,nan,nan\n"
                                   "1326030975626043,nan,nan,nan,nan,nan,nan\n"
                                << poses;
  std::ofstream(dir / "est.csv") << poses;
  const auto r = test::run_command(exe() + " -q eval traj --format nclt --gt " + q(dir / "gt.csv") +
                                   " --est " + q(dir / "est.csv") + " --out " + q(dir / "m.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[warning] " + (dir / "gt.csv").string() +
                       ": skipped 2 rows holding NaN (the first on line 1, the last on line 2); 3 "
                       "poses read"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("est.csv"), std::string::npos) << r.err;
  EXPECT_EQ(read_json(dir / "m.json")["frames"]["matched"], 3);
}

TEST(CliBasics, WholeNumbersAreDecimalAndNeverWrapped) {
  const auto dir = test::scratch_dir("cli-decimal");
  // CLI11 alone read 010 as octal (8) and -1 as the largest unsigned value.
  const std::string run =
      exe() + " -q run " + q(test::source_dir() / "scenarios" / "ci" / "kitti07_identity.yaml");
  auto r = test::run_command(run + " --seed 010 --out " + q(dir / "runs"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto folder = only_subfolder(only_subfolder(dir / "runs"));
  EXPECT_NE(io::read_file(folder / "scenario.resolved.yaml").find("\nseed: 10\n"),
            std::string::npos);
  for (const std::string& bad : {std::string("--seed 0x10"), std::string("--seed abc")}) {
    r = test::run_command(run + " " + bad + " --out " + q(dir / "other"));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("is not a whole number (decimal digits only)"), std::string::npos)
        << bad << ": " << r.err;
  }
  r = test::run_command(exe() + " train dae --data " + q(dir) + " --out " + q(dir / "w.pt") +
                        " --epochs 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--epochs: 0 is below the smallest allowed, 1"), std::string::npos) << r.err;
  // CLI11's ranges let nan through (every comparison with it is false).
  r = test::run_command(exe() + " train dae --data " + q(dir) + " --out " + q(dir / "w.pt") +
                        " --first-fraction nan");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--first-fraction: 'nan' is not a number in [1e-06, 1]"), std::string::npos)
      << r.err;
  // strtod alone read 0x1p-3 as hex (0.125).
  r = test::run_command(exe() + " train dae --data " + q(dir) + " --out " + q(dir / "w.pt") +
                        " --lr 0x1p-3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--lr: '0x1p-3' is not a finite number > 0"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "other"));
}

TEST_F(CliRun, ScenarioFilesHoldOneDocumentAndANameThatCanNameAFolder) {
  const auto dir = test::scratch_dir("cli-run-docs");
  const std::string base = "include: " + scenario("kitti07_identity.yaml").string() + "\n";
  std::ofstream(dir / "two.yaml") << base << "---\nseed: 99\n";
  std::ofstream(dir / "long.yaml") << base << "name: " << std::string(201, 'x') << "\n";
  std::ofstream(dir / "dots.yaml") << base << "name: '..'\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"two.yaml", "two.yaml:3:1: a second YAML document"},
      {"long.yaml", "long.yaml:2:7: 'name' must name a folder"},
      {"dots.yaml", "dots.yaml:2:7: 'name' must name a folder"}};
  for (const auto& [file, message] : cases) {
    const auto r = test::run_command(exe() + " validate " + q(dir / file));
    EXPECT_EQ(r.exit_code, 2) << file;
    EXPECT_NE(r.err.find(message), std::string::npos) << file << ": " << r.err;
  }
  // A null --set value is named as such, not as "a map".
  const auto r = test::run_command(exe() + " validate " + q(scenario("kitti07_identity.yaml")) +
                                   " --set seed=~");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'~' is YAML's null"), std::string::npos) << r.err;
  // An include cycle is named at the include entry that closes it.
  std::ofstream(dir / "a.yaml") << "include: b.yaml\nname: a\n";
  std::ofstream(dir / "b.yaml") << "include: a.yaml\n";
  const auto cycle = test::run_command(exe() + " validate " + q(dir / "a.yaml"));
  EXPECT_EQ(cycle.exit_code, 2);
  EXPECT_NE(cycle.err.find("b.yaml:1:10: include cycle: a.yaml -> b.yaml -> a.yaml"),
            std::string::npos)
      << cycle.err;
}

TEST_F(CliRun, AJunitPathThatCannotBeWrittenIsRefusedBeforeTheRun) {
  const auto dir = test::scratch_dir("cli-run-junit");
  std::ofstream(dir / "afile") << "mine\n";
  const auto r =
      test::run_command(exe() + " run " + q(scenario("kitti07_identity.yaml")) + " --out " +
                        q(dir / "runs") + " --junit " + q(dir / "afile" / "j.xml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "afile").string() + " is not a folder"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "runs"));
  EXPECT_EQ(io::read_file(dir / "afile"), "mine\n");
  // A symbolic link to nothing is the user's: refused without --force, not replaced after the run.
  std::filesystem::create_symlink(dir / "elsewhere.xml", dir / "link.xml");
  const auto link =
      test::run_command(exe() + " run " + q(scenario("kitti07_identity.yaml")) + " --out " +
                        q(dir / "runs") + " --junit " + q(dir / "link.xml"));
  EXPECT_EQ(link.exit_code, 2);
  EXPECT_NE(link.err.find("--junit " + (dir / "link.xml").string() + " exists; pass --force"),
            std::string::npos)
      << link.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "runs"));
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.xml"));
}

TEST_F(CliRun, JunitStaysWellFormedAndEvalGatesSeesOnlyTheRunsMetrics) {
  const auto dir = test::scratch_dir("cli-run-junit-text");
  // A gate metric with a control character (from a YAML escape): XML 1.0 allows it nowhere.
  std::ofstream(dir / "c.yaml") << "include: " << scenario("kitti07_identity.yaml").string()
                                << "\nname: ctl\nevaluate:\n  gates:\n"
                                   "    - {metric: \"ate.\\x01rmse_m\", max: 1}\n";
  auto r = test::run_command(exe() + " -q run " + q(dir / "c.yaml") + " --out " + q(dir / "runs") +
                             " --junit " + q(dir / "j.xml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string xml = io::read_file(dir / "j.xml");
  EXPECT_EQ(std::count_if(xml.begin(), xml.end(),
                          [](char c) {
                            return static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t' &&
                                   c != '\r';
                          }),
            0);
  EXPECT_NE(xml.find("ate.?rmse_m"), std::string::npos) << xml;
  // metrics.json carries the run's "scenario" and "gates" blocks; gates never read them, in a run
  // or in eval gates.
  const auto m = only_subfolder(only_subfolder(dir / "runs")) / "metrics.json";
  r = test::run_command(exe() + " eval gates " + q(scenario("kitti07_identity.yaml")) +
                        " --metrics " + q(m) +
                        " --set 'evaluate.gates=[{metric: scenario.seed, max: 1e30}]'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("gate metric 'scenario.seed' is not a metric of this run"),
            std::string::npos)
      << r.err;
  // A metric that is there but not a number says so.
  nlohmann::json j = read_json(m);
  j["ate"]["rmse_m"] = "0.1";
  io::write_file_atomic(dir / "typed.json", j.dump());
  r = test::run_command(exe() + " eval gates " + q(scenario("kitti07_identity.yaml")) +
                        " --metrics " + q(dir / "typed.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("gate metric 'ate.rmse_m' is a string in the run's metrics, not a number"),
            std::string::npos)
      << r.err;
  // A group of metrics takes its article, and the message names one of its members.
  j["ate"]["rmse_m"] = nlohmann::json::object({{"x", 0.1}});
  io::write_file_atomic(dir / "grouped.json", j.dump());
  r = test::run_command(exe() + " eval gates " + q(scenario("kitti07_identity.yaml")) +
                        " --metrics " + q(dir / "grouped.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("gate metric 'ate.rmse_m' is an object in the run's metrics, not a number; "
                       "name one of its members, such as 'ate.rmse_m.x'"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace sb
