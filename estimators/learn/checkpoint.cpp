#include "estimators/learn/checkpoint.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/sha256.hpp"

namespace sb::learn {

namespace {

constexpr const char* kMagic = "statebench-checkpoint 1";
constexpr const char* kSizeKey = "tensor_bytes";
constexpr const char* kDigestKey = "tensor_sha256";

bool valid_key(const std::string& key) {
  if (key.empty()) return false;
  for (char c : key) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

const std::string& Checkpoint::get(const std::string& key) const {
  const auto it = meta.find(key);
  if (it == meta.end()) {
    throw InputError::in_file(source, "weights file has no '" + key + "' entry in its header");
  }
  return it->second;
}

double Checkpoint::number(const std::string& key) const {
  const std::string& text = get(key);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value)) {
    throw InputError::in_file(source,
                              "header entry " + key + "='" + text + "' is not a finite number");
  }
  return value;
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  std::string header = std::string(kMagic) + "\n";
  for (const auto& [key, value] : checkpoint.meta) {
    if (!valid_key(key) || key == kSizeKey || key == kDigestKey) {
      throw std::invalid_argument("checkpoint: key '" + key +
                                  "' is reserved or not [A-Za-z0-9_.-]+");
    }
    if (value.find('\n') != std::string::npos) {
      throw std::invalid_argument("checkpoint: value of '" + key + "' holds a newline");
    }
    header += key + "=" + value + "\n";
  }
  header += std::string(kSizeKey) + "=" + std::to_string(checkpoint.tensors.size()) + "\n";
  header += std::string(kDigestKey) + "=" + io::sha256_hex(checkpoint.tensors) + "\n\n";
  io::write_file_atomic(path, header + checkpoint.tensors);
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string bytes = io::read_file(path);
  const std::string file = path.string();
  Checkpoint out;
  out.source = file;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  auto next_line = [&](std::string& line) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) return false;
    line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    return true;
  };
  std::string line;
  if (!next_line(line) || line != kMagic) {
    throw InputError::in_file(file, "not a statebench weights file (expected the first line '" +
                                        std::string(kMagic) + "')");
  }
  while (true) {
    if (!next_line(line)) {
      throw InputError::at_line(file, line_no + 1, 0, "header ends without its blank line");
    }
    if (line.empty()) break;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos || !valid_key(line.substr(0, eq))) {
      throw InputError::at_line(file, line_no, 1, "expected key=value, found '" + line + "'");
    }
    out.meta[line.substr(0, eq)] = line.substr(eq + 1);
  }
  const double declared = out.number(kSizeKey);
  out.meta.erase(kSizeKey);
  const std::size_t have = bytes.size() - pos;
  if (declared < 0 || static_cast<std::size_t>(declared) != have) {
    throw InputError::at_byte(
        file, pos,
        "header declares " + std::to_string(static_cast<long long>(declared)) +
            " tensor bytes, the file holds " + std::to_string(have) + " (truncated or corrupt)");
  }
  out.tensors = bytes.substr(pos);
  // Files written before the digest was recorded have none; every file written since has one.
  const auto digest = out.meta.find(kDigestKey);
  if (digest != out.meta.end()) {
    if (io::sha256_hex(out.tensors) != digest->second) {
      throw InputError::at_byte(file, pos,
                                "the tensor bytes do not match the header's tensor_sha256 (the "
                                "file is damaged)");
    }
    out.meta.erase(digest);
  }
  return out;
}

Checkpoint read_checkpoint(const std::filesystem::path& path, const std::string& format,
                           const std::string& what) {
  Checkpoint ck = read_checkpoint(path);
  if (ck.get("format") != format) {
    throw InputError::in_file(path.string(), "format '" + ck.get("format") + "' is not '" + format +
                                                 "' (not a " + what + " weights file)");
  }
  return ck;
}

}  // namespace sb::learn
