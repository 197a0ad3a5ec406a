// `runner: sonar`: sonar mapping on simulated streams — frame scoring, frame proposal, the
// simulated operator and acoustic structure from motion (tools/sonar/sonar_experiments.hpp and
// docs/sonar.md).
#pragma once

#include "tools/runners/runner.hpp"

namespace sb::tools {

class SonarRunner : public Runner {
 public:
  std::string name() const override { return "sonar"; }
  std::string description() const override {
    return "imaging sonar: frame scorers, frame proposal, simulated annotation, ASFM";
  }
  void add_schema(scenario::Section& top) const override;
  void check(const scenario::Value& resolved) const override;
  void run(RunContext& context) const override;
};

}  // namespace sb::tools
