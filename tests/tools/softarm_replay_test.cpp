// The soft-arm replay experiment through the CLI: logs written by `statebench generate` replayed
// on the lab that recorded them and on other segments, the committed fixture of an earlier arm
// model, and the rejected inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/arm_log.hpp"
#include "core/io/atomic_file.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path only_subfolder(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) found.push_back(e.path());
  EXPECT_EQ(found.size(), 1u) << dir;
  return found.empty() ? dir : found.front();
}

// The committed calibration sweep, line by line (without the line ends).
std::vector<std::string> fixture_lines() {
  const std::string text =
      io::read_file(test::source_dir() / "tests/data/softarm/calibration/80-65-50/sweep_0000.csv");
  std::vector<std::string> lines;
  for (std::size_t at = 0, next; at < text.size(); at = next + 1) {
    next = text.find('\n', at);
    lines.push_back(text.substr(at, next - at));
    if (next == std::string::npos) break;
  }
  return lines;
}

void write_lines(const fs::path& path, const std::vector<std::string>& lines) {
  std::ofstream out(path);
  for (const auto& l : lines) out << l << "\n";
}

// A lab of two configurations with 5 links a segment: `generate` records one calibration sweep
// of each; the replay scenario runs on the same lab unless told otherwise.
const char* kLab = R"(runner: softarm
seed: 8
softarm:
  configurations: [80-65-50, 80-50-35]
  simulation: {links_per_segment: 5}
  classification: {recorded_sweeps: 1, validation_sweeps: 1}
  load_model: {training_sweeps: 1}
)";

nlohmann::json replay_metrics(const fs::path& dir, const std::string& name,
                              const std::string& sets) {
  const auto out = dir / ("runs-" + name);
  const auto r =
      test::run_command(exe() + " run " + q(dir / "replay.yaml") + " --out " + q(out) + " " + sets);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(
      io::read_file(only_subfolder(out) / "softarm-replay" / "metrics.json"))["replay"];
}

TEST(SoftarmReplay, LogsReplayedOnTheirOwnArmsDifferByTheirNoiseAndOnOtherSegmentsByMore) {
  const auto dir = test::scratch_dir("softarm-replay");
  std::ofstream(dir / "lab.yaml") << "name: softarm-lab\n" << kLab;
  auto r = test::run_command(exe() + " -q generate " + q(dir / "lab.yaml") + " --out " +
                             q(dir / "data") + " --markers");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(dir / "replay.yaml") << "name: softarm-replay\n"
                                     << kLab << "  experiment: replay\n  replay:\n    logs: "
                                     << (dir / "data" / "calibration").string() << "\n";

  const nlohmann::json same = replay_metrics(dir, "same", "");
  EXPECT_EQ(same["logs"], 2);
  EXPECT_EQ(same["clamped_readings"].get<int>() > 0, true);  // vented lines read about 0
  EXPECT_LT(same["max_clamp_psi"].get<double>(), 0.1);
  for (const char* c : {"80-65-50", "80-50-35"}) {
    // Two recordings of one arm: the motion capture's noise, a few hundredths of 1/m, no bias.
    EXPECT_LT(same[c]["curvature_rms_per_m"].get<double>(), 0.05) << c;
    for (int s = 0; s < 3; ++s) {
      const auto& seg = same[c]["segment_" + std::to_string(s)];
      EXPECT_LT(std::abs(seg["curvature_bias_per_m"].get<double>()), 0.02) << c << " " << s;
    }
    // The replayed log is written beside the report, at the recorded times.
    const fs::path written =
        only_subfolder(dir / "runs-same") / "softarm-replay" / "replay" / c / "sweep_0000.csv";
    const ArmLog replayed = io::read_arm_log(written);
    const ArmLog recorded = io::read_arm_log(dir / "data" / "calibration" / c / "sweep_0000.csv");
    ASSERT_EQ(replayed.samples.size(), recorded.samples.size()) << c;
    EXPECT_EQ(replayed.samples.back().stamp_s, recorded.samples.back().stamp_s) << c;
    EXPECT_EQ(replayed.samples[40].command_psi, recorded.samples[40].command_psi) << c;
    // With the markers, marker by marker: the noise of two recordings (0.68 mm on average for
    // 0.3 mm a coordinate) and no more, on the fixed base plate as at the tip.
    const auto& markers = same[c]["markers"];
    EXPECT_EQ(markers["logs"], 1) << c;
    EXPECT_GT(markers["compared"].get<int>(), 40 * static_cast<int>(recorded.samples.size()));
    EXPECT_NEAR(markers["base_plate_distance_mean_mm"].get<double>(), 0.68, 0.05) << c;
    EXPECT_LT(markers["tip_distance_mean_cm"].get<double>(), 0.1) << c;
  }
  EXPECT_EQ(same["marker_logs"], 2);
  EXPECT_TRUE(
      fs::exists(only_subfolder(dir / "runs-same") / "softarm-replay" / "replay_curvature.png"));

  // Driven by the commands through the lab's pressure loop, the board is replayed too: the base's
  // lift line follows the sweep within a few tenths of a psi (its sweeps drew the pump's speed
  // from 0.9 to 1, the replay runs it at full speed), the vented lines read the same.
  const nlohmann::json valves =
      replay_metrics(dir, "commands", "--set softarm.replay.drive=commands");
  EXPECT_EQ(valves["drive"], "commands");
  for (const char* c : {"80-65-50", "80-50-35"}) {
    EXPECT_LT(valves[c]["curvature_rms_per_m"].get<double>(), 0.06) << c;
    EXPECT_LT(valves[c]["actuator_0"]["pressure_rms_psi"].get<double>(), 0.5) << c;
    EXPECT_GT(valves[c]["actuator_0"]["pressure_rms_psi"].get<double>(),
              3.0 * same[c]["actuator_0"]["pressure_rms_psi"].get<double>())
        << c;
    EXPECT_LT(valves[c]["actuator_2"]["pressure_rms_psi"].get<double>(), 0.02) << c;
  }

  // The same logs on another lab's segments: the base, which the sweep bends, is farther off.
  const nlohmann::json other = replay_metrics(dir, "other", "--set softarm.arm_seed=2");
  for (const char* c : {"80-65-50", "80-50-35"}) {
    EXPECT_GT(other[c]["segment_0"]["curvature_rms_per_m"].get<double>(),
              2.0 * same[c]["segment_0"]["curvature_rms_per_m"].get<double>())
        << c;
    // Their tips part by centimetres, each end plate farther than the one below it; the base
    // plate stays where it is.
    const auto& markers = other[c]["markers"];
    EXPECT_GT(markers["tip_distance_mean_cm"].get<double>(), 3.0) << c;
    EXPECT_GT(other[c]["segment_2"]["end_plate_distance_mean_mm"].get<double>(),
              other[c]["segment_1"]["end_plate_distance_mean_mm"].get<double>())
        << c;
    EXPECT_GT(other[c]["segment_1"]["end_plate_distance_mean_mm"].get<double>(),
              other[c]["segment_0"]["end_plate_distance_mean_mm"].get<double>())
        << c;
    EXPECT_LT(markers["base_plate_distance_mean_mm"].get<double>(), 1.0) << c;
  }
  EXPECT_TRUE(fs::exists(only_subfolder(dir / "runs-other") / "softarm-replay" / "replay_tip.png"));

  // Markers in another frame (the arm 5 cm along x) are compared and said to be, markers laid
  // out otherwise (one a plate) are not.
  fs::create_directories(dir / "moved" / "80-65-50");
  fs::create_directories(dir / "moved" / "80-50-35");
  ArmLog moved = io::read_arm_log(dir / "data" / "calibration" / "80-65-50" / "sweep_0000.csv");
  for (ArmSample& s : moved.samples)
    for (auto& p : s.markers_m) p.x() += 0.05;
  io::write_arm_log(dir / "moved" / "80-65-50" / "sweep_0000.csv", moved);
  ArmLog sparse = io::read_arm_log(dir / "data" / "calibration" / "80-50-35" / "sweep_0000.csv");
  const auto per_plate = static_cast<std::size_t>(sparse.markers_per_plate);
  for (ArmSample& s : sparse.samples) {
    std::vector<Eigen::Vector3d> first;
    std::vector<bool> seen;
    for (std::size_t m = 0; m < s.markers_m.size(); m += per_plate) {
      first.push_back(s.markers_m[m]);
      seen.push_back(s.marker_visible[m]);
    }
    s.markers_m = first;
    s.marker_visible = seen;
  }
  sparse.markers_per_plate = 1;
  io::write_arm_log(dir / "moved" / "80-50-35" / "sweep_0000.csv", sparse);
  const nlohmann::json shifted =
      replay_metrics(dir, "moved", "--set softarm.replay.logs=" + q(dir / "moved"));
  EXPECT_EQ(shifted["marker_logs"], 1);
  EXPECT_NEAR(shifted["80-65-50"]["markers"]["base_plate_distance_mean_mm"].get<double>(), 50.0,
              1.0);
  EXPECT_FALSE(shifted["80-50-35"].contains("markers"));
  const std::string report =
      io::read_file(only_subfolder(dir / "runs-moved") / "softarm-replay" / "report.html");
  EXPECT_NE(report.find("may be in another frame"), std::string::npos);
  EXPECT_NE(report.find("80-50-35/sweep_0000.csv: the log has 18 markers, 1 a plate; the "
                        "simulated arm 54, 3 a plate"),
            std::string::npos);
}

TEST(SoftarmReplay, MarkersInATrackersOwnFrameAreRegisteredFromTheBasePlateAndItsUpwardAxis) {
  const auto dir = test::scratch_dir("softarm-replay-frame");
  std::ofstream(dir / "lab.yaml") << "name: softarm-lab\n" << kLab;
  const auto r = test::run_command(exe() + " -q generate " + q(dir / "lab.yaml") + " --out " +
                                   q(dir / "data") + " --markers");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(dir / "replay.yaml")
      << "name: softarm-replay\n"
      << kLab << "  experiment: replay\n  replay:\n    logs: " << (dir / "tracker").string()
      << "\n";
  // The logs as a y-up tracker saw them: the arm's z along its y, the arm turned 30 deg about
  // that axis and 1.58 m from its origin.
  Eigen::Matrix3d to_tracker;
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  to_tracker.col(0) = Eigen::Vector3d(c, 0.0, -s);
  to_tracker.col(2) = Eigen::Vector3d::UnitY();
  to_tracker.col(1) = to_tracker.col(2).cross(to_tracker.col(0));
  const Eigen::Vector3d origin(0.8, 1.3, -0.4);
  for (const char* config : {"80-65-50", "80-50-35"}) {
    ArmLog log = io::read_arm_log(dir / "data" / "calibration" / config / "sweep_0000.csv");
    for (ArmSample& sample : log.samples)
      for (auto& p : sample.markers_m) p = to_tracker * p + origin;
    fs::create_directories(dir / "tracker" / config);
    io::write_arm_log(dir / "tracker" / config / "sweep_0000.csv", log);
  }

  // Compared as if in the arm's frame, they are more than a metre off and warned about.
  const nlohmann::json unregistered = replay_metrics(dir, "arm", "");
  EXPECT_EQ(unregistered["marker_frame"], "arm");
  EXPECT_GT(unregistered["base_plate_distance_mean_mm"].get<double>(), 1000.0);

  // Registered from the base plate with the tracker's y up, they are two recordings of one arm
  // again: the noise at the base plate, under a millimetre at the tip, the frame found within a
  // tenth of a degree and a millimetre of the one applied. (The registration carries the base
  // plate's noise: its 0.04 deg put these tips 0.14 mm farther off than in the arm's frame.)
  const nlohmann::json registered = replay_metrics(
      dir, "registered",
      "--set softarm.replay.marker_frame=base-plate --set softarm.replay.marker_up_axis=y");
  EXPECT_EQ(registered["marker_frame"], "base-plate");
  EXPECT_EQ(registered["marker_logs"], 2);
  const double turned = Eigen::AngleAxisd(to_tracker).angle() * 180.0 / M_PI;
  for (const char* config : {"80-65-50", "80-50-35"}) {
    const auto& markers = registered[config]["markers"];
    EXPECT_NEAR(markers["base_plate_distance_mean_mm"].get<double>(), 0.68, 0.05) << config;
    EXPECT_LT(markers["tip_distance_mean_cm"].get<double>(), 0.12) << config;
    const auto& frame = registered[config]["per_log"][0]["marker_frame"];
    EXPECT_NEAR(frame["rotation_deg"].get<double>(), turned, 0.1) << config;
    EXPECT_NEAR(frame["shift_mm"].get<double>(), 1e3 * origin.norm(), 1.0) << config;
    EXPECT_LT(frame["base_plate_tilt_deg"].get<double>(), 0.1) << config;
  }

  // The wrong upward axis leaves the base plate's line 60 deg from its level: warned about.
  const nlohmann::json wrong_up =
      replay_metrics(dir, "wrong-up", "--set softarm.replay.marker_frame=base-plate");
  EXPECT_NEAR(wrong_up["base_plate_max_tilt_deg"].get<double>(), 60.0, 0.5);
  std::string report =
      io::read_file(only_subfolder(dir / "runs-wrong-up") / "softarm-replay" / "report.html");
  EXPECT_NE(report.find("Either the axis is not the tracker&#39;s upward one"), std::string::npos);

  // A log whose base plate the tracker never saw is not registered, and says why.
  ArmLog hidden = io::read_arm_log(dir / "tracker" / "80-50-35" / "sweep_0000.csv");
  for (ArmSample& sample : hidden.samples)
    for (int m = 0; m < hidden.markers_per_plate; ++m)
      sample.marker_visible[static_cast<std::size_t>(m)] = false;
  io::write_arm_log(dir / "tracker" / "80-50-35" / "sweep_0000.csv", hidden);
  const nlohmann::json unseen = replay_metrics(
      dir, "unseen",
      "--set softarm.replay.marker_frame=base-plate --set softarm.replay.marker_up_axis=y");
  EXPECT_EQ(unseen["marker_logs"], 1);
  EXPECT_FALSE(unseen["80-50-35"].contains("markers"));
  report = io::read_file(only_subfolder(dir / "runs-unseen") / "softarm-replay" / "report.html");
  EXPECT_NE(report.find("80-50-35/sweep_0000.csv: fewer than 2 of its base plate&#39;s markers"),
            std::string::npos);
}

TEST(SoftarmReplay, TheCommittedFixtureOfAnEarlierArmModelShowsItsGap) {
  // tests/data/softarm was recorded by an earlier model of the arm (its README): replayed on
  // today's, the base bends more and the tip rests higher than the log says.
  const auto dir = test::scratch_dir("softarm-replay-fixture");
  const auto r =
      test::run_command(exe() + " run " + q(test::source_dir() / "scenarios/softarm/replay.yaml") +
                        " --out " + q(dir / "runs"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(io::read_file(
      only_subfolder(dir / "runs") / "softarm-replay" / "metrics.json"))["replay"]["80-65-50"];
  EXPECT_GT(m["curvature_rms_per_m"].get<double>(), 0.1);
  EXPECT_GT(m["segment_0"]["curvature_bias_per_m"].get<double>(), 0.15);
  EXPECT_GT(m["segment_2"]["curvature_bias_per_m"].get<double>(), 0.15);
}

TEST(SoftarmReplay, MissingLogsUnlistedConfigurationsAndBadLogsAreRejectedByName) {
  const auto dir = test::scratch_dir("softarm-replay-bad");
  const std::string base = std::string("name: softarm-replay\n") + kLab + "  experiment: replay\n";
  std::ofstream(dir / "none.yaml") << base;
  auto r = test::run_command(exe() + " validate " + q(dir / "none.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("none.yaml:9"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("needs replay.logs"), std::string::npos) << r.err;

  // A folder of a configuration the lab does not stage.
  fs::create_directories(dir / "logs" / "80-65-35");
  fs::copy_file(test::source_dir() / "tests/data/softarm/calibration/80-65-50/sweep_0000.csv",
                dir / "logs" / "80-65-35" / "sweep_0000.csv");
  std::ofstream(dir / "replay.yaml")
      << base << "  replay:\n    logs: " << (dir / "logs").string() << "\n";
  r = test::run_command(exe() + " run " + q(dir / "replay.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a log of configuration 80-65-50 in the folder of configuration 80-65-35"),
            std::string::npos)
      << r.err;
  // validate reads the logs as the run does, and so does it for classification.logs.
  r = test::run_command(exe() + " validate " + q(dir / "replay.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("a log of configuration 80-65-50 in the folder of configuration 80-65-35"),
            std::string::npos)
      << r.err;
  r = test::run_command(exe() + " validate " + q(dir / "replay.yaml") +
                        " --set softarm.replay.logs=" + q(dir / "missing"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("missing: no such folder; expected <configuration>/*.csv arm logs"),
            std::string::npos)
      << r.err;
  r = test::run_command(
      exe() + " validate " + q(dir / "replay.yaml") +
      " --set softarm.experiment=classification --set softarm.classification.logs=" +
      q(dir / "logs"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("a log of configuration 80-65-50 in the folder of configuration 80-65-35"),
            std::string::npos)
      << r.err;
  fs::remove_all(dir / "logs");
  fs::create_directories(dir / "logs" / "80-65-50");
  // Times that do not increase, on line 4.
  const fs::path log = dir / "logs" / "80-65-50" / "sweep_0000.csv";
  std::vector<std::string> lines = fixture_lines();
  std::swap(lines[2], lines[3]);
  write_lines(log, lines);
  r = test::run_command(exe() + " run " + q(dir / "replay.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sweep_0000.csv:4:1"), std::string::npos) << r.err;

  // A command the pressure loop cannot take, with the commands drive: its line is named.
  lines = fixture_lines();
  lines[6].replace(lines[6].find(",80-65-50,0,"), 12, ",80-65-50,13,");
  write_lines(log, lines);
  r = test::run_command(exe() + " run " + q(dir / "replay.yaml") + " --out " + q(dir / "runs") +
                        " --set softarm.replay.drive=commands");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sweep_0000.csv:7: command_psi_0 = 13 psi is outside the valve range 0 to "
                       "12 psi"),
            std::string::npos)
      << r.err;
  r = test::run_command(exe() + " validate " + q(dir / "replay.yaml") +
                        " --set softarm.replay.drive=commands");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("sweep_0000.csv:7: command_psi_0 = 13 psi"), std::string::npos) << r.err;
  // With a blank line above it (the reader skips it), the command is on line 8.
  lines.insert(lines.begin() + 3, "");
  write_lines(log, lines);
  r = test::run_command(exe() + " run " + q(dir / "replay.yaml") + " --out " + q(dir / "runs") +
                        " --set softarm.replay.drive=commands");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sweep_0000.csv:8: command_psi_0 = 13 psi"), std::string::npos) << r.err;

  // A configuration the scenario does not list.
  fs::remove_all(dir / "logs");
  fs::create_directories(dir / "logs" / "80-65-35");
  std::ofstream(dir / "logs" / "80-65-35" / "sweep_0000.csv")
      << "time_s,configuration,command_psi_0,command_psi_1,command_psi_2,command_psi_3,"
         "command_psi_4,command_psi_5,pressure_psi_0,pressure_psi_1,pressure_psi_2,"
         "pressure_psi_3,pressure_psi_4,pressure_psi_5,curvature_per_m_0,curvature_per_m_1,"
         "curvature_per_m_2\n0,80-65-35,0,0,0,0,0,0,0,0,0,0,0,0,-1,-0.6,-0.2\n";
  r = test::run_command(exe() + " run " + q(dir / "replay.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("80-65-35: logs of configuration 80-65-35, which softarm.configurations "
                       "does not name (80-65-50, 80-50-35)"),
            std::string::npos)
      << r.err;
  // No run was kept of the refused runs.
  if (fs::exists(dir / "runs")) {
    for (const auto& e : fs::directory_iterator(dir / "runs"))
      EXPECT_FALSE(fs::exists(e.path() / "softarm-replay" / "metrics.json")) << e.path();
  }
}

}  // namespace
}  // namespace sb
