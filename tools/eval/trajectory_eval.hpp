// Evaluation of an estimated trajectory against ground truth: ATE, RPE over frames and distance,
// the KITTI drift metric, with tables and figures for the report. Shared by `statebench eval
// traj` and the trajectory runner, so both report the same numbers under the same names.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/metrics/trajectory_error.hpp"
#include "core/report/table.hpp"
#include "core/types/trajectory.hpp"
#include "tools/runners/runner.hpp"

namespace sb::tools {

struct TrajectoryEvalOptions {
  std::size_t rpe_step_frames = 1;                                  // RPE over this many frames
  double rpe_step_m = 100.0;                                        // RPE over this path length
  metrics::AlignmentMode alignment = metrics::AlignmentMode::kSE3;  // for ATE
  std::vector<double> drift_lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  std::size_t drift_step_frames = 10;
  // Pair poses by stamp (nearest within max_dt_s) instead of by index.
  bool associate_by_stamp = false;
  double max_dt_s = 0.02;
  bool figures = true;
};

struct TrajectoryEvaluation {
  nlohmann::json metrics;  // see docs/metrics.md for the names
  std::vector<report::Table> tables;
  std::vector<Figure> figures;
};

TrajectoryEvaluation evaluate_trajectory(const Trajectory& estimate, const Trajectory& ground_truth,
                                         const TrajectoryEvalOptions& options);

// A few lines for a terminal: APE, RPE and drift statistics.
std::string format_trajectory_metrics(const nlohmann::json& metrics);

// Trajectory files: "kitti" (poses, optional times file), "tum", "nclt" (ground-truth CSV; rows
// of NaN are skipped with a warning that counts them, or, when note is given, with that sentence
// (no full stop) put there instead, empty when none was skipped). With a KITTI calib file the
// poses are turned from the camera into the LIDAR frame (Tr^-1 P Tr).
struct TrajectorySource {
  std::string format = "kitti";
  std::filesystem::path poses;
  std::filesystem::path times;  // kitti only; empty: 0.1 s a frame
  std::filesystem::path calib;  // kitti only; empty: keep the camera frame
};
Trajectory load_trajectory(const TrajectorySource& source, std::string* note = nullptr);

// Alignment names used on the command line and in scenarios.
metrics::AlignmentMode parse_alignment(const std::string& name);
const std::vector<std::string>& alignment_names();

}  // namespace sb::tools
