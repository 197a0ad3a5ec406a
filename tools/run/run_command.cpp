#include "tools/run/run_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/report/html.hpp"
#include "core/report/table.hpp"
#include "tools/generate/manifest.hpp"
#include "tools/run/gates.hpp"
#include "tools/run/scenario_file.hpp"

namespace sb::tools {

namespace {

struct ScenarioOutcome {
  std::string name;
  std::string runner;
  std::string status;  // "pass", "FAIL", "error"
  std::string message;
  // The runner finished, but a gate names no metric of the run: the outputs are kept.
  bool kept = false;
  std::vector<GateResult> gates;
  double seconds = 0.0;
  std::filesystem::path dir;
};

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", &tm);
  return buf;
}

std::filesystem::path partial_of(const std::filesystem::path& dir) {
  return dir.string() + ".partial";
}

// Creates a new folder under root named `base`, or base-2, base-3, ... when taken, and returns
// its path. `staged`: the folder made is <name>.partial, with both names free; a run's folder is
// made so and renamed once the run's summary is written, so that a run that was interrupted, or
// failed as a whole, never looks finished.
std::filesystem::path new_folder(const std::filesystem::path& root, const std::string& base,
                                 bool staged = false) {
  std::error_code ec;
  std::filesystem::create_directories(root, ec);
  if (ec) throw InputError::in_file(root.string(), "cannot create the folder: " + ec.message());
  for (int n = 1; n < 10000; ++n) {
    const auto dir = root / (n == 1 ? base : base + "-" + std::to_string(n));
    if (staged && std::filesystem::exists(std::filesystem::symlink_status(dir))) continue;
    const std::filesystem::path made = staged ? partial_of(dir) : dir;
    if (std::filesystem::create_directory(made, ec)) return dir;
    if (ec) throw InputError::in_file(made.string(), "cannot create the folder: " + ec.message());
  }
  throw InputError::in_file(root.string(), "no free folder name for '" + base + "'");
}

std::string slug(const std::string& title) {
  std::string out;
  for (char c : title) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "table" : out;
}

// "  pass  NAME: metric = value bound" (or FAIL), as stdout lists the gates.
std::string verdict_line(const std::string& scenario, const GateResult& g) {
  return (g.passed ? "  pass  " : "  FAIL  ") + scenario + ": " + g.describe() + "\n";
}

nlohmann::json gates_json(const std::vector<GateResult>& gates) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& g : gates) {
    nlohmann::json j = {{"metric", g.metric}, {"passed", g.passed}};
    j["value"] = g.defined ? nlohmann::json(g.value) : nlohmann::json(nullptr);
    if (!g.error.empty()) j["error"] = g.error;
    if (g.min) j["min"] = *g.min;
    if (g.max) j["max"] = *g.max;
    out.push_back(j);
  }
  return out;
}

void write_scenario_outputs(const ScenarioFile& sc, const RunContext& ctx,
                            const std::vector<GateResult>& gates) {
  nlohmann::json metrics = ctx.metrics;
  metrics["gates"] = gates_json(gates);
  metrics["scenario"] = {{"name", sc.name}, {"runner", sc.runner->name()}, {"seed", sc.seed}};
  io::write_file_atomic(ctx.dir / "metrics.json", metrics.dump(2) + "\n");

  for (const auto& t : ctx.tables) {
    t.write_csv(ctx.dir / (slug(t.title()) + ".csv"));
    t.write_markdown(ctx.dir / (slug(t.title()) + ".md"));
  }
  for (const auto& f : ctx.figures) {
    io::write_file_atomic(
        ctx.dir / f.file,
        std::string_view(reinterpret_cast<const char*>(f.png.data()), f.png.size()));
  }
  if (sc.resolved.find_path("outputs.report")->as_bool()) {
    report::HtmlReport html("statebench: " + sc.name);
    const std::string description = sc.resolved.at("description").as_string();
    if (!description.empty()) html.paragraph(description);
    html.paragraph("Runner '" + sc.runner->name() + "' (" + sc.runner->description() + "), seed " +
                   std::to_string(sc.seed) + ".");
    for (const auto& n : ctx.notes) html.paragraph(n);
    std::vector<report::Gate> badges;
    for (const auto& g : gates) {
      badges.push_back({g.metric, g.passed,
                        g.error.empty() ? g.describe().substr(g.metric.size() + 1) : g.error});
    }
    if (!badges.empty()) html.gates(badges);
    for (const auto& t : ctx.tables) html.table(t);
    for (const auto& f : ctx.figures) html.figure(f.png, f.caption);
    html.heading("Resolved scenario");
    html.paragraph("See scenario.resolved.yaml beside this report.");
    html.write(ctx.dir / "report.html");
  }
}

// `run_dir`: the run's final folder; the scenario's folder is made in its .partial.
ScenarioOutcome run_one(const ScenarioFile& sc, const std::filesystem::path& run_dir) {
  ScenarioOutcome outcome;
  outcome.name = sc.name;
  outcome.runner = sc.runner->name();
  const auto start = std::chrono::steady_clock::now();
  spdlog::info("scenario {} ({}): running", sc.name, sc.runner->name());
  try {
    outcome.dir = new_folder(partial_of(run_dir), sc.name);
    io::write_file_atomic(
        outcome.dir / "scenario.resolved.yaml",
        "# resolved from " + sc.path.filename().string() + "\n" + scenario::to_yaml(sc.resolved));
    RunContext ctx{sc.resolved, outcome.dir, RandomStream(sc.seed)};
    sc.runner->run(ctx);
    outcome.gates = evaluate_gates(*sc.resolved.find_path("evaluate.gates"), ctx.metrics);
    // A gate that names no metric is found only now, after the run. Its outputs are whole, so
    // they are kept: a typo in a gate does not cost an experiment. The scenario is still bad
    // input (exit 2); its report and metrics.json carry the error on that gate.
    for (const auto& g : outcome.gates) {
      if (g.error.empty()) continue;
      ctx.notes.push_back("This scenario's gates could not all be evaluated: " + g.error);
      outcome.message += (outcome.message.empty() ? "" : "\n") + g.error;
    }
    write_scenario_outputs(sc, ctx, outcome.gates);
    bool all = true;
    for (const auto& g : outcome.gates) all = all && g.passed;
    outcome.status = all ? "pass" : "FAIL";
    if (!outcome.message.empty()) {
      outcome.status = "error";
      outcome.kept = true;
      spdlog::error("{}", outcome.message);
      spdlog::error("scenario {}: the run finished; its outputs are kept in {}", sc.name,
                    (run_dir / outcome.dir.filename()).string());
    }
  } catch (const InputError& e) {
    // No half-written scenario folder: what failed leaves nothing behind.
    std::error_code ec;
    if (!outcome.dir.empty()) std::filesystem::remove_all(outcome.dir, ec);
    outcome.status = "error";
    outcome.message = e.what();
    spdlog::error("{}", e.what());
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& g : outcome.gates) {
    if (!g.passed && g.error.empty())
      spdlog::warn("scenario {}: gate failed: {}", sc.name, g.describe());
  }
  return outcome;
}

// Text for an XML attribute: escaped as HTML is, and without the control characters that XML 1.0
// allows nowhere, not even as character references (each becomes '?').
std::string xml_text(const std::string& text) {
  std::string out = report::html_escape(text);
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && c != '\t' && c != '\n' && c != '\r') c = '?';
  }
  return out;
}

std::string junit_xml(const std::vector<ScenarioOutcome>& outcomes) {
  std::size_t tests = 0, failures = 0, errors = 0;
  std::string body;
  for (const auto& o : outcomes) {
    std::size_t f = 0;
    std::string cases;
    std::size_t e = 0;
    if (o.status == "error" && !o.kept) {
      ++e;
      cases += "    <testcase classname=\"" + xml_text(o.name) + "\" name=\"run\">\n";
      cases += "      <error message=\"" + xml_text(o.message) + "\"/>\n    </testcase>\n";
    }
    for (const auto& g : o.gates) {
      cases += "    <testcase classname=\"" + xml_text(o.name) + "\" name=\"" + xml_text(g.metric) +
               "\">\n";
      if (!g.error.empty()) {
        ++e;
        cases += "      <error message=\"" + xml_text(g.error) + "\"/>\n";
      } else if (!g.passed) {
        ++f;
        cases += "      <failure message=\"" + xml_text(g.describe()) + "\"/>\n";
      }
      cases += "    </testcase>\n";
    }
    const std::size_t n = o.gates.size() + (o.status == "error" && !o.kept ? 1 : 0);
    tests += n;
    failures += f;
    errors += e;
    char time[32];
    std::snprintf(time, sizeof(time), "%.3f", o.seconds);
    body += "  <testsuite name=\"" + xml_text(o.name) + "\" tests=\"" + std::to_string(n) +
            "\" failures=\"" + std::to_string(f) + "\" errors=\"" + std::to_string(e) +
            "\" time=\"" + time + "\">\n" + cases + "  </testsuite>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"statebench\" tests=\"" +
         std::to_string(tests) + "\" failures=\"" + std::to_string(failures) + "\" errors=\"" +
         std::to_string(errors) + "\">\n" + body + "</testsuites>\n";
}

report::Table summary_table(const std::vector<ScenarioOutcome>& outcomes,
                            const std::filesystem::path& run_dir) {
  report::Table t("Run summary");
  t.add_column("scenario").add_column("runner").add_column("status");
  t.add_column("gates passed").add_column("seconds", report::NumberFormat::kFixed, 2);
  t.add_column("folder");
  for (const auto& o : outcomes) {
    std::size_t passed = 0;
    for (const auto& g : o.gates) passed += g.passed ? 1 : 0;
    t.add_row({o.name, o.runner, o.status,
               std::to_string(passed) + "/" + std::to_string(o.gates.size()), o.seconds,
               o.status == "error" && !o.kept
                   ? std::string("-")
                   : std::filesystem::relative(o.dir, run_dir).string()});
  }
  return t;
}

}  // namespace

int run_scenarios(const RunOptions& options) {
  if (options.scenarios.empty()) throw UsageError("run needs at least one scenario file");
  if (!options.junit.empty()) {
    namespace fs = std::filesystem;
    const fs::path& j = options.junit;
    if (fs::is_directory(j))
      throw UsageError("--junit " + j.string() + " is a folder; name a file");
    if (fs::exists(fs::symlink_status(j)) && !options.force) {  // a link to nothing too
      throw UsageError("--junit " + j.string() +
                       " exists; pass --force to replace it, or choose another path");
    }
    // Its nearest existing parent must be a folder, or the file could only fail after the run.
    for (fs::path p = fs::absolute(j).parent_path(); !p.empty(); p = p.parent_path()) {
      if (fs::exists(p)) {
        if (!fs::is_directory(p)) {
          throw UsageError("--junit " + j.string() + ": " + p.string() + " is not a folder");
        }
        break;
      }
      if (p == p.parent_path()) break;
    }
  }
  // Every file is checked before anything runs or is written.
  std::vector<ScenarioFile> scenarios;
  for (const auto& path : options.scenarios)
    scenarios.push_back(load_scenario(path, options.seed, options.sets));

  const auto run_dir = new_folder(options.out_root, utc_stamp(), true);
  const std::filesystem::path partial = partial_of(run_dir);
  std::vector<ScenarioOutcome> outcomes;
  for (const auto& sc : scenarios) outcomes.push_back(run_one(sc, run_dir));

  const report::Table summary = summary_table(outcomes, partial);
  summary.write_csv(partial / "summary.csv");
  summary.write_markdown(partial / "summary.md");
  const std::string junit = junit_xml(outcomes);
  io::write_file_atomic(partial / "junit.xml", junit);
  std::error_code renamed;
  std::filesystem::rename(partial, run_dir, renamed);
  if (renamed) {
    throw InputError::in_file(partial.string(),
                              "the run finished, but its folder could not be "
                              "renamed to " +
                                  run_dir.string() + ": " + renamed.message());
  }
  for (auto& o : outcomes) {
    if (!o.dir.empty()) o.dir = run_dir / o.dir.filename();
  }

  std::cout << summary.to_markdown() << "\n";
  for (const auto& o : outcomes) {
    for (const auto& g : o.gates) {
      if (!g.error.empty()) {
        std::cout << "  error " << o.name << ": " << g.error << "\n";
      } else {
        std::cout << verdict_line(o.name, g);
      }
    }
    if (o.status == "error" && !o.kept) {
      std::cout << "  error " << o.name << ": " << o.message << "\n";
    }
  }
  std::cout << "run folder: " << run_dir.string() << "\n";
  for (const auto& o : outcomes) {
    if ((o.status != "error" || o.kept) && std::filesystem::exists(o.dir / "report.html")) {
      std::cout << "report: " << (o.dir / "report.html").string() << "\n";
    }
  }
  std::cout.flush();
  // After the results are out: a --junit that cannot be written still leaves them on stdout.
  if (!options.junit.empty()) io::write_file_atomic(options.junit, junit);

  int code = 0;
  for (const auto& o : outcomes) {
    if (o.status == "error") return 2;
    if (o.status == "FAIL") code = 1;
  }
  return code;
}

int eval_gates(const std::filesystem::path& scenario, const std::filesystem::path& metrics_path,
               const std::vector<std::string>& sets) {
  const ScenarioFile sc = load_scenario(scenario, std::nullopt, sets);
  const nlohmann::json metrics = read_json(metrics_path);
  const nlohmann::json* runner = find_metric(metrics, "scenario.runner");
  if (!metrics.is_object() || !runner || !runner->is_string()) {
    throw InputError::in_file(metrics_path.string(),
                              "has no \"scenario\": {\"runner\": ...}; expected the "
                              "metrics.json of a statebench run");
  }
  if (runner->get<std::string>() != sc.runner->name()) {
    throw InputError::in_file(metrics_path.string(),
                              "is of a run of runner '" + runner->get<std::string>() + "', " +
                                  scenario.string() + " of runner '" + sc.runner->name() + "'");
  }
  const nlohmann::json* name = find_metric(metrics, "scenario.name");
  if (name && name->is_string() && name->get<std::string>() != sc.name) {
    spdlog::warn("{} is of scenario '{}', {} is '{}'", metrics_path.string(),
                 name->get<std::string>(), scenario.string(), sc.name);
  }
  // The gates see what a run's gates see: its metrics, without the "scenario" and "gates" blocks
  // that `run` adds to metrics.json after evaluating them.
  nlohmann::json measured = metrics;
  measured.erase("scenario");
  measured.erase("gates");
  const auto gates = evaluate_gates(*sc.resolved.find_path("evaluate.gates"), measured);
  int code = 0;
  for (const auto& g : gates) {
    if (!g.error.empty()) {
      std::cerr << "statebench: error: " << g.error << "\n";
      code = 2;
    } else {
      std::cout << verdict_line(sc.name, g);
      if (!g.passed && code == 0) code = 1;
    }
  }
  if (gates.empty()) std::cout << sc.name << ": no gates\n";
  return code;
}

}  // namespace sb::tools
