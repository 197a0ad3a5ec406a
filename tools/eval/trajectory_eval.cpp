#include "tools/eval/trajectory_eval.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "core/io/parse_util.hpp"
#include "core/io/tum.hpp"
#include "core/metrics/kitti_drift.hpp"
#include "tools/eval/trajectory_figures.hpp"

namespace sb::tools {

namespace {

nlohmann::json number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

nlohmann::json summary_json(const metrics::Summary& s) {
  return {{"count", s.count},           {"mean", number(s.mean)}, {"std", number(s.std)},
          {"median", number(s.median)}, {"max", number(s.max)},   {"rmse", number(s.rmse)}};
}

const char* alignment_name(metrics::AlignmentMode mode) {
  switch (mode) {
    case metrics::AlignmentMode::kNone:
      return "none";
    case metrics::AlignmentMode::kFirstPose:
      return "first";
    case metrics::AlignmentMode::kSE3:
      return "se3";
    case metrics::AlignmentMode::kSim3:
      return "sim3";
  }
  return "";
}

void add_summary_row(report::Table& t, const std::string& name, const metrics::Summary& s) {
  t.add_row({name, static_cast<double>(s.count), s.mean, s.std, s.median, s.max, s.rmse});
}

}  // namespace

const std::vector<std::string>& alignment_names() {
  static const std::vector<std::string> names = {"se3", "sim3", "first", "none"};
  return names;
}

metrics::AlignmentMode parse_alignment(const std::string& name) {
  if (name == "none") return metrics::AlignmentMode::kNone;
  if (name == "first") return metrics::AlignmentMode::kFirstPose;
  if (name == "se3") return metrics::AlignmentMode::kSE3;
  if (name == "sim3") return metrics::AlignmentMode::kSim3;
  throw UsageError("unknown alignment '" + name + "' (use se3, sim3, first or none)");
}

Trajectory load_trajectory(const TrajectorySource& source, std::string* note) {
  if (source.format == "kitti") {
    Trajectory t = io::read_kitti_trajectory(source.poses, source.times);
    if (!source.calib.empty()) t = t.conjugated(io::read_kitti_calib(source.calib).velo_to_cam());
    return t;
  }
  if (!source.times.empty() || !source.calib.empty()) {
    throw UsageError("times and calib files go with the kitti format only");
  }
  if (source.format == "tum") return io::read_tum(source.poses);
  if (source.format == "nclt") {
    // Real ground-truth files start with rows of NaN (no fix yet); they are no poses, but a user
    // pairing by index is told how many rows were left out.
    std::vector<std::size_t> nan_lines;
    Trajectory t = io::read_nclt_ground_truth(source.poses, &nan_lines);
    std::string skipped;
    if (nan_lines.size() == 1) {
      skipped = source.poses.string() + ": skipped 1 row holding NaN (line " +
                std::to_string(nan_lines.front()) + "); " + std::to_string(t.size()) +
                " poses read";
    } else if (!nan_lines.empty()) {
      skipped = source.poses.string() + ": skipped " + std::to_string(nan_lines.size()) +
                " rows holding NaN (the first on line " + std::to_string(nan_lines.front()) +
                ", the last on line " + std::to_string(nan_lines.back()) + "); " +
                std::to_string(t.size()) + " poses read";
    }
    if (note) {
      *note = skipped;
    } else if (!skipped.empty()) {
      spdlog::warn("{}", skipped);
    }
    return t;
  }
  throw UsageError("unknown trajectory format '" + source.format + "' (use kitti, tum or nclt)");
}

TrajectoryEvaluation evaluate_trajectory(const Trajectory& estimate, const Trajectory& ground_truth,
                                         const TrajectoryEvalOptions& options) {
  if (!options.associate_by_stamp && estimate.size() != ground_truth.size()) {
    throw InputError("the estimate has " + std::to_string(estimate.size()) +
                     " poses and the ground truth " + std::to_string(ground_truth.size()) +
                     "; pairing by index needs as many of each (or pair them by time stamp)");
  }
  const metrics::Association pairs =
      options.associate_by_stamp
          ? metrics::associate_by_stamp(estimate, ground_truth, options.max_dt_s)
          : metrics::associate_by_index(estimate, ground_truth);
  if (pairs.matched() < 2) {
    std::string message =
        "only " + std::to_string(pairs.matched()) + " poses of the estimate match the ground truth";
    if (options.associate_by_stamp && !estimate.empty() && !ground_truth.empty()) {
      // Stamps in another unit (nanoseconds) or of another clock (from 0 against the epoch)
      // match nothing; the ranges show it.
      const auto range = [](const Trajectory& t) {
        return io::detail::to_text(t.stamps_s.front()) + " to " +
               io::detail::to_text(t.stamps_s.back()) + " s";
      };
      const double dt = options.max_dt_s;
      const bool apart = estimate.stamps_s.back() + dt < ground_truth.stamps_s.front() ||
                         ground_truth.stamps_s.back() + dt < estimate.stamps_s.front();
      message += " within " + io::detail::to_text(dt) + " s of a stamp; need at least 2. The " +
                 "estimate's stamps run from " + range(estimate) + ", the ground truth's from " +
                 range(ground_truth) +
                 (apart ? ": the ranges do not overlap; are both in seconds of the same clock "
                          "(not nanoseconds, not from 0 against the epoch)?"
                        : "");
    } else {
      message += "; need at least 2";
    }
    throw InputError(message);
  }
  const Trajectory& est = pairs.estimate;
  const Trajectory& gt = pairs.ground_truth;

  const metrics::AteResult ate =
      metrics::absolute_trajectory_error(est, gt, metrics::AteOptions{options.alignment});
  const metrics::RpeResult rpe =
      metrics::relative_pose_error_frames(est, gt, options.rpe_step_frames);
  const metrics::RpeResult rpe_d =
      metrics::relative_pose_error_distance(est, gt, options.rpe_step_m);
  metrics::KittiDriftOptions drift_options;
  drift_options.lengths_m = options.drift_lengths_m;
  drift_options.step_frames = options.drift_step_frames;
  const metrics::KittiDrift drift = metrics::kitti_drift(est.poses, gt.poses, drift_options);

  const std::vector<double> lengths = gt.path_lengths_m();
  TrajectoryEvaluation out;
  nlohmann::json& m = out.metrics;
  m["frames"] = {{"estimate", pairs.estimate_count},
                 {"ground_truth", pairs.ground_truth_count},
                 {"matched", pairs.matched()}};
  m["length_m"] = lengths.back();
  m["ate"] = {{"alignment", alignment_name(options.alignment)},
              {"scale", ate.alignment.scale},
              {"rmse_m", number(ate.rmse_m)},
              {"mean_m", number(ate.summary.mean)},
              {"std_m", number(ate.summary.std)},
              {"median_m", number(ate.summary.median)},
              {"max_m", number(ate.summary.max)}};
  m["rpe"] = {{"step_frames", options.rpe_step_frames},
              {"pairs", rpe.errors.size()},
              {"translation_m", summary_json(rpe.translation_m)},
              {"rotation_deg", summary_json(rpe.rotation_deg)}};
  m["rpe_distance"] = {{"step_m", options.rpe_step_m},
                       {"pairs", rpe_d.errors.size()},
                       {"translation_m", summary_json(rpe_d.translation_m)},
                       {"rotation_deg", summary_json(rpe_d.rotation_deg)}};
  nlohmann::json per_length = nlohmann::json::array();
  for (const auto& l : drift.per_length) {
    per_length.push_back({{"length_m", l.length_m},
                          {"segments", l.count},
                          {"translation_pct", number(l.translation_pct)},
                          {"rotation_deg_per_100m", number(l.rotation_deg_per_m * 100.0)}});
  }
  m["kitti"] = {{"segments", drift.segment_count},
                {"translation_pct", number(drift.translation_pct)},
                {"rotation_deg_per_m", number(drift.rotation_deg_per_m)},
                {"rotation_deg_per_100m", number(drift.rotation_deg_per_100m)},
                {"per_length", per_length}};

  report::Table summary("Trajectory error");
  summary.add_column("metric", report::NumberFormat::kFixed, 0)
      .add_column("count", report::NumberFormat::kFixed, 0)
      .add_column("mean", report::NumberFormat::kGeneral, 5)
      .add_column("std", report::NumberFormat::kGeneral, 5)
      .add_column("median", report::NumberFormat::kGeneral, 5)
      .add_column("max", report::NumberFormat::kGeneral, 5)
      .add_column("rmse", report::NumberFormat::kGeneral, 5);
  add_summary_row(summary, std::string("ATE [m] (") + alignment_name(options.alignment) + ")",
                  ate.summary);
  add_summary_row(summary, "RPE " + std::to_string(options.rpe_step_frames) + " frames [m]",
                  rpe.translation_m);
  add_summary_row(summary, "RPE " + std::to_string(options.rpe_step_frames) + " frames [deg]",
                  rpe.rotation_deg);
  char step[64];
  std::snprintf(step, sizeof(step), "%g", options.rpe_step_m);
  add_summary_row(summary, std::string("RPE ") + step + " m [m]", rpe_d.translation_m);
  add_summary_row(summary, std::string("RPE ") + step + " m [deg]", rpe_d.rotation_deg);
  out.tables.push_back(summary);

  report::Table kitti("KITTI drift by segment length");
  kitti.add_column("length_m", report::NumberFormat::kFixed, 0)
      .add_column("segments", report::NumberFormat::kFixed, 0)
      .add_column("translation_pct", report::NumberFormat::kFixed, 4)
      .add_column("rotation_deg_per_100m", report::NumberFormat::kFixed, 4);
  for (const auto& l : drift.per_length) {
    kitti.add_row({l.length_m, static_cast<double>(l.count), l.translation_pct,
                   l.rotation_deg_per_m * 100.0});
  }
  kitti.add_row({std::string("all"), static_cast<double>(drift.segment_count),
                 drift.translation_pct, drift.rotation_deg_per_100m});
  out.tables.push_back(kitti);

  if (options.figures) {
    out.figures = trajectory_figures(est, gt, ate, rpe, drift);
  }
  return out;
}

std::string format_trajectory_metrics(const nlohmann::json& m) {
  const auto num = [](const nlohmann::json& j) -> std::string {
    if (j.is_null()) return "n/a";
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", j.get<double>());
    return buf;
  };
  std::string out;
  out += "frames matched      " + m["frames"]["matched"].dump() + " of " +
         m["frames"]["ground_truth"].dump() + " (ground truth), path " + num(m["length_m"]) +
         " m\n";
  out += "APE (" + m["ate"]["alignment"].get<std::string>() + ")          rmse " +
         num(m["ate"]["rmse_m"]) + " m, mean " + num(m["ate"]["mean_m"]) + " ± " +
         num(m["ate"]["std_m"]) + " m, max " + num(m["ate"]["max_m"]) + " m\n";
  const auto& r = m["rpe"];
  const std::string frames =
      r["step_frames"].get<std::size_t>() == 1 ? " frame)       " : " frames)      ";
  out += "RPE (" + r["step_frames"].dump() + frames + num(r["translation_m"]["mean"]) + " ± " +
         num(r["translation_m"]["std"]) + " m (max " + num(r["translation_m"]["max"]) + "), " +
         num(r["rotation_deg"]["mean"]) + " ± " + num(r["rotation_deg"]["std"]) + " deg (max " +
         num(r["rotation_deg"]["max"]) + ")\n";
  const auto& d = m["rpe_distance"];
  out += "RPE (" + num(d["step_m"]) + " m)         " + num(d["translation_m"]["mean"]) + " ± " +
         num(d["translation_m"]["std"]) + " m, " + num(d["rotation_deg"]["mean"]) + " ± " +
         num(d["rotation_deg"]["std"]) + " deg over " + d["pairs"].dump() + " pairs\n";
  const auto& k = m["kitti"];
  out += "KITTI drift         " + num(k["translation_pct"]) + " % translation, " +
         num(k["rotation_deg_per_100m"]) + " deg/100 m over " + k["segments"].dump() +
         " segments\n";
  return out;
}

}  // namespace sb::tools
