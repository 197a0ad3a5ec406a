#include "tests/support/test_paths.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace sb::test {

std::filesystem::path source_dir() { return STATEBENCH_SOURCE_DIR; }

std::filesystem::path real_data_dir() {
  if (const char* env = std::getenv("STATEBENCH_SHARED_DIR")) {
    return std::filesystem::path(env) / "data" / "real";
  }
  return std::filesystem::path(STATEBENCH_SHARED_DIR) / "data" / "real";
}

std::filesystem::path statebench_exe() { return STATEBENCH_EXE; }

namespace {
// Every scratch folder of this process, removed when the test program exits.
std::vector<std::filesystem::path>& scratch_dirs() {
  static std::vector<std::filesystem::path> dirs;
  return dirs;
}
void remove_scratch_dirs() {
  std::error_code ec;
  for (const auto& d : scratch_dirs()) std::filesystem::remove_all(d, ec);
}
}  // namespace

std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("statebench-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  if (scratch_dirs().empty()) std::atexit(remove_scratch_dirs);
  scratch_dirs().push_back(dir);
  return dir;
}

std::filesystem::path copy_of_arm_specs(const std::string& name) {
  const auto dir = scratch_dir(name);
  std::filesystem::create_directories(dir / "arms");
  for (const auto& entry : std::filesystem::directory_iterator(source_dir() / "models" / "arms"))
    std::filesystem::copy_file(entry.path(), dir / "arms" / entry.path().filename());
  return dir;
}

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

std::map<std::string, std::string> file_tree(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) {
      out[std::filesystem::relative(e.path(), dir).generic_string()] = slurp(e.path());
    }
  }
  return out;
}

CommandResult run_command(const std::string& command_line) {
  const auto dir = scratch_dir("cmd");
  const auto out = dir / "stdout";
  const auto err = dir / "stderr";
  const std::string full =
      command_line + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(full.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace sb::test
