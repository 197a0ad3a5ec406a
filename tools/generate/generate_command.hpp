// `statebench generate SCENARIO --out DIR [--shard-index I --shard-count N] [--resume]`: a
// simulated dataset on disk, or shard I of N of it.
//
// A lidar scenario gives the KITTI odometry layout (see dataset_writer.hpp), a softarm scenario
// arm logs, a sonar scenario image logs. The dataset is assembled in DIR.partial and renamed to
// DIR when complete, with manifest.json (scenario hash, seed, library versions, every file with
// its SHA-256) written last; generation.hpp describes sharding and --resume.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tools/generate/generation.hpp"

namespace sb::tools {

struct GenerateOptions {
  std::filesystem::path scenario;
  std::filesystem::path out;
  std::string labels = "label";  // label | npy | none
  bool timestamps = true;
  bool ply = false;
  bool nclt = false;
  bool figures = false;              // figures/NNNNNN_top_down.png and _range.png for every sweep
  bool markers = false;              // softarm: keep the motion-capture marker columns
  ShardOptions shard;                // which shard to make, and whether to resume (generation.hpp)
  std::optional<std::int64_t> seed;  // replaces the scenario's `seed:` (--seed)
  std::vector<std::string> sets;     // --set KEY=VALUE, in order (scenario_file.hpp)
};

// What a generation made, for its closing line: "generated ...", with the shard and what a
// --resume kept.
std::string generation_summary(const GenerationResult& r, const ShardOptions& shard,
                               const std::string& unit_name);

int generate_dataset(const GenerateOptions& options);

}  // namespace sb::tools
