// The seed's sonar experiments (dissertation section 5.3) on simulated streams, each filling a
// RunContext with metrics, tables and figures:
//   pipeline  one stream end to end: score every frame, propose, annotate, reconstruct (the CI
//             gate; ASFM landmark error in the pool)
//   transfer  Experiment 1: average precision of the four scorers trained on X-pool data, with
//             and without multi-object seeding, tested with and without the X
//   frames    Experiment 2: reconstruction SSE for every 3..6 of 7 proposed frames
//   realism   simulated frames beside a real log
//   proposal  Experiment 3: a cinder-block stream; frames proposed and SSE of every frame, every
//             informative frame, naive subsampling, the association baseline and the proposer
#pragma once

#include "core/scenario/schema.hpp"
#include "tools/runners/runner.hpp"
#include "tools/sonar/sonar_setup.hpp"

namespace sb::tools {

// sonar.duration_s, proposer, asfm, transfer, frames, proposal.
void add_sonar_experiment_schema(scenario::Section& sonar);

// The checks of check() that need the scene (pipeline, frames, proposal): sonar.asfm.target is
// one of the scene's targets and sonar.asfm.features matches one of its features. Throws
// InputError naming the scenario value's file:line:column.
void check_sonar_experiment(const SonarLab& lab, const scenario::Value& sonar);

void run_sonar_pipeline(const SonarLab& lab, const scenario::Value& sonar, RunContext& ctx);
void run_transfer_experiment(const SonarLab& lab, const scenario::Value& sonar, RunContext& ctx);
void run_frames_experiment(const SonarLab& lab, const scenario::Value& sonar, RunContext& ctx);
void run_proposal_experiment(const SonarLab& lab, const scenario::Value& sonar, RunContext& ctx);
// Reads sonar.realism.real as the realism report does, so that validate refuses a log the report
// cannot take (missing, malformed, no ping, nothing to compare) before a run folder is made.
void check_realism_experiment(const scenario::Value& sonar);
// The realism report: simulated frames beside a real log (histogram, speckle fit, mean
// intensity against range) and the scorer on the real frames.
void run_realism_experiment(const SonarLab& lab, const scenario::Value& sonar, RunContext& ctx);

}  // namespace sb::tools
