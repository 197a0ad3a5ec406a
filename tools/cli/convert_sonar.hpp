// `statebench convert IN OUT` for sonar logs: an Oculus ping log, an ARIS recording or an
// image-folder log, read by core/io/sonar_log (as `predict sonar-frames` and the realism report
// read them), written as an image-folder log (io::write_sonar_image_log) or an ARIS recording
// (io::write_aris), so that a lab can label its recordings and train the frame scorer on them.
//
// Formats (--from, --to): oculus (read only), aris, sonar-images. Without them a folder IN is an
// image-folder log, an IN named .aris an ARIS recording; an OUT named .aris is written as ARIS and
// any other OUT that names no point-cloud format as an image-folder log. --from must agree with
// what the path tells the readers (a folder, a .aris name, any other file), so the log converted
// is the log the other commands read.
//
// What an image-folder log holds of a recording (docs/sonar-logs.md):
//   bearings   kept: an even spread as field_of_view_deg, any other table (an Oculus table is
//              spaced evenly in the sine of the bearing) as sonar.yaml's bearings_deg.
//   ranges     stored as an even spread; bin centres are kept.
//   intensity  8-bit PNG: whole levels are kept exactly; others (Oculus 16-bit samples, scaled
//              by 1/257) are rounded, with a warning.
//   grid       one for the log: a frame whose shape, ranges (by half a bin) or bearings (by half
//              the spacing to the nearer beam) differ from frame 0's is refused, naming both.
#pragma once

#include <string>
#include <vector>

#include "tools/cli/convert.hpp"

namespace sb::tools {

// The sonar formats --from and --to accept.
const std::vector<std::string>& sonar_formats();

// Whether `convert IN OUT` converts a sonar log: a sonar format or --frame-period-s given, or
// no format given for a side and IN a folder or named .aris, or OUT named .aris, ending in '/'
// or an existing folder.
bool is_sonar_conversion(const ConvertOptions& options);

// Reads IN, checks that its frames fit the output, writes OUT and prints a line naming both with
// the frame count and the grid. Throws UsageError when a format is not a sonar one or disagrees
// with IN's path, when OUT exists without --force (an empty folder excepted), is a folder that
// holds anything convert does not write (refused with --force too), or would replace IN; and
// InputError naming IN (its reader's byte offset or line, the frame) for a log that does not
// read, stamps that do not increase (--frame-period-s is the fix) and frames of another grid.
// Nothing is written on an error. Returns 0.
int convert_sonar_log(const ConvertOptions& options);

}  // namespace sb::tools
