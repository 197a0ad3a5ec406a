// Blueprint Subsea Oculus (M750d, M1200d, ...) "simple ping result" messages as logged from the
// sonar's network stream: one or more messages back to back in a file (DESIGN.md section 4;
// docs/sonar-logs.md has the byte layout, the conventions and the errors).
//
// Layout (little-endian, packed): a 16-byte message header (uint16 0x4F53, source id, destination
// id, message id 35, message version, uint32 payload size, uint16 spare), the fire message (master
// mode, ping rate, network speed, gamma, flags; float64 range, gain %, speed of sound, salinity),
// the ping result (ping id, status, frequency, temperature, pressure, speed of sound used, start
// time, data size, range resolution, range count, beam count, image offset, image size, message
// size), the bearing table (beam-count int16, 0.01 deg) and the image at the image offset.
// Message version 2 (OculusSimplePingResult2) adds fields to both parts and is read as well.
//
// Conventions of the SonarPing each message becomes:
//   intensity    rows = range bins near to far, columns = beams in the order of increasing
//                bearing (port to starboard; a decreasing table is flipped). 8-bit samples are
//                copied (0..255); 16-bit samples are divided by 257 (so 0..65535 maps to 0..255).
//   bearings_rad the int16 table * 0.01 deg in radians, negative to port, positive to starboard.
//   ranges_m     bin centres (i + 0.5) * range resolution: bin i covers [i, i + 1) resolutions.
//   stamp_s      message version 2: the ping start time (seconds since the sonar powered up);
//                version 0/1 holds a uint32 of undocumented unit, kept raw in OculusPing and
//                stamp_s = 0.
//   index        the ping id; frequency_hz, sound_speed_mps: from the ping result.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/types/sonar_ping.hpp"

namespace sb::io {

constexpr std::uint16_t kOculusMagic = 0x4F53;           // "SO" in the file
constexpr std::uint16_t kOculusSimplePingResultId = 35;  // message id
constexpr std::size_t kOculusHeaderBytes = 16;           // message header
// Bounds of a ping no Oculus (or other imaging sonar) exceeds: the bin size and the far range.
constexpr double kOculusMinRangeResolutionM = 1e-6;
constexpr double kOculusMaxRangeM = 10000.0;
constexpr std::uint8_t kOculusFlagRangeInMetres = 0x01;  // fire flags bit 0
constexpr std::uint8_t kOculusFlagGainPerRow = 0x04;     // bit 2: each image row starts with a
                                                         // float32 gain

// One decoded ping message: the ping and the fields of the message it came from.
struct OculusPing {
  SonarPing ping;
  std::uint64_t byte_offset = 0;  // where the message starts in the file

  // Message header.
  std::uint16_t source_id = 0;
  std::uint16_t destination_id = 0;
  std::uint16_t message_version = 0;  // 0 or 1: OculusSimplePingResult; 2: ...Result2
  std::uint32_t payload_bytes = 0;

  // Fire message (what was commanded).
  std::uint8_t master_mode = 0;  // 1 = low frequency (wide), 2 = high frequency (narrow)
  std::uint8_t ping_rate = 0;
  std::uint8_t network_speed = 0;
  std::uint8_t gamma = 0;
  std::uint8_t flags = 0;  // see kOculusFlag*
  double range_m = 0.0;    // commanded range (percent when flags bit 0 is clear)
  double gain_percent = 0.0;
  double speed_of_sound_mps = 0.0;  // commanded; 0 means "computed from salinity"
  double salinity_ppt = 0.0;

  // Ping result (what was measured).
  std::uint32_t ping_id = 0;
  std::uint32_t status = 0;
  double frequency_hz = 0.0;
  double temperature_c = 0.0;  // not checked: some firmwares leave it unset
  double pressure_bar = 0.0;   // not checked, as temperature_c
  double speed_of_sound_used_mps = 0.0;
  double ping_start_time = 0.0;  // raw: uint32 in version 0/1, seconds in version 2
  std::uint8_t data_size = 0;    // 0 = 8-bit, 1 = 16-bit samples
  unsigned bytes_per_sample = 1;
  double range_resolution_m = 0.0;
  std::uint16_t range_count = 0;
  std::uint16_t beam_count = 0;
  std::uint32_t image_offset = 0;  // from the start of the message
  std::uint32_t image_size = 0;    // bytes
  std::uint32_t message_size = 0;  // bytes, header included
  std::vector<float> row_gain;     // one per range bin when flags has kOculusFlagGainPerRow
};

// Reads every message of an Oculus ping log, in file order. Throws InputError::at_byte naming
// the file and the byte offset of the field at fault (the value found and what was expected) on:
// an empty file; a truncated message header, ping header, bearing table or image; a magic other
// than 0x4F53; a message id other than 35; a message version other than 0, 1 or 2; a message size
// that disagrees with the payload size; an unsupported data size (24- and 32-bit samples); fewer
// than 2 beams or 2 range bins; a range resolution or speed of sound that is not finite and
// positive; a range resolution under 1 um (kOculusMinRangeResolutionM) or one whose last bin lies
// beyond 10 km (kOculusMaxRangeM); a bearing at or beyond +-90 deg; an image size other than
// ranges x (beams x bytes per sample, + 4 with per-row gain); an image offset that overlaps the
// bearing table or an image that runs past the message; a bearing table that is not strictly
// monotonic.
std::vector<OculusPing> read_oculus_file(const std::filesystem::path& path);

}  // namespace sb::io
