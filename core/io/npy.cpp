#include "core/io/npy.hpp"

#include <stdexcept>
#include <string_view>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicBytes = 6;
constexpr std::size_t kAlign = 64;

struct Dtype {
  std::string descr;  // normalised
  std::size_t item_size = 0;
};

// Parses and normalises a simple dtype descr ("<f4", "|u1", "=i8", "f8"). Returns an empty descr
// with the reason in why when it is not supported.
Dtype parse_dtype(std::string_view d, std::string& why) {
  Dtype out;
  char order = '=';
  if (!d.empty() && (d[0] == '<' || d[0] == '>' || d[0] == '|' || d[0] == '=')) {
    order = d[0];
    d.remove_prefix(1);
  }
  if (d.size() < 2) {
    why = "expected a dtype such as '<f4'";
    return out;
  }
  const char kind = d[0];
  std::uint64_t size = 0;
  if (!detail::parse_uint64(d.substr(1), size) || d[1] == '+') {
    why = "expected a numeric dtype (b1, i1..i8, u1..u8, f2..f8, c8, c16)";
    return out;
  }
  bool ok = false;
  switch (kind) {
    case 'b':
      ok = size == 1;
      break;
    case 'i':
    case 'u':
      ok = size == 1 || size == 2 || size == 4 || size == 8;
      break;
    case 'f':
      ok = size == 2 || size == 4 || size == 8;
      break;
    case 'c':
      ok = size == 8 || size == 16;
      break;
    default:
      break;
  }
  if (!ok) {
    why = "expected a numeric dtype (b1, i1..i8, u1..u8, f2..f8, c8, c16)";
    return out;
  }
  if (order == '>' && size > 1) {
    why =
        "big-endian dtypes are not supported; expected little-endian (save with "
        "arr.astype(arr.dtype.newbyteorder('<')))";
    return out;
  }
  out.descr = std::string(1, size == 1 ? '|' : '<') + kind + std::to_string(size);
  out.item_size = static_cast<std::size_t>(size);
  return out;
}

// The header's Python dict literal, e.g. {'descr': '<f4', 'fortran_order': False, 'shape': (3,), }
class DictParser {
 public:
  DictParser(const std::string& file, std::string_view text, std::size_t base)
      : file_(file), s_(text), base_(base) {}

  void parse(std::string& descr, std::size_t& descr_at, bool& fortran,
             std::vector<std::size_t>& shape) {
    bool have_descr = false, have_fortran = false, have_shape = false;
    ws();
    expect('{', "'{' opening the header dict");
    while (true) {
      ws();
      if (eat('}')) break;
      const std::size_t key_at = pos_;
      const std::string key = string("a quoted key");
      ws();
      expect(':', "':' after the key");
      ws();
      if (key == "descr" && !have_descr) {
        if (peek() == '[') fail("a simple dtype string (structured dtypes are not supported)");
        descr_at = base_ + pos_;
        descr = string("a dtype string such as '<f4'");
        have_descr = true;
      } else if (key == "fortran_order" && !have_fortran) {
        fortran = boolean();
        have_fortran = true;
      } else if (key == "shape" && !have_shape) {
        shape = tuple();
        have_shape = true;
      } else {
        pos_ = key_at;
        fail("one each of the keys 'descr', 'fortran_order' and 'shape'");
      }
      ws();
      if (eat(',')) continue;
      expect('}', "',' or '}'");
      break;
    }
    ws();
    if (pos_ != s_.size()) fail("only spaces and a newline after the header dict");
    if (!have_descr || !have_fortran || !have_shape) {
      pos_ = 0;
      fail("a dict with 'descr', 'fortran_order' and 'shape'");
    }
  }

 private:
  [[noreturn]] void fail(const std::string& expected) const {
    throw InputError::at_byte(file_, base_ + pos_,
                              "bad npy header: expected " + expected + ", got " +
                                  (pos_ < s_.size() ? detail::quoted(s_.substr(pos_, 24))
                                                    : std::string("the end of the header")));
  }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void ws() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) {
      ++pos_;
    }
  }
  bool eat(char c) {
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  void expect(char c, const char* what) {
    if (!eat(c)) fail(what);
  }
  std::string string(const char* what) {
    const char q = peek();
    if (q != '\'' && q != '"') fail(what);
    const std::size_t end = s_.find(q, pos_ + 1);
    if (end == std::string_view::npos) fail(what);
    std::string out(s_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return out;
  }
  bool boolean() {
    if (s_.substr(pos_, 4) == "True") {
      pos_ += 4;
      return true;
    }
    if (s_.substr(pos_, 5) == "False") {
      pos_ += 5;
      return false;
    }
    fail("True or False");
  }
  std::vector<std::size_t> tuple() {
    std::vector<std::size_t> dims;
    expect('(', "a shape tuple such as (3, 4)");
    while (true) {
      ws();
      if (eat(')')) break;
      const std::size_t start = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
      std::uint64_t d = 0;
      if (!detail::parse_uint64(s_.substr(start, pos_ - start), d) || s_[start] == '+') {
        pos_ = start;
        fail("a dimension (an integer >= 0)");
      }
      eat('L');  // Python 2 long literal
      dims.push_back(static_cast<std::size_t>(d));
      ws();
      if (eat(',')) continue;
      expect(')', "',' or ')' in the shape tuple");
      break;
    }
    return dims;
  }

  const std::string& file_;
  std::string_view s_;
  std::size_t base_;
  std::size_t pos_ = 0;
};

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ',';
  return s + ")";
}

std::size_t product(const std::vector<std::size_t>& shape, bool& overflow) {
  overflow = false;
  std::size_t n = 1;
  for (std::size_t d : shape) {
    if (d == 0) return 0;
  }
  for (std::size_t d : shape) {
    if (n > SIZE_MAX / d) {
      overflow = true;
      return 0;
    }
    n *= d;
  }
  return n;
}

}  // namespace

std::size_t NpyArray::element_count() const {
  bool overflow = false;
  return product(shape, overflow);
}

std::size_t NpyArray::item_size() const {
  std::string why;
  return parse_dtype(dtype, why).item_size;
}

void NpyArray::require(const char* descr, std::size_t needed) const {
  if (dtype != descr) {
    throw InputError::in_file(source, "array has dtype '" + dtype + "', expected '" + descr +
                                          "' for the requested element type (no conversion)");
  }
  const std::size_t n = element_count();
  if (bytes.size() != n * item_size()) {
    throw InputError::in_file(source, "array holds " + std::to_string(bytes.size()) +
                                          " bytes, expected " + std::to_string(n * item_size()) +
                                          " for shape " + shape_text(shape));
  }
  if (needed > n) {
    throw std::out_of_range("npy element " + std::to_string(needed - 1) + " of an array of " +
                            std::to_string(n));
  }
}

NpyArray read_npy(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  if (bytes.size() < kMagicBytes || bytes.compare(0, kMagicBytes, kMagic) != 0) {
    throw InputError::at_byte(file, 0,
                              "bad magic: got " +
                                  detail::quoted(std::string_view(bytes).substr(0, kMagicBytes)) +
                                  ", expected '\\x93NUMPY' (not a .npy file)");
  }
  if (bytes.size() < 10) {
    throw InputError::at_byte(file, bytes.size(), "file ends inside the npy preamble");
  }
  const int major = static_cast<std::uint8_t>(bytes[6]);
  const int minor = static_cast<std::uint8_t>(bytes[7]);
  if ((major != 1 && major != 2 && major != 3) || minor != 0) {
    throw InputError::at_byte(file, 6,
                              "npy format version " + std::to_string(major) + "." +
                                  std::to_string(minor) + ", expected 1.0, 2.0 or 3.0");
  }
  const std::size_t base = major == 1 ? 10 : 12;
  if (bytes.size() < base) {
    throw InputError::at_byte(file, bytes.size(), "file ends inside the npy preamble");
  }
  const std::size_t header_len = major == 1 ? detail::load_le<std::uint16_t>(bytes.data() + 8)
                                            : detail::load_le<std::uint32_t>(bytes.data() + 8);
  if (header_len > bytes.size() - base) {
    throw InputError::at_byte(file, 8,
                              "header length " + std::to_string(header_len) +
                                  " runs past the end of the file (" +
                                  std::to_string(bytes.size()) + " bytes)");
  }
  NpyArray array;
  array.source = file;
  std::string descr;
  std::size_t descr_at = base;
  DictParser(file, std::string_view(bytes).substr(base, header_len), base)
      .parse(descr, descr_at, array.fortran_order, array.shape);
  std::string why;
  const Dtype dtype = parse_dtype(descr, why);
  if (dtype.descr.empty()) {
    throw InputError::at_byte(file, descr_at, "dtype '" + descr + "': " + why);
  }
  array.dtype = dtype.descr;

  const std::size_t data_at = base + header_len;
  const std::size_t available = bytes.size() - data_at;
  bool overflow = false;
  const std::size_t n = product(array.shape, overflow);
  if (overflow || n > available / dtype.item_size) {
    throw InputError::at_byte(file, data_at,
                              "data of shape " + shape_text(array.shape) + " and dtype '" +
                                  array.dtype + "' needs more bytes than the " +
                                  std::to_string(available) + " left in the file");
  }
  array.bytes.assign(bytes.begin() + static_cast<std::ptrdiff_t>(data_at),
                     bytes.begin() + static_cast<std::ptrdiff_t>(data_at + n * dtype.item_size));
  return array;
}

namespace detail {

void write_npy_raw(const std::filesystem::path& path, const char* descr,
                   const std::vector<std::size_t>& shape, bool fortran_order, const void* data,
                   std::size_t count, std::size_t item_size) {
  const std::string file = path.string();
  bool overflow = false;
  const std::size_t n = product(shape, overflow);
  if (overflow || n != count) {
    throw InputError::in_file(file, "shape " + shape_text(shape) + " does not hold the " +
                                        std::to_string(count) + " elements given");
  }
  std::string dict = std::string("{'descr': '") + descr +
                     "', 'fortran_order': " + (fortran_order ? "True" : "False") +
                     ", 'shape': " + shape_text(shape) + ", }";
  // NumPy pads with spaces and a final newline so that the data starts 64-byte aligned.
  const std::size_t hlen = dict.size() + 1;
  std::size_t prefix = kMagicBytes + 2 + 2;
  std::size_t pad = kAlign - (prefix + hlen) % kAlign;
  int major = 1;
  if (hlen + pad > 0xffff) {
    major = 2;
    prefix = kMagicBytes + 2 + 4;
    pad = kAlign - (prefix + hlen) % kAlign;
  }
  std::string out(kMagic, kMagicBytes);
  out += static_cast<char>(major);
  out += '\0';
  if (major == 1) {
    append_le(out, static_cast<std::uint16_t>(hlen + pad));
  } else {
    append_le(out, static_cast<std::uint32_t>(hlen + pad));
  }
  out += dict;
  out.append(pad, ' ');
  out += '\n';
  out.append(static_cast<const char*>(data), count * item_size);
  write_file_atomic(path, out);
}

}  // namespace detail

void write_npy(const std::filesystem::path& path, const std::vector<bool>& data,
               const std::vector<std::size_t>& shape, bool fortran_order) {
  std::vector<std::uint8_t> b(data.begin(), data.end());
  detail::write_npy_raw(path, npy_descr<bool>(), shape, fortran_order, b.data(), b.size(), 1);
}

void write_npy(const std::filesystem::path& path, const NpyArray& array) {
  std::string why;
  const Dtype dtype = parse_dtype(array.dtype, why);
  if (dtype.descr.empty()) {
    throw InputError::in_file(path.string(), "dtype '" + array.dtype + "': " + why);
  }
  bool overflow = false;
  const std::size_t n = product(array.shape, overflow);
  if (overflow || array.bytes.size() != n * dtype.item_size) {
    throw InputError::in_file(path.string(), "array holds " + std::to_string(array.bytes.size()) +
                                                 " bytes, expected " + std::to_string(n) +
                                                 " elements of " + std::to_string(dtype.item_size) +
                                                 " for shape " + shape_text(array.shape));
  }
  detail::write_npy_raw(path, dtype.descr.c_str(), array.shape, array.fortran_order,
                        array.bytes.data(), n, dtype.item_size);
}

}  // namespace sb::io
