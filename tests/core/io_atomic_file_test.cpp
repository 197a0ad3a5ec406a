// Outputs that appear whole or not at all: one file (AtomicFile) and a set of files replaced
// together (rename_all_or_none).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <map>
#include <string>

#include "core/io/atomic_file.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace fs = std::filesystem;
using sb::io::StagedFile;

TEST(IoAtomicFile, AWriterThatNeverCommitsLeavesTheOldFileAndNoPartial) {
  const fs::path dir = sb::test::scratch_dir("atomic-uncommitted");
  const fs::path target = dir / "out.txt";
  sb::test::spit(target, "old");
  {
    sb::io::AtomicFile f(target);
    f.stream() << "new, never committed";
  }
  EXPECT_EQ(sb::test::slurp(target), "old");
  const std::map<std::string, std::string> expected = {{"out.txt", "old"}};
  EXPECT_EQ(sb::test::file_tree(dir), expected);  // no partial file of any name
}

TEST(IoAtomicFile, AFileThatHasThePartialNameAlreadyIsNeverOpenedOrReplaced) {
  // "<target>.partial" was once the fixed name of the partial file, opened with truncation and
  // renamed away: a user's file of that name was lost on every write.
  const fs::path dir = sb::test::scratch_dir("atomic-taken");
  const fs::path target = dir / "out.txt";
  sb::test::spit(dir / "out.txt.partial", "the user's own file");
  {
    sb::io::AtomicFile f(target);
    f.stream() << "new";
    f.commit();
  }
  {
    sb::io::AtomicFile f(target);
    f.stream() << "never committed";
  }
  const std::map<std::string, std::string> expected = {{"out.txt", "new"},
                                                       {"out.txt.partial", "the user's own file"}};
  EXPECT_EQ(sb::test::file_tree(dir), expected);
}

TEST(IoAtomicFile, ASetOfFilesReplacesItsTargetsAndLeavesNothingAside) {
  const fs::path dir = sb::test::scratch_dir("atomic-set");
  sb::test::spit(dir / "a", "old a");
  sb::test::spit(dir / "a.previous", "the user's own file");  // the aside name is taken
  sb::test::spit(dir / "a.new", "new a");
  sb::test::spit(dir / "b.new", "new b");  // b does not exist yet
  sb::io::rename_all_or_none({{dir / "a.new", dir / "a"}, {dir / "b.new", dir / "b"}});
  const std::map<std::string, std::string> expected = {
      {"a", "new a"}, {"a.previous", "the user's own file"}, {"b", "new b"}};
  EXPECT_EQ(sb::test::file_tree(dir), expected);
}

TEST(IoAtomicFile, AFailedRenameInTheMiddlePutsEveryTargetBack) {
  const fs::path dir = sb::test::scratch_dir("atomic-undo");
  sb::test::spit(dir / "a", "old a");
  sb::test::spit(dir / "a.new", "new a");
  sb::test::spit(dir / "b", "old b");  // its staged file is gone: the rename onto b fails after
                                       // a has been replaced and b moved aside
  sb::test::spit(dir / "c", "old c");
  sb::test::spit(dir / "c.new", "new c");
  const std::map<std::string, std::string> before = sb::test::file_tree(dir);
  const std::string error = sb::test::input_error_of([&] {
    sb::io::rename_all_or_none(
        {{dir / "a.new", dir / "a"}, {dir / "b.new", dir / "b"}, {dir / "c.new", dir / "c"}});
  });
  EXPECT_NE(error.find((dir / "b").string()), std::string::npos) << error;
  EXPECT_NE(error.find("cannot move the finished file in place"), std::string::npos) << error;
  EXPECT_NE(error.find("nothing was replaced"), std::string::npos) << error;
  EXPECT_EQ(sb::test::file_tree(dir), before);
}

TEST(IoAtomicFile, AFolderInATargetsPlaceIsNeverMovedOrReplaced) {
  const fs::path dir = sb::test::scratch_dir("atomic-folder");
  sb::test::spit(dir / "a", "old a");
  sb::test::spit(dir / "a.new", "new a");
  fs::create_directories(dir / "b");
  sb::test::spit(dir / "b" / "kept", "the user's file");
  sb::test::spit(dir / "b.new", "new b");
  const std::map<std::string, std::string> before = sb::test::file_tree(dir);
  const std::string error = sb::test::input_error_of([&] {
    sb::io::rename_all_or_none({{dir / "a.new", dir / "a"}, {dir / "b.new", dir / "b"}});
  });
  EXPECT_NE(error.find("is a folder"), std::string::npos) << error;
  EXPECT_EQ(sb::test::file_tree(dir), before);
  EXPECT_FALSE(fs::exists(dir / "b.previous"));
}

// The rename put a regular file in place of a device, FIFO or socket, deleting it (as root,
// `--out /dev/null --force` replaced /dev/null). Such a target, or a link to one, is refused.
TEST(IoAtomicFile, ADeviceFifoOrSocketInATargetsPlaceIsNeverReplaced) {
  const fs::path dir = sb::test::scratch_dir("atomic-fifo");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  fs::create_symlink(dir / "fifo", dir / "link");
  for (const char* name : {"fifo", "link"}) {
    const std::string error =
        sb::test::input_error_of([&] { sb::io::write_file_atomic(dir / name, "new"); });
    EXPECT_NE(error.find((dir / name).string() + ": is a device, FIFO or socket"),
              std::string::npos)
        << error;
  }
  sb::test::spit(dir / "a.new", "new a");
  sb::test::spit(dir / "b.new", "new b");
  const std::string error = sb::test::input_error_of([&] {
    sb::io::rename_all_or_none({{dir / "a.new", dir / "a"}, {dir / "b.new", dir / "fifo"}});
  });
  EXPECT_NE(error.find("is a device, FIFO or socket"), std::string::npos) << error;
  EXPECT_TRUE(fs::is_fifo(dir / "fifo"));
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_EQ(sb::test::slurp(dir / "a.new"), "new a");
}
