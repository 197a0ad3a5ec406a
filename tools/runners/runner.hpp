// How a domain plugs into `statebench run`.
//
// A runner names itself (the scenario's `runner:` key picks it), adds its own section to the
// scenario schema, and runs: it simulates or reads its source, runs its estimators and evaluates,
// filling the RunContext. The run command does everything around it: validation, the run folder,
// the resolved scenario, gates, reports and exit codes.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/random/stream.hpp"
#include "core/report/table.hpp"
#include "core/scenario/schema.hpp"

namespace sb::tools {

struct Figure {
  std::string file;  // name in the run folder, e.g. "trajectory.png"
  std::string caption;
  std::vector<std::uint8_t> png;
};

struct RunContext {
  RunContext(const scenario::Value& resolved, std::filesystem::path folder, RandomStream root)
      : scenario(resolved), dir(std::move(folder)), rng(root) {}

  const scenario::Value& scenario;  // resolved: defaults filled, paths absolute
  std::filesystem::path dir;        // this scenario's folder (being written)
  RandomStream rng;                 // the scenario's root stream (seed from the file)
  nlohmann::json metrics = nlohmann::json::object();
  std::vector<report::Table> tables;
  std::vector<Figure> figures;
  std::vector<std::string> notes;  // sentences for the report
};

class Runner {
 public:
  virtual ~Runner() = default;
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  // Adds the runner's section(s) to the top-level schema.
  virtual void add_schema(scenario::Section& top) const = 0;
  // Checks of the resolved scenario that need more than the schema (a sensor that must exist, a
  // route that must move), so that bad input stops at validation, before anything runs.
  virtual void check(const scenario::Value& /*resolved*/) const {}
  // Throws InputError for bad input (exit 2); gates decide pass or fail afterwards.
  virtual void run(RunContext& context) const = 0;
};

// Every runner statebench knows, in a fixed order.
const std::vector<const Runner*>& runners();
const Runner* find_runner(const std::string& name);
std::vector<std::string> runner_names();

}  // namespace sb::tools
