// `statebench train sonar-scorer`: a sonar frame scorer (estimators/sonar/frame_scorer.hpp)
// trained on labelled image-folder sonar logs (docs/sonar-logs.md), simulated by
// `statebench generate` or recorded and labelled by hand, through the call the sonar runner makes.
//
// Training logs come from --data DIR (every DIR/train/* folder; DIR/validation/* for validation,
// the layout of tools/generate/sonar_dataset.hpp) and from --train LOG / --validation LOG (image
// logs given one by one). Every frame needs its `informative` label.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sb::tools {

struct TrainSonarScorerArgs {
  std::vector<std::string> data;        // generate layouts
  std::vector<std::string> train;       // image logs
  std::vector<std::string> validation;  // image logs
  std::string out;
  std::string kind = "atrous";  // atrous | cnn2 | cnn3 | dct-svm
  int epochs = 40;
  int patience = 6;
  int batch_size = 16;
  double learning_rate = 1e-3;
  std::uint64_t seed = 1;
  int threads = 2;
  bool force = false;
};

// Trains, prints the validation average precision and writes the weights. Throws UsageError when
// --out exists without --force or no training or validation log is given, InputError naming the
// folder for a missing log, an unlabelled frame or a set without both labels. Returns 0.
int train_sonar_scorer_command(const TrainSonarScorerArgs& args);

}  // namespace sb::tools
