#include "tools/cli/progress.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace sb::tools {

Progress::Progress(std::string what, std::size_t total)
    : what_(std::move(what)),
      total_(total),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (!finished_ && tty_) std::fputc('\n', stderr);
}

void Progress::update(std::size_t done) {
  if (total_ == 0) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = static_cast<double>(done) / static_cast<double>(total_);
  const double eta = done > 0 ? elapsed * (1.0 / frac - 1.0) : 0.0;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, ' ');
    std::fprintf(stderr, "\r%s [%s] %zu/%zu  %.1f s, %.1f s left ", what_.c_str(), bar.c_str(),
                 done, total_, elapsed, eta);
    std::fflush(stderr);
    return;
  }
  const std::size_t decile = done * 10 / total_;
  if (decile > last_decile_) {
    last_decile_ = decile;
    spdlog::info("{}: {}/{} ({:.1f} s, {:.1f} s left)", what_, done, total_, elapsed, eta);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (tty_) std::fputc('\n', stderr);
}

}  // namespace sb::tools
