#include "tools/runners/odometry_runner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/io/csv.hpp"
#include "core/metrics/pose_error.hpp"
#include "core/metrics/summary.hpp"
#include "core/report/figure.hpp"
#include "core/report/format.hpp"
#include "estimators/common/dead_reckoning.hpp"
#include "tools/cli/progress.hpp"
#include "tools/eval/trajectory_eval.hpp"
#include "tools/runners/lidar_setup.hpp"
#include "tools/runners/odometry_figures.hpp"
#include "tools/runners/odometry_methods.hpp"
#include "tools/runners/odometry_source.hpp"

namespace sb::tools {

namespace {

struct PairIndex {
  std::size_t sequence = 0;    // which sequence (session) the pair comes from
  std::size_t target, source;  // source is registered onto target
};

// The seed protocol: pairs (i, i + gap) drawn at random from the last `held_out` of the sequence.
std::vector<PairIndex> sample_pairs(std::size_t sequence, std::size_t scans, double held_out,
                                    std::size_t count, std::size_t max_gap, RandomStream rng) {
  const std::size_t begin = held_out_begin(scans, held_out);
  std::vector<PairIndex> pairs;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t gap = 1 + rng.uniform_index(max_gap);
    const std::size_t span = scans - begin;
    if (span <= gap) continue;
    const std::size_t i = begin + rng.uniform_index(span - gap);
    pairs.push_back({sequence, i, i + gap});
  }
  return pairs;
}

// The seed's figure of registered pairs shows point-ICP, DAE + plane-ICP and IRLS-ICP; a run
// without any of them shows its first method.
bool overlay_wanted(const std::string& name, const std::vector<OdometryMethod>& methods) {
  const std::vector<std::string> shown = {"point-icp", "dae+plane-icp", "irls-icp"};
  bool any = false;
  for (const auto& m : methods) {
    any = any || std::find(shown.begin(), shown.end(), m.name()) != shown.end();
  }
  if (!any) return name == methods.front().name();
  return std::find(shown.begin(), shown.end(), name) != shown.end();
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
                    "registration methods, optionally with a pre-processing: sor+plane-icp, ...")
      .length(1)
      .distinct_names();
  scenario::Section& p = o.add_section("pairs", "the pairs protocol");
  p.add_int("count", 100, "pairs drawn").range(1, 1e6);
  p.add_float("held_out_fraction", 0.2, "", "pairs come from this last part of the sequence")
      .range(0.0, 1.0);
  p.add_int("max_gap_frames", 1, "frames between the two scans of a pair, at most").range(1, 1000);
  scenario::Section& r = o.add_section("registration", "settings shared by every method");
  r.add_float("max_correspondence_m", 1.0, "m", "farthest nearest-neighbour pair").range(0.01, 100);
  r.add_int("max_iterations", 50, "iteration cap").range(1, 10000);
  r.add_int("threads", 2, "threads of the registration").range(1, 256);
  r.add_float("source_voxel_m", 0.5, "m",
              "our methods register one source point per voxel of this edge; 0 registers every "
              "point (the seed protocol: standard ICP on raw clouds)")
      .range(0.0, 100.0);
  r.add_int("normal_neighbours", 10,
            "neighbours of each point for its normal and covariance (plane-icp, gicp)")
      .range(3, 64);
  scenario::Section& sor = o.add_section("sor", "statistical outlier removal (the seed's values)");
  sor.add_int("mean_k", 500, "neighbours of each point").range(1, 100000);
  sor.add_float("std_multiplier", 0.25, "", "kept within mean + this x std").range(0.0, 100.0);
  scenario::Section& vox = o.add_section("voxel", "voxel grid");
  vox.add_float("leaf_m", 0.2, "m", "voxel size").range(0.001, 100.0);
  scenario::Section& dae = o.add_section("dae", "the denoising autoencoder");
  dae.add_path("weights", "", "weights file (models/weights/...); needed by dae methods");
  dae.add_float("threshold", 0.5, "", "keep pixels whose output exceeds this").range(0.0, 1.0);
  dae.add_choice("device", {"cpu", "cuda"}, "cpu",
                 "where the network runs; cuda needs a CUDA build of LibTorch and a GPU");
  dae.add_int("voxel_cells", 1,
              "edge of the dae-voxel voxels in pixels (1: one pixel, cell_m high; 2: 0.5 m "
              "with the default projection)")
      .range(1, 8);
  dae.add_choice("precision", {"float32", "bfloat16"}, "float32",
                 "arithmetic of the forward pass; bfloat16 takes about two thirds of the time on "
                 "CPUs with AVX512-BF16, and more than float32 elsewhere");
}

void OdometryRunner::check(const scenario::Value& resolved) const {
  const scenario::Value& o = resolved.at("odometry");
  const scenario::Value& source = o.at("source");
  if (source.at("kind").as_string() == "sim") check_lidar_sections(resolved);
  // The files a real-log source and the DAE read, before the run folder is made.
  const auto require = [](const scenario::Value& section, const std::string& key, bool folder,
                          bool needed) {
    const scenario::Value& v = section.at(key);
    const std::filesystem::path p = v.as_string();
    const auto at = [&](const std::string& msg) { return scenario::error_at(v, msg); };
    if (p.empty()) {
      if (needed) throw at("'" + key + "' is not set");
      return;
    }
    std::error_code ec;
    if (folder ? !std::filesystem::is_directory(p, ec) : !std::filesystem::is_regular_file(p, ec)) {
      throw at(key + " '" + p.string() + "' is not " + (folder ? "a folder" : "a file"));
    }
  };
  if (source.at("kind").as_string() == "kitti") {
    const scenario::Value& k = source.at("kitti");
    require(k, "velodyne_dir", true, true);
    require(k, "poses", false, true);
    require(k, "times", false, false);
    require(k, "calib", false, true);
  } else if (source.at("kind").as_string() == "nclt") {
    const scenario::Value& n = source.at("nclt");
    require(n, "velodyne_sync_dir", true, true);
    require(n, "ground_truth", false, true);
  }
  check_odometry_source(source);
  if (source.at("kind").as_string() == "sessions" && o.at("protocol").as_string() == "sequential") {
    throw InputError::at_line(source.origin().file, source.origin().line, source.origin().column,
                              "the sequential protocol runs on one sequence; a 'sessions' source "
                              "takes the pairs protocol");
  }
  for (const auto& m : o.at("methods").items()) {
    if (m.text().rfind("dae", 0) == 0 && o.at("dae").at("weights").as_string().empty()) {
      throw InputError::at_line(m.origin().file, m.origin().line, m.origin().column,
                                "method '" + m.text() + "' needs odometry.dae.weights");
    }
    if (m.text().rfind("dae", 0) == 0) require(o.at("dae"), "weights", false, true);
  }
  // The DAE keeps pixels whose output exceeds the threshold: 0 keeps every pixel, 1 none.
  const scenario::Value& threshold = o.at("dae").at("threshold");
  if (!(threshold.as_double() > 0.0 && threshold.as_double() < 1.0)) {
    throw scenario::error_at(
        threshold, "odometry.dae.threshold " + threshold.text() + " is not within (0, 1)");
  }
}

void OdometryRunner::run(RunContext& ctx) const {
  const scenario::Value& o = ctx.scenario.at("odometry");
  const bool sequential = o.at("protocol").as_string() == "sequential";
  const scenario::Value& p = o.at("pairs");
  const double held_out = sequential ? 1.0 : p.at("held_out_fraction").as_double();
  const std::vector<LidarSequence> seqs = load_lidar_sequences(ctx.scenario, ctx.rng, held_out);
  std::vector<OdometryMethod> methods;
  for (const auto& m : o.at("methods").items()) methods.emplace_back(m.text(), o, m);

  std::vector<PairIndex> pairs;
  if (sequential) {
    for (std::size_t k = 1; k < seqs[0].scans.size(); ++k) pairs.push_back({0, k - 1, k});
  } else {
    // The pairs are shared out evenly over the sequences; one sequence keeps the stream it had.
    const auto count = static_cast<std::size_t>(p.at("count").as_int());
    const auto max_gap = static_cast<std::size_t>(p.at("max_gap_frames").as_int());
    for (std::size_t s = 0; s < seqs.size(); ++s) {
      const std::size_t share = count / seqs.size() + (s < count % seqs.size() ? 1 : 0);
      const RandomStream rng = seqs.size() == 1
                                   ? ctx.rng.substream("odometry/pairs")
                                   : ctx.rng.substream("odometry/pairs/" + std::to_string(s));
      const auto some = sample_pairs(s, seqs[s].scans.size(), held_out, share, max_gap, rng);
      pairs.insert(pairs.end(), some.begin(), some.end());
    }
    // A drawn gap as long as the held-out part has no pair: it is skipped.
    if (pairs.empty()) {
      throw scenario::error_at(p.at("max_gap_frames"),
                               "no pair was drawn: every gap drawn (1 to max_gap_frames " +
                                   p.at("max_gap_frames").text() +
                                   ") spans the held-out part of its sequence; lower "
                                   "max_gap_frames or raise held_out_fraction");
    }
    if (pairs.size() < count) {
      spdlog::warn(
          "{} of the {} pairs drawn are skipped: their gap spans the held-out part of "
          "the sequence (max_gap_frames {})",
          count - pairs.size(), count, max_gap);
    }
  }
  std::vector<std::vector<bool>> needed(seqs.size());
  for (std::size_t s = 0; s < seqs.size(); ++s) needed[s].assign(seqs[s].scans.size(), false);
  for (const auto& pr : pairs)
    needed[pr.sequence][pr.target] = needed[pr.sequence][pr.source] = true;

  report::Table sizes("Cloud size after pre-processing");
  sizes.add_column("pre-processing", report::NumberFormat::kFixed, 0)
      .add_column("mean points", report::NumberFormat::kFixed, 0)
      .add_column("mean time [s]", report::NumberFormat::kFixed, 4);
  report::Table errors("Registration error");
  errors.add_column("method", report::NumberFormat::kFixed, 0)
      .add_column("translation [m]", report::NumberFormat::kFixed, 0)
      .add_column("rotation [deg]", report::NumberFormat::kFixed, 0)
      .add_column("max translation [m]", report::NumberFormat::kFixed, 4)
      .add_column("max rotation [deg]", report::NumberFormat::kFixed, 4)
      .add_column("time [s]", report::NumberFormat::kFixed, 4);

  // Pre-processing once per scan and pre-processing (methods that share one share its clouds),
  // timed; the clouds of a pre-processing are dropped after the last method that uses it.
  struct Processed {
    std::vector<std::vector<PointCloud>> clouds;  // [sequence][scan]
    std::vector<std::vector<double>> seconds;
    metrics::Summary points;
    double mean_s = 0.0;
  };
  std::map<std::string, Processed> processed;
  const auto preprocessed = [&](std::size_t m) -> const Processed& {
    const OdometryMethod& method = methods[m];
    auto it = processed.find(method.preprocessing());
    if (it != processed.end()) return it->second;
    Processed out;
    out.clouds.resize(seqs.size());
    out.seconds.resize(seqs.size());
    std::vector<double> points;
    double total = 0.0;
    std::size_t scans_needed = 0, done_scans = 0;
    for (const auto& n : needed)
      scans_needed += static_cast<std::size_t>(std::count(n.begin(), n.end(), true));
    Progress bar(method.preprocessing() + " pre-processing", scans_needed);
    for (std::size_t s = 0; s < seqs.size(); ++s) {
      out.clouds[s].resize(seqs[s].scans.size());
      out.seconds[s].assign(seqs[s].scans.size(), 0.0);
      for (std::size_t k = 0; k < seqs[s].scans.size(); ++k) {
        if (!needed[s][k]) continue;
        out.clouds[s][k] = method.preprocess(seqs[s].scans[k], &out.seconds[s][k]);
        points.push_back(static_cast<double>(out.clouds[s][k].size()));
        total += out.seconds[s][k];
        bar.update(++done_scans);
      }
    }
    bar.finish();
    out.points = metrics::summarize(points);
    out.mean_s = total / static_cast<double>(std::max<std::size_t>(1, points.size()));
    sizes.add_row({method.preprocessing(), out.points.mean, out.mean_s});
    return processed.emplace(method.preprocessing(), std::move(out)).first->second;
  };

  const bool figures = ctx.scenario.find_path("outputs.figures")->as_bool() && !pairs.empty();
  bool dae_figure_done = false;
  std::vector<report::Sample> box;
  std::vector<std::vector<std::string>> pair_rows;  // pairs.csv
  const auto num = [](double v, int digits) {
    return report::format_number(v, report::NumberFormat::kFixed, digits);
  };
  nlohmann::json& out = ctx.metrics["methods"];
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const OdometryMethod& method = methods[m];
    const Processed& pre = preprocessed(m);
    if (figures && method.dae() && !dae_figure_done) {
      dae_figure_done = true;
      const PairIndex& first = pairs.front();
      ctx.figures.push_back(
          {"dae_projection.png",
           "The top-down projection of a scan (left) and the pixels the DAE "
           "keeps (right), scan " +
               std::to_string(first.target) + " of " + seqs[first.sequence].name + ".",
           dae_projection_figure(seqs[first.sequence].scans[first.target], *method.dae())});
    }

    std::vector<double> t_err, r_err, time_s;
    std::vector<geom::Pose> increments;
    geom::Pose last = geom::Pose::Identity();
    Progress bar(method.name(), pairs.size());
    for (std::size_t n = 0; n < pairs.size(); ++n) {
      bar.update(n);
      const PairIndex& pr = pairs[n];
      const Trajectory& truth = seqs[pr.sequence].ground_truth;
      const geom::Pose gt = geom::between(truth.poses[pr.target], truth.poses[pr.source]);
      geom::Pose guess = geom::Pose::Identity();
      if (sequential && n > 0) {
        const double dt_last = truth.stamps_s[pr.target] - truth.stamps_s[pairs[n - 1].target];
        const double dt = truth.stamps_s[pr.source] - truth.stamps_s[pr.target];
        guess = est::constant_velocity_guess(last, dt_last, dt);
      }
      const auto& clouds = pre.clouds[pr.sequence];
      const MethodResult res = method.align(clouds[pr.source], clouds[pr.target], guess);
      last = res.transform;
      increments.push_back(res.transform);
      const metrics::PoseError e = metrics::pose_error(res.transform, gt);
      t_err.push_back(e.translation_m);
      r_err.push_back(e.rotation_deg);
      const auto& secs = pre.seconds[pr.sequence];
      time_s.push_back(res.registration_s + secs[pr.source] + (sequential ? 0.0 : secs[pr.target]));
      const metrics::PoseError motion = metrics::pose_error(geom::Pose::Identity(), gt);
      pair_rows.push_back({method.name(), seqs[pr.sequence].name, std::to_string(pr.source),
                           std::to_string(pr.target), num(motion.translation_m, 4),
                           num(motion.rotation_deg, 4), num(e.translation_m, 5),
                           num(e.rotation_deg, 5), num(e.euler_deg.x(), 5), num(e.euler_deg.y(), 5),
                           num(e.euler_deg.z(), 5), num(time_s.back(), 5),
                           std::to_string(res.iterations), res.converged ? "1" : "0"});
      if (n == 0 && figures && overlay_wanted(method.name(), methods)) {
        const LidarSequence& seq = seqs[pr.sequence];
        ctx.figures.push_back(
            {"overlay_" + method.name() + ".png",
             method.name() + " on the first pair (" + seq.name + " scans " +
                 std::to_string(pr.source) + " onto " + std::to_string(pr.target) +
                 "), top-down: the target scan in grey, the source scan placed by the estimate and "
                 "coloured by how far each point lies from where the ground truth puts it.",
             registration_overlay_figure(seq.scans[pr.source], seq.scans[pr.target], res.transform,
                                         gt, method.name())});
      }
    }
    bar.finish();
    const auto ts = metrics::summarize(t_err), rs = metrics::summarize(r_err),
               cs = metrics::summarize(time_s);
    nlohmann::json j = {{"pairs", pairs.size()},
                        {"translation_m", summary_json(ts)},
                        {"rotation_deg", summary_json(rs)},
                        {"time_s", summary_json(cs)},
                        {"points_mean", pre.points.mean},
                        {"preprocess_s", pre.mean_s}};
    if (sequential) {
      const Trajectory& truth = seqs[0].ground_truth;
      const Trajectory est = est::integrate(truth.poses.front(), increments, truth.stamps_s);
      TrajectoryEvalOptions eo;
      eo.figures = false;
      eo.rpe_step_m = 10.0;
      j["trajectory"] = evaluate_trajectory(est, truth, eo).metrics;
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
    bool used_later = false;
    for (std::size_t later = m + 1; later < methods.size(); ++later) {
      used_later = used_later || methods[later].preprocessing() == method.preprocessing();
    }
    if (!used_later) processed.erase(method.preprocessing());
  }
  std::string source = seqs[0].name;
  for (std::size_t s = 1; s < seqs.size(); ++s) source += ", " + seqs[s].name;
  std::size_t scans = 0;
  for (const auto& seq : seqs) scans += seq.scans.size();
  ctx.metrics["sequence"] = {{"source", source}, {"scans", scans}, {"sequences", seqs.size()}};
  ctx.tables.push_back(errors);
  ctx.tables.push_back(sizes);
  io::write_csv(ctx.dir / "pairs.csv",
                {"method", "sequence", "source", "target", "motion_m", "motion_deg",
                 "translation_error_m", "rotation_error_deg", "roll_error_deg", "pitch_error_deg",
                 "yaw_error_deg", "time_s", "iterations", "converged"},
                pair_rows);
  ctx.notes.push_back(
      "pairs.csv holds every pair of every method: the scans (source registered onto target), "
      "the true motion between them, the errors (with the rotation error as roll, pitch and yaw), "
      "the time with pre-processing, the iterations and whether the method converged.");
  if (figures && !box.empty()) {
    report::BoxPlotOptions bo;
    bo.title = "Translational error by method";
    bo.y_label = "translational error [m]";
    bo.width_px = std::max(800, 110 * static_cast<int>(box.size()));
    ctx.figures.push_back({"translation_error.png", "Translational error of every pair, by method.",
                           report::box_plot(box, bo)});
  }
}

}  // namespace sb::tools
