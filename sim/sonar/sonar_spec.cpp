#include "sim/sonar/sonar_spec.hpp"

#include <string>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"

namespace sb::sim {

namespace {

using scenario::Section;
using scenario::Value;

const Section& spec_schema() {
  static const Section schema = [] {
    Section s("a forward-looking imaging sonar");
    s.add_required_string("name", "short name, the file stem (gemini_720i)");
    s.add_string("model", "", "human-readable model name");
    Section& array = s.add_section("array", "the beam fan");
    array.add_int("beams", 256, "image columns, evenly spaced over the sector").range(1, 4096);
    array.add_float("horizontal_fov_deg", 120.0, "deg", "full sector, left edge to right edge")
        .range(0.1, 179.0);
    array.add_float("beam_width_deg", 0.5, "deg", "horizontal -3 dB width of one beam")
        .range(0.01, 30.0);
    array.add_float("vertical_aperture_deg", 20.0, "deg", "full -3 dB vertical beamwidth")
        .range(0.1, 90.0);
    array.add_float("tilt_deg", 10.0, "deg", "mounting tilt of the boresight below horizontal")
        .range(-90.0, 90.0);
    Section& ping = s.add_section("ping", "the transmit pulse and the ping rate");
    ping.add_float("frequency_khz", 720.0, "khz", "carrier frequency").range(1.0, 10000.0);
    ping.add_float("pulse_length_us", 50.0, "us", "transmit pulse; range blur c T / 2")
        .range(0.0, 100000.0);
    ping.add_float("max_rate_hz", 20.0, "hz", "the unit's own ping-rate limit").range(0.01, 1000.0);
    Section& range = s.add_section("range", "the range window and its bins");
    range.add_int("range_bins", 1000, "image rows, evenly spaced from min to max range")
        .range(1, 100000);
    range.add_float("min_range_m", 0.2, "m", "near edge of the window").range(0.0, 1000.0);
    range.add_float("max_range_m", 30.0, "m", "far edge of the window").range(0.01, 2000.0);
    Section& water = s.add_section("acoustics", "propagation and levels");
    water.add_float("sound_speed_mps", 1500.0, "mps", "speed of sound").range(1300.0, 1700.0);
    water.add_float("absorption_db_per_m", 0.22, "db_per_m", "one-way absorption").range(0.0, 20.0);
    water.add_float("source_level_db", 206.0, "db", "dB re 1 uPa at 1 m").range(100.0, 260.0);
    water.add_float("noise_level_db", 60.0, "db", "noise at the receiver, after the gain")
        .range(0.0, 200.0);
    Section& display = s.add_section("display", "gain and log compression");
    display.add_float("gain_db", 0.0, "db", "fixed gain on top of the TVG").range(-200.0, 200.0);
    display
        .add_float("tvg_log_coefficient", 40.0, "",
                   "TVG = coefficient * log10(r / 1 m) + 2 alpha r dB")
        .range(0.0, 60.0);
    display.add_float("display_range_db", 60.0, "db", "dB above the noise floor mapped onto 0..255")
        .range(1.0, 200.0);
    return s;
  }();
  return schema;
}

// The value's own place when the file gave it, else the place of the section holding it.
InputError error_at(const Value& v, const Value& section, const std::string& message) {
  const auto& o = v.origin().line > 0 ? v.origin() : section.origin();
  return InputError::at_line(o.file, o.line, o.column, message);
}

}  // namespace

SonarSpec load_sonar_spec(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError::in_file(path.string(), "no such sonar spec file");
  }
  const Value doc = scenario::load_yaml_file(path);
  const Value v = scenario::validate(doc, spec_schema());

  SonarSpec spec;
  spec.source = path.string();
  spec.name = v.at("name").as_string();
  spec.model = v.at("model").as_string();

  const Value& array = v.at("array");
  spec.beams = static_cast<int>(array.at("beams").as_int());
  spec.horizontal_fov_rad = geom::deg2rad(array.at("horizontal_fov_deg").as_double());
  spec.beam_width_rad = geom::deg2rad(array.at("beam_width_deg").as_double());
  spec.vertical_aperture_rad = geom::deg2rad(array.at("vertical_aperture_deg").as_double());
  spec.tilt_rad = geom::deg2rad(array.at("tilt_deg").as_double());
  if (spec.beam_width_rad > spec.horizontal_fov_rad) {
    throw error_at(array.at("beam_width_deg"), array,
                   "'beam_width_deg' is " + array.at("beam_width_deg").text() +
                       ", wider than the whole sector 'horizontal_fov_deg' (" +
                       array.at("horizontal_fov_deg").text() + ")");
  }

  const Value& ping = v.at("ping");
  spec.frequency_hz = ping.at("frequency_khz").as_double() * 1e3;
  spec.pulse_length_s = ping.at("pulse_length_us").as_double() * 1e-6;
  spec.max_ping_rate_hz = ping.at("max_rate_hz").as_double();

  const Value& range = v.at("range");
  spec.range_bins = static_cast<int>(range.at("range_bins").as_int());
  spec.min_range_m = range.at("min_range_m").as_double();
  spec.max_range_m = range.at("max_range_m").as_double();
  if (!(spec.max_range_m > spec.min_range_m)) {
    throw error_at(range.at("max_range_m"), range,
                   "'max_range_m' is " + range.at("max_range_m").text() +
                       " but must exceed 'min_range_m' (" + range.at("min_range_m").text() + ")");
  }

  const Value& water = v.at("acoustics");
  spec.sound_speed_mps = water.at("sound_speed_mps").as_double();
  spec.absorption_db_per_m = water.at("absorption_db_per_m").as_double();
  spec.source_level_db = water.at("source_level_db").as_double();
  spec.noise_level_db = water.at("noise_level_db").as_double();

  const Value& display = v.at("display");
  spec.gain_db = display.at("gain_db").as_double();
  spec.tvg_log_coefficient = display.at("tvg_log_coefficient").as_double();
  spec.display_range_db = display.at("display_range_db").as_double();
  return spec;
}

}  // namespace sb::sim
