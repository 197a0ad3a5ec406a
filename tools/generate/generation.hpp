// The generation engine shared by every dataset writer: a dataset is a list of units of work (a
// sweep, an arm sweep, a sonar pass) plus files every unit shares (scenario, poses, calibration).
// The engine makes one shard of the units, crash-safely:
//
//   - everything is assembled in OUT.partial and renamed to OUT when the shard is complete;
//   - a unit's files are written whole (io::AtomicFile) and the unit is recorded in
//     OUT.partial/.units/NNNNNN.json (its files with their SHA-256 and its totals) only after all
//     of them are on disk; the record is what makes the unit count;
//   - manifest.json (every file with its size and SHA-256) is written last;
//   - with `resume`, an existing OUT.partial (an interrupted run) or OUT (a finished one) is
//     verified: units whose record is missing or whose files do not match their hashes are made
//     again, the rest are kept. Without `resume` neither may exist.
//
// A unit's random streams derive from the root seed and the unit's own index, never from the
// shard, so shard I of N holds exactly the bytes the unsharded run writes for its units, and
// `statebench merge` of all N shards rebuilds the unsharded dataset byte for byte.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace sb::tools {

struct ShardOptions {
  std::size_t index = 0;
  std::size_t count = 1;
  bool resume = false;
};

// The shard to make. `index` comes from --shard-index, else (when count > 1) from the scheduler's
// environment: SLURM_ARRAY_TASK_ID (Slurm job arrays), then JOB_COMPLETION_INDEX (Kubernetes
// Indexed Jobs). Throws UsageError when count is 0, when count > 1 and no index is found, or when
// the index is not a number below count.
ShardOptions resolve_shard(std::optional<std::size_t> index, std::size_t count, bool resume);

// The units [first, last) of shard `index` of `count` over `units` units: contiguous blocks whose
// sizes differ by at most one.
std::pair<std::size_t, std::size_t> shard_range(std::size_t units, std::size_t index,
                                                std::size_t count);

struct DatasetPlan {
  // Manifest fields that identify the dataset (scenario, scenario_sha256, seed, runner, format,
  // libraries, ...). A resumed or merged dataset must carry the same ones.
  nlohmann::json header = nlohmann::json::object();
  std::size_t units = 0;
  std::string unit_name = "units";  // for progress and messages: "sweeps", "passes"
  // Units made in one call of make_units (which may make them in parallel).
  std::size_t batch = 1;
  // Writes the files every shard holds. Must be cheap and deterministic: it runs on every resume.
  std::function<void(const std::filesystem::path& dir)> write_common;
  // Paths (files or folders, relative to the dataset) that unit i writes; all must exist after it
  // is made. Removed before the unit is made again.
  std::function<std::vector<std::string>(std::size_t unit)> unit_paths;
  // Makes the given units (ascending) in dir; returns, per unit, its totals: non-negative integers
  // (points, samples, ...) that the manifest sums over the dataset.
  std::function<std::vector<std::map<std::string, std::uint64_t>>(
      const std::vector<std::size_t>& units, const std::filesystem::path& dir)>
      make_units;
};

struct GenerationResult {
  std::size_t made = 0;   // units made by this run
  std::size_t kept = 0;   // units found complete and verified (--resume)
  std::size_t first = 0;  // the shard's units [first, last)
  std::size_t last = 0;
  std::map<std::string, std::uint64_t> totals;  // summed over the shard's units
  bool untouched = false;  // --resume on a finished dataset that verified: nothing was written
};

// The checks generate_sharded makes on `out` before any work, for a caller to fail fast: without
// resume, neither out nor out.partial may exist (UsageError naming it).
void check_output_folder(const std::filesystem::path& out, const ShardOptions& shard);

// Makes shard `shard` of the plan into `out` (see the top of this file). Throws UsageError when out
// or out.partial exists without resume, or when what exists was made by another scenario, seed or
// sharding; InputError when its manifest is unreadable.
GenerationResult generate_sharded(const DatasetPlan& plan, const std::filesystem::path& out,
                                  const ShardOptions& shard);

// The folder of unit records inside a dataset.
inline constexpr const char* kUnitRecordDir = ".units";

}  // namespace sb::tools
