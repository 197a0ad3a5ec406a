// Progress of long work on stderr: a bar redrawn in place on a terminal, a log line every 10 %
// otherwise (CI logs stay short).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace sb::tools {

class Progress {
 public:
  Progress(std::string what, std::size_t total);
  ~Progress();
  // Marks `done` of `total` finished.
  void update(std::size_t done);
  void finish();

 private:
  std::string what_;
  std::size_t total_;
  std::size_t last_decile_ = 0;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sb::tools
