#include "core/io/pcd.hpp"

#include <liblzf/lzf.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {

using detail::Attribute;
using detail::Line;
using detail::Scalar;
using detail::Token;

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t type_column = 0;
  std::uint64_t count = 1;
  Scalar scalar = Scalar::f32;
  Attribute attribute = Attribute::none;
  std::size_t offset = 0;  // within a binary record
};

struct Header {
  std::vector<Field> fields;
  std::uint64_t points = 0;
  bool ascii = false;
  bool compressed = false;      // DATA binary_compressed (LZF, field-major)
  std::size_t stride = 0;       // bytes of one binary record
  std::size_t values = 0;       // numbers of one ascii line
  std::size_t data_offset = 0;  // first byte after the DATA line
  std::size_t data_line = 0;
  std::size_t fields_line = 0;
  // Where the point count came from, for messages: "POINTS (line 10)", "WIDTH (line 6)" or
  // "WIDTH * HEIGHT (lines 6 and 7)" when there is no POINTS line.
  std::string count_key;
  std::string count_lines;
};

std::string count_origin(const Header& h) { return h.count_key + " (" + h.count_lines + ")"; }

Attribute attribute_from_name(std::string_view n) {
  if (n == "x") return Attribute::x;
  if (n == "y") return Attribute::y;
  if (n == "z") return Attribute::z;
  if (n == "intensity") return Attribute::intensity;
  if (n == "time" || n == "t" || n == "timestamp") return Attribute::time;
  if (n == "ring") return Attribute::ring;
  if (n == "label") return Attribute::label;
  return Attribute::none;
}

std::uint64_t count_at(const std::string& file, const Line& line, const Token& t,
                       const char* what) {
  std::uint64_t v = 0;
  if (!detail::parse_uint64(t.text, v)) {
    throw InputError::at_line(file, line.number, t.column,
                              std::string("expected ") + what + ", got " + detail::quoted(t.text));
  }
  return v;
}

// SIZE, TYPE and COUNT need FIELDS first and one entry per field.
void require_per_field(const std::string& file, const Line& line, const std::vector<Token>& tok,
                       const Header& h, bool have_fields) {
  if (!have_fields) {
    throw InputError::at_line(file, line.number, 1,
                              "expected FIELDS before " + std::string(tok[0].text));
  }
  if (tok.size() - 1 != h.fields.size()) {
    throw InputError::at_line(file, line.number, 1,
                              "expected " + std::to_string(h.fields.size()) +
                                  " entries (one per "
                                  "field of FIELDS, line " +
                                  std::to_string(h.fields_line) + "), got " +
                                  std::to_string(tok.size() - 1));
  }
}

Header parse_header(const std::string& file, std::string_view bytes) {
  Header h;
  detail::LineCursor lines(bytes);
  Line line;
  std::vector<Token> tok;
  bool have_fields = false, have_size = false, have_type = false;
  bool have_width = false, have_points = false;
  std::uint64_t width = 0, height = 1;
  std::size_t type_line = 0, size_line = 0, width_line = 0, height_line = 0, points_line = 0;
  // Line of each key met so far. A second FIELDS would silently replace the first and leave the
  // SIZE and TYPE read for it describing other fields, so every key may appear once.
  std::map<std::string, std::size_t, std::less<>> seen;
  while (true) {
    if (!lines.next(line)) {
      throw InputError::at_line(file, std::max<std::size_t>(line.number, 1), 0,
                                "header ends without a DATA line; expected a PCD header "
                                "(VERSION, FIELDS, ..., DATA ascii|binary)");
    }
    if (detail::blank_or_comment(line.text)) continue;
    detail::split_whitespace(line.text, tok);
    const std::string_view key = tok[0].text;
    // COLUMNS is the old name of FIELDS: both name the same list.
    const std::string_view same = key == "COLUMNS" ? std::string_view("FIELDS") : key;
    const auto before = seen.find(same);
    if (before != seen.end()) {
      throw InputError::at_line(file, line.number, tok[0].column,
                                std::string(key) + " repeats the " + std::string(same) +
                                    " of line " + std::to_string(before->second) +
                                    "; expected each header key once");
    }
    seen.emplace(std::string(same), line.number);
    if (key == "VERSION") {
      static const char* const kVersions[] = {".5", ".6", ".7", "0.5", "0.6", "0.7"};
      bool ok = tok.size() == 2;
      if (ok) {
        ok = false;
        for (const char* v : kVersions) ok = ok || tok[1].text == v;
      }
      if (!ok) {
        throw InputError::at_line(
            file, line.number, tok.size() > 1 ? tok[1].column : 1,
            "expected VERSION .5, .6 or 0.7, got " + detail::quoted(line.text));
      }
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (tok.size() < 2) {
        throw InputError::at_line(file, line.number, 1, "expected field names after FIELDS");
      }
      h.fields.clear();
      for (std::size_t k = 1; k < tok.size(); ++k) {
        Field f;
        f.name = std::string(tok[k].text);
        h.fields.push_back(std::move(f));
      }
      have_fields = true;
      h.fields_line = line.number;
    } else if (key == "SIZE") {
      require_per_field(file, line, tok, h, have_fields);
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const std::uint64_t s = count_at(file, line, tok[k], "a SIZE of 1, 2, 4 or 8");
        if (s != 1 && s != 2 && s != 4 && s != 8) {
          throw InputError::at_line(
              file, line.number, tok[k].column,
              "expected a SIZE of 1, 2, 4 or 8 bytes, got " + detail::quoted(tok[k].text));
        }
        h.fields[k - 1].size = static_cast<std::size_t>(s);
      }
      have_size = true;
      size_line = line.number;
    } else if (key == "TYPE") {
      require_per_field(file, line, tok, h, have_fields);
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const std::string_view t = tok[k].text;
        if (t != "F" && t != "I" && t != "U") {
          throw InputError::at_line(file, line.number, tok[k].column,
                                    "expected a TYPE of F (float), I (signed) or U (unsigned), "
                                    "got " +
                                        detail::quoted(t));
        }
        h.fields[k - 1].type = t[0];
        h.fields[k - 1].type_column = tok[k].column;
      }
      have_type = true;
      type_line = line.number;
    } else if (key == "COUNT") {
      require_per_field(file, line, tok, h, have_fields);
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const std::uint64_t c = count_at(file, line, tok[k], "a COUNT >= 1");
        if (c < 1 || c > 0xffffffffu) {
          throw InputError::at_line(
              file, line.number, tok[k].column,
              "expected a COUNT in 1..4294967295, got " + detail::quoted(tok[k].text));
        }
        h.fields[k - 1].count = c;
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (tok.size() != 2) {
        throw InputError::at_line(file, line.number, 1,
                                  "expected one integer after " + std::string(key) + ", got " +
                                      std::to_string(tok.size() - 1) + " values");
      }
      const std::uint64_t v = count_at(file, line, tok[1], "an integer >= 0");
      if (key == "WIDTH") {
        width = v;
        have_width = true;
        width_line = line.number;
      } else if (key == "HEIGHT") {
        height = v;
        height_line = line.number;
      } else {
        h.points = v;
        have_points = true;
        points_line = line.number;
      }
    } else if (key == "VIEWPOINT") {
      if (tok.size() != 8) {
        throw InputError::at_line(file, line.number, 1,
                                  "expected 7 numbers after VIEWPOINT (tx ty tz qw qx qy qz), "
                                  "got " +
                                      std::to_string(tok.size() - 1));
      }
      for (std::size_t k = 1; k < tok.size(); ++k) {
        detail::finite_double_at(file, line, tok[k], "a finite VIEWPOINT number");
      }
    } else if (key == "DATA") {
      const std::string_view d = tok.size() == 2 ? tok[1].text : std::string_view();
      if (d == "ascii") {
        h.ascii = true;
      } else if (d == "binary") {
        h.ascii = false;
      } else if (d == "binary_compressed") {
        h.compressed = true;
      } else {
        throw InputError::at_line(
            file, line.number, tok.size() > 1 ? tok[1].column : 1,
            "expected DATA ascii, binary or binary_compressed, got " + detail::quoted(line.text));
      }
      h.data_offset = lines.offset();
      h.data_line = line.number;
      break;
    } else {
      throw InputError::at_line(file, line.number, tok[0].column,
                                "expected a PCD header key (VERSION FIELDS SIZE TYPE COUNT WIDTH "
                                "HEIGHT VIEWPOINT POINTS DATA), got " +
                                    detail::quoted(key));
    }
  }

  if (!have_fields || !have_size || !have_type) {
    throw InputError::at_line(file, h.data_line, 0,
                              "header lacks FIELDS, SIZE or TYPE before DATA; expected all three");
  }
  if (have_width) {
    if (height != 0 && width > UINT64_MAX / height) {
      throw InputError::at_line(file, h.data_line, 0, "WIDTH * HEIGHT overflows");
    }
    if (!have_points) {
      h.points = width * height;
    } else if (width * height != h.points) {
      throw InputError::at_line(file, points_line, 0,
                                "POINTS " + std::to_string(h.points) + " differs from WIDTH * " +
                                    "HEIGHT = " + std::to_string(width) + " * " +
                                    std::to_string(height) + "; expected them equal");
    }
  } else if (!have_points) {
    throw InputError::at_line(file, h.data_line, 0,
                              "header has neither POINTS nor WIDTH; expected the point count");
  }
  if (have_points) {
    h.count_key = "POINTS";
    h.count_lines = "line " + std::to_string(points_line);
  } else if (height_line == 0) {
    h.count_key = "WIDTH";
    h.count_lines = "line " + std::to_string(width_line);
  } else {
    h.count_key = "WIDTH * HEIGHT";
    h.count_lines = "lines " + std::to_string(width_line) + " and " + std::to_string(height_line);
  }

  bool mapped[8] = {};
  for (Field& f : h.fields) {
    const bool is_float = f.type == 'F';
    if (is_float && f.size != 4 && f.size != 8) {
      throw InputError::at_line(file, type_line, f.type_column,
                                "field '" + f.name + "' has TYPE F with SIZE " +
                                    std::to_string(f.size) + " (line " + std::to_string(size_line) +
                                    "); expected SIZE 4 or 8");
    }
    switch (f.size) {
      case 1:
        f.scalar = f.type == 'U' ? Scalar::u8 : Scalar::i8;
        break;
      case 2:
        f.scalar = f.type == 'U' ? Scalar::u16 : Scalar::i16;
        break;
      case 4:
        f.scalar = is_float ? Scalar::f32 : f.type == 'U' ? Scalar::u32 : Scalar::i32;
        break;
      default:
        f.scalar = is_float ? Scalar::f64 : f.type == 'U' ? Scalar::u64 : Scalar::i64;
        break;
    }
    f.attribute = f.count == 1 ? attribute_from_name(f.name) : Attribute::none;
    if (mapped[static_cast<int>(f.attribute)]) f.attribute = Attribute::none;
    if (f.attribute != Attribute::none) mapped[static_cast<int>(f.attribute)] = true;
    f.offset = h.stride;
    h.stride += f.size * static_cast<std::size_t>(f.count);
    h.values += static_cast<std::size_t>(f.count);
  }
  if (!mapped[static_cast<int>(Attribute::x)] || !mapped[static_cast<int>(Attribute::y)] ||
      !mapped[static_cast<int>(Attribute::z)]) {
    throw InputError::at_line(file, h.fields_line, 0,
                              "FIELDS lacks x, y or z (with COUNT 1); expected all three");
  }
  return h;
}

// PCL 1.13's writers of pcl::PCLPointCloud2 (used by pcl_ros and the pcl_* converters) leave the
// file longer than its data and fill the rest with zero bytes: a page more for DATA binary, up to
// a whole page for binary_compressed. Zero bytes after the data are that padding; any other byte
// is data the header does not describe.
bool only_padding_after(const std::string& bytes, std::size_t end) {
  return std::all_of(bytes.begin() + static_cast<std::ptrdiff_t>(end), bytes.end(),
                     [](char c) { return c == '\0'; });
}

void read_binary(const std::string& file, const std::string& bytes, const Header& h,
                 PointCloud& cloud) {
  const std::size_t available = bytes.size() - h.data_offset;
  if (h.points > available / h.stride) {
    throw InputError::at_byte(file, bytes.size(),
                              "data ends here, but " + count_origin(h) + " declares " +
                                  std::to_string(h.points) + " points of " +
                                  std::to_string(h.stride) + " bytes from byte " +
                                  std::to_string(h.data_offset) + "; the file holds " +
                                  std::to_string(available / h.stride) + " points");
  }
  // Bytes past the declared points mean the header and the data disagree (a stale POINTS, a
  // wrong SIZE, two files run together); reading only the first part would hide that.
  const std::size_t end = h.data_offset + static_cast<std::size_t>(h.points) * h.stride;
  if (!only_padding_after(bytes, end)) {
    throw InputError::at_byte(file, end,
                              std::to_string(bytes.size() - end) + " bytes of data after the " +
                                  std::to_string(h.points) + " points of " +
                                  std::to_string(h.stride) + " bytes that " + count_origin(h) +
                                  " declares; expected the file to end here");
  }
  std::vector<detail::RecordField> fields;
  for (const auto& f : h.fields) fields.push_back({&f.name, f.scalar, f.attribute, f.offset});
  detail::decode_records(file, bytes, h.data_offset, h.stride, static_cast<std::size_t>(h.points),
                         fields, "point", "field", cloud);
}

// LZF output from one back-reference of 3 bytes is at most 264 bytes: no valid stream decompresses
// to more than 88 times its size. Checked before the uncompressed buffer is allocated.
constexpr std::uint64_t kLzfMostExpansion = 88;

void read_compressed(const std::string& file, const std::string& bytes, const Header& h,
                     PointCloud& cloud) {
  const std::size_t at = h.data_offset;
  if (bytes.size() - at < 8) {
    throw InputError::at_byte(file, bytes.size(),
                              "data ends here, inside the compressed and uncompressed sizes "
                              "(two uint32) that DATA binary_compressed (line " +
                                  std::to_string(h.data_line) + ") starts with at byte " +
                                  std::to_string(at));
  }
  const std::uint64_t packed = detail::load_le<std::uint32_t>(bytes.data() + at);
  const std::uint64_t unpacked = detail::load_le<std::uint32_t>(bytes.data() + at + 4);
  const std::uint64_t stride = h.stride;
  if (h.points > UINT32_MAX / stride || unpacked != h.points * stride) {
    throw InputError::at_byte(file, at + 4,
                              "uncompressed size " + std::to_string(unpacked) +
                                  " differs from the " + std::to_string(h.points) + " points of " +
                                  std::to_string(stride) + " bytes that " + count_origin(h) +
                                  " declares; expected them equal");
  }
  const std::uint64_t available = bytes.size() - at - 8;
  if (packed > available) {
    throw InputError::at_byte(file, bytes.size(),
                              "data ends here, but the compressed size at byte " +
                                  std::to_string(at) + " declares " + std::to_string(packed) +
                                  " bytes of LZF data from byte " + std::to_string(at + 8) +
                                  "; the file holds " + std::to_string(available));
  }
  if (unpacked > packed * kLzfMostExpansion) {
    throw InputError::at_byte(file, at,
                              "compressed size " + std::to_string(packed) +
                                  " cannot hold the uncompressed size " + std::to_string(unpacked) +
                                  " (LZF expands at most " + std::to_string(kLzfMostExpansion) +
                                  " times); expected a larger compressed size");
  }
  const std::size_t end = at + 8 + static_cast<std::size_t>(packed);
  if (!only_padding_after(bytes, end)) {
    throw InputError::at_byte(file, end,
                              std::to_string(bytes.size() - end) +
                                  " bytes after the LZF data of the compressed size at byte " +
                                  std::to_string(at) + "; expected the file to end here");
  }
  std::string raw(static_cast<std::size_t>(unpacked), '\0');
  if (unpacked > 0) {
    errno = 0;
    const unsigned got = lzf_decompress(bytes.data() + at + 8, static_cast<unsigned>(packed),
                                        raw.data(), static_cast<unsigned>(unpacked));
    if (got != unpacked) {
      const char* why = got != 0         ? "ends early"
                        : errno == E2BIG ? "holds more than that"
                                         : "is corrupt";
      throw InputError::at_byte(file, at + 8,
                                "LZF data of " + std::to_string(packed) + " bytes " + why +
                                    " (expected " + std::to_string(unpacked) +
                                    " bytes once decompressed)");
    }
  }
  // Field-major: every point's value of the first field, then of the second, ...
  const std::size_t n = static_cast<std::size_t>(h.points);
  cloud.resize(n);
  std::size_t plane = 0;
  for (const Field& f : h.fields) {
    const std::size_t size = f.size * static_cast<std::size_t>(f.count);
    if (f.attribute != Attribute::none) {
      detail::TimeMapping time;
      if (f.attribute == Attribute::time) {
        std::vector<double> values(n);
        for (std::size_t i = 0; i < n; ++i) {
          values[i] = detail::load_scalar(f.scalar, raw.data() + plane + i * size);
        }
        time = detail::time_mapping(detail::integer_scalar(f.scalar), values);
      }
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t where = plane + i * size;
        double v = detail::load_scalar(f.scalar, raw.data() + where);
        if (f.attribute == Attribute::time) v = time.seconds(v);
        if (const char* expected = detail::store_attribute(cloud, i, f.attribute, v)) {
          throw InputError::at_byte(file, at + 8,
                                    "point " + std::to_string(i) + " field '" + f.name +
                                        "' (byte " + std::to_string(where) +
                                        " once decompressed): expected " + expected + ", got " +
                                        detail::to_text(v));
        }
      }
    }
    plane += size * n;
  }
}

void read_ascii(const std::string& file, const std::string& bytes, const Header& h,
                PointCloud& cloud) {
  // Each value takes at least one character and one separator: bound POINTS before allocating.
  const std::size_t available = bytes.size() - h.data_offset;
  const std::size_t most = (available + 1) / (2 * h.values);
  if (h.points > most) {
    throw InputError::at_byte(
        file, bytes.size(),
        "data ends here, but " + count_origin(h) + " declares " + std::to_string(h.points) +
            " ascii points of " + std::to_string(h.values) + " values from byte " +
            std::to_string(h.data_offset) + "; the file holds at most " + std::to_string(most));
  }
  const std::size_t n = static_cast<std::size_t>(h.points);
  cloud.resize(n);
  detail::LineCursor lines(std::string_view(bytes).substr(h.data_offset), h.data_line + 1);
  Line line;
  line.number = h.data_line;
  std::vector<Token> tok;
  // A time field's values as written, for time_mapping once every point is read.
  const Field* time_field = nullptr;
  for (const Field& f : h.fields) {
    if (f.attribute == Attribute::time) time_field = &f;
  }
  std::vector<double> times(time_field != nullptr ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {
    do {
      if (!lines.next(line)) {
        throw InputError::at_line(file, line.number, 0,
                                  "file ends after " + std::to_string(i) + " of " +
                                      std::to_string(n) + " points (" + h.count_key + ", " +
                                      h.count_lines + ")");
      }
      detail::split_whitespace(line.text, tok);
    } while (tok.empty());
    if (tok.size() != h.values) {
      throw InputError::at_line(file, line.number, 1,
                                "expected " + std::to_string(h.values) +
                                    " values (the sum of COUNT), got " +
                                    std::to_string(tok.size()));
    }
    std::size_t k = 0;
    for (const Field& f : h.fields) {
      const Token& t = tok[k];
      k += static_cast<std::size_t>(f.count);
      if (const char* expected = detail::store_attribute_text(cloud, i, f.attribute, t.text)) {
        throw InputError::at_line(file, line.number, t.column,
                                  std::string("expected ") + expected + " for field '" + f.name +
                                      "', got " + detail::quoted(t.text));
      }
      if (&f == time_field) detail::parse_double(t.text, times[i]);
    }
  }
  if (time_field != nullptr) {
    const detail::TimeMapping m = detail::time_mapping(time_field->type != 'F', times);
    if (!m.identity()) {
      for (std::size_t i = 0; i < n; ++i) {
        if (const char* expected =
                detail::store_attribute(cloud, i, Attribute::time, m.seconds(times[i]))) {
          throw InputError::in_file(file, "point " + std::to_string(i) + " field '" +
                                              time_field->name + "': expected " + expected);
        }
      }
    }
  }
  // As for binary data, a line past the declared points means the header and the data disagree.
  // Blank lines (a trailing newline or two) carry no data and are allowed.
  while (lines.next(line)) {
    detail::split_whitespace(line.text, tok);
    if (tok.empty()) continue;
    throw InputError::at_line(file, line.number, tok[0].column,
                              "a data line after the " + std::to_string(n) + " points that " +
                                  count_origin(h) + " declares; expected no more points");
  }
}

}  // namespace

void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, PcdEncoding encoding) {
  detail::require_consistent(cloud, path.string());
  const std::string n = std::to_string(cloud.size());
  std::string out =
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "VERSION 0.7\n"
      "FIELDS x y z intensity time ring label\n"
      "SIZE 4 4 4 4 4 2 4\n"
      "TYPE F F F F F U I\n"
      "COUNT 1 1 1 1 1 1 1\n"
      "WIDTH " +
      n +
      "\n"
      "HEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS " +
      n + "\n";
  if (encoding == PcdEncoding::binary_compressed) {
    // PCL's limit: both sizes are uint32, and PCL's reader allots 1.5 times the data.
    const std::size_t most = static_cast<std::size_t>(UINT32_MAX / 3 * 2 / 26);
    if (cloud.size() > most) {
      throw InputError::in_file(path.string(), std::to_string(cloud.size()) +
                                                   " points are more than DATA binary_compressed "
                                                   "holds (" +
                                                   std::to_string(most) +
                                                   "); write DATA binary instead");
    }
    std::string planes;
    planes.reserve(cloud.size() * 26);
    for (const auto& p : cloud.xyz) detail::append_le(planes, p.x());
    for (const auto& p : cloud.xyz) detail::append_le(planes, p.y());
    for (const auto& p : cloud.xyz) detail::append_le(planes, p.z());
    for (float v : cloud.intensity) detail::append_le(planes, v);
    for (float v : cloud.time_s) detail::append_le(planes, v);
    for (std::uint16_t v : cloud.ring) detail::append_le(planes, v);
    for (std::int32_t v : cloud.label) detail::append_le(planes, v);
    // LZF's output exceeds its input by at most one byte in 32 (literal runs), plus one.
    std::string packed(planes.size() + planes.size() / 32 + 16, '\0');
    unsigned size = 0;
    if (!planes.empty()) {
      size = lzf_compress(planes.data(), static_cast<unsigned>(planes.size()), packed.data(),
                          static_cast<unsigned>(packed.size()));
      if (size == 0) {
        throw InputError::in_file(path.string(), "LZF compression of " +
                                                     std::to_string(planes.size()) +
                                                     " bytes failed; write DATA binary instead");
      }
    }
    out += "DATA binary_compressed\n";
    detail::append_le(out, static_cast<std::uint32_t>(size));
    detail::append_le(out, static_cast<std::uint32_t>(planes.size()));
    out.append(packed, 0, size);
  } else if (encoding == PcdEncoding::binary) {
    out += "DATA binary\n";
    out.reserve(out.size() + cloud.size() * 26);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      detail::append_le(out, cloud.xyz[i].x());
      detail::append_le(out, cloud.xyz[i].y());
      detail::append_le(out, cloud.xyz[i].z());
      detail::append_le(out, cloud.intensity[i]);
      detail::append_le(out, cloud.time_s[i]);
      detail::append_le(out, cloud.ring[i]);
      detail::append_le(out, cloud.label[i]);
    }
  } else {
    out += "DATA ascii\n";
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const float f[5] = {cloud.xyz[i].x(), cloud.xyz[i].y(), cloud.xyz[i].z(), cloud.intensity[i],
                          cloud.time_s[i]};
      for (float v : f) {
        detail::append_shortest(out, v);
        out += ' ';
      }
      out += std::to_string(cloud.ring[i]);
      out += ' ';
      out += std::to_string(cloud.label[i]);
      out += '\n';
    }
  }
  write_file_atomic(path, out);
}

PointCloud read_pcd(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  const Header h = parse_header(file, bytes);
  PointCloud cloud;
  if (h.ascii) {
    read_ascii(file, bytes, h, cloud);
  } else if (h.compressed) {
    read_compressed(file, bytes, h, cloud);
  } else {
    read_binary(file, bytes, h, cloud);
  }
  return cloud;
}

}  // namespace sb::io
