#include "estimators/sonar/proposer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sb::est {

FrameProposer::FrameProposer(const ProposerOptions& options) : options_(options) {
  if (!std::isfinite(options.t_info)) {
    throw std::invalid_argument("FrameProposer: t_info is not finite");
  }
  if (!(options.t_motion_s >= 0.0) || !std::isfinite(options.t_motion_s)) {
    throw std::invalid_argument(
        "FrameProposer: t_motion_s = " + std::to_string(options.t_motion_s) +
        "; expected a finite value >= 0");
  }
  if (options.n_thresh < 1) {
    throw std::invalid_argument("FrameProposer: n_thresh = " + std::to_string(options.n_thresh) +
                                "; expected >= 1");
  }
}

void FrameProposer::offer(std::size_t frame, double stamp_s, double score) {
  if (!std::isfinite(stamp_s) || !std::isfinite(score)) {
    throw std::invalid_argument("FrameProposer::offer: frame " + std::to_string(frame) +
                                " has a non-finite stamp or score");
  }
  if (stamp_s < last_stamp_s_) {
    throw std::invalid_argument("FrameProposer::offer: frame " + std::to_string(frame) + " at " +
                                std::to_string(stamp_s) + " s is earlier than the frame before (" +
                                std::to_string(last_stamp_s_) + " s); stamps must not decrease");
  }
  last_stamp_s_ = stamp_s;
  if (done()) return;
  // Eq. 5.3: informative enough, and far enough in time from the last proposal.
  if (score >= options_.t_info && stamp_s - last_proposal_s_ >= options_.t_motion_s) {
    candidates_.push_back({frame, score});
  }
}

std::optional<std::size_t> FrameProposer::propose_if_free(double now_s) {
  if (busy_ || done() || candidates_.empty()) return std::nullopt;
  // max_element returns the first of equal maxima: the earliest frame wins a tie.
  const auto best =
      std::max_element(candidates_.begin(), candidates_.end(),
                       [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  const std::size_t frame = best->frame;
  candidates_.clear();
  last_proposal_s_ = now_s;
  busy_ = true;
  return frame;
}

void FrameProposer::annotated(double now_s) {
  if (!busy_) {
    throw std::logic_error("FrameProposer::annotated: no frame is being annotated");
  }
  if (now_s < last_proposal_s_) {
    throw std::invalid_argument("FrameProposer::annotated: finished at " + std::to_string(now_s) +
                                " s, before the frame was proposed at " +
                                std::to_string(last_proposal_s_) + " s");
  }
  busy_ = false;
  ++annotated_n_;
  if (done()) candidates_.clear();  // nothing more will be proposed
}

ProposalRun run_proposer(const std::vector<double>& stamps_s, const std::vector<double>& scores,
                         const ProposerOptions& options,
                         const std::function<double(std::size_t frame)>& annotation_seconds) {
  if (stamps_s.size() != scores.size()) {
    throw std::invalid_argument("run_proposer: " + std::to_string(stamps_s.size()) +
                                " stamps but " + std::to_string(scores.size()) +
                                " scores; expected one score per frame");
  }
  if (!annotation_seconds) throw std::invalid_argument("run_proposer: no annotation time given");

  FrameProposer proposer(options);
  ProposalRun run;
  double finish_s = 0.0;  // when the annotation in progress ends (valid while the operator is busy)

  auto propose = [&](double now_s) {
    const std::optional<std::size_t> frame = proposer.propose_if_free(now_s);
    if (!frame) return;
    const double seconds = annotation_seconds(*frame);
    if (!(seconds >= 0.0) || !std::isfinite(seconds)) {
      throw std::invalid_argument("run_proposer: annotation time of frame " +
                                  std::to_string(*frame) + " is " + std::to_string(seconds) +
                                  " s; expected a finite time >= 0");
    }
    run.proposed.push_back(*frame);
    run.proposed_at_s.push_back(now_s);
    finish_s = now_s + seconds;
  };
  auto finish = [&]() {
    proposer.annotated(finish_s);
    run.annotated_at_s.push_back(finish_s);
  };

  for (std::size_t i = 0; i < stamps_s.size() && !proposer.done(); ++i) {
    const double stamp_s = stamps_s[i];
    // Annotations that end before this frame arrives: the operator takes the best candidate then.
    while (proposer.operator_busy() && finish_s < stamp_s) {
      finish();
      propose(finish_s);
    }
    if (proposer.done()) break;
    const std::size_t before = proposer.candidate_count();
    proposer.offer(i, stamp_s, scores[i]);
    if (proposer.candidate_count() > before) run.candidates.push_back(i);
    if (proposer.operator_busy() && finish_s <= stamp_s) finish();
    propose(stamp_s);
  }
  if (proposer.operator_busy()) finish();

  const double last_annotation_s = run.annotated_at_s.empty() ? 0.0 : run.annotated_at_s.back();
  if (proposer.done()) {
    run.finished_at_s = last_annotation_s;
  } else {
    run.finished_at_s = std::max(stamps_s.empty() ? 0.0 : stamps_s.back(), last_annotation_s);
  }
  return run;
}

std::vector<std::size_t> every_frame(std::size_t frame_count) {
  std::vector<std::size_t> frames(frame_count);
  for (std::size_t i = 0; i < frame_count; ++i) frames[i] = i;
  return frames;
}

std::vector<std::size_t> every_informative_frame(const std::vector<double>& scores, double t_info) {
  std::vector<std::size_t> frames;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (scores[i] >= t_info) frames.push_back(i);
  }
  return frames;
}

std::vector<std::size_t> naive_subsample(std::size_t frame_count, std::size_t count) {
  if (count > frame_count) {
    throw std::invalid_argument("naive_subsample: " + std::to_string(count) + " frames from a " +
                                std::to_string(frame_count) +
                                "-frame stream; expected count <= " + std::to_string(frame_count));
  }
  std::vector<std::size_t> frames(count);
  for (std::size_t k = 0; k < count; ++k) frames[k] = k * frame_count / count;
  return frames;
}

}  // namespace sb::est
