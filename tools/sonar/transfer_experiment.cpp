// Experiment 1 (dissertation section 5.3.3): how well each frame scorer, trained on X-pool frames,
// finds informative frames of objects it never saw.
//
// Data, all from random inspection passes (random_inspection) in the pool:
//   X         passes over a pool holding one X (the seed's X1 and X2), for training and validation
//   seeding   passes over the multi-object pool (X, square, triangle, T), seeding_frames of them
//   test      passes over the multi-object pool (X present) and over the pool without the X
// Scenarios, as the seed's Table 5.2 columns:
//   seeding, X present   trained on X + seeding, tested on the multi-object pool
//   seeding, no X        the same model, tested on the pool without the X
//   no seeding, no X     trained on X only, tested on the pool without the X
// Every scorer is trained `repeats` times (seeds 1..repeats) for a mean and standard deviation.
#include <spdlog/spdlog.h>

#include <cmath>

#include "core/error.hpp"
#include "core/metrics/classification.hpp"
#include "core/metrics/summary.hpp"
#include "tools/sonar/sonar_experiments.hpp"
#include "tools/sonar/sonar_scoring.hpp"

namespace sb::tools {

namespace {

LabelledFrames first_frames(const LabelledFrames& all, std::size_t n) {
  LabelledFrames out;
  // Evenly spread over the passes, so every pass contributes.
  const std::size_t total = all.pings.size();
  n = std::min(n, total);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = i * total / std::max<std::size_t>(1, n);
    out.pings.push_back(all.pings[k]);
    out.labels.push_back(all.labels[k]);
  }
  return out;
}

}  // namespace

void run_transfer_experiment(const SonarLab& lab, const scenario::Value& s, RunContext& ctx) {
  const scenario::Value& c = s.at("transfer");
  const double duration = c.at("pass_duration_s").as_double();
  const auto x_passes = static_cast<std::size_t>(c.at("x_passes").as_int());
  const auto val_passes = static_cast<std::size_t>(c.at("validation_passes").as_int());
  const auto seed_passes = static_cast<std::size_t>(c.at("seeding_passes").as_int());
  const auto test_passes = static_cast<std::size_t>(c.at("test_passes").as_int());
  const auto seeding_frames = static_cast<std::size_t>(c.at("seeding_frames").as_int());
  const int repeats = static_cast<int>(c.at("repeats").as_int());
  const double off = c.at("off_target_fraction").as_double();

  const LabelledFrames x_train =
      simulate_labelled(lab, x_pool_scene(lab), "transfer/x", 0, x_passes, duration, off);
  const LabelledFrames x_val = simulate_labelled(lab, x_pool_scene(lab), "transfer/x-validation", 0,
                                                 val_passes, duration, off);
  const LabelledFrames seeding =
      first_frames(simulate_labelled(lab, multi_pool_scene(lab, true), "transfer/seeding", 0,
                                     seed_passes, duration),
                   seeding_frames);
  const LabelledFrames test_x = simulate_labelled(lab, multi_pool_scene(lab, true),
                                                  "transfer/test-x", 0, test_passes, duration);
  const LabelledFrames test_nox = simulate_labelled(
      lab, multi_pool_scene(lab, false), "transfer/test-no-x", 0, test_passes, duration, off);
  for (const auto* set : {&x_train, &x_val, &test_x, &test_nox}) {
    if (set->positives() == 0 || set->positives() == set->pings.size()) {
      throw InputError("sonar.transfer: a data set has " + std::to_string(set->positives()) +
                       " informative frames of " + std::to_string(set->pings.size()) +
                       "; it needs both kinds: give more passes or longer ones");
    }
  }
  LabelledFrames seeded_train = x_train;
  seeded_train.append(seeding);

  nlohmann::json& m = ctx.metrics["transfer"];
  m["frames"] = {{"x_train", x_train.pings.size()},
                 {"x_train_informative", x_train.positives()},
                 {"x_validation", x_val.pings.size()},
                 {"seeding", seeding.pings.size()},
                 {"seeding_informative", seeding.positives()},
                 {"test_x", test_x.pings.size()},
                 {"test_x_informative", test_x.positives()},
                 {"test_no_x", test_nox.pings.size()},
                 {"test_no_x_informative", test_nox.positives()}};

  report::Table t(
      "Experiment 1: average precision of the frame scorers trained on X-pool frames "
      "(mean +- std over " +
      std::to_string(repeats) + " trainings)");
  t.add_column("method").add_column("parameters", report::NumberFormat::kFixed, 0);
  for (const char* col : {"seeding, X present", "seeding, no X", "no seeding, no X"}) {
    t.add_column(std::string(col) + " mean", report::NumberFormat::kFixed, 3);
    t.add_column(std::string(col) + " std", report::NumberFormat::kFixed, 3);
  }
  t.add_column("epochs (no seeding)", report::NumberFormat::kFixed, 1);

  for (const auto& item : c.at("scorers").items()) {
    const est::ScorerKind kind = est::parse_scorer_kind(
        item.text(), item.origin().file + ":" + std::to_string(item.origin().line));
    const std::string name = est::scorer_kind_name(kind);
    std::vector<double> ap_sx, ap_snx, ap_nsnx, epochs;
    std::int64_t parameters = 0;
    for (int r = 1; r <= repeats; ++r) {
      est::ScorerTrainOptions o =
          scorer_train_options(s.at("scorer"), lab.render.threads, static_cast<std::uint64_t>(r));
      spdlog::info("transfer: {} training {} of {}, seeded", name, r, repeats);
      const est::FrameScorer seeded = est::FrameScorer::train(
          kind, seeded_train.pointers(), seeded_train.labels, x_val.pointers(), x_val.labels, o);
      ap_sx.push_back(metrics::average_precision(seeded.score(test_x.pointers()), test_x.labels));
      ap_snx.push_back(
          metrics::average_precision(seeded.score(test_nox.pointers()), test_nox.labels));
      spdlog::info("transfer: {} training {} of {}, X only", name, r, repeats);
      const est::FrameScorer plain = est::FrameScorer::train(
          kind, x_train.pointers(), x_train.labels, x_val.pointers(), x_val.labels, o);
      ap_nsnx.push_back(
          metrics::average_precision(plain.score(test_nox.pointers()), test_nox.labels));
      epochs.push_back(plain.summary().epochs_run);
      parameters = plain.parameter_count();
    }
    const auto a = metrics::summarize(ap_sx), b = metrics::summarize(ap_snx),
               d = metrics::summarize(ap_nsnx), e = metrics::summarize(epochs);
    auto sd = [](const metrics::Summary& x) { return x.count > 1 ? x.std : 0.0; };
    t.add_row({name, static_cast<double>(parameters), a.mean, sd(a), b.mean, sd(b), d.mean, sd(d),
               e.mean});
    m[name] = {{"parameters", parameters},
               {"seeding_x_present", {{"mean", a.mean}, {"std", sd(a)}, {"values", ap_sx}}},
               {"seeding_no_x", {{"mean", b.mean}, {"std", sd(b)}, {"values", ap_snx}}},
               {"no_seeding_no_x", {{"mean", d.mean}, {"std", sd(d)}, {"values", ap_nsnx}}}};
  }
  ctx.tables.push_back(t);
  ctx.notes.push_back(
      "Labels come from the simulator's ground truth: a frame is informative when "
      "one target shows at least " +
      std::to_string(lab.truth.min_visible_features) + " visible features.");
}

}  // namespace sb::tools
