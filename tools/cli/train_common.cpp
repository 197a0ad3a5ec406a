#include "tools/cli/train_common.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"
#include "tools/generate/manifest.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

std::string data_hash(const fs::path& data, const std::vector<fs::path>& files) {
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
  // symlink_status: a link to nothing is the user's too, and the rename would replace it.
  std::error_code ec;
  if (fs::exists(fs::symlink_status(file, ec)) && !force) {
    throw UsageError(what + " exists; pass --force to replace it");
  }
}

void check_output_folder(const fs::path& dir, const std::string& what) {
  // The nearest part of dir that exists; status reports a path through a regular file (ENOTDIR)
  // as not found, so the walk stops at that file.
  fs::path at = dir.empty() ? fs::path(".") : dir;
  fs::file_status st;
  for (;;) {
    std::error_code ec;
    st = fs::status(at, ec);
    if (st.type() == fs::file_type::not_found && fs::is_symlink(fs::symlink_status(at, ec))) {
      throw UsageError(what + ": " + at.string() + " is a link to " +
                       fs::read_symlink(at, ec).string() + ", which does not exist");
    }
    if (st.type() != fs::file_type::not_found) {
      if (ec) throw UsageError(what + ": cannot look at " + at.string() + ": " + ec.message());
      break;
    }
    const fs::path up = at.parent_path();
    if (!up.empty() && up != at) {
      at = up;
    } else if (at != ".") {
      at = ".";
    } else {
      throw UsageError(what + ": the working folder no longer exists");
    }
  }
  if (!fs::is_directory(st)) {
    throw UsageError(what + ": " + at.string() +
                     " is not a folder; name a folder, or a path that does not exist yet");
  }
  if (::access(at.c_str(), W_OK | X_OK) != 0) {
    throw UsageError(what + ": cannot write in " + at.string() + ": " + std::strerror(errno));
  }
}

void check_output_file(const fs::path& file, const std::string& what, bool force) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) {
    throw UsageError(what + " is a folder; name the file to write (a new path in it, say)");
  }
  if (fs::is_other(fs::status(file, ec))) {
    throw UsageError(what + " is a device, FIFO or socket; name a regular file to write");
  }
  refuse_overwrite(file, what, force);
  check_output_folder(file.parent_path(), what);
}

void refuse_input_as_output(const fs::path& file, const std::string& what,
                            const std::vector<fs::path>& inputs, const std::string& inputs_what) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return;
  for (const fs::path& in : inputs) {
    std::error_code same_ec;
    if (fs::equivalent(file, in, same_ec)) {
      throw UsageError(what + " would replace " + in.string() + ", which this command reads (" +
                       inputs_what + "); name another file for the output");
    }
  }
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
