// Sound Metrics ARIS recordings (.aris): a 1024-byte file header, then frames of a 1024-byte frame
// header followed by beams x samples uint8 samples (DESIGN.md section 4; docs/sonar-logs.md).
//
// Field offsets are those of the ARIS File SDK's type definitions (github.com/SoundMetrics/
// aris-file-sdk, type-definitions/C/FileHeader.h and FrameHeader.h, the ArisFileHeaderOffset_*
// and ArisFrameHeaderOffset_* enums), and the range formulas those of its
// docs/understanding-aris-data.md. The fields used:
//   file header   Version 0 (signature 0x05464444), FrameCount 4, HighResolution 12,
//                 NumRawBeams 16, SampleRate 20, SamplesPerChannel 24, WindowStart 32,
//                 WindowLength 36, SN 44, Sspd 384, LargeLens 452
//   frame header  FrameIndex 0, FrameTime 4 (uint64 us since 1970), Version 12 (signature),
//                 sonarTimeStamp 20, WindowStart 52, WindowLength 56, SampleRate 420,
//                 PingMode 436, FrequencyHiLow 440, SamplePeriod 452 (us), SoundSpeed 464
//                 (float m/s), SamplesPerBeam 468, SampleStartDelay 476 (us), LargeLens 480,
//                 TheSystemType 484, SonarSerialNumber 488, ReorderedSamples 516
//
// Conventions of each frame's SonarPing:
//   beams        from PingMode (FrameFuncs.c: 1-2 -> 48, 3-5 -> 96, 6-8 -> 64, 9-12 -> 128).
//   intensity    rows = samples near to far, columns = beams port to starboard. The file stores
//                one row of all beams per sample (samples x beams) with beam 0 the right-most
//                (starboard) beam, so column c of the ping is file beam beams - 1 - c.
//   bearings_rad even spread of beam centres over the lens' field of view: ARIS 3000 (64 or 128
//                beams) 30 deg, ARIS 1800/1200 (48 or 96 beams) 28 deg, telephoto lens
//                (LargeLens) 14 deg; centre of column c at -fov/2 + (c + 0.5) fov / beams. The
//                SDK's measured beam tables (beam-width-metrics/) deviate from this by up to
//                about a quarter of a beam near the edges.
//   ranges_m     sample i at (SampleStartDelay + i SamplePeriod) 1e-6 SoundSpeed / 2.
//   stamp_s      FrameTime / 1e6; index = FrameIndex; sound_speed_mps = SoundSpeed;
//   frequency_hz by system and FrequencyHiLow: 3000: 3.0 / 1.8 MHz, 1800: 1.8 / 1.1 MHz,
//                1200: 1.2 / 0.7 MHz (high / low).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/types/sonar_ping.hpp"

namespace sb::io {

constexpr std::uint32_t kArisSignature = 0x05464444;  // "DDF\x05"
constexpr std::size_t kArisFileHeaderBytes = 1024;
constexpr std::size_t kArisFrameHeaderBytes = 1024;
// Bounds of a frame no ARIS records: the sound speed of water, generously, and the far range.
constexpr float kArisMinSoundSpeedMps = 1000.0f;
constexpr float kArisMaxSoundSpeedMps = 2000.0f;
constexpr double kArisMaxRangeM = 10000.0;

// What one frame header says about its frame.
struct ArisFrameInfo {
  std::uint64_t byte_offset = 0;  // of the frame header in the file
  std::uint32_t frame_index = 0;
  std::uint64_t frame_time_us = 0;  // PC time, microseconds since 1970
  std::uint64_t sonar_time_us = 0;  // on-sonar time, microseconds since 1970
  std::uint32_t ping_mode = 0;      // 1..12
  std::uint32_t system_type = 0;    // 0 = ARIS 1800, 1 = ARIS 3000, 2 = ARIS 1200
  bool high_frequency = false;
  bool large_lens = false;  // telephoto lens
  std::uint32_t samples_per_beam = 0;
  std::uint32_t sample_period_us = 0;
  std::uint32_t sample_start_delay_us = 0;
  float sound_speed_mps = 0.0f;
  std::uint32_t serial_number = 0;
};

struct ArisFile {
  // File header (mostly informative: readers use the frame headers).
  std::uint32_t declared_frame_count = 0;  // FrameCount; the real count is frames.size()
  std::uint32_t num_raw_beams = 0;
  std::uint32_t samples_per_channel = 0;
  std::uint32_t serial_number = 0;
  std::vector<ArisFrameInfo> frame_info;  // one per frame
  std::vector<SonarPing> frames;
};

// Reads an ARIS recording. Frames are read one after another from byte 1024, each sized by its
// own header. Throws InputError::at_byte naming the file and the byte offset of the field at fault
// (the value found and what was expected) on: a file shorter than the file header; a wrong file or
// frame signature; a truncated frame header or sample block (the frame's offset, its size and
// how many bytes are missing); a ping mode that gives no known beam count; fewer than 2 samples per
// beam; a sample period of 0; a sound speed that is not finite and positive, or outside
// 1000..2000 m/s (kArisMinSoundSpeedMps, kArisMaxSoundSpeedMps); a last sample beyond 10 km
// (kArisMaxRangeM); ReorderedSamples = 0 (samples in the sonar's raw transmit order, which
// recordings never hold); a file with no frame.
ArisFile read_aris(const std::filesystem::path& path);

struct ArisWriteOptions {
  bool large_lens = false;  // write as a telephoto-lens recording (14 deg sector)
  std::uint32_t serial_number = 0;
};

// Writes pings as an ARIS recording (through AtomicFile: the file appears whole or not at all).
// Every ping must have 48, 64, 96 or 128 beams and at least 2 range bins, the same shape as the
// first, evenly spaced ranges and the bearings the reader gives for that beam count and lens
// (within half a beam). The ping's timing is stored as whole microseconds: SamplePeriod =
// round(2 dr / c 1e6), SampleStartDelay = round(2 r0 / c 1e6), with c = sound_speed_mps stored
// as a float; every range read back must lie within half a sample of the ping's. Intensities are
// rounded to the nearest integer and must lie in [0, 255]; stamps are rounded to whole
// microseconds. PingMode 1 / 3 / 6 / 9 and system type 1800 / 1800 / 3000 / 3000 are written for
// 48 / 96 / 64 / 128 beams, FrequencyHiLow = whichever of the system's frequencies is nearer
// frequency_hz, ReorderedSamples = 1. write -> read -> write gives the same bytes. Throws
// InputError naming the target and the ping on any violation (no file is left).
void write_aris(const std::filesystem::path& path, const std::vector<SonarPing>& pings,
                const ArisWriteOptions& options = {});

}  // namespace sb::io
