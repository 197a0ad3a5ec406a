#include "tools/run/scenario_file.hpp"

#include <cctype>

#include "core/error.hpp"
#include "core/scenario/loader.hpp"
#include "tools/run/gates.hpp"

namespace sb::tools {

namespace {

constexpr std::size_t kMaxNameBytes = 200;

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

}  // namespace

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
  for (const auto& assignment : sets) scenario::apply_override(doc.root, assignment);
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
  check_gates(*out.resolved.find_path("evaluate.gates"));
  runner->check(out.resolved);
  out.name = out.resolved.at("name").as_string();
  out.seed = static_cast<std::uint64_t>(out.resolved.at("seed").as_int());
  const auto& name_origin = out.resolved.at("name").origin();
  for (char c : out.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
      throw InputError::at_line(name_origin.file, name_origin.line, name_origin.column,
                                "'name' may hold letters, digits, '-', '_' and '.' only (it names "
                                "a folder); got '" +
                                    out.name + "'");
    }
  }
  // The run folder's subfolder: a name of its own, short enough for any file system (255 bytes a
  // name, with room for the "-N" a repeated name gets).
  if (out.name.empty() || out.name == "." || out.name == ".." || out.name.size() > kMaxNameBytes) {
    throw InputError::at_line(name_origin.file, name_origin.line, name_origin.column,
                              "'name' must name a folder: not empty, '.' or '..', and at most " +
                                  std::to_string(kMaxNameBytes) + " characters; got '" +
                                  out.name.substr(0, 40) + (out.name.size() > 40 ? "...'" : "'"));
  }
  return out;
}

}  // namespace sb::tools
