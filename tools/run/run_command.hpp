// `statebench run SCENARIO... [--out DIR] [--junit FILE] [--seed N] [--set KEY=VALUE]...`.
//
// Validates every scenario first (a bad file stops the run before anything is written), makes one
// new run folder DIR/<UTC time> (never reusing an existing one), and gives each scenario its own
// folder in it with scenario.resolved.yaml, metrics.json, tables (CSV, Markdown), figures (PNG) and
// report.html. The run folder also receives summary.md, summary.csv and junit.xml.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sb::tools {

struct RunOptions {
  std::vector<std::filesystem::path> scenarios;
  std::filesystem::path out_root = "runs";
  std::filesystem::path junit;       // extra copy of junit.xml; empty: none
  bool force = false;                // allow replacing an existing --junit file
  std::optional<std::int64_t> seed;  // replaces every scenario's `seed:` (--seed)
  std::vector<std::string> sets;     // --set KEY=VALUE, applied to every scenario in order
};

// Exit code: 0 all gates passed, 1 a gate failed, 2 bad input or usage (message on stderr).
int run_scenarios(const RunOptions& options);

// `statebench eval gates SCENARIO --metrics FILE [--set KEY=VALUE]...`: applies the scenario's
// gates to the metrics.json of a finished run of the same runner, without running it again (after
// a gate that named no metric, say). Writes nothing; prints each gate. Exit code as run_scenarios.
int eval_gates(const std::filesystem::path& scenario, const std::filesystem::path& metrics,
               const std::vector<std::string>& sets);

}  // namespace sb::tools
