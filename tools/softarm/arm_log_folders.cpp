#include "tools/softarm/arm_log_folders.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/io/arm_log.hpp"
#include "core/types/arm_configuration.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> sorted_entries(const fs::path& dir, bool folders) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (folders ? e.is_directory() : (e.is_regular_file() && e.path().extension() == ".csv")) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

ArmLogFolders read_arm_log_folders(const fs::path& dir, const std::string& expected) {
  if (!fs::is_directory(dir)) {
    throw InputError::in_file(dir.string(), "no such folder; expected " + expected);
  }
  ArmLogFolders out;
  for (const fs::path& folder : sorted_entries(dir, true)) {
    const std::string name = folder.filename().string();
    parse_arm_configuration(name, folder.string() + ": folder name");
    const std::vector<fs::path> files = sorted_entries(folder, false);
    if (files.empty()) {
      throw InputError::in_file(folder.string(),
                                "holds no .csv arm logs; expected at least one log of " + name);
    }
    std::vector<ArmLog> logs;
    for (const fs::path& f : files) {
      ArmLog log = io::read_arm_log(f);
      if (log.configuration == kUnknownArmConfiguration) {
        throw InputError::at_line(f.string(), log.sample_lines.front(), 0,
                                  "a log of the unknown configuration in the folder of "
                                  "configuration " +
                                      name + "; write " + name +
                                      " in its configuration column if that arm recorded it, "
                                      "or take the log out of the folder");
      }
      if (log.configuration != name) {
        throw InputError::at_line(f.string(), log.sample_lines.front(), 0,
                                  "a log of configuration " + log.configuration +
                                      " in the folder of configuration " + name +
                                      "; expected only logs of " + name +
                                      " there: move it to the folder of " + log.configuration);
      }
      logs.push_back(std::move(log));
    }
    out.configurations.push_back(name);
    out.logs.push_back(std::move(logs));
    out.files.push_back(files);
  }
  if (out.configurations.empty()) {
    throw InputError::in_file(dir.string(), "holds no configuration folders; expected " + expected);
  }
  return out;
}

std::vector<std::size_t> listed_configurations(const ArmLogFolders& folders, const fs::path& dir,
                                               const std::vector<std::string>& names) {
  std::vector<std::size_t> out;
  for (const std::string& configuration : folders.configurations) {
    const auto it = std::find(names.begin(), names.end(), configuration);
    if (it == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw InputError::in_file((dir / configuration).string(),
                                "logs of configuration " + configuration +
                                    ", which softarm.configurations does not name (" + known + ")");
    }
    out.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  return out;
}

std::vector<fs::path> all_files(const ArmLogFolders& folders) {
  std::vector<fs::path> out;
  for (const auto& v : folders.files) out.insert(out.end(), v.begin(), v.end());
  return out;
}

}  // namespace sb::tools
