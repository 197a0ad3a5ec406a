#include "tools/runners/odometry_runner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>

#include "core/error.hpp"
#include "core/metrics/pose_error.hpp"
#include "core/metrics/summary.hpp"
#include "core/report/figure.hpp"
#include "core/report/format.hpp"
#include "estimators/common/dead_reckoning.hpp"
#include "tools/eval/trajectory_eval.hpp"
#include "tools/runners/lidar_setup.hpp"
#include "tools/runners/odometry_methods.hpp"
#include "tools/runners/odometry_source.hpp"

namespace sb::tools {

namespace {

struct PairIndex {
  std::size_t target, source;  // source is registered onto target
};

// The seed protocol: pairs (i, i + gap) drawn at random from the last `held_out` of the sequence.
std::vector<PairIndex> sample_pairs(std::size_t scans, double held_out, std::size_t count,
                                    std::size_t max_gap, RandomStream rng) {
  const std::size_t begin =
      std::min(scans - 2, static_cast<std::size_t>(static_cast<double>(scans) * (1.0 - held_out)));
  std::vector<PairIndex> pairs;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t gap = 1 + rng.uniform_index(max_gap);
    const std::size_t span = scans - begin;
    if (span <= gap) continue;
    const std::size_t i = begin + rng.uniform_index(span - gap);
    pairs.push_back({i, i + gap});
  }
  return pairs;
}

nlohmann::json summary_json(const metrics::Summary& s) {
  return {
      {"mean", s.mean}, {"std", s.count > 1 ? s.std : 0.0}, {"max", s.max}, {"median", s.median}};
}

}  // namespace

std::vector<std::string> odometry_method_names() {
  std::vector<std::string> names;
  for (const auto& reg : registration_names()) {
    names.push_back(reg);
    for (const auto& pre : preprocessing_names()) names.push_back(pre + "+" + reg);
  }
  return names;
}

void OdometryRunner::add_schema(scenario::Section& top) const {
  add_lidar_sections(top);  // used by a simulated source
  scenario::Section& o = top.add_section("odometry", "registration methods on a LIDAR sequence");
  add_odometry_source_schema(o.add_section("source", "where the scans come from"));
  o.add_choice("protocol", {"pairs", "sequential"}, "pairs",
               "pairs: random pairs of the held-out end (the seed protocol); sequential: odometry "
               "over the whole sequence with a constant-velocity guess");
  o.add_string_list("methods", {"point-icp", "plane-icp"}, odometry_method_names(),
                    "registration methods, optionally with a pre-processing: sor+plane-icp, ...");
  scenario::Section& p = o.add_section("pairs", "the pairs protocol");
  p.add_int("count", 100, "pairs drawn").range(1, 1e6);
  p.add_float("held_out_fraction", 0.2, "", "pairs come from this last part of the sequence")
      .range(0.0, 1.0);
  p.add_int("max_gap_frames", 1, "frames between the two scans of a pair, at most").range(1, 1000);
  scenario::Section& r = o.add_section("registration", "settings shared by every method");
  r.add_float("max_correspondence_m", 1.0, "m", "farthest nearest-neighbour pair").range(0.01, 100);
  r.add_int("max_iterations", 50, "iteration cap").range(1, 10000);
  r.add_int("threads", 2, "threads of the registration").range(1, 256);
  scenario::Section& sor = o.add_section("sor", "statistical outlier removal (the seed's values)");
  sor.add_int("mean_k", 500, "neighbours of each point").range(1, 100000);
  sor.add_float("std_multiplier", 0.25, "", "kept within mean + this x std").range(0.0, 100.0);
  scenario::Section& vox = o.add_section("voxel", "voxel grid");
  vox.add_float("leaf_m", 0.2, "m", "voxel size").range(0.001, 100.0);
  scenario::Section& dae = o.add_section("dae", "the denoising autoencoder");
  dae.add_path("weights", "", "weights file (models/weights/...); needed by dae methods");
  dae.add_float("threshold", 0.5, "", "keep pixels whose output exceeds this").range(0.0, 1.0);
}

void OdometryRunner::check(const scenario::Value& resolved) const {
  const scenario::Value& o = resolved.at("odometry");
  if (o.at("source").at("kind").as_string() == "sim") check_lidar_sections(resolved);
  for (const auto& m : o.at("methods").items()) {
    if (m.text().rfind("dae", 0) == 0 && o.at("dae").at("weights").as_string().empty()) {
      throw InputError::at_line(m.origin().file, m.origin().line, m.origin().column,
                                "method '" + m.text() + "' needs odometry.dae.weights");
    }
  }
}

void OdometryRunner::run(RunContext& ctx) const {
  const scenario::Value& o = ctx.scenario.at("odometry");
  const LidarSequence seq = load_lidar_sequence(ctx.scenario, ctx.rng);
  std::vector<OdometryMethod> methods;
  for (const auto& m : o.at("methods").items()) methods.emplace_back(m.text(), o, m);
  const bool sequential = o.at("protocol").as_string() == "sequential";

  // Pre-processing once per scan and method, timed.
  report::Table sizes("Cloud size after pre-processing");
  sizes.add_column("pre-processing", report::NumberFormat::kFixed, 0)
      .add_column("mean points", report::NumberFormat::kFixed, 0)
      .add_column("mean time [s]", report::NumberFormat::kFixed, 4);

  std::vector<PairIndex> pairs;
  if (sequential) {
    for (std::size_t k = 1; k < seq.scans.size(); ++k) pairs.push_back({k - 1, k});
  } else {
    const scenario::Value& p = o.at("pairs");
    pairs = sample_pairs(seq.scans.size(), p.at("held_out_fraction").as_double(),
                         static_cast<std::size_t>(p.at("count").as_int()),
                         static_cast<std::size_t>(p.at("max_gap_frames").as_int()),
                         ctx.rng.substream("odometry/pairs"));
  }
  std::vector<bool> needed(seq.scans.size(), false);
  for (const auto& pr : pairs) needed[pr.target] = needed[pr.source] = true;

  report::Table errors("Registration error");
  errors.add_column("method", report::NumberFormat::kFixed, 0)
      .add_column("translation [m]", report::NumberFormat::kFixed, 0)
      .add_column("rotation [deg]", report::NumberFormat::kFixed, 0)
      .add_column("max translation [m]", report::NumberFormat::kFixed, 4)
      .add_column("max rotation [deg]", report::NumberFormat::kFixed, 4)
      .add_column("time [s]", report::NumberFormat::kFixed, 4);
  std::vector<report::Sample> box;
  std::map<std::string, bool> pre_done;
  nlohmann::json& out = ctx.metrics["methods"];
  for (const auto& method : methods) {
    std::vector<PointCloud> clouds(seq.scans.size());
    std::vector<double> pre_s(seq.scans.size(), 0.0);
    std::vector<double> pre_points;
    double pre_total = 0.0;
    for (std::size_t k = 0; k < seq.scans.size(); ++k) {
      if (!needed[k]) continue;
      clouds[k] = method.preprocess(seq.scans[k], &pre_s[k]);
      pre_points.push_back(static_cast<double>(clouds[k].size()));
      pre_total += pre_s[k];
    }
    const metrics::Summary pts = metrics::summarize(pre_points);
    if (!pre_done[method.preprocessing()]) {
      pre_done[method.preprocessing()] = true;
      sizes.add_row({method.preprocessing(), pts.mean, pre_total / static_cast<double>(pts.count)});
    }

    std::vector<double> t_err, r_err, time_s;
    std::vector<geom::Pose> increments;
    geom::Pose last = geom::Pose::Identity();
    for (std::size_t n = 0; n < pairs.size(); ++n) {
      const PairIndex& pr = pairs[n];
      const geom::Pose gt =
          geom::between(seq.ground_truth.poses[pr.target], seq.ground_truth.poses[pr.source]);
      geom::Pose guess = geom::Pose::Identity();
      if (sequential && n > 0) {
        const double dt_last =
            seq.ground_truth.stamps_s[pr.target] - seq.ground_truth.stamps_s[pairs[n - 1].target];
        const double dt =
            seq.ground_truth.stamps_s[pr.source] - seq.ground_truth.stamps_s[pr.target];
        guess = est::constant_velocity_guess(last, dt_last, dt);
      }
      const MethodResult res = method.align(clouds[pr.source], clouds[pr.target], guess);
      last = res.transform;
      increments.push_back(res.transform);
      const metrics::PoseError e = metrics::pose_error(res.transform, gt);
      t_err.push_back(e.translation_m);
      r_err.push_back(e.rotation_deg);
      time_s.push_back(res.registration_s + pre_s[pr.source] +
                       (sequential ? 0.0 : pre_s[pr.target]));
    }
    const auto ts = metrics::summarize(t_err), rs = metrics::summarize(r_err),
               cs = metrics::summarize(time_s);
    nlohmann::json j = {{"pairs", pairs.size()},
                        {"translation_m", summary_json(ts)},
                        {"rotation_deg", summary_json(rs)},
                        {"time_s", summary_json(cs)},
                        {"points_mean", pts.mean},
                        {"preprocess_s", pre_total / static_cast<double>(pts.count)}};
    if (sequential) {
      const Trajectory est =
          est::integrate(seq.ground_truth.poses.front(), increments, seq.ground_truth.stamps_s);
      TrajectoryEvalOptions eo;
      eo.figures = false;
      eo.rpe_step_m = 10.0;
      j["trajectory"] = evaluate_trajectory(est, seq.ground_truth, eo).metrics;
    }
    out[method.name()] = j;
    const auto pm = [](const metrics::Summary& x) {
      return report::format_number(x.mean, report::NumberFormat::kFixed, 4) + " ± " +
             report::format_number(x.count > 1 ? x.std : 0.0, report::NumberFormat::kFixed, 4);
    };
    errors.add_row({method.name(), pm(ts), pm(rs), ts.max, rs.max, cs.mean});
    box.push_back({method.name(), t_err});
    spdlog::info("{}: {} pairs, translation {:.4f} m, rotation {:.4f} deg, {:.4f} s a pair",
                 method.name(), pairs.size(), ts.mean, rs.mean, cs.mean);
  }
  ctx.metrics["sequence"] = {{"source", seq.name}, {"scans", seq.scans.size()}};
  ctx.tables.push_back(errors);
  ctx.tables.push_back(sizes);
  if (ctx.scenario.find_path("outputs.figures")->as_bool() && !box.empty()) {
    report::BoxPlotOptions bo;
    bo.title = "Translational error by method";
    bo.y_label = "translational error [m]";
    bo.width_px = std::max(800, 110 * static_cast<int>(box.size()));
    ctx.figures.push_back({"translation_error.png", "Translational error of every pair, by method.",
                           report::box_plot(box, bo)});
  }
}

}  // namespace sb::tools
