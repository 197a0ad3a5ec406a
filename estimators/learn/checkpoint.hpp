// Weights files: a small text header of key=value metadata followed by the serialised tensors.
//
//   statebench-checkpoint 1\n
//   key=value\n ...            (keys: [A-Za-z0-9_.-]+, values: any text without a newline)
//   tensor_bytes=N\n           (written by write_checkpoint after the others)
//   tensor_sha256=HEX\n        (the SHA-256 of the tensor bytes; files written before it have none)
//   \n                         (blank line: end of the header)
//   N bytes of tensors         (LibTorch's archive format, opaque here)
//
// The header stays readable with `head`, so a file tells what it was trained on without LibTorch.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace sb::learn {

struct Checkpoint {
  std::map<std::string, std::string> meta;  // without tensor_bytes and tensor_sha256 (added and
                                            // checked here)
  std::string tensors;                      // opaque bytes from the network's save()

  // Value of a key. Throws InputError naming source and the key when it is missing.
  const std::string& get(const std::string& key) const;
  // Value as a number (finite). Throws InputError naming source, key and value otherwise.
  double number(const std::string& key) const;

  std::string source;  // file it was read from (for error messages); empty when built in memory
};

// Writes atomically (AtomicFile). Throws InputError naming the file when it cannot be written, and
// std::invalid_argument for a key or value that the format cannot hold.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

// Throws InputError naming the file when it is missing, is not a statebench checkpoint, has a
// malformed header line (with its line number), is truncated (with the byte counts) or its tensor
// bytes do not match their recorded SHA-256 (with the byte offset where they start).
Checkpoint read_checkpoint(const std::filesystem::path& path);

// As above, and throws InputError naming the file when its `format` key is not `format`:
// "format 'F' is not 'FORMAT' (not a WHAT weights file)".
Checkpoint read_checkpoint(const std::filesystem::path& path, const std::string& format,
                           const std::string& what);

}  // namespace sb::learn
