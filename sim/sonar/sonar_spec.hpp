// A forward-looking imaging sonar as data (models/sensors/<name>.yaml): the array's geometry, the
// pulse, and the acoustic numbers the echo model needs. SI units and radians inside; the YAML
// files use degrees (`_deg`) and kHz where the data sheets do.
//
// The sonar frame is x forward, y starboard, z down (core/types/sonar_frame.hpp). The head is
// mounted tilted down by tilt_rad about its y axis; the spec does not move it, the platform does.
#pragma once

#include <filesystem>
#include <string>

namespace sb::sim {

struct SonarSpec {
  std::string name;                      // e.g. "gemini_720i"
  std::string model;                     // human-readable ("Tritech Gemini 720i")
  std::string source;                    // file it was loaded from ("" when built in code)
  double frequency_hz = 720e3;           // carrier frequency
  int beams = 256;                       // image columns, evenly spaced over the sector
  double horizontal_fov_rad = 2.094;     // full sector, left edge to right edge
  double beam_width_rad = 0.0087;        // horizontal -3 dB width of one beam
  double vertical_aperture_rad = 0.349;  // full -3 dB vertical beamwidth (elevation lost)
  double tilt_rad = 0.1745;              // mounting tilt of the boresight below horizontal
  int range_bins = 1000;                 // image rows, evenly spaced from min to max range
  double min_range_m = 0.2;
  double max_range_m = 30.0;
  double pulse_length_s = 50e-6;  // transmit pulse; range blur of c * T / 2
  double sound_speed_mps = 1500.0;
  double absorption_db_per_m = 0.22;  // one-way; the two-way loss is 2 alpha r
  double source_level_db = 206.0;     // dB re 1 uPa at 1 m
  double noise_level_db = 60.0;       // receiver noise, added after TVG and gain (flat floor)
  double gain_db = 0.0;               // fixed gain on top of the time-varied gain
  // Time-varied gain: tvg_log_coefficient * log10(r / 1 m) + 2 alpha r dB at range r. 40 makes
  // a point target's level independent of range; 20 or 30 suit extended (floor) echoes.
  double tvg_log_coefficient = 40.0;
  // Log compression: echo levels from the noise floor to noise floor + display_range_db map
  // linearly onto image values 0..255, so one image count is display_range_db / 255 dB.
  double display_range_db = 60.0;
  double max_ping_rate_hz = 20.0;  // the unit's own limit (the round trip may lower it)

  // Pings per second the round trip allows: c / (2 max_range).
  double round_trip_rate_hz() const { return sound_speed_mps / (2.0 * max_range_m); }
  // Range resolution of the image grid.
  double bin_size_m() const {
    return (max_range_m - min_range_m) / static_cast<double>(range_bins);
  }
};

// Reads a spec file. Throws InputError naming the file, line and key for unknown keys, wrong
// types and out-of-range values (beams < 1, min_range_m >= max_range_m, ...).
SonarSpec load_sonar_spec(const std::filesystem::path& file);

}  // namespace sb::sim
