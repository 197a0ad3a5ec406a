// Trajectory-level errors of an estimate against ground truth: association of the two
// trajectories, the absolute trajectory error (ATE) after alignment, and the relative pose error
// (RPE) over a frame step or a distance step (Sturm et al., "A Benchmark for the Evaluation of
// RGB-D SLAM Systems", IROS 2012, section VI).
#pragma once

#include <cstddef>
#include <vector>

#include "core/metrics/pose_error.hpp"
#include "core/metrics/summary.hpp"
#include "core/metrics/umeyama.hpp"
#include "core/types/trajectory.hpp"

namespace sb::metrics {

// Pairs of poses, one of the estimate and one of the ground truth, that describe the same instant.
// Pair k is (estimate_index[k], ground_truth_index[k]); `estimate` and `ground_truth` hold the
// paired poses (and stamps) in pair order, so pair k is estimate.poses[k] against
// ground_truth.poses[k]: the form ATE and RPE take.
struct Association {
  std::vector<std::size_t> estimate_index;
  std::vector<std::size_t> ground_truth_index;
  Trajectory estimate;
  Trajectory ground_truth;
  // Poses in the inputs, matched or not.
  std::size_t estimate_count = 0;
  std::size_t ground_truth_count = 0;

  std::size_t matched() const { return estimate_index.size(); }
};

// Pose i of the estimate with pose i of the ground truth, for every i. Throws
// std::invalid_argument when the sizes differ (use associate_by_stamp then).
Association associate_by_index(const Trajectory& estimate, const Trajectory& ground_truth);

// Each estimate pose with the ground-truth pose nearest in time, when |dt| <= max_dt_s (seconds).
// One-to-one and greedy as in the TUM RGB-D tools (associate.py): candidate pairs are taken in
// order of increasing |dt|, skipping poses already used. Pairs are returned in increasing
// estimate index; poses are not interpolated. Ground-truth stamps must be non-decreasing.
// Throws std::invalid_argument when max_dt_s is negative or not finite, a trajectory has a
// different number of stamps and poses, or the ground-truth stamps decrease (naming the index).
// Zero matches is not an error here: check matched().
Association associate_by_stamp(const Trajectory& estimate, const Trajectory& ground_truth,
                               double max_dt_s);

// How the estimate is brought into the ground-truth frame before the ATE.
enum class AlignmentMode {
  // Positions compared as they are.
  kNone,
  // The rigid transform gt_0 * est_0^-1 that makes the first poses coincide (position and
  // orientation): the error then grows with drift from the start.
  kFirstPose,
  // Least-squares rigid transform of the positions (Umeyama without scale): the usual ATE.
  kSE3,
  // Least-squares similarity (Umeyama with scale): for monocular estimates with unknown scale.
  kSim3,
};

struct AteOptions {
  // Default kSE3, as in the TUM benchmark.
  AlignmentMode alignment = AlignmentMode::kSE3;
};

// Absolute trajectory error: per-pose position errors after alignment.
struct AteResult {
  // |gt_i - A(est_i)| per pose, metres, where A is `alignment` applied to the estimated position.
  std::vector<double> errors_m;
  Summary summary;
  // RMSE of errors_m, metres (the number the TUM benchmark reports; equals summary.rmse).
  double rmse_m = 0.0;
  // Maps estimated positions into the ground-truth frame; identity for kNone, scale 1 unless
  // kSim3.
  Alignment alignment;
};

// ATE of index-associated trajectories: pose i of `estimate` against pose i of `ground_truth`
// (pass Association::estimate and ::ground_truth for time-associated ones). Only positions
// enter the error; orientations matter only through kFirstPose. Throws std::invalid_argument when
// the sizes differ or there are no poses, and (kSim3) when all estimated positions coincide.
AteResult absolute_trajectory_error(const Trajectory& estimate, const Trajectory& ground_truth,
                                    const AteOptions& options = {});

// Relative pose error over pairs (i, j) of poses: for each pair, pose_error(est_i, est_j, gt_i,
// gt_j) (E = (gt_i^-1 gt_j)^-1 (est_i^-1 est_j), see pose_error.hpp). Needs no alignment.
struct RpeResult {
  // Pair k is (first_index[k], last_index[k]), indices into the trajectories passed in.
  std::vector<std::size_t> first_index;
  std::vector<std::size_t> last_index;
  std::vector<PoseError> errors;
  // Summaries of errors[k].translation_m (metres) and errors[k].rotation_deg (degrees). Count 0
  // and NaN statistics when the trajectories are too short for a single pair.
  Summary translation_m;
  Summary rotation_deg;
};

// RPE over a fixed frame step: pairs (i, i + delta_frames) for every i. Index-associated
// trajectories as for the ATE. Throws std::invalid_argument when the sizes differ or
// delta_frames is 0.
RpeResult relative_pose_error_frames(const Trajectory& estimate, const Trajectory& ground_truth,
                                     std::size_t delta_frames);

// RPE over a distance step: pairs (i, j) for every i, where j is the first index with
// d_j >= d_i + delta_m, d being the ground-truth path length (Trajectory::path_lengths_m). Starts
// i from which the rest of the path is shorter than delta_m give no pair. (The KITTI metric uses
// d_j > d_i + len instead; see kitti_drift.hpp.) Throws std::invalid_argument when the sizes
// differ or delta_m is not a positive finite number.
RpeResult relative_pose_error_distance(const Trajectory& estimate, const Trajectory& ground_truth,
                                       double delta_m);

}  // namespace sb::metrics
