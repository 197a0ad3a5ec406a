// docs/scaling.md's Slurm array script and Kubernetes Indexed Job run here: the script once per
// array index, the Job's container command once per completion index, each with the variables
// its scheduler sets; the merged shards must equal an unsharded run byte for byte.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "core/io/atomic_file.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

struct Block {
  std::string language;
  std::string text;
};

// The fenced code blocks of a Markdown file.
std::vector<Block> code_blocks(const fs::path& markdown) {
  std::istringstream in(io::read_file(markdown));
  std::vector<Block> blocks;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) {
      if (inside) {
        inside = false;
      } else {
        inside = true;
        blocks.push_back({line.substr(3), ""});
      }
    } else if (inside) {
      blocks.back().text += line + "\n";
    }
  }
  return blocks;
}

const Block& block_with(const std::vector<Block>& blocks, const std::string& language,
                        const std::string& needle) {
  for (const Block& b : blocks) {
    if (b.language == language && b.text.find(needle) != std::string::npos) return b;
  }
  ADD_FAILURE() << "docs/scaling.md has no " << language << " block with " << needle;
  static const Block none;
  return none;
}

class ToolsScalingDocs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir("scaling-docs");
    blocks_ = code_blocks(test::source_dir() / "docs" / "scaling.md");
    const auto base = test::source_dir() / "scenarios" / "ci" / "lidar_hdl32e_campus.yaml";
    scenario_ = dir_ / "small.yaml";
    std::ofstream(scenario_) << "include: " << base.string()
                             << "\nlidar:\n  sweeps: 6\n  options:\n    firing_stride: 4\n";
    // The commands call `statebench` from PATH, as on a cluster node.
    path_ = "PATH=" + q(test::statebench_exe().parent_path()) + ":\"$PATH\"";
  }

  // Merges DATA/shard-* with the page's merge command and compares it with an unsharded run.
  void expect_merge_equals_unsharded(const fs::path& data) {
    const fs::path merge = dir_ / "merge.sh";
    std::ofstream(merge) << block_with(blocks_, "bash", "statebench merge").text;
    const auto m = test::run_command("cd " + q(dir_) + " && env " + path_ + " DATA=" + q(data) +
                                     " bash " + q(merge));
    ASSERT_EQ(m.exit_code, 0) << m.err;
    const fs::path full = dir_ / "unsharded";
    if (!fs::exists(full)) {
      const auto g = test::run_command("'" + test::statebench_exe().string() + "' generate " +
                                       q(scenario_) + " --out " + q(full));
      ASSERT_EQ(g.exit_code, 0) << g.err;
    }
    EXPECT_TRUE(test::file_tree(data / "merged") == test::file_tree(full))
        << data << "/merged differs";
  }

  fs::path dir_, scenario_;
  std::string path_;
  std::vector<Block> blocks_;
};

TEST_F(ToolsScalingDocs, TheSlurmArrayScriptMakesShardsThatMergeToTheUnshardedRun) {
  const Block& script = block_with(blocks_, "bash", "#SBATCH --array=");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(script.text, m, std::regex(R"(#SBATCH --array=0-(\d+))")));
  const int tasks = std::stoi(m[1]) + 1;
  EXPECT_EQ(tasks, 4);
  const fs::path sbatch = dir_ / "generate.sbatch";
  std::ofstream(sbatch) << script.text;
  const fs::path data = dir_ / "slurm";
  for (int i = 0; i < tasks; ++i) {
    const auto r =
        test::run_command("cd " + q(dir_) + " && env -u JOB_COMPLETION_INDEX " + path_ +
                          " SLURM_ARRAY_TASK_ID=" + std::to_string(i) +
                          " SLURM_ARRAY_TASK_COUNT=" + std::to_string(tasks) +
                          " SCENARIO=" + q(scenario_) + " DATA=" + q(data) + " bash " + q(sbatch));
    ASSERT_EQ(r.exit_code, 0) << "task " << i << ": " << r.err;
    EXPECT_NE(r.out.find("shard " + std::to_string(i) + " of 4"), std::string::npos) << r.out;
  }
  // A requeued task passes --resume and finds its shard whole.
  const auto again =
      test::run_command("cd " + q(dir_) + " && env -u JOB_COMPLETION_INDEX " + path_ +
                        " SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=4 SCENARIO=" + q(scenario_) +
                        " DATA=" + q(data) + " bash " + q(sbatch));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("nothing to make"), std::string::npos) << again.out;
  expect_merge_equals_unsharded(data);
}

TEST_F(ToolsScalingDocs, TheKubernetesIndexedJobMakesShardsThatMergeToTheUnshardedRun) {
  const YAML::Node job = YAML::Load(block_with(blocks_, "yaml", "kind: Job").text);
  EXPECT_EQ(job["apiVersion"].as<std::string>(), "batch/v1");
  EXPECT_EQ(job["kind"].as<std::string>(), "Job");
  const YAML::Node spec = job["spec"];
  EXPECT_EQ(spec["completionMode"].as<std::string>(), "Indexed");
  const int completions = spec["completions"].as<int>();
  EXPECT_EQ(completions, 4);
  const YAML::Node container = spec["template"]["spec"]["containers"][0];
  const auto command = container["command"].as<std::vector<std::string>>();
  ASSERT_EQ(command, (std::vector<std::string>{"sh", "-c"}));
  const auto args = container["args"].as<std::vector<std::string>>();
  ASSERT_EQ(args.size(), 1u);
  std::map<std::string, std::string> env;
  for (const auto& e : container["env"])
    env[e["name"].as<std::string>()] = e["value"].as<std::string>();
  ASSERT_TRUE(env.count("SCENARIO") && env.count("DATA"));
  // The pod's variables, with the scenario and the volume pointed at this test's files.
  const fs::path data = dir_ / "k8s";
  env["SCENARIO"] = scenario_.string();
  env["DATA"] = data.string();
  std::string vars;
  for (const auto& [k, v] : env) vars += " " + k + "=" + q(v);
  const fs::path script = dir_ / "pod.sh";
  std::ofstream(script) << args[0] << "\n";
  for (int i = 0; i < completions; ++i) {
    const auto r = test::run_command("cd " + q(dir_) + " && env -u SLURM_ARRAY_TASK_ID " + path_ +
                                     " JOB_COMPLETION_INDEX=" + std::to_string(i) + vars + " " +
                                     command[0] + " " + q(script));
    ASSERT_EQ(r.exit_code, 0) << "index " << i << ": " << r.err;
    EXPECT_NE(r.out.find("shard " + std::to_string(i) + " of 4"), std::string::npos) << r.out;
  }
  expect_merge_equals_unsharded(data);
}

}  // namespace
}  // namespace sb
