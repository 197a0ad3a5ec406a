// SHA-256 digests (OpenSSL's EVP), as lower-case hex: of bytes in memory, or of a file read in
// blocks. Dataset manifests and the tensor bytes of weights files are checked with them.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace sb::io {

std::string sha256_hex(std::string_view bytes);
// Throws InputError naming the file when it cannot be opened.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace sb::io
