#include "core/io/oculus.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {

using detail::load_le;

// Field offsets from the start of a message. Version 0/1 is Oculus.h's OculusSimpleFireMessage
// + OculusSimplePingResult; version 2 is OculusSimpleFireMessage2 (ext_flags, 8 reserved words)
// + OculusSimplePingResult2 (heading, pitch, roll, a float64 start time, 4 spare words).
struct Layout {
  std::size_t ping_id, status, frequency, temperature, pressure, sound_speed_used, start_time;
  bool start_time_is_double;
  std::size_t data_size, range_resolution, range_count, beam_count, image_offset, image_size,
      message_size, bearings;  // bearings: end of the fixed part, where the table starts
};

// Fire message fields (the same in both versions).
constexpr std::size_t kMasterMode = 16, kPingRate = 17, kNetworkSpeed = 18, kGamma = 19,
                      kFlags = 20, kRange = 21, kGain = 29, kSoundSpeed = 37, kSalinity = 45;

constexpr Layout kLayoutV1{53, 57, 61, 69, 77, 85, 93, false, 97, 98, 106, 108, 110, 114, 118, 122};
constexpr Layout kLayoutV2{89,  93,  97,  105, 113, 145, 153, true,
                           161, 162, 170, 172, 190, 194, 198, 202};

class MessageReader {
 public:
  MessageReader(const std::string& file, const std::string& bytes, std::size_t start)
      : file_(file), bytes_(bytes), start_(start) {}

  // Decodes the message at start_; returns its length in bytes.
  std::size_t read(OculusPing& out) {
    const std::size_t left = bytes_.size() - start_;
    if (left < kOculusHeaderBytes) {
      fail(0, "truncated message header: " + std::to_string(left) +
                  " bytes left, expected 16 (a partial message at the end of the log?)");
    }
    const auto magic = u16(0);
    if (magic != kOculusMagic) {
      fail(0, "bad magic 0x" + hex(magic) +
                  ", expected 0x4f53 ('SO'): not an Oculus message, or the previous message's "
                  "size is wrong");
    }
    out.byte_offset = start_;
    out.source_id = u16(2);
    out.destination_id = u16(4);
    const auto id = u16(6);
    if (id != kOculusSimplePingResultId) {
      fail(6, "message id " + std::to_string(id) +
                  ", expected 35 (simple ping result); other messages are not ping data");
    }
    out.message_version = u16(8);
    // Another version has another layout: decoding it as version 0/1 would give garbage values.
    if (out.message_version > 2) {
      fail(8, "message version " + std::to_string(out.message_version) +
                  ", expected 0, 1 (OculusSimplePingResult) or 2 (OculusSimplePingResult2)");
    }
    out.payload_bytes = load_le<std::uint32_t>(at(10));
    const std::uint64_t length = kOculusHeaderBytes + std::uint64_t{out.payload_bytes};
    if (length > left) {
      fail(10, "payload size " + std::to_string(out.payload_bytes) + " needs " +
                   std::to_string(length) + " bytes from the message start, but only " +
                   std::to_string(left) + " are left (truncated file?)");
    }
    length_ = static_cast<std::size_t>(length);
    const Layout& L = out.message_version == 2 ? kLayoutV2 : kLayoutV1;
    if (length_ < L.bearings) {
      fail(10, "payload size " + std::to_string(out.payload_bytes) +
                   " is too small for a version " + std::to_string(out.message_version) +
                   " ping result; expected at least " + std::to_string(L.bearings - 16) + " bytes");
    }
    read_fire(out);
    read_result(L, out);
    read_bearings(L, out);
    read_image(out);
    return length_;
  }

 private:
  const char* at(std::size_t offset) const { return bytes_.data() + start_ + offset; }
  std::uint16_t u16(std::size_t offset) const { return load_le<std::uint16_t>(at(offset)); }
  double f64(std::size_t offset) const { return load_le<double>(at(offset)); }

  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    throw InputError::at_byte(file_, start_ + offset, message);
  }

  static std::string hex(unsigned v) {
    static const char* digits = "0123456789abcdef";
    std::string s;
    for (int shift = 12; shift >= 0; shift -= 4) s += digits[(v >> shift) & 0xf];
    return s;
  }

  void read_fire(OculusPing& out) {
    out.master_mode = static_cast<std::uint8_t>(*at(kMasterMode));
    out.ping_rate = static_cast<std::uint8_t>(*at(kPingRate));
    out.network_speed = static_cast<std::uint8_t>(*at(kNetworkSpeed));
    out.gamma = static_cast<std::uint8_t>(*at(kGamma));
    out.flags = static_cast<std::uint8_t>(*at(kFlags));
    out.range_m = f64(kRange);
    out.gain_percent = f64(kGain);
    out.speed_of_sound_mps = f64(kSoundSpeed);
    out.salinity_ppt = f64(kSalinity);
  }

  void read_result(const Layout& L, OculusPing& out) {
    out.ping_id = load_le<std::uint32_t>(at(L.ping_id));
    out.status = load_le<std::uint32_t>(at(L.status));
    out.frequency_hz = f64(L.frequency);
    out.temperature_c = f64(L.temperature);
    out.pressure_bar = f64(L.pressure);
    out.speed_of_sound_used_mps = f64(L.sound_speed_used);
    out.ping_start_time =
        L.start_time_is_double ? f64(L.start_time) : load_le<std::uint32_t>(at(L.start_time));
    out.data_size = static_cast<std::uint8_t>(*at(L.data_size));
    out.range_resolution_m = f64(L.range_resolution);
    out.range_count = u16(L.range_count);
    out.beam_count = u16(L.beam_count);
    out.image_offset = load_le<std::uint32_t>(at(L.image_offset));
    out.image_size = load_le<std::uint32_t>(at(L.image_size));
    out.message_size = load_le<std::uint32_t>(at(L.message_size));

    if (out.message_size != length_) {
      fail(L.message_size, "message size " + std::to_string(out.message_size) +
                               " disagrees with the header's payload size (16 + " +
                               std::to_string(out.payload_bytes) + " = " + std::to_string(length_) +
                               " bytes)");
    }
    if (out.data_size > 1) {
      fail(L.data_size, "data size code " + std::to_string(out.data_size) +
                            ", expected 0 (8-bit) or 1 (16-bit samples)");
    }
    out.bytes_per_sample = out.data_size == 0 ? 1u : 2u;
    if (!(std::isfinite(out.range_resolution_m) && out.range_resolution_m > 0.0)) {
      fail(L.range_resolution, "range resolution " + detail::to_text(out.range_resolution_m) +
                                   " m, expected a finite value > 0");
    }
    if (!(std::isfinite(out.speed_of_sound_used_mps) && out.speed_of_sound_used_mps > 0.0)) {
      fail(L.sound_speed_used, "speed of sound used " +
                                   detail::to_text(out.speed_of_sound_used_mps) +
                                   " m/s, expected a finite value > 0");
    }
    if (!std::isfinite(out.frequency_hz) || out.frequency_hz < 0.0) {
      fail(L.frequency,
           "frequency " + detail::to_text(out.frequency_hz) + " Hz, expected a finite value >= 0");
    }
    // A polar image needs two of each to have a spacing (and a fan to draw).
    if (out.range_count < 2) {
      fail(L.range_count,
           "range count " + std::to_string(out.range_count) + ", expected at least 2 bins");
    }
    if (out.beam_count < 2) {
      fail(L.beam_count,
           "beam count " + std::to_string(out.beam_count) + ", expected at least 2 beams");
    }
    // The bin centres are kept as float: they must stay finite, positive and increasing.
    const double reach_m = out.range_resolution_m * out.range_count;
    if (out.range_resolution_m < kOculusMinRangeResolutionM || reach_m > kOculusMaxRangeM) {
      fail(L.range_resolution, "range resolution " + detail::to_text(out.range_resolution_m) +
                                   " m over " + std::to_string(out.range_count) + " bins reaches " +
                                   detail::to_text(reach_m) +
                                   " m; expected a resolution of at least 1e-06 m and a range "
                                   "of at most 10000 m");
    }
    image_offset_field_ = L.image_offset;
    image_size_field_ = L.image_size;
  }

  void read_bearings(const Layout& L, OculusPing& out) {
    const std::size_t table_end = L.bearings + 2 * std::size_t{out.beam_count};
    if (table_end > length_) {
      fail(L.bearings, "bearing table of " + std::to_string(out.beam_count) +
                           " beams runs past the end of the message (" + std::to_string(table_end) +
                           " > " + std::to_string(length_) + " bytes)");
    }
    if (out.image_offset < table_end) {
      fail(image_offset_field_, "image offset " + std::to_string(out.image_offset) +
                                    " overlaps the bearing table, which ends at byte " +
                                    std::to_string(table_end) + " of the message");
    }
    std::vector<float>& b = out.ping.bearings_rad;
    b.resize(out.beam_count);
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double deg = 0.01 * load_le<std::int16_t>(at(L.bearings + 2 * j));
      // The int16 table reaches +-327.68 deg; a beam of an imaging sonar looks forward.
      if (!(std::abs(deg) < 90.0)) {
        fail(L.bearings + 2 * j, "bearing of beam " + std::to_string(j) + " is " +
                                     detail::to_text(deg) +
                                     " deg; expected strictly between -90 and 90 deg");
      }
      b[j] = static_cast<float>(geom::deg2rad(deg));
    }
    bool increasing = true, decreasing = true;
    for (std::size_t j = 1; j < b.size(); ++j) {
      increasing = increasing && b[j] > b[j - 1];
      decreasing = decreasing && b[j] < b[j - 1];
    }
    if (!increasing && !decreasing) {
      fail(L.bearings,
           "bearing table is not strictly monotonic; expected one bearing per beam, "
           "all different, in order");
    }
    flipped_ = !increasing;
    if (flipped_) std::reverse(b.begin(), b.end());
  }

  void read_image(OculusPing& out) {
    const bool gain = (out.flags & kOculusFlagGainPerRow) != 0;
    const std::size_t sample_bytes = out.bytes_per_sample;
    const std::size_t row_bytes = out.beam_count * sample_bytes + (gain ? 4 : 0);
    const std::uint64_t expected = std::uint64_t{out.range_count} * row_bytes;
    if (out.image_size != expected) {
      fail(image_size_field_,
           "image size " + std::to_string(out.image_size) + " bytes disagrees with " +
               std::to_string(out.range_count) + " ranges x " + std::to_string(out.beam_count) +
               " beams x " + std::to_string(sample_bytes) + " bytes" +
               (gain ? " + 4 gain bytes a row" : "") + " = " + std::to_string(expected));
    }
    if (std::uint64_t{out.image_offset} + out.image_size > length_) {
      fail(image_offset_field_, "image at offset " + std::to_string(out.image_offset) + " (" +
                                    std::to_string(out.image_size) +
                                    " bytes) runs past the end of the message (" +
                                    std::to_string(length_) + " bytes)");
    }
    SonarPing& p = out.ping;
    p.intensity.resize(out.range_count, out.beam_count);
    if (gain) out.row_gain.resize(out.range_count);
    const std::size_t n = out.beam_count;
    for (std::size_t i = 0; i < out.range_count; ++i) {
      const char* row = at(out.image_offset + i * row_bytes);
      if (gain) {
        out.row_gain[i] = load_le<float>(row);
        row += 4;
      }
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t col = flipped_ ? n - 1 - j : j;
        p.intensity(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(col)) =
            sample_bytes == 1 ? static_cast<float>(static_cast<std::uint8_t>(row[j]))
                              : static_cast<float>(load_le<std::uint16_t>(row + 2 * j)) / 257.0f;
      }
    }
    p.ranges_m.resize(out.range_count);
    for (std::size_t i = 0; i < p.ranges_m.size(); ++i) {
      p.ranges_m[i] = static_cast<float>((static_cast<double>(i) + 0.5) * out.range_resolution_m);
    }
    p.index = out.ping_id;
    p.stamp_s = out.message_version == 2 ? out.ping_start_time : 0.0;
    p.frequency_hz = out.frequency_hz;
    p.sound_speed_mps = out.speed_of_sound_used_mps;
  }

  const std::string& file_;
  const std::string& bytes_;
  std::size_t start_;
  std::size_t length_ = 0;
  std::size_t image_offset_field_ = 0, image_size_field_ = 0;
  bool flipped_ = false;  // the bearing table decreases: columns are stored starboard first
};

}  // namespace

std::vector<OculusPing> read_oculus_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  if (bytes.empty()) {
    throw InputError::at_byte(file, 0, "empty file; expected Oculus ping messages");
  }
  std::vector<OculusPing> pings;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    OculusPing ping;
    pos += MessageReader(file, bytes, pos).read(ping);
    pings.push_back(std::move(ping));
  }
  return pings;
}

}  // namespace sb::io
