// Gates: the scenario's pass/fail rules on its metrics (`evaluate.gates`).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario/value.hpp"

namespace sb::tools {

struct GateResult {
  std::string metric;
  std::optional<double> min;
  std::optional<double> max;
  double value = 0.0;
  bool defined = false;  // false: the metric is null (undefined for this run), which fails
  bool passed = false;
  // Non-empty: the gate names no metric of this run ("file:line:column: gate metric ... is not a
  // metric of this run; did you mean ...?"). Such a gate is neither passed nor failed: the
  // scenario is wrong, not the estimator.
  std::string error;

  // "kitti.translation_pct = 1.002 in [0.99, 1.01]".
  std::string describe() const;
};

// Looks up a dotted metric name ("kitti.per_length.0.translation_pct": numbers index arrays).
const nlohmann::json* find_metric(const nlohmann::json& metrics, const std::string& dotted);

// Every dotted name of a number in the metrics, for "did you mean" messages and the docs.
std::vector<std::string> metric_names(const nlohmann::json& metrics);

// Checks the resolved `evaluate.gates` list before anything runs: every gate has a bound, and a
// lower bound is not above its upper one. Throws InputError at the gate's line.
void check_gates(const scenario::Value& gates);

// Evaluates the resolved `evaluate.gates` list, checked by check_gates (load_scenario does). A gate
// naming a metric the run does not have gets `error` set, with the gate's line, so the run's
// outputs can still be written.
std::vector<GateResult> evaluate_gates(const scenario::Value& gates, const nlohmann::json& metrics);

}  // namespace sb::tools
