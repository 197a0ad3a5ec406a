// The sonar data path of the CLI: `statebench generate` on a sonar scenario writes labelled image
// logs that read back as the simulator made them, the same seed gives the same bytes, `statebench
// train sonar-scorer` trains from them, and bad sonar scenarios stop at validation with the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/io/aris.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/sonar_image_log.hpp"
#include "estimators/sonar/frame_scorer.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/sonar_test_logs.hpp"
#include "tools/generate/manifest.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A short orbit of the X, two short scorer passes and two validation passes (the first sees only
// informative frames; a scorer is validated on both kinds): a dataset in a few seconds.
constexpr const char* kTinyScenario = R"(name: sonar-cli-tiny
runner: sonar
seed: 5
sonar:
  duration_s: 4
  ping_rate_hz: 5
  range_bins: 400
  render:
    rays_in_elevation: 48
  scorer:
    passes: 2
    validation_passes: 2
    pass_duration_s: 8
  underwater:
    kind: pool
  path:
    kind: orbit
    depth_m: 1.6
    orbit:
      radius_m: 4.5
)";

fs::path write_scenario(const fs::path& dir, const std::string& text) {
  const fs::path p = dir / "scenario.yaml";
  std::ofstream(p) << text;
  return p;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(ToolsSonarCli, GenerateWritesLabelledLogsReproducibly) {
  const fs::path dir = test::scratch_dir("sonar_generate");
  const fs::path sc = write_scenario(dir, kTinyScenario);
  const auto a = test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "a"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "b"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // The same scenario and seed give the same bytes: every file's SHA-256 in the manifests.
  const nlohmann::json ma = read_json(dir / "a" / "manifest.json");
  const nlohmann::json mb = read_json(dir / "b" / "manifest.json");
  ASSERT_TRUE(ma.contains("files"));
  EXPECT_EQ(ma["files"], mb["files"]);
  EXPECT_EQ(tools::sha256_file(dir / "a" / "stream" / "frame_000010.png"),
            tools::sha256_file(dir / "b" / "stream" / "frame_000010.png"));

  // The stream: 4 s at 5 Hz, full-size polar frames with navigation and labels.
  const std::vector<SonarFrame> stream = io::read_sonar_image_log(dir / "a" / "stream");
  ASSERT_EQ(stream.size(), 21u);
  EXPECT_EQ(stream[0].ping.range_bins(), 400u);
  EXPECT_EQ(stream[0].ping.beams(), 256u);
  EXPECT_NEAR(stream[20].ping.stamp_s, 4.0, 1e-9);
  for (const auto& f : stream) {
    EXPECT_TRUE(f.has_navigation);
    EXPECT_TRUE(f.labelled);
  }
  // The labels agree with the ground truth beside them: informative = 3 visible X features.
  std::map<int, int> visible;
  std::ifstream features(dir / "a" / "stream" / "features.csv");
  std::string line;
  std::getline(features, line);
  while (std::getline(features, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 12u) << line;
    if (cells[11] == "1") ++visible[std::stoi(cells[0])];
  }
  int informative = 0;
  for (std::size_t k = 0; k < stream.size(); ++k) {
    EXPECT_EQ(stream[k].informative, visible[static_cast<int>(k)] >= 3) << "frame " << k;
    informative += stream[k].informative ? 1 : 0;
  }
  // An orbit 4.5 m from the X, 1.4 m above the floor: the X is in view for most of it.
  EXPECT_GE(informative, 5);

  // Scorer passes: shrunk to at most 256 bins x 128 beams, labelled.
  const std::vector<SonarFrame> pass = io::read_sonar_image_log(dir / "a" / "train" / "pass_0000");
  ASSERT_EQ(pass.size(), 41u);
  EXPECT_LE(pass[0].ping.range_bins(), 256u);
  EXPECT_EQ(pass[0].ping.beams(), 128u);

  // generate never overwrites.
  const auto again = test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "a"));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("exists"), std::string::npos) << again.err;
}

TEST(ToolsSonarCli, TrainSonarScorerFromGeneratedLogs) {
  const fs::path dir = test::scratch_dir("sonar_train");
  const fs::path sc = write_scenario(dir, kTinyScenario);
  ASSERT_EQ(test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "data")).exit_code,
            0);
  const fs::path out = dir / "scorer.pt";
  const auto r = test::run_command(exe() + " train sonar-scorer --data " + q(dir / "data") +
                                   " --kind dct-svm --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("validation average precision"), std::string::npos) << r.out;
  const est::FrameScorer scorer = est::FrameScorer::load(out.string());
  EXPECT_EQ(scorer.kind(), est::ScorerKind::kDctSvm);
  // The weights carry the hash of the logs read: "<relative path> <sha256>\n" a file, sorted.
  std::vector<std::string> lines;
  for (const char* sub : {"train", "validation"}) {
    for (const auto& e : fs::recursive_directory_iterator(dir / "data" / sub)) {
      if (e.is_regular_file()) {
        lines.push_back(fs::relative(e.path(), dir / "data").generic_string() + " " +
                        tools::sha256_file(e.path()) + "\n");
      }
    }
  }
  std::sort(lines.begin(), lines.end());
  std::string list;
  for (const auto& l : lines) list += l;
  EXPECT_EQ(scorer.data_hash(), tools::sha256_hex(list));
  EXPECT_NE(scorer.data_hash(), tools::sha256_file(dir / "data" / "manifest.json"));
  EXPECT_EQ(scorer.summary().train_frames, 82u);
  // The stream's frames score in [0, 1].
  const std::vector<SonarFrame> stream = io::read_sonar_image_log(dir / "data" / "stream");
  for (const auto& f : stream) {
    const double s = scorer.score(f.ping);
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
  }
  // An existing --out is kept unless --force.
  const auto again = test::run_command(exe() + " train sonar-scorer --data " + q(dir / "data") +
                                       " --kind dct-svm --out " + q(out));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  // A log without labels cannot train a scorer.
  const auto unlabelled =
      test::run_command(exe() + " train sonar-scorer --train " + q(dir / "missing") +
                        " --validation " + q(dir / "missing") + " --out " + q(dir / "x.pt"));
  EXPECT_EQ(unlabelled.exit_code, 2);
}

TEST(ToolsSonarCli, BadSonarScenariosStopAtValidation) {
  const fs::path dir = test::scratch_dir("sonar_bad");
  struct Case {
    std::string from, to, message;
  };
  const std::vector<Case> cases = {
      {"  ping_rate_hz: 5\n", "  ping_rate_hz: 5\n  sensor: gemini\n", "no sonar spec 'gemini'"},
      {"  ping_rate_hz: 5\n", "  ping_rate_hz: 40\n", "ping"},
      {"  ping_rate_hz: 5\n", "  ping_rate_hz: 5\n  max_range_m: 500\n", "max_range_m 500"},
      {"    kind: pool\n", "    kind: lake\n", "lake"},
      // ASFM's target and feature filter are checked against the scene before anything runs,
      // each with its own message and the value's line and column.
      {"  scorer:\n", "  asfm:\n    features: zzz\n  scorer:\n",
       "scenario.yaml:11:15: sonar.asfm.features 'zzz' matches none of the features of target 0 "
       "(x0): x0/"},
      {"  scorer:\n", "  asfm:\n    target: 5\n  scorer:\n",
       "scenario.yaml:11:13: sonar.asfm.target 5: the pool scene has 1 target(s) (x0); expected an "
       "index 0..0"},
      // A scorer compared twice was trained twice, its rows and metrics over the first's.
      {"  scorer:\n", "  transfer:\n    scorers: [cnn2, atrous, cnn2]\n  scorer:\n",
       "scenario.yaml:11:29: sonar.transfer.scorers lists 'cnn2' twice (first at "},
      {"  scorer:\n", "  asfm:\n    elevation_starts_deg: []\n  scorer:\n",
       "scenario.yaml:11:27: 'sonar.asfm.elevation_starts_deg' must be a list of at least 1 "
       "number, got 0"},
      // The path's points name their key where the scenario holds it (sonar.path).
      {"      radius_m: 4.5\n", "      radius_m: 4.5\n      centre_m: [1]\n",
       "scenario.yaml:21:17: 'sonar.path.orbit.centre_m' must be a list of 2 numbers, got 1"},
      {"    kind: orbit\n", "    kind: pass\n    pass: {start_m: [1, 1], end_m: [1, 1]}\n",
       "'sonar.path.pass.end_m' coincides with start_m"},
  };
  for (const auto& c : cases) {
    std::string text = kTinyScenario;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const fs::path sc = write_scenario(dir, text);
    const auto r = test::run_command(exe() + " validate " + q(sc));
    EXPECT_EQ(r.exit_code, 2) << c.to;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("scenario.yaml:"), std::string::npos) << r.err;
  }
}

// The asfm checks of validation also stop `run` before anything is simulated: no scenario folder.
TEST(ToolsSonarCli, AsfmFilterMatchingNothingStopsTheRunUpFront) {
  const fs::path dir = test::scratch_dir("sonar_asfm_filter");
  const fs::path sc = test::source_dir() / "scenarios" / "ci" / "sonar_pool.yaml";
  const auto v = test::run_command(exe() + " validate " + q(sc) + " --set sonar.asfm.features=zzz");
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_NE(v.err.find("sonar.asfm.features 'zzz' matches none of the features of target 0"),
            std::string::npos)
      << v.err;
  const auto r = test::run_command(exe() + " -q run " + q(sc) + " --out " + q(dir / "runs") +
                                   " --set sonar.asfm.target=5");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("sonar.asfm.target 5: the pool scene has 1 target(s)"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "runs")) << "nothing is written before the checks";
}

using test::write_labelled_log;

TEST(ToolsSonarCli, TrainSonarScorerChecksItsInputsBeforeTraining) {
  const fs::path dir = test::scratch_dir("sonar_train_checks");
  write_labelled_log(dir / "both", {true, false, true, false});
  write_labelled_log(dir / "negatives", {false, false});
  const std::string logs =
      " --train " + q(dir / "both") + " --validation " + q(dir / "negatives") + " --kind dct-svm";
  // --out a folder: refused before any log is read (the logs named do not exist).
  fs::create_directories(dir / "out_dir");
  auto r =
      test::run_command(exe() + " train sonar-scorer --train " + q(dir / "missing") +
                        " --validation " + q(dir / "missing") + " --out " + q(dir / "out_dir"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + (dir / "out_dir").string() + " is a folder"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("missing"), std::string::npos) << r.err;
  // A validation set of one class: no average precision to measure, refused with its logs.
  r = test::run_command(exe() + " train sonar-scorer" + logs + " --out " + q(dir / "w.pt"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the validation frames are 0 informative of 2 (logs " +
                       (dir / "negatives").string() + "); a scorer needs both kinds"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "w.pt"));
  // An image folder without frames.csv has no labels: said before its images are decoded (the
  // broken one would fail first otherwise).
  fs::create_directories(dir / "plain");
  test::run_command("cp " + q(dir / "both" / "frame_000000.png") + " " + q(dir / "plain/a.png"));
  std::ofstream(dir / "plain" / "b.png") << "not a png";
  r = test::run_command(exe() + " train sonar-scorer --train " + q(dir / "plain") +
                        " --validation " + q(dir / "both") + " --out " + q(dir / "w.pt"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(
      r.err.find((dir / "plain").string() + ": has no frames.csv, so no `informative` labels"),
      std::string::npos)
      << r.err;
  // frames.csv without the label column: its header line named.
  fs::create_directories(dir / "nolabel");
  test::run_command("cp " + q(dir / "both" / "frame_000000.png") + " " + q(dir / "nolabel/a.png"));
  std::ofstream(dir / "nolabel" / "frames.csv") << "file,stamp_s\na.png,0\n";
  r = test::run_command(exe() + " train sonar-scorer --train " + q(dir / "nolabel") +
                        " --validation " + q(dir / "both") + " --out " + q(dir / "w.pt"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(
      r.err.find((dir / "nolabel" / "frames.csv").string() + ":1: no column named 'informative'"),
      std::string::npos)
      << r.err;
  // Fields split by ';' are one column to a CSV reader: the message shows the header it read.
  std::ofstream(dir / "nolabel" / "frames.csv") << "file;stamp_s;informative\na.png;0;1\n";
  r = test::run_command(exe() + " train sonar-scorer --train " + q(dir / "nolabel") +
                        " --validation " + q(dir / "both") + " --out " + q(dir / "w.pt"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(":1: no column named 'informative' (the header has "
                       "file;stamp_s;informative); a scorer trains on labels: add a column "
                       "`informative` of 0 and 1, comma-separated like the others"),
            std::string::npos)
      << r.err;
  // An --out that names a file of the logs read: refused with --force too, the file kept.
  const std::string labels = io::read_file(dir / "both" / "frames.csv");
  r = test::run_command(exe() + " train sonar-scorer --train " + q(dir / "both") +
                        " --validation " + q(dir / "both") + " --kind dct-svm --force --out " +
                        q(dir / "both" / "frames.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(" would replace " + (dir / "both" / "frames.csv").string() +
                       ", which this command reads (a file of the sonar logs)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(io::read_file(dir / "both" / "frames.csv"), labels);
}

// The same logs, seed and options give the same weights file: it holds no wall-clock time. The
// DCT + SVM scorer gives the same bytes on any number of threads too.
TEST(ToolsSonarCli, TrainSonarScorerWritesTheSameBytesEachTime) {
  const fs::path dir = test::scratch_dir("sonar_train_bytes");
  write_labelled_log(dir / "train", {true, false, true, false, true, false});
  write_labelled_log(dir / "validation", {true, false, false, true});
  const std::string logs =
      " --train " + q(dir / "train") + " --validation " + q(dir / "validation");
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {"cnn2", {"1", "1"}}, {"dct-svm", {"1", "1", "2"}}};
  for (const auto& [kind, threads] : runs) {
    std::vector<std::string> hashes;
    for (const std::string& t : threads) {
      const fs::path out = dir / (kind + "_" + std::to_string(hashes.size()) + ".pt");
      const auto r = test::run_command(exe() + " -q train sonar-scorer" + logs + " --kind " + kind +
                                       " --epochs 2 --threads " + t + " --out " + q(out));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      hashes.push_back(tools::sha256_file(out));
    }
    for (std::size_t i = 1; i < hashes.size(); ++i) {
      EXPECT_EQ(hashes[i], hashes[0])
          << kind << ": run " << i << " on " << threads[i] << " thread(s), run 0 on " << threads[0];
    }
  }
}

// The realism report on a real log given by --set: a short run.
test::CommandResult realism(const fs::path& runs, const fs::path& real) {
  const fs::path sc = test::source_dir() / "scenarios" / "sonar" / "realism_oculus.yaml";
  return test::run_command(exe() + " -q run " + q(sc) + " --out " + q(runs) +
                           " --set sonar.duration_s=0.3 --set sonar.render.rays_in_elevation=8"
                           " --set sonar.range_bins=100 --set 'sonar.scorer.weights=\"\"'"
                           " --set sonar.realism.real=" +
                           q(real));
}

// The scenario folders a run left: none for a scenario that failed.
std::vector<fs::path> scenario_folders(const fs::path& runs) {
  std::vector<fs::path> out;
  if (!fs::exists(runs)) return out;
  for (const auto& run : fs::directory_iterator(runs))
    for (const auto& e : fs::directory_iterator(run.path()))
      if (e.is_directory()) out.push_back(e.path());
  return out;
}

TEST(ToolsSonarCli, RealismReadsArisInAnyCaseAndRefusesWhatItCannotCompare) {
  const fs::path dir = test::scratch_dir("sonar_realism");
  // An ARIS 3000 recording named .ARIS: read as ARIS, not as Oculus messages.
  std::vector<SonarPing> pings(2);
  for (std::size_t k = 0; k < pings.size(); ++k) {
    SonarPing& p = pings[k];
    p.index = k;
    p.stamp_s = 1.0 + 0.1 * static_cast<double>(k);
    p.sound_speed_mps = 1500.0;
    for (int c = 0; c < 128; ++c) {
      p.bearings_rad.push_back(static_cast<float>((-15.0 + (c + 0.5) * 30.0 / 128) * M_PI / 180));
    }
    for (int i = 0; i < 40; ++i) p.ranges_m.push_back(static_cast<float>(0.75 + 0.0075 * i));
    p.intensity = SonarPing::Image::Constant(40, 128, 20.0f);
    p.intensity(3, 5) = 200.0f;
  }
  io::write_aris(dir / "upper.ARIS", pings);
  auto r = realism(dir / "runs_aris", dir / "upper.ARIS");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  ASSERT_EQ(scenario_folders(dir / "runs_aris").size(), 1u);
  const nlohmann::json m = read_json(scenario_folders(dir / "runs_aris").front() / "metrics.json");
  EXPECT_EQ(m["realism"]["real_pings"], 2);

  // A log the readers accept but the report cannot fit (every intensity 0): exit 2, naming the
  // log, from validate as from run, before the run folder is made (the log was read only once
  // the run had started).
  write_labelled_log(dir / "black", {false});  // frame 0 of write_labelled_log is all 0
  r = realism(dir / "runs_black", dir / "black");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find((dir / "black").string() +
                       ": cannot be compared with simulated pings: all amplitudes are 0"),
            std::string::npos)
      << r.out << r.err;
  EXPECT_FALSE(fs::exists(dir / "runs_black"));
  const fs::path sc = test::source_dir() / "scenarios" / "sonar" / "realism_oculus.yaml";
  const auto v = test::run_command(exe() + " -q validate " + q(sc) +
                                   " --set sonar.realism.real=" + q(dir / "black"));
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_NE(v.err.find((dir / "black").string() + ": cannot be compared"), std::string::npos)
      << v.err;
  // A truncated Oculus file: the reader's byte offset, at validation.
  {
    std::ifstream in(test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw",
                     std::ios::binary);
    std::string bytes(std::istreambuf_iterator<char>(in), {});
    bytes.resize(10);
    std::ofstream(dir / "short.raw", std::ios::binary) << bytes;
  }
  const auto t = test::run_command(exe() + " -q validate " + q(sc) +
                                   " --set sonar.realism.real=" + q(dir / "short.raw"));
  EXPECT_EQ(t.exit_code, 2) << t.err;
  EXPECT_NE(t.err.find((dir / "short.raw").string() + ": byte "), std::string::npos) << t.err;

  // An Oculus ping whose outer beam edge reaches past 90 deg: the reader accepts each bearing,
  // the fan cannot be drawn.
  std::string real;
  {
    std::ifstream in(test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw",
                     std::ios::binary);
    real.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(real.size(), 122u + 512u);
  const auto poke16 = [&](std::size_t at, std::int16_t v) { std::memcpy(&real[at], &v, 2); };
  // Beams from -89.9 deg in steps of 0.7 deg: every bearing within +-90 deg, the outer edge of
  // beam 0 (half a step further) beyond.
  for (int j = 0; j < 256; ++j) poke16(122 + 2 * j, static_cast<std::int16_t>(-8990 + j * 70));
  std::ofstream(dir / "wide.raw", std::ios::binary) << real;
  r = realism(dir / "runs_wide", dir / "wide.raw");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find((dir / "wide.raw").string() +
                       ": cannot be compared with simulated pings: ping 0's outer beam edges "
                       "reach"),
            std::string::npos)
      << r.out << r.err;
  EXPECT_FALSE(fs::exists(dir / "runs_wide"));
}

// A pass shorter than one ping interval, and an operator whose mean time per frame is below the
// shortest time she takes, are refused at the key before anything is simulated: both were
// internal errors (a navigation of a single pose; an annotator that could draw no time).
TEST(ToolsSonarCli, PassesShorterThanOnePingAndTooQuickAnOperatorAreRefused) {
  const fs::path dir = test::scratch_dir("sonar_degenerate_keys");
  const fs::path sc = test::source_dir() / "scenarios" / "ci" / "sonar_pool.yaml";
  const std::pair<std::string, std::string> cases[] = {
      {" --set sonar.ping_rate_hz=0.039",
       "sonar_pool.yaml:12:15: sonar.duration_s 25 s is shorter than one ping at ping_rate_hz "
       "0.039; a pass needs at least two pings"},
      {" --set sonar.ping_rate_hz=0.5 --set sonar.duration_s=10 --set 'sonar.scorer.weights=\"\"'"
       " --set sonar.scorer.pass_duration_s=1",
       "--set sonar.scorer.pass_duration_s:1:1: sonar.scorer.pass_duration_s 1 s is shorter "
       "than one ping at ping_rate_hz 0.5"},
      {" --set sonar.experiment=transfer --set sonar.ping_rate_hz=0.02",
       "sonar.transfer.pass_duration_s 30 s is shorter than one ping at ping_rate_hz 0.02"},
      {" --set sonar.annotator.seconds_mean=0.2",
       "--set sonar.annotator.seconds_mean:1:1: 'sonar.annotator.seconds_mean' = 0.2 is out of "
       "range [0.5, 600]"}};
  for (const auto& [set, message] : cases) {
    const auto v = test::run_command(exe() + " -q validate " + q(sc) + set);
    EXPECT_EQ(v.exit_code, 2) << set << ": " << v.err;
    EXPECT_NE(v.err.find(message), std::string::npos) << set << ": " << v.err;
    const auto r =
        test::run_command(exe() + " -q run " + q(sc) + set + " --out " + q(dir / "runs"));
    EXPECT_EQ(r.exit_code, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << set << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "runs")) << set;
  }
  // Two pings (at 0 and 25 s) make a stream; the run is left to the pipeline tests.
  const auto v =
      test::run_command(exe() + " -q validate " + q(sc) + " --set sonar.ping_rate_hz=0.04");
  EXPECT_EQ(v.exit_code, 0) << v.err;
}

}  // namespace
}  // namespace sb
