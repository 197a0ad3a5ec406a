// Frame-scorer data and training for the sonar experiments: labelled frames from random
// inspection passes, shrunk to what a scorer looks at, and a scorer trained on them or read from
// a weights file (estimators/sonar/frame_scorer.hpp).
#pragma once

#include <string>
#include <vector>

#include "core/scenario/schema.hpp"
#include "estimators/sonar/frame_scorer.hpp"
#include "tools/runners/runner.hpp"
#include "tools/sonar/sonar_setup.hpp"

namespace sb::tools {

// sonar.scorer: kind, weights, and the training keys.
void add_scorer_schema(scenario::Section& sonar);

// Frames with their labels, kept small: each ping is box-averaged to at most 256 range bins and
// 128 beams (the scorers look at 96 x 128), so thousands fit in memory.
struct LabelledFrames {
  std::vector<SonarPing> pings;
  std::vector<int> labels;
  std::vector<const SonarPing*> pointers() const;
  std::size_t positives() const;
  void append(const LabelledFrames& other);
};

// The ping averaged over blocks of whole bins and beams so that it has at most max_bins rows and
// max_beams columns (the tables take the blocks' mean bearing and range).
SonarPing shrink_ping(const SonarPing& ping, int max_bins, int max_beams);

// The pool with one X target at its centre: the seed's training data (X1, X2).
sim::UnderwaterParams x_pool_scene(const SonarLab& lab);
// The pool with every target shape (multi), or every shape but the X.
sim::UnderwaterParams multi_pool_scene(const SonarLab& lab, bool with_x);

// The training scene of pass `index` of sonar.scorer: its `scenes` list taken in turn (x-pool,
// multi-pool, moored-box, moored-cylinder, bay-x, bay-square, bay-triangle, bay-t: a pipe target
// on the bay's slope).
sim::UnderwaterParams scorer_scene(const SonarLab& lab, const scenario::Value& scorer,
                                   std::size_t index);

// `passes` random inspection passes (random_inspection around a random target of the scene) of
// duration_s each, numbered first..first+passes-1 under `purpose`. With off_target_fraction > 0
// that share of the passes circles a random point of the pool instead (more frames without a
// target in view).
LabelledFrames simulate_labelled(const SonarLab& lab, const sim::UnderwaterParams& scene,
                                 const std::string& purpose, std::size_t first, std::size_t passes,
                                 double duration_s, double off_target_fraction = 0.0);

// The training options of sonar.scorer.training with the lab's thread count.
est::ScorerTrainOptions scorer_train_options(const scenario::Value& scorer, int threads,
                                             std::uint64_t seed);

// sonar.scorer.weights when given (kind and input checked); otherwise a scorer of
// sonar.scorer.kind trained on X-pool passes, with its numbers in ctx.metrics["scorer"].
est::FrameScorer obtain_scorer(const SonarLab& lab, const scenario::Value& scorer, RunContext& ctx);

}  // namespace sb::tools
