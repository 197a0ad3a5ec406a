#include "tools/cli/predict_sonar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/io/csv.hpp"
#include "core/io/parse_util.hpp"
#include "core/io/sonar_log.hpp"
#include "core/report/format.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/sonar/frame_scorer.hpp"
#include "tools/cli/train_common.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

namespace {

// One log, scored and played through the proposer.
struct ScoredLog {
  fs::path path;
  io::SonarLogFormat format = io::SonarLogFormat::kOculus;
  std::vector<double> stamps_s;
  std::vector<double> scores;
  est::ProposalRun run;
};

// The files a log is read from: the file, or every file under the folder of an image log.
std::vector<fs::path> files_of(const fs::path& log, io::SonarLogFormat format) {
  if (format != io::SonarLogFormat::kImageFolder) return {log};
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(log))
    if (e.is_regular_file()) out.push_back(e.path());
  return out;
}

void check_options(const PredictSonarFramesArgs& a) {
  const est::ProposerOptions& p = a.proposer;
  if (!(p.t_info >= 0.0 && p.t_info <= 1.0)) {
    throw UsageError("--t-info " + io::detail::to_text(p.t_info) +
                     ": expected a score in [0, 1] (the scorer's sigmoid output)");
  }
  if (!(p.t_motion_s >= 0.0) || !std::isfinite(p.t_motion_s)) {
    throw UsageError("--t-motion-s " + io::detail::to_text(p.t_motion_s) +
                     ": expected a finite number of seconds >= 0");
  }
  if (!(a.annotation_s >= 0.0) || !std::isfinite(a.annotation_s)) {
    throw UsageError("--annotation-s " + io::detail::to_text(a.annotation_s) +
                     ": expected a finite number of seconds >= 0");
  }
}

// The stamps the proposer plays the frames at: the log's, or k x --frame-period-s. The proposer
// measures T_motion between stamps, so they must increase.
std::vector<double> stamps_of(const std::vector<SonarPing>& pings, const fs::path& log,
                              double frame_period_s) {
  std::vector<double> stamps;
  for (std::size_t k = 0; k < pings.size(); ++k) {
    stamps.push_back(frame_period_s > 0.0 ? static_cast<double>(k) * frame_period_s
                                          : pings[k].stamp_s);
  }
  for (std::size_t k = 1; k < stamps.size(); ++k) {
    if (!(stamps[k] > stamps[k - 1])) {
      throw InputError::in_file(
          log.string(), "frame " + std::to_string(k) + " is stamped " +
                            io::detail::to_text(stamps[k]) + " s and frame " +
                            std::to_string(k - 1) + " " + io::detail::to_text(stamps[k - 1]) +
                            " s; the proposer needs increasing stamps (Oculus pings of message "
                            "version 0 and 1 carry none): pass --frame-period-s SECONDS to stamp "
                            "frame k at k x SECONDS");
    }
  }
  return stamps;
}

}  // namespace

int predict_sonar_frames_command(const PredictSonarFramesArgs& a) {
  if (!a.out.empty()) check_output_file(a.out, "--out " + a.out, a.force);
  check_options(a);
  if (a.logs.empty()) throw UsageError("predict sonar-frames needs sonar logs");
  learn::set_threads(a.threads, 1);
  const est::FrameScorer scorer = est::FrameScorer::load(a.weights);
  std::vector<ScoredLog> logs;
  std::vector<fs::path> files;
  for (const std::string& l : a.logs) {
    ScoredLog s;
    s.path = l;
    s.format = io::sonar_log_format(s.path);
    const std::vector<fs::path> f = files_of(s.path, s.format);
    files.insert(files.end(), f.begin(), f.end());
    logs.push_back(std::move(s));
  }
  if (!a.out.empty()) {
    refuse_input_as_output(a.out, "--out " + a.out, {a.weights}, "the --weights file");
    refuse_input_as_output(a.out, "--out " + a.out, files, "a sonar log");
  }

  for (ScoredLog& s : logs) {
    const std::vector<SonarPing> pings = io::read_sonar_log(s.path);
    s.stamps_s = stamps_of(pings, s.path, a.frame_period_s);
    std::vector<const SonarPing*> frames;
    for (const SonarPing& p : pings) frames.push_back(&p);
    try {
      s.scores = scorer.score(frames);
    } catch (const InputError& e) {
      throw InputError::in_file(s.path.string(), e.what());  // the scorer names the frame
    }
    s.run = est::run_proposer(s.stamps_s, s.scores, a.proposer,
                              [&](std::size_t) { return a.annotation_s; });
  }

  const est::ProposerOptions& po = a.proposer;
  std::printf("%s: %s scorer, input %d x %d (range bins x beams)\n", a.weights.c_str(),
              est::scorer_kind_name(scorer.kind()).c_str(), scorer.input().rows,
              scorer.input().cols);
  const std::string stamped =
      a.frame_period_s > 0.0
          ? ", frames stamped every " + io::detail::to_text(a.frame_period_s) + " s"
          : "";
  std::printf("proposer: T_info %s, T_motion %s s, N_thresh %d, %s s a frame to annotate%s\n",
              io::detail::to_text(po.t_info).c_str(), io::detail::to_text(po.t_motion_s).c_str(),
              po.n_thresh, io::detail::to_text(a.annotation_s).c_str(), stamped.c_str());
  std::vector<std::vector<std::string>> rows;
  for (const ScoredLog& s : logs) {
    const std::size_t informative = static_cast<std::size_t>(
        std::count_if(s.scores.begin(), s.scores.end(), [&](double x) { return x >= po.t_info; }));
    std::printf("%s (%s)\n  %zu frame(s), %zu informative (score >= %s), %zu proposed\n",
                s.path.string().c_str(), io::sonar_log_format_name(s.format).c_str(),
                s.scores.size(), informative, io::detail::to_text(po.t_info).c_str(),
                s.run.proposed.size());
    if (!s.run.proposed.empty()) {
      std::printf("  %8s %14s %8s\n", "frame", "stamp_s", "score");
      for (std::size_t k : s.run.proposed) {
        std::printf("  %8zu %14s %8s\n", k,
                    report::format_number(s.stamps_s[k], report::NumberFormat::kFixed, 3).c_str(),
                    report::format_number(s.scores[k], report::NumberFormat::kFixed, 4).c_str());
      }
    }
    const std::set<std::size_t> candidates(s.run.candidates.begin(), s.run.candidates.end());
    const std::set<std::size_t> proposed(s.run.proposed.begin(), s.run.proposed.end());
    for (std::size_t k = 0; k < s.scores.size(); ++k) {
      rows.push_back({s.path.string(), std::to_string(k), io::detail::to_text(s.stamps_s[k]),
                      io::detail::to_text(s.scores[k]), s.scores[k] >= po.t_info ? "1" : "0",
                      candidates.count(k) > 0 ? "1" : "0", proposed.count(k) > 0 ? "1" : "0"});
    }
  }
  if (!a.out.empty()) {
    io::write_csv(
        a.out, {"log", "frame", "stamp_s", "score", "informative", "candidate", "proposed"}, rows);
    std::printf("frames: %s\n", a.out.c_str());
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace sb::tools
