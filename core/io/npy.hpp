// NumPy .npy arrays (format versions 1.0, 2.0 and 3.0), for exchanging tensors, masks and
// training data with Python.
//
// The reader throws sb::InputError::at_byte naming the file and the byte offset of the first
// problem, the value found and what was expected. Writers go through AtomicFile: on any error they
// throw InputError naming the target and leave no file behind.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

namespace sb::io {

// NumPy dtype descriptor of an element type: bool "|b1", int8 "|i1", uint8 "|u1", int16 "<i2",
// uint16 "<u2", int32 "<i4", uint32 "<u4", int64 "<i8", uint64 "<u8", float "<f4", double "<f8".
template <class T>
constexpr const char* npy_descr();

// An array as stored: raw little-endian element bytes plus dtype and shape.
struct NpyArray {
  std::string source;               // file it was read from, named in errors (may be empty)
  std::string dtype;                // descr, normalised: '<' for multi-byte, '|' for 1-byte types
  std::vector<std::size_t> shape;   // empty for a 0-d (scalar) array
  bool fortran_order = false;       // true: column-major element order
  std::vector<std::uint8_t> bytes;  // element_count() * item_size() bytes in storage order

  // Product of shape (1 for a 0-d array).
  std::size_t element_count() const;
  // Bytes per element, from dtype.
  std::size_t item_size() const;

  // The elements in storage order (see fortran_order) as T. Throws InputError naming source when
  // dtype is not npy_descr<T>() (no silent conversion) or bytes has the wrong length.
  template <class T>
  std::vector<T> values() const;
  // One element by its index in storage order; the same checks, and std::out_of_range for an
  // index past the end.
  template <class T>
  T at(std::size_t flat_index) const;

 private:
  // Throws unless dtype == descr, bytes fits shape and at least `needed` elements exist.
  void require(const char* descr, std::size_t needed) const;
};

// Reads a .npy file. Supported dtypes: b1, i1/i2/i4/i8, u1/u2/u4/u8, f2/f4/f8, c8/c16,
// little-endian or byte-order-free. Throws InputError::at_byte on a bad magic string or version, a
// header that is not the Python dict {'descr': ..., 'fortran_order': ..., 'shape': (...)}, a
// big-endian or structured dtype, or data shorter than the shape needs (checked before allocating).
// Bytes after the data are ignored, as NumPy does.
NpyArray read_npy(const std::filesystem::path& path);

// Writes an array in the layout NumPy writes (version 1.0, or 2.0 for headers above 64 KiB;
// header padded to a multiple of 64 bytes). Throws InputError when the product of shape differs
// from the element count.
template <class T>
void write_npy(const std::filesystem::path& path, const T* data, std::size_t count,
               const std::vector<std::size_t>& shape, bool fortran_order = false);
template <class T>
void write_npy(const std::filesystem::path& path, const std::vector<T>& data,
               const std::vector<std::size_t>& shape, bool fortran_order = false);
void write_npy(const std::filesystem::path& path, const std::vector<bool>& data,
               const std::vector<std::size_t>& shape, bool fortran_order = false);
// Writes an array as read: write -> read -> write is byte-exact. Throws InputError when dtype is
// unsupported or bytes does not match shape.
void write_npy(const std::filesystem::path& path, const NpyArray& array);

// --- implementation ----------------------------------------------------------------------------

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "npy element copies assume little-endian");

namespace detail {
template <class T>
struct npy_unsupported : std::false_type {};
void write_npy_raw(const std::filesystem::path& path, const char* descr,
                   const std::vector<std::size_t>& shape, bool fortran_order, const void* data,
                   std::size_t count, std::size_t item_size);
}  // namespace detail

template <class T>
constexpr const char* npy_descr() {
  if constexpr (std::is_same_v<T, bool>)
    return "|b1";
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return "|i1";
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return "|u1";
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return "<i2";
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return "<u2";
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return "<i4";
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return "<u4";
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return "<i8";
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return "<u8";
  else if constexpr (std::is_same_v<T, float>)
    return "<f4";
  else if constexpr (std::is_same_v<T, double>)
    return "<f8";
  else
    static_assert(detail::npy_unsupported<T>::value, "no NumPy dtype for this element type");
}

template <class T>
std::vector<T> NpyArray::values() const {
  require(npy_descr<T>(), 0);
  std::vector<T> out(element_count());
  if constexpr (std::is_same_v<T, bool>) {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = bytes[i] != 0;
  } else if (!out.empty()) {
    std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  }
  return out;
}

template <class T>
T NpyArray::at(std::size_t flat_index) const {
  require(npy_descr<T>(), flat_index + 1);
  if constexpr (std::is_same_v<T, bool>) {
    return bytes[flat_index] != 0;
  } else {
    T v;
    std::memcpy(&v, bytes.data() + flat_index * sizeof(T), sizeof(T));
    return v;
  }
}

template <class T>
void write_npy(const std::filesystem::path& path, const T* data, std::size_t count,
               const std::vector<std::size_t>& shape, bool fortran_order) {
  detail::write_npy_raw(path, npy_descr<T>(), shape, fortran_order, data, count, sizeof(T));
}

template <class T>
void write_npy(const std::filesystem::path& path, const std::vector<T>& data,
               const std::vector<std::size_t>& shape, bool fortran_order) {
  write_npy(path, data.data(), data.size(), shape, fortran_order);
}

}  // namespace sb::io
