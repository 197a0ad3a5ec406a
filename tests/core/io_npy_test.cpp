#include <gtest/gtest.h>

#include <limits>

#include "core/io/npy.hpp"
#include "core/io/parse_util.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

// A .npy file with the given version and header text (padded as NumPy does) and data bytes.
std::string npy_file(int major, const std::string& dict, const std::string& data) {
  const std::size_t prefix = major == 1 ? 10 : 12;
  std::string header = dict;
  while ((prefix + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = std::string("\x93NUMPY", 6) + static_cast<char>(major) + '\0';
  if (major == 1) {
    sb::io::detail::append_le(out, static_cast<std::uint16_t>(header.size()));
  } else {
    sb::io::detail::append_le(out, static_cast<std::uint32_t>(header.size()));
  }
  return out + header + data;
}

template <class T>
void expect_round_trip(const std::filesystem::path& dir, const std::vector<T>& v,
                       const std::vector<std::size_t>& shape) {
  const std::string name = std::string("a") + sb::io::npy_descr<T>() + ".npy";
  sb::io::write_npy(dir / name, v, shape);
  const sb::io::NpyArray a = sb::io::read_npy(dir / name);
  EXPECT_EQ(a.dtype, sb::io::npy_descr<T>());
  EXPECT_EQ(a.shape, shape);
  EXPECT_FALSE(a.fortran_order);
  EXPECT_EQ(a.values<T>(), v) << name;
  sb::io::write_npy(dir / ("b" + name), a);
  EXPECT_EQ(slurp(dir / name), slurp(dir / ("b" + name))) << name;
}

TEST(IoNpy, Float32WritesTheNumpyLayout) {
  const auto dir = sb::test::scratch_dir("npy_layout");
  std::vector<float> v(12);
  for (int i = 0; i < 12; ++i) v[i] = 0.5f * i - 1.0f;
  sb::io::write_npy(dir / "a.npy", v, {3, 4});
  const std::string bytes = slurp(dir / "a.npy");
  ASSERT_EQ(bytes.size(), 128u + 48u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 118u);  // header length, little-endian uint16
  EXPECT_EQ(bytes[9], '\0');
  EXPECT_EQ(bytes.substr(10, 59), "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }");
  EXPECT_EQ(bytes[127], '\n');
  const sb::io::NpyArray a = sb::io::read_npy(dir / "a.npy");
  EXPECT_EQ(a.element_count(), 12u);
  EXPECT_EQ(a.item_size(), 4u);
  EXPECT_EQ(a.at<float>(7), 2.5f);
}

TEST(IoNpy, EveryElementTypeRoundTripsByteExact) {
  const auto dir = sb::test::scratch_dir("npy_types");
  expect_round_trip<float>(dir, {1.5f, -0.0f, std::numeric_limits<float>::max()}, {3});
  expect_round_trip<double>(dir, {1e-300, 2.0, 3.0, 4.0}, {2, 2});
  expect_round_trip<std::int32_t>(dir, {-2147483647 - 1, 0, 7}, {3, 1});
  expect_round_trip<std::int64_t>(dir, {-(1ll << 62), 5}, {2});
  expect_round_trip<std::uint8_t>(dir, {0, 255, 128, 1}, {1, 2, 2});
  expect_round_trip<std::uint16_t>(dir, {65535, 1}, {2});
  expect_round_trip<std::uint32_t>(dir, {4000000000u}, {1});
  expect_round_trip<std::int16_t>(dir, {-32768, 32767}, {2});
  expect_round_trip<std::int8_t>(dir, {-128, 127}, {2});
  expect_round_trip<std::uint64_t>(dir, {~0ull}, {1, 1});

  sb::io::write_npy(dir / "mask.npy", std::vector<bool>{true, false, true, true}, {2, 2});
  const sb::io::NpyArray m = sb::io::read_npy(dir / "mask.npy");
  EXPECT_EQ(m.dtype, "|b1");
  EXPECT_EQ(m.values<bool>(), (std::vector<bool>{true, false, true, true}));
  EXPECT_EQ(m.bytes, (std::vector<std::uint8_t>{1, 0, 1, 1}));
}

TEST(IoNpy, FortranOrderScalarsAndEmptyArrays) {
  const auto dir = sb::test::scratch_dir("npy_shapes");
  const std::vector<double> v = {1, 2, 3, 4, 5, 6};
  sb::io::write_npy(dir / "f.npy", v, {2, 3}, true);
  const sb::io::NpyArray f = sb::io::read_npy(dir / "f.npy");
  EXPECT_TRUE(f.fortran_order);
  EXPECT_EQ(f.values<double>(), v);
  sb::io::write_npy(dir / "s.npy", std::vector<double>{42.0}, {});
  const sb::io::NpyArray s = sb::io::read_npy(dir / "s.npy");
  EXPECT_TRUE(s.shape.empty());
  EXPECT_EQ(s.at<double>(0), 42.0);
  sb::io::write_npy(dir / "e.npy", std::vector<float>{}, {0, 3});
  const sb::io::NpyArray e = sb::io::read_npy(dir / "e.npy");
  EXPECT_EQ(e.shape, (std::vector<std::size_t>{0, 3}));
  EXPECT_TRUE(e.values<float>().empty());
  EXPECT_NE(slurp(dir / "s.npy").find("'shape': (), }"), std::string::npos);
  EXPECT_NE(slurp(dir / "e.npy").find("'shape': (0, 3), }"), std::string::npos);
}

TEST(IoNpy, Version2And3HeadersAndPython2Longs) {
  const auto dir = sb::test::scratch_dir("npy_v2");
  std::string data;
  sb::io::detail::append_le(data, std::int32_t{-9});
  sb::io::detail::append_le(data, std::int32_t{11});
  spit(dir / "v2.npy", npy_file(2, "{'descr':'<i4','fortran_order':False,'shape':(2L,)}", data));
  const sb::io::NpyArray a = sb::io::read_npy(dir / "v2.npy");
  EXPECT_EQ(a.values<std::int32_t>(), (std::vector<std::int32_t>{-9, 11}));
  spit(dir / "v3.npy",
       npy_file(3, "{\"shape\": (1, 2), \"fortran_order\": False, \"descr\": \"=i4\"}", data));
  const sb::io::NpyArray b = sb::io::read_npy(dir / "v3.npy");
  EXPECT_EQ(b.dtype, "<i4");
  EXPECT_EQ(b.shape, (std::vector<std::size_t>{1, 2}));
}

TEST(IoNpy, BadMagicIsRejectedAtByteZero) {
  const auto path = sb::test::scratch_dir("npy_magic") / "a.npy";
  spit(path, "PK\x03\x04 this is a zip archive, maybe an .npz");
  const std::string msg = input_error_of([&] { sb::io::read_npy(path); });
  EXPECT_NE(msg.find(path.string() + ": byte 0: bad magic: got 'PK\\x03\\x04 t'"),
            std::string::npos)
      << msg;
}

TEST(IoNpy, BadHeaderDictNamesTheOffendingByte) {
  const auto path = sb::test::scratch_dir("npy_dict") / "a.npy";
  const std::string dict = "{'descr': '<f4', 'fortran_order': Nope, 'shape': (1,), }";
  spit(path, npy_file(1, dict, std::string(4, '\0')));
  std::string msg = input_error_of([&] { sb::io::read_npy(path); });
  EXPECT_NE(msg.find(": byte " + std::to_string(10 + dict.find("Nope")) +
                     ": bad npy header: expected True or False, got 'Nope"),
            std::string::npos)
      << msg;
  spit(path, npy_file(1, "{'descr': '<f4', 'shape': (1,), }", std::string(4, '\0')));
  msg = input_error_of([&] { sb::io::read_npy(path); });
  EXPECT_NE(msg.find(": byte 10: bad npy header: expected a dict with 'descr'"), std::string::npos)
      << msg;
  spit(path, npy_file(1, "{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (1,), }",
                      std::string(4, '\0')));
  msg = input_error_of([&] { sb::io::read_npy(path); });
  EXPECT_NE(msg.find("byte 20: bad npy header: expected a simple dtype string"), std::string::npos)
      << msg;
  std::string truncated =
      npy_file(1, "{'descr': '<f4', 'fortran_order': False, 'shape': (1,), }", "");
  spit(path, truncated.substr(0, 40));
  msg = input_error_of([&] { sb::io::read_npy(path); });
  EXPECT_NE(msg.find(": byte 8: header length 118 runs past the end"), std::string::npos) << msg;
}

TEST(IoNpy, BigEndianAndShortDataAreRejected) {
  const auto dir = sb::test::scratch_dir("npy_bad");
  const std::string dict = "{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }";
  spit(dir / "be.npy", npy_file(1, dict, std::string(16, '\0')));
  std::string msg = input_error_of([&] { sb::io::read_npy(dir / "be.npy"); });
  EXPECT_NE(msg.find(": byte " + std::to_string(10 + dict.find("'>f8'")) +
                     ": dtype '>f8': big-endian dtypes are not supported"),
            std::string::npos)
      << msg;

  spit(dir / "short.npy",
       npy_file(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (1000, 1000000000000), }",
                std::string(16, '\0')));
  msg = input_error_of([&] { sb::io::read_npy(dir / "short.npy"); });
  EXPECT_NE(msg.find(": byte 128: data of shape (1000, 1000000000000) and dtype '<f8' needs more "
                     "bytes than the 16 left"),
            std::string::npos)
      << msg;
}

TEST(IoNpy, TypedAccessChecksTheDtype) {
  const auto dir = sb::test::scratch_dir("npy_access");
  sb::io::write_npy(dir / "a.npy", std::vector<double>{1.0, 2.0}, {2});
  const sb::io::NpyArray a = sb::io::read_npy(dir / "a.npy");
  const std::string msg = input_error_of([&] { a.values<float>(); });
  EXPECT_NE(msg.find("array has dtype '<f8', expected '<f4'"), std::string::npos) << msg;
  EXPECT_THROW(a.at<double>(2), std::out_of_range);
  EXPECT_EQ(a.at<double>(1), 2.0);
}

TEST(IoNpy, FailedWritesLeaveNoFile) {
  const auto dir = sb::test::scratch_dir("npy_fail");
  const std::string msg = input_error_of([&] {
    sb::io::write_npy(dir / "a.npy", std::vector<float>{1, 2, 3}, {2, 2});
  });
  EXPECT_NE(msg.find("shape (2, 2) does not hold the 3 elements given"), std::string::npos) << msg;
  EXPECT_TRUE(nothing_written(dir / "a.npy"));
  spit(dir / "plain", "x");
  input_error_of([&] { sb::io::write_npy(dir / "plain" / "a.npy", std::vector<float>{1}, {1}); });
  EXPECT_TRUE(nothing_written(dir / "plain" / "a.npy"));
}

}  // namespace
