// `statebench predict sonar-frames`: the trained frame scorer and the frame proposer (dissertation
// section 5.2) on recorded sonar logs, as a lab with a real sonar runs them: every frame of an
// Oculus ping log, an ARIS recording or an image-folder log is scored, and the proposer picks the
// frames an operator would be asked to annotate. The calls are the sonar runner's
// (est::FrameScorer::score, est::run_proposer), so a log on disk is treated as a simulated stream.
#pragma once

#include <string>
#include <vector>

#include "estimators/sonar/proposer.hpp"

namespace sb::tools {

struct PredictSonarFramesArgs {
  std::string weights;            // a scorer written by `train sonar-scorer` (any of the 4 kinds)
  std::vector<std::string> logs;  // Oculus ping logs, .aris recordings or image-folder logs
  est::ProposerOptions proposer;  // T_info, T_motion, N_thresh
  // Seconds the operator takes for each proposed frame, during which the candidates collect: the
  // seed's measured mean for the X target (sim::AnnotatorOptions::seconds_mean). >= 0.
  double annotation_s = 2.63;
  // > 0: frame k of every log is stamped k x this, in place of the stamps the log holds (Oculus
  // pings of message version 0 and 1 hold none). 0: the log's stamps.
  double frame_period_s = 0.0;
  int threads = 2;     // LibTorch intra-op threads of the scorer (inter-op: 1)
  std::string out;     // optional CSV, a row per frame
  bool force = false;  // replace an existing --out file
};

// Reads the scorer, then every log (told apart by io::sonar_log_format), scores its frames and
// plays them through the proposer at their stamps, each log a stream of its own, with an operator
// who takes annotation_s a frame. Prints per log its frames, how many are informative (score >=
// T_info, the proposer's threshold) and the proposed frames with their index, stamp and score.
// With --out, writes the CSV columns log, frame, stamp_s, score, informative, candidate (the frame
// joined the proposer's candidates), proposed, a row per frame in log order, atomically. Throws
// UsageError when --out exists without --force, is a folder or a link to nothing, or is one of
// the files read, and for an option out of range; InputError naming the file for a weights file
// that is no frame scorer, a log that is missing or does not read (its reader's byte offset or
// line), a frame the scorer cannot take (its index), and stamps that do not increase (both frames
// named; --frame-period-s is the fix). Nothing is printed or written before every log is scored.
// Returns 0.
int predict_sonar_frames_command(const PredictSonarFramesArgs& args);

}  // namespace sb::tools
