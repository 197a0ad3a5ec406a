// Arm logs on disk kept by configuration: DIR/<configuration>/*.csv (docs/arm-log.md), the layout
// of the calibration, validation and training folders that `statebench generate` writes and of
// recorded sweeps a scenario scores the classifier on (softarm.classification.logs).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/types/arm_sample.hpp"

namespace sb::tools {

struct ArmLogFolders {
  std::vector<std::string> configurations;  // the folder names, in sorted (byte) order
  std::vector<std::vector<ArmLog>> logs;    // per configuration, in file-name order
  std::vector<std::vector<std::filesystem::path>> files;  // the same, their paths
};

// Reads every DIR/<configuration>/*.csv. Throws InputError naming DIR when it is not a folder
// ("no such folder; expected <expected>") or holds no configuration folder; naming a folder whose
// name is not a configuration or that holds no .csv file; and naming the file (and line) for a
// log that does not read or is of another configuration than its folder.
ArmLogFolders read_arm_log_folders(const std::filesystem::path& dir, const std::string& expected);

// The index in `names` (softarm.configurations) of each folder's configuration. Throws InputError
// naming DIR/<configuration> for a folder of a configuration that `names` does not list.
std::vector<std::size_t> listed_configurations(const ArmLogFolders& folders,
                                               const std::filesystem::path& dir,
                                               const std::vector<std::string>& names);

// Every file of the folders, configurations in order.
std::vector<std::filesystem::path> all_files(const ArmLogFolders& folders);

}  // namespace sb::tools
