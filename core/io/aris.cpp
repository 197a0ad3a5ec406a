#include "core/io/aris.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {

using detail::load_le;

// ArisFileHeaderOffset_* (type-definitions/C/FileHeader.h of the ARIS File SDK).
namespace file_field {
constexpr std::size_t kVersion = 0, kFrameCount = 4, kHighResolution = 12, kNumRawBeams = 16,
                      kSampleRate = 20, kSamplesPerChannel = 24, kWindowStart = 32,
                      kWindowLength = 36, kSerialNumber = 44, kSoundSpeed = 384, kLargeLens = 452;
}  // namespace file_field

// ArisFrameHeaderOffset_* (type-definitions/C/FrameHeader.h).
namespace frame_field {
constexpr std::size_t kFrameIndex = 0, kFrameTime = 4, kVersion = 12, kSonarTime = 20,
                      kWindowStart = 52, kWindowLength = 56, kSampleRate = 420, kPingMode = 436,
                      kFrequencyHiLow = 440, kSamplePeriod = 452, kSoundSpeed = 464,
                      kSamplesPerBeam = 468, kSampleStartDelay = 476, kLargeLens = 480,
                      kSystemType = 484, kSerialNumber = 488, kReorderedSamples = 516;
}  // namespace frame_field

// get_beams_from_pingmode() of the SDK's common-code/FrameFuncs.c; 0 for an unknown mode.
std::size_t beams_of_ping_mode(std::uint32_t mode) {
  if (mode == 1 || mode == 2) return 48;
  if (mode >= 3 && mode <= 5) return 96;
  if (mode >= 6 && mode <= 8) return 64;
  if (mode >= 9 && mode <= 12) return 128;
  return 0;
}

double field_of_view_deg(std::size_t beams, bool large_lens) {
  if (large_lens) return 14.0;
  return (beams == 64 || beams == 128) ? 30.0 : 28.0;
}

std::vector<float> aris_bearings(std::size_t beams, bool large_lens) {
  const double fov_deg = field_of_view_deg(beams, large_lens);
  std::vector<float> b(beams);
  for (std::size_t c = 0; c < beams; ++c) {
    const double deg =
        -0.5 * fov_deg + (static_cast<double>(c) + 0.5) * fov_deg / static_cast<double>(beams);
    b[c] = static_cast<float>(geom::deg2rad(deg));
  }
  return b;
}

// Transmit frequency by system type (0 = 1800, 1 = 3000, 2 = 1200); 0 for an unknown system.
double frequency_hz(std::uint32_t system_type, bool high) {
  switch (system_type) {
    case 0:
      return high ? 1.8e6 : 1.1e6;
    case 1:
      return high ? 3.0e6 : 1.8e6;
    case 2:
      return high ? 1.2e6 : 0.7e6;
  }
  return 0.0;
}

// Range of sample i (understanding-aris-data.md: SampleRange[idx]).
double sample_range_m(std::uint32_t start_delay_us, std::uint32_t period_us, std::size_t i,
                      float sound_speed_mps) {
  return (static_cast<double>(start_delay_us) +
          static_cast<double>(period_us) * static_cast<double>(i)) *
         1e-6 * static_cast<double>(sound_speed_mps) / 2.0;
}

std::string float_text(float v) {
  std::string s;
  detail::append_shortest(s, v);
  return s;
}

std::string hex8(std::uint32_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  for (int shift = 28; shift >= 0; shift -= 4) s += digits[(v >> shift) & 0xf];
  return s;
}

class FrameDecoder {
 public:
  FrameDecoder(const std::string& file, const std::string& bytes) : file_(file), bytes_(bytes) {}

  // Decodes the frame at pos; returns its size (header and samples).
  std::size_t decode(std::size_t pos, std::size_t k, ArisFrameInfo& info, SonarPing& ping) const {
    const std::string name = "frame " + std::to_string(k);
    const std::size_t left = bytes_.size() - pos;
    if (left < kArisFrameHeaderBytes) {
      throw InputError::at_byte(file_, pos,
                                name + ": truncated frame header: " + std::to_string(left) +
                                    " bytes left, expected 1024 (missing " +
                                    std::to_string(kArisFrameHeaderBytes - left) + ")");
    }
    const char* h = bytes_.data() + pos;
    auto u32 = [h](std::size_t f) { return load_le<std::uint32_t>(h + f); };
    auto fail = [&](std::size_t f, const std::string& message) {
      return InputError::at_byte(file_, pos + f, name + ": " + message);
    };
    namespace ff = frame_field;
    if (u32(ff::kVersion) != kArisSignature) {
      throw fail(ff::kVersion, "frame signature " + hex8(u32(ff::kVersion)) +
                                   ", expected 0x05464444; a corrupt frame, or the previous "
                                   "frame's size is wrong");
    }
    info.byte_offset = pos;
    info.frame_index = u32(ff::kFrameIndex);
    info.frame_time_us = load_le<std::uint64_t>(h + ff::kFrameTime);
    info.sonar_time_us = load_le<std::uint64_t>(h + ff::kSonarTime);
    info.ping_mode = u32(ff::kPingMode);
    info.system_type = u32(ff::kSystemType);
    info.high_frequency = u32(ff::kFrequencyHiLow) != 0;
    info.large_lens = u32(ff::kLargeLens) != 0;
    info.samples_per_beam = u32(ff::kSamplesPerBeam);
    info.sample_period_us = u32(ff::kSamplePeriod);
    info.sample_start_delay_us = u32(ff::kSampleStartDelay);
    info.sound_speed_mps = load_le<float>(h + ff::kSoundSpeed);
    info.serial_number = u32(ff::kSerialNumber);

    const std::size_t beams = beams_of_ping_mode(info.ping_mode);
    if (beams == 0) {
      throw fail(ff::kPingMode, "ping mode " + std::to_string(info.ping_mode) +
                                    " gives no beam count; expected 1..12 (48, 96, 64 or 128 "
                                    "beams)");
    }
    // A polar image needs two range bins to have a spacing.
    if (info.samples_per_beam < 2) {
      throw fail(ff::kSamplesPerBeam,
                 std::to_string(info.samples_per_beam) + " samples per beam, expected at least 2");
    }
    if (info.sample_period_us == 0) {
      throw fail(ff::kSamplePeriod, "sample period 0 us, expected at least 1");
    }
    if (!(std::isfinite(info.sound_speed_mps) && info.sound_speed_mps > 0.0f)) {
      throw fail(ff::kSoundSpeed, "sound speed " + float_text(info.sound_speed_mps) +
                                      " m/s, expected a finite value > 0");
    }
    // Sound in water (fresh or salt, any temperature or depth) travels at 1400..1600 m/s; what
    // lies outside these generous bounds is no recording's, and would scale the ranges with it.
    if (!(info.sound_speed_mps >= kArisMinSoundSpeedMps &&
          info.sound_speed_mps <= kArisMaxSoundSpeedMps)) {
      throw fail(ff::kSoundSpeed, "sound speed " + float_text(info.sound_speed_mps) +
                                      " m/s, expected 1000..2000 m/s (sound in water)");
    }
    if (u32(ff::kReorderedSamples) == 0) {
      throw fail(ff::kReorderedSamples,
                 "ReorderedSamples is 0: the samples are in the sonar's raw transmit order, "
                 "which recordings never hold; expected 1 (samples x beams)");
    }
    const std::uint64_t samples = info.samples_per_beam;
    const std::uint64_t data = samples * beams;
    const std::uint64_t room = left - kArisFrameHeaderBytes;
    if (data > room) {
      throw InputError::at_byte(file_, pos,
                                name + ": truncated frame: " + std::to_string(beams) + " beams x " +
                                    std::to_string(samples) + " samples = " + std::to_string(data) +
                                    " sample bytes after its 1024-byte header, but only " +
                                    std::to_string(room) + " are left (missing " +
                                    std::to_string(data - room) + " bytes)");
    }
    const double far_m = sample_range_m(info.sample_start_delay_us, info.sample_period_us,
                                        info.samples_per_beam - 1, info.sound_speed_mps);
    if (far_m > kArisMaxRangeM) {
      throw fail(ff::kSampleStartDelay,
                 "the last sample lies at " + detail::to_text(far_m) + " m (SampleStartDelay " +
                     std::to_string(info.sample_start_delay_us) + " us, SamplePeriod " +
                     std::to_string(info.sample_period_us) + " us, " +
                     std::to_string(info.samples_per_beam) + " samples); expected at most " +
                     "10000 m");
    }

    ping.index = info.frame_index;
    ping.stamp_s = static_cast<double>(info.frame_time_us) / 1e6;
    ping.sound_speed_mps = info.sound_speed_mps;
    ping.frequency_hz = frequency_hz(info.system_type, info.high_frequency);
    ping.bearings_rad = aris_bearings(beams, info.large_lens);
    ping.ranges_m.resize(samples);
    for (std::size_t i = 0; i < samples; ++i) {
      ping.ranges_m[i] = static_cast<float>(sample_range_m(
          info.sample_start_delay_us, info.sample_period_us, i, info.sound_speed_mps));
    }
    ping.intensity.resize(static_cast<Eigen::Index>(samples), static_cast<Eigen::Index>(beams));
    const auto* s = reinterpret_cast<const std::uint8_t*>(h + kArisFrameHeaderBytes);
    for (std::size_t i = 0; i < samples; ++i, s += beams) {
      for (std::size_t c = 0; c < beams; ++c) {
        ping.intensity(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) =
            static_cast<float>(s[beams - 1 - c]);
      }
    }
    return kArisFrameHeaderBytes + static_cast<std::size_t>(data);
  }

 private:
  const std::string& file_;
  const std::string& bytes_;
};

// --- writing -------------------------------------------------------------------------------

template <class T>
void put(std::string& block, std::size_t offset, T value) {
  std::memcpy(&block[offset], &value, sizeof(T));
}

// Timing and identity of one ping as the file stores them.
struct FrameTiming {
  std::uint32_t period_us = 0, start_delay_us = 0;
  float sound_speed_mps = 0.0f;
  std::uint32_t ping_mode = 0, system_type = 0;
  bool high = false;
};

class FrameEncoder {
 public:
  FrameEncoder(const std::string& file, const ArisWriteOptions& options)
      : file_(file), options_(options) {}

  FrameTiming check(const SonarPing& ping, std::size_t k, const SonarPing& first) const {
    const std::string name = "ping " + std::to_string(k);
    auto fail = [&](const std::string& message) {
      return InputError::in_file(file_, name + ": " + message);
    };
    if (!ping.consistent()) {
      throw fail("bearings/ranges do not match the image size (" +
                 std::to_string(ping.bearings_rad.size()) + " bearings, " +
                 std::to_string(ping.ranges_m.size()) + " ranges for a " +
                 std::to_string(ping.range_bins()) + " x " + std::to_string(ping.beams()) +
                 " image)");
    }
    const std::size_t beams = ping.beams(), bins = ping.range_bins();
    FrameTiming t;
    switch (beams) {
      case 48:
        t = {0, 0, 0.0f, 1, 0, false};
        break;
      case 96:
        t = {0, 0, 0.0f, 3, 0, false};
        break;
      case 64:
        t = {0, 0, 0.0f, 6, 1, false};
        break;
      case 128:
        t = {0, 0, 0.0f, 9, 1, false};
        break;
      default:
        throw fail(std::to_string(beams) + " beams; an ARIS file holds 48, 64, 96 or 128");
    }
    if (bins < 2) throw fail(std::to_string(bins) + " range bins, expected at least 2");
    if (beams != first.beams() || bins != first.range_bins()) {
      throw fail("image of " + std::to_string(bins) + " x " + std::to_string(beams) +
                 " differs from the first ping's " + std::to_string(first.range_bins()) + " x " +
                 std::to_string(first.beams()) + "; all frames of a file have one shape");
    }
    t.sound_speed_mps = static_cast<float>(ping.sound_speed_mps);
    // The reader's range (sound in water): the writer never makes a file it would refuse.
    if (!(std::isfinite(t.sound_speed_mps) && t.sound_speed_mps >= kArisMinSoundSpeedMps &&
          t.sound_speed_mps <= kArisMaxSoundSpeedMps)) {
      throw fail("sound speed " + detail::to_text(ping.sound_speed_mps) +
                 " m/s, expected 1000..2000 m/s (sound in water)");
    }
    const double c = t.sound_speed_mps;
    const double r0 = ping.ranges_m.front();
    const double dr =
        (static_cast<double>(ping.ranges_m.back()) - r0) / static_cast<double>(bins - 1);
    const double period = std::round(2.0 * dr / c * 1e6);
    const double delay = std::round(2.0 * r0 / c * 1e6);
    if (!(period >= 1.0 && period <= 4294967295.0 && delay >= 0.0 && delay <= 4294967295.0)) {
      throw fail("ranges from " + detail::to_text(r0) + " m in steps of " + detail::to_text(dr) +
                 " m cannot be stored as a sample period and start delay of whole microseconds "
                 "(at " +
                 detail::to_text(c) + " m/s)");
    }
    t.period_us = static_cast<std::uint32_t>(period);
    t.start_delay_us = static_cast<std::uint32_t>(delay);
    const double sample_m = sample_range_m(0, t.period_us, 1, t.sound_speed_mps);
    for (std::size_t i = 0; i < bins; ++i) {
      const double stored = sample_range_m(t.start_delay_us, t.period_us, i, t.sound_speed_mps);
      if (std::abs(stored - ping.ranges_m[i]) > 0.5 * sample_m) {
        throw fail("range bin " + std::to_string(i) + " at " + detail::to_text(ping.ranges_m[i]) +
                   " m would be read back at " + detail::to_text(stored) +
                   " m; ARIS samples are evenly spaced at whole "
                   "microseconds (here " +
                   std::to_string(t.period_us) + " us)");
      }
    }
    const std::vector<float> expected = aris_bearings(beams, options_.large_lens);
    const double half_beam = 0.5 * std::abs(expected[1] - expected[0]);
    for (std::size_t j = 0; j < beams; ++j) {
      if (!(std::abs(static_cast<double>(ping.bearings_rad[j]) - expected[j]) <= half_beam)) {
        throw fail("beam " + std::to_string(j) + " at " +
                   detail::to_text(geom::rad2deg(ping.bearings_rad[j])) +
                   " deg is not where an ARIS " + std::to_string(beams) + "-beam lens has it (" +
                   detail::to_text(geom::rad2deg(expected[j])) + " deg, a " +
                   detail::to_text(field_of_view_deg(beams, options_.large_lens)) +
                   " deg sector); the file does not store bearings");
      }
    }
    const double hi = frequency_hz(t.system_type, true), lo = frequency_hz(t.system_type, false);
    t.high = std::abs(ping.frequency_hz - hi) <= std::abs(ping.frequency_hz - lo);
    return t;
  }

  void append_frame(std::string& out, const SonarPing& ping, std::size_t k,
                    const FrameTiming& t) const {
    const std::string name = "ping " + std::to_string(k);
    const double us = std::round(ping.stamp_s * 1e6);
    if (!(us >= 0.0 && us < 1.8e19)) {
      throw InputError::in_file(file_, name + ": stamp " + detail::to_text(ping.stamp_s) +
                                           " s cannot be stored; expected a finite stamp >= 0 "
                                           "(microseconds since 1970)");
    }
    if (ping.index > 0xffffffffu) {
      throw InputError::in_file(file_, name + ": index " + std::to_string(ping.index) +
                                           " does not fit the uint32 FrameIndex");
    }
    namespace ff = frame_field;
    std::string h(kArisFrameHeaderBytes, '\0');
    const auto time_us = static_cast<std::uint64_t>(us);
    const std::size_t beams = ping.beams(), samples = ping.range_bins();
    put(h, ff::kFrameIndex, static_cast<std::uint32_t>(ping.index));
    put(h, ff::kFrameTime, time_us);
    put(h, ff::kVersion, kArisSignature);
    put(h, ff::kSonarTime, time_us);
    put(h, ff::kWindowStart,
        static_cast<float>(sample_range_m(t.start_delay_us, 0, 0, t.sound_speed_mps)));
    put(h, ff::kWindowLength,
        static_cast<float>(sample_range_m(0, t.period_us, samples, t.sound_speed_mps)));
    put(h, ff::kSampleRate, static_cast<float>(1e6 / t.period_us));
    put(h, ff::kPingMode, t.ping_mode);
    put(h, ff::kFrequencyHiLow, std::uint32_t{t.high ? 1u : 0u});
    put(h, ff::kSamplePeriod, t.period_us);
    put(h, ff::kSoundSpeed, t.sound_speed_mps);
    put(h, ff::kSamplesPerBeam, static_cast<std::uint32_t>(samples));
    put(h, ff::kSampleStartDelay, t.start_delay_us);
    put(h, ff::kLargeLens, std::uint32_t{options_.large_lens ? 1u : 0u});
    put(h, ff::kSystemType, t.system_type);
    put(h, ff::kSerialNumber, options_.serial_number);
    put(h, ff::kReorderedSamples, std::uint32_t{1});
    out += h;
    for (std::size_t i = 0; i < samples; ++i) {
      for (std::size_t b = 0; b < beams; ++b) {
        const std::size_t c = beams - 1 - b;  // file beam 0 is the starboard-most column
        const float x = ping.intensity(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c));
        const float v = std::round(x);
        if (!(v >= 0.0f && v <= 255.0f)) {
          throw InputError::in_file(file_, name + ": intensity " + float_text(x) + " at bin " +
                                               std::to_string(i) + ", beam " + std::to_string(c) +
                                               " cannot be stored; expected 0..255");
        }
        out += static_cast<char>(static_cast<std::uint8_t>(v));
      }
    }
  }

 private:
  const std::string& file_;
  const ArisWriteOptions& options_;
};

}  // namespace

ArisFile read_aris(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  if (bytes.size() < kArisFileHeaderBytes) {
    throw InputError::at_byte(file, 0,
                              "file of " + std::to_string(bytes.size()) +
                                  " bytes is shorter than the 1024-byte ARIS file header");
  }
  namespace fh = file_field;
  const auto version = load_le<std::uint32_t>(bytes.data() + fh::kVersion);
  if (version != kArisSignature) {
    throw InputError::at_byte(file, fh::kVersion,
                              "file signature " + hex8(version) +
                                  ", expected 0x05464444 (ARIS 'DDF_05'); not an ARIS recording");
  }
  ArisFile aris;
  aris.declared_frame_count = load_le<std::uint32_t>(bytes.data() + fh::kFrameCount);
  aris.num_raw_beams = load_le<std::uint32_t>(bytes.data() + fh::kNumRawBeams);
  aris.samples_per_channel = load_le<std::uint32_t>(bytes.data() + fh::kSamplesPerChannel);
  aris.serial_number = load_le<std::uint32_t>(bytes.data() + fh::kSerialNumber);
  if (bytes.size() == kArisFileHeaderBytes) {
    throw InputError::at_byte(file, kArisFileHeaderBytes,
                              "no frame after the file header; expected at least one");
  }
  const FrameDecoder decoder(file, bytes);
  std::size_t pos = kArisFileHeaderBytes;
  while (pos < bytes.size()) {
    ArisFrameInfo info;
    SonarPing ping;
    pos += decoder.decode(pos, aris.frames.size(), info, ping);
    aris.frame_info.push_back(info);
    aris.frames.push_back(std::move(ping));
  }
  return aris;
}

void write_aris(const std::filesystem::path& path, const std::vector<SonarPing>& pings,
                const ArisWriteOptions& options) {
  const std::string file = path.string();
  if (pings.empty()) {
    throw InputError::in_file(file, "no pings; an ARIS file holds at least one frame");
  }
  const FrameEncoder encoder(file, options);
  std::vector<FrameTiming> timing;
  timing.reserve(pings.size());
  for (std::size_t k = 0; k < pings.size(); ++k) {
    timing.push_back(encoder.check(pings[k], k, pings[0]));
  }
  const std::size_t beams = pings[0].beams(), samples = pings[0].range_bins();
  const FrameTiming& t0 = timing[0];
  namespace fh = file_field;
  std::string out(kArisFileHeaderBytes, '\0');
  put(out, fh::kVersion, kArisSignature);
  put(out, fh::kFrameCount, static_cast<std::uint32_t>(pings.size()));
  put(out, fh::kHighResolution, std::uint32_t{t0.high ? 1u : 0u});
  put(out, fh::kNumRawBeams, static_cast<std::uint32_t>(beams));
  put(out, fh::kSampleRate, static_cast<float>(1e6 / t0.period_us));
  put(out, fh::kSamplesPerChannel, static_cast<std::uint32_t>(samples));
  put(out, fh::kWindowStart,
      static_cast<float>(sample_range_m(t0.start_delay_us, 0, 0, t0.sound_speed_mps)));
  put(out, fh::kWindowLength,
      static_cast<float>(sample_range_m(0, t0.period_us, samples, t0.sound_speed_mps)));
  put(out, fh::kSerialNumber, options.serial_number);
  put(out, fh::kSoundSpeed, static_cast<std::uint32_t>(std::lround(t0.sound_speed_mps)));
  put(out, fh::kLargeLens, std::uint32_t{options.large_lens ? 1u : 0u});
  out.reserve(out.size() + pings.size() * (kArisFrameHeaderBytes + beams * samples));
  for (std::size_t k = 0; k < pings.size(); ++k) {
    encoder.append_frame(out, pings[k], k, timing[k]);
  }
  write_file_atomic(path, out);
}

}  // namespace sb::io
