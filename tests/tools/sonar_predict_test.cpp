// `statebench predict sonar-frames`: the shipped frame scorer (and one trained here in a second)
// and the frame proposer run on recorded logs, as a lab with a real sonar runs them: the real
// Oculus M1200d ping, a simulated image-folder stream written by `statebench generate` and an
// ARIS recording. The scores are the library's own, the proposals obey T_info and T_motion, and
// bad input stops the command naming the file, with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/io/aris.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/io/oculus.hpp"
#include "core/io/sonar_image_log.hpp"
#include "estimators/sonar/frame_scorer.hpp"
#include "estimators/sonar/proposer.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/sonar_test_logs.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
fs::path shipped_scorer() { return test::source_dir() / "models" / "weights" / "sonar_atrous.pt"; }
fs::path real_ping() { return test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw"; }

// The tiny orbit of the sonar CLI tests with one 1-second scorer pass of each kind: a 21-frame
// stream (4 s at 5 Hz) in about a second.
constexpr const char* kStreamScenario = R"(name: sonar-predict-stream
runner: sonar
seed: 5
sonar:
  duration_s: 4
  ping_rate_hz: 5
  range_bins: 400
  render:
    rays_in_elevation: 48
  scorer:
    passes: 1
    validation_passes: 1
    pass_duration_s: 1
  underwater:
    kind: pool
  path:
    kind: orbit
    depth_m: 1.6
    orbit:
      radius_m: 4.5
)";

using test::write_labelled_log;

// Two ARIS 3000 frames, 128 beams by 40 samples, 0.1 s apart.
void write_aris_log(const fs::path& file) {
  std::vector<SonarPing> pings(2);
  for (std::size_t k = 0; k < pings.size(); ++k) {
    SonarPing& p = pings[k];
    p.index = k;
    p.stamp_s = 1.0 + 0.1 * static_cast<double>(k);
    for (int c = 0; c < 128; ++c) {
      p.bearings_rad.push_back(static_cast<float>((-15.0 + (c + 0.5) * 30.0 / 128) * M_PI / 180));
    }
    for (int i = 0; i < 40; ++i) p.ranges_m.push_back(static_cast<float>(0.75 + 0.0075 * i));
    p.intensity = SonarPing::Image::Constant(40, 128, 20.0f + 30.0f * static_cast<float>(k));
    p.intensity(3, 5) = 200.0f;
  }
  io::write_aris(file, pings);
}

std::vector<const SonarPing*> pointers(const std::vector<SonarPing>& pings) {
  std::vector<const SonarPing*> p;
  for (const auto& ping : pings) p.push_back(&ping);
  return p;
}

class SonarPredict : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::scratch_dir("sonar-predict"));
    std::ofstream(*dir_ / "stream.yaml") << kStreamScenario;
    generated_ = new test::CommandResult(test::run_command(
        exe() + " -q generate " + q(*dir_ / "stream.yaml") + " --out " + q(*dir_ / "data")));
  }
  static void TearDownTestSuite() {
    delete generated_;
    delete dir_;
  }
  static const fs::path& dir() { return *dir_; }
  static fs::path stream() { return *dir_ / "data" / "stream"; }
  static std::string predict(const fs::path& weights, const std::string& args) {
    return exe() + " -q predict sonar-frames --weights " + q(weights) + " " + args;
  }

  static fs::path* dir_;
  static test::CommandResult* generated_;
};
fs::path* SonarPredict::dir_ = nullptr;
test::CommandResult* SonarPredict::generated_ = nullptr;

// Columns of the CSV, checked against what the scorer and the proposer give through the library.
void expect_rows_of(const io::CsvTable& t, std::size_t first, const fs::path& log,
                    const std::vector<double>& scores, const std::vector<double>& stamps,
                    const est::ProposerOptions& po, double annotation_s) {
  const est::ProposalRun run =
      est::run_proposer(stamps, scores, po, [&](std::size_t) { return annotation_s; });
  const std::set<std::size_t> candidates(run.candidates.begin(), run.candidates.end());
  const std::set<std::size_t> proposed(run.proposed.begin(), run.proposed.end());
  ASSERT_GE(t.row_count(), first + scores.size());
  double last_proposed_s = -INFINITY;
  for (std::size_t k = 0; k < scores.size(); ++k) {
    const std::size_t r = first + k;
    EXPECT_EQ(t.rows[r][0], log.string());
    EXPECT_EQ(t.rows[r][1], std::to_string(k));
    EXPECT_EQ(t.number(r, 2), stamps[k]) << log << " frame " << k;
    EXPECT_NEAR(t.number(r, 3), scores[k], 1e-6) << log << " frame " << k;
    const bool informative = t.number(r, 3) >= po.t_info;
    EXPECT_EQ(t.rows[r][4], informative ? "1" : "0") << log << " frame " << k;
    EXPECT_EQ(t.rows[r][5], candidates.count(k) ? "1" : "0") << log << " frame " << k;
    EXPECT_EQ(t.rows[r][6], proposed.count(k) ? "1" : "0") << log << " frame " << k;
    // Eq. 5.3: a candidate scores at least T_info; a proposal is a candidate, and comes T_motion
    // or more after the one before (it was proposed no earlier than its own stamp).
    if (t.rows[r][5] == "1") {
      EXPECT_TRUE(informative) << log << " frame " << k;
    }
    if (t.rows[r][6] == "1") {
      EXPECT_EQ(t.rows[r][5], "1") << log << " frame " << k;
      EXPECT_GE(stamps[k] - last_proposed_s, po.t_motion_s) << log << " frame " << k;
      last_proposed_s = stamps[k];
    }
  }
}

TEST_F(SonarPredict, ScoresAndProposalsOnTheRealOculusPingAndASimulatedStream) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path out = dir() / "frames.csv";
  const fs::path aris = dir() / "two.aris";
  write_aris_log(aris);
  // T_info between the stream's scores (all above 0.999 for the shipped scorer), T_motion of
  // 1 s, a quick operator: several proposals, and frames that are informative but no candidate.
  est::ProposerOptions po;
  po.t_info = 0.9999;
  po.t_motion_s = 1.0;
  po.n_thresh = 4;
  const double annotation_s = 0.5;
  const std::string cmd =
      predict(shipped_scorer(), q(real_ping()) + " " + q(stream()) + " " + q(aris) +
                                    " --t-info 0.9999 --t-motion-s 1 "
                                    "--n-thresh 4 --annotation-s 0.5 --out " +
                                    q(out));
  const auto r = test::run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const est::FrameScorer scorer = est::FrameScorer::load(shipped_scorer().string());
  std::vector<SonarPing> oculus;
  for (auto& p : io::read_oculus_file(real_ping())) oculus.push_back(p.ping);
  std::vector<SonarPing> simulated;
  for (auto& f : io::read_sonar_image_log(stream())) simulated.push_back(f.ping);
  const std::vector<SonarPing> recorded = io::read_aris(aris).frames;
  const std::vector<double> oculus_scores = scorer.score(pointers(oculus));
  const std::vector<double> simulated_scores = scorer.score(pointers(simulated));
  const std::vector<double> aris_scores = scorer.score(pointers(recorded));
  ASSERT_EQ(oculus.size(), 1u);
  ASSERT_EQ(simulated.size(), 21u);
  std::vector<double> simulated_stamps, aris_stamps;
  for (const auto& p : simulated) simulated_stamps.push_back(p.stamp_s);
  for (const auto& p : recorded) aris_stamps.push_back(p.stamp_s);

  const io::CsvTable t = io::read_csv(out);
  ASSERT_EQ(t.header, (std::vector<std::string>{"log", "frame", "stamp_s", "score", "informative",
                                                "candidate", "proposed"}));
  ASSERT_EQ(t.row_count(), 1u + 21u + 2u);
  expect_rows_of(t, 0, real_ping(), oculus_scores, {oculus[0].stamp_s}, po, annotation_s);
  expect_rows_of(t, 1, stream(), simulated_scores, simulated_stamps, po, annotation_s);
  expect_rows_of(t, 22, aris, aris_scores, aris_stamps, po, annotation_s);
  // The stream gives the proposer something to choose: proposals, and informative frames that
  // were not candidates (too soon after a proposal).
  std::size_t proposed = 0, informative = 0, candidates = 0;
  for (std::size_t i = 1; i < 22; ++i) {
    proposed += t.rows[i][6] == "1";
    informative += t.rows[i][4] == "1";
    candidates += t.rows[i][5] == "1";
  }
  EXPECT_GE(proposed, 2u);
  EXPECT_LE(proposed, 4u);
  EXPECT_LT(candidates, informative);

  // The summary: a line per log with its format, and the proposed frames.
  EXPECT_NE(r.out.find(real_ping().string() + " (Oculus ping log)\n  1 frame(s), "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(stream().string() + " (image-folder log)\n  21 frame(s), " +
                       std::to_string(informative) + " informative (score >= 0.9999), " +
                       std::to_string(proposed) + " proposed"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(aris.string() + " (ARIS recording)\n  2 frame(s), "), std::string::npos)
      << r.out;

  // The same inputs give the same bytes: an existing --out is refused and kept, --force replaces
  // it with the same bytes (the default thread count, given).
  const std::string before = io::read_file(out);
  const auto refused = test::run_command(cmd);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--out " + out.string() + " exists; pass --force"), std::string::npos)
      << refused.err;
  EXPECT_EQ(io::read_file(out), before);
  const auto forced = test::run_command(cmd + " --force --threads 2");
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(io::read_file(out), before);
}

// A DCT + SVM scorer trained here (the other kinds load through the same call) on frames of
// another size: the stream's frames are resized to its input and scored as the library does.
TEST_F(SonarPredict, AScorerTrainedOnOtherFramesScoresTheStreamAsTheLibrary) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  write_labelled_log(dir() / "train", {true, false, true, false, true, false});
  write_labelled_log(dir() / "validation", {true, false, false, true});
  const fs::path weights = dir() / "dct_svm.pt";
  const auto trained = test::run_command(exe() + " -q train sonar-scorer --kind dct-svm --train " +
                                         q(dir() / "train") + " --validation " +
                                         q(dir() / "validation") + " --out " + q(weights));
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const fs::path out = dir() / "dct_frames.csv";
  const auto r = test::run_command(predict(weights, q(stream()) + " --t-info 0.5 --out " + q(out)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(weights.string() + ": dct-svm scorer, input 96 x 128"), std::string::npos)
      << r.out;
  const est::FrameScorer scorer = est::FrameScorer::load(weights.string());
  std::vector<SonarPing> simulated;
  std::vector<double> stamps;
  for (auto& f : io::read_sonar_image_log(stream())) {
    stamps.push_back(f.ping.stamp_s);
    simulated.push_back(f.ping);
  }
  est::ProposerOptions po;
  po.t_info = 0.5;
  const io::CsvTable t = io::read_csv(out);
  ASSERT_EQ(t.row_count(), 21u);
  expect_rows_of(t, 0, stream(), scorer.score(pointers(simulated)), stamps, po, 2.63);
}

// Oculus pings of message version 0 and 1 carry no time: two of them are refused as stamps that
// do not increase, with the option that fixes it; with --frame-period-s they are read.
TEST_F(SonarPredict, StampsThatDoNotIncreaseAreRefusedUnlessAPeriodIsGiven) {
  std::string bytes = io::read_file(real_ping());
  const fs::path two = dir() / "two_pings.raw";
  io::write_file_atomic(two, bytes + bytes);
  const fs::path out = dir() / "two_pings.csv";
  const auto r = test::run_command(predict(shipped_scorer(), q(two) + " --out " + q(out)));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(two.string() +
                       ": frame 1 is stamped 0 s and frame 0 0 s; the proposer needs increasing "
                       "stamps (Oculus pings of message version 0 and 1 carry none): pass "
                       "--frame-period-s SECONDS"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  const auto p = test::run_command(
      predict(shipped_scorer(), q(two) + " --frame-period-s 0.5 --out " + q(out)));
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const io::CsvTable t = io::read_csv(out);
  ASSERT_EQ(t.row_count(), 2u);
  EXPECT_EQ(t.rows[0][2], "0");
  EXPECT_EQ(t.rows[1][2], "0.5");
  EXPECT_EQ(t.rows[0][3], t.rows[1][3]);  // the same ping, the same score
  // T_motion (2 s) keeps the second ping from being proposed half a second after the first.
  EXPECT_EQ(t.rows[0][6], "1");
  EXPECT_EQ(t.rows[1][6], "0");
}

TEST_F(SonarPredict, BadLogsWeightsAndOutputsStopTheCommandNamingTheFile) {
  ASSERT_EQ(generated_->exit_code, 0) << generated_->err;
  const fs::path never = dir() / "never.csv";
  const auto expect_error = [&](const std::string& cmd, const std::string& message) {
    const auto e = test::run_command(cmd);
    EXPECT_EQ(e.exit_code, 2) << cmd << "\n" << e.err;
    EXPECT_NE(e.err.find(message), std::string::npos) << cmd << "\n" << e.err;
    EXPECT_EQ(e.err.find("internal error"), std::string::npos) << e.err;
    EXPECT_TRUE(e.out.empty()) << cmd << "\n" << e.out;  // nothing printed of a half run
    EXPECT_FALSE(fs::exists(never)) << cmd;
  };
  const std::string out = " --out " + q(never);
  // A log that is not there, after one that is: nothing of the first is shown or written.
  expect_error(predict(shipped_scorer(), q(real_ping()) + " " + q(dir() / "missing.raw") + out),
               (dir() / "missing.raw").string() +
                   ": no such file or folder; expected a sonar log: an Oculus ping log, an .aris "
                   "recording or an image-folder log");
  // A file that is no Oculus log: its reader names the byte.
  std::ofstream(dir() / "notes.txt") << "not a sonar log\n";
  expect_error(predict(shipped_scorer(), q(dir() / "notes.txt") + out),
               (dir() / "notes.txt").string() + ": byte ");
  // Weights that are no frame scorer, and none at all.
  const fs::path classifier = test::source_dir() / "models" / "weights" / "arm_classifier_lstm.pt";
  expect_error(predict(classifier, q(real_ping()) + out),
               classifier.string() +
                   ": format 'statebench-config-classifier-1' is not "
                   "'statebench-sonar-frame-scorer-1'");
  expect_error(predict(dir() / "missing.pt", q(real_ping()) + out),
               (dir() / "missing.pt").string() + ": ");
  // Options out of range.
  expect_error(predict(shipped_scorer(), q(real_ping()) + " --t-info 1.5" + out),
               "--t-info 1.5: expected a score in [0, 1]");
  expect_error(predict(shipped_scorer(), q(real_ping()) + " --t-motion-s -1" + out),
               "--t-motion-s -1: expected a finite number of seconds >= 0");
  expect_error(predict(shipped_scorer(), q(real_ping()) + " --annotation-s nan" + out),
               "--annotation-s nan: expected a finite number of seconds >= 0");

  // An --out that is a folder or a file read (the weights, a log, a file of an image log) is
  // refused, --force or not, and every input is kept.
  fs::create_directories(dir() / "out_dir");
  const auto folder = test::run_command(
      predict(shipped_scorer(), q(real_ping()) + " --out " + q(dir() / "out_dir")));
  EXPECT_EQ(folder.exit_code, 2) << folder.err;
  EXPECT_NE(folder.err.find("--out " + (dir() / "out_dir").string() + " is a folder"),
            std::string::npos)
      << folder.err;
  const fs::path inputs = dir() / "inputs";
  fs::create_directories(inputs);
  const fs::path weights = inputs / "scorer.pt", ping = inputs / "ping.raw";
  fs::copy_file(shipped_scorer(), weights);
  fs::copy_file(real_ping(), ping);
  fs::copy(stream(), inputs / "stream", fs::copy_options::recursive);
  std::map<fs::path, std::string> before;
  for (const auto& e : fs::recursive_directory_iterator(inputs)) {
    if (e.is_regular_file()) before[e.path()] = io::read_file(e.path());
  }
  const std::string cmd = predict(weights, q(ping) + " " + q(inputs / "stream"));
  const auto expect_refused = [&](const fs::path& target, const std::string& what) {
    const auto e = test::run_command(cmd + " --out " + q(target) + " --force");
    EXPECT_EQ(e.exit_code, 2) << target << "\n" << e.err;
    EXPECT_NE(e.err.find("--out " + target.string() + " would replace " + target.string() +
                         ", which this command reads (" + what + ")"),
              std::string::npos)
        << target << "\n"
        << e.err;
  };
  expect_refused(weights, "the --weights file");
  expect_refused(ping, "a sonar log");
  expect_refused(inputs / "stream" / "frames.csv", "a sonar log");
  for (const auto& [path, bytes] : before) EXPECT_EQ(io::read_file(path), bytes) << path;
}

}  // namespace
}  // namespace sb
