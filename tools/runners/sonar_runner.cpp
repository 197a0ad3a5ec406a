#include "tools/runners/sonar_runner.hpp"

#include "tools/sonar/sonar_experiments.hpp"
#include "tools/sonar/sonar_scoring.hpp"
#include "tools/sonar/sonar_setup.hpp"

namespace sb::tools {

void SonarRunner::add_schema(scenario::Section& top) const {
  scenario::Section& s = top.add_section("sonar", "imaging-sonar mapping experiments");
  s.add_choice("experiment", {"pipeline", "transfer", "frames", "proposal", "realism"}, "pipeline",
               "pipeline: one stream end to end; transfer: Experiment 1; frames: "
               "Experiment 2; proposal: Experiment 3; realism: simulated beside real frames");
  add_sonar_lab_schema(s);
  add_scorer_schema(s);
  add_sonar_experiment_schema(s);
}

void SonarRunner::check(const scenario::Value& resolved) const {
  // Loads the spec and every block: a bad sensor, rate or scene stops validation, as does an
  // ASFM target or feature filter that the scene lacks.
  const SonarLab lab = make_sonar_lab(resolved.at("sonar"), RandomStream(0));
  check_sonar_experiment(lab, resolved.at("sonar"));
}

void SonarRunner::run(RunContext& ctx) const {
  const scenario::Value& s = ctx.scenario.at("sonar");
  const SonarLab lab = make_sonar_lab(s, ctx.rng);
  const std::string experiment = s.at("experiment").as_string();
  if (experiment == "transfer") return run_transfer_experiment(lab, s, ctx);
  if (experiment == "frames") return run_frames_experiment(lab, s, ctx);
  if (experiment == "proposal") return run_proposal_experiment(lab, s, ctx);
  if (experiment == "realism") return run_realism_experiment(lab, s, ctx);
  run_sonar_pipeline(lab, s, ctx);
}

}  // namespace sb::tools
