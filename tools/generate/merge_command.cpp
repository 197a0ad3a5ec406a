#include "tools/generate/merge_command.hpp"

#include <spdlog/spdlog.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "tools/generate/generation.hpp"
#include "tools/generate/manifest.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

namespace {

struct Shard {
  fs::path dir;
  nlohmann::json identity;  // the manifest without files, shard block and summed totals
  std::size_t index = 0, count = 1, first = 0, last = 0, units = 0;
  std::map<std::string, std::uint64_t> totals;
  std::vector<FileEntry> files;
  std::set<std::string> unit_files;  // files its unit records name, and the records themselves
  std::set<std::size_t> unit_ids;
};

bool is_record(const std::string& path) {
  return path.rfind(std::string(kUnitRecordDir) + "/", 0) == 0;
}

Shard read_shard(const fs::path& dir) {
  Shard s;
  s.dir = dir;
  const fs::path manifest_path = dir / "manifest.json";
  const nlohmann::json m = read_json(manifest_path);
  s.files = manifest_files(m, manifest_path.string());
  for (const FileEntry& f : s.files) {
    const fs::path p = dir / f.path;
    if (!fs::is_regular_file(p)) {
      throw InputError::in_file(p.string(), "is listed in " + manifest_path.string() +
                                                " but missing; the shard is incomplete");
    }
    if (fs::file_size(p) != f.bytes || sha256_file(p) != f.sha256) {
      throw InputError::in_file(p.string(), "does not match its size and SHA-256 in " +
                                                manifest_path.string() +
                                                "; make it again with generate --resume");
    }
  }
  std::set<std::string> summed;
  if (m.contains("shard")) {
    const nlohmann::json& b = m["shard"];
    try {
      s.index = b.at("index").get<std::size_t>();
      s.count = b.at("count").get<std::size_t>();
      s.first = b.at("first").get<std::size_t>();
      s.last = b.at("last").get<std::size_t>();
      s.units = b.at("units").get<std::size_t>();
      for (const auto& k : b.at("summed")) summed.insert(k.get<std::string>());
    } catch (const nlohmann::json::exception&) {
      throw InputError::in_file(manifest_path.string(),
                                "\"shard\" needs index, count, first, last, units and summed");
    }
    // The block must describe the shard generate makes: index I of N >= 1 holding the units
    // shard_range gives.
    if (s.count < 1 || s.index >= s.count ||
        shard_range(s.units, s.index, s.count) != std::make_pair(s.first, s.last)) {
      throw InputError::in_file(
          manifest_path.string(),
          "\"shard\" is not a shard generate makes: index " + std::to_string(s.index) +
              " of count " + std::to_string(s.count) + " with units [" + std::to_string(s.first) +
              ", " + std::to_string(s.last) + ") of " + std::to_string(s.units));
    }
  }
  for (const FileEntry& f : s.files) {
    if (!is_record(f.path)) continue;
    const nlohmann::json r = read_json(dir / f.path);
    try {
      s.unit_ids.insert(r.at("unit").get<std::size_t>());
      for (const auto& uf : r.at("files")) s.unit_files.insert(uf.at("path").get<std::string>());
      if (!m.contains("shard")) {
        for (auto it = r.at("totals").begin(); it != r.at("totals").end(); ++it) {
          summed.insert(it.key());
        }
      }
    } catch (const nlohmann::json::exception&) {
      throw InputError::in_file((dir / f.path).string(), "is not a unit record");
    }
    s.unit_files.insert(f.path);
  }
  if (!m.contains("shard")) s.last = s.units = s.unit_ids.size();
  for (std::size_t u = s.first; u < s.last; ++u) {
    if (!s.unit_ids.count(u)) {
      throw InputError::in_file(manifest_path.string(),
                                "shard lacks the record of its unit " + std::to_string(u));
    }
  }
  if (s.unit_ids.size() != s.last - s.first) {
    throw InputError::in_file(manifest_path.string(), "holds records of units outside the shard");
  }
  s.identity = m;
  s.identity.erase("files");
  s.identity.erase("shard");
  for (const std::string& k : summed) {
    if (m.contains(k) && m[k].is_number_unsigned()) s.totals[k] = m[k].get<std::uint64_t>();
    s.identity.erase(k);
  }
  return s;
}

std::string first_difference(const nlohmann::json& a, const nlohmann::json& b) {
  for (auto it = a.begin(); it != a.end(); ++it) {
    if (!b.contains(it.key()) || b[it.key()] != *it) return it.key();
  }
  for (auto it = b.begin(); it != b.end(); ++it) {
    if (!a.contains(it.key())) return it.key();
  }
  return "";
}

void link_or_copy(const fs::path& from, const fs::path& to) {
  fs::create_directories(to.parent_path());
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (ec) fs::copy_file(from, to);
}

}  // namespace

int merge_datasets(const std::vector<fs::path>& shard_dirs, const fs::path& out) {
  const fs::path partial = out.string() + ".partial";
  // symlink_status: a link to nothing is in the way too (the final rename would fail on it).
  const bool taken = fs::exists(fs::symlink_status(out));
  if (taken || fs::exists(partial)) {
    throw UsageError("--out " + (taken ? out : partial).string() +
                     " exists; merge writes a new folder: choose another or remove it");
  }
  std::vector<Shard> shards;
  for (const fs::path& d : shard_dirs) {
    spdlog::info("verifying {}", d.string());
    shards.push_back(read_shard(d));
  }
  const Shard& ref = shards.front();
  std::map<std::size_t, const Shard*> by_index;  // a shard block may claim any count
  for (const Shard& s : shards) {
    const std::string d = first_difference(ref.identity, s.identity);
    if (!d.empty()) {
      throw UsageError(s.dir.string() + " and " + ref.dir.string() +
                       " are not shards of one generation: '" + d + "' differs");
    }
    if (s.count != ref.count || s.units != ref.units) {
      throw UsageError(s.dir.string() + " is shard " + std::to_string(s.index) + " of " +
                       std::to_string(s.count) + " but " + ref.dir.string() + " is one of " +
                       std::to_string(ref.count));
    }
    const auto [it, added] = by_index.emplace(s.index, &s);
    if (!added) {
      throw UsageError("shard " + std::to_string(s.index) +
                       " is given twice: " + it->second->dir.string() + " and " + s.dir.string());
    }
  }
  for (std::size_t i = 0; i < ref.count; ++i) {
    if (!by_index.count(i)) {
      throw UsageError("shard " + std::to_string(i) + " of " + std::to_string(ref.count) +
                       " is missing; merge needs every shard");
    }
  }
  // The files every shard carries must be the same bytes in each.
  std::map<std::string, std::string> common;
  for (const FileEntry& f : ref.files) {
    if (!ref.unit_files.count(f.path)) common[f.path] = f.sha256;
  }
  for (const Shard& s : shards) {
    std::size_t n = 0;
    for (const FileEntry& f : s.files) {
      if (s.unit_files.count(f.path)) continue;
      ++n;
      const auto it = common.find(f.path);
      if (it == common.end() || it->second != f.sha256) {
        throw UsageError((s.dir / f.path).string() + " differs from " +
                         (ref.dir / f.path).string() +
                         ": the shards do not come from one generation");
      }
    }
    if (n != common.size()) {
      throw UsageError(s.dir.string() + " lacks files " + ref.dir.string() + " has");
    }
  }

  struct Guard {
    fs::path path;
    bool done = false;
    ~Guard() {
      std::error_code ec;
      if (!done) fs::remove_all(path, ec);
    }
  } guard{partial};
  fs::create_directories(partial);
  std::map<std::string, FileEntry> known;
  std::map<std::string, std::uint64_t> totals;
  for (const auto& [index, s] : by_index) {
    for (const FileEntry& f : s->files) {
      const bool shared = !s->unit_files.count(f.path);
      if (shared && index != 0) continue;
      if (known.count(f.path)) {
        throw UsageError((s->dir / f.path).string() + " is also in another shard");
      }
      link_or_copy(s->dir / f.path, partial / f.path);
      known[f.path] = f;
    }
    for (const auto& [k, v] : s->totals) totals[k] += v;
  }
  nlohmann::json header = ref.identity;
  for (const auto& [k, v] : totals) header[k] = v;
  const nlohmann::json manifest = make_manifest(partial, header, &known);
  io::write_file_atomic(partial / "manifest.json", manifest.dump(2) + "\n");
  fs::rename(partial, out);
  guard.done = true;
  std::cout << "merged " << shards.size() << " shards (" << ref.units << " units, " << known.size()
            << " files) into " << out.string() << "\n";
  return 0;
}

}  // namespace sb::tools
