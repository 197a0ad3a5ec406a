#include "tools/sonar/sonar_scoring.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "tools/cli/progress.hpp"

namespace sb::tools {

void add_scorer_schema(scenario::Section& s) {
  scenario::Section& c = s.add_section("scorer", "the frame scorer (estimators/sonar)");
  c.add_choice("kind", {"atrous", "cnn2", "cnn3", "dct-svm"}, "atrous", "scorer network");
  c.add_path("weights", "", "a trained scorer to use instead of training one");
  c.add_string_list("scenes", {"x-pool"},
                    {"x-pool", "multi-pool", "moored-box", "moored-cylinder", "bay-x", "bay-square",
                     "bay-triangle", "bay-t"},
                    "scenes of the training passes, taken in turn (the seed: the X in the pool)");
  c.add_int("passes", 8, "training passes (random orbits and passes)").range(1, 100000);
  c.add_int("validation_passes", 3, "validation passes").range(1, 100000);
  c.add_float("pass_duration_s", 30.0, "s", "duration of each training pass").range(1.0, 36000.0);
  c.add_int("epochs", 40, "upper bound of training epochs").range(1, 100000);
  c.add_int("patience", 6, "early stopping patience").range(1, 10000);
  c.add_int("batch_size", 16, "frames per Adam step").range(1, 100000);
  c.add_float("learning_rate", 1e-3, "", "Adam step size").range(1e-6, 1.0);
}

std::vector<const SonarPing*> LabelledFrames::pointers() const {
  std::vector<const SonarPing*> p;
  p.reserve(pings.size());
  for (const auto& ping : pings) p.push_back(&ping);
  return p;
}

std::size_t LabelledFrames::positives() const {
  return static_cast<std::size_t>(std::count(labels.begin(), labels.end(), 1));
}

void LabelledFrames::append(const LabelledFrames& other) {
  pings.insert(pings.end(), other.pings.begin(), other.pings.end());
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

SonarPing shrink_ping(const SonarPing& ping, int max_bins, int max_beams) {
  const int rows = static_cast<int>(ping.range_bins()), cols = static_cast<int>(ping.beams());
  const int fr = std::max(1, (rows + max_bins - 1) / max_bins);
  const int fc = std::max(1, (cols + max_beams - 1) / max_beams);
  if (fr == 1 && fc == 1) return ping;
  SonarPing out;
  out.stamp_s = ping.stamp_s;
  out.index = ping.index;
  out.frequency_hz = ping.frequency_hz;
  out.sound_speed_mps = ping.sound_speed_mps;
  const int r_out = rows / fr, c_out = cols / fc;
  out.intensity.setZero(r_out, c_out);
  for (int r = 0; r < r_out; ++r)
    for (int c = 0; c < c_out; ++c)
      out.intensity(r, c) = ping.intensity.block(r * fr, c * fc, fr, fc).mean();
  for (int c = 0; c < c_out; ++c) {
    double b = 0.0;
    for (int k = 0; k < fc; ++k) b += ping.bearings_rad[static_cast<std::size_t>(c * fc + k)];
    out.bearings_rad.push_back(static_cast<float>(b / fc));
  }
  for (int r = 0; r < r_out; ++r) {
    double v = 0.0;
    for (int k = 0; k < fr; ++k) v += ping.ranges_m[static_cast<std::size_t>(r * fr + k)];
    out.ranges_m.push_back(static_cast<float>(v / fr));
  }
  return out;
}

sim::UnderwaterParams x_pool_scene(const SonarLab& lab) {
  sim::UnderwaterParams p;
  p.kind = "pool";
  p.seed = lab.scene.seed;
  p.pool.targets = {sim::PipeTargetParams{}};
  return p;
}

sim::UnderwaterParams multi_pool_scene(const SonarLab& lab, bool with_x) {
  sim::UnderwaterParams p;
  p.kind = "pool";
  p.seed = lab.scene.seed;
  p.pool.targets.clear();
  // The four shapes 3.5 m apart along the pool, each turned differently.
  const char* shapes[] = {"x", "square", "triangle", "t"};
  for (int k = 0; k < 4; ++k) {
    if (!with_x && k == 0) continue;
    sim::PipeTargetParams t;
    t.shape = shapes[k];
    t.x_m = -5.25 + 3.5 * k;
    t.y_m = (k % 2 == 0) ? 1.0 : -1.0;
    t.yaw_rad = 0.4 * k;
    p.pool.targets.push_back(t);
  }
  return p;
}

sim::UnderwaterParams scorer_scene(const SonarLab& lab, const scenario::Value& c,
                                   std::size_t index) {
  const auto& items = c.at("scenes").items();
  const std::string name = items.empty() ? "x-pool" : items[index % items.size()].text();
  if (name == "multi-pool") return multi_pool_scene(lab, true);
  if (name.rfind("bay-", 0) == 0) {
    // A pipe target on the bay's muddy slope, where the cinder block lies in Experiment 3.
    sim::UnderwaterParams p;
    p.kind = "bay";
    p.seed = lab.scene.seed;
    p.bay.target = name.substr(4);
    return p;
  }
  if (name == "moored-box" || name == "moored-cylinder") {
    sim::UnderwaterParams p;
    p.kind = "moored";
    p.seed = lab.scene.seed;
    p.moored.shape = name == "moored-box" ? "box" : "cylinder";
    return p;
  }
  return x_pool_scene(lab);
}

LabelledFrames simulate_labelled(const SonarLab& lab, const sim::UnderwaterParams& scene,
                                 const std::string& purpose, std::size_t first, std::size_t passes,
                                 double duration_s, double off_target_fraction) {
  LabelledFrames out;
  Progress progress("simulate " + purpose + " passes", passes);
  // Pool targets lie on the floor: the vehicle flies from 0.8 m below the surface to 0.8 m above
  // the floor. A moored object is looked at from 0.5 m to 2 m above its centre.
  double depth_min = 0.8, depth_max = std::max(0.8, scene.pool.depth_m - 0.8);
  if (scene.kind == "moored") {
    depth_min = std::max(0.5, scene.moored.object_depth_m - 2.0);
    depth_max = std::max(depth_min, scene.moored.object_depth_m - 0.5);
  } else if (scene.kind == "bay") {
    depth_min = std::max(0.5, scene.bay.depth_m - 2.0);
    depth_max = std::max(depth_min, scene.bay.depth_m - 1.0);
  }
  // The scene's target centres, for the paths (each pass then builds the scene it renders).
  sim::World probe;
  const sim::UnderwaterScene built = sim::build_underwater(scene, probe);
  for (std::size_t i = 0; i < passes; ++i) {
    RandomStream rng = lab.stream(purpose + "/path", first + i);
    // The target looked at: one of the scene's, drawn.
    Eigen::Vector3d c = built.target_centres.at(rng.uniform_index(built.target_centres.size()));
    if (off_target_fraction > 0.0 && scene.kind == "pool" && rng.bernoulli(off_target_fraction)) {
      c.x() = rng.uniform(-0.5, 0.5) * (scene.pool.length_m - 4.0);
      c.y() = rng.uniform(-0.5, 0.5) * (scene.pool.width_m - 4.0);
    }
    const sim::InspectionPathParams path =
        random_inspection(c.head<2>(), depth_min, depth_max, duration_s, rng);
    const SonarPass pass =
        simulate_pass(lab, scene, path, duration_s, lab.stream(purpose, first + i));
    for (const auto& f : pass.frames) {
      out.pings.push_back(shrink_ping(f.ping, 256, 128));
      out.labels.push_back(f.informative ? 1 : 0);
    }
    progress.update(i + 1);
  }
  progress.finish();
  return out;
}

est::ScorerTrainOptions scorer_train_options(const scenario::Value& c, int threads,
                                             std::uint64_t seed) {
  est::ScorerTrainOptions o;
  o.epochs = static_cast<int>(c.at("epochs").as_int());
  o.patience = static_cast<int>(c.at("patience").as_int());
  o.batch_size = static_cast<int>(c.at("batch_size").as_int());
  o.learning_rate = c.at("learning_rate").as_double();
  o.threads = threads;
  o.seed = seed;
  return o;
}

est::FrameScorer obtain_scorer(const SonarLab& lab, const scenario::Value& c, RunContext& ctx) {
  const est::ScorerKind kind = est::parse_scorer_kind(
      c.at("kind").as_string(),
      c.at("kind").origin().file + ":" + std::to_string(c.at("kind").origin().line));
  const std::string weights = c.at("weights").as_string();
  if (!weights.empty()) {
    est::FrameScorer scorer = est::FrameScorer::load(weights);
    if (scorer.kind() != kind) {
      const auto& o = c.at("weights").origin();
      throw InputError::at_line(o.file, o.line, o.column,
                                weights + " holds a " + est::scorer_kind_name(scorer.kind()) +
                                    " scorer, not the " + c.at("kind").as_string() +
                                    " that scorer.kind asks for");
    }
    ctx.metrics["scorer"] = {{"kind", est::scorer_kind_name(kind)},
                             {"weights", std::filesystem::path(weights).filename().string()},
                             {"parameters", scorer.parameter_count()}};
    return scorer;
  }
  const double duration = c.at("pass_duration_s").as_double();
  const auto passes = static_cast<std::size_t>(c.at("passes").as_int());
  const auto val_passes = static_cast<std::size_t>(c.at("validation_passes").as_int());
  LabelledFrames train, val;
  for (std::size_t i = 0; i < passes; ++i)
    train.append(simulate_labelled(lab, scorer_scene(lab, c, i), "scorer-train", i, 1, duration));
  for (std::size_t i = 0; i < val_passes; ++i) {
    val.append(
        simulate_labelled(lab, scorer_scene(lab, c, i), "scorer-validation", i, 1, duration));
  }
  spdlog::info("scorer training: {} frames ({} informative), validation {} ({} informative)",
               train.pings.size(), train.positives(), val.pings.size(), val.positives());
  est::FrameScorer scorer = est::FrameScorer::train(
      kind, train.pointers(), train.labels, val.pointers(), val.labels,
      scorer_train_options(c, lab.render.threads, ctx.rng.substream("sonar/scorer").seed()));
  const auto& s = scorer.summary();
  ctx.metrics["scorer"] = {{"kind", est::scorer_kind_name(kind)},
                           {"parameters", scorer.parameter_count()},
                           {"train_frames", s.train_frames},
                           {"train_informative", s.train_positives},
                           {"epochs", s.epochs_run},
                           {"best_epoch", s.best_epoch},
                           {"validation_average_precision", s.validation_average_precision},
                           {"train_s", s.seconds}};
  return scorer;
}

}  // namespace sb::tools
