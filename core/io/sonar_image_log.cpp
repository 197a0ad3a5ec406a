#include "core/io/sonar_image_log.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/io/image_header.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {

constexpr const char* kFramesCsv = "frames.csv";
constexpr const char* kSonarYaml = "sonar.yaml";
const std::array<const char*, 6> kPoseColumns = {"x_m",      "y_m",       "z_m",
                                                 "roll_deg", "pitch_deg", "yaw_deg"};

bool is_image_name(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

// --- sonar.yaml ------------------------------------------------------------------------------

// Bounds no imaging sonar goes beyond (the header lists them): a fan narrower than 180 deg, so
// that every beam looks forward, and no wider than a degree less; ranges within 10 km.
constexpr double kMinFieldOfViewDeg = 1.0;
constexpr double kMaxFieldOfViewDeg = 180.0;  // exclusive
constexpr double kMaxRangeM = 10000.0;

// sonar.yaml read, with the line that gave the range window for the checks made once the image
// size is known (0 when the file gives neither range).
struct GeometryFile {
  SonarImageGeometry g;
  std::size_t range_line = 0;
  std::size_t bearings_line = 0;  // the line of bearings_deg, 0 when not given
};

const char* node_kind(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  if (n.IsNull()) return "nothing (null)";
  return "a scalar";
}

GeometryFile read_geometry(const std::filesystem::path& path) {
  GeometryFile out;
  SonarImageGeometry& g = out.g;
  if (!std::filesystem::exists(path)) return out;
  const std::string file = path.string();
  const std::string text = read_file(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError::at_line(file, static_cast<std::size_t>(e.mark.line + 1),
                              static_cast<std::size_t>(e.mark.column + 1), e.msg);
  }
  if (root.IsNull()) return out;
  if (!root.IsMap()) {
    throw InputError::at_line(file, static_cast<std::size_t>(root.Mark().line + 1), 0,
                              "expected a map of geometry keys (field_of_view_deg, min_range_m, "
                              "max_range_m, ...)");
  }
  // yaml-cpp keeps every entry of a map that repeats a key, so the last one would silently win.
  std::map<std::string, std::size_t> seen;  // key -> its line
  std::size_t min_line = 0, max_line = 0, fov_line = 0;
  for (const auto& kv : root) {
    const YAML::Mark key_mark = kv.first.Mark();
    const auto key_line = static_cast<std::size_t>(key_mark.line + 1);
    if (!kv.first.IsScalar()) {
      throw InputError::at_line(file, key_line, static_cast<std::size_t>(key_mark.column + 1),
                                std::string("a key is ") + node_kind(kv.first) +
                                    "; expected a key name (field_of_view_deg, min_range_m, ...)");
    }
    const std::string key = kv.first.Scalar();
    const auto [first, inserted] = seen.emplace(key, key_line);
    if (!inserted) {
      throw InputError::at_line(file, key_line, static_cast<std::size_t>(key_mark.column + 1),
                                key + ": given again (first on line " +
                                    std::to_string(first->second) + "); expected each key once");
    }
    const YAML::Mark mark = kv.second.Mark();
    const auto fail = [&](const std::string& message) {
      return InputError::at_line(file, static_cast<std::size_t>(mark.line + 1),
                                 static_cast<std::size_t>(mark.column + 1), key + ": " + message);
    };
    const std::string value = kv.second.IsScalar() ? kv.second.Scalar() : std::string();
    const auto number = [&]() {
      double v = 0.0;
      if (!detail::parse_double(value, v) || !std::isfinite(v)) {
        throw fail("expected a finite number, got " + detail::quoted(value));
      }
      return v;
    };
    // A polar image needs two beams and two range bins to have a spacing at all.
    const auto count = [&]() {
      std::uint64_t v = 0;
      if (!detail::parse_uint64(value, v) || v < 2 || v > 1000000) {
        throw fail("expected a whole number 2..1000000, got " + detail::quoted(value));
      }
      return static_cast<std::size_t>(v);
    };
    if (key == "layout") {
      if (value != "polar") {
        throw fail("layout " + detail::quoted(value) +
                   " is not supported; expected polar (rows = range bins near to far, columns = "
                   "beams port to starboard)");
      }
    } else if (key == "field_of_view_deg") {
      fov_line = key_line;
      g.field_of_view_deg = number();
      if (!(g.field_of_view_deg >= kMinFieldOfViewDeg &&
            g.field_of_view_deg < kMaxFieldOfViewDeg)) {
        throw fail(
            "expected a sector of at least 1 deg and under 180 deg (an imaging sonar's "
            "fan), got " +
            value);
      }
    } else if (key == "bearings_deg") {
      out.bearings_line = key_line;
      if (!kv.second.IsSequence()) {
        throw fail(std::string("expected a list of beam centres in degrees, got ") +
                   node_kind(kv.second));
      }
      for (const auto& item : kv.second) {
        const YAML::Mark at = item.Mark();
        const auto item_fail = [&](const std::string& message) {
          return InputError::at_line(
              file, static_cast<std::size_t>(at.line + 1), static_cast<std::size_t>(at.column + 1),
              "bearings_deg: beam " + std::to_string(g.bearings_deg.size()) + ": " + message);
        };
        const std::string text = item.IsScalar() ? item.Scalar() : std::string();
        double v = 0.0;
        if (!item.IsScalar() || !detail::parse_double(text, v) || !std::isfinite(v)) {
          throw item_fail("expected a finite number, got " +
                          (item.IsScalar() ? detail::quoted(text) : node_kind(item)));
        }
        if (!(std::abs(v) < 0.5 * kMaxFieldOfViewDeg)) {
          throw item_fail("bearing " + text + " deg; expected strictly between -90 and 90 deg");
        }
        // Compared as the float the frames hold, so that beams a float cannot tell apart are
        // refused here rather than given one bearing.
        const auto as_float = static_cast<float>(geom::deg2rad(v));
        if (!g.bearings_deg.empty() &&
            !(as_float > static_cast<float>(geom::deg2rad(g.bearings_deg.back())))) {
          throw item_fail("bearing " + text + " deg is not after " +
                          detail::to_text(g.bearings_deg.back()) +
                          " deg; expected bearings increasing from port to starboard");
        }
        g.bearings_deg.push_back(v);
      }
      if (g.bearings_deg.size() < 2 || g.bearings_deg.size() > 1000000) {
        throw fail("a list of " + std::to_string(g.bearings_deg.size()) +
                   " bearings; expected one per beam, 2..1000000");
      }
    } else if (key == "min_range_m") {
      g.min_range_m = number();
      min_line = static_cast<std::size_t>(mark.line + 1);
    } else if (key == "max_range_m") {
      g.max_range_m = number();
      max_line = static_cast<std::size_t>(mark.line + 1);
      if (g.max_range_m > kMaxRangeM) {
        throw fail("expected a range of at most 10000 m (10 km), got " + value);
      }
    } else if (key == "beams") {
      g.beams = count();
    } else if (key == "range_bins") {
      g.range_bins = count();
    } else if (key == "sound_speed_mps") {
      g.sound_speed_mps = number();
      if (!(g.sound_speed_mps > 0.0)) throw fail("expected a speed > 0, got " + value);
    } else if (key == "frequency_hz") {
      g.frequency_hz = number();
      if (g.frequency_hz < 0.0) throw fail("expected a frequency >= 0, got " + value);
    } else if (key == "frame_period_s") {
      g.frame_period_s = number();
      if (!(g.frame_period_s > 0.0)) throw fail("expected a period > 0, got " + value);
    } else {
      throw fail(
          "unknown key; expected layout, field_of_view_deg, bearings_deg, min_range_m, "
          "max_range_m, beams, range_bins, sound_speed_mps, frequency_hz or frame_period_s");
    }
  }
  if (fov_line != 0 && out.bearings_line != 0) {
    throw InputError::at_line(file, std::max(fov_line, out.bearings_line), 0,
                              "field_of_view_deg (line " + std::to_string(fov_line) +
                                  ") and bearings_deg (line " + std::to_string(out.bearings_line) +
                                  ") both give the bearings; expected one of them");
  }
  if (out.bearings_line != 0 && g.beams != 0 && g.beams != g.bearings_deg.size()) {
    throw InputError::at_line(file, out.bearings_line, 0,
                              "bearings_deg lists " + std::to_string(g.bearings_deg.size()) +
                                  " bearings, beams is " + std::to_string(g.beams) +
                                  "; expected one bearing per beam");
  }
  out.range_line = max_line != 0 ? max_line : min_line;
  if (!(g.min_range_m >= 0.0 && g.max_range_m > g.min_range_m)) {
    throw InputError::at_line(file, out.range_line, 0,
                              "ranges " + detail::to_text(g.min_range_m) + " .. " +
                                  detail::to_text(g.max_range_m) +
                                  " m; expected 0 <= min_range_m < max_range_m");
  }
  return out;
}

std::string geometry_yaml(const SonarImageGeometry& g) {
  std::string out = "layout: polar\n";
  const auto line = [&out](const char* key, double v) {
    out += key;
    out += ": ";
    detail::append_shortest(out, v);
    out += '\n';
  };
  if (g.bearings_deg.empty()) {
    line("field_of_view_deg", g.field_of_view_deg);
  } else {
    // Eight to a line, as a flow list: one line of 256 numbers would be hard to read.
    // Each bearing in the fewest digits that read back to the same float radians, so the
    // table reads as the sonar gave it (-30, not -30.0000008344650269).
    out += "bearings_deg: [";
    for (std::size_t c = 0; c < g.bearings_deg.size(); ++c) {
      if (c > 0) out += c % 8 == 0 ? ",\n  " : ", ";
      const auto want = static_cast<float>(geom::deg2rad(g.bearings_deg[c]));
      std::string text;
      for (int digits = 6; digits <= 17; ++digits) {
        text.clear();
        detail::append_printf(text, ("%." + std::to_string(digits) + "g").c_str(),
                              g.bearings_deg[c]);
        if (static_cast<float>(geom::deg2rad(std::strtod(text.c_str(), nullptr))) == want) break;
      }
      out += text;
    }
    out += "]\n";
  }
  line("min_range_m", g.min_range_m);
  line("max_range_m", g.max_range_m);
  out += "beams: " + std::to_string(g.beams) + "\n";
  out += "range_bins: " + std::to_string(g.range_bins) + "\n";
  line("sound_speed_mps", g.sound_speed_mps);
  line("frequency_hz", g.frequency_hz);
  return out;
}

// --- the polar grid ------------------------------------------------------------------------

std::vector<float> grid_bearings(const SonarImageGeometry& g, std::size_t beams) {
  std::vector<float> b(beams);
  if (!g.bearings_deg.empty()) {
    for (std::size_t c = 0; c < beams; ++c) {
      b[c] = static_cast<float>(geom::deg2rad(g.bearings_deg[c]));
    }
    return b;
  }
  const double fov = geom::deg2rad(g.field_of_view_deg);
  for (std::size_t c = 0; c < beams; ++c) {
    b[c] = static_cast<float>(-0.5 * fov +
                              (static_cast<double>(c) + 0.5) * fov / static_cast<double>(beams));
  }
  return b;
}

std::vector<float> grid_ranges(const SonarImageGeometry& g, std::size_t bins) {
  std::vector<float> r(bins);
  const double step = (g.max_range_m - g.min_range_m) / static_cast<double>(bins);
  for (std::size_t i = 0; i < bins; ++i) {
    r[i] = static_cast<float>(g.min_range_m + (static_cast<double>(i) + 0.5) * step);
  }
  return r;
}

// --- images --------------------------------------------------------------------------------

// Decodes an image as 8-bit gray; `where` prefixes the messages (the CSV line or the image).
SonarPing::Image load_image(const std::filesystem::path& path, const std::string& name,
                            const std::string& where) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(where + ": image " + detail::quoted(name) + " does not exist");
  }
  const std::string bytes = read_file(path);
  // Only PNG and JPEG reach OpenCV. imdecode picks a decoder by signature, and some of the others
  // abort on malformed input instead of failing (GDCM's DICOM reader, by assert(): found by
  // fuzz_sonar_image_log).
  if (detail::image_format(bytes) == nullptr) {
    throw InputError(where + ": image " + detail::quoted(name) +
                     " cannot be decoded: byte 0 starts neither PNG's signature nor JPEG's "
                     "start of image; expected a PNG or JPEG file");
  }
  detail::check_declared_image(bytes, name, where);
  if (bytes.empty() || bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    throw InputError(where + ": image " + detail::quoted(name) + " holds " +
                     std::to_string(bytes.size()) +
                     " bytes and cannot be decoded; expected a PNG or JPEG file");
  }
  cv::Mat raw;
  try {
    raw = cv::imdecode(
        cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
        cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {  // e.g. more pixels than OpenCV's CV_IO_MAX_IMAGE_PIXELS
    throw InputError(where + ": image " + detail::quoted(name) +
                     " cannot be decoded (OpenCV: " + e.err + "); expected a PNG or JPEG file");
  }
  if (raw.empty()) {
    throw InputError(where + ": image " + detail::quoted(name) +
                     " cannot be decoded; expected a PNG or JPEG file");
  }
  if (raw.depth() != CV_8U) {
    // A 16-bit sample may be 0..65535 or 0..255 stored wide: which one is not guessed.
    throw InputError(where + ": image " + detail::quoted(name) + " has " +
                     (raw.depth() == CV_16U
                          ? std::string("16-bit")
                          : "non-8-bit (OpenCV depth " + std::to_string(raw.depth()) + ")") +
                     " samples; expected 8-bit gray (intensities 0..255): convert the image to "
                     "8 bits, scaling it as the sonar's display does");
  }
  if (raw.channels() != 1 && raw.channels() != 3 && raw.channels() != 4) {
    throw InputError(where + ": image " + detail::quoted(name) + " has " +
                     std::to_string(raw.channels()) + " channels; expected 1, 3 or 4");
  }
  // Colour is accepted only as gray stored in colour: a colour map (jet, a display palette) is
  // not monotonic in luminance, so converting it would give wrong intensities without an error.
  cv::Mat gray;
  if (raw.channels() == 1) {
    gray = raw;
  } else {
    for (int i = 0; i < raw.rows; ++i) {
      const auto* row = raw.ptr<std::uint8_t>(i);
      for (int j = 0; j < raw.cols; ++j) {
        const std::uint8_t* px = row + static_cast<std::ptrdiff_t>(j) * raw.channels();
        if (px[0] != px[1] || px[0] != px[2]) {
          throw InputError(where + ": image " + detail::quoted(name) +
                           " is in colour: pixel (row " + std::to_string(i) + ", column " +
                           std::to_string(j) + ") has blue, green, red " + std::to_string(px[0]) +
                           ", " + std::to_string(px[1]) + ", " + std::to_string(px[2]) +
                           "; expected gray (equal channels): export the sonar's gray "
                           "intensities, not a colour-mapped display");
        }
      }
    }
    cv::extractChannel(raw, gray, 0);
  }
  SonarPing::Image image(gray.rows, gray.cols);
  for (int i = 0; i < gray.rows; ++i) {
    const auto* row = gray.ptr<std::uint8_t>(i);
    for (int j = 0; j < gray.cols; ++j) image(i, j) = static_cast<float>(row[j]);
  }
  return image;
}

// One frame of the log before its image is read.
struct Entry {
  std::filesystem::path image;
  std::string name;   // as frames.csv gives it, or the file name
  std::string where;  // "frames.csv:LINE" or the image path, for messages
  double stamp_s = 0.0;
  bool has_pose = false;
  std::array<double, 6> pose{};  // x, y, z (m), roll, pitch, yaw (deg)
  bool labelled = false;
  bool informative = false;
};

// An optional column; one given twice is refused (CsvTable::column) rather than the first taken.
std::optional<std::size_t> find_column(const CsvTable& t, const char* name) {
  if (std::find(t.header.begin(), t.header.end(), name) == t.header.end()) return std::nullopt;
  return t.column(name);
}

std::vector<Entry> entries_from_csv(const std::filesystem::path& dir) {
  const CsvTable t = read_csv(dir / kFramesCsv);
  const std::size_t file_col = t.column("file");
  const std::size_t stamp_col = t.column("stamp_s");
  std::array<std::optional<std::size_t>, 6> pose_cols;
  std::size_t found = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    pose_cols[k] = find_column(t, kPoseColumns[k]);
    found += pose_cols[k] ? 1 : 0;
  }
  if (found != 0 && found != 6) {
    std::string missing;
    for (std::size_t k = 0; k < 6; ++k) {
      if (!pose_cols[k]) missing += std::string(missing.empty() ? "" : ", ") + kPoseColumns[k];
    }
    throw InputError::at_line(t.source, t.header_line, 0,
                              "pose columns are all or none: missing " + missing);
  }
  const auto informative_col = find_column(t, "informative");
  if (t.rows.empty()) {
    throw InputError::at_line(t.source, t.header_line, 0,
                              "the header is followed by no frames; expected at least one row");
  }
  std::vector<Entry> entries(t.rows.size());
  std::map<std::string, std::size_t> listed;  // image name -> its line
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Entry& e = entries[r];
    const std::size_t line = t.row_lines[r];
    const auto finite = [&](std::size_t col) {
      const double v = t.number(r, col);
      if (!std::isfinite(v)) {
        throw InputError::at_line(t.source, line, col + 1,
                                  "field " + std::to_string(col + 1) + " ('" + t.header[col] +
                                      "'): expected a finite number, got " +
                                      detail::quoted(t.rows[r][col]));
      }
      return v;
    };
    e.where = t.source + ":" + std::to_string(line);
    const std::string& name = t.rows[r][file_col];
    if (name.empty()) {
      throw InputError::at_line(
          t.source, line, file_col + 1,
          "field " + std::to_string(file_col + 1) + " ('file'): empty; expected an image path");
    }
    const auto [first, inserted] = listed.emplace(name, line);
    if (!inserted) {
      throw InputError::at_line(t.source, line, file_col + 1,
                                "field " + std::to_string(file_col + 1) + " ('file'): image " +
                                    detail::quoted(name) + " is listed again (first on line " +
                                    std::to_string(first->second) +
                                    "); expected one row for each frame");
    }
    e.image = dir / name;
    e.name = name;
    e.stamp_s = finite(stamp_col);
    if (r > 0 && !(e.stamp_s > entries[r - 1].stamp_s)) {
      throw InputError::at_line(t.source, line, stamp_col + 1,
                                "field " + std::to_string(stamp_col + 1) + " ('stamp_s'): time " +
                                    detail::to_text(e.stamp_s) + " s is not after " +
                                    detail::to_text(entries[r - 1].stamp_s) + " s on line " +
                                    std::to_string(t.row_lines[r - 1]) +
                                    "; expected strictly increasing times");
    }
    if (found == 6) {
      e.has_pose = true;
      for (std::size_t k = 0; k < 6; ++k) e.pose[k] = finite(*pose_cols[k]);
    }
    if (informative_col) {
      const std::string& v = t.rows[r][*informative_col];
      if (v != "0" && v != "1") {
        throw InputError::at_line(t.source, line, *informative_col + 1,
                                  "field " + std::to_string(*informative_col + 1) +
                                      " ('informative'): expected 0 or 1, got " +
                                      detail::quoted(v));
      }
      e.labelled = true;
      e.informative = v == "1";
    }
  }
  return entries;
}

// Filename order with runs of digits compared as numbers, so that ping_2.png comes before
// ping_10.png as the tool that numbered them meant; names equal that way fall back to bytes.
bool natural_less(const std::string& a, const std::string& b) {
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      std::size_t is = i, js = j;  // past leading zeros
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if (i < a.size() || j < b.size()) return j < b.size() && !(i < a.size());
  return a < b;
}

std::vector<Entry> entries_from_folder(const std::filesystem::path& dir,
                                       const SonarImageGeometry& g) {
  std::vector<std::filesystem::path> images;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_regular_file(type_ec) && is_image_name(it->path())) images.push_back(it->path());
  }
  if (ec) throw InputError::in_file(dir.string(), "cannot list the folder: " + ec.message());
  std::sort(images.begin(), images.end(),
            [](const std::filesystem::path& a, const std::filesystem::path& b) {
              return natural_less(a.filename().string(), b.filename().string());
            });
  if (images.empty()) {
    throw InputError::in_file(dir.string(),
                              "no frames.csv and no *.png, *.jpg or *.jpeg image; expected an "
                              "image-folder sonar log");
  }
  std::vector<Entry> entries(images.size());
  for (std::size_t k = 0; k < images.size(); ++k) {
    entries[k].image = images[k];
    entries[k].where = images[k].string();
    entries[k].name = images[k].filename().string();
    entries[k].stamp_s = static_cast<double>(k) * g.frame_period_s;
  }
  return entries;
}

}  // namespace

std::vector<SonarFrame> read_sonar_image_log(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError::in_file(dir.string(), "not a folder; expected an image-folder sonar log");
  }
  const GeometryFile geometry = read_geometry(dir / kSonarYaml);
  const SonarImageGeometry& g = geometry.g;
  const std::vector<Entry> entries = std::filesystem::exists(dir / kFramesCsv)
                                         ? entries_from_csv(dir)
                                         : entries_from_folder(dir, g);
  std::vector<SonarFrame> frames(entries.size());
  std::size_t rows = g.range_bins, cols = g.beams;
  const std::string yaml = (dir / kSonarYaml).string();
  const std::string size_origin = g.range_bins == 0 && g.beams == 0 ? "like the first image"
                                  : g.range_bins == 0 || g.beams == 0
                                      ? "from " + yaml + " and the first image"
                                      : "from " + yaml;
  std::vector<float> bearings, ranges;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Entry& e = entries[k];
    SonarFrame& f = frames[k];
    f.ping.intensity = load_image(e.image, e.name, e.where);
    const auto h = static_cast<std::size_t>(f.ping.intensity.rows());
    const auto w = static_cast<std::size_t>(f.ping.intensity.cols());
    if (rows == 0) rows = h;
    if (cols == 0) cols = w;
    if (h != rows || w != cols) {
      throw InputError(e.where + ": image " + detail::quoted(e.name) + " is " + std::to_string(h) +
                       " x " + std::to_string(w) + " (range bins x beams), expected " +
                       std::to_string(rows) + " x " + std::to_string(cols) + " " + size_origin);
    }
    if (rows < 2 || cols < 2) {
      throw InputError(e.where + ": image " + detail::quoted(e.name) + " is " + std::to_string(h) +
                       " x " + std::to_string(w) +
                       " (range bins x beams); expected at least 2 range bins and 2 beams");
    }
    if (bearings.empty()) {
      if (!g.bearings_deg.empty() && g.bearings_deg.size() != cols) {
        throw InputError::at_line(yaml, geometry.bearings_line, 0,
                                  "bearings_deg lists " + std::to_string(g.bearings_deg.size()) +
                                      " bearings, but image " + detail::quoted(e.name) + " has " +
                                      std::to_string(cols) + " beams; expected one per beam");
      }
      bearings = grid_bearings(g, cols);
      ranges = grid_ranges(g, rows);
      // Bin centres are kept as float: a window too narrow for its bins collapses them.
      for (std::size_t i = 0; i < ranges.size(); ++i) {
        if (!(ranges[i] > (i == 0 ? 0.0f : ranges[i - 1]))) {
          const std::string message =
              "ranges " + detail::to_text(g.min_range_m) + " .. " + detail::to_text(g.max_range_m) +
              " m over " + std::to_string(rows) +
              " range bins give bin centres that do not increase as 32-bit floats (bin " +
              std::to_string(i) + "); expected a wider range window";
          if (geometry.range_line == 0) throw InputError(e.where + ": " + message);
          throw InputError::at_line(yaml, geometry.range_line, 0, message);
        }
      }
    }
    f.ping.bearings_rad = bearings;
    f.ping.ranges_m = ranges;
    f.ping.stamp_s = e.stamp_s;
    f.ping.index = k;
    f.ping.sound_speed_mps = g.sound_speed_mps;
    f.ping.frequency_hz = g.frequency_hz;
    if (e.has_pose) {
      f.has_navigation = true;
      f.nav_pose = geom::Pose::Identity();
      f.nav_pose.linear() = geom::from_euler_rpy(geom::deg2rad(e.pose[3]), geom::deg2rad(e.pose[4]),
                                                 geom::deg2rad(e.pose[5]));
      f.nav_pose.translation() = Eigen::Vector3d(e.pose[0], e.pose[1], e.pose[2]);
    }
    f.labelled = e.labelled;
    f.informative = e.informative;
  }
  return frames;
}

// --- writing -------------------------------------------------------------------------------

namespace {

// The geometry of the first frame, and a check that every frame lies on it.
SonarImageGeometry frame_geometry(const std::vector<SonarFrame>& frames, const std::string& dir) {
  const SonarPing& p = frames[0].ping;
  const auto fail = [&dir](std::size_t k, const std::string& message) {
    return InputError::in_file(dir, "frame " + std::to_string(k) + ": " + message);
  };
  SonarImageGeometry g;
  g.beams = p.beams();
  g.range_bins = p.range_bins();
  if (!p.consistent()) throw fail(0, "bearings/ranges do not match the image size");
  if (g.beams < 2 || g.range_bins < 2) {
    throw fail(0, "image of " + std::to_string(g.range_bins) + " x " + std::to_string(g.beams) +
                      "; expected at least 2 range bins and 2 beams");
  }
  const double db = (static_cast<double>(p.bearings_rad.back()) - p.bearings_rad.front()) /
                    static_cast<double>(g.beams - 1);
  const double dr = (static_cast<double>(p.ranges_m.back()) - p.ranges_m.front()) /
                    static_cast<double>(g.range_bins - 1);
  if (!(db > 0.0 && dr > 0.0)) {
    throw fail(0, "bearings and ranges must increase along the image");
  }
  g.field_of_view_deg = geom::rad2deg(db * static_cast<double>(g.beams));
  g.min_range_m = p.ranges_m.front() - 0.5 * dr;
  g.max_range_m = p.ranges_m.back() + 0.5 * dr;
  if (g.min_range_m < -1e-6 * dr) {
    throw fail(0, "the first range bin's near edge would be at " + detail::to_text(g.min_range_m) +
                      " m; expected >= 0");
  }
  g.min_range_m = std::max(g.min_range_m, 0.0);
  g.sound_speed_mps = p.sound_speed_mps;
  g.frequency_hz = p.frequency_hz;
  // Bearings off the even spread (an Oculus table is spaced evenly in their sine) are kept as a
  // table; within a thousandth of a beam of it they are the spread, as simulated frames are.
  std::vector<float> b = grid_bearings(g, g.beams);
  for (std::size_t j = 0; j < g.beams; ++j) {
    if (std::abs(static_cast<double>(p.bearings_rad[j]) - b[j]) > 1e-3 * db) {
      for (std::size_t c = 0; c < g.beams; ++c) {
        if (c > 0 && !(p.bearings_rad[c] > p.bearings_rad[c - 1])) {
          throw fail(0, "bearings must increase along the image (beam " + std::to_string(c) + ")");
        }
        g.bearings_deg.push_back(geom::rad2deg(static_cast<double>(p.bearings_rad[c])));
      }
      b = p.bearings_rad;
      break;
    }
  }
  // Half the spacing to the nearer neighbour: how far a later frame's beam may lie from frame 0's.
  const auto half_gap = [&b](std::size_t j) {
    double gap = std::numeric_limits<double>::infinity();
    if (j > 0) gap = std::min(gap, static_cast<double>(b[j]) - b[j - 1]);
    if (j + 1 < b.size()) gap = std::min(gap, static_cast<double>(b[j + 1]) - b[j]);
    return 0.5 * gap;
  };
  const std::vector<float> r = grid_ranges(g, g.range_bins);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const SonarPing& q = frames[k].ping;
    if (!q.consistent()) throw fail(k, "bearings/ranges do not match the image size");
    if (q.beams() != g.beams || q.range_bins() != g.range_bins) {
      throw fail(k, "image of " + std::to_string(q.range_bins()) + " x " +
                        std::to_string(q.beams()) + " differs from frame 0's " +
                        std::to_string(g.range_bins) + " x " + std::to_string(g.beams));
    }
    for (std::size_t j = 0; j < g.beams; ++j) {
      if (!(std::abs(static_cast<double>(q.bearings_rad[j]) - b[j]) <= half_gap(j))) {
        throw fail(k, "beam " + std::to_string(j) +
                          " is off the bearing grid of frame 0; an image log stores one grid");
      }
    }
    for (std::size_t i = 0; i < g.range_bins; ++i) {
      if (!(std::abs(q.ranges_m[i] - r[i]) <= 0.5 * dr)) {
        throw fail(k, "range bin " + std::to_string(i) +
                          " is off the even range grid of frame 0; an image log stores one grid");
      }
    }
  }
  return g;
}

std::string encode_png(const SonarPing& p, std::size_t k, const std::string& dir) {
  cv::Mat gray(static_cast<int>(p.range_bins()), static_cast<int>(p.beams()), CV_8UC1);
  for (int i = 0; i < gray.rows; ++i) {
    auto* row = gray.ptr<std::uint8_t>(i);
    for (int j = 0; j < gray.cols; ++j) {
      const float x = p.intensity(i, j);
      const float v = std::round(x);
      if (!(v >= 0.0f && v <= 255.0f)) {
        std::string text;
        detail::append_shortest(text, x);
        throw InputError::in_file(dir, "frame " + std::to_string(k) + ": intensity " + text +
                                           " at bin " + std::to_string(i) + ", beam " +
                                           std::to_string(j) +
                                           " cannot be stored; expected 0..255");
      }
      row[j] = static_cast<std::uint8_t>(v);
    }
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", gray, png);
  return std::string(png.begin(), png.end());
}

// A folder being assembled: removed unless committed.
struct PartialFolder {
  std::filesystem::path path;
  bool committed = false;
  ~PartialFolder() {
    if (!committed) {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  }
};

std::string frame_name(std::size_t k) {
  std::string digits = std::to_string(k);
  if (digits.size() < 6) digits.insert(0, 6 - digits.size(), '0');
  return "frame_" + digits + ".png";
}

}  // namespace

void write_sonar_image_log(const std::filesystem::path& dir, const std::vector<SonarFrame>& frames,
                           const SonarImageLogWriteOptions& options) {
  const std::string where = dir.string();
  std::error_code ec;
  const bool exists = std::filesystem::exists(dir, ec);
  if (exists && !std::filesystem::is_directory(dir, ec)) {
    throw InputError::in_file(where, "exists and is not a folder; expected a folder to write to");
  }
  if (exists && !std::filesystem::is_empty(dir, ec) && !options.overwrite) {
    throw InputError::in_file(where,
                              "folder exists and is not empty; refusing to replace it "
                              "(set overwrite to replace it)");
  }
  if (frames.empty()) throw InputError::in_file(where, "no frames; expected at least one");
  const SonarImageGeometry g = frame_geometry(frames, where);
  const bool pose = frames[0].has_navigation, label = frames[0].labelled;
  std::vector<std::string> header = {"file", "stamp_s"};
  if (pose) header.insert(header.end(), kPoseColumns.begin(), kPoseColumns.end());
  if (label) header.push_back("informative");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const SonarFrame& f = frames[k];
    const auto fail = [&](const std::string& message) {
      return InputError::in_file(where, "frame " + std::to_string(k) + ": " + message);
    };
    if (f.has_navigation != pose || f.labelled != label) {
      throw fail(std::string(f.has_navigation != pose ? "navigation" : "a label") +
                 " on some frames only; frames.csv has one set of columns for all");
    }
    if (!std::isfinite(f.ping.stamp_s) ||
        (k > 0 && !(f.ping.stamp_s > frames[k - 1].ping.stamp_s))) {
      throw fail("stamp " + detail::to_text(f.ping.stamp_s) +
                 " s; expected finite, strictly increasing stamps");
    }
    std::vector<std::string> row = {frame_name(k), detail::to_text(f.ping.stamp_s)};
    if (pose) {
      const Eigen::Vector3d t = f.nav_pose.translation();
      const Eigen::Vector3d rpy = geom::euler_rpy(f.nav_pose.linear());
      for (int a = 0; a < 3; ++a) row.push_back(detail::to_text(t[a]));
      // Angles with 12 significant digits: reading back and writing again gives the same text
      // (the shortest form would pick up the last-bit noise of deg -> rad -> R -> Euler).
      for (int a = 0; a < 3; ++a) {
        std::string text;
        detail::append_printf(text, "%.12g", geom::rad2deg(rpy[a]));
        row.push_back(text);
      }
      if (!t.allFinite() || !rpy.allFinite()) throw fail("navigation pose is not finite");
    }
    if (label) row.push_back(f.informative ? "1" : "0");
    rows.push_back(std::move(row));
  }
  // A folder of its own beside the log: one that is already there (somebody's, or another
  // writer's) is never entered or removed.
  if (dir.has_parent_path()) std::filesystem::create_directories(dir.parent_path(), ec);
  PartialFolder partial{create_partial(dir, true)};
  for (std::size_t k = 0; k < frames.size(); ++k) {
    write_file_atomic(partial.path / frame_name(k), encode_png(frames[k].ping, k, where));
  }
  write_csv(partial.path / kFramesCsv, header, rows);
  write_file_atomic(partial.path / kSonarYaml, geometry_yaml(g));
  if (exists) {
    std::filesystem::remove_all(dir, ec);
    if (ec) throw InputError::in_file(where, "cannot replace the folder: " + ec.message());
  }
  std::filesystem::rename(partial.path, dir, ec);
  if (ec)
    throw InputError::in_file(where, "cannot move the finished folder in place: " + ec.message());
  partial.committed = true;
}

}  // namespace sb::io
