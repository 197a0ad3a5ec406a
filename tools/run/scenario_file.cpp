#include "tools/run/scenario_file.hpp"

#include <algorithm>
#include <cctype>

#include "core/error.hpp"
#include "core/scenario/loader.hpp"

namespace sb::tools {

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

}  // namespace

void apply_scenario_override(scenario::Value& root, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  const auto usage = [&](const std::string& why) {
    return InputError("--set " + assignment + ": " + why);
  };
  if (eq == std::string::npos) throw usage("expected KEY=VALUE, e.g. softarm.arm_seed=2");
  std::vector<std::string> path;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    path.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& part : path) {
    const bool ok = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!ok) throw usage("KEY must be names joined by '.', e.g. softarm.arm_seed");
  }
  if (path.front() == "include") throw usage("includes are read before --set applies");
  const std::string label = "--set " + key;
  const std::string text = assignment.substr(eq + 1);
  if (std::all_of(text.begin(), text.end(),
                  [](char c) { return std::isspace(static_cast<unsigned char>(c)); })) {
    throw usage("no value after '='");
  }
  scenario::Value value = scenario::parse_yaml(text, label);
  const scenario::Origin key_origin{label, 1, 0};
  scenario::Value* node = &root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + path[i];
    scenario::Value* next = node->find(path[i]);
    if (!next) {
      node->set(path[i], scenario::Value::map(key_origin), key_origin);
      next = node->find(path[i]);
    } else if (!next->is_map()) {
      throw usage("'" + walked + "' is not a section (" + next->where() + ")");
    }
    node = next;
  }
  // A map merges into the section key by key, as an including file's keys do.
  scenario::Value* existing = node->find(path.back());
  if (existing && existing->is_map() && value.is_map()) {
    *existing = scenario::merge(*existing, value);
  } else {
    node->set(path.back(), std::move(value), key_origin);
  }
}

scenario::Section scenario_schema(const Runner& runner) {
  scenario::Section top("a statebench scenario");
  top.add_required_string("name", "short name; names the scenario's folder in the run folder");
  top.add_string("description", "", "one or two sentences for the report");
  top.add_int("seed", 0, "root seed: every random stream of the run derives from it")
      .range(0, 9.2e18);
  top.add_choice("runner", runner_names(), "", "which domain runs the scenario");
  scenario::Section& evaluate = top.add_section("evaluate", "metrics and the gates on them");
  scenario::Section& gate =
      evaluate.add_list("gates", "pass/fail rules; a failed gate makes `statebench run` exit 1");
  gate.add_required_string("metric", "dotted name in metrics.json, e.g. kitti.translation_pct");
  gate.add_optional_float("min", "", "smallest passing value, in the metric's unit");
  gate.add_optional_float("max", "", "largest passing value, in the metric's unit");
  scenario::Section& outputs = top.add_section("outputs", "what the run folder receives");
  outputs.add_bool("figures", true, "PNG figures");
  outputs.add_bool("report", true, "report.html with the tables and figures embedded");
  runner.add_schema(top);
  return top;
}

ScenarioFile load_scenario(const std::filesystem::path& path, std::optional<std::int64_t> seed,
                           const std::vector<std::string>& sets) {
  scenario::Document doc = scenario::read_document(path);
  for (const auto& assignment : sets) apply_scenario_override(doc.root, assignment);
  if (seed) doc.root.set("seed", scenario::Value::scalar(std::to_string(*seed), {"--seed", 0, 0}));
  const scenario::Value* runner_value = doc.root.find("runner");
  if (!runner_value) {
    throw InputError::at_line(
        path.string(), 1, 1, "missing required key 'runner' (one of " + join(runner_names()) + ")");
  }
  const Runner* runner = runner_value->is_scalar() ? find_runner(runner_value->text()) : nullptr;
  if (!runner) {
    std::string msg =
        "'runner' must be one of " + join(runner_names()) + "; got '" + runner_value->text() + "'";
    const std::string near = scenario::nearest(runner_value->text(), runner_names());
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    throw InputError::at_line(runner_value->origin().file, runner_value->origin().line,
                              runner_value->origin().column, msg);
  }
  ScenarioFile out;
  out.path = path;
  out.runner = runner;
  out.resolved = scenario::validate(doc.root, scenario_schema(*runner));
  runner->check(out.resolved);
  out.name = out.resolved.at("name").as_string();
  out.seed = static_cast<std::uint64_t>(out.resolved.at("seed").as_int());
  for (char c : out.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
      const auto& o = out.resolved.at("name").origin();
      throw InputError::at_line(o.file, o.line, o.column,
                                "'name' may hold letters, digits, '-', '_' and '.' only (it names "
                                "a folder); got '" +
                                    out.name + "'");
    }
  }
  return out;
}

}  // namespace sb::tools
