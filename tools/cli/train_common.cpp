#include "tools/cli/train_common.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "tools/generate/manifest.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

std::string data_hash(const fs::path& data, const std::vector<fs::path>& files) {
  const fs::path manifest = data / "manifest.json";
  if (fs::is_regular_file(manifest)) return sha256_file(manifest);
  std::vector<std::string> lines;
  for (const fs::path& f : files) {
    lines.push_back(fs::relative(f, data).generic_string() + " " + sha256_file(f) + "\n");
  }
  std::sort(lines.begin(), lines.end());
  std::string list;
  for (const auto& l : lines) list += l;
  return sha256_hex(list);
}

std::string percent(double score) {
  if (!std::isfinite(score)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f %%", 100.0 * score);
  return buf;
}

void refuse_overwrite(const fs::path& file, const std::string& what, bool force) {
  if (fs::exists(file) && !force) throw UsageError(what + " exists; pass --force to replace it");
}

learn::FitProgressCallback epoch_progress(const std::string& what, std::unique_ptr<Progress>& bar) {
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  return [what, tty, &bar, epoch = 0](const learn::FitProgress& p) mutable {
    if (tty && p.epoch != epoch) {
      if (bar) bar->finish();
      bar = std::make_unique<Progress>(
          what + " epoch " + std::to_string(p.epoch) + "/" + std::to_string(p.epochs),
          static_cast<std::size_t>(p.batches));
      epoch = p.epoch;
    }
    if (bar) bar->update(static_cast<std::size_t>(p.batch));
    if (!p.epoch_done) return;
    if (bar) bar->finish();
    if (p.improved || p.epoch % 10 == 0 || p.epoch == p.epochs) {
      spdlog::info("{} epoch {}: train loss {:.5f}, validation loss {:.5f}{}", what, p.epoch,
                   p.train_loss, p.validation_loss, p.improved ? " (best)" : "");
    }
  };
}

}  // namespace sb::tools
