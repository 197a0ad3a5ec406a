#include "tools/cli/app.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"
#include "core/runtime/allocator.hpp"
#include "core/scenario/schema.hpp"
#include "tools/cli/convert.hpp"
#include "tools/cli/convert_sonar.hpp"
#include "tools/cli/predict_arm.hpp"
#include "tools/cli/predict_sonar.hpp"
#include "tools/cli/train.hpp"
#include "tools/cli/train_arm.hpp"
#include "tools/cli/train_common.hpp"
#include "tools/cli/train_sonar.hpp"
#include "tools/eval/trajectory_eval.hpp"
#include "tools/generate/generate_command.hpp"
#include "tools/generate/merge_command.hpp"
#include "tools/run/run_command.hpp"
#include "tools/run/scenario_file.hpp"

namespace sb::tools {

namespace {

// Whole numbers on the command line are decimal digits: CLI11 reads 010 as octal and 0x3 as hex,
// an unsigned option takes -1 as its largest value, and one beyond 2^64 - 1 becomes 2^64 - 1.
// Leading zeros are dropped (010 is 10, as `seed: 010` in a scenario), and the number must be at
// least `min` and at most `max`.
CLI::Validator whole_number(unsigned long long min,
                            unsigned long long max = std::numeric_limits<std::uint64_t>::max()) {
  return CLI::Validator(
      [min, max](std::string& s) -> std::string {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
          return "'" + s + "' is not a whole number (decimal digits only)";
        }
        const std::size_t nz = s.find_first_not_of('0');
        s = nz == std::string::npos ? "0" : s.substr(nz);
        std::uint64_t v = 0;
        if (!io::detail::parse_uint64(s, v) || v > max) {
          return s + " is above the largest allowed, " + std::to_string(max);
        }
        if (v < min) return s + " is below the smallest allowed, " + std::to_string(min);
        return "";
      },
      (min == 0 ? std::string("WHOLE NUMBER") : "WHOLE NUMBER >= " + std::to_string(min)) +
          (max == std::numeric_limits<std::uint64_t>::max() ? "" : " <= " + std::to_string(max)));
}

// A folder named on the command line, without a trailing separator: "out/" names "out", whose
// "out.partial" is assembled beside it, not inside it.
std::filesystem::path folder_argument(const std::string& text) {
  std::filesystem::path p = std::filesystem::path(text).lexically_normal();
  if (p.filename().empty() && p.has_relative_path()) p = p.parent_path();
  return p;
}

// A decimal number (CLI11 and strtod also read 0x1p3 as hex); nan and inf pass, for the command
// that reads the option to refuse with its own reason.
const CLI::Validator kDecimalNumber(
    [](std::string& s) -> std::string {
      double v = 0.0;
      if (!io::detail::parse_double(s, v)) return "'" + s + "' is not a decimal number";
      return "";
    },
    "NUMBER");

// A number in [lo, hi] (CLI::Range lets nan through: every comparison with it is false), written
// in decimal.
CLI::Validator number_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double v = 0.0;
        if (!io::detail::parse_double(s, v) || !(v >= lo && v <= hi)) {
          return "'" + s + "' is not a number in [" + CLI::detail::to_string(lo) + ", " +
                 CLI::detail::to_string(hi) + "]";
        }
        return "";
      },
      "NUMBER in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

// The most CPU threads a trainer takes: far more than any machine's cores, few enough that
// starting them does not stall the command.
constexpr unsigned long long kMaxTrainThreads = 1024;

// The most stitched training sweeps per configuration train arm-classifier makes (the seed's 600
// times 166; each holds 100 steps of 2 features), so that they fit in memory.
constexpr unsigned long long kMaxTrainSweeps = 100000;

// A finite number > 0, written in decimal (CLI::PositiveNumber lets nan and inf through).
const CLI::Validator kFinitePositive(
    [](std::string& s) -> std::string {
      double v = 0.0;
      if (!io::detail::parse_double(s, v) || !std::isfinite(v) || !(v > 0.0)) {
        return "'" + s + "' is not a finite number > 0";
      }
      return "";
    },
    "NUMBER > 0");

int validate_files(const std::vector<std::string>& files, const std::vector<std::string>& sets) {
  for (const auto& f : files) {
    const ScenarioFile sc = load_scenario(f, std::nullopt, sets);
    std::cout << f << ": ok (scenario '" << sc.name << "', runner '" << sc.runner->name() << "')\n";
  }
  return 0;
}

int print_schema(const std::string& runner_name) {
  const Runner* runner = find_runner(runner_name);
  if (!runner) throw UsageError("no runner named '" + runner_name + "'");
  std::cout << "# scenario keys for runner '" << runner->name() << "': " << runner->description()
            << "\n"
            << scenario::describe(scenario_schema(*runner));
  return 0;
}

struct EvalTrajArgs {
  std::string gt, est, format = "kitti", gt_times, est_times, calib, align = "se3";
  std::string out = "metrics.json";
  std::size_t rpe_step_frames = 1;
  double rpe_step_m = 100.0;
  bool by_stamp = false;
  double max_dt_s = 0.02;
  bool force = false;
};

int eval_traj(const EvalTrajArgs& a) {
  refuse_overwrite(a.out, "--out " + a.out, a.force);
  std::vector<std::filesystem::path> inputs;
  for (const std::string* in : {&a.gt, &a.est, &a.gt_times, &a.est_times, &a.calib}) {
    if (!in->empty()) inputs.emplace_back(*in);
  }
  refuse_input_as_output(a.out, "--out " + a.out, inputs, "a trajectory, times or calib file");
  const Trajectory gt = load_trajectory({a.format, a.gt, a.gt_times, a.calib});
  const Trajectory est = load_trajectory({a.format, a.est, a.est_times, a.calib});
  if (!a.by_stamp && est.size() != gt.size()) {
    throw InputError(a.est + " has " + std::to_string(est.size()) + " poses and " + a.gt + " " +
                     std::to_string(gt.size()) +
                     "; pairing by index needs as many of each (or pass --by-stamp)");
  }
  TrajectoryEvalOptions options;
  options.rpe_step_frames = a.rpe_step_frames;
  options.rpe_step_m = a.rpe_step_m;
  options.alignment = parse_alignment(a.align);
  options.associate_by_stamp = a.by_stamp;
  options.max_dt_s = a.max_dt_s;
  options.figures = false;
  const TrajectoryEvaluation result = evaluate_trajectory(est, gt, options);
  std::cout << format_trajectory_metrics(result.metrics);
  io::write_file_atomic(a.out, result.metrics.dump(2) + "\n");
  std::cout << "metrics: " << a.out << "\n";
  return 0;
}

// `--seed N`: the root seed in place of the scenario's own (the schema's range).
void add_seed_option(CLI::App& command, std::optional<std::int64_t>& seed) {
  command
      .add_option("--seed", seed,
                  "root seed in place of the scenario's `seed:`; the run's "
                  "scenario.resolved.yaml records it")
      ->transform(whole_number(0))
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{9'200'000'000'000'000'000}));
}

// `--set KEY=VALUE`, repeatable: one scenario key replaced or added (scenario::apply_override).
// `with_seed`: the command also takes `--seed`, which applies after every `--set`.
void add_set_option(CLI::App& command, std::vector<std::string>& sets, bool with_seed) {
  command
      .add_option("--set", sets,
                  std::string("replace or add one scenario key, KEY=VALUE with KEY dotted and "
                              "VALUE in YAML (e.g. --set softarm.arm_seed=2); repeatable, applied "
                              "in order") +
                      (with_seed ? " before --seed" : ""))
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

}  // namespace

int run_cli(int argc, char** argv) {
  keep_large_allocations();  // sweeps and forward passes reuse their buffers (allocator.hpp)
  // Logs go to stderr; results to stdout and files.
  auto logger = spdlog::stderr_color_mt("statebench");
  logger->set_pattern("[%l] %v");
  spdlog::set_default_logger(logger);

  CLI::App app{
      "statebench: simulated sensor worlds and state estimators, evaluated against "
      "ground truth"};
  app.set_version_flag("--version", std::string("statebench ") + STATEBENCH_VERSION);
  app.require_subcommand(1);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "only warnings and errors on stderr");

  auto* validate = app.add_subcommand("validate", "check scenario files against the schema");
  std::vector<std::string> validate_paths;
  std::string schema_runner;
  validate->add_option("files", validate_paths, "scenario files");
  validate->add_option("--schema", schema_runner,
                       "print every key of the scenarios of this runner, with defaults");
  std::vector<std::string> validate_sets;
  add_set_option(*validate, validate_sets, false);

  auto* eval = app.add_subcommand(
      "eval", "evaluate estimates against ground truth, or a finished run against gates");
  eval->require_subcommand(1);
  auto* traj = eval->add_subcommand("traj", "APE, RPE and KITTI drift of a trajectory");
  EvalTrajArgs et;
  traj->add_option("--gt", et.gt, "ground-truth trajectory")->required();
  traj->add_option("--est", et.est, "estimated trajectory")->required();
  traj->add_option("--format", et.format, "file format of both")
      ->check(CLI::IsMember({"kitti", "tum", "nclt"}))
      ->capture_default_str();
  traj->add_option("--gt-times", et.gt_times, "KITTI times.txt of the ground truth");
  traj->add_option("--est-times", et.est_times, "KITTI times.txt of the estimate");
  traj->add_option("--calib", et.calib, "KITTI calib.txt: evaluate in the LIDAR frame");
  traj->add_option("--align", et.align, "alignment before ATE")
      ->check(CLI::IsMember(alignment_names()))
      ->capture_default_str();
  traj->add_option("--rpe-step-frames", et.rpe_step_frames, "RPE frame step")
      ->transform(whole_number(1))
      ->capture_default_str();
  traj->add_option("--rpe-step-m", et.rpe_step_m, "RPE distance step, metres")
      ->check(kFinitePositive)
      ->capture_default_str();
  traj->add_flag("--by-stamp", et.by_stamp, "pair poses by time stamp instead of by index");
  traj->add_option("--max-dt-s", et.max_dt_s, "largest stamp difference when pairing by stamp")
      ->check(kFinitePositive)
      ->capture_default_str();
  traj->add_option("--out", et.out, "where metrics.json goes")->capture_default_str();
  traj->add_flag("--force", et.force, "replace an existing --out file");
  auto* gates = eval->add_subcommand(
      "gates",
      "apply a scenario's gates to the metrics.json of a finished run, without rerunning it");
  std::string gates_scenario, gates_metrics;
  std::vector<std::string> gates_sets;
  gates->add_option("scenario", gates_scenario, "scenario file whose gates apply")->required();
  gates->add_option("--metrics", gates_metrics, "metrics.json of a run of the scenario's runner")
      ->required();
  add_set_option(*gates, gates_sets, false);

  auto* convert =
      app.add_subcommand("convert", "convert a point cloud or a sonar log between file formats");
  convert->footer(
      "Point clouds: kitti, nclt, nclt-hits (read only), ply, pcd, text, npy, told by the "
      "extension. Sonar logs: oculus (read only), aris, sonar-images (an image-folder log, "
      "docs/sonar-logs.md): a folder IN is an image-folder log, an IN named .aris an ARIS "
      "recording, any other file an Oculus ping log (give --from oculus when OUT does not tell); "
      "an OUT named .aris is written as ARIS, any other as an image-folder log, e.g. `statebench "
      "convert rec.aris frames/`. An image-folder log keeps the bearing table (sonar.yaml's "
      "bearings_deg where it is no even spread), stores intensities as 8-bit levels (16-bit "
      "Oculus samples are rounded) and one grid (a frame of another range or shape is "
      "refused); to label it for `train sonar-scorer`, add an `informative` column of "
      "0 or 1 to its frames.csv. --force replaces an image-folder log convert wrote, never "
      "another folder.");
  ConvertOptions co;
  convert->add_option("in", co.in, "input cloud or sonar log")->required();
  convert->add_option("out", co.out, "output cloud, sonar log file or folder")->required();
  std::vector<std::string> convert_formats = cloud_formats();
  convert_formats.insert(convert_formats.end(), sonar_formats().begin(), sonar_formats().end());
  convert->add_option("--from", co.from, "input format (default: from the extension)")
      ->check(CLI::IsMember(convert_formats));
  convert->add_option("--to", co.to, "output format (default: from the extension)")
      ->check(CLI::IsMember(convert_formats));
  convert->add_flag("--ascii", co.ascii, "PCD output as text");
  convert->add_flag("--compressed", co.compressed, "PCD output as DATA binary_compressed (LZF)");
  convert
      ->add_option("--frame-period-s", co.frame_period_s,
                   "sonar logs: stamp frame k at k x this many seconds, in place of its stamps "
                   "(Oculus pings of message version 0 and 1 carry none; default: the log's)")
      ->check(kFinitePositive);
  convert->add_flag("--force", co.force,
                    "replace an existing output file, or an image-folder log convert wrote");

  auto* generate = app.add_subcommand(
      "generate",
      "write a simulated dataset (LIDAR sweeps, soft-arm logs, sonar image logs), or one shard");
  generate->footer(
      "A lidar scenario gives the KITTI layout; --labels, --ply, --nclt and --no-timestamps apply "
      "to it only. A softarm scenario gives arm logs (docs/arm-log.md), with the motion "
      "capture's markers under --markers; a sonar scenario gives image logs "
      "(docs/sonar-logs.md). With --shard-count N the command makes shard I of N (I from "
      "--shard-index, SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX); `statebench merge` joins "
      "the shards (docs/scaling.md). --resume continues an interrupted run or repairs a "
      "finished one, making again only what is missing or does not match its hash.");
  GenerateOptions go;
  std::string go_scenario, go_out;
  generate->add_option("scenario", go_scenario, "a lidar, softarm or sonar scenario file")
      ->required();
  generate->add_option("--out", go_out, "new folder for the dataset")->required();
  generate->add_option("--labels", go.labels, "per-point labels: label (SemanticKITTI), npy, none")
      ->check(CLI::IsMember({"label", "npy", "none"}))
      ->capture_default_str();
  generate->add_flag("--ply", go.ply, "also write every sweep as PLY");
  generate->add_flag("--nclt", go.nclt, "also write the NCLT layout");
  generate->add_flag("--figures", go.figures,
                     "PNG figures: each lidar sweep's top-down projection and range image, "
                     "or the sonar stream's fan images");
  generate->add_flag("--markers", go.markers,
                     "softarm: keep the motion-capture markers in the arm logs");
  bool no_timestamps = false;
  generate->add_flag("--no-timestamps", no_timestamps, "skip the per-point timestamp files");
  std::optional<std::size_t> shard_index;
  std::size_t shard_count = 1;
  bool resume = false;
  generate
      ->add_option("--shard-index", shard_index,
                   "the shard to make, from 0 (default: SLURM_ARRAY_TASK_ID, then "
                   "JOB_COMPLETION_INDEX)")
      ->transform(whole_number(0));
  generate->add_option("--shard-count", shard_count, "split the dataset into this many shards")
      ->transform(whole_number(0))
      ->capture_default_str();
  generate->add_flag("--resume", resume,
                     "continue DIR.partial, or verify DIR, making only missing or corrupt units");
  add_seed_option(*generate, go.seed);
  add_set_option(*generate, go.sets, true);

  auto* merge = app.add_subcommand(
      "merge", "verify the shards of a generated dataset and join them into one dataset");
  merge->footer(
      "Every shard's files are checked against its manifest; the shards must come from one "
      "scenario and seed and together hold every unit once. The result is byte-identical to "
      "an unsharded `statebench generate` of the same scenario.");
  std::vector<std::string> merge_shards;
  std::string merge_out;
  merge->add_option("shards", merge_shards, "shard folders written by generate --shard-count")
      ->required();
  merge->add_option("--out", merge_out, "new folder for the merged dataset")->required();

  auto* train = app.add_subcommand("train", "train the learned estimators");
  train->require_subcommand(1);
  auto* train_dae = train->add_subcommand("dae", "the denoising autoencoder of LIDAR odometry");
  TrainDaeArgs td;
  train_dae->add_option("--data", td.data, "dataset folders written by generate")->required();
  train_dae->add_option("--out", td.out, "weights file to write")->required();
  train_dae
      ->add_option("--network", td.network,
                   "seed (32/64 channels), light (8/16, strided first convolution) or fast (16/32 "
                   "on 4x4 blocks); default light, or seed with --width 32")
      ->check(CLI::IsMember({"seed", "light", "fast"}));
  train_dae
      ->add_option("--width", td.width,
                   "channels of the first stage (default: the network's own, 32, 8 or 16)")
      ->check(CLI::Range(2, 64));
  train_dae->add_option("--epochs", td.epochs, "most epochs")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_dae->add_option("--patience", td.patience, "early stopping patience")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_dae->add_option("--lr", td.learning_rate, "Adam learning rate")
      ->check(kFinitePositive)
      ->capture_default_str();
  train_dae->add_option("--seed", td.seed, "seed of noise, shuffling and weights")
      ->transform(whole_number(0))
      ->capture_default_str();
  train_dae->add_option("--threads", td.threads, "CPU threads")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_dae->add_option("--max-scans", td.max_scans, "at most this many scans a folder (0: all)")
      ->transform(whole_number(0))
      ->capture_default_str();
  train_dae
      ->add_option("--first-fraction", td.first_fraction,
                   "use only the first this fraction of each folder's scans (the seed protocol: "
                   "0.8, the rest left to the odometry pairs)")
      ->check(number_in(1e-6, 1.0))
      ->capture_default_str();
  train_dae
      ->add_option("--device", td.device,
                   "cpu, or cuda with a CUDA build of LibTorch and a GPU (the Debian package is "
                   "CPU-only)")
      ->check(CLI::IsMember({"cpu", "cuda"}))
      ->capture_default_str();
  train_dae->add_flag("--force", td.force, "replace an existing --out file");

  auto* train_clf = train->add_subcommand(
      "arm-classifier", "the soft-arm configuration classifier, from calibration-sweep logs");
  train_clf->footer(
      "Reads the arm logs DIR/calibration/<configuration>/*.csv (stitched into --train-sweeps "
      "training sweeps per configuration) and DIR/validation/<configuration>/*.csv, simulated by "
      "`statebench generate` or recorded on a rig (docs/arm-log.md). The classes are the "
      "configuration folders in sorted order. Prints precision and recall per configuration on "
      "the validation sweeps.");
  TrainArmClassifierArgs tc;
  train_clf->add_option("--data", tc.data, "folder of arm logs, as generate writes it")->required();
  train_clf
      ->add_option("--out", tc.out,
                   "weights file to write (the file softarm.classification.weights reads)")
      ->required();
  train_clf->add_option("--kind", tc.kind, "network: lstm (lstm30-lstm30) or fc (dense)")
      ->check(CLI::IsMember({"lstm", "fc"}))
      ->capture_default_str();
  train_clf
      ->add_option("--train-sweeps", tc.train_sweeps,
                   "training sweeps per configuration, stitched from the recorded ones")
      ->transform(whole_number(1, kMaxTrainSweeps))
      ->capture_default_str();
  train_clf->add_option("--epochs", tc.epochs, "most epochs")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_clf->add_option("--patience", tc.patience, "early stopping patience")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_clf->add_option("--seed", tc.seed, "seed of stitching, weights and shuffling")
      ->transform(whole_number(0))
      ->capture_default_str();
  train_clf->add_option("--threads", tc.threads, "CPU threads")
      ->transform(whole_number(1, kMaxTrainThreads))
      ->capture_default_str();
  train_clf->add_flag("--force", tc.force, "replace an existing --out file");

  auto* train_load = train->add_subcommand(
      "arm-load", "the soft-arm load models (one per segment width), from training-sweep logs");
  train_load->footer(
      "Reads the actuator table DIR/characterisation.csv (the quasistatic model) and the arm logs "
      "DIR/training/<configuration>/*.csv (docs/arm-log.md), holds out every 5th (u, kappa) tuple "
      "and writes OUT_DIR/arm_load_<width>mm.pt, the files softarm.load_model.weights_dir reads.");
  TrainArmLoadArgs tl;
  train_load->add_option("--data", tl.data, "folder of arm logs, as generate writes it")
      ->required();
  train_load->add_option("--out-dir", tl.out_dir, "folder for arm_load_<width>mm.pt")->required();
  train_load->add_option("--epochs", tl.epochs, "most epochs")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_load->add_option("--patience", tl.patience, "early stopping patience")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_load->add_option("--seed", tl.seed, "seed of weights and shuffling")
      ->transform(whole_number(0))
      ->capture_default_str();
  train_load->add_option("--threads", tl.threads, "CPU threads")
      ->transform(whole_number(1, kMaxTrainThreads))
      ->capture_default_str();
  train_load
      ->add_option("--steady-window-s", tl.steady_window_s,
                   "a sample is a tuple only when its lift pressure held within "
                   "--steady-band-psi over this long before it (0: every sample; default 0, "
                   "with --posed 0.1)")
      ->check(number_in(0.0, 10.0));
  train_load->add_option("--steady-band-psi", tl.steady_band_psi, "the band of --steady-window-s")
      ->check(number_in(0.0, 12.0))
      ->capture_default_str();
  train_load->add_flag("--posed", tl.posed,
                       "networks that also read the other segments' curvatures, written as "
                       "arm_posed_load_<width>mm.pt");
  train_load->add_flag("--force", tl.force, "replace existing output files");

  auto* train_sonar = train->add_subcommand(
      "sonar-scorer", "a sonar frame scorer, from labelled image-folder sonar logs");
  train_sonar->footer(
      "Reads every image log DIR/train/* and DIR/validation/* (the layout `statebench generate` "
      "writes for sonar scenarios) and the logs given with --train and --validation "
      "(docs/sonar-logs.md); every frame needs its `informative` label. Writes the weights file "
      "sonar.scorer.weights reads.");
  TrainSonarScorerArgs ts;
  train_sonar->add_option("--data", ts.data, "dataset folder(s) as generate writes them");
  train_sonar->add_option("--train", ts.train, "labelled image logs to train on");
  train_sonar->add_option("--validation", ts.validation, "labelled image logs to validate on");
  train_sonar->add_option("--out", ts.out, "weights file to write")->required();
  train_sonar->add_option("--kind", ts.kind, "scorer: atrous, cnn2, cnn3 or dct-svm")
      ->check(CLI::IsMember({"atrous", "cnn2", "cnn3", "dct-svm"}))
      ->capture_default_str();
  train_sonar->add_option("--epochs", ts.epochs, "most epochs")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_sonar->add_option("--patience", ts.patience, "early stopping patience")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_sonar->add_option("--batch-size", ts.batch_size, "frames per Adam step")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_sonar->add_option("--learning-rate", ts.learning_rate, "Adam step size")
      ->check(kFinitePositive)
      ->capture_default_str();
  train_sonar->add_option("--seed", ts.seed, "seed of weights, shuffling and mirroring")
      ->transform(whole_number(0))
      ->capture_default_str();
  train_sonar->add_option("--threads", ts.threads, "CPU threads")
      ->transform(whole_number(1))
      ->capture_default_str();
  train_sonar->add_flag("--force", ts.force, "replace an existing --out file");

  auto* predict = app.add_subcommand("predict", "apply trained networks to logs or goals");
  predict->require_subcommand(1);
  auto* predict_cfg = predict->add_subcommand(
      "arm-configuration", "which soft arm is mounted, from calibration-sweep logs");
  predict_cfg->footer(
      "Classifies each arm log (a calibration sweep: the base segment's lift actuator ramped "
      "through its range, docs/arm-log.md) with a classifier written by `statebench train "
      "arm-classifier` or a run (the shipped one: models/weights/arm_classifier_lstm.pt). Only "
      "the base's pressure and curvature are read; the configuration the log names is shown "
      "beside the prediction and counted when it is one of the classes.");
  PredictArmConfigurationArgs pc;
  predict_cfg->add_option("logs", pc.logs, "arm logs (.csv), or folders of them")->required();
  predict_cfg->add_option("--weights", pc.weights, "the classifier's weights file")->required();
  predict_cfg->add_option("--out", pc.out, "also write the predictions to this CSV file");
  predict_cfg->add_flag("--force", pc.force, "replace an existing --out file");

  auto* predict_psi = predict->add_subcommand(
      "arm-pressures", "the actuator pressures for goal curvatures, without motion capture");
  predict_psi->footer(
      "u = P_qs(kappa, t) + P_load for every segment, as the softarm runner's pressure "
      "controllers compute it: the quasistatic model of --actuators plus the load networks of "
      "--load-dir (written by `statebench train arm-load`; the shipped ones are in "
      "models/weights). A positive u goes to the segment's lift actuator 2s, a negative one as "
      "|u| to the opposite actuator 2s+1, clamped into [0, --max-psi]. The commands are the goals "
      "of a rig's pressure loop.");
  PredictArmPressuresArgs pp;
  predict_psi->add_option("--actuators", pp.actuators, "the actuator table (characterisation.csv)")
      ->required();
  predict_psi->add_option("--configuration", pp.configuration, "the arm, e.g. 80-65-50")
      ->required();
  predict_psi->add_option("--curvatures", pp.curvatures,
                          "one goal: a curvature (1/m) per segment, base first, comma-separated");
  predict_psi->add_option("--goals", pp.goals_file,
                          "CSV file, a goal a row, columns curvature_per_m_0, curvature_per_m_1, "
                          "... (others ignored)");
  predict_psi
      ->add_option("--method", pp.method,
                   "quasistatic, quasistatic+load (the seed's network) or quasistatic+posed-load")
      ->capture_default_str();
  predict_psi->add_option("--load-dir", pp.load_dir,
                          "folder of arm_load_<w>mm.pt or arm_posed_load_<w>mm.pt");
  predict_psi->add_option("--max-psi", pp.max_psi, "the actuators' safe range is [0, this]")
      ->check(kDecimalNumber)
      ->capture_default_str();
  predict_psi->add_option("--out", pp.out, "also write the commands to this CSV file");
  predict_psi->add_flag("--force", pp.force, "replace an existing --out file");

  auto* predict_sonar = predict->add_subcommand(
      "sonar-frames", "sonar frame scores and proposals, from recorded sonar logs");
  predict_sonar->footer(
      "Scores every frame of each sonar log (an Oculus ping log, an .aris recording or an "
      "image-folder log, docs/sonar-logs.md) with a scorer written by `statebench train "
      "sonar-scorer` (the shipped one: models/weights/sonar_atrous.pt), then plays the frames "
      "through the frame proposer at their stamps, each log a stream of its own: a frame scoring "
      "at least --t-info and --t-motion-s after the last proposal is a candidate, and whenever "
      "the operator is free, the best candidate is proposed, until --n-thresh frames are "
      "annotated. Prints per log the frames, how many score at least --t-info (informative) and "
      "the proposed frames. Oculus pings of message version 0 and 1 carry no stamp: give "
      "--frame-period-s.");
  PredictSonarFramesArgs ps;
  predict_sonar
      ->add_option("logs", ps.logs, "sonar logs: Oculus ping logs, .aris files or image folders")
      ->required();
  predict_sonar->add_option("--weights", ps.weights, "the scorer's weights file")->required();
  predict_sonar->add_option("--t-info", ps.proposer.t_info, "score a frame needs to be a candidate")
      ->check(kDecimalNumber)
      ->capture_default_str();
  predict_sonar
      ->add_option("--t-motion-s", ps.proposer.t_motion_s,
                   "seconds between the last proposal and a candidate's stamp")
      ->check(kDecimalNumber)
      ->capture_default_str();
  predict_sonar
      ->add_option("--n-thresh", ps.proposer.n_thresh, "stop after this many annotated frames")
      ->transform(whole_number(1, std::numeric_limits<int>::max()))
      ->capture_default_str();
  predict_sonar
      ->add_option("--annotation-s", ps.annotation_s,
                   "seconds the operator takes for each proposed frame (the seed's measured mean "
                   "for the X target)")
      ->check(kDecimalNumber)
      ->capture_default_str();
  predict_sonar
      ->add_option("--frame-period-s", ps.frame_period_s,
                   "stamp frame k of every log at k x this many seconds, in place of its stamps "
                   "(default: the log's stamps)")
      ->check(kFinitePositive);
  predict_sonar->add_option("--threads", ps.threads, "CPU threads")
      ->transform(whole_number(1, kMaxTrainThreads))
      ->capture_default_str();
  predict_sonar->add_option("--out", ps.out, "also write a row per frame to this CSV file");
  predict_sonar->add_flag("--force", ps.force, "replace an existing --out file");

  auto* run =
      app.add_subcommand("run", "run scenarios: simulate or read, estimate, evaluate, gate");
  RunOptions ro;
  std::vector<std::string> run_paths;
  std::string out_root = "runs", junit;
  run->add_option("scenarios", run_paths, "scenario files")->required();
  run->add_option("--out", out_root, "folder that receives the new run folder")
      ->capture_default_str();
  run->add_option("--junit", junit, "also write the JUnit XML of the gates here");
  run->add_flag("--force", ro.force, "replace an existing --junit file");
  add_seed_option(*run, ro.seed);
  add_set_option(*run, ro.sets, true);

  if (argc > 1 && argv[1][0] != '-') {
    const std::string command = argv[1];
    std::vector<std::string> names;
    for (const auto* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), command) == names.end()) {
      std::string msg = "statebench: unknown command '" + command + "'";
      const std::string near = scenario::nearest(command, names);
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      std::cerr
          << msg
          << "\n(commands: validate, eval, convert, generate, merge, train, predict, run; run "
             "with --help for usage)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "statebench: " << e.what() << "\n(run with --help for usage)\n";
    return 2;
  }
  if (quiet) spdlog::set_level(spdlog::level::warn);

  try {
    if (validate->parsed()) {
      if (!schema_runner.empty()) return print_schema(schema_runner);
      if (validate_paths.empty()) throw UsageError("validate needs scenario files (or --schema)");
      return validate_files(validate_paths, validate_sets);
    }
    if (traj->parsed()) return eval_traj(et);
    if (gates->parsed()) return eval_gates(gates_scenario, gates_metrics, gates_sets);
    if (convert->parsed())
      return is_sonar_conversion(co) ? convert_sonar_log(co) : convert_cloud(co);
    if (train_dae->parsed()) return train_dae_command(td);
    if (train_clf->parsed()) return train_arm_classifier_command(tc);
    if (train_load->parsed()) return train_arm_load_command(tl);
    if (train_sonar->parsed()) return train_sonar_scorer_command(ts);
    if (predict_cfg->parsed()) return predict_arm_configuration_command(pc);
    if (predict_psi->parsed()) return predict_arm_pressures_command(pp);
    if (predict_sonar->parsed()) return predict_sonar_frames_command(ps);
    if (generate->parsed()) {
      go.scenario = go_scenario;
      go.out = folder_argument(go_out);
      go.timestamps = !no_timestamps;
      go.shard = resolve_shard(shard_index, shard_count, resume);
      return generate_dataset(go);
    }
    if (merge->parsed()) {
      std::vector<std::filesystem::path> shards(merge_shards.begin(), merge_shards.end());
      return merge_datasets(shards, folder_argument(merge_out));
    }
    if (run->parsed()) {
      for (const auto& p : run_paths) ro.scenarios.emplace_back(p);
      ro.out_root = out_root;
      ro.junit = junit;
      return run_scenarios(ro);
    }
  } catch (const InputError& e) {
    std::cerr << "statebench: error: " << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "statebench: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that cannot be made, read or moved (a file where a folder belongs, no
    // permission, a full disk): the user's to fix, named, not an internal error.
    std::string paths = e.path1().string();
    if (!e.path2().empty()) paths += " -> " + e.path2().string();
    std::cerr << "statebench: error: " << (paths.empty() ? "" : paths + ": ") << e.code().message()
              << " (" << e.what() << ")\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "statebench: internal error: " << e.what() << "\n";
    return 3;
  }
  return 2;
}

}  // namespace sb::tools
