#include "core/metrics/kitti_drift.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sb::metrics {

namespace {

// Devkit trajectoryDistances: cumulative translation norms between consecutive GT poses.
std::vector<double> trajectory_distances(const std::vector<geom::Pose>& poses) {
  std::vector<double> dist(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    dist[i] = dist[i - 1] + (poses[i - 1].translation() - poses[i].translation()).norm();
  }
  return dist;
}

// Devkit lastFrameFromSegmentLength: first i >= first with dist[i] > dist[first] + len; returns
// false when there is none.
bool last_frame_from_segment_length(const std::vector<double>& dist, std::size_t first, double len,
                                    std::size_t* last) {
  for (std::size_t i = first; i < dist.size(); ++i) {
    if (dist[i] > dist[first] + len) {
      *last = i;
      return true;
    }
  }
  return false;
}

double rotation_error_rad(const geom::Pose& pose_error) {
  const double d = 0.5 * (pose_error.linear().trace() - 1.0);
  return std::acos(std::max(std::min(d, 1.0), -1.0));
}

void validate(std::size_t estimate_size, std::size_t ground_truth_size,
              const KittiDriftOptions& options) {
  if (estimate_size != ground_truth_size) {
    throw std::invalid_argument("kitti_drift: the estimate has " + std::to_string(estimate_size) +
                                " poses and the ground truth " + std::to_string(ground_truth_size) +
                                "; expected one estimated pose per ground-truth frame");
  }
  if (options.step_frames == 0) {
    throw std::invalid_argument("kitti_drift: step_frames = 0; expected >= 1 (devkit: 10)");
  }
  for (std::size_t k = 0; k < options.lengths_m.size(); ++k) {
    const double len = options.lengths_m[k];
    if (!(len > 0.0) || !std::isfinite(len)) {
      throw std::invalid_argument("kitti_drift: lengths_m[" + std::to_string(k) + "] = " +
                                  std::to_string(len) + "; expected a positive length in metres");
    }
  }
}

}  // namespace

KittiDrift kitti_drift(const std::vector<geom::Pose>& estimate,
                       const std::vector<geom::Pose>& ground_truth,
                       const KittiDriftOptions& options) {
  validate(estimate.size(), ground_truth.size(), options);
  const std::vector<double> dist = trajectory_distances(ground_truth);

  KittiDrift r;
  const std::size_t num_lengths = options.lengths_m.size();
  std::vector<double> t_sum(num_lengths, 0.0), r_sum(num_lengths, 0.0);
  std::vector<std::size_t> count(num_lengths, 0);
  for (std::size_t first = 0; first < ground_truth.size(); first += options.step_frames) {
    for (std::size_t k = 0; k < num_lengths; ++k) {
      const double len = options.lengths_m[k];
      std::size_t last = 0;
      if (!last_frame_from_segment_length(dist, first, len, &last)) continue;
      // General inverses and plain products, as the devkit: poses read from text files are
      // rigid only to their printed precision, and a transpose in place of the inverse would turn
      // that 1e-7 into a rotation error of about 6e-5 deg/m on KITTI 07 against itself.
      const geom::Pose delta_gt = ground_truth[first].inverse(Eigen::Affine) * ground_truth[last];
      const geom::Pose delta_est = estimate[first].inverse(Eigen::Affine) * estimate[last];
      const geom::Pose error = delta_est.inverse(Eigen::Affine) * delta_gt;
      KittiSegment s;
      s.first_frame = first;
      s.last_frame = last;
      s.length_m = len;
      s.translation_error_per_m = error.translation().norm() / len;
      s.rotation_error_rad_per_m = rotation_error_rad(error) / len;
      r.segments.push_back(s);
      t_sum[k] += s.translation_error_per_m;
      r_sum[k] += s.rotation_error_rad_per_m;
      ++count[k];
    }
  }
  r.segment_count = r.segments.size();

  for (std::size_t k = 0; k < num_lengths; ++k) {
    KittiLengthAverage a;
    a.length_m = options.lengths_m[k];
    a.count = count[k];
    if (a.count > 0) {
      const double n = static_cast<double>(a.count);
      a.translation_pct = 100.0 * t_sum[k] / n;
      a.rotation_deg_per_m = geom::rad2deg(r_sum[k] / n);
    }
    r.per_length.push_back(a);
  }

  if (r.valid()) {
    // Summed in segment order, as the devkit does.
    double t_total = 0.0, r_total = 0.0;
    for (const KittiSegment& s : r.segments) {
      t_total += s.translation_error_per_m;
      r_total += s.rotation_error_rad_per_m;
    }
    const double n = static_cast<double>(r.segment_count);
    r.translation_pct = 100.0 * t_total / n;
    r.rotation_deg_per_m = geom::rad2deg(r_total / n);
    r.rotation_deg_per_100m = 100.0 * r.rotation_deg_per_m;
  }
  return r;
}

KittiDrift kitti_drift(const Trajectory& estimate, const Trajectory& ground_truth,
                       const KittiDriftOptions& options) {
  return kitti_drift(estimate.poses, ground_truth.poses, options);
}

}  // namespace sb::metrics
