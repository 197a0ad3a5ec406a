#include "core/io/parse_util.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace sb::io::detail {

bool LineCursor::next(Line& line) {
  if (pos_ >= text_.size()) return false;
  // A line ends at '\n', "\r\n" or a lone '\r' (classic Mac OS), as in the CSV reader.
  const std::size_t stop = std::min(text_.find_first_of("\r\n", pos_), text_.size());
  line.text = text_.substr(pos_, stop - pos_);
  line.number = next_number_++;
  pos_ = stop;
  if (pos_ < text_.size() && text_[pos_] == '\r') ++pos_;
  if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
  return true;
}

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
}  // namespace

void split_whitespace(std::string_view line, std::vector<Token>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    out.push_back({line.substr(start, i - start), start + 1});
  }
}

void split_delimited(std::string_view line, char delimiter, std::vector<Token>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    std::size_t end = line.find(delimiter, start);
    if (end == std::string_view::npos) end = line.size();
    std::size_t a = start;
    std::size_t b = end;
    while (a < b && is_space(line[a])) ++a;
    while (b > a && is_space(line[b - 1])) --b;
    out.push_back({line.substr(a, b - a), a + 1});
    if (end == line.size()) break;
    start = end + 1;
  }
}

bool blank_or_comment(std::string_view line, char comment) {
  for (char c : line) {
    if (is_space(c)) continue;
    return c == comment;
  }
  return true;
}

std::string quoted(std::string_view value) {
  constexpr std::size_t kMax = 48;
  std::string out = "'";
  for (std::size_t i = 0; i < value.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(value[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (value.size() > kMax) out += "...";
  out += "'";
  return out;
}

namespace {

std::string_view strip_plus(std::string_view s) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  return s;
}

template <class T>
bool parse_full(std::string_view s, T& value) {
  s = strip_plus(s);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, value);
  return r.ec == std::errc() && r.ptr == end;
}

}  // namespace

bool parse_double(std::string_view s, double& value) { return parse_full(s, value); }
bool parse_float(std::string_view s, float& value) { return parse_full(s, value); }
bool parse_int64(std::string_view s, std::int64_t& value) { return parse_full(s, value); }
bool parse_uint64(std::string_view s, std::uint64_t& value) { return parse_full(s, value); }

namespace {
[[noreturn]] void throw_expected(const std::string& file, const Line& line, const Token& token,
                                 const char* what) {
  throw InputError::at_line(file, line.number, token.column,
                            std::string("expected ") + what + ", got " + quoted(token.text));
}
}  // namespace

double double_at(const std::string& file, const Line& line, const Token& token, const char* what) {
  double v = 0.0;
  if (!parse_double(token.text, v)) throw_expected(file, line, token, what);
  return v;
}

double finite_double_at(const std::string& file, const Line& line, const Token& token,
                        const char* what) {
  double v = 0.0;
  if (!parse_double(token.text, v) || !std::isfinite(v)) throw_expected(file, line, token, what);
  return v;
}

float float_at(const std::string& file, const Line& line, const Token& token, const char* what) {
  float v = 0.0f;
  if (!parse_float(token.text, v)) throw_expected(file, line, token, what);
  return v;
}

void append_shortest(std::string& out, double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

void append_shortest(std::string& out, float value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

std::string to_text(double value) {
  std::string s;
  append_shortest(s, value);
  return s;
}

void append_printf(std::string& out, const char* format, double value) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, format, value);
  if (n > 0)
    out.append(buf, static_cast<std::size_t>(std::min(n, static_cast<int>(sizeof buf) - 1)));
}

std::size_t scalar_size(Scalar type) {
  switch (type) {
    case Scalar::i8:
    case Scalar::u8:
      return 1;
    case Scalar::i16:
    case Scalar::u16:
      return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32:
      return 4;
    case Scalar::i64:
    case Scalar::u64:
    case Scalar::f64:
      return 8;
  }
  return 0;
}

double load_scalar(Scalar type, const char* p) {
  switch (type) {
    case Scalar::i8:
      return load_le<std::int8_t>(p);
    case Scalar::u8:
      return load_le<std::uint8_t>(p);
    case Scalar::i16:
      return load_le<std::int16_t>(p);
    case Scalar::u16:
      return load_le<std::uint16_t>(p);
    case Scalar::i32:
      return load_le<std::int32_t>(p);
    case Scalar::u32:
      return load_le<std::uint32_t>(p);
    case Scalar::i64:
      return static_cast<double>(load_le<std::int64_t>(p));
    case Scalar::u64:
      return static_cast<double>(load_le<std::uint64_t>(p));
    case Scalar::f32:
      return load_le<float>(p);
    case Scalar::f64:
      return load_le<double>(p);
  }
  return 0.0;
}

namespace {

// Converting a finite double beyond the float range is undefined behaviour; reject it instead.
bool to_float(double v, float& out) {
  if (std::isfinite(v) && std::abs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
    return false;
  }
  out = static_cast<float>(v);
  return true;
}

}  // namespace

const char* store_attribute(PointCloud& cloud, std::size_t i, Attribute attribute, double value) {
  switch (attribute) {
    case Attribute::none:
      return nullptr;
    case Attribute::x:
      return to_float(value, cloud.xyz[i].x()) ? nullptr : "a coordinate within float range";
    case Attribute::y:
      return to_float(value, cloud.xyz[i].y()) ? nullptr : "a coordinate within float range";
    case Attribute::z:
      return to_float(value, cloud.xyz[i].z()) ? nullptr : "a coordinate within float range";
    case Attribute::intensity:
      return to_float(value, cloud.intensity[i]) ? nullptr : "an intensity within float range";
    case Attribute::time:
      return to_float(value, cloud.time_s[i]) ? nullptr : "a time within float range";
    case Attribute::ring:
      if (!(value >= 0.0 && value <= 65535.0) || value != std::floor(value)) {
        return "a ring (laser id) that is an integer in 0..65535";
      }
      cloud.ring[i] = static_cast<std::uint16_t>(value);
      return nullptr;
    case Attribute::label:
      if (!(value >= -2147483648.0 && value <= 2147483647.0) || value != std::floor(value)) {
        return "a label that is a 32-bit integer";
      }
      cloud.label[i] = static_cast<std::int32_t>(value);
      return nullptr;
  }
  return nullptr;
}

const char* store_attribute_text(PointCloud& cloud, std::size_t i, Attribute attribute,
                                 std::string_view text) {
  if (attribute == Attribute::none) return nullptr;
  if (attribute == Attribute::ring || attribute == Attribute::label) {
    double v = 0.0;
    if (!parse_double(text, v)) {
      return attribute == Attribute::ring ? "a ring (laser id) that is an integer in 0..65535"
                                          : "a label that is a 32-bit integer";
    }
    return store_attribute(cloud, i, attribute, v);
  }
  float f = 0.0f;
  if (!parse_float(text, f)) return "a number within float range";
  return store_attribute(cloud, i, attribute, f);
}

void require_consistent(const PointCloud& cloud, const std::string& file) {
  if (cloud.consistent()) return;
  throw InputError::in_file(
      file, "cannot write an inconsistent point cloud: " + std::to_string(cloud.xyz.size()) +
                " points but " + std::to_string(cloud.intensity.size()) + " intensities, " +
                std::to_string(cloud.time_s.size()) + " times, " +
                std::to_string(cloud.ring.size()) + " rings, " +
                std::to_string(cloud.label.size()) + " labels (expected one of each per point)");
}

bool integer_scalar(Scalar type) { return type != Scalar::f32 && type != Scalar::f64; }

TimeMapping time_mapping(bool integer_field, const std::vector<double>& raw) {
  TimeMapping m;
  if (integer_field) m.scale = 1e-9;
  double lowest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (double v : raw) {
    if (!std::isfinite(v)) continue;
    lowest = std::min(lowest, v);
    largest = std::max(largest, std::abs(v));
  }
  if (largest * m.scale > kAbsoluteTimeS) m.origin = lowest;
  return m;
}

void decode_records(const std::string& file, const std::string& bytes, std::size_t data_offset,
                    std::size_t stride, std::size_t count, const std::vector<RecordField>& fields,
                    const char* record_word, const char* field_word, PointCloud& cloud) {
  cloud.resize(count);
  TimeMapping time;
  for (const RecordField& f : fields) {
    if (f.attribute != Attribute::time) continue;
    std::vector<double> raw(count);
    for (std::size_t i = 0; i < count; ++i) {
      raw[i] = load_scalar(f.scalar, bytes.data() + data_offset + i * stride + f.offset);
    }
    time = time_mapping(integer_scalar(f.scalar), raw);
  }
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t record = data_offset + i * stride;
    for (const RecordField& f : fields) {
      if (f.attribute == Attribute::none) continue;
      double v = load_scalar(f.scalar, bytes.data() + record + f.offset);
      if (f.attribute == Attribute::time) v = time.seconds(v);
      if (const char* expected = store_attribute(cloud, i, f.attribute, v)) {
        throw InputError::at_byte(file, record + f.offset,
                                  std::string(record_word) + " " + std::to_string(i) + " " +
                                      field_word + " '" + *f.name + "': expected " + expected +
                                      ", got " + to_text(v));
      }
    }
  }
}

}  // namespace sb::io::detail
