// manifest.json of a generated dataset: what made it (scenario hash, seed, library versions) and
// every file it holds with its size and SHA-256, so a dataset can be checked and reproduced.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace sb::tools {

// Lower-case hex SHA-256 (OpenSSL EVP).
std::string sha256_hex(std::string_view bytes);
std::string sha256_file(const std::filesystem::path& path);

// Versions of the libraries that shape generated data.
nlohmann::json library_versions();

// One file of a dataset: its path relative to the dataset (with '/'), size and SHA-256.
struct FileEntry {
  std::string path;
  std::uint64_t bytes = 0;
  std::string sha256;
};

// The manifest of every regular file under `dir` (paths relative to it, sorted), plus `header`
// (scenario hash, seed, ...) merged at the top level. manifest.json itself is not listed. Files
// in `known` whose size matches are not hashed again (their hash was taken when they were made).
nlohmann::json make_manifest(const std::filesystem::path& dir, nlohmann::json header,
                             const std::map<std::string, FileEntry>* known = nullptr);

// A JSON file (a manifest, a unit record). Throws InputError naming the file when it is missing
// or unreadable, and its byte offset when it is not valid JSON.
nlohmann::json read_json(const std::filesystem::path& path);

// The files a manifest lists. Throws InputError naming `manifest_path` when the list is missing or
// an entry lacks its path, bytes or sha256, or names a path outside the dataset.
std::vector<FileEntry> manifest_files(const nlohmann::json& manifest,
                                      const std::string& manifest_path);

}  // namespace sb::tools
