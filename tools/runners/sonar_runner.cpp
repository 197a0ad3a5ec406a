#include "tools/runners/sonar_runner.hpp"

#include "core/scenario/value.hpp"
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
  const scenario::Value& s = resolved.at("sonar");
  const SonarLab lab = make_sonar_lab(s, RandomStream(0));
  check_sonar_experiment(lab, s);
  // A pass shorter than one ping interval holds a single ping: no motion to navigate by.
  const auto one_ping = [&](const scenario::Value& duration, const std::string& key) {
    if (duration.as_double() * lab.ping_rate_hz + 1e-9 < 1.0) {
      throw scenario::error_at(duration, "sonar." + key + " " + duration.text() +
                                             " s is shorter than one ping at ping_rate_hz " +
                                             s.at("ping_rate_hz").text() +
                                             "; a pass needs at least two pings");
    }
  };
  const std::string experiment = s.at("experiment").as_string();
  if (experiment == "transfer") {
    one_ping(s.at("transfer").at("pass_duration_s"), "transfer.pass_duration_s");
    return;
  }
  one_ping(s.at("duration_s"), "duration_s");
  if (experiment == "realism") check_realism_experiment(s);
  if (experiment != "realism" && s.at("scorer").at("weights").as_string().empty()) {
    one_ping(s.at("scorer").at("pass_duration_s"), "scorer.pass_duration_s");
  }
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
