#include "core/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/error.hpp"

namespace sb::io {

namespace {

constexpr const char* kNotRegular =
    "is a device, FIFO or socket; outputs are written as regular files, never in place of one";

}  // namespace

std::filesystem::path create_partial(const std::filesystem::path& target, bool folder) {
  // O_EXCL (and mkdir) fail on a name that is taken, so nothing already there is opened,
  // truncated, entered or replaced; the mode is the umask's, as the target's would be. The
  // process id keeps concurrent writers apart, the counter a process's own writers.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0;; ++attempt) {
    char tag[32];
    std::snprintf(tag, sizeof tag, ".%x-%x.partial", static_cast<unsigned>(::getpid()),
                  counter.fetch_add(1));
    const std::string name = target.string() + tag;
    const int made = folder ? ::mkdir(name.c_str(), 0777)
                            : ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (made >= 0) {
      if (!folder) ::close(made);
      return name;
    }
    if (errno != EEXIST || attempt == 1000) {
      throw InputError::in_file(target.string(), std::string("cannot create its partial ") +
                                                     (folder ? "folder: " : "file: ") +
                                                     std::strerror(errno));
    }
  }
}

AtomicFile::AtomicFile(std::filesystem::path target, bool binary) : target_(std::move(target)) {
  // The rename would put a regular file in place of a device, FIFO or socket, deleting it (as
  // root: /dev/null), or in place of a link to one (/dev/stdout).
  std::error_code special_ec;
  if (std::filesystem::is_other(std::filesystem::status(target_, special_ec))) {
    throw InputError::in_file(target_.string(), kNotRegular);
  }
  if (target_.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(target_.parent_path(), ec);
    if (ec) {
      throw InputError::in_file(target_.string(), "cannot create its folder: " + ec.message() +
                                                      " (check that every parent is a folder)");
    }
  }
  partial_ = create_partial(target_, false);
  out_.open(partial_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) {
    const int err = errno;
    std::error_code ec;
    std::filesystem::remove(partial_, ec);
    throw InputError::in_file(target_.string(),
                              std::string("cannot open for writing: ") + std::strerror(err));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(partial_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw InputError::in_file(target_.string(), "write failed (disk full?)");
  std::error_code ec;
  std::filesystem::rename(partial_, target_, ec);
  if (ec) {
    throw InputError::in_file(target_.string(),
                              "cannot move the finished file in place: " + ec.message());
  }
  committed_ = true;
}

namespace {

std::filesystem::path free_name(const std::filesystem::path& base) {
  std::filesystem::path p = base.string() + ".previous";
  for (int n = 1;
       std::filesystem::symlink_status(p).type() != std::filesystem::file_type::not_found; ++n) {
    p = base.string() + ".previous." + std::to_string(n);
  }
  return p;
}

}  // namespace

void rename_all_or_none(const std::vector<StagedFile>& files) {
  namespace fs = std::filesystem;
  struct Done {
    fs::path aside;  // empty: the target did not exist
    bool placed = false;
  };
  std::vector<Done> done;
  done.reserve(files.size());
  const auto undo = [&] {
    for (std::size_t i = done.size(); i-- > 0;) {
      std::error_code ec;
      if (done[i].placed) fs::rename(files[i].target, files[i].staged, ec);
      if (!done[i].aside.empty()) fs::rename(done[i].aside, files[i].target, ec);
    }
  };
  for (const StagedFile& f : files) {
    done.emplace_back();
    std::error_code ec;
    const fs::file_type type = fs::symlink_status(f.target, ec).type();
    if (type == fs::file_type::directory) {
      undo();
      throw InputError::in_file(f.target.string(),
                                "is a folder, expected a file; nothing was replaced");
    }
    if (fs::is_other(fs::status(f.target, ec))) {
      undo();
      throw InputError::in_file(f.target.string(),
                                std::string(kNotRegular) + "; nothing was replaced");
    }
    if (type != fs::file_type::not_found) {
      const fs::path aside = free_name(f.target);
      fs::rename(f.target, aside, ec);
      if (ec) {
        undo();
        throw InputError::in_file(f.target.string(), "cannot move the old file aside: " +
                                                         ec.message() + "; nothing was replaced");
      }
      done.back().aside = aside;
    }
    fs::rename(f.staged, f.target, ec);
    if (ec) {
      undo();
      throw InputError::in_file(f.target.string(), "cannot move the finished file in place: " +
                                                       ec.message() + "; nothing was replaced");
    }
    done.back().placed = true;
  }
  for (const Done& d : done) {
    std::error_code ec;
    if (!d.aside.empty()) fs::remove(d.aside, ec);
  }
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile f(path);
  f.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.commit();
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) {
    throw InputError::in_file(path.string(), "no such file");
  }
  if (ec) throw InputError::in_file(path.string(), "cannot read: " + ec.message());
  if (std::filesystem::is_directory(status)) {
    throw InputError::in_file(path.string(), "is a directory, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError::in_file(path.string(),
                              std::string("cannot open for reading: ") + std::strerror(errno));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError::in_file(path.string(), "read failed");
  return ss.str();
}

}  // namespace sb::io
