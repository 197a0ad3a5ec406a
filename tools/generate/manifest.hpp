// manifest.json of a generated dataset: what made it (scenario hash, seed, library versions) and
// every file it holds with its size and SHA-256, so a dataset can be checked and reproduced.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace sb::tools {

// Lower-case hex SHA-256 (OpenSSL EVP).
std::string sha256_hex(std::string_view bytes);
std::string sha256_file(const std::filesystem::path& path);

// Versions of the libraries that shape generated data.
nlohmann::json library_versions();

// The manifest of every regular file under `dir` (paths relative to it, sorted), plus `header`
// (scenario hash, seed, ...) merged at the top level. manifest.json itself is not listed.
nlohmann::json make_manifest(const std::filesystem::path& dir, nlohmann::json header);

}  // namespace sb::tools
