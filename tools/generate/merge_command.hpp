// `statebench merge SHARD... --out DIR`: joins the shards of one generated dataset.
//
// Each SHARD is a folder written by `statebench generate --shard-count N` (or a whole unsharded
// dataset, which counts as shard 0 of 1). merge checks every shard's files against its
// manifest.json, that all shards come from the same scenario, seed and build, that together they
// hold shards 0..N-1 once each and every unit once, and that the files every shard carries
// (scenario, poses, calibration) are the same bytes in each. It then assembles DIR.partial from
// the shards' files (hard links where the file system allows, copies otherwise), writes the
// dataset's manifest.json — the index of the whole dataset, with the shards' totals summed — and
// renames DIR.partial to DIR. The result is byte-identical to the unsharded generation.
//
// Errors: UsageError when DIR or DIR.partial exists, or the shards do not fit together (the
// shard and the field named); InputError naming the file when a manifest is missing or unreadable
// or a file is missing or does not match its SHA-256.
#pragma once

#include <filesystem>
#include <vector>

namespace sb::tools {

int merge_datasets(const std::vector<std::filesystem::path>& shards,
                   const std::filesystem::path& out);

}  // namespace sb::tools
