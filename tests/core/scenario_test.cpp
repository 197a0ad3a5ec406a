#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "core/scenario/loader.hpp"
#include "core/scenario/schema.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::scenario {
namespace {

Section test_schema() {
  Section s;
  s.add_required_string("name", "scenario name");
  s.add_int("seed", 0, "root seed").range(0, 1000);
  s.add_float("max_range_m", 100.0, "m", "farthest return").range(0.1, 1000.0);
  s.add_choice("format", {"kitti", "tum"}, "kitti", "trajectory format");
  s.add_bool("figures", true, "write figures");
  s.add_vector3("up_axis", 0, 0, 1, "", "up direction");
  s.add_path("poses", "", "pose file");
  Section& eval = s.add_section("evaluate", "metrics");
  eval.add_int("rpe_step_frames", 1, "frame step").range(1, 100);
  Section& gate = eval.add_list("gates", "pass/fail rules");
  gate.add_required_string("metric", "dotted metric name");
  gate.add_float("max", 1e300, "", "upper bound");
  return s;
}

std::string write(const std::filesystem::path& dir, const std::string& name,
                  const std::string& text) {
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// The message of the InputError that loading and validating `text` raises.
std::string error_of(const std::string& text) {
  const auto dir = test::scratch_dir("scenario-error");
  const std::string file = write(dir, "s.yaml", text);
  try {
    validate(read_document(file).root, test_schema());
  } catch (const InputError& e) {
    const std::string msg = e.what();
    // Strip the folder so that messages compare equal on any machine.
    return msg.substr(msg.find("s.yaml"));
  }
  return "no error";
}

TEST(ScenarioSchema, FillsDefaultsAndKeepsGivenValues) {
  const auto dir = test::scratch_dir("scenario-defaults");
  const auto file = write(dir, "s.yaml",
                          "name: demo\nseed: 7\nevaluate:\n  gates:\n"
                          "    - metric: ate.rmse_m\n      max: 0.5\n");
  const Value v = validate(read_document(file).root, test_schema());
  EXPECT_EQ(v.at("name").as_string(), "demo");
  EXPECT_EQ(v.at("seed").as_int(), 7);
  EXPECT_DOUBLE_EQ(v.at("max_range_m").as_double(), 100.0);
  EXPECT_EQ(v.at("format").as_string(), "kitti");
  EXPECT_TRUE(v.at("figures").as_bool());
  EXPECT_EQ(v.at("up_axis").as_vector3(), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(v.find_path("evaluate.rpe_step_frames")->as_int(), 1);
  const auto& gates = v.find_path("evaluate.gates")->items();
  ASSERT_EQ(gates.size(), 1u);
  EXPECT_DOUBLE_EQ(gates[0].at("max").as_double(), 0.5);
  EXPECT_EQ(gates[0].at("metric").origin().line, 5u);
}

TEST(ScenarioSchema, UnknownKeyNamesLineColumnAndNearestKey) {
  EXPECT_EQ(error_of("name: x\nseeed: 3\n"),
            "s.yaml:2:1: unknown key 'seeed' in the top level; did you mean 'seed'?");
  EXPECT_EQ(error_of("name: x\nevaluate:\n  rpe_step_frame: 2\n"),
            "s.yaml:3:3: unknown key 'rpe_step_frame' in 'evaluate'; did you mean "
            "'rpe_step_frames'?");
}

TEST(ScenarioSchema, UnknownKeyWithNothingCloseListsValidKeys) {
  const std::string msg = error_of("name: x\nzzzzzzzz: 1\n");
  EXPECT_NE(msg.find("s.yaml:2:1: unknown key 'zzzzzzzz'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("valid keys: name, seed, max_range_m"), std::string::npos) << msg;
}

TEST(ScenarioSchema, WrongTypesAreErrors) {
  EXPECT_EQ(error_of("name: x\nseed: abc\n"), "s.yaml:2:7: 'seed' must be an integer, got 'abc'");
  EXPECT_EQ(error_of("name: x\nmax_range_m: [1, 2]\n"),
            "s.yaml:2:14: 'max_range_m' must be a number, got a list");
  EXPECT_EQ(error_of("name: x\nfigures: maybe\n"),
            "s.yaml:2:10: 'figures' must be true or false, got 'maybe'");
  EXPECT_EQ(error_of("name: x\nup_axis: [0, 1]\n"),
            "s.yaml:2:10: 'up_axis' must be a list of 3 numbers, got 2");
  EXPECT_EQ(error_of("name: x\nevaluate: 3\n"), "s.yaml:2:11: 'evaluate' must be a map of keys");
}

TEST(ScenarioSchema, OutOfRangeNamesValueAndLimits) {
  EXPECT_EQ(error_of("name: x\nmax_range_m: 1500\n"),
            "s.yaml:2:14: 'max_range_m' = 1500 is out of range [0.1, 1000]");
  EXPECT_EQ(error_of("name: x\nevaluate:\n  rpe_step_frames: 0\n"),
            "s.yaml:3:20: 'evaluate.rpe_step_frames' = 0 is out of range [1, 100]");
}

TEST(ScenarioSchema, ChoiceSuggestsNearest) {
  EXPECT_EQ(error_of("name: x\nformat: kiti\n"),
            "s.yaml:2:9: 'format' must be one of kitti, tum; got 'kiti' (did you mean 'kitti'?)");
}

TEST(ScenarioSchema, MissingRequiredKey) {
  EXPECT_EQ(error_of("seed: 1\n"),
            "s.yaml:1:1: missing required key 'name' in the top level (scenario name)");
  EXPECT_EQ(error_of("name: x\nevaluate:\n  gates:\n    - max: 1\n"),
            "s.yaml:4:7: missing required key 'metric' in 'evaluate.gates[0]' (dotted metric "
            "name)");
}

TEST(ScenarioSchema, YamlSyntaxErrorNamesLine) {
  const std::string msg = error_of("name: x\nseed: [1, 2\n");
  EXPECT_EQ(msg.rfind("s.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find("s.yaml:3:"), std::string::npos) << msg;
}

TEST(ScenarioSchema, AnAliasInsideItsOwnNodeIsAnErrorNotAStackOverflow) {
  // The anchor names the sequence that holds its alias: a cycle in yaml-cpp's node graph.
  const std::string msg = error_of("name: x\nloop: &x\n  - *x\n");
  EXPECT_EQ(msg.rfind("s.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find("nest deeper than 100 levels"), std::string::npos) << msg;
  // Deep but finite nesting below the limit still reads.
  std::string deep = "name: x\nextra: ";
  for (int i = 0; i < 90; ++i) deep += "[";
  for (int i = 0; i < 90; ++i) deep += "]";
  const auto dir = test::scratch_dir("scenario-deep");
  EXPECT_NO_THROW(read_document(write(dir, "d.yaml", deep + "\n")));
}

TEST(ScenarioSchema, DuplicateKeyIsAnError) {
  EXPECT_EQ(error_of("name: x\nseed: 1\nseed: 2\n"), "s.yaml:3:1: duplicate key 'seed'");
}

TEST(ScenarioSchema, UnitSuffixIsEnforcedOnTheSchema) {
  Section s;
  EXPECT_THROW(s.add_float("max_range", 1.0, "m", "no suffix"), std::logic_error);
  EXPECT_NO_THROW(s.add_float("max_range_m", 1.0, "m", "suffix"));
  EXPECT_THROW(s.add_float("max_range_m", 1.0, "m", "twice"), std::logic_error);
}

TEST(ScenarioLoader, IncludesMergeInOrderAndFileOverrides) {
  const auto dir = test::scratch_dir("scenario-include");
  std::filesystem::create_directories(dir / "common");
  write(dir / "common", "base.yaml", "seed: 3\nmax_range_m: 50\nevaluate:\n  rpe_step_frames: 5\n");
  write(dir / "common", "more.yaml", "include: base.yaml\nmax_range_m: 60\nposes: p.txt\n");
  const auto top = write(dir, "top.yaml", "include: [common/more.yaml]\nname: top\nseed: 9\n");
  const Document doc = read_document(top);
  EXPECT_EQ(doc.files.size(), 3u);
  const Value v = validate(doc.root, test_schema());
  EXPECT_EQ(v.at("seed").as_int(), 9);
  EXPECT_DOUBLE_EQ(v.at("max_range_m").as_double(), 60.0);
  EXPECT_EQ(v.find_path("evaluate.rpe_step_frames")->as_int(), 5);
  // A path is relative to the file that names it, not to the including file.
  EXPECT_EQ(std::filesystem::path(v.at("poses").as_string()),
            (dir / "common" / "p.txt").lexically_normal());
  EXPECT_FALSE(v.has("include"));
}

TEST(ScenarioLoader, OverridesAddReplaceAndMergeKeys) {
  const auto dir = test::scratch_dir("scenario-override");
  const auto file =
      write(dir, "s.yaml", "name: s\nposes: p.txt\nevaluate:\n  gates:\n    - {metric: ate}\n");
  Document doc = read_document(file);
  apply_override(doc.root, "seed=7");                         // a new top-level key
  apply_override(doc.root, "evaluate={rpe_step_frames: 4}");  // merges: gates stay
  apply_override(doc.root, "poses=q.txt");                    // replaces
  apply_override(doc.root, "max_range_m=20");
  apply_override(doc.root, "max_range_m=30");  // the last one counts
  const Value v = validate(doc.root, test_schema());
  EXPECT_EQ(v.at("seed").as_int(), 7);
  EXPECT_DOUBLE_EQ(v.at("max_range_m").as_double(), 30.0);
  EXPECT_EQ(v.find_path("evaluate.rpe_step_frames")->as_int(), 4);
  EXPECT_EQ(v.find_path("evaluate.gates")->items().size(), 1u);
  // A path given on the command line is relative to the working folder, not to the file.
  EXPECT_EQ(std::filesystem::path(v.at("poses").as_string()),
            (std::filesystem::current_path() / "q.txt").lexically_normal());
  // A missing section is added; the schema then checks what it holds, naming the --set.
  Document other = read_document(file);
  apply_override(other.root, "evaluate.rpe_step_frames=400");
  try {
    validate(other.root, test_schema());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set evaluate.rpe_step_frames:1:1: ", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(apply_override(other.root, "name.first=1"), InputError);
  EXPECT_THROW(apply_override(other.root, "seed"), InputError);
  EXPECT_THROW(apply_override(other.root, ".seed=1"), InputError);
  EXPECT_THROW(apply_override(other.root, "seed=  "), InputError);
  EXPECT_THROW(apply_override(other.root, "include=s.yaml"), InputError);
  EXPECT_THROW(apply_override(other.root, "seed=[1"), InputError);
}

TEST(ScenarioLoader, ErrorInIncludedFileNamesThatFile) {
  const auto dir = test::scratch_dir("scenario-include-error");
  write(dir, "base.yaml", "seed: 1\nmax_rnge_m: 50\n");
  const auto top = write(dir, "top.yaml", "include: base.yaml\nname: top\n");
  try {
    validate(read_document(top).root, test_schema());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("base.yaml:2:1: unknown key 'max_rnge_m'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean 'max_range_m'"), std::string::npos) << msg;
  }
}

TEST(ScenarioLoader, IncludeCycleAndMissingIncludeAreErrors) {
  const auto dir = test::scratch_dir("scenario-cycle");
  write(dir, "a.yaml", "include: b.yaml\nname: a\n");
  write(dir, "b.yaml", "include: a.yaml\n");
  EXPECT_THROW(read_document(dir / "a.yaml"), InputError);
  write(dir, "c.yaml", "include: nothere.yaml\n");
  try {
    read_document(dir / "c.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml:1:10: included file 'nothere.yaml' does not "
                                         "exist"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScenarioValue, ResolvedYamlRoundTrips) {
  const auto dir = test::scratch_dir("scenario-roundtrip");
  const auto file = write(dir, "s.yaml", "name: demo\nup_axis: [0, -1, 0]\n");
  const Value v = validate(read_document(file).root, test_schema());
  const std::string text = to_yaml(v);
  const Value again = validate(parse_yaml(text, "resolved.yaml"), test_schema());
  EXPECT_EQ(to_yaml(again), text);
  EXPECT_EQ(again.at("up_axis").as_vector3(), Eigen::Vector3d(0, -1, 0));
}

TEST(ScenarioSchema, NearestUsesEditDistance) {
  EXPECT_EQ(nearest("sede", {"seed", "name"}), "seed");
  EXPECT_EQ(nearest("qqqqq", {"seed", "name"}), "");
}

}  // namespace
}  // namespace sb::scenario

namespace sb::scenario {
namespace {

TEST(ScenarioSchema, StringListChecksEveryName) {
  Section s;
  s.add_string_list("methods", {"plane-icp"}, {"plane-icp", "point-icp", "dae+plane-icp"},
                    "methods");
  const Value ok = validate(parse_yaml("methods: [point-icp, dae+plane-icp]\n", "l.yaml"), s);
  ASSERT_EQ(ok.at("methods").items().size(), 2u);
  EXPECT_EQ(ok.at("methods").items()[1].text(), "dae+plane-icp");
  EXPECT_EQ(validate(parse_yaml("{}", "l.yaml"), s).at("methods").items()[0].text(), "plane-icp");
  try {
    validate(parse_yaml("methods: [point-icp, dea+plane-icp]\n", "l.yaml"), s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "l.yaml:1:22: 'methods' holds 'dea+plane-icp'; each must be one of plane-icp, "
                 "point-icp, dae+plane-icp (did you mean 'dae+plane-icp'?)");
  }
  EXPECT_THROW(validate(parse_yaml("methods: plane-icp\n", "l.yaml"), s), InputError);
}

TEST(ScenarioYaml, ASecondDocumentIsRefusedAndAnEmptyOneIsNot) {
  EXPECT_EQ(error_of("name: a\n---\nseed: 99\n").substr(0, 36),
            "s.yaml:3:1: a second YAML document: ");
  // A '---' with nothing after it is no second document.
  EXPECT_EQ(parse_yaml("name: a\n---\n", "trailing.yaml").at("name").text(), "a");
}

}  // namespace
}  // namespace sb::scenario
