#include "tools/generate/generation.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "tools/cli/progress.hpp"
#include "tools/generate/manifest.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGenerationFile = "generation.json";  // identity of a run in progress

std::size_t parse_index(const std::string& text, const std::string& source) {
  std::size_t value = 0;
  bool ok = !text.empty() && text.size() < 19;
  for (char ch : text) {
    if (ch < '0' || ch > '9') ok = false;
    value = value * 10 + static_cast<std::size_t>(ch - '0');
  }
  if (!ok) throw UsageError(source + " is '" + text + "'; expected a shard index 0, 1, 2, ...");
  return value;
}

std::string record_name(std::size_t unit, std::size_t units) {
  int digits = 6;
  for (std::size_t n = units; n >= 1000000; n /= 10) ++digits;
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%0*zu.json", digits, unit);
  return std::string(kUnitRecordDir) + "/" + buf;
}

// Every regular file under the given dataset paths, relative and sorted.
std::vector<std::string> files_under(const fs::path& dir, const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    const fs::path full = dir / p;
    if (fs::is_regular_file(full)) {
      files.push_back(fs::path(p).generic_string());
    } else if (fs::is_directory(full)) {
      for (const auto& e : fs::recursive_directory_iterator(full)) {
        if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir).generic_string());
      }
    } else {
      throw std::logic_error("generation: unit path " + p + " was not written");
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The identity a partial or finished dataset must share with the plan to be resumed.
nlohmann::json identity(const DatasetPlan& plan, const ShardOptions& shard) {
  return {{"header", plan.header},
          {"units", plan.units},
          {"shard_index", shard.index},
          {"shard_count", shard.count}};
}

// The first field where two identities differ, for the error message.
std::string first_difference(const nlohmann::json& want, const nlohmann::json& have,
                             const std::string& prefix = "") {
  for (auto it = want.begin(); it != want.end(); ++it) {
    const std::string key = prefix + it.key();
    if (!have.contains(it.key())) return key;
    if (it->is_object() && have[it.key()].is_object()) {
      const std::string d = first_difference(*it, have[it.key()], key + ".");
      if (!d.empty()) return d;
    } else if (*it != have[it.key()]) {
      return key;
    }
  }
  return "";
}

// Leftovers of writes a kill interrupted: "<name>.partial" files and folders.
void remove_interrupted_writes(const fs::path& dir) {
  std::vector<fs::path> stale;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() == ".partial") stale.push_back(e.path());
  }
  for (const fs::path& p : stale) {
    std::error_code ec;
    fs::remove_all(p, ec);
  }
}

struct UnitRecord {
  std::vector<FileEntry> files;
  std::map<std::string, std::uint64_t> totals;
};

// Unit `unit`'s record when it exists, parses, and every file it names (and no other file under
// the unit's paths) is on disk with its size and SHA-256.
// Files in `checked` were hashed moments ago and are not hashed again.
std::optional<UnitRecord> verified_record(
    const DatasetPlan& plan, const fs::path& dir, std::size_t unit,
    const std::map<std::string, FileEntry>* checked = nullptr) {
  const fs::path path = dir / record_name(unit, plan.units);
  if (!fs::is_regular_file(path)) return std::nullopt;
  UnitRecord r;
  try {
    const nlohmann::json j = read_json(path);
    if (j.at("unit").get<std::size_t>() != unit) return std::nullopt;
    for (const auto& f : j.at("files")) {
      r.files.push_back({f.at("path").get<std::string>(), f.at("bytes").get<std::uint64_t>(),
                         f.at("sha256").get<std::string>()});
    }
    for (auto it = j.at("totals").begin(); it != j.at("totals").end(); ++it) {
      r.totals[it.key()] = it->get<std::uint64_t>();
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::vector<std::string> on_disk;
  try {
    on_disk = files_under(dir, plan.unit_paths(unit));
  } catch (const std::logic_error&) {
    return std::nullopt;
  }
  if (on_disk.size() != r.files.size()) return std::nullopt;
  for (std::size_t i = 0; i < on_disk.size(); ++i) {
    const FileEntry& f = r.files[i];
    if (on_disk[i] != f.path || fs::file_size(dir / f.path) != f.bytes) return std::nullopt;
    const FileEntry* c = nullptr;
    if (checked) {
      const auto it = checked->find(f.path);
      if (it != checked->end() && it->second.bytes == f.bytes) c = &it->second;
    }
    const std::string sha = c ? c->sha256 : sha256_file(dir / f.path);
    if (sha != f.sha256) return std::nullopt;
  }
  return r;
}

void write_record(const DatasetPlan& plan, const fs::path& dir, std::size_t unit,
                  const std::map<std::string, std::uint64_t>& totals, UnitRecord& out) {
  out.files.clear();
  nlohmann::json files = nlohmann::json::array();
  for (const std::string& f : files_under(dir, plan.unit_paths(unit))) {
    FileEntry e{f, fs::file_size(dir / f), sha256_file(dir / f)};
    files.push_back({{"path", e.path}, {"bytes", e.bytes}, {"sha256", e.sha256}});
    out.files.push_back(std::move(e));
  }
  out.totals = totals;
  nlohmann::json t = nlohmann::json::object();
  for (const auto& [k, v] : totals) t[k] = v;
  const nlohmann::json record = {{"unit", unit}, {"files", files}, {"totals", t}};
  io::write_file_atomic(dir / record_name(unit, plan.units), record.dump(1) + "\n");
}

bool has_records(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / kUnitRecordDir, ec) && !fs::is_empty(dir / kUnitRecordDir, ec);
}

// OUT.partial while it is being assembled: removed on failure unless it holds finished units,
// which a --resume run keeps.
struct Assembly {
  fs::path path;
  bool done = false;
  ~Assembly() {
    if (done) return;
    std::error_code ec;
    if (has_records(path)) {
      spdlog::warn("kept {} with its finished units: run the same command with --resume to go on",
                   path.string());
    } else {
      fs::remove_all(path, ec);
    }
  }
};

void check_identity(const nlohmann::json& want, const nlohmann::json& have, const fs::path& where) {
  const std::string d = first_difference(want, have);
  if (!d.empty()) {
    throw UsageError(where.string() +
                     " was made by another scenario, seed, build, output options or sharding (" +
                     d + " differs); --resume continues only the same generation");
  }
}

// The identity of a finished dataset, from its manifest.
nlohmann::json manifest_identity(const nlohmann::json& m, const DatasetPlan& plan) {
  nlohmann::json header = nlohmann::json::object();
  for (auto it = plan.header.begin(); it != plan.header.end(); ++it) {
    if (m.contains(it.key())) header[it.key()] = m[it.key()];
  }
  const nlohmann::json shard = m.value("shard", nlohmann::json::object());
  return {{"header", header},
          {"units", shard.value("units", plan.units)},
          {"shard_index", shard.value("index", std::size_t{0})},
          {"shard_count", shard.value("count", std::size_t{1})}};
}

// The records of units [first, last) of a finished dataset when every file its manifest lists
// matches its hash and every unit has a valid record; nothing otherwise.
std::optional<std::vector<UnitRecord>> finished_dataset_records(const DatasetPlan& plan,
                                                                const fs::path& out,
                                                                const nlohmann::json& manifest,
                                                                std::size_t first,
                                                                std::size_t last) {
  std::map<std::string, FileEntry> checked;
  bool intact = true;
  for (const FileEntry& f : manifest_files(manifest, (out / "manifest.json").string())) {
    const fs::path p = out / f.path;
    if (!fs::is_regular_file(p)) {
      spdlog::warn("{}: listed in manifest.json but missing", p.string());
      intact = false;
    } else if (fs::file_size(p) != f.bytes || sha256_file(p) != f.sha256) {
      spdlog::warn("{}: does not match its SHA-256 in manifest.json", p.string());
      intact = false;
    } else {
      checked[f.path] = f;
    }
  }
  if (!intact) return std::nullopt;
  std::vector<UnitRecord> records;
  for (std::size_t u = first; u < last; ++u) {
    auto r = verified_record(plan, out, u, &checked);
    if (!r) return std::nullopt;
    // A file of generate's own that the manifest does not list lost its entry: a repair lists it
    // again. (A file no record names is not the dataset's, and is left alone.)
    std::vector<std::string> own{fs::path(record_name(u, plan.units)).generic_string()};
    for (const FileEntry& f : r->files) own.push_back(f.path);
    for (const std::string& f : own) {
      if (!checked.count(f)) {
        spdlog::warn("{}: made by generate but not listed in manifest.json", (out / f).string());
        intact = false;
      }
    }
    records.push_back(std::move(*r));
  }
  if (!intact) return std::nullopt;
  return records;
}

}  // namespace

ShardOptions resolve_shard(std::optional<std::size_t> index, std::size_t count, bool resume) {
  if (count == 0) throw UsageError("--shard-count must be at least 1");
  ShardOptions s;
  s.count = count;
  s.resume = resume;
  if (index) {
    s.index = *index;
  } else if (count > 1) {
    const char* slurm = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* k8s = std::getenv("JOB_COMPLETION_INDEX");
    if (slurm && *slurm) {
      s.index = parse_index(slurm, "SLURM_ARRAY_TASK_ID");
    } else if (k8s && *k8s) {
      s.index = parse_index(k8s, "JOB_COMPLETION_INDEX");
    } else {
      throw UsageError("--shard-count " + std::to_string(count) +
                       " needs --shard-index, or SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX set");
    }
  }
  if (s.index >= count) {
    throw UsageError("shard index " + std::to_string(s.index) + " is not below --shard-count " +
                     std::to_string(count) + " (indices run from 0)");
  }
  return s;
}

std::pair<std::size_t, std::size_t> shard_range(std::size_t units, std::size_t index,
                                                std::size_t count) {
  const std::size_t base = units / count, extra = units % count;
  const std::size_t first = index * base + std::min(index, extra);
  return {first, first + base + (index < extra ? 1 : 0)};
}

void check_output_folder(const fs::path& out, const ShardOptions& shard) {
  if (shard.resume) return;
  const fs::path partial = out.string() + ".partial";
  // symlink_status: a link to nothing is in the way too (the final rename would fail on it).
  if (fs::exists(fs::symlink_status(out))) {
    throw UsageError("--out " + out.string() +
                     " exists; statebench does not overwrite datasets: choose a new folder, or "
                     "pass --resume to verify it and make again what is missing or corrupt");
  }
  if (fs::exists(partial)) {
    throw UsageError(partial.string() +
                     " holds an interrupted generation: pass --resume to continue it, or remove "
                     "it to start over");
  }
}

GenerationResult generate_sharded(const DatasetPlan& plan, const fs::path& out,
                                  const ShardOptions& shard) {
  check_output_folder(out, shard);
  const fs::path partial = out.string() + ".partial";
  const nlohmann::json want = identity(plan, shard);
  GenerationResult result;
  std::tie(result.first, result.last) = shard_range(plan.units, shard.index, shard.count);
  // More shards than units: this one is empty. It is still written (the shared files and a
  // manifest), and merge takes it, so that a job array larger than the dataset does not fail.
  if (shard.count > 1 && result.first == result.last) {
    spdlog::warn(
        "shard {} of {} holds no {} (the dataset has {}, fewer than the {} shards): it "
        "is written empty, with the shared files and a manifest, and merge accepts it",
        shard.index, shard.count, plan.unit_name, plan.units, shard.count);
  }

  if (fs::exists(fs::symlink_status(out))) {
    if (fs::exists(partial)) {
      throw UsageError(out.string() + " and " + partial.string() +
                       " both exist; remove the one you do not want and run again");
    }
    if (!fs::is_directory(out) || !fs::exists(out / "manifest.json")) {
      throw UsageError("--out " + out.string() +
                       " is not a dataset that generate made (it has no " +
                       "manifest.json), so --resume has nothing to verify; choose a new folder");
    }
    const nlohmann::json manifest = read_json(out / "manifest.json");
    check_identity(want, manifest_identity(manifest, plan), out);
    if (const auto records =
            finished_dataset_records(plan, out, manifest, result.first, result.last)) {
      result.kept = records->size();
      result.untouched = true;
      for (const UnitRecord& r : *records) {
        for (const auto& [k, v] : r.totals) result.totals[k] += v;
      }
      return result;
    }
    // A repair remakes units and writes the manifest anew. A file the manifest does not list was
    // not made by generate: it would be deleted with its unit's folder, or listed as part of the
    // dataset. Refuse instead, and touch nothing.
    std::set<std::string> listed{"manifest.json"};
    for (const FileEntry& f : manifest_files(manifest, (out / "manifest.json").string())) {
      listed.insert(f.path);
    }
    std::vector<std::string> strays;
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      if (e.is_directory()) continue;
      const std::string rel = fs::relative(e.path(), out).generic_string();
      if (!listed.count(rel)) strays.push_back(rel);
    }
    if (!strays.empty()) {
      // A file that a unit's valid record names is generate's own; only its manifest entry was
      // lost, and the repair lists it again.
      std::set<std::string> recorded;
      for (std::size_t u = result.first; u < result.last; ++u) {
        if (const auto r = verified_record(plan, out, u)) {
          recorded.insert(fs::path(record_name(u, plan.units)).generic_string());
          for (const FileEntry& f : r->files) recorded.insert(f.path);
        }
      }
      strays.erase(std::remove_if(strays.begin(), strays.end(),
                                  [&](const std::string& f) { return recorded.count(f) > 0; }),
                   strays.end());
    }
    if (!strays.empty()) {
      std::sort(strays.begin(), strays.end());
      std::string names;
      for (std::size_t i = 0; i < strays.size() && i < 5; ++i) {
        names += (i ? ", " : "") + (out / strays[i]).string();
      }
      if (strays.size() > 5) names += " and " + std::to_string(strays.size() - 5) + " more";
      throw UsageError(out.string() + " needs repair, but holds " + std::to_string(strays.size()) +
                       " file" + (strays.size() == 1 ? "" : "s") +
                       " its manifest.json does not list (" + names +
                       "); generate --resume repairs only what it made: move " +
                       (strays.size() == 1 ? "it" : "them") + " away and run again");
    }
    spdlog::info("{}: repairing a finished dataset", out.string());
    fs::rename(out, partial);
  } else if (fs::exists(partial)) {
    // Its identity: generation.json, or — when a kill came between its removal and the rename —
    // the manifest written just before.
    if (fs::exists(partial / kGenerationFile)) {
      check_identity(want, read_json(partial / kGenerationFile), partial);
    } else if (fs::exists(partial / "manifest.json")) {
      check_identity(want, manifest_identity(read_json(partial / "manifest.json"), plan), partial);
    } else if (has_records(partial)) {
      throw UsageError(partial.string() +
                       " holds finished units but no record of the generation that made them; "
                       "remove it to start over");
    }
  }
  Assembly assembly{partial};
  fs::create_directories(partial);
  remove_interrupted_writes(partial);
  io::write_file_atomic(partial / kGenerationFile, want.dump(1) + "\n");
  plan.write_common(partial);

  std::map<std::string, FileEntry> known;
  auto add_known = [&](const UnitRecord& r) {
    for (const FileEntry& f : r.files) known[f.path] = f;
    for (const auto& [k, v] : r.totals) result.totals[k] += v;
  };
  std::vector<std::size_t> pending;
  for (std::size_t u = result.first; u < result.last; ++u) {
    if (auto r = shard.resume ? verified_record(plan, partial, u) : std::nullopt) {
      add_known(*r);
      ++result.kept;
    } else {
      pending.push_back(u);
    }
  }
  if (result.kept > 0) {
    spdlog::info("{}: {} {} verified and kept, {} to make", partial.string(), result.kept,
                 plan.unit_name, pending.size());
  }

  Progress progress("generate " + plan.unit_name, pending.size());
  const std::size_t batch = std::max<std::size_t>(1, plan.batch);
  for (std::size_t at = 0; at < pending.size(); at += batch) {
    const std::vector<std::size_t> units(
        pending.begin() + static_cast<std::ptrdiff_t>(at),
        pending.begin() + static_cast<std::ptrdiff_t>(std::min(pending.size(), at + batch)));
    for (std::size_t u : units) {
      fs::remove(partial / record_name(u, plan.units));
      for (const std::string& p : plan.unit_paths(u)) fs::remove_all(partial / p);
    }
    const auto totals = plan.make_units(units, partial);
    if (totals.size() != units.size()) throw std::logic_error("generation: totals per unit");
    for (std::size_t i = 0; i < units.size(); ++i) {
      UnitRecord r;
      write_record(plan, partial, units[i], totals[i], r);
      add_known(r);
      ++result.made;
    }
    progress.update(at + units.size());
  }
  progress.finish();

  // The manifest, last: the plan's header, the totals and, for a shard, where it sits.
  nlohmann::json header = plan.header;
  nlohmann::json summed = nlohmann::json::array();
  for (const auto& [k, v] : result.totals) {
    header[k] = v;
    summed.push_back(k);
  }
  if (shard.count > 1) {
    header["shard"] = {{"index", shard.index}, {"count", shard.count}, {"first", result.first},
                       {"last", result.last},  {"units", plan.units},  {"summed", summed}};
  }
  fs::remove(partial / kGenerationFile);
  const nlohmann::json manifest = make_manifest(partial, header, &known);
  io::write_file_atomic(partial / "manifest.json", manifest.dump(2) + "\n");
  fs::rename(partial, out);
  assembly.done = true;
  return result;
}

}  // namespace sb::tools
