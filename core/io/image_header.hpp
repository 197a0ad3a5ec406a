// The size an image file declares in its header (PNG IHDR, JPEG SOFn), read before decoding so
// that a few bytes claiming a gigapixel image are rejected instead of allocated.
//
// Internal to core/io (the sonar image-log reader uses it).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace sb::io::detail {

struct DeclaredImage {
  const char* format = "";  // "PNG" or "JPEG"
  std::uint64_t width = 0, height = 0;
  std::uint64_t header_offset = 0;  // byte of the width/height fields
  // Most pixels a well-formed file of this size can code. PNG: the zlib bound (a deflate stream
  // expands at most 1032:1) applied to the packed sample bits. JPEG: 1024 a byte (a Huffman-coded
  // 8x8 block needs at least one bit, its DC code, so at most 512 pixels a byte; 2x margin). An
  // arithmetic-coded JPEG of a nearly uniform image can code more and is refused.
  std::uint64_t max_pixels = 0;
};

// "PNG" or "JPEG" when bytes start with that format's signature (PNG's 8 bytes, JPEG's start of
// image FF D8 FF), nullptr otherwise.
const char* image_format(std::string_view bytes);

// The PNG or JPEG header of bytes; nullopt for anything else, or a header too short to hold the
// size (the decoder then reports the file as undecodable).
std::optional<DeclaredImage> declared_image(std::string_view bytes);

// Throws InputError "WHERE: image 'NAME': byte OFFSET: ..." when the header of bytes declares
// more pixels than the file can hold (a corrupt or hostile header).
void check_declared_image(std::string_view bytes, const std::string& name,
                          const std::string& where);

}  // namespace sb::io::detail
