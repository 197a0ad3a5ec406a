#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/geometry/se3.hpp"
#include "core/io/oculus.hpp"
#include "core/io/parse_util.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::slurp;
using sb::test::spit;

std::filesystem::path real_ping() {
  return sb::test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw";
}

// Field offsets of a version 0/1 message (Oculus.h OculusSimplePingResult, packed).
constexpr std::size_t kMsgId = 6, kVersion = 8, kPayload = 10, kFlags = 20, kDataSize = 97,
                      kRes = 98, kRanges = 106, kBeams = 108, kImageOffset = 110, kImageSize = 114,
                      kMessageSize = 118, kBearings = 122;

template <class T>
void poke(std::string& bytes, std::size_t offset, T value) {
  std::memcpy(&bytes[offset], &value, sizeof(T));
}

template <class T>
T peek(const std::string& bytes, std::size_t offset) {
  return sb::io::detail::load_le<T>(bytes.data() + offset);
}

// The real message with one change, read back; returns the error message.
std::string error_after(const std::string& name, const std::function<void(std::string&)>& edit) {
  std::string bytes = slurp(real_ping());
  edit(bytes);
  const auto path = sb::test::scratch_dir("oculus_" + name) / "ping.raw";
  spit(path, bytes);
  return input_error_of([&] { sb::io::read_oculus_file(path); });
}

// Re-encodes the real message with another image layout (row gain, 16-bit samples, a flipped
// bearing table) from its decoded samples.
std::string reencode(const std::string& real, bool gain, bool sixteen_bit, bool flip) {
  const std::size_t beams = peek<std::uint16_t>(real, kBeams);
  const std::size_t ranges = peek<std::uint16_t>(real, kRanges);
  const std::size_t offset = peek<std::uint32_t>(real, kImageOffset);
  std::string out = real.substr(0, offset);
  if (flip) {
    for (std::size_t j = 0; j < beams; ++j) {
      poke(out, kBearings + 2 * j, peek<std::int16_t>(real, kBearings + 2 * (beams - 1 - j)));
    }
  }
  for (std::size_t i = 0; i < ranges; ++i) {
    if (gain) sb::io::detail::append_le(out, 1.0f + 0.25f * static_cast<float>(i));
    for (std::size_t j = 0; j < beams; ++j) {
      const std::size_t src = flip ? beams - 1 - j : j;
      const auto v = static_cast<std::uint8_t>(real[offset + i * beams + src]);
      if (sixteen_bit) {
        sb::io::detail::append_le(out, static_cast<std::uint16_t>(v * 257));
      } else {
        out += static_cast<char>(v);
      }
    }
  }
  const auto size = static_cast<std::uint32_t>(out.size() - offset);
  poke(out, kImageSize, size);
  poke(out, kMessageSize, static_cast<std::uint32_t>(out.size()));
  poke(out, kPayload, static_cast<std::uint32_t>(out.size() - 16));
  if (gain) out[kFlags] = static_cast<char>(out[kFlags] | sb::io::kOculusFlagGainPerRow);
  if (sixteen_bit) out[kDataSize] = 1;
  return out;
}

TEST(IoOculus, RealM1200dPingDecodes) {
  const auto pings = sb::io::read_oculus_file(real_ping());
  ASSERT_EQ(pings.size(), 1u);
  const sb::io::OculusPing& o = pings[0];
  const sb::SonarPing& p = o.ping;
  ASSERT_TRUE(p.consistent());
  EXPECT_EQ(p.beams(), 256u);
  EXPECT_EQ(p.range_bins(), 703u);
  EXPECT_EQ(o.message_version, 0);
  EXPECT_EQ(o.ping_id, 415323u);
  EXPECT_EQ(p.index, 415323u);
  EXPECT_EQ(o.master_mode, 2);  // high frequency
  EXPECT_EQ(o.flags, 0x19);     // range in metres, simple return, gain assistance; no row gain
  EXPECT_TRUE(o.row_gain.empty());
  EXPECT_EQ(o.data_size, 0);
  EXPECT_DOUBLE_EQ(o.range_m, 2.0);
  EXPECT_DOUBLE_EQ(o.gain_percent, 50.0);
  EXPECT_NEAR(o.speed_of_sound_used_mps, 1490.6586, 1e-3);
  EXPECT_NEAR(p.sound_speed_mps, 1490.6586, 1e-3);
  EXPECT_NEAR(o.frequency_hz, 2.0989e6, 1e2);  // the M1200d's 2.1 MHz mode
  EXPECT_NEAR(o.range_resolution_m, 0.0028422, 1e-7);
  EXPECT_EQ(o.image_offset, 2048u);
  EXPECT_EQ(o.image_size, 256u * 703u);
  // +-30.00 deg in 0.01 deg steps, increasing: port to starboard.
  EXPECT_NEAR(sb::geom::rad2deg(p.bearings_rad.front()), -30.0, 1e-5);
  EXPECT_NEAR(sb::geom::rad2deg(p.bearings_rad.back()), 30.0, 1e-5);
  EXPECT_NEAR(sb::geom::rad2deg(p.bearings_rad[1]), -29.74, 1e-5);
  for (std::size_t j = 1; j < p.beams(); ++j) EXPECT_GT(p.bearings_rad[j], p.bearings_rad[j - 1]);
  // Bin centres: the last one just short of the 2 m range.
  EXPECT_FLOAT_EQ(p.ranges_m.front(), static_cast<float>(0.5 * o.range_resolution_m));
  EXPECT_NEAR(p.ranges_m.back(), 702.5 * 0.0028421889710794315, 1e-6);
  // The image, pinned: the sum of all samples and a few pixels (xxd of the file).
  double sum = 0.0;
  for (Eigen::Index i = 0; i < p.intensity.size(); ++i) sum += p.intensity.data()[i];
  EXPECT_EQ(sum, 10052524.0);
  EXPECT_NEAR(sum / (256.0 * 703.0), 55.857, 1e-3);
  EXPECT_EQ(p.intensity(0, 0), 42.0f);
  EXPECT_EQ(p.intensity(702, 0), 47.0f);
  EXPECT_EQ(p.intensity(702, 255), 55.0f);
  EXPECT_EQ(p.intensity(350, 128), 237.0f);
}

TEST(IoOculus, ConsecutiveMessagesAreAllRead) {
  const std::string one = slurp(real_ping());
  std::string two = one + one;
  poke(two, one.size() + 53, std::uint32_t{415324});  // second ping id
  const auto path = sb::test::scratch_dir("oculus_two") / "two.raw";
  spit(path, two);
  const auto pings = sb::io::read_oculus_file(path);
  ASSERT_EQ(pings.size(), 2u);
  EXPECT_EQ(pings[1].byte_offset, one.size());
  EXPECT_EQ(pings[1].ping.index, 415324u);
  EXPECT_EQ(pings[0].ping.intensity, pings[1].ping.intensity);
  // An error in the second message names its absolute offset.
  two[one.size()] = 'X';
  spit(path, two);
  EXPECT_NE(
      input_error_of([&] { sb::io::read_oculus_file(path); }).find(": byte 182016: bad magic"),
      std::string::npos);
}

TEST(IoOculus, RowGainSixteenBitAndFlippedTablesGiveTheSameImage) {
  const std::string real = slurp(real_ping());
  const auto reference = sb::io::read_oculus_file(real_ping())[0].ping;
  const auto dir = sb::test::scratch_dir("oculus_variants");
  for (int variant = 0; variant < 3; ++variant) {
    const bool gain = variant == 0, sixteen = variant == 1, flip = variant == 2;
    spit(dir / "v.raw", reencode(real, gain, sixteen, flip));
    const auto o = sb::io::read_oculus_file(dir / "v.raw")[0];
    EXPECT_EQ(o.ping.intensity, reference.intensity) << "variant " << variant;
    EXPECT_EQ(o.ping.bearings_rad, reference.bearings_rad) << "variant " << variant;
    if (gain) {
      ASSERT_EQ(o.row_gain.size(), 703u);
      EXPECT_EQ(o.row_gain[0], 1.0f);
      EXPECT_EQ(o.row_gain[702], 1.0f + 0.25f * 702.0f);
    }
    if (sixteen) {
      EXPECT_EQ(o.bytes_per_sample, 2u);
    }
  }
}

TEST(IoOculus, VersionTwoLayoutIsRead) {
  // Rebuild the real ping as an OculusSimplePingResult2: the fire message grows by 36 bytes
  // (ext flags, reserved words), the result by heading/pitch/roll, a float64 start time and
  // four spare words.
  const std::string v1 = slurp(real_ping());
  std::string v2 = v1.substr(0, 53) + std::string(36, '\0');
  v2 += v1.substr(53, 32);              // ping id, status, frequency, temperature, pressure
  sb::io::detail::append_le(v2, 10.0);  // heading
  sb::io::detail::append_le(v2, 1.0);   // pitch
  sb::io::detail::append_le(v2, -1.0);  // roll
  v2 += v1.substr(85, 8);               // speed of sound used
  sb::io::detail::append_le(v2, 12.5);  // ping start time, s
  v2 += v1.substr(97, 13);              // data size, range resolution, counts
  v2 += std::string(16, '\0');          // spare words
  const std::size_t fields = v2.size();
  v2 += v1.substr(110, 12);  // offset, size, message size (patched below)
  v2 += v1.substr(122, 512);
  const std::uint32_t offset = 2048 + 80;
  v2.resize(offset, '\0');
  v2 += v1.substr(2048);
  poke(v2, kVersion, std::uint16_t{2});
  poke(v2, kPayload, static_cast<std::uint32_t>(v2.size() - 16));
  poke(v2, fields, offset);
  poke(v2, fields + 8, static_cast<std::uint32_t>(v2.size()));
  ASSERT_EQ(fields, 190u);
  const auto path = sb::test::scratch_dir("oculus_v2") / "v2.raw";
  spit(path, v2);
  const auto o = sb::io::read_oculus_file(path)[0];
  const auto reference = sb::io::read_oculus_file(real_ping())[0];
  EXPECT_EQ(o.message_version, 2);
  EXPECT_EQ(o.ping.stamp_s, 12.5);
  EXPECT_EQ(o.ping_id, reference.ping_id);
  EXPECT_EQ(o.range_resolution_m, reference.range_resolution_m);
  EXPECT_EQ(o.ping.intensity, reference.ping.intensity);
  EXPECT_EQ(o.ping.bearings_rad, reference.ping.bearings_rad);
}

// Every corruption names the file, the byte offset of the field at fault and the value.
// What no imaging sonar produces is refused at the field: an unknown message version, a ping of
// one beam or one range bin, ranges whose float values overflow or vanish, a beam looking
// sideways or back (the realism report failed with exit 3 on these).
TEST(IoOculus, ImplausiblePingsAreRejectedWithTheirByteOffset) {
  const std::string file = "ping.raw: byte ";
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  for (std::uint16_t version : {3, 7}) {
    const std::string e = error_after("version_" + std::to_string(version),
                                      [&](std::string& b) { poke(b, kVersion, version); });
    EXPECT_TRUE(has(e, file + "8: message version " + std::to_string(version) +
                           ", expected 0, 1 (OculusSimplePingResult) or 2"))
        << e;
  }
  std::string e =
      error_after("one_beam", [](std::string& b) { poke(b, kBeams, std::uint16_t{1}); });
  EXPECT_TRUE(has(e, file + "108: beam count 1, expected at least 2 beams")) << e;
  e = error_after("one_range", [](std::string& b) { poke(b, kRanges, std::uint16_t{1}); });
  EXPECT_TRUE(has(e, file + "106: range count 1, expected at least 2 bins")) << e;
  e = error_after("huge_res", [](std::string& b) { poke(b, kRes, 1e300); });
  EXPECT_TRUE(has(e, file + "98: range resolution 1e+300 m over 703 bins reaches")) << e;
  e = error_after("tiny_res", [](std::string& b) { poke(b, kRes, 1e-300); });
  EXPECT_TRUE(has(e, file + "98: range resolution 1e-300 m over 703 bins")) << e;
  EXPECT_TRUE(has(e, "expected a resolution of at least 1e-06 m and a range of at most 10000 m"))
      << e;
  e = error_after("port_90", [](std::string& b) { poke(b, kBearings, std::int16_t{-9000}); });
  EXPECT_TRUE(has(e, file + "122: bearing of beam 0 is -90 deg; expected strictly between -90 and "
                            "90 deg"))
      << e;
  e = error_after("starboard_327",
                  [](std::string& b) { poke(b, kBearings + 2 * 255, std::int16_t{32767}); });
  EXPECT_TRUE(has(e, file + "632: bearing of beam 255 is 327.67 deg")) << e;
}

TEST(IoOculus, CorruptionsAreRejectedWithTheirByteOffset) {
  const std::string file = "ping.raw: byte ";
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  std::string e = error_after("magic", [](std::string& b) { b[0] = 'X'; });
  EXPECT_TRUE(has(e, file + "0: bad magic 0x4f58, expected 0x4f53")) << e;
  e = error_after("id", [](std::string& b) { poke(b, kMsgId, std::uint16_t{128}); });
  EXPECT_TRUE(has(e, file + "6: message id 128, expected 35")) << e;
  e = error_after("short_header", [](std::string& b) { b.resize(10); });
  EXPECT_TRUE(has(e, file + "0: truncated message header: 10 bytes left, expected 16")) << e;
  e = error_after("short_payload", [](std::string& b) { b.resize(b.size() - 100); });
  EXPECT_TRUE(has(e, file + "10: payload size 182000 needs 182016 bytes")) << e;
  EXPECT_TRUE(has(e, "only 181916 are left")) << e;
  e = error_after("image_size", [](std::string& b) { poke(b, kImageSize, std::uint32_t{1000}); });
  EXPECT_TRUE(has(e, file + "114: image size 1000 bytes disagrees with 703 ranges x 256 beams x "
                            "1 bytes = 179968"))
      << e;
  e = error_after("beams", [](std::string& b) { poke(b, kBeams, std::uint16_t{255}); });
  EXPECT_TRUE(has(e, file + "114: image size 179968 bytes disagrees with 703 ranges x 255 beams"))
      << e;
  e = error_after("gain_flag", [](std::string& b) { b[kFlags] |= 0x04; });
  EXPECT_TRUE(has(e, "+ 4 gain bytes a row = 182780")) << e;
  e = error_after("offset", [](std::string& b) { poke(b, kImageOffset, std::uint32_t{4096}); });
  EXPECT_TRUE(has(e, file + "110: image at offset 4096 (179968 bytes) runs past the end")) << e;
  e = error_after("overlap", [](std::string& b) { poke(b, kImageOffset, std::uint32_t{200}); });
  EXPECT_TRUE(has(e, file + "110: image offset 200 overlaps the bearing table")) << e;
  e = error_after("nan",
                  [](std::string& b) { poke(b, kRes, std::numeric_limits<double>::quiet_NaN()); });
  EXPECT_TRUE(has(e, file + "98: range resolution nan m, expected a finite value > 0")) << e;
  e = error_after("inf",
                  [](std::string& b) { poke(b, kRes, std::numeric_limits<double>::infinity()); });
  EXPECT_TRUE(has(e, file + "98: range resolution inf m")) << e;
  e = error_after("zero_res", [](std::string& b) { poke(b, kRes, 0.0); });
  EXPECT_TRUE(has(e, file + "98: range resolution 0 m")) << e;
  e = error_after("zero_beams", [](std::string& b) { poke(b, kBeams, std::uint16_t{0}); });
  EXPECT_TRUE(has(e, file + "108: beam count 0, expected at least 2 beams")) << e;
  e = error_after("zero_ranges", [](std::string& b) { poke(b, kRanges, std::uint16_t{0}); });
  EXPECT_TRUE(has(e, file + "106: range count 0")) << e;
  e = error_after("many_beams", [](std::string& b) { poke(b, kBeams, std::uint16_t{65535}); });
  EXPECT_TRUE(has(e, file + "110: image offset 2048 overlaps the bearing table, which ends at "
                            "byte 131192"))
      << e;
  e = error_after("data_size", [](std::string& b) { b[kDataSize] = 3; });
  EXPECT_TRUE(has(e, file + "97: data size code 3, expected 0 (8-bit) or 1 (16-bit")) << e;
  e = error_after("msg_size", [](std::string& b) { poke(b, kMessageSize, std::uint32_t{5}); });
  EXPECT_TRUE(has(e, file + "118: message size 5 disagrees with the header's payload size")) << e;
  e = error_after("bearings", [](std::string& b) { poke(b, kBearings + 2, std::int16_t{-3000}); });
  EXPECT_TRUE(has(e, file + "122: bearing table is not strictly monotonic")) << e;
  e = error_after("empty", [](std::string& b) { b.clear(); });
  EXPECT_TRUE(has(e, file + "0: empty file")) << e;
  // A trailing partial message after a good one.
  e = error_after("trailing", [](std::string& b) { b += b.substr(0, 40); });
  EXPECT_TRUE(has(e, file + "182026: payload size 182000 needs 182016 bytes")) << e;
}

}  // namespace
