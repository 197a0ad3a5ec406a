#include "core/metrics/trajectory_error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

namespace sb::metrics {

namespace {

void require_same_size(const Trajectory& estimate, const Trajectory& ground_truth,
                       const char* what) {
  if (estimate.size() != ground_truth.size()) {
    throw std::invalid_argument(std::string(what) + ": the estimate has " +
                                std::to_string(estimate.size()) + " poses and the ground truth " +
                                std::to_string(ground_truth.size()) +
                                "; expected index-associated trajectories (use "
                                "associate_by_stamp to pair them by time)");
  }
}

void require_stamps(const Trajectory& t, const char* name) {
  if (t.stamps_s.size() != t.poses.size()) {
    throw std::invalid_argument(std::string("associate_by_stamp: the ") + name + " has " +
                                std::to_string(t.stamps_s.size()) + " stamps for " +
                                std::to_string(t.poses.size()) + " poses; expected one each");
  }
}

void add_pair(Association& a, const Trajectory& estimate, const Trajectory& ground_truth,
              std::size_t i, std::size_t j) {
  a.estimate_index.push_back(i);
  a.ground_truth_index.push_back(j);
  a.estimate.push_back(i < estimate.stamps_s.size() ? estimate.stamps_s[i] : 0.0,
                       estimate.poses[i]);
  a.ground_truth.push_back(j < ground_truth.stamps_s.size() ? ground_truth.stamps_s[j] : 0.0,
                           ground_truth.poses[j]);
}

Eigen::Matrix3Xd positions(const Trajectory& t) {
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    p.col(static_cast<Eigen::Index>(i)) = t.poses[i].translation();
  }
  return p;
}

RpeResult rpe_of_pairs(const Trajectory& estimate, const Trajectory& ground_truth,
                       std::vector<std::size_t> first, std::vector<std::size_t> last) {
  RpeResult r;
  r.errors.reserve(first.size());
  std::vector<double> t_m, r_deg;
  t_m.reserve(first.size());
  r_deg.reserve(first.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    const std::size_t i = first[k];
    const std::size_t j = last[k];
    r.errors.push_back(pose_error(estimate.poses[i], estimate.poses[j], ground_truth.poses[i],
                                  ground_truth.poses[j]));
    t_m.push_back(r.errors.back().translation_m);
    r_deg.push_back(r.errors.back().rotation_deg);
  }
  r.first_index = std::move(first);
  r.last_index = std::move(last);
  r.translation_m = summarize(t_m);
  r.rotation_deg = summarize(r_deg);
  return r;
}

}  // namespace

Association associate_by_index(const Trajectory& estimate, const Trajectory& ground_truth) {
  require_same_size(estimate, ground_truth, "associate_by_index");
  Association a;
  a.estimate_count = estimate.size();
  a.ground_truth_count = ground_truth.size();
  for (std::size_t i = 0; i < estimate.size(); ++i) add_pair(a, estimate, ground_truth, i, i);
  return a;
}

Association associate_by_stamp(const Trajectory& estimate, const Trajectory& ground_truth,
                               double max_dt_s) {
  if (!(max_dt_s >= 0.0) || !std::isfinite(max_dt_s)) {
    throw std::invalid_argument("associate_by_stamp: max_dt_s = " + std::to_string(max_dt_s) +
                                "; expected a finite tolerance >= 0 seconds");
  }
  require_stamps(estimate, "estimate");
  require_stamps(ground_truth, "ground truth");
  const std::vector<double>& gt_s = ground_truth.stamps_s;
  for (std::size_t j = 1; j < gt_s.size(); ++j) {
    if (gt_s[j] < gt_s[j - 1]) {
      throw std::invalid_argument("associate_by_stamp: ground-truth stamp " + std::to_string(j) +
                                  " (" + std::to_string(gt_s[j]) + " s) is earlier than stamp " +
                                  std::to_string(j - 1) + " (" + std::to_string(gt_s[j - 1]) +
                                  " s); expected non-decreasing stamps");
    }
  }

  // Candidates (|dt|, i, j) within the tolerance; the sorted stamps bound the search per pose.
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const double t = estimate.stamps_s[i];
    auto it = std::lower_bound(gt_s.begin(), gt_s.end(), t - max_dt_s);
    for (; it != gt_s.end() && *it <= t + max_dt_s; ++it) {
      candidates.emplace_back(std::abs(*it - t), i, static_cast<std::size_t>(it - gt_s.begin()));
    }
  }
  std::sort(candidates.begin(), candidates.end());

  std::vector<char> est_used(estimate.size(), 0), gt_used(ground_truth.size(), 0);
  std::vector<std::size_t> gt_of_est(estimate.size(), 0);
  for (const auto& [dt, i, j] : candidates) {
    (void)dt;
    if (est_used[i] || gt_used[j]) continue;
    est_used[i] = gt_used[j] = 1;
    gt_of_est[i] = j;
  }

  Association a;
  a.estimate_count = estimate.size();
  a.ground_truth_count = ground_truth.size();
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    if (est_used[i]) add_pair(a, estimate, ground_truth, i, gt_of_est[i]);
  }
  return a;
}

AteResult absolute_trajectory_error(const Trajectory& estimate, const Trajectory& ground_truth,
                                    const AteOptions& options) {
  require_same_size(estimate, ground_truth, "absolute_trajectory_error");
  if (estimate.empty()) {
    throw std::invalid_argument(
        "absolute_trajectory_error: no poses; expected at least one associated pair");
  }

  AteResult r;
  switch (options.alignment) {
    case AlignmentMode::kNone:
      break;
    case AlignmentMode::kFirstPose:
      r.alignment.transform =
          geom::compose(ground_truth.poses.front(), geom::inverse(estimate.poses.front()));
      break;
    case AlignmentMode::kSE3:
    case AlignmentMode::kSim3:
      r.alignment = umeyama_alignment(positions(estimate), positions(ground_truth),
                                      options.alignment == AlignmentMode::kSim3);
      break;
  }

  r.errors_m.reserve(estimate.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Vector3d p = r.alignment.apply(estimate.poses[i].translation());
    r.errors_m.push_back((ground_truth.poses[i].translation() - p).norm());
  }
  r.summary = summarize(r.errors_m);
  r.rmse_m = r.summary.rmse;
  return r;
}

RpeResult relative_pose_error_frames(const Trajectory& estimate, const Trajectory& ground_truth,
                                     std::size_t delta_frames) {
  require_same_size(estimate, ground_truth, "relative_pose_error_frames");
  if (delta_frames == 0) {
    throw std::invalid_argument("relative_pose_error_frames: delta_frames = 0; expected >= 1");
  }
  std::vector<std::size_t> first, last;
  for (std::size_t i = 0; i + delta_frames < estimate.size(); ++i) {
    first.push_back(i);
    last.push_back(i + delta_frames);
  }
  return rpe_of_pairs(estimate, ground_truth, std::move(first), std::move(last));
}

RpeResult relative_pose_error_distance(const Trajectory& estimate, const Trajectory& ground_truth,
                                       double delta_m) {
  require_same_size(estimate, ground_truth, "relative_pose_error_distance");
  if (!(delta_m > 0.0) || !std::isfinite(delta_m)) {
    throw std::invalid_argument("relative_pose_error_distance: delta_m = " +
                                std::to_string(delta_m) + "; expected a positive distance");
  }
  const std::vector<double> d = ground_truth.path_lengths_m();
  std::vector<std::size_t> first, last;
  // d is non-decreasing, so the end of the segment only moves forward with its start.
  std::size_t j = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    // A segment ends at a later pose, even for a delta_m below the path's round-off (where
    // d[i] + delta_m == d[i]).
    j = std::max(j, i + 1);
    while (j < d.size() && d[j] < d[i] + delta_m) ++j;
    if (j == d.size()) break;
    first.push_back(i);
    last.push_back(j);
  }
  return rpe_of_pairs(estimate, ground_truth, std::move(first), std::move(last));
}

}  // namespace sb::metrics
