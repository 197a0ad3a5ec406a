// Fuzz target: scenario files (core/scenario). The input is a scenario YAML file that may include
// a fixed base.yaml beside it; it is read with read_document (include merging) and validated
// against a schema holding every key type of core/scenario/schema.hpp, as tools/run/
// scenario_file.cpp does with a runner's schema. The resolved document must then survive
// to_yaml -> parse_yaml (a failure there is a bug, not bad input, and aborts). An input whose first
// line is "#set KEY=VALUE" (a YAML comment) also has that override applied to the document before
// validation, as `statebench run --set` does (scenario::apply_override).
#include "core/scenario/loader.hpp"
#include "core/scenario/schema.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

sb::scenario::Section make_schema() {
  sb::scenario::Section top("fuzzed scenario");
  top.add_required_string("name", "name");
  top.add_string("description", "", "text");
  top.add_int("seed", 0, "root seed").range(0, 9.2e18);
  top.add_bool("enabled", true, "a flag");
  top.add_choice("runner", {"lidar", "softarm", "sonar"}, "lidar", "domain");
  top.add_float("max_range_m", 100.0, "m", "farthest return").range(0.1, 1000.0);
  top.add_optional_float("rate_hz", "hz", "optional rate");
  top.add_path("data", "", "a file");
  top.add_float_list("pressures_psi", {0.0, 6.0}, "psi", "pressures").range(0.0, 12.0);
  top.add_string_list("metrics", {"ate"}, {"ate", "rpe", "drift"}, "metric names");
  top.add_vector3("origin_m", 0.0, 0.0, 0.0, "m", "a point");
  sb::scenario::Section& sensor = top.add_section("sensor", "a nested section");
  sensor.add_int("beams", 32, "beam count").range(1, 512);
  sensor.add_float("fov_deg", 120.0, "deg", "sector").range(1.0, 360.0);
  top.add_section("extra", "an optional section", true).add_bool("on", false, "a flag");
  sb::scenario::Section& gate = top.add_list("gates", "a list of maps");
  gate.add_required_string("metric", "metric");
  gate.add_optional_float("min", "", "lower bound");
  gate.add_optional_float("max", "", "upper bound");
  return top;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sb::scenario::Section schema = make_schema();
  static const bool base_written = [] {
    static const char kBase[] = "seed: 7\nsensor:\n  beams: 64\ngates:\n  - metric: ate\n";
    sb::fuzz::write_bytes(sb::fuzz::scratch_dir() / "base.yaml",
                          reinterpret_cast<const std::uint8_t*>(kBase), sizeof kBase - 1);
    return true;
  }();
  (void)base_written;
  const auto path = sb::fuzz::input_file(data, size, "scenario.yaml");
  sb::scenario::Value resolved;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const bool has_set = text.rfind("#set ", 0) == 0;
  std::vector<std::string> named{path.filename().string()};
  if (has_set) named.emplace_back("--set ");
  const bool ok = sb::fuzz::expect_input_error(named, [&] {
    sb::scenario::Document doc = sb::scenario::read_document(path);
    if (has_set) sb::scenario::apply_override(doc.root, text.substr(5, text.find('\n') - 5));
    resolved = sb::scenario::validate(doc.root, schema);
  });
  if (!ok) return 0;
  try {
    (void)sb::scenario::parse_yaml(sb::scenario::to_yaml(resolved), "resolved.yaml");
  } catch (const std::exception& e) {
    sb::fuzz::fail("resolved scenario does not read back", e.what());
  }
  return 0;
}
