// The reconstruction experiments: pipeline (CI), frames (Experiment 2), proposal (Experiment 3).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "core/error.hpp"
#include "core/io/sonar_annotations.hpp"
#include "core/metrics/classification.hpp"
#include "core/metrics/summary.hpp"
#include "core/report/figure.hpp"
#include "estimators/sonar/asfm.hpp"
#include "estimators/sonar/association.hpp"
#include "estimators/sonar/proposer.hpp"
#include "tools/cli/progress.hpp"
#include "tools/sonar/sonar_experiments.hpp"
#include "tools/sonar/sonar_figures.hpp"
#include "tools/sonar/sonar_scoring.hpp"

namespace sb::tools {

void add_sonar_experiment_schema(scenario::Section& s) {
  s.add_float("duration_s", 20.0, "s", "length of the stream (pipeline, frames, proposal)")
      .range(0.1, 36000.0);
  scenario::Section& p = s.add_section("proposer", "the frame proposer (estimators/sonar)");
  const est::ProposerOptions dp;
  p.add_float("t_info", dp.t_info, "", "score a candidate needs").range(0.0, 1.0);
  p.add_float("t_motion_s", dp.t_motion_s, "s", "time since the last proposal").range(0.0, 3600.0);
  p.add_int("n_thresh", dp.n_thresh, "annotated frames before stopping").range(1, 100000);
  scenario::Section& a = s.add_section("asfm", "acoustic structure from motion (estimators/sonar)");
  a.add_float("range_sigma_m", 0.0, "m", "click range noise; 0: the click noise in range bins")
      .range(0.0, 10.0);
  a.add_float("bearing_sigma_deg", 0.0, "deg",
              "click bearing noise; 0: the click noise in beam spacings")
      .range(0.0, 45.0);
  // A DVL + INS drifts millimetres between frames a second apart (sim/platform/dvl_ins): the
  // loose 2 cm of a generic odometry factor lets a long chain of frames bend by decimetres.
  a.add_float("odometry_sigma_m", 0.005, "m", "navigation between consecutive frames")
      .range(1e-6, 100.0);
  a.add_float("odometry_sigma_deg", 0.1, "deg", "navigation between consecutive frames")
      .range(1e-6, 180.0);
  a.add_float("odometry_sigma_m_per_m", 0.01, "", "growth with the distance travelled")
      .range(0.0, 10.0);
  a.add_float("click_huber_sigmas", 0.0, "", "Huber loss on clicks (0: least squares)")
      .range(0.0, 100.0);
  a.add_float_list("elevation_starts_deg", {-5.0, 0.0, 5.0}, "deg",
                   "elevations the landmarks start at, one solve each, the lowest cost kept (the "
                   "seed: [0])")
      .length(1);
  a.add_bool("aperture_bound", true,
             "bound each landmark's elevation by the vertical aperture in the frames that see it");
  a.add_int("target", 0, "which target of the scene is reconstructed (index)").range(0, 1000);
  a.add_string("features", "",
               "reconstruct only the target's features whose name holds this (e.g. top_: a "
               "block's top corners; its bottom corners share their range and bearing)");
  scenario::Section& x = s.add_section("transfer", "Experiment 1: transfer of the scorers");
  x.add_string_list("scorers", {"atrous", "cnn2", "cnn3", "dct-svm"},
                    {"atrous", "cnn2", "cnn3", "dct-svm"}, "scorers compared")
      .distinct_names();
  x.add_int("x_passes", 16, "X-pool training passes").range(1, 100000);
  x.add_int("validation_passes", 4, "X-pool validation passes").range(1, 100000);
  x.add_int("seeding_passes", 6, "multi-object passes the seeding frames come from")
      .range(1, 100000);
  x.add_int("seeding_frames", 600, "multi-object frames added to the training set (seeding)")
      .range(1, 10000000);
  x.add_int("test_passes", 8, "test passes of each test pool").range(1, 100000);
  x.add_float("pass_duration_s", 30.0, "s", "duration of every pass").range(1.0, 36000.0);
  x.add_int("repeats", 3, "trainings per scorer (mean and std)").range(1, 1000);
  x.add_float("off_target_fraction", 0.5, "",
              "share of the passes that circle a random point of the pool, not a target")
      .range(0.0, 1.0);
  scenario::Section& f = s.add_section("frames", "Experiment 2: number of frames");
  f.add_int("proposed", 7, "frames proposed (2n + 1 for n = 3)").range(3, 20);
  scenario::Section& rl = s.add_section("realism", "simulated frames beside a real log");
  rl.add_path("real", "", "an Oculus message file, an ARIS file or an image-folder log");
  rl.add_int("range_bands", 32, "range bands of the mean-intensity profile").range(1, 100000);
  scenario::Section& q = s.add_section("proposal", "Experiment 3: selecting informative subsets");
  q.add_int("association_runs", 5, "runs of the random association baseline").range(1, 1000);
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The operator's annotation of each frame, drawn on first use from the frame's own stream, so a
// frame annotated by two methods gets the same clicks.
class Operator {
 public:
  Operator(const SonarLab& lab, const SonarPass& pass, std::string purpose)
      : lab_(lab), pass_(pass), purpose_(std::move(purpose)) {}
  const SonarAnnotation& at(std::size_t k) {
    auto it = cache_.find(k);
    if (it == cache_.end()) {
      RandomStream rng = lab_.stream(purpose_ + "/annotate", k);
      it = cache_.emplace(k, sim::annotate(pass_.frames.at(k), k, lab_.annotator, rng)).first;
    }
    return it->second;
  }
  double seconds(std::size_t k) { return at(k).duration_s; }

 private:
  const SonarLab& lab_;
  const SonarPass& pass_;
  std::string purpose_;
  std::map<std::size_t, SonarAnnotation> cache_;
};

// The landmarks ASFM reconstructs: the target's features whose name holds `filter` (all when it is
// empty). Throws InputError at the scenario value at fault: a target the scene does not have, or a
// filter that matches none of the target's features (the features there are listed).
std::set<int> target_landmarks(const sim::UnderwaterScene& scene, const scenario::Value& asfm) {
  const scenario::Value& target_value = asfm.at("target");
  const scenario::Value& filter_value = asfm.at("features");
  using scenario::error_at;
  const std::int64_t target = target_value.as_int();
  const std::size_t targets = scene.target_names.size();
  if (target < 0 || static_cast<std::size_t>(target) >= targets) {
    std::string names;
    for (const auto& n : scene.target_names) names += (names.empty() ? "" : ", ") + n;
    throw error_at(target_value, "sonar.asfm.target " + std::to_string(target) + ": the " +
                                     scene.kind + " scene has " + std::to_string(targets) +
                                     " target(s) (" + names + "); expected an index 0.." +
                                     std::to_string(targets == 0 ? 0 : targets - 1));
  }
  const std::string filter = filter_value.as_string();
  std::set<int> ids;
  std::string features;
  for (std::size_t i = 0; i < scene.features.size(); ++i) {
    if (scene.feature_target[i] != target) continue;
    features += (features.empty() ? "" : ", ") + scene.feature_names[i];
    if (filter.empty() || scene.feature_names[i].find(filter) != std::string::npos)
      ids.insert(static_cast<int>(i));
  }
  if (ids.empty()) {
    const std::string& name = scene.target_names[static_cast<std::size_t>(target)];
    if (features.empty()) {
      throw error_at(target_value, "sonar.asfm.target " + std::to_string(target) + " (" + name +
                                       ") has no features to reconstruct");
    }
    throw error_at(filter_value, "sonar.asfm.features '" + filter +
                                     "' matches none of the features of target " +
                                     std::to_string(target) + " (" + name + "): " + features);
  }
  return ids;
}

est::AsfmOptions asfm_options(const SonarLab& lab, const scenario::Value& a) {
  est::AsfmOptions o;
  const double click = std::max(0.5, lab.annotator.click_sigma_px);
  const double bin = lab.spec.bin_size_m();
  const double beam = lab.spec.horizontal_fov_rad / lab.spec.beams;
  o.range_sigma_m =
      a.at("range_sigma_m").as_double() > 0 ? a.at("range_sigma_m").as_double() : click * bin;
  o.bearing_sigma_rad = a.at("bearing_sigma_deg").as_double() > 0
                            ? geom::deg2rad(a.at("bearing_sigma_deg").as_double())
                            : click * beam;
  o.odometry_sigma_m = a.at("odometry_sigma_m").as_double();
  o.odometry_sigma_rad = geom::deg2rad(a.at("odometry_sigma_deg").as_double());
  o.odometry_sigma_m_per_m = a.at("odometry_sigma_m_per_m").as_double();
  o.click_huber_sigmas = a.at("click_huber_sigmas").as_double();
  o.drop_single_view_landmarks = true;
  o.initial_elevations_rad.clear();
  for (double e : a.at("elevation_starts_deg").as_doubles())
    o.initial_elevations_rad.push_back(geom::deg2rad(e));
  if (a.at("aperture_bound").as_bool())
    o.elevation_limit_rad = 0.5 * lab.spec.vertical_aperture_rad;
  return o;
}

est::AsfmFrame asfm_frame(const SonarFrame& frame, const SonarAnnotation& annotation,
                          const std::set<int>& landmarks) {
  est::AsfmFrame f;
  f.nav_pose = frame.nav_pose;
  for (const auto& c : annotation.clicks)
    if (landmarks.count(c.feature)) f.clicks.push_back(c);
  return f;
}

struct Reconstruction {
  bool ok = false;
  std::string failure;
  est::AsfmResult result;
  double sse_cm2 = NAN;
  est::LandmarkError error;
  std::size_t frames_used = 0;
};

std::map<int, Eigen::Vector3d> true_landmarks(const sim::UnderwaterScene& scene,
                                              const std::set<int>& ids) {
  std::map<int, Eigen::Vector3d> t;
  for (int id : ids) t[id] = scene.features[static_cast<std::size_t>(id)];
  return t;
}

Reconstruction reconstruct(const SonarPass& pass, Operator& op,
                           const std::vector<std::size_t>& frames, const std::set<int>& landmarks,
                           const est::AsfmOptions& options) {
  Reconstruction r;
  std::vector<est::AsfmFrame> input;
  for (std::size_t k : frames) {
    est::AsfmFrame f = asfm_frame(pass.frames.at(k), op.at(k), landmarks);
    if (!f.clicks.empty()) input.push_back(std::move(f));
  }
  r.frames_used = input.size();
  try {
    r.result = est::solve_asfm(input, options);
  } catch (const std::invalid_argument& e) {
    r.failure = e.what();
    return r;
  }
  std::vector<est::KnownDistance> known;
  for (const auto& [i, j] : pass.scene.dimension_pairs()) {
    if (!landmarks.count(i) || !landmarks.count(j)) continue;
    if (!r.result.landmarks.count(i) || !r.result.landmarks.count(j)) continue;
    known.push_back(
        {i, j, pass.scene.distance_m(static_cast<std::size_t>(i), static_cast<std::size_t>(j))});
  }
  if (known.empty()) {
    r.failure = "fewer than two of the target's landmarks reconstructed";
    return r;
  }
  r.sse_cm2 = est::dimension_sse_cm2(r.result.landmarks, known);
  r.error = est::landmark_error(r.result.landmarks, true_landmarks(pass.scene, landmarks));
  r.ok = true;
  return r;
}

// Scores of every frame of a pass, and the milliseconds one frame took.
std::vector<double> score_pass(const est::FrameScorer& scorer, const SonarPass& pass,
                               double* ms_per_frame) {
  std::vector<double> scores;
  scores.reserve(pass.frames.size());
  const auto t0 = Clock::now();
  for (const auto& f : pass.frames) scores.push_back(scorer.score(f.ping));
  *ms_per_frame = 1e3 * seconds_since(t0) / std::max<std::size_t>(1, pass.frames.size());
  return scores;
}

std::vector<double> stamps_of(const SonarPass& pass) {
  std::vector<double> s;
  for (const auto& f : pass.frames) s.push_back(f.ping.stamp_s);
  return s;
}

std::vector<int> labels_of(const SonarPass& pass) {
  std::vector<int> l;
  for (const auto& f : pass.frames) l.push_back(f.informative ? 1 : 0);
  return l;
}

SonarPass simulate_stream(const SonarLab& lab, const scenario::Value& s, const std::string& name) {
  const double duration = s.at("duration_s").as_double();
  const auto n = static_cast<std::size_t>(std::floor(duration * lab.ping_rate_hz)) + 1;
  Progress progress("render " + name + " stream", n);
  SonarPass pass = simulate_pass(lab, lab.scene, lab.path, duration, lab.stream(name, 0),
                                 [&](std::size_t k) { progress.update(std::min(k, n)); });
  progress.finish();
  return pass;
}

est::ProposerOptions proposer_options(const scenario::Value& p) {
  est::ProposerOptions o;
  o.t_info = p.at("t_info").as_double();
  o.t_motion_s = p.at("t_motion_s").as_double();
  o.n_thresh = static_cast<int>(p.at("n_thresh").as_int());
  return o;
}

void stream_metrics(const SonarPass& pass, const std::vector<double>& scores, RunContext& ctx) {
  const std::vector<int> labels = labels_of(pass);
  // How far navigation drifted from the truth over the stream (the sonar head's position).
  double nav_sq = 0.0, nav_max = 0.0;
  for (const auto& f : pass.frames) {
    const double e = (f.nav_pose.translation() - f.true_pose.translation()).norm();
    nav_sq += e * e;
    nav_max = std::max(nav_max, e);
  }
  const std::size_t informative =
      static_cast<std::size_t>(std::count(labels.begin(), labels.end(), 1));
  ctx.metrics["stream"] = {
      {"frames", pass.frames.size()},
      {"informative", informative},
      {"informative_fraction",
       static_cast<double>(informative) / std::max<std::size_t>(1, labels.size())},
      {"duration_s", pass.duration_s},
      {"navigation_rms_m", std::sqrt(nav_sq / std::max<std::size_t>(1, pass.frames.size()))},
      {"navigation_max_m", nav_max}};
  if (informative > 0 && informative < labels.size()) {
    ctx.metrics["stream"]["average_precision"] = metrics::average_precision(scores, labels);
  }
}

nlohmann::json reconstruction_json(const Reconstruction& r) {
  if (!r.ok) {
    return {{"ok", 0},          {"failure", r.failure},     {"frames", r.frames_used},
            {"landmarks", 0},   {"sse_cm2", nullptr},       {"rms_m", nullptr},
            {"max_m", nullptr}, {"rms_aligned_m", nullptr}, {"solve_ms", nullptr},
            {"iterations", 0}};
  }
  return {{"ok", 1},
          {"frames", r.frames_used},
          {"landmarks", r.result.landmark_count},
          {"sse_cm2", r.sse_cm2},
          {"rms_m", r.error.rms_m},
          {"max_m", r.error.max_m},
          {"rms_aligned_m", r.error.rms_aligned_m},
          {"solve_ms", 1e3 * r.result.solve_s},
          {"iterations", r.result.iterations}};
}

}  // namespace

void check_sonar_experiment(const SonarLab& lab, const scenario::Value& s) {
  const std::string experiment = s.at("experiment").as_string();
  if (experiment != "pipeline" && experiment != "frames" && experiment != "proposal") return;
  // The scene the stream is rendered in, built alone: its targets and features are known before
  // a single ping is rendered.
  sim::World world;
  target_landmarks(sim::build_underwater(lab.scene, world), s.at("asfm"));
}

void run_sonar_pipeline(const SonarLab& lab, const scenario::Value& s, RunContext& ctx) {
  const est::FrameScorer scorer = obtain_scorer(lab, s.at("scorer"), ctx);
  const SonarPass pass = simulate_stream(lab, s, "stream");
  double ms = 0.0;
  const std::vector<double> scores = score_pass(scorer, pass, &ms);
  stream_metrics(pass, scores, ctx);
  ctx.metrics["scorer"]["ms_per_frame"] = ms;
  const est::ProposerOptions po = proposer_options(s.at("proposer"));
  Operator op(lab, pass, "stream");
  const est::ProposalRun run =
      est::run_proposer(stamps_of(pass), scores, po, [&](std::size_t k) { return op.seconds(k); });
  std::size_t proposed_informative = 0;
  for (std::size_t k : run.proposed) proposed_informative += pass.frames[k].informative ? 1 : 0;
  const std::set<int> landmarks = target_landmarks(pass.scene, s.at("asfm"));
  const Reconstruction r =
      reconstruct(pass, op, run.proposed, landmarks, asfm_options(lab, s.at("asfm")));
  // The operator's clicks on the proposed frames, in the format of core/io/sonar_annotations.
  std::vector<SonarAnnotation> clicks;
  for (std::size_t k : run.proposed) clicks.push_back(op.at(k));
  io::write_sonar_annotations(ctx.dir / "annotations.csv", clicks);
  nlohmann::json& m = ctx.metrics["pipeline"];
  m = reconstruction_json(r);
  m["proposed"] = run.proposed.size();
  m["proposed_informative"] = proposed_informative;
  m["finished_at_s"] = run.finished_at_s + (r.ok ? r.result.solve_s : 0.0);
  m["real_time"] = m["finished_at_s"].get<double>() <= pass.duration_s ? 1 : 0;

  // ASFM itself, given every frame the ground truth calls informative (no scorer, no proposer,
  // far more frames than an operator could annotate): what the reconstruction can reach.
  std::vector<std::size_t> informative;
  for (std::size_t k = 0; k < pass.frames.size(); ++k)
    if (pass.frames[k].informative) informative.push_back(k);
  const Reconstruction all =
      reconstruct(pass, op, informative, landmarks, asfm_options(lab, s.at("asfm")));
  ctx.metrics["asfm_informative"] = reconstruction_json(all);

  report::Table t("Pipeline: " + std::to_string(pass.frames.size()) + " frames, " +
                  est::scorer_kind_name(scorer.kind()) + " scorer, T_info " +
                  report::format_number(po.t_info, report::NumberFormat::kGeneral, 3));
  t.add_column("quantity").add_column("value", report::NumberFormat::kGeneral, 4);
  t.add_row({std::string("frames proposed"), static_cast<double>(run.proposed.size())});
  t.add_row(
      {std::string("of them informative (truth)"), static_cast<double>(proposed_informative)});
  t.add_row({std::string("reconstruction SSE [cm^2]"), r.sse_cm2});
  t.add_row({std::string("landmark RMS error [m]"), r.ok ? r.error.rms_m : NAN});
  t.add_row(
      {std::string("landmark RMS error after alignment [m]"), r.ok ? r.error.rms_aligned_m : NAN});
  t.add_row({std::string("ASFM solve [ms]"), r.ok ? 1e3 * r.result.solve_s : NAN});
  t.add_row(
      {"landmark RMS error, all " + std::to_string(informative.size()) + " informative frames [m]",
       all.ok ? all.error.rms_m : NAN});
  t.add_row({std::string("scorer [ms per frame]"), ms});
  t.add_row(
      {std::string("reconstruction done at [s of stream]"), m["finished_at_s"].get<double>()});
  t.add_row({std::string("stream duration [s]"), pass.duration_s});
  ctx.tables.push_back(t);
  if (!r.ok) ctx.notes.push_back("The reconstruction failed: " + r.failure);

  if (!run.proposed.empty()) {
    const std::size_t k = run.proposed.front();
    ctx.figures.push_back({"fan_clicks.png",
                           "The first proposed frame as a fan image, with the operator's clicks "
                           "(green) and the true visible features (red).",
                           fan_with_clicks_png(pass.frames[k], op.at(k))});
  }
  const std::vector<int> labels = labels_of(pass);
  if (std::count(labels.begin(), labels.end(), 1) > 0) {
    ctx.figures.push_back({"precision_recall.png",
                           "Precision and recall of the scorer on this stream, T_info marked.",
                           precision_recall_png(metrics::precision_recall_curve(scores, labels),
                                                po.t_info, "scorer on the stream")});
  }
  if (r.ok) {
    ctx.figures.push_back(
        {"reconstruction.png", "Reconstructed features against the true ones (top-down).",
         reconstruction_png(r.result.landmarks, true_landmarks(pass.scene, landmarks),
                            "ASFM from the proposed frames")});
  }
}

void run_frames_experiment(const SonarLab& lab, const scenario::Value& s, RunContext& ctx) {
  const est::FrameScorer scorer = obtain_scorer(lab, s.at("scorer"), ctx);
  const SonarPass pass = simulate_stream(lab, s, "frames");
  double ms = 0.0;
  const std::vector<double> scores = score_pass(scorer, pass, &ms);
  stream_metrics(pass, scores, ctx);
  est::ProposerOptions po = proposer_options(s.at("proposer"));
  po.n_thresh = static_cast<int>(s.at("frames").at("proposed").as_int());
  Operator op(lab, pass, "frames");
  const est::ProposalRun run =
      est::run_proposer(stamps_of(pass), scores, po, [&](std::size_t k) { return op.seconds(k); });
  const std::set<int> landmarks = target_landmarks(pass.scene, s.at("asfm"));
  const est::AsfmOptions ao = asfm_options(lab, s.at("asfm"));
  const std::size_t n = run.proposed.size();
  ctx.metrics["frames"]["proposed"] = n;
  report::Table t(
      "Experiment 2: reconstruction SSE [cm^2] against the number of frames, every "
      "combination of the " +
      std::to_string(n) + " proposed frames");
  t.add_column("frames").add_column("combinations", report::NumberFormat::kFixed, 0);
  t.add_column("solved", report::NumberFormat::kFixed, 0);
  t.add_column("mean SSE", report::NumberFormat::kGeneral, 4);
  t.add_column("std SSE", report::NumberFormat::kGeneral, 4);
  t.add_column("median SSE", report::NumberFormat::kGeneral, 4);
  report::Series mean{"mean SSE", {}, {}};
  std::vector<report::Sample> boxes;
  for (std::size_t k = 3; k + 1 <= n; ++k) {
    std::vector<double> sse;
    std::size_t combos = 0;
    // Every k-subset of the proposed frames, by bitmask.
    for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
      if (static_cast<std::size_t>(__builtin_popcount(mask)) != k) continue;
      ++combos;
      std::vector<std::size_t> subset;
      for (std::size_t i = 0; i < n; ++i)
        if (mask & (1u << i)) subset.push_back(run.proposed[i]);
      const Reconstruction r = reconstruct(pass, op, subset, landmarks, ao);
      if (r.ok) sse.push_back(r.sse_cm2);
    }
    const metrics::Summary sum = metrics::summarize(sse);
    t.add_row({std::to_string(k), static_cast<double>(combos), static_cast<double>(sse.size()),
               sum.mean, sum.std, sum.median});
    const std::string key = std::to_string(k);
    ctx.metrics["frames"][key] = {{"combinations", combos},
                                  {"solved", sse.size()},
                                  {"mean_sse_cm2", sum.mean},
                                  {"std_sse_cm2", sum.std}};
    mean.x.push_back(static_cast<double>(k));
    mean.y.push_back(sum.mean);
    boxes.push_back({std::to_string(k) + " frames", sse});
  }
  const Reconstruction all = reconstruct(pass, op, run.proposed, landmarks, ao);
  t.add_row({std::to_string(n) + " (all)", 1.0, all.ok ? 1.0 : 0.0, all.sse_cm2, 0.0, all.sse_cm2});
  ctx.metrics["frames"]["all"] = reconstruction_json(all);
  ctx.tables.push_back(t);
  report::BoxPlotOptions bo;
  bo.title = "SSE against the number of annotated frames";
  bo.y_label = "SSE [cm^2]";
  if (!boxes.empty()) {
    ctx.figures.push_back({"sse_vs_frames.png",
                           "Reconstruction SSE of every combination of k of the proposed frames.",
                           report::box_plot(boxes, bo)});
  }
}

void run_proposal_experiment(const SonarLab& lab, const scenario::Value& s, RunContext& ctx) {
  const est::FrameScorer scorer = obtain_scorer(lab, s.at("scorer"), ctx);
  const SonarPass pass = simulate_stream(lab, s, "proposal");
  double ms = 0.0;
  const auto t_score = Clock::now();
  const std::vector<double> scores = score_pass(scorer, pass, &ms);
  const double score_s = seconds_since(t_score);
  stream_metrics(pass, scores, ctx);
  const est::ProposerOptions po = proposer_options(s.at("proposer"));
  Operator op(lab, pass, "proposal");
  const std::set<int> landmarks = target_landmarks(pass.scene, s.at("asfm"));
  const est::AsfmOptions ao = asfm_options(lab, s.at("asfm"));
  const std::vector<double> stamps = stamps_of(pass);

  report::Table t("Experiment 3: frames proposed and reconstruction SSE on a " +
                  std::to_string(pass.frames.size()) + "-frame " + pass.scene.kind + " stream");
  t.add_column("method").add_column("frames proposed", report::NumberFormat::kGeneral, 4);
  t.add_column("frames proposed std", report::NumberFormat::kGeneral, 3);
  t.add_column("SSE [cm^2]", report::NumberFormat::kGeneral, 4);
  t.add_column("SSE std", report::NumberFormat::kGeneral, 3);
  t.add_column("operator time [s]", report::NumberFormat::kFixed, 1);
  t.add_column("done at [s]", report::NumberFormat::kFixed, 2);
  auto operator_time = [&](const std::vector<std::size_t>& frames) {
    double sum = 0.0;
    for (std::size_t k : frames) sum += op.seconds(k);
    return sum;
  };
  auto single = [&](const std::string& name, const std::string& key,
                    const std::vector<std::size_t>& frames, double done_at) {
    const Reconstruction r = reconstruct(pass, op, frames, landmarks, ao);
    t.add_row({name, static_cast<double>(frames.size()), 0.0, r.sse_cm2, 0.0, operator_time(frames),
               done_at});
    ctx.metrics["proposal"][key] = reconstruction_json(r);
    ctx.metrics["proposal"][key]["proposed"] = frames.size();
    if (!r.ok) ctx.notes.push_back(name + ": the reconstruction failed: " + r.failure);
    return r;
  };
  single("every frame", "every_frame", est::every_frame(pass.frames.size()), NAN);
  single("every informative frame", "every_informative",
         est::every_informative_frame(scores, po.t_info), NAN);
  const est::ProposalRun run =
      est::run_proposer(stamps, scores, po, [&](std::size_t k) { return op.seconds(k); });
  single("naive subsampling", "naive",
         est::naive_subsample(pass.frames.size(), std::max<std::size_t>(run.proposed.size(), 1)),
         NAN);
  // The association baseline: random proposals until enough frames associate.
  std::vector<double> assoc_sse, assoc_n;
  const int runs = static_cast<int>(s.at("proposal").at("association_runs").as_int());
  est::AssociationOptions aso;
  aso.elevation_half_aperture_rad = 0.5 * lab.spec.vertical_aperture_rad;
  for (int i = 0; i < runs; ++i) {
    RandomStream rng = lab.stream("proposal/association", static_cast<std::size_t>(i));
    const est::AssociationRun ar = est::run_association_baseline(
        pass.frames.size(),
        [&](std::size_t k) { return asfm_frame(pass.frames[k], op.at(k), landmarks); }, aso, rng);
    assoc_n.push_back(static_cast<double>(ar.proposed.size()));
    const Reconstruction r = reconstruct(pass, op, ar.kept, landmarks, ao);
    if (r.ok) assoc_sse.push_back(r.sse_cm2);
  }
  const metrics::Summary an = metrics::summarize(assoc_n), as = metrics::summarize(assoc_sse);
  t.add_row(
      {std::string("association (Huang and Kaess)"), an.mean, an.std, as.mean, as.std, NAN, NAN});
  ctx.metrics["proposal"]["association"] = {
      {"runs", runs},           {"solved", assoc_sse.size()}, {"proposed_mean", an.mean},
      {"proposed_std", an.std}, {"sse_cm2_mean", as.mean},    {"sse_cm2_std", as.std}};
  const Reconstruction ours = reconstruct(pass, op, run.proposed, landmarks, ao);
  const double done_at = run.finished_at_s + (ours.ok ? ours.result.solve_s : 0.0);
  t.add_row({"proposer (" + est::scorer_kind_name(scorer.kind()) + ")",
             static_cast<double>(run.proposed.size()), 0.0, ours.sse_cm2, 0.0,
             operator_time(run.proposed), done_at});
  ctx.metrics["proposal"]["proposer"] = reconstruction_json(ours);
  ctx.metrics["proposal"]["proposer"]["proposed"] = run.proposed.size();
  ctx.metrics["proposal"]["proposer"]["done_at_s"] = done_at;
  ctx.metrics["proposal"]["proposer"]["real_time"] = done_at <= pass.duration_s ? 1 : 0;
  ctx.metrics["proposal"]["scoring_s"] = score_s;
  ctx.tables.push_back(t);
  ctx.notes.push_back(
      "Operator time is what the simulated operator spends annotating the frames a method "
      "proposes; only the proposer's finishes within the stream (done at, in stream seconds, "
      "with the ASFM solve). Scoring all " +
      std::to_string(pass.frames.size()) + " frames took " +
      report::format_number(score_s, report::NumberFormat::kFixed, 2) + " s.");
  if (ours.ok) {
    ctx.figures.push_back(
        {"reconstruction.png",
         "The proposer's reconstruction against the true features (top-down).",
         reconstruction_png(ours.result.landmarks, true_landmarks(pass.scene, landmarks),
                            "ASFM from the proposed frames")});
  }
}

}  // namespace sb::tools
