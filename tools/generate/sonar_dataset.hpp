// `statebench generate SCENARIO --out DIR` for sonar scenarios (runner: sonar): the simulated
// streams on disk as image-folder sonar logs (docs/sonar-logs.md), the format real logs can be
// kept in, so that `statebench train sonar-scorer` trains on them exactly as on real frames.
//
// Layout of DIR (NNNN the pass number from 0):
//   stream/                   the scenario's stream (sonar.underwater along sonar.path for
//                             sonar.duration_s): full-size polar frames, navigation, labels
//   stream/features.csv       per frame and feature: the ground truth of sim/sonar/frame_truth
//   train/pass_NNNN/          sonar.scorer.passes random passes over the X pool, and
//   validation/pass_NNNN/     sonar.scorer.validation_passes more: the scorer's training data,
//                             box-averaged to at most 256 range bins x 128 beams
//   fan/NNNNNN.png            (--figures) the stream's frames as fan images
//   scenario.resolved.yaml, manifest.json (every file with its SHA-256)
// The passes are those `statebench run` simulates for the same scenario and seed (purposes
// "stream", "scorer-train" and "scorer-validation" of SonarLab). DIR must not exist; it is written
// to DIR.partial and renamed when complete.
#pragma once

#include "tools/generate/generate_command.hpp"
#include "tools/run/scenario_file.hpp"

namespace sb::tools {

inline constexpr const char* kSonarStreamDir = "stream";
inline constexpr const char* kSonarTrainDir = "train";
inline constexpr const char* kSonarValidationDir = "validation";

int generate_sonar_dataset(const ScenarioFile& scenario, const GenerateOptions& options);

}  // namespace sb::tools
