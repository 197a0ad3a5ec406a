// Output files that appear whole or not at all.
//
// Writers stream into a partial file beside the target, "<target>.<pid>-<n>.partial", a name of
// its own (created exclusively, so no file that is already there is ever opened or replaced), and
// rename it onto the target on commit(). If the writer throws, or commit() is never reached, the
// destructor removes the partial file, so a failed write leaves no half-written output behind.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace sb::io {

// Creates, exclusively, a file (folder = false) or an empty folder beside `target`, named
// "<target>.<pid>-<n>.partial": a name nothing had, so nothing already there is ever touched.
// Returns its path. Throws InputError naming `target` when none can be made (a folder that is
// not writable).
std::filesystem::path create_partial(const std::filesystem::path& target, bool folder);

class AtomicFile {
 public:
  // Creates the target's folder if needed. Every failure (a parent that is a regular file, no
  // permission, a target that is a device, FIFO or socket) is an InputError naming the target.
  explicit AtomicFile(std::filesystem::path target, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, checks the stream and renames the partial file onto the target. Throws InputError
  // naming the target when the disk write failed.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path partial_;
  std::ofstream out_;
  bool committed_ = false;
};

// One finished file (written whole, e.g. by an AtomicFile) and the target it replaces.
struct StagedFile {
  std::filesystem::path staged;
  std::filesystem::path target;
};

// Renames every staged file onto its target, all or none. A target that exists is first moved
// aside (to "<target>.previous", or ".previous.N" where that name is taken) and removed once every
// file is in place. A target that is a folder is refused. If a rename fails, what was moved is put
// back: the targets hold what they held before, the staged files are where they were, and an
// InputError names the target that failed. A target that is a device, FIFO or socket is refused.
void rename_all_or_none(const std::vector<StagedFile>& files);

// Writes bytes to path through an AtomicFile.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// Reads a whole file. Throws InputError naming the file when it is missing, is a folder or
// cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace sb::io
