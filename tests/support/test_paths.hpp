// Where tests find the repository, the real data and the statebench executable.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace sb::test {

// Repository root.
std::filesystem::path source_dir();
// ../shared/data/real (override with the environment variable STATEBENCH_SHARED_DIR, the folder
// holding data/real).
std::filesystem::path real_data_dir();
// The statebench executable built with the tests.
std::filesystem::path statebench_exe();
// A fresh empty folder for one test; every such folder is removed when the test program exits.
std::filesystem::path scratch_dir(const std::string& name);
// scratch_dir(name) holding a copy of the repository's arm specs in arms/: a models folder for
// sim::load_arm_spec and STATEBENCH_MODELS, for a test to change the copy.
std::filesystem::path copy_of_arm_specs(const std::string& name);

// Every regular file under dir (paths relative to it, with '/') and its bytes: two folders hold
// the same bytes exactly when their trees compare equal.
std::map<std::string, std::string> file_tree(const std::filesystem::path& dir);

// Runs a command line through /bin/sh; returns the exit code and captures stdout and stderr.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
CommandResult run_command(const std::string& command_line);

}  // namespace sb::test
