// The sonar data path of the CLI: `statebench generate` on a sonar scenario writes labelled image
// logs that read back as the simulator made them, the same seed gives the same bytes, `statebench
// train sonar-scorer` trains from them, and bad sonar scenarios stop at validation with the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/io/sonar_image_log.hpp"
#include "estimators/sonar/frame_scorer.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/generate/manifest.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A short orbit of the X and two short scorer passes: a dataset in a few seconds.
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
    validation_passes: 1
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

}  // namespace
}  // namespace sb
