#include "tools/runners/trajectory_runner.hpp"

#include <spdlog/spdlog.h>

#include "core/error.hpp"
#include "core/io/kitti.hpp"
#include "core/io/tum.hpp"
#include "estimators/common/dead_reckoning.hpp"
#include "sim/platform/odometry_sensor.hpp"
#include "tools/eval/trajectory_eval.hpp"

namespace sb::tools {

namespace {

void add_source_keys(scenario::Section& s, bool required) {
  s.add_choice("format", {"kitti", "tum", "nclt"}, "kitti", "file format of the poses");
  if (required) {
    s.add_required_path("poses", "pose file (KITTI poses/XX.txt, TUM, or NCLT ground-truth CSV)");
  } else {
    s.add_path("poses", "", "pose file (KITTI poses/XX.txt, TUM, or NCLT ground-truth CSV)");
  }
  s.add_path("times", "", "KITTI times.txt; empty: 0.1 s a frame");
  s.add_path("calib", "", "KITTI calib.txt; when given, poses move into the LIDAR frame");
}

TrajectorySource source_of(const scenario::Value& v) {
  TrajectorySource s;
  s.format = v.at("format").as_string();
  s.poses = v.at("poses").as_string();
  s.times = v.at("times").as_string();
  s.calib = v.at("calib").as_string();
  return s;
}

// The ground truth a run evaluates against: the pose file from trajectory.first_frame on, at most
// trajectory.frames poses of it (0: to the end). check() reads it here, so that a range the file
// does not hold is refused before the run, and run() reads it here too. Throws InputError at
// first_frame, with the poses the file holds, when fewer than 2 poses are left. `frames` running
// past the end of the file is no error: the poses to the end are used, and `cut` says so.
struct GroundTruth {
  Trajectory poses;
  std::string cut;      // empty, or a sentence (no full stop) on why there are fewer than `frames`
  std::string skipped;  // empty, or a sentence (no full stop) on rows of the file left out
};

GroundTruth read_ground_truth(const scenario::Value& cfg) {
  const scenario::Value& file = cfg.at("ground_truth").at("poses");
  const scenario::Value& first_value = cfg.at("first_frame");
  const scenario::Value& frames_value = cfg.at("frames");
  std::string skipped;
  const Trajectory all = load_trajectory(source_of(cfg.at("ground_truth")), &skipped);
  const auto first = static_cast<std::size_t>(first_value.as_int());
  const auto frames = static_cast<std::size_t>(frames_value.as_int());
  const std::string holds = "'" + file.as_string() + "', which holds " +
                            std::to_string(all.size()) + (all.size() == 1 ? " pose" : " poses");
  if (all.size() < 2) {
    throw scenario::error_at(file,
                             "the ground truth " + holds + "; an evaluation needs at least 2");
  }
  const std::string range = " (0 to " + std::to_string(all.size() - 1) + "); give at most " +
                            std::to_string(all.size() - 2) + ", which leaves the last 2";
  if (first >= all.size()) {
    throw scenario::error_at(first_value, "trajectory.first_frame " + first_value.text() +
                                              " is past the end of the ground truth " + holds +
                                              range);
  }
  if (first + 1 == all.size()) {
    throw scenario::error_at(first_value, "trajectory.first_frame " + first_value.text() +
                                              " leaves 1 pose of the ground truth " + holds +
                                              range);
  }
  GroundTruth gt;
  gt.skipped = skipped;
  const std::size_t last = frames == 0 ? all.size() : std::min(all.size(), first + frames);
  if (frames > 0 && first + frames > all.size()) {
    gt.cut = "trajectory.frames " + frames_value.text() + " from first_frame " +
             first_value.text() + " runs past the end of the ground truth " + holds +
             ": the run uses the " + std::to_string(last - first) + " poses " +
             std::to_string(first) + " to " + std::to_string(last - 1);
  }
  gt.poses.frame = all.frame;
  for (std::size_t i = first; i < last; ++i) gt.poses.push_back(all.stamps_s[i], all.poses[i]);
  return gt;
}

}  // namespace

void TrajectoryRunner::add_schema(scenario::Section& top) const {
  scenario::Section& s =
      top.add_section("trajectory", "the trajectory runner's source and estimate");
  add_source_keys(s.add_section("ground_truth", "the reference trajectory"), true);
  s.add_int("first_frame", 0, "first ground-truth frame used; one more at least must follow it")
      .range(0, 1e9);
  s.add_int("frames", 0,
            "number of frames used, at most (past the end of the file: to its end, with a "
            "warning); 0 = all")
      .range(0, 1e9);
  scenario::Section& est = s.add_section("estimate", "the trajectory under test");
  est.add_choice("source", {"odometry", "file"}, "odometry",
                 "odometry: dead reckoning of a simulated odometry sensor; file: read from disk");
  add_source_keys(est, false);
  scenario::Section& odo = est.add_section("odometry", "the simulated odometry sensor");
  odo.add_float("scale_error_pct", 0.0, "pct", "error of every travelled distance").range(-50, 50);
  odo.add_float("yaw_drift_deg_per_m", 0.0, "deg_per_m", "heading error gained per metre")
      .range(-10, 10);
  odo.add_float("vertical_drift_pct", 0.0, "pct",
                "vertical error gained, percent of the distance travelled")
      .range(-50, 50);
  odo.add_float("noise_translation_m", 0.0, "m", "white noise per increment and axis").range(0, 10);
  odo.add_float("noise_rotation_deg", 0.0, "deg", "white noise per increment and axis")
      .range(0, 10);
  odo.add_vector3("up_axis", 0, 0, 1, "",
                  "up in the body and world frames; KITTI camera poses: [0, -1, 0]")
      .range(-1e6, 1e6);

  scenario::Section& eval = top.subsection("evaluate");
  eval.add_int("rpe_step_frames", 1, "RPE over this many frames").range(1, 1e6);
  eval.add_float("rpe_step_m", 100.0, "m", "RPE over this path length").range(0.01, 1e6);
  eval.add_choice("ate_alignment", alignment_names(), "se3", "alignment before ATE");
  eval.add_float_list("drift_lengths_m", {100, 200, 300, 400, 500, 600, 700, 800}, "m",
                      "segment lengths of the KITTI drift metric")
      .range(0.01, 1e7)
      .length(1);
  eval.add_int("drift_step_frames", 10, "first frames of drift segments are this far apart")
      .range(1, 1e6);
}

void TrajectoryRunner::check(const scenario::Value& resolved) const {
  const scenario::Value& frames = resolved.at("trajectory").at("frames");
  if (frames.as_int() == 1) {
    throw scenario::error_at(frames,
                             "trajectory.frames 1 leaves a single pose; give 0 (all of "
                             "them) or at least 2");
  }
  const scenario::Value& est_cfg = resolved.at("trajectory").at("estimate");
  if (est_cfg.at("source").as_string() == "file") {
    if (est_cfg.at("poses").as_string().empty()) {
      throw InputError::at_line(est_cfg.origin().file, est_cfg.origin().line,
                                est_cfg.origin().column,
                                "estimate source 'file' needs 'poses', the estimate's pose file");
    }
  } else if (est_cfg.at("odometry").at("up_axis").as_vector3().norm() < 1e-9) {
    throw scenario::error_at(est_cfg.at("odometry").at("up_axis"), "'up_axis' must not be zero");
  }
  // The ground truth is read here as by the run: a range that leaves it too short is refused
  // before the run folder is made, and a `frames` cut short by its end is told at validate.
  const GroundTruth gt = read_ground_truth(resolved.at("trajectory"));
  if (!gt.skipped.empty()) spdlog::warn("{}", gt.skipped);
  if (!gt.cut.empty()) spdlog::warn("{}: {}", frames.where(), gt.cut);
}

void TrajectoryRunner::run(RunContext& ctx) const {
  const scenario::Value& cfg = ctx.scenario.at("trajectory");
  const scenario::Value& eval = ctx.scenario.at("evaluate");

  GroundTruth ground_truth = read_ground_truth(cfg);
  const Trajectory& gt = ground_truth.poses;
  spdlog::info("ground truth: {} poses", gt.size());
  if (!ground_truth.skipped.empty()) ctx.notes.push_back(ground_truth.skipped + ".");
  if (!ground_truth.cut.empty()) ctx.notes.push_back(ground_truth.cut + ".");

  const scenario::Value& est_cfg = cfg.at("estimate");
  Trajectory est;
  if (est_cfg.at("source").as_string() == "file") {
    est = load_trajectory(source_of(est_cfg));
    ctx.notes.push_back("The estimate was read from " + est_cfg.at("poses").as_string() + ".");
  } else {
    const scenario::Value& o = est_cfg.at("odometry");
    sim::OdometryDriftSpec spec;
    spec.scale_error = o.at("scale_error_pct").as_double() / 100.0;
    spec.yaw_drift_deg_per_m = o.at("yaw_drift_deg_per_m").as_double();
    spec.vertical_drift_m_per_m = o.at("vertical_drift_pct").as_double() / 100.0;
    spec.noise_translation_m = o.at("noise_translation_m").as_double();
    spec.noise_rotation_deg = o.at("noise_rotation_deg").as_double();
    spec.up_axis = o.at("up_axis").as_vector3();
    RandomStream rng = ctx.rng.substream("trajectory/odometry");
    const auto increments = sim::simulate_odometry(gt, spec, rng);
    est = est::integrate(gt.poses.front(), increments, gt.stamps_s);
    ctx.notes.push_back(
        "The estimate is dead reckoning of simulated odometry on the ground truth: scale error " +
        o.at("scale_error_pct").text() + " %, yaw drift " + o.at("yaw_drift_deg_per_m").text() +
        " deg/m, vertical drift " + o.at("vertical_drift_pct").text() + " %, noise " +
        o.at("noise_translation_m").text() + " m and " + o.at("noise_rotation_deg").text() +
        " deg per increment.");
  }

  // The estimate goes into the run folder, so that any other tool can evaluate it too.
  if (cfg.at("ground_truth").at("format").as_string() == "kitti") {
    io::write_kitti_poses(ctx.dir / "estimate.txt", est.poses);
    ctx.notes.push_back(
        "estimate.txt holds the estimate as KITTI poses, one per ground-truth frame.");
  } else {
    io::write_tum(ctx.dir / "estimate.tum", est);
    ctx.notes.push_back("estimate.tum holds the estimate as a TUM trajectory.");
  }

  TrajectoryEvalOptions options;
  options.rpe_step_frames = static_cast<std::size_t>(eval.at("rpe_step_frames").as_int());
  options.rpe_step_m = eval.at("rpe_step_m").as_double();
  options.alignment = parse_alignment(eval.at("ate_alignment").as_string());
  options.drift_lengths_m = eval.at("drift_lengths_m").as_doubles();
  options.drift_step_frames = static_cast<std::size_t>(eval.at("drift_step_frames").as_int());
  options.figures = ctx.scenario.find_path("outputs.figures")->as_bool();
  // A file estimate may cover only part of the ground truth: pair by stamp then.
  options.associate_by_stamp = est.size() != gt.size();
  TrajectoryEvaluation result = evaluate_trajectory(est, gt, options);
  ctx.metrics = result.metrics;
  for (auto& t : result.tables) ctx.tables.push_back(std::move(t));
  for (auto& f : result.figures) ctx.figures.push_back(std::move(f));
}

}  // namespace sb::tools
