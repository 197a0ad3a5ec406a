// Soft-arm logs as CSV: one sample of a staged arm a row (docs/arm-log.md describes the format).
//
// Columns, named in a header row and found by name (any order):
//   time_s                       sample time, seconds, strictly increasing
//   configuration                segment widths in mm, base first ("80-65-50"), the same every row
//   command_psi_<i>              pressure goal of actuator i (0 .. 2S-1), psi
//   pressure_psi_<i>             measured pressure of actuator i, psi
//   curvature_per_m_<s>          curvature of segment s (0 .. S-1), 1/m, positive bends up
// and, for a log with motion capture (all or none of them):
//   markers_per_plate            markers on each support plate (an integer >= 1, every row)
//   marker_<m>_x_m, _y_m, _z_m   position of marker m in the mocap frame, metres
//   marker_<m>_visible           1 when the marker was seen, 0 for a dropout
// S is the segment count of the configuration; actuator 2s lifts segment s (core/types/
// arm_sample.hpp). A dropout's position fields may be empty or NaN (read as NaN).
#pragma once

#include <filesystem>

#include "core/types/arm_sample.hpp"

namespace sb::io {

// Reads an arm log. Every sample carries the log's configuration. Throws InputError naming the
// file and the line (and the field number where one field is at fault) on: a missing, unknown or
// repeated column; a row with another field count than the header; a value that is not a finite
// number (an empty or NaN position of a dropout excepted); a visibility other than 0 or 1; times
// that do not increase (both times and lines named); a configuration that does not parse or changes
// between rows; markers_per_plate not an integer >= 1 that divides the marker count or not the
// same every row; a file with no data rows.
ArmLog read_arm_log(const std::filesystem::path& path);

// Writes the header and one row per sample, columns in the order listed above, every number in
// the shortest text that reads back to the same double (so write -> read is bit-exact and a
// second write is byte-identical). A dropout marker whose position is not finite is written with
// empty position fields. Throws InputError naming the target and the sample (no file is left) when
// the log is inconsistent: configuration not parsing or not matching segment_count, a sample
// with another configuration or with per-actuator, per-segment or marker vectors of the wrong
// size, markers without markers_per_plate (or the other way round), a non-finite value other than
// a dropout position, times that do not increase, or no samples.
void write_arm_log(const std::filesystem::path& path, const ArmLog& log);

}  // namespace sb::io
