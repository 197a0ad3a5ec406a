// The KITTI odometry benchmark metric (Geiger et al., CVPR 2012; devkit_odometry,
// evaluate_odometry.cpp): translational and rotational drift averaged over all sub-sequences of
// 100, 200, ..., 800 m. Reproduces the devkit's arithmetic in double precision.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/trajectory.hpp"

namespace sb::metrics {

struct KittiDriftOptions {
  // Segment lengths, metres (devkit: 100, 200, ..., 800). Each must be positive and finite.
  std::vector<double> lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  // A segment starts every step_frames frames (devkit: 10, one second of KITTI at 10 Hz).
  std::size_t step_frames = 10;
};

// One evaluated segment: frames first_frame..last_frame, nominal length length_m.
struct KittiSegment {
  std::size_t first_frame = 0;
  std::size_t last_frame = 0;
  double length_m = 0.0;
  // t_err / len: translation of the segment's error transform over the nominal length (m/m).
  double translation_error_per_m = 0.0;
  // r_err / len: rotation angle of the error transform over the nominal length (rad/m).
  double rotation_error_rad_per_m = 0.0;
};

// Averages over the segments of one nominal length.
struct KittiLengthAverage {
  double length_m = 0.0;
  std::size_t count = 0;
  // 100 * mean(t_err / len), percent; NaN when count is 0.
  double translation_pct = std::numeric_limits<double>::quiet_NaN();
  // mean(r_err / len) in degrees per metre; NaN when count is 0.
  double rotation_deg_per_m = std::numeric_limits<double>::quiet_NaN();
};

// The result. When the ground truth is too short for any segment (path length not beyond the
// shortest length, e.g. a 50 m sequence), segment_count is 0, valid() is false and the three
// averages are NaN: no division by zero, and no 0 % that could pass a gate.
struct KittiDrift {
  std::vector<KittiSegment> segments;
  // One entry per options.lengths_m, in that order.
  std::vector<KittiLengthAverage> per_length;
  std::size_t segment_count = 0;
  // 100 * mean over all segments of t_err / len: the benchmark's "translational error [%]".
  double translation_pct = std::numeric_limits<double>::quiet_NaN();
  // mean over all segments of r_err / len, degrees per metre ("rotational error [deg/m]"), and
  // the same per 100 m.
  double rotation_deg_per_m = std::numeric_limits<double>::quiet_NaN();
  double rotation_deg_per_100m = std::numeric_limits<double>::quiet_NaN();

  bool valid() const { return segment_count > 0; }
};

// The KITTI drift of `estimate` against `ground_truth`, frame i against frame i (poses of the
// body in the frame of pose 0, body to world, as in poses/XX.txt). The devkit's steps:
//   dist[i]   = cumulative ground-truth path length (dist[0] = 0);
//   for first = 0, step, 2 step, ... and each len:
//     last    = the first i >= first with dist[i] > dist[first] + len (no segment if none);
//     dgt     = gt[first]^-1 gt[last],  dest = est[first]^-1 est[last];
//     E       = dest^-1 dgt;
//     r_err   = acos(max(min(0.5 (trace(R_E) - 1), 1), -1)),  t_err = |t_E|;
//     store r_err / len and t_err / len;
//   averages over all stored segments (and per len).
// Inverses are general (not the rigid R^T, -R^T t), as the devkit's 4x4 inverse: poses read from
// text are rigid only to their printed precision, and R^T would add a spurious rotation error.
// Rounding remains: acos near 1 turns an error of order 1e-16 in the trace into an angle of order
// 1e-8 rad, so identical trajectories from a file give errors of order 1e-10 deg/m and 1e-14 %
// rather than exactly 0 (as in the devkit); exactly rigid poses such as pure translations give 0.
// Throws std::invalid_argument when the sizes differ, a length is not positive and finite, or
// step_frames is 0.
KittiDrift kitti_drift(const std::vector<geom::Pose>& estimate,
                       const std::vector<geom::Pose>& ground_truth,
                       const KittiDriftOptions& options = {});

// The same on the poses of two trajectories (stamps are ignored: KITTI pairs frames by index).
KittiDrift kitti_drift(const Trajectory& estimate, const Trajectory& ground_truth,
                       const KittiDriftOptions& options = {});

}  // namespace sb::metrics
