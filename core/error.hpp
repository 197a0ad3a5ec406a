// Errors that statebench reports to users.
//
// InputError: a file or value given by the user is wrong. The message names the file and the line
// and column (text formats) or the byte offset (binary formats). The CLI maps it to exit code 2.
// UsageError: the command line itself is wrong (exit code 2 as well).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace sb {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}

  // "FILE:LINE:COLUMN: MESSAGE" (line and column count from 1; column 0 omits it).
  static InputError at_line(const std::string& file, std::size_t line, std::size_t column,
                            const std::string& message) {
    std::string where = file + ":" + std::to_string(line);
    if (column > 0) where += ":" + std::to_string(column);
    return InputError(where + ": " + message);
  }

  // "FILE: byte OFFSET: MESSAGE".
  static InputError at_byte(const std::string& file, std::uint64_t offset,
                            const std::string& message) {
    return InputError(file + ": byte " + std::to_string(offset) + ": " + message);
  }

  // "FILE: MESSAGE", for errors that concern a whole file (missing, unreadable).
  static InputError in_file(const std::string& file, const std::string& message) {
    return InputError(file + ": " + message);
  }
};

class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace sb
