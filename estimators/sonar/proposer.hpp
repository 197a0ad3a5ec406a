// The frame proposer (dissertation section 5.2.3): sonar frames stream in with a score (the
// sigmoid output of a frame scorer); a frame becomes a candidate when it is informative enough and
// enough time has passed since the last proposal (eq. 5.3):
//
//   score >= T_info   and   stamp - (time of the last proposal) >= T_motion,
//
// and whenever the operator is free the best candidate is proposed (single-shot,
// information-greedy) and the candidate set is cleared. Proposal stops once N_thresh frames are
// annotated or the stream ends. T_motion trades view diversity against keeping the object in the
// field of view; T_info trades frame quality against quantity.
//
// Also here: the baselines of section 5.3.5 that need no features (every frame, every informative
// frame, naive even subsampling). The association baseline is in estimators/sonar/association.hpp.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace sb::est {

struct ProposerOptions {
  // A frame is a candidate only with score >= t_info (the sigmoid output, 0..1). The seed chose
  // 0.99 from the precision-recall curve: few frames are needed, so precision matters more.
  double t_info = 0.99;
  // Seconds between the last proposal and a candidate's stamp, for view diversity. >= 0.
  double t_motion_s = 2.0;
  // Stop after this many annotated frames (the knee of SSE against frame count). >= 1.
  int n_thresh = 5;
};

// The online proposer. Call offer() for every frame as it arrives, propose_if_free() whenever the
// operator may take a frame (after each offer and when an annotation finishes), and annotated()
// when the operator is done with the frame proposed last.
class FrameProposer {
 public:
  // Throws std::invalid_argument when an option is out of range.
  explicit FrameProposer(const ProposerOptions& options = {});

  // A new frame. It joins the candidates when score >= t_info and stamp_s minus the last
  // proposal's time is >= t_motion_s (no time condition before the first proposal). Ignored once
  // done(). Throws std::invalid_argument when stamp_s is earlier than the previous offer's or the
  // score or stamp is not finite.
  void offer(std::size_t frame, double stamp_s, double score);

  // When the operator is free, not done() and candidates exist: returns the candidate with the
  // highest score (the earliest of equal scores), records now_s as the proposal time, clears the
  // candidates and marks the operator busy. Otherwise std::nullopt.
  std::optional<std::size_t> propose_if_free(double now_s);

  // The operator finished annotating the frame proposed last (at the N_thresh-th, the candidates
  // are dropped). Throws std::logic_error when no frame is being annotated, and
  // std::invalid_argument when now_s is before the proposal.
  void annotated(double now_s);

  bool operator_busy() const { return busy_; }
  // N_thresh frames have been annotated.
  bool done() const { return annotated_n_ >= options_.n_thresh; }
  int annotated_count() const { return annotated_n_; }
  std::size_t candidate_count() const { return candidates_.size(); }
  // Time of the last proposal (seconds, -infinity before the first).
  double last_proposal_s() const { return last_proposal_s_; }

 private:
  struct Candidate {
    std::size_t frame;
    double score;
  };
  ProposerOptions options_;
  std::vector<Candidate> candidates_;
  double last_proposal_s_ = -std::numeric_limits<double>::infinity();
  double last_stamp_s_ = -std::numeric_limits<double>::infinity();
  bool busy_ = false;
  int annotated_n_ = 0;
};

// One pass of the proposer over a recorded stream, with an operator who needs
// annotation_seconds(frame) seconds per proposed frame.
struct ProposalRun {
  std::vector<std::size_t> proposed;   // frame indices, in proposal order
  std::vector<double> proposed_at_s;   // when each was proposed (stream time)
  std::vector<double> annotated_at_s;  // when its annotation finished
  // Frames that joined the candidates when they arrived (eq. 5.3), in stream order: the proposed
  // ones and those a better or earlier candidate left behind. Frames after the n_thresh-th
  // annotation finished are offered to no one.
  std::vector<std::size_t> candidates;
  // When the n_thresh-th annotation finished, or, if the stream ran out first, the later of the
  // last stamp and the last annotation.
  double finished_at_s = 0.0;
};

// Plays the stream through a FrameProposer. Frames arrive at their stamps; an annotation that
// finishes before the next frame's stamp frees the operator first (and the best candidate so far
// is proposed at that moment); one that finishes at the same time as a stamp lets that frame join
// the candidates first. No frame is proposed after the stream ends; an annotation in progress then
// still finishes. Throws std::invalid_argument when stamps_s and scores differ in length, stamps
// decrease, or annotation_seconds returns a negative or non-finite time.
ProposalRun run_proposer(const std::vector<double>& stamps_s, const std::vector<double>& scores,
                         const ProposerOptions& options,
                         const std::function<double(std::size_t frame)>& annotation_seconds);

// --- Baselines (section 5.3.5) -----------------------------------------------------------------

// Every frame: 0, 1, ..., frame_count - 1.
std::vector<std::size_t> every_frame(std::size_t frame_count);

// Every frame with score >= t_info, in stream order.
std::vector<std::size_t> every_informative_frame(const std::vector<double>& scores, double t_info);

// `count` frames at an even interval, without looking at them: frame floor(k * frame_count /
// count) for k = 0 .. count - 1 (400 frames, 5 -> 0, 80, 160, 240, 320). Throws
// std::invalid_argument when count > frame_count; count 0 gives none.
std::vector<std::size_t> naive_subsample(std::size_t frame_count, std::size_t count);

}  // namespace sb::est
