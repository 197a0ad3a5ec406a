// Shared plumbing of the libFuzzer targets (docs/fuzzing.md).
//
// Every statebench reader takes a path, so a target writes the fuzzer's bytes to a file in a
// per-process scratch folder (under std::filesystem::temp_directory_path()) and calls the reader
// on it. sb::InputError is the expected outcome of bad input; its message must name the file.
// Anything else -- another exception type, an InputError that does not name the file, a crash, a
// sanitizer report -- aborts, which libFuzzer records as a crash and saves the input.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace sb::fuzz {

// statebench-fuzz-<pid> in the temporary folder, created on first use, removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("statebench-fuzz-" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return d;
  }();
  return dir;
}

// Replaces path's contents with size bytes from data.
inline void write_bytes(const std::filesystem::path& path, const std::uint8_t* data,
                        std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

[[noreturn]] inline void fail(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz: %s: %.*s\n", what, static_cast<int>(detail.size()), detail.data());
  std::abort();
}

// Runs read(); returns true when it succeeded, false when it threw an InputError whose message
// holds one of `named` (the file name the reader was given, or another source of its input, such
// as a "--set" override). Aborts on anything else.
template <class Read>
bool expect_input_error(const std::vector<std::string>& named, Read&& read) {
  try {
    read();
    return true;
  } catch (const sb::InputError& e) {
    const std::string_view what(e.what());
    bool found = false;
    for (const auto& n : named) found = found || what.find(n) != std::string_view::npos;
    if (!found) fail("InputError without the file name", e.what());
    return false;
  } catch (const std::exception& e) {
    fail("exception other than sb::InputError", e.what());
  } catch (...) {
    fail("exception other than sb::InputError", "(not a std::exception)");
  }
}

template <class Read>
bool expect_input_error(const std::string& named, Read&& read) {
  return expect_input_error(std::vector<std::string>{named}, std::forward<Read>(read));
}

// Writes the input to scratch_dir()/file_name; returns that path.
inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size,
                                        const char* file_name) {
  const std::filesystem::path path = scratch_dir() / file_name;
  write_bytes(path, data, size);
  return path;
}

}  // namespace sb::fuzz
