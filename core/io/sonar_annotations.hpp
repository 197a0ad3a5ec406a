// Operator annotations of a sonar log as CSV: one click a row, so annotations made by a person (or
// the simulated operator) can be kept beside an image-folder log and fed to ASFM.
//
//   frame,feature,beam,bin
//   12,0,130.5,402.0
//
// frame: the frame's index in its log (0-based); feature: the landmark id the operator gave the
// click (the same id in every frame that shows it); beam, bin: the clicked pixel of the polar
// image (column, row; fractional, pixel centres at integers). A `seconds` column, when present,
// holds the time the operator took for the frame (the first row of each frame gives it).
#pragma once

#include <filesystem>
#include <vector>

#include "core/types/sonar_frame.hpp"

namespace sb::io {

// Reads the clicks against the frames they annotate: each click's range and bearing are read from
// its frame's ping tables. Returns one annotation per annotated frame, in frame order. Throws
// InputError naming the file and line for a missing column, a number that does not parse or is
// not finite, a frame index past the log, a feature id that is not an integer in 0..2^31-1, a
// feature clicked twice in one frame, and a click outside its frame's image (the pixel, the image
// size and the line).
std::vector<SonarAnnotation> read_sonar_annotations(const std::filesystem::path& path,
                                                    const std::vector<SonarFrame>& frames);

// Writes annotations in the format above (with the seconds column), atomically. Throws
// InputError naming the file when it cannot be written.
void write_sonar_annotations(const std::filesystem::path& path,
                             const std::vector<SonarAnnotation>& annotations);

}  // namespace sb::io
