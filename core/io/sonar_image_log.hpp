// Sonar logs kept as a folder of images: one polar image per frame (PNG or JPEG), an optional
// frames.csv of times, navigation and labels, and an optional sonar.yaml giving the polar geometry
// (docs/sonar-logs.md describes the folder, with examples).
//
// Image layout: polar, rows = range bins near to far (top row nearest), columns = beams port to
// starboard, 8-bit gray, or gray stored as colour (equal channels; an alpha channel is dropped).
// Pixel values become SonarPing intensities 0..255 unchanged.
//
// frames.csv (header row; columns found by name, others ignored):
//   file                  image path relative to the folder (required)
//   stamp_s               frame time, seconds, strictly increasing (required)
//   x_m, y_m, z_m,        sonar pose in the world (sonar frame FRD of core/types/sonar_frame.hpp,
//   roll_deg, pitch_deg,  world x east, y north, z up; R = Rz(yaw) Ry(pitch) Rx(roll) as in
//   yaw_deg               core/geometry/se3.hpp): all six or none; sets nav_pose
//   informative           0 or 1: the frame's label (optional)
// Images no row names are not frames. Without frames.csv every *.png, *.jpg and *.jpeg of the
// folder is a frame, in filename order with runs of digits compared by value (ping_2 before
// ping_10), stamped k * frame_period_s.
//
// sonar.yaml (every key optional):
//   layout: polar            the only layout
//   field_of_view_deg: 120   horizontal sector, 1 <= fov < 180 deg (an imaging sonar's fan); beam
//                            c is centred at -fov/2 + (c + 0.5) fov / beams
//   bearings_deg: [...]      in place of field_of_view_deg: every beam's centre, port to
//                            starboard, increasing, within (-90, 90) deg, one per beam
//   min_range_m: 0           near edge of the first range bin
//   max_range_m: 10          far edge of the last, at most 10 km; bin i is centred at
//                            min + (i + 0.5) (max - min) / bins
//   beams, range_bins        image size every frame must have, each 2..1000000 (default: that of
//                            the first image)
//   sound_speed_mps: 1500, frequency_hz: 0, frame_period_s: 0.1
// The defaults stand in for a sonar nobody described (a 120 deg, 10 m sector, like the Gemini
// 720i class reference unit of DESIGN.md section 4); give sonar.yaml for real logs.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "core/types/sonar_frame.hpp"

namespace sb::io {

// The polar geometry of an image log (sonar.yaml), in the units of the file.
struct SonarImageGeometry {
  double field_of_view_deg = 120.0;
  std::vector<double> bearings_deg;  // beam centres port to starboard; empty: the even spread
  double min_range_m = 0.0;
  double max_range_m = 10.0;
  std::size_t beams = 0;       // 0: the first image's width
  std::size_t range_bins = 0;  // 0: the first image's height
  double sound_speed_mps = 1500.0;
  double frequency_hz = 0.0;
  double frame_period_s = 0.1;  // stamps without frames.csv
};

// Reads an image log. Each frame gets its ping (intensity, bearings, ranges, stamp, index = the
// frame's position in the log, sound speed, frequency), its navigation when frames.csv has the
// pose columns and its label when it has `informative`. Throws InputError naming the file and
// line (frames.csv, sonar.yaml) or the image on: a folder that does not exist or holds no image;
// missing `file` or `stamp_s` columns, some but not all pose columns, or a column given twice
// (the header line named); an image named by two rows (both lines named);
// a number that does not parse or is not finite; times that do not increase (both lines named);
// an `informative` other than 0 or 1; a missing or undecodable image, one that is not 8-bit, or a
// colour image whose channels differ (a colour map: the first such pixel named);
// a PNG or JPEG header declaring more pixels than the file can code (checked before decoding, so
// a few bytes cannot claim a gigapixel image; core/io/image_header.hpp);
// an image whose size differs from sonar.yaml's beams x range_bins or from the first image, or that
// has fewer than 2 range bins or 2 beams; a sonar.yaml key that is not a name, or that is given
// twice (the second's line named); an unknown sonar.yaml key, a layout other than polar, a field of
// view outside [1, 180) deg, ranges with min < 0 or max <= min (the range key's line named), a
// max_range_m beyond 10 km, a range window too narrow for its bins (their centres, kept as float,
// would not increase), a count outside 2..1000000, a period that is not positive; a bearings_deg
// that is not a list of finite numbers increasing within (-90, 90) deg (the item's line named),
// that is given with field_of_view_deg, or whose count is not the beams.
std::vector<SonarFrame> read_sonar_image_log(const std::filesystem::path& dir);

struct SonarImageLogWriteOptions {
  bool overwrite = false;  // replace an existing non-empty folder (otherwise refused)
};

// Writes frames as an image log: frame_NNNNNN.png (8-bit gray, intensities rounded), frames.csv
// (file, stamp_s, the pose columns when every frame has navigation, informative when every frame
// is labelled; stamps and positions in their shortest exact text, angles in degrees with 12
// significant digits so that write -> read -> write gives the same bytes) and sonar.yaml with the
// geometry of the first frame (field of view = beam spacing x beams, or bearings_deg when the
// bearings lie more than a thousandth of a beam off that even spread; range edges half a bin
// beyond the first and last centres). The folder is assembled as "<dir>.<pid>-<n>.partial" (a name
// no folder has yet) and renamed into place, so it appears whole or not at all. Throws InputError
// naming the folder and the frame (nothing written) when: the folder exists and is not empty and
// overwrite is false; there are no frames; a frame's ping is inconsistent or has another shape than
// the first, fewer than 2 beams or bins, bearings or ranges more than half a step away from the
// grid of the first frame; an intensity rounds outside 0..255 or is NaN; stamps do not
// increase; navigation or labels are present on some frames only; the near range edge would be
// negative.
void write_sonar_image_log(const std::filesystem::path& dir, const std::vector<SonarFrame>& frames,
                           const SonarImageLogWriteOptions& options = {});

}  // namespace sb::io
