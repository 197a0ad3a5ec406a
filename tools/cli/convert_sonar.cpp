#include "tools/cli/convert_sonar.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "core/io/aris.hpp"
#include "core/io/parse_util.hpp"
#include "core/io/sonar_image_log.hpp"
#include "core/io/sonar_log.hpp"
#include "core/report/format.hpp"
#include "tools/cli/train_common.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

namespace {

constexpr const char* kOculus = "oculus";
constexpr const char* kAris = "aris";
constexpr const char* kImages = "sonar-images";

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool is_sonar_format(const std::string& f) {
  const auto& s = sonar_formats();
  return std::find(s.begin(), s.end(), f) != s.end();
}

// The point-cloud format an extension names, or "" (as convert.cpp tells them).
std::string cloud_format_of_extension(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".bin") return "kitti";
  if (ext == ".ply") return "ply";
  if (ext == ".pcd") return "pcd";
  if (ext == ".csv" || ext == ".txt") return "text";
  if (ext == ".npy") return "npy";
  return "";
}

bool names_a_folder(const std::string& path) {
  std::error_code ec;
  return (!path.empty() && path.back() == '/') || fs::is_directory(path, ec);
}

std::string format_of(io::SonarLogFormat f) {
  switch (f) {
    case io::SonarLogFormat::kOculus:
      return kOculus;
    case io::SonarLogFormat::kAris:
      return kAris;
    case io::SonarLogFormat::kImageFolder:
      return kImages;
  }
  return kOculus;
}

// The input format: the one the path tells every reader of sonar logs (core/io/sonar_log), which
// --from may name but not change.
std::string input_format(const ConvertOptions& o, const std::string& out_what) {
  if (!o.from.empty() && !is_sonar_format(o.from)) {
    throw UsageError("--from " + o.from + " is a point-cloud format, but " + out_what +
                     " is a sonar log; give --from oculus, aris or sonar-images");
  }
  const io::SonarLogFormat detected = io::sonar_log_format(o.in);
  const std::string told = format_of(detected);
  if (o.from.empty()) {
    const std::string cloud = cloud_format_of_extension(o.in);
    if (detected == io::SonarLogFormat::kOculus && !cloud.empty()) {
      throw UsageError("'" + o.in + "' has the extension of a point cloud (" + cloud + "), but " +
                       out_what +
                       " is a sonar log; give --from oculus if it is an Oculus ping log");
    }
    return told;
  }
  if (o.from != told) {
    throw UsageError("--from " + o.from + ", but " + o.in + " is read as an " +
                     io::sonar_log_format_name(detected) +
                     " by every command that reads sonar logs (a folder is an image-folder log, a "
                     "file named .aris an ARIS recording, any other file an Oculus ping log); "
                     "rename it, or leave --from out");
  }
  return told;
}

std::string output_format(const ConvertOptions& o) {
  if (o.to == kOculus) {
    throw UsageError(
        "--to oculus: Oculus ping logs are read only; write sonar-images (a folder) "
        "or aris");
  }
  if (!o.to.empty() && !is_sonar_format(o.to)) {
    throw UsageError("--to " + o.to +
                     " is a point-cloud format; a sonar log is written as "
                     "sonar-images (a folder) or aris");
  }
  if (!o.to.empty()) return o.to;
  if (lower_extension(o.out) == ".aris") return kAris;
  const std::string cloud = cloud_format_of_extension(o.out);
  if (!cloud.empty() && !names_a_folder(o.out)) {
    throw UsageError("'" + o.out + "' names a point cloud (" + cloud + "), but " + o.in +
                     " is a sonar log; write sonar-images (a folder) or aris");
  }
  return kImages;
}

// What write_sonar_image_log writes: the only entries --force may replace.
bool written_by_convert(const std::string& name) {
  if (name == "frames.csv" || name == "sonar.yaml") return true;
  const std::string head = "frame_", tail = ".png";
  if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
      name.compare(name.size() - tail.size(), tail.size(), tail) != 0) {
    return false;
  }
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(head.size()),
                     name.end() - static_cast<std::ptrdiff_t>(tail.size()),
                     [](unsigned char c) { return std::isdigit(c) != 0; });
}

// An existing folder is replaced only with --force and only when it holds an image-folder log as
// convert writes it: --force over a folder of the user's own (a home folder, the recordings)
// would delete it.
void check_image_log_output(const fs::path& out, const fs::path& in, bool force) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(out, ec))) {
    if (!fs::is_directory(fs::status(out, ec))) {
      throw UsageError(out.string() +
                       " exists and is not a folder; name a new folder for the image-folder log");
    }
    const fs::path out_c = fs::weakly_canonical(out, ec), in_c = fs::weakly_canonical(in, ec);
    if (std::mismatch(out_c.begin(), out_c.end(), in_c.begin(), in_c.end()).first == out_c.end()) {
      throw UsageError(out.string() + " would replace " + in.string() +
                       ", which this command reads; name another folder for the output");
    }
    if (!fs::is_empty(out, ec)) {
      if (!force) {
        throw UsageError(out.string() + " exists and is not empty; pass --force to replace it");
      }
      for (const auto& e : fs::directory_iterator(out)) {
        const std::string name = e.path().filename().string();
        if (!e.is_regular_file(ec) || !written_by_convert(name)) {
          throw UsageError(out.string() + " holds '" + name +
                           "', which convert does not write; --force replaces only an "
                           "image-folder log as convert writes it (frame_NNNNNN.png, frames.csv, "
                           "sonar.yaml): move it away, or name another folder");
        }
      }
    }
  }
  check_output_folder(out.has_parent_path() ? out.parent_path() : fs::path("."), out.string());
}

std::string number(double x) { return report::format_number(x, report::NumberFormat::kGeneral, 4); }

// "703 range bins 0.001421 .. 1.997 m x 256 beams -30 .. 30 deg".
std::string grid_text(const SonarPing& p) {
  return std::to_string(p.range_bins()) + " range bins " + number(p.ranges_m.front()) + " .. " +
         number(p.ranges_m.back()) + " m x " + std::to_string(p.beams()) + " beams " +
         number(geom::rad2deg(p.bearings_rad.front())) + " .. " +
         number(geom::rad2deg(p.bearings_rad.back())) + " deg";
}

// Stamps k x period, or a check that the log's increase: the image-log reader refuses others.
void set_stamps(std::vector<SonarFrame>& frames, const std::string& in, double period_s) {
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (period_s > 0.0) frames[k].ping.stamp_s = static_cast<double>(k) * period_s;
    if (k > 0 && !(frames[k].ping.stamp_s > frames[k - 1].ping.stamp_s)) {
      throw InputError::in_file(
          in, "frame " + std::to_string(k) + " is stamped " +
                  io::detail::to_text(frames[k].ping.stamp_s) + " s and frame " +
                  std::to_string(k - 1) + " " + io::detail::to_text(frames[k - 1].ping.stamp_s) +
                  " s; a sonar log is written with increasing stamps (Oculus pings of message "
                  "version 0 and 1 carry none): pass --frame-period-s SECONDS to stamp frame k at "
                  "k x SECONDS");
    }
  }
}

// A log holds one grid: a frame whose shape differs, or whose ranges (bearings) lie more than
// half a bin (beam) from frame 0's, is refused, as the writers would refuse it.
void check_one_grid(const std::vector<SonarFrame>& frames, const std::string& in) {
  const SonarPing& a = frames[0].ping;
  // Half the spacing to the nearer neighbour, as the image-log writer allows (a bearing table
  // need not be evenly spaced).
  const auto half_gap = [&a](std::size_t j) {
    const std::vector<float>& b = a.bearings_rad;
    double gap = std::numeric_limits<double>::infinity();
    if (j > 0) gap = std::min(gap, static_cast<double>(b[j]) - b[j - 1]);
    if (j + 1 < b.size()) gap = std::min(gap, static_cast<double>(b[j + 1]) - b[j]);
    return 0.5 * gap;
  };
  const double bin = (static_cast<double>(a.ranges_m.back()) - a.ranges_m.front()) /
                     static_cast<double>(a.range_bins() - 1);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const SonarPing& b = frames[k].ping;
    bool same = b.beams() == a.beams() && b.range_bins() == a.range_bins();
    for (std::size_t j = 0; same && j < a.beams(); ++j) {
      same = std::abs(static_cast<double>(b.bearings_rad[j]) - a.bearings_rad[j]) <= half_gap(j);
    }
    for (std::size_t i = 0; same && i < a.range_bins(); ++i) {
      same = std::abs(static_cast<double>(b.ranges_m[i]) - a.ranges_m[i]) <= 0.5 * bin;
    }
    if (!same) {
      throw InputError::in_file(
          in, "frame " + std::to_string(k) + " has " + grid_text(b) + ", frame 0 " + grid_text(a) +
                  "; a converted log holds one grid: convert the frames of each grid as a log of "
                  "their own");
    }
  }
}

// The writers store whole levels 0..255: say so when the log holds others (16-bit Oculus samples
// divided by 257).
void warn_rounded_intensities(const std::vector<SonarFrame>& frames, const std::string& in) {
  std::size_t rounded = 0;
  for (const SonarFrame& f : frames) {
    const auto& x = f.ping.intensity;
    rounded += (x.array() != x.array().round()).any() ? 1 : 0;
  }
  if (rounded > 0) {
    spdlog::warn(
        "{}: {} of {} frame(s) hold intensities between whole levels (16-bit Oculus samples are "
        "divided by 257); they are written rounded to the nearest of 0..255, up to 0.5 away",
        in, rounded, frames.size());
  }
}

}  // namespace

const std::vector<std::string>& sonar_formats() {
  static const std::vector<std::string> names = {kOculus, kAris, kImages};
  return names;
}

bool is_sonar_conversion(const ConvertOptions& o) {
  if (is_sonar_format(o.from) || is_sonar_format(o.to) || o.frame_period_s > 0.0) return true;
  std::error_code ec;
  if (o.from.empty() && (fs::is_directory(o.in, ec) || lower_extension(o.in) == ".aris")) {
    return true;
  }
  return o.to.empty() && (lower_extension(o.out) == ".aris" || names_a_folder(o.out));
}

int convert_sonar_log(const ConvertOptions& o) {
  // "frames/" names the folder frames: the writer assembles it beside, not inside, that path.
  std::string out_text = o.out;
  while (out_text.size() > 1 && out_text.back() == '/') out_text.pop_back();
  const fs::path out = out_text, in = o.in;
  const std::string to = output_format(o);
  const std::string out_what = o.out + (to == kAris ? " (ARIS)" : " (an image-folder log)");
  const std::string from = input_format(o, out_what);
  if (o.ascii || o.compressed) {
    throw UsageError(std::string(o.ascii ? "--ascii" : "--compressed") +
                     " sets the encoding of PCD output, but " + out_what +
                     " is a sonar log; leave it out");
  }
  if (to == kAris) {
    check_output_file(out, out.string(), o.force);
    refuse_input_as_output(out, out.string(), {in}, "the sonar log");
  } else {
    check_image_log_output(out, in, o.force);
  }

  std::vector<SonarFrame> frames = io::read_sonar_log_frames(in);
  set_stamps(frames, o.in, o.frame_period_s);
  check_one_grid(frames, o.in);
  const std::string grid = grid_text(frames[0].ping);
  warn_rounded_intensities(frames, o.in);
  if (to == kAris) {
    if (frames[0].labelled || frames[0].has_navigation) {
      spdlog::warn(
          "{}: an ARIS recording holds no labels or navigation; {} has them, and {} will "
          "not",
          o.in, o.in, out.string());
    }
    std::vector<SonarPing> pings;
    for (SonarFrame& f : frames) pings.push_back(std::move(f.ping));
    io::ArisWriteOptions w;
    // The telephoto lens' 14 deg sector, not the 28 or 30 deg of the ARIS without it.
    const std::vector<float>& b = pings[0].bearings_rad;
    w.large_lens = geom::rad2deg(b.back() - b.front()) < 21.0;
    io::write_aris(out, pings, w);
  } else {
    io::SonarImageLogWriteOptions w;
    w.overwrite = o.force;
    io::write_sonar_image_log(out, frames, w);
  }
  std::printf("%s (%s) -> %s (%s): %zu frame(s) of %s\n", o.in.c_str(), from.c_str(),
              out.string().c_str(), to.c_str(), frames.size(), grid.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace sb::tools
