// Scenario files as `statebench run` and `statebench validate` read them: the keys every scenario
// has, plus the section of the runner it names.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario/schema.hpp"
#include "tools/runners/runner.hpp"

namespace sb::tools {

struct ScenarioFile {
  std::filesystem::path path;
  scenario::Value resolved;  // defaults filled, paths absolute
  const Runner* runner = nullptr;
  std::string name;
  std::uint64_t seed = 0;
};

// The full schema of a scenario run by `runner`.
scenario::Section scenario_schema(const Runner& runner);

// Reads, merges includes and validates. Throws InputError naming file:line:column.
// `sets` (`--set KEY=VALUE`, scenario::apply_override) then replace or add single keys, in order.
// A seed, when given (`--seed`), replaces the file's `seed:` last. The resolved
// scenario holds all of them, so a run folder's scenario.resolved.yaml runs again as it is.
ScenarioFile load_scenario(const std::filesystem::path& path,
                           std::optional<std::int64_t> seed = std::nullopt,
                           const std::vector<std::string>& sets = {});

}  // namespace sb::tools
