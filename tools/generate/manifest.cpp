#include "tools/generate/manifest.hpp"

#include <LinearMath/btScalar.h>
#include <embree3/rtcore_config.h>
#include <openssl/crypto.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/sha256.hpp"

namespace sb::tools {

std::string sha256_hex(std::string_view bytes) { return io::sha256_hex(bytes); }

std::string sha256_file(const std::filesystem::path& path) { return io::sha256_file(path); }

nlohmann::json library_versions() {
  return {
      {"statebench", STATEBENCH_VERSION},
      {"embree", RTC_VERSION_STRING},
      {"bullet", std::to_string(BT_BULLET_VERSION)},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"openssl", OpenSSL_version(OPENSSL_VERSION)}};
}

nlohmann::json make_manifest(const std::filesystem::path& dir, nlohmann::json header,
                             const std::map<std::string, FileEntry>* known) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != "manifest.json") {
      files.push_back(std::filesystem::relative(e.path(), dir));
    }
  }
  std::sort(files.begin(), files.end());
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : files) {
    const std::string path = f.generic_string();
    const std::uint64_t bytes = std::filesystem::file_size(dir / f);
    const auto it = known ? known->find(path) : std::map<std::string, FileEntry>::const_iterator{};
    const bool reuse = known && it != known->end() && it->second.bytes == bytes;
    list.push_back({{"path", path},
                    {"bytes", bytes},
                    {"sha256", reuse ? it->second.sha256 : sha256_file(dir / f)}});
  }
  header["files"] = list;
  return header;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  const std::string text = io::read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError::at_byte(path.string(), e.byte, "not valid JSON");
  }
}

std::vector<FileEntry> manifest_files(const nlohmann::json& manifest,
                                      const std::string& manifest_path) {
  if (!manifest.is_object() || !manifest.contains("files") || !manifest["files"].is_array()) {
    throw InputError::in_file(manifest_path,
                              "has no \"files\" list; expected a statebench manifest");
  }
  std::vector<FileEntry> out;
  std::size_t i = 0;
  for (const auto& f : manifest["files"]) {
    const std::string where = "files[" + std::to_string(i++) + "]";
    if (!f.is_object() || !f.contains("path") || !f["path"].is_string() || !f.contains("bytes") ||
        !f["bytes"].is_number_unsigned() || !f.contains("sha256") || !f["sha256"].is_string()) {
      throw InputError::in_file(manifest_path, where + " needs path, bytes and sha256");
    }
    FileEntry e{f["path"].get<std::string>(), f["bytes"].get<std::uint64_t>(),
                f["sha256"].get<std::string>()};
    const std::filesystem::path p(e.path);
    bool escapes = p.is_absolute() || e.path.empty();
    for (const auto& part : p) escapes = escapes || part == "..";
    if (escapes) {
      throw InputError::in_file(manifest_path,
                                where + " path '" + e.path + "' is not inside the dataset");
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace sb::tools
