#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/geometry/se3.hpp"
#include "core/io/aris.hpp"
#include "core/io/parse_util.hpp"
#include "core/random/stream.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

// A ping on the grid an ARIS 3000 stores: 128 beams over 30 deg, samples every 10 us from a
// 1000 us delay at 1500 m/s (0.75 m, 7.5 mm steps).
sb::SonarPing aris_ping(std::size_t beams, std::size_t samples, std::uint64_t index,
                        sb::RandomStream& rng) {
  sb::SonarPing p;
  p.index = index;
  p.stamp_s = static_cast<double>(1700000000000000ull + index * 66667ull) / 1e6;
  p.sound_speed_mps = 1500.0;
  p.frequency_hz = 3.0e6;
  const double fov_deg = beams == 96 || beams == 48 ? 28.0 : 30.0;
  for (std::size_t c = 0; c < beams; ++c) {
    p.bearings_rad.push_back(static_cast<float>(
        sb::geom::deg2rad(-0.5 * fov_deg + (c + 0.5) * fov_deg / static_cast<double>(beams))));
  }
  for (std::size_t i = 0; i < samples; ++i) {
    p.ranges_m.push_back(static_cast<float>(0.75 + 0.0075 * static_cast<double>(i)));
  }
  p.intensity.resize(static_cast<Eigen::Index>(samples), static_cast<Eigen::Index>(beams));
  for (Eigen::Index k = 0; k < p.intensity.size(); ++k) {
    p.intensity.data()[k] = static_cast<float>(rng.uniform_index(256));
  }
  return p;
}

std::vector<sb::SonarPing> aris_pings(std::size_t n, std::size_t beams = 128,
                                      std::size_t samples = 40) {
  sb::RandomStream rng = sb::RandomStream(7).substream("aris");
  std::vector<sb::SonarPing> pings;
  for (std::size_t k = 0; k < n; ++k) pings.push_back(aris_ping(beams, samples, k, rng));
  return pings;
}

template <class T>
void poke(std::string& bytes, std::size_t offset, T value) {
  std::memcpy(&bytes[offset], &value, sizeof(T));
}

TEST(IoAris, WriteReadWriteIsExactAndFollowsTheSdkLayout) {
  const auto dir = sb::test::scratch_dir("aris_round_trip");
  const auto pings = aris_pings(3);
  sb::io::write_aris(dir / "a.aris", pings, {false, 1234});
  const std::string bytes = slurp(dir / "a.aris");
  const std::size_t frame_bytes = 1024 + 128 * 40;
  ASSERT_EQ(bytes.size(), 1024 + 3 * frame_bytes);
  // Signatures, the SDK's field offsets, samples x beams with beam 0 on the right.
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(bytes.data()), 0x05464444u);
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(bytes.data() + 4), 3u);     // FrameCount
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(bytes.data() + 16), 128u);  // NumRawBeams
  const char* f1 = bytes.data() + 1024 + frame_bytes;
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(f1 + 12), 0x05464444u);
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(f1 + 0), 1u);       // FrameIndex
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(f1 + 436), 9u);     // PingMode: 128 beams
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(f1 + 452), 10u);    // SamplePeriod, us
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(f1 + 476), 1000u);  // SampleStartDelay, us
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(f1 + 468), 40u);    // SamplesPerBeam
  EXPECT_EQ(sb::io::detail::load_le<float>(f1 + 464), 1500.0f);        // SoundSpeed
  EXPECT_EQ(sb::io::detail::load_le<std::uint64_t>(f1 + 4), 1700000000066667ull);  // FrameTime
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(f1 + 484), 1u);                 // ARIS 3000
  EXPECT_EQ(sb::io::detail::load_le<std::uint32_t>(f1 + 488), 1234u);
  const auto* s = reinterpret_cast<const std::uint8_t*>(f1 + 1024);
  EXPECT_EQ(s[0], pings[1].intensity(0, 127));  // file beam 0 = starboard column
  EXPECT_EQ(s[127], pings[1].intensity(0, 0));
  EXPECT_EQ(s[128 * 5 + 3], pings[1].intensity(5, 124));  // sample 5, file beam 3

  const sb::io::ArisFile aris = sb::io::read_aris(dir / "a.aris");
  ASSERT_EQ(aris.frames.size(), 3u);
  EXPECT_EQ(aris.declared_frame_count, 3u);
  EXPECT_EQ(aris.serial_number, 1234u);
  for (std::size_t k = 0; k < 3; ++k) {
    const sb::SonarPing& a = aris.frames[k];
    const sb::SonarPing& b = pings[k];
    EXPECT_EQ(a.intensity, b.intensity) << "frame " << k;
    EXPECT_EQ(a.stamp_s, b.stamp_s) << "frame " << k;
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.sound_speed_mps, 1500.0);
    EXPECT_EQ(a.frequency_hz, 3.0e6);
    EXPECT_TRUE(aris.frame_info[k].high_frequency);
    ASSERT_TRUE(a.consistent());
    for (std::size_t j = 0; j < 128; ++j) EXPECT_NEAR(a.bearings_rad[j], b.bearings_rad[j], 1e-7);
    for (std::size_t i = 0; i < 40; ++i) EXPECT_NEAR(a.ranges_m[i], b.ranges_m[i], 1e-6);
  }
  EXPECT_NEAR(sb::geom::rad2deg(aris.frames[0].bearings_rad[0]), -15.0 + 15.0 / 128.0, 1e-5);
  sb::io::write_aris(dir / "b.aris", aris.frames, {false, 1234});
  EXPECT_EQ(slurp(dir / "b.aris"), bytes);
}

TEST(IoAris, OtherBeamCountsAndTheTelephotoLens) {
  const auto dir = sb::test::scratch_dir("aris_beams");
  for (std::size_t beams : {48u, 64u, 96u}) {
    const auto pings = aris_pings(1, beams, 8);
    sb::io::write_aris(dir / "a.aris", pings);
    const auto aris = sb::io::read_aris(dir / "a.aris");
    EXPECT_EQ(aris.frames[0].beams(), beams);
    EXPECT_EQ(aris.frames[0].intensity, pings[0].intensity);
    const double fov = beams == 64 ? 30.0 : 28.0;
    EXPECT_NEAR(sb::geom::rad2deg(aris.frames[0].bearings_rad.back()), fov / 2 - fov / 2 / beams,
                1e-5);
  }
  // Telephoto: a 14 deg sector; the 30 deg pings are refused, 14 deg ones accepted.
  auto pings = aris_pings(1, 48, 8);
  const std::string e = input_error_of([&] {
    sb::io::write_aris(dir / "t.aris", pings, {true, 0});
  });
  EXPECT_NE(e.find("ping 0: beam 0 at "), std::string::npos) << e;
  EXPECT_NE(e.find("a 14 deg sector); the file does not store bearings"), std::string::npos) << e;
  EXPECT_TRUE(nothing_written(dir / "t.aris"));
  for (std::size_t c = 0; c < 48; ++c) {
    pings[0].bearings_rad[c] = static_cast<float>(sb::geom::deg2rad(-7.0 + (c + 0.5) * 14.0 / 48));
  }
  sb::io::write_aris(dir / "t.aris", pings, {true, 0});
  const auto aris = sb::io::read_aris(dir / "t.aris");
  EXPECT_TRUE(aris.frame_info[0].large_lens);
  EXPECT_NEAR(sb::geom::rad2deg(aris.frames[0].bearings_rad[0]), -7.0 + 7.0 / 48.0, 1e-5);
}

// The file with one change, read back; returns the error message.
std::string error_after(const std::string& name, const std::function<void(std::string&)>& edit) {
  const auto dir = sb::test::scratch_dir("aris_bad_" + name);
  sb::io::write_aris(dir / "f.aris", aris_pings(3));
  std::string bytes = slurp(dir / "f.aris");
  edit(bytes);
  spit(dir / "f.aris", bytes);
  return input_error_of([&] { sb::io::read_aris(dir / "f.aris"); });
}

// What no ARIS records is refused at the field: one sample per beam, a sound speed outside water's
// (a denormal or a huge float gave zero or infinite ranges), samples beyond 10 km.
TEST(IoAris, ImplausibleFramesAreRejectedWithTheirByteOffset) {
  const std::string at = "f.aris: byte ";
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  std::string e =
      error_after("one_sample", [](std::string& b) { poke(b, 1024 + 468, std::uint32_t{1}); });
  EXPECT_TRUE(has(e, at + "1492: frame 0: 1 samples per beam, expected at least 2")) << e;
  e = error_after("denormal_speed", [](std::string& b) { poke(b, 1024 + 464, 1e-45f); });
  EXPECT_TRUE(has(e, at + "1488: frame 0: sound speed 1e-45 m/s, expected 1000..2000 m/s")) << e;
  e = error_after("huge_speed", [](std::string& b) { poke(b, 1024 + 464, 3.4e38f); });
  EXPECT_TRUE(has(e, at + "1488: frame 0: sound speed 3.4e+38 m/s, expected 1000..2000 m/s")) << e;
  e = error_after("huge_delay",
                  [](std::string& b) { poke(b, 1024 + 476, std::uint32_t{0xffffffffu}); });
  EXPECT_TRUE(has(e, at + "1500: frame 0: the last sample lies at ")) << e;
  EXPECT_TRUE(has(e, "(SampleStartDelay 4294967295 us")) << e;
  EXPECT_TRUE(has(e, "expected at most 10000 m")) << e;
}

TEST(IoAris, CorruptionsAreRejectedWithTheirByteOffset) {
  const std::size_t frame = 1024 + 128 * 40;  // 6144 bytes a frame
  const std::string at = "f.aris: byte ";
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  std::string e = error_after("file_sig", [](std::string& b) { b[0] = 'X'; });
  EXPECT_TRUE(has(e, at + "0: file signature 0x05464458, expected 0x05464444")) << e;
  e = error_after("frame_sig", [&](std::string& b) { b[1024 + frame + 12] = 0; });
  EXPECT_TRUE(has(e, at + "7180: frame 1: frame signature 0x05464400, expected 0x05464444")) << e;
  e = error_after("truncated", [](std::string& b) { b.resize(b.size() - 10); });
  EXPECT_TRUE(has(e, at + "13312: frame 2: truncated frame: 128 beams x 40 samples = 5120 sample "
                          "bytes after its 1024-byte header, but only 5110 are left (missing 10 "
                          "bytes)"))
      << e;
  e = error_after("short_header", [&](std::string& b) { b.resize(1024 + frame + 100); });
  EXPECT_TRUE(has(e, at + "7168: frame 1: truncated frame header: 100 bytes left, expected 1024 "
                          "(missing 924)"))
      << e;
  e = error_after("samples", [](std::string& b) { poke(b, 1024 + 468, std::uint32_t{41}); });
  EXPECT_TRUE(has(e, "frame 1: frame signature")) << e;  // frame 0 grew: frame 1 is misaligned
  e = error_after("oversized",
                  [](std::string& b) { poke(b, 1024 + 468, std::uint32_t{0xffffffffu}); });
  EXPECT_TRUE(has(e, at + "1024: frame 0: truncated frame: 128 beams x 4294967295 samples")) << e;
  e = error_after("mode", [](std::string& b) { poke(b, 1024 + 436, std::uint32_t{13}); });
  EXPECT_TRUE(has(e, at + "1460: frame 0: ping mode 13 gives no beam count")) << e;
  e = error_after("zero_samples", [](std::string& b) { poke(b, 1024 + 468, std::uint32_t{0}); });
  EXPECT_TRUE(has(e, at + "1492: frame 0: 0 samples per beam")) << e;
  e = error_after("zero_period", [](std::string& b) { poke(b, 1024 + 452, std::uint32_t{0}); });
  EXPECT_TRUE(has(e, at + "1476: frame 0: sample period 0 us")) << e;
  e = error_after("nan_speed", [](std::string& b) {
    poke(b, 1024 + 464, std::numeric_limits<float>::quiet_NaN());
  });
  EXPECT_TRUE(has(e, at + "1488: frame 0: sound speed nan m/s, expected a finite value > 0")) << e;
  e = error_after("inf_speed", [](std::string& b) {
    poke(b, 1024 + 464, std::numeric_limits<float>::infinity());
  });
  EXPECT_TRUE(has(e, at + "1488: frame 0: sound speed inf m/s")) << e;
  e = error_after("reordered", [](std::string& b) { poke(b, 1024 + 516, std::uint32_t{0}); });
  EXPECT_TRUE(has(e, at + "1540: frame 0: ReorderedSamples is 0")) << e;
  e = error_after("header_only", [](std::string& b) { b.resize(1024); });
  EXPECT_TRUE(has(e, at + "1024: no frame after the file header")) << e;
  e = error_after("short_file", [](std::string& b) { b.resize(100); });
  EXPECT_TRUE(has(e, at + "0: file of 100 bytes is shorter than the 1024-byte ARIS file header"))
      << e;
  e = error_after("empty", [](std::string& b) { b.clear(); });
  EXPECT_TRUE(has(e, at + "0: file of 0 bytes")) << e;
}

TEST(IoAris, WriterRejectsWhatTheFormatCannotHold) {
  const auto dir = sb::test::scratch_dir("aris_writer");
  const auto target = dir / "w.aris";
  auto expect = [&](std::vector<sb::SonarPing> pings, const std::string& part) {
    const std::string e = input_error_of([&] { sb::io::write_aris(target, pings); });
    EXPECT_NE(e.find(part), std::string::npos) << e;
    EXPECT_TRUE(nothing_written(target));
  };
  expect({}, "no pings");
  auto p = aris_pings(2);
  p[1].intensity(3, 4) = 255.6f;
  expect(p, "ping 1: intensity 255.6 at bin 3, beam 4 cannot be stored; expected 0..255");
  p = aris_pings(2);
  p[0].intensity(0, 0) = std::numeric_limits<float>::quiet_NaN();
  expect(p, "ping 0: intensity nan at bin 0, beam 0");
  p = aris_pings(1, 100, 8);
  expect(p, "ping 0: 100 beams; an ARIS file holds 48, 64, 96 or 128");
  p = aris_pings(2);
  p[1] = aris_pings(1, 128, 41)[0];
  expect(p, "ping 1: image of 41 x 128 differs from the first ping's 40 x 128");
  p = aris_pings(1);
  p[0].ranges_m[20] += 0.005f;
  expect(p, "ping 0: range bin 20 at ");
  p = aris_pings(1);
  p[0].bearings_rad[5] = 1.0f;
  expect(p, "ping 0: beam 5 at 57.29");
  p = aris_pings(1);
  p[0].ranges_m.pop_back();
  expect(p, "ping 0: bearings/ranges do not match the image size");
  p = aris_pings(1);
  p[0].sound_speed_mps = std::numeric_limits<double>::infinity();
  expect(p, "ping 0: sound speed inf m/s");
  p = aris_pings(1);
  p[0].sound_speed_mps = 340.0;  // air: a file the reader would refuse
  expect(p, "ping 0: sound speed 340 m/s, expected 1000..2000 m/s");
  p = aris_pings(1);
  p[0].stamp_s = -1.0;
  expect(p, "ping 0: stamp -1 s cannot be stored");
}

// The simulator's ARIS 3000 grid: bin centres of 1000 bins from 0.7 m. Up to 15 m the samples
// would be 19.07 us apart, which a whole-microsecond file cannot hold; up to 14.95 m they are 19
// us.
TEST(IoAris, SimulatorGridsAreStoredOnlyOnWholeMicroseconds) {
  const auto dir = sb::test::scratch_dir("aris_sim_grid");
  for (const double max_m : {15.0, 14.95}) {
    auto pings = aris_pings(1, 128, 1000);
    const double bin_m = (max_m - 0.7) / 1000.0;
    for (std::size_t i = 0; i < 1000; ++i) {
      pings[0].ranges_m[i] = static_cast<float>(0.7 + (static_cast<double>(i) + 0.5) * bin_m);
    }
    if (max_m == 15.0) {
      const std::string e = input_error_of([&] { sb::io::write_aris(dir / "a.aris", pings); });
      EXPECT_NE(e.find("ARIS samples are evenly spaced at whole microseconds (here 19 us)"),
                std::string::npos)
          << e;
    } else {
      sb::io::write_aris(dir / "a.aris", pings);
      const auto aris = sb::io::read_aris(dir / "a.aris");
      EXPECT_EQ(aris.frame_info[0].sample_period_us, 19u);
      for (std::size_t i = 0; i < 1000; i += 111) {
        EXPECT_NEAR(aris.frames[0].ranges_m[i], pings[0].ranges_m[i], 2e-4) << "bin " << i;
      }
    }
  }
}

}  // namespace
