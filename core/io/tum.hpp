// TUM RGB-D benchmark trajectories: one pose a line, "t tx ty tz qx qy qz qw" (seconds, metres,
// unit quaternion with the scalar last), '#' comment lines. See DESIGN.md section 4.
#pragma once

#include <filesystem>

#include "core/types/trajectory.hpp"

namespace sb::io {

// Reads a TUM trajectory. Each quaternion is normalised; one whose norm lies outside [0.9, 1.1]
// is rejected as a likely column mix-up. Lines are kept in file order (not sorted). Throws
// InputError::at_line naming the line and column on a malformed or non-finite number, a line
// with another count of numbers than 8, a line holding a comma (a CSV, such as EuRoC's scalar-first
// ground truth, is another format), a quaternion far from unit norm, or a time that is not after
// the one before it (times must be strictly increasing; both are named as the file writes them).
Trajectory read_tum(const std::filesystem::path& path);

// Writes a "# timestamp tx ty tz qx qy qz qw" comment line, then one pose a line, every number in
// the shortest text that reads back to the same double. Times and translations survive write ->
// read exactly; the rotation (matrix -> quaternion -> normalised -> matrix) to about 1e-15 rad, so
// a second write may differ from the first in the last digit of a quaternion component. Throws
// InputError naming the target when stamps and poses differ in count or the file cannot be
// written (no file is left).
void write_tum(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace sb::io
