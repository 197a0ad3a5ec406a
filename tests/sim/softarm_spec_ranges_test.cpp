// Every number of the arm's spec files at either end of the range its schema allows, one at a
// time: the arm builds in MuJoCo, settles, and runs through an inflation of its base with finite
// states and pressures within the relief, or the loader rejects the value with an InputError.
// Only the values that contradict another file's are rejected; which ones is asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/io/parse_util.hpp"
#include "core/scenario/schema.hpp"
#include "sim/softarm/arm_simulator.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

// (key, min, max, integer) of every bounded number of a schema, sections included.
struct Bounded {
  std::string key;
  double min, max;
  bool integer;
};

void bounded_keys(const scenario::Section& section, std::vector<Bounded>& out) {
  for (const scenario::Key& k : section.keys()) {
    if (k.type == scenario::KeyType::Section && k.section) bounded_keys(*k.section, out);
    const bool number = k.type == scenario::KeyType::Float || k.type == scenario::KeyType::Int;
    if (number && std::isfinite(k.min) && std::isfinite(k.max))
      out.push_back({k.name, k.min, k.max, k.type == scenario::KeyType::Int});
  }
}

std::string text_of(double v, bool integer) {
  return integer ? std::to_string(static_cast<long long>(v)) : io::detail::to_text(v);
}

// The outcome of the arm 80-65-50 built from models/arms with `key` of `file` set to `value`:
// "ok", or "rejected: <message>"; a failure of any other kind fails the test.
std::string outcome(const std::string& file, const std::string& key, const std::string& value) {
  const auto dir = test::copy_of_arm_specs("softarm-spec-ranges");
  const auto path = dir / "arms" / file;
  // The first line "<indent>key: value": the value up to a space or a comment goes.
  std::istringstream lines(read_text(path));
  std::string text, line;
  bool found = false;
  while (std::getline(lines, line)) {
    const std::size_t start = line.find_first_not_of(' ');
    if (!found && start != std::string::npos &&
        line.compare(start, key.size() + 1, key + ":") == 0) {
      const std::size_t v = line.find_first_not_of(' ', start + key.size() + 1);
      const std::size_t end = line.find_first_of(" #", v);
      line = line.substr(0, v) + value + (end == std::string::npos ? "" : line.substr(end));
      found = true;
    }
    text += line + "\n";
  }
  if (!found) return "absent";
  std::ofstream(path, std::ios::trunc) << text;
  try {
    const ArmSpec spec = load_arm_spec(dir, "80-65-50", "test");
    ArmSimulator sim(spec, ArmSimOptions{}, RandomStream(5));
    std::vector<ValveCommand> v(static_cast<std::size_t>(sim.actuator_count()),
                                ValveCommand::kVent);
    v[0] = ValveCommand::kInflate;
    sim.set_valves(v);
    sim.advance(0.3);
    for (const double k : sim.true_curvature_per_m()) {
      EXPECT_TRUE(std::isfinite(k)) << file << " " << key << " " << value;
    }
    for (const double p : sim.true_pressure_psi()) {
      EXPECT_TRUE(p >= 0.0 && p <= spec.pneumatics.relief_full_psi + 1e-6)
          << file << " " << key << " " << value << ": " << p << " psi";
    }
    EXPECT_TRUE(sim.tip_position_m().allFinite()) << file << " " << key << " " << value;
  } catch (const InputError& e) {
    return std::string("rejected: ") + e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << " " << key << " = " << value << ": " << e.what();
    return "failed";
  }
  return "ok";
}

TEST(SoftarmSpecRanges, EveryValueAtEitherEndOfItsRangeBuildsAnArmOrIsRejectedByName) {
  const std::vector<std::pair<std::string, std::string>> files = {{"arm.yaml", "arm"},
                                                                  {"actuator.yaml", "actuator"},
                                                                  {"segment_80mm.yaml", "segment"},
                                                                  {"segment_50mm.yaml", "segment"},
                                                                  {"pneumatics.yaml", "pneumatics"},
                                                                  {"mocap.yaml", "mocap"}};
  std::set<std::string> rejected;
  int built = 0;
  for (const auto& [file, kind] : files) {
    std::vector<Bounded> keys;
    bounded_keys(arm_spec_schema(kind), keys);
    for (const Bounded& k : keys) {
      for (const double v : {k.min, k.max}) {
        const std::string value = text_of(v, k.integer);
        const std::string r = outcome(file, k.key, value);
        if (r == "absent") continue;
        if (r == "ok") {
          ++built;
        } else if (r.rfind("rejected: ", 0) == 0) {
          rejected.insert(file + ":" + k.key + "=" + value);
          // Named where the value is written, or where the configuration names the width.
          EXPECT_TRUE(r.find(file + ":") != std::string::npos ||
                      r.rfind("rejected: test: arm configuration '80-65-50'", 0) == 0)
              << r;
        }
      }
    }
  }
  const std::set<std::string> expected = {
      // The tube's bore wider than its sleeve; the sleeve narrower than the bore.
      "actuator.yaml:inner_diameter_m=0.1",
      "actuator.yaml:inflated_diameter_m=1e-04",
      // A relief above the actuator's limit.
      "actuator.yaml:max_psi=0.1",
      "pneumatics.yaml:full_psi=100",
      // The relief's full opening at or below its crack.
      "pneumatics.yaml:crack_psi=100",
      "pneumatics.yaml:full_psi=0.1",
      // A width the configuration does not name; plate counts that differ from the others'.
      "segment_80mm.yaml:width_mm=5",
      "segment_80mm.yaml:width_mm=500",
      "segment_50mm.yaml:width_mm=5",
      "segment_50mm.yaml:width_mm=500",
      "segment_80mm.yaml:count=3",
      "segment_80mm.yaml:count=50",
      "segment_50mm.yaml:count=3",
      "segment_50mm.yaml:count=50",
      // A segment as long as its actuators, no longer or shorter.
      "actuator.yaml:length_m=0.01",
      "actuator.yaml:length_m=2",
      "segment_80mm.yaml:length_m=0.01",
      "segment_80mm.yaml:length_m=2",
      "segment_50mm.yaml:length_m=0.01",
      "segment_50mm.yaml:length_m=2",
      // Markers that are lost and never come back.
      "mocap.yaml:recover_probability=0",
  };
  EXPECT_EQ(rejected, expected);
  EXPECT_GE(built, 70);
  std::printf("%d arms built, %zu values rejected\n", built, rejected.size());
}

}  // namespace
}  // namespace sb::sim
