#include "core/io/image_header.hpp"

#include "core/error.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io::detail {

namespace {

std::uint64_t be16(std::string_view b, std::size_t at) {
  return (static_cast<std::uint64_t>(static_cast<unsigned char>(b[at])) << 8) |
         static_cast<unsigned char>(b[at + 1]);
}

std::uint64_t be32(std::string_view b, std::size_t at) {
  return (be16(b, at) << 16) | be16(b, at + 2);
}

constexpr std::uint64_t kDeflateRatio = 1032;
constexpr std::uint64_t kJpegPixelsPerByte = 1024;

std::optional<DeclaredImage> png_header(std::string_view b) {
  // Signature (8), IHDR length (4) and type (4), width, height, bit depth, colour type.
  if (b.size() < 26 || b.substr(12, 4) != "IHDR") return std::nullopt;
  DeclaredImage d;
  d.format = "PNG";
  d.width = be32(b, 16);
  d.height = be32(b, 20);
  d.header_offset = 16;
  const std::uint64_t depth = static_cast<unsigned char>(b[24]);
  std::uint64_t samples = 0;
  switch (static_cast<unsigned char>(b[25])) {
    case 0:  // gray
    case 3:  // palette index
      samples = 1;
      break;
    case 4:  // gray + alpha
      samples = 2;
      break;
    case 2:  // RGB
      samples = 3;
      break;
    case 6:  // RGBA
      samples = 4;
      break;
    default:
      return std::nullopt;  // the decoder rejects it
  }
  if (depth == 0 || depth > 16) return std::nullopt;
  // Pixels whose packed samples the zlib stream of this file could expand to, at most.
  d.max_pixels = (kDeflateRatio * b.size() * 8 + 8 * 4096) / (samples * depth);
  return d;
}

std::optional<DeclaredImage> jpeg_header(std::string_view b) {
  std::size_t pos = 2;
  while (pos + 4 <= b.size()) {
    // libjpeg's next_marker() skips whatever is not 0xFF between markers (it only warns of
    // "extraneous bytes") and then honours the marker: the walk must find the frame it will.
    if (static_cast<unsigned char>(b[pos]) != 0xff) {
      ++pos;
      continue;
    }
    const auto marker = static_cast<unsigned char>(b[pos + 1]);
    if (marker == 0xff) {  // fill byte
      ++pos;
      continue;
    }
    if (marker == 0x00) {  // 0xFF 0x00 is a stuffed data byte, no marker: skipped as well
      pos += 2;
      continue;
    }
    if (marker == 0xd8 || (marker >= 0xd0 && marker <= 0xd7) || marker == 0x01) {
      pos += 2;  // markers without a length
      continue;
    }
    if (marker == 0xd9 || marker == 0xda) return std::nullopt;  // EOI, SOS before any frame
    const bool frame =
        marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (frame) {
      if (pos + 9 > b.size()) return std::nullopt;
      DeclaredImage d;
      d.format = "JPEG";
      d.height = be16(b, pos + 5);
      d.width = be16(b, pos + 7);
      d.header_offset = pos + 5;
      d.max_pixels = kJpegPixelsPerByte * b.size() + 65536;
      return d;
    }
    pos += 2 + be16(b, pos + 2);
  }
  return std::nullopt;
}

}  // namespace

const char* image_format(std::string_view bytes) {
  if (bytes.size() >= 8 && bytes.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) {
    return "PNG";
  }
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xff &&
      static_cast<unsigned char>(bytes[1]) == 0xd8 &&
      static_cast<unsigned char>(bytes[2]) == 0xff) {
    return "JPEG";
  }
  return nullptr;
}

std::optional<DeclaredImage> declared_image(std::string_view bytes) {
  const char* format = image_format(bytes);
  if (format == nullptr) return std::nullopt;
  return format[0] == 'P' ? png_header(bytes) : jpeg_header(bytes);
}

void check_declared_image(std::string_view bytes, const std::string& name,
                          const std::string& where) {
  const auto d = declared_image(bytes);
  if (!d) return;
  // width * height cannot overflow: PNG sizes are 31-bit, JPEG sizes 16-bit.
  const std::uint64_t pixels = d->width * d->height;
  if (pixels > d->max_pixels) {
    throw InputError(where + ": image " + detail::quoted(name) + ": byte " +
                     std::to_string(d->header_offset) + ": the " + d->format + " header declares " +
                     std::to_string(d->width) + " x " + std::to_string(d->height) +
                     " pixels, but " + std::to_string(bytes.size()) + " bytes can code at most " +
                     std::to_string(d->max_pixels) +
                     "; expected a header that fits the file "
                     "(truncated or corrupt image?)");
  }
}

}  // namespace sb::io::detail
