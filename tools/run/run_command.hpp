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

}  // namespace sb::tools
