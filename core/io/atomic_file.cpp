#include "core/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <sstream>

#include "core/error.hpp"

namespace sb::io {

AtomicFile::AtomicFile(std::filesystem::path target, bool binary)
    : target_(std::move(target)), partial_(target_.string() + ".partial") {
  if (target_.has_parent_path()) std::filesystem::create_directories(target_.parent_path());
  out_.open(partial_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) {
    throw InputError::in_file(target_.string(),
                              std::string("cannot open for writing: ") + std::strerror(errno));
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
  std::filesystem::rename(partial_, target_);
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile f(path);
  f.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.commit();
}

std::string read_file(const std::filesystem::path& path) {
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
