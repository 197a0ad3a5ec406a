// Helpers shared by the readers and writers of core/io: line and token cursors that remember where
// they are (for error messages), locale-independent number parsing and printing, little-endian
// loads and stores, and the mapping of file fields onto PointCloud attributes.
//
// Internal to core/io: other areas call the format readers, not these.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/types/point_cloud.hpp"

namespace sb::io::detail {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "core/io reads and writes little-endian files with plain copies");

// --- files ---------------------------------------------------------------------------------

// --- text ----------------------------------------------------------------------------------

struct Line {
  std::size_t number = 0;  // counts from 1
  std::string_view text;   // without its line end ('\n', "\r\n" or a lone '\r')
};

// Walks the lines of a text buffer without copying it.
class LineCursor {
 public:
  // A cursor over a whole file (first_line_number 1) steps over a UTF-8 byte-order mark at its
  // start, as the CSV reader does: editors on Windows save one, and it is no part of line 1. A
  // cursor that starts further into a file (PCD and PLY data) takes every byte as written.
  explicit LineCursor(std::string_view text, std::size_t first_line_number = 1)
      : text_(text),
        pos_(first_line_number == 1 && text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0),
        next_number_(first_line_number) {}
  // Next line, or false at the end. Lines end at '\n', "\r\n" or a lone '\r'; a last line
  // without one counts as a line.
  bool next(Line& line);
  // Byte offset of the start of the next line (== text size at the end).
  std::size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t next_number_;
};

struct Token {
  std::string_view text;
  std::size_t column = 0;  // byte column in its line, counts from 1
};

// Splits at spaces, tabs, '\r', '\v' and '\f'; out is cleared first.
void split_whitespace(std::string_view line, std::vector<Token>& out);

// Splits at delimiter (no quoting; for numeric tables); each field is trimmed of whitespace and
// keeps the column where its text starts. out is cleared first; an empty line gives one field.
void split_delimited(std::string_view line, char delimiter, std::vector<Token>& out);

// True for a line holding only whitespace, or whose first non-space character is comment.
bool blank_or_comment(std::string_view line, char comment = '#');

// The value as it appears in a message: single-quoted, non-printable bytes as \xNN, cut to 48
// characters.
std::string quoted(std::string_view value);

// Full-token parses: true only when all of s is one number. Accept a leading '+'; floating parses
// accept nan and inf. Locale-independent (std::from_chars).
bool parse_double(std::string_view s, double& value);
bool parse_float(std::string_view s, float& value);
bool parse_int64(std::string_view s, std::int64_t& value);
bool parse_uint64(std::string_view s, std::uint64_t& value);

// Parses a token of a line or throws InputError::at_line(file, line, column,
// "expected WHAT, got 'TOKEN'"). The _finite variant also rejects nan and inf.
double double_at(const std::string& file, const Line& line, const Token& token, const char* what);
double finite_double_at(const std::string& file, const Line& line, const Token& token,
                        const char* what);
float float_at(const std::string& file, const Line& line, const Token& token, const char* what);

// Shortest text that reads back to the same value (std::to_chars), appended to out.
void append_shortest(std::string& out, double value);
void append_shortest(std::string& out, float value);
// The same as a string, for messages.
std::string to_text(double value);
// printf-style formatting of one double (for fixed formats such as KITTI's %.9e).
void append_printf(std::string& out, const char* format, double value);

// --- binary --------------------------------------------------------------------------------

// Little-endian load of a T from unaligned memory.
template <class T>
T load_le(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// Appends the little-endian bytes of v.
template <class T>
void append_le(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// Scalar types of PLY and PCD fields.
enum class Scalar { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64 };

std::size_t scalar_size(Scalar type);
// Value of a little-endian scalar at p, widened to double.
double load_scalar(Scalar type, const char* p);

// --- point attributes ----------------------------------------------------------------------

// The PointCloud attribute that a file field fills.
enum class Attribute { none, x, y, z, intensity, time, ring, label };

// Stores value into attribute of point i (cloud already sized). Returns nullptr on success, or what
// was expected when the value does not fit (a float out of range, a ring that is not an integer in
// 0..65535, a label that is not an int32), for the caller to put in its error message.
const char* store_attribute(PointCloud& cloud, std::size_t i, Attribute attribute, double value);

// How the raw values of a time field become PointCloud::time_s (seconds from the start of the
// sweep). A field of an integer type counts nanoseconds (Ouster's `t`, uint32 from the start of
// the scan); a floating field counts seconds (Velodyne's `time`). Times beyond
// kAbsoluteTimeS (1e5 s, where a float's spacing passes 7 ms) are absolute (Hesai's `timestamp`,
// float64 seconds since 1970) and are taken from the earliest point of the cloud.
constexpr double kAbsoluteTimeS = 1e5;
struct TimeMapping {
  double scale = 1.0;   // seconds per raw unit
  double origin = 0.0;  // raw value of time 0
  bool identity() const { return scale == 1.0 && origin == 0.0; }
  double seconds(double raw) const { return (raw - origin) * scale; }
};
TimeMapping time_mapping(bool integer_field, const std::vector<double>& raw);
// True for the integer scalar types (i8 ... u64).
bool integer_scalar(Scalar type);

// One attribute of a fixed-size little-endian binary record (PLY vertices, PCD points).
struct RecordField {
  const std::string* name = nullptr;  // as the header names it, for messages
  Scalar scalar = Scalar::f32;
  Attribute attribute = Attribute::none;
  std::size_t offset = 0;  // within the record
};

// Decodes `count` records of `stride` bytes from bytes[data_offset] into cloud (resized to count);
// a time field goes through time_mapping. The caller has checked that they fit. A value that does
// not fit its attribute is an InputError naming its byte offset, e.g. "vertex 3 property 'ring':
// expected ...".
void decode_records(const std::string& file, const std::string& bytes, std::size_t data_offset,
                    std::size_t stride, std::size_t count, const std::vector<RecordField>& fields,
                    const char* record_word, const char* field_word, PointCloud& cloud);

// The same for a value written as text: float attributes are parsed straight to float (one
// rounding), ring and label as integers. Returns nullptr on success or what was expected.
const char* store_attribute_text(PointCloud& cloud, std::size_t i, Attribute attribute,
                                 std::string_view text);

// Throws InputError::in_file(file, ...) when the attribute vectors of cloud differ in length.
void require_consistent(const PointCloud& cloud, const std::string& file);

}  // namespace sb::io::detail
