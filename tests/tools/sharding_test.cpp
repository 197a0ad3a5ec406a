// Generation at scale and under faults: shards merged into the unsharded bytes, a run killed
// with SIGKILL and resumed, a flipped byte found and made again, and the bad inputs of both
// commands.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/io/atomic_file.hpp"
#include "core/random/stream.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path lidar_scenario(const fs::path& dir, int sweeps, int firing_stride) {
  const auto base = test::source_dir() / "scenarios" / "ci" / "lidar_hdl32e_campus.yaml";
  const fs::path p = dir / ("lidar_" + std::to_string(sweeps) + ".yaml");
  std::ofstream(p) << "include: " << base.string() << "\nlidar:\n  sweeps: " << sweeps
                   << "\n  options:\n    firing_stride: " << firing_stride << "\n";
  return p;
}

fs::path arm_scenario(const fs::path& dir) {
  const fs::path p = dir / "arm.yaml";
  std::ofstream(p) << R"(name: shard-arm
runner: softarm
seed: 3
softarm:
  experiment: classification
  configurations: [80-65-50, 80-50-35]
  classification:
    recorded_sweeps: 2
    validation_sweeps: 1
  load_model:
    training_sweeps: 1
  simulation:
    links_per_segment: 4
    mocap_rate_hz: 30
)";
  return p;
}

fs::path sonar_scenario(const fs::path& dir, int seed = 5) {
  const fs::path p = dir / ("sonar_" + std::to_string(seed) + ".yaml");
  std::ofstream(p) << "name: shard-sonar\nrunner: sonar\nseed: " << seed << R"(
sonar:
  duration_s: 2
  ping_rate_hz: 5
  range_bins: 300
  render:
    rays_in_elevation: 32
  scorer:
    passes: 2
    validation_passes: 1
    pass_duration_s: 3
  underwater:
    kind: pool
  path:
    kind: orbit
    depth_m: 1.6
    orbit:
      radius_m: 4.5
)";
  return p;
}

// The first difference between two dataset folders, or "" when they hold the same bytes.
std::string difference(const fs::path& a, const fs::path& b) {
  const auto ta = test::file_tree(a), tb = test::file_tree(b);
  for (const auto& [path, bytes] : ta) {
    const auto it = tb.find(path);
    if (it == tb.end()) return path + " only in " + a.string();
    if (it->second != bytes) return path + " differs";
  }
  for (const auto& [path, bytes] : tb) {
    if (!ta.count(path)) return path + " only in " + b.string();
  }
  return "";
}

nlohmann::json manifest(const fs::path& dataset) {
  return nlohmann::json::parse(io::read_file(dataset / "manifest.json"));
}

void flip_byte(const fs::path& file, std::size_t offset) {
  std::string bytes = io::read_file(file);
  ASSERT_LT(offset, bytes.size());
  bytes[offset] = static_cast<char>(bytes[offset] ^ 0x5A);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

// Shards made with every way of giving the index, merged out of order, equal the unsharded run.
void expect_shards_merge_to_unsharded(const fs::path& dir, const fs::path& scenario) {
  const auto full =
      test::run_command(exe() + " generate " + q(scenario) + " --out " + q(dir / "full"));
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const std::vector<std::string> index_by = {"--shard-index 0", "--shard-index 1",
                                             "SLURM_ARRAY_TASK_ID=2", "JOB_COMPLETION_INDEX=3"};
  std::string shards;
  for (int i = 3; i >= 0; --i) {
    const std::string& how = index_by[static_cast<std::size_t>(i)];
    const bool env = how.find('=') != std::string::npos;
    const fs::path out = dir / ("shard" + std::to_string(i));
    const auto r = test::run_command((env ? "env " + how + " " : std::string()) + exe() +
                                     " generate " + q(scenario) + " --out " + q(out) +
                                     " --shard-count 4" + (env ? "" : " " + how));
    ASSERT_EQ(r.exit_code, 0) << how << ": " << r.err;
    EXPECT_NE(r.out.find("shard " + std::to_string(i) + " of 4"), std::string::npos) << r.out;
    EXPECT_EQ(manifest(out)["shard"]["index"], i);
    shards += " " + q(out);
  }
  const auto merged = test::run_command(exe() + " merge" + shards + " --out " + q(dir / "merged"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_NE(merged.out.find("merged 4 shards"), std::string::npos) << merged.out;
  EXPECT_EQ(difference(dir / "full", dir / "merged"), "");
  EXPECT_FALSE(manifest(dir / "merged").contains("shard"));
}

TEST(ToolsSharding, FourLidarShardsMergeToTheUnshardedBytes) {
  const fs::path dir = test::scratch_dir("shard-lidar");
  expect_shards_merge_to_unsharded(dir, lidar_scenario(dir, 6, 4));
  // Six sweeps in four shards: blocks of 2, 2, 1, 1.
  EXPECT_EQ(manifest(dir / "shard1")["shard"]["first"], 2);
  EXPECT_EQ(manifest(dir / "shard1")["shard"]["last"], 4);
  EXPECT_EQ(manifest(dir / "merged")["points"], manifest(dir / "full")["points"]);
}

TEST(ToolsSharding, FourArmShardsMergeToTheUnshardedBytes) {
  const fs::path dir = test::scratch_dir("shard-arm");
  expect_shards_merge_to_unsharded(dir, arm_scenario(dir));
}

TEST(ToolsSharding, FourSonarShardsMergeToTheUnshardedBytes) {
  const fs::path dir = test::scratch_dir("shard-sonar");
  expect_shards_merge_to_unsharded(dir, sonar_scenario(dir));
}

// More shards than units, as a job array sized for a larger dataset makes: the shards past the
// units are made empty (the shared files and a manifest) with one warning each, even under -q, and
// exit 0; merge takes them and gives the unsharded bytes.
TEST(ToolsSharding, ShardsBeyondTheUnitsWarnAndMergeToTheUnshardedBytes) {
  const fs::path dir = test::scratch_dir("shard-empty");
  const fs::path sc = lidar_scenario(dir, 3, 4);
  const auto full =
      test::run_command(exe() + " -q generate " + q(sc) + " --out " + q(dir / "full"));
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const std::string warning =
      "holds no sweeps (the dataset has 3, fewer than the 5 shards): it is "
      "written empty, with the shared files and a manifest, and merge "
      "accepts it";
  std::string shards;
  for (int i = 0; i < 5; ++i) {
    const fs::path out = dir / ("s" + std::to_string(i));
    const auto r = test::run_command(exe() + " -q generate " + q(sc) + " --out " + q(out) +
                                     " --shard-count 5 --shard-index " + std::to_string(i));
    ASSERT_EQ(r.exit_code, 0) << i << ": " << r.err;
    const std::string line = "[warning] shard " + std::to_string(i) + " of 5 " + warning + "\n";
    if (i < 3) {
      EXPECT_EQ(r.err, "") << i;
    } else {
      EXPECT_EQ(r.err, line) << i;
      EXPECT_NE(r.out.find("generated 0 sweeps, shard " + std::to_string(i) + " of 5"),
                std::string::npos)
          << r.out;
      EXPECT_EQ(manifest(out)["shard"]["first"], 3);
      EXPECT_EQ(manifest(out)["shard"]["last"], 3);
      EXPECT_TRUE(fs::exists(out / "poses.txt"));
      EXPECT_FALSE(fs::exists(out / "velodyne"));
    }
    shards += " " + q(out);
  }
  const auto merged = test::run_command(exe() + " merge" + shards + " --out " + q(dir / "merged"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_NE(merged.out.find("merged 5 shards (3 units"), std::string::npos) << merged.out;
  EXPECT_EQ(difference(dir / "full", dir / "merged"), "");
  // A resumed empty shard verifies, and says it again.
  const auto resumed =
      test::run_command(exe() + " -q generate " + q(sc) + " --out " + q(dir / "s4") +
                        " --shard-count 5 --shard-index 4 "
                        "--resume");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("verified 0 sweeps: nothing to make"), std::string::npos)
      << resumed.out;
  EXPECT_NE(resumed.err.find(warning), std::string::npos) << resumed.err;
}

// Starts `statebench generate` and kills it with SIGKILL once `records` units are recorded.
// Returns false when the generation finished first.
bool generate_and_kill(const fs::path& scenario, const fs::path& out, std::size_t records) {
  const std::string exe_path = test::statebench_exe().string();
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(exe_path.c_str(), exe_path.c_str(), "--quiet", "generate", scenario.c_str(), "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path units = out.string() + ".partial/.units";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool killed = false;
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    std::size_t n = 0;
    for (auto it = fs::directory_iterator(units, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
      ++n;
    }
    if (n >= records) {
      kill(pid, SIGKILL);
      killed = true;
      break;
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return killed && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

TEST(ToolsSharding, KilledAtARandomPointAndResumedGivesTheSameDataset) {
  const fs::path dir = test::scratch_dir("shard-kill");
  const fs::path sc = lidar_scenario(dir, 40, 1);
  const auto full = test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "full"));
  ASSERT_EQ(full.exit_code, 0) << full.err;
  RandomStream rng(20261213);
  for (int trial = 0; trial < 2; ++trial) {
    const fs::path out = dir / ("killed" + std::to_string(trial));
    const auto at = static_cast<std::size_t>(rng.uniform(2.0, 30.0));
    ASSERT_TRUE(generate_and_kill(sc, out, at)) << "generation ended before the kill at " << at;
    EXPECT_FALSE(fs::exists(out));
    ASSERT_TRUE(fs::exists(out.string() + ".partial"));
    // Without --resume the interrupted run is neither continued nor removed.
    const auto refused = test::run_command(exe() + " generate " + q(sc) + " --out " + q(out));
    EXPECT_EQ(refused.exit_code, 2);
    EXPECT_NE(refused.err.find("holds an interrupted generation: pass --resume"), std::string::npos)
        << refused.err;
    ASSERT_TRUE(fs::exists(out.string() + ".partial"));
    const auto resumed =
        test::run_command(exe() + " generate " + q(sc) + " --out " + q(out) + " --resume");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find(" kept)"), std::string::npos) << resumed.out;
    EXPECT_EQ(difference(dir / "full", out), "") << "killed after " << at << " units";
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  }
}

TEST(ToolsSharding, AFlippedByteIsFoundAndMadeAgain) {
  const fs::path dir = test::scratch_dir("shard-flip");
  const fs::path sc = lidar_scenario(dir, 5, 4);
  ASSERT_EQ(test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "a")).exit_code,
            0);
  fs::copy(dir / "a", dir / "b", fs::copy_options::recursive);
  // Intact: --resume verifies and writes nothing.
  const auto verified =
      test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "b") + " --resume");
  ASSERT_EQ(verified.exit_code, 0) << verified.err;
  EXPECT_NE(verified.out.find("verified 5 sweeps: nothing to make"), std::string::npos)
      << verified.out;
  // One byte of one sweep, and one of a shared file.
  flip_byte(dir / "b" / "velodyne" / "000003.bin", 1000);
  flip_byte(dir / "b" / "poses.txt", 10);
  ASSERT_NE(difference(dir / "a", dir / "b"), "");
  const auto repaired =
      test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "b") + " --resume");
  ASSERT_EQ(repaired.exit_code, 0) << repaired.err;
  EXPECT_NE(repaired.err.find("velodyne/000003.bin: does not match its SHA-256"), std::string::npos)
      << repaired.err;
  EXPECT_NE(repaired.out.find("(1 made, 4 kept)"), std::string::npos) << repaired.out;
  EXPECT_EQ(difference(dir / "a", dir / "b"), "");

  // A manifest that lost the entries of a sweep's files is not verified as whole: the repair
  // lists them again, and remakes nothing.
  nlohmann::json m = manifest(dir / "b");
  auto& files = m["files"];
  const auto before = files.size();
  files.erase(std::remove_if(files.begin(), files.end(),
                             [](const nlohmann::json& f) {
                               return f["path"].get<std::string>().find("000002") !=
                                      std::string::npos;
                             }),
              files.end());
  ASSERT_LT(files.size(), before);
  io::write_file_atomic(dir / "b" / "manifest.json", m.dump(2) + "\n");
  const auto relisted =
      test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "b") + " --resume");
  ASSERT_EQ(relisted.exit_code, 0) << relisted.err;
  EXPECT_NE(relisted.err.find("velodyne/000002.bin: made by generate but not listed in "
                              "manifest.json"),
            std::string::npos)
      << relisted.err;
  EXPECT_NE(relisted.out.find("(0 made, 5 kept)"), std::string::npos) << relisted.out;
  EXPECT_EQ(difference(dir / "a", dir / "b"), "");

  // A folder with no manifest is no dataset to resume, and is left as it was.
  fs::create_directories(dir / "other");
  std::ofstream(dir / "other" / "notes.txt") << "mine\n";
  const auto other =
      test::run_command(exe() + " generate " + q(sc) + " --out " + q(dir / "other") + " --resume");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("other is not a dataset that generate made (it has no manifest.json)"),
            std::string::npos)
      << other.err;
  EXPECT_EQ(io::read_file(dir / "other" / "notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(dir / "other.partial"));

  // A shard whose file no longer matches its manifest is refused by merge.
  for (int i = 0; i < 2; ++i) {
    const auto r = test::run_command(exe() + " generate " + q(sc) + " --out " +
                                     q(dir / ("s" + std::to_string(i))) +
                                     " --shard-count 2 --shard-index " + std::to_string(i));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  flip_byte(dir / "s1" / "velodyne" / "000004.bin", 20);
  const auto merged = test::run_command(exe() + " merge " + q(dir / "s0") + " " + q(dir / "s1") +
                                        " --out " + q(dir / "m"));
  EXPECT_EQ(merged.exit_code, 2);
  EXPECT_NE(merged.err.find("s1/velodyne/000004.bin: does not match its size and SHA-256"),
            std::string::npos)
      << merged.err;
  EXPECT_FALSE(fs::exists(dir / "m"));
  EXPECT_FALSE(fs::exists(dir / "m.partial"));
}

TEST(ToolsSharding, BadShardOptionsAndMismatchedShardsAreRefused) {
  const fs::path dir = test::scratch_dir("shard-bad");
  const fs::path sc = lidar_scenario(dir, 3, 4);
  auto gen = [&](const std::string& args) {
    return test::run_command("env -u SLURM_ARRAY_TASK_ID -u JOB_COMPLETION_INDEX " + exe() +
                             " generate " + q(sc) + " " + args);
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--out " + q(dir / "x") + " --shard-count 0", "--shard-count must be at least 1"},
      {"--out " + q(dir / "x") + " --shard-count 2 --shard-index 2",
       "shard index 2 is not below --shard-count 2"},
      {"--out " + q(dir / "x") + " --shard-count 2",
       "needs --shard-index, or SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX set"}};
  for (const auto& [args, message] : cases) {
    const auto r = gen(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  const auto bad_env = test::run_command("env SLURM_ARRAY_TASK_ID=one " + exe() + " generate " +
                                         q(sc) + " --out " + q(dir / "x") + " --shard-count 2");
  EXPECT_EQ(bad_env.exit_code, 2);
  EXPECT_NE(bad_env.err.find("SLURM_ARRAY_TASK_ID is 'one'"), std::string::npos) << bad_env.err;
  EXPECT_FALSE(fs::exists(dir / "x"));

  // Shard 0 of 2 of this scenario, shard 1 of 2 of another seed, and shard 1 of 3.
  ASSERT_EQ(gen("--out " + q(dir / "a0") + " --shard-count 2 --shard-index 0").exit_code, 0);
  const fs::path other = dir / "other.yaml";
  std::ofstream(other) << "include: " << sc.string() << "\nseed: 99\n";
  ASSERT_EQ(test::run_command(exe() + " generate " + q(other) + " --out " + q(dir / "b1") +
                              " --shard-count 2 --shard-index 1")
                .exit_code,
            0);
  ASSERT_EQ(gen("--out " + q(dir / "c1") + " --shard-count 3 --shard-index 1").exit_code, 0);
  const std::vector<std::pair<std::string, std::string>> merges = {
      {q(dir / "a0"), "shard 1 of 2 is missing"},
      {q(dir / "a0") + " " + q(dir / "a0"), "shard 0 is given twice"},
      {q(dir / "a0") + " " + q(dir / "b1"), "are not shards of one generation: 'scenario_sha256'"},
      {q(dir / "a0") + " " + q(dir / "c1"), "is shard 1 of 3 but"},
      {q(dir / "a0") + " " + q(dir / "nowhere"), "nowhere/manifest.json"}};
  for (const auto& [args, message] : merges) {
    const auto r = test::run_command(exe() + " merge " + args + " --out " + q(dir / "m"));
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "m"));
  }
  // --resume into a folder of another generation is refused, and the folder left as it was.
  const auto other_resume =
      test::run_command(exe() + " generate " + q(other) + " --out " + q(dir / "a0") + " --resume");
  EXPECT_EQ(other_resume.exit_code, 2);
  EXPECT_NE(other_resume.err.find(
                "was made by another scenario, seed, build, output options or sharding"),
            std::string::npos)
      << other_resume.err;
  EXPECT_TRUE(fs::exists(dir / "a0" / "manifest.json"));
}

TEST(ToolsSharding, OutputOptionsStrayFilesAndLyingShardBlocksAreRefused) {
  const fs::path dir = test::scratch_dir("shard-strict");
  const fs::path sc = lidar_scenario(dir, 3, 4);
  const auto gen = [&](const std::string& args) {
    return test::run_command("env -u SLURM_ARRAY_TASK_ID -u JOB_COMPLETION_INDEX " + exe() +
                             " -q generate " + q(sc) + " " + args);
  };
  // A trailing separator names the folder itself: it was assembled inside it as "a/.partial".
  ASSERT_EQ(gen("--out " + q(dir.string() + "/a/")).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "a" / "manifest.json"));
  EXPECT_FALSE(fs::exists(dir / "a" / ".partial"));

  // --resume with other output options would mix .label and .npy labels: refused, untouched.
  fs::copy(dir / "a", dir / "b", fs::copy_options::recursive);
  auto r = gen("--out " + q(dir / "b") + " --resume --labels npy");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("header.outputs.labels differs"), std::string::npos) << r.err;
  EXPECT_EQ(difference(dir / "a", dir / "b"), "");

  // A repair never deletes or lists a file generate did not make.
  flip_byte(dir / "b" / "velodyne" / "000001.bin", 100);
  std::ofstream(dir / "b" / "velodyne" / "notes.txt") << "mine\n";
  r = gen("--out " + q(dir / "b") + " --resume");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds 1 file its manifest.json does not list (" +
                       (dir / "b" / "velodyne" / "notes.txt").string()),
            std::string::npos)
      << r.err;
  EXPECT_EQ(io::read_file(dir / "b" / "velodyne" / "notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(dir / "b.partial"));

  // Shards of other output options do not merge.
  ASSERT_EQ(gen("--out " + q(dir / "s0") + " --shard-count 2 --shard-index 0").exit_code, 0);
  ASSERT_EQ(gen("--out " + q(dir / "s1") + " --shard-count 2 --shard-index 1 --ply").exit_code, 0);
  r = test::run_command(exe() + " merge " + q(dir / "s0") + " " + q(dir / "s1") + " --out " +
                        q(dir / "m"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'outputs' differs"), std::string::npos) << r.err;

  // A shard block that claims an index beyond its count (merge crashed on it), or a count far
  // beyond the shards given (merge ran out of memory), is bad input.
  ASSERT_EQ(gen("--out " + q(dir / "t1") + " --shard-count 2 --shard-index 1").exit_code, 0);
  nlohmann::json m = nlohmann::json::parse(io::read_file(dir / "t1" / "manifest.json"));
  m["shard"]["index"] = 7;
  io::write_file_atomic(dir / "t1" / "manifest.json", m.dump(2));
  r = test::run_command(exe() + " merge " + q(dir / "s0") + " " + q(dir / "t1") + " --out " +
                        q(dir / "m"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("t1/manifest.json: \"shard\" is not a shard generate makes: index 7 of "
                       "count 2"),
            std::string::npos)
      << r.err;
  ASSERT_EQ(
      gen("--out " + q(dir / "huge") + " --shard-count 100000000000 --shard-index 1").exit_code, 0);
  r = test::run_command(exe() + " merge " + q(dir / "huge") + " --out " + q(dir / "m"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard 0 of 100000000000 is missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "m"));

  // Shard options are decimal whole numbers: -1 wrapped to the largest count, 010 was shard 8.
  r = gen("--out " + q(dir / "neg") + " --shard-count -1 --shard-index 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard-count: '-1' is not a whole number"), std::string::npos) << r.err;
  r = gen("--out " + q(dir / "ten") + " --shard-count 12 --shard-index 010");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(io::read_file(dir / "ten" / "manifest.json"))["shard"]["index"],
            10);
}

}  // namespace
}  // namespace sb
