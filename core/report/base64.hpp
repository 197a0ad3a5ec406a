// Base64 (RFC 4648 section 4, standard alphabet, '=' padding, no line breaks), used to embed PNG
// figures in self-contained HTML reports as data: URIs.
//
// Written here rather than taken from a Debian package on purpose (checked on Debian 12):
// - libb64-dev (1.2) inserts a '\n' every 72 characters and after the last block, fixed at its
//   build time; RFC 4648 section 3.1 forbids line feeds unless the format asks for them, so every
//   result would need a second pass. It ships no CMake or pkg-config file and is unmaintained
//   upstream since 2013.
// - libbaseencode-dev (1.0.15) rejects empty input and treats its input as a NUL-terminated string,
//   so binary data such as PNG bytes that contain a 0 byte fails, and its decoder returns no
//   length.
// Encoding is some 30 lines and the RFC test vectors pin it down completely.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sb::report {

// Base64 text of size bytes at data: 4 characters for every 3 bytes, the last group padded with
// '='. The result is 4 * ceil(size / 3) characters long; an empty input gives "". data may be null
// when size is 0.
std::string base64_encode(const std::uint8_t* data, std::size_t size);
std::string base64_encode(std::string_view bytes);
std::string base64_encode(const std::vector<std::uint8_t>& bytes);

// Bytes of a base64 text written as base64_encode writes it (standard alphabet, padded, no
// whitespace). Throws InputError naming the character offset when the text has a length that is
// not a multiple of 4, a character outside the alphabet, or padding anywhere but at the end.
std::vector<std::uint8_t> base64_decode(std::string_view text);

}  // namespace sb::report
