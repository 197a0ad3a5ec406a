#include "core/io/arm_log.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string_view>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/io/parse_util.hpp"
#include "core/types/arm_configuration.hpp"

namespace sb::io {

namespace {

constexpr const char* kColumnForms =
    "time_s, configuration, command_psi_<i>, pressure_psi_<i>, curvature_per_m_<s>, "
    "markers_per_plate, marker_<m>_x_m, marker_<m>_y_m, marker_<m>_z_m, marker_<m>_visible";

// What a column holds; the indexed kinds carry an actuator, segment or marker index.
enum class Kind { time, configuration, markers_per_plate, command, pressure, curvature, marker };

struct Role {
  Kind kind = Kind::time;
  std::size_t index = 0;  // actuator, segment or marker
  int axis = 0;           // marker columns: 0 x, 1 y, 2 z, 3 visible
};

// Canonical decimal index: digits only, no leading zero (so each column has one spelling).
bool parse_index(std::string_view s, std::size_t& out) {
  if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string_view::npos) {
    return false;
  }
  if (s.size() > 1 && s[0] == '0') return false;
  std::uint64_t v = 0;
  if (!detail::parse_uint64(s, v)) return false;
  out = static_cast<std::size_t>(v);
  return true;
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

std::optional<Role> classify(std::string_view name) {
  if (name == "time_s") return Role{Kind::time, 0, 0};
  if (name == "configuration") return Role{Kind::configuration, 0, 0};
  if (name == "markers_per_plate") return Role{Kind::markers_per_plate, 0, 0};
  const std::pair<std::string_view, Kind> indexed[] = {{"command_psi_", Kind::command},
                                                       {"pressure_psi_", Kind::pressure},
                                                       {"curvature_per_m_", Kind::curvature}};
  for (const auto& [prefix, kind] : indexed) {
    std::size_t i = 0;
    if (starts_with(name, prefix) && parse_index(name.substr(prefix.size()), i)) {
      return Role{kind, i, 0};
    }
  }
  if (starts_with(name, "marker_")) {
    const std::string_view rest = name.substr(7);
    const std::size_t sep = rest.find('_');
    std::size_t m = 0;
    if (sep == std::string_view::npos || !parse_index(rest.substr(0, sep), m)) return std::nullopt;
    const std::string_view axis = rest.substr(sep + 1);
    const std::string_view axes[] = {"x_m", "y_m", "z_m", "visible"};
    for (int a = 0; a < 4; ++a) {
      if (axis == axes[a]) return Role{Kind::marker, m, a};
    }
  }
  return std::nullopt;
}

const char* const kAxisSuffix[4] = {"_x_m", "_y_m", "_z_m", "_visible"};

std::string column_name(Kind kind, std::size_t index, int axis = 0) {
  switch (kind) {
    case Kind::time:
      return "time_s";
    case Kind::configuration:
      return "configuration";
    case Kind::markers_per_plate:
      return "markers_per_plate";
    case Kind::command:
      return "command_psi_" + std::to_string(index);
    case Kind::pressure:
      return "pressure_psi_" + std::to_string(index);
    case Kind::curvature:
      return "curvature_per_m_" + std::to_string(index);
    case Kind::marker:
      return "marker_" + std::to_string(index) + kAxisSuffix[axis];
  }
  return {};
}

// Where each quantity sits in the table (column indices).
struct Layout {
  std::size_t time = 0;
  std::size_t configuration = 0;
  std::optional<std::size_t> markers_per_plate;
  std::vector<std::size_t> command, pressure, curvature;
  std::vector<std::array<std::size_t, 4>> marker;  // x, y, z, visible
};

class LogReader {
 public:
  explicit LogReader(CsvTable table) : t_(std::move(table)) {}

  ArmLog read() {
    const std::map<std::string, std::size_t> roles = index_header();
    if (t_.rows.empty()) {
      throw InputError::at_line(t_.source, t_.header_line, 0,
                                "the header is followed by no data rows; an arm log holds at "
                                "least one sample");
    }
    layout_.time = t_.column("time_s");
    layout_.configuration = t_.column("configuration");
    const std::string& name = t_.rows[0][layout_.configuration];
    std::size_t segments = 0;
    std::string why;
    if (name == kUnknownArmConfiguration) {
      // An arm not yet identified: its curvature columns give the number of segments.
      for (const Role& r : roles_)
        if (r.kind == Kind::curvature) segments = std::max(segments, r.index + 1);
      if (segments == 0) {
        throw InputError::at_line(t_.source, t_.header_line, 0,
                                  "missing column 'curvature_per_m_0': the configuration is "
                                  "'unknown' (line " +
                                      std::to_string(t_.row_lines[0]) +
                                      "), so the curvature columns give the segments");
      }
      why = "the curvature columns of the unknown configuration (line " +
            std::to_string(t_.row_lines[0]) + ") give " + std::to_string(segments) + " segments";
    } else {
      const ArmConfiguration config =
          parse_arm_configuration(name, where(0, layout_.configuration));
      segments = static_cast<std::size_t>(config.segment_count());
      why = "configuration " + name + " (line " + std::to_string(t_.row_lines[0]) + ") has " +
            std::to_string(segments) + " segments";
    }
    layout_.command = family(Kind::command, 2 * segments, "actuators", why);
    layout_.pressure = family(Kind::pressure, 2 * segments, "actuators", why);
    layout_.curvature = family(Kind::curvature, segments, "segments", why);
    marker_layout(roles);

    ArmLog log;
    log.configuration = name;
    log.segment_count = static_cast<int>(segments);
    log.samples.resize(t_.rows.size());
    for (std::size_t r = 0; r < t_.rows.size(); ++r) read_row(r, log);
    log.markers_per_plate = markers_per_plate_;
    log.sample_lines = t_.row_lines;
    return log;
  }

 private:
  std::string header_field(std::size_t col) const {
    return "field " + std::to_string(col + 1) + " ('" + t_.header[col] + "')";
  }

  std::string where(std::size_t row, std::size_t col) const {
    return t_.source + ":" + std::to_string(t_.row_lines[row]) + ":" + std::to_string(col + 1);
  }

  InputError field_error(std::size_t row, std::size_t col, const std::string& message) const {
    return InputError::at_line(t_.source, t_.row_lines[row], col + 1,
                               header_field(col) + ": " + message);
  }

  // Checks every header name; returns name -> column.
  std::map<std::string, std::size_t> index_header() {
    if (t_.header.empty()) {
      throw InputError::in_file(t_.source, "empty; expected a header row naming the columns " +
                                               std::string(kColumnForms));
    }
    std::map<std::string, std::size_t> seen;
    for (std::size_t c = 0; c < t_.header.size(); ++c) {
      const std::string& h = t_.header[c];
      const auto role = classify(h);
      if (!role) {
        // A header of one field that holds ';' or a tab: another delimiter, not unknown names.
        const std::size_t other = t_.header.size() == 1 ? h.find_first_of(";\t") : h.npos;
        const std::string delimiter = other == h.npos ? "" : (h[other] == ';' ? "';'" : "tabs");
        throw InputError::at_line(
            t_.source, t_.header_line, c + 1,
            "unknown column " + detail::quoted(h) + "; expected " + kColumnForms +
                (delimiter.empty() ? ""
                                   : ": the header is one field whose names are separated by " +
                                         delimiter + "; separate the fields with ','"));
      }
      const auto [it, fresh] = seen.emplace(h, c);
      if (!fresh) {
        throw InputError::at_line(t_.source, t_.header_line, c + 1,
                                  "column " + detail::quoted(h) + " appears twice (fields " +
                                      std::to_string(it->second + 1) + " and " +
                                      std::to_string(c + 1) + ")");
      }
      roles_.push_back(*role);
    }
    for (const char* required : {"time_s", "configuration"}) {
      if (!seen.count(required)) {
        throw InputError::at_line(t_.source, t_.header_line, 0,
                                  std::string("missing column '") + required + "'");
      }
    }
    return seen;
  }

  // Columns of one indexed kind: exactly 0 .. count-1.
  std::vector<std::size_t> family(Kind kind, std::size_t count, const char* noun,
                                  const std::string& why) const {
    std::vector<std::size_t> cols(count, std::numeric_limits<std::size_t>::max());
    for (std::size_t c = 0; c < roles_.size(); ++c) {
      if (roles_[c].kind != kind) continue;
      if (roles_[c].index >= count) {
        throw InputError::at_line(t_.source, t_.header_line, c + 1,
                                  "column " + detail::quoted(t_.header[c]) + " is beyond the " +
                                      std::to_string(count) + " " + noun + " (0.." +
                                      std::to_string(count - 1) + ") of the log: " + why);
      }
      cols[roles_[c].index] = c;
    }
    for (std::size_t i = 0; i < count; ++i) {
      if (cols[i] == std::numeric_limits<std::size_t>::max()) {
        throw InputError::at_line(t_.source, t_.header_line, 0,
                                  "missing column '" + column_name(kind, i) + "': " + why +
                                      ", so " + std::to_string(count) + " " + noun);
      }
    }
    return cols;
  }

  void marker_layout(const std::map<std::string, std::size_t>& roles) {
    std::size_t count = 0;
    bool any = false;
    for (const Role& r : roles_) {
      if (r.kind == Kind::marker) {
        any = true;
        count = std::max(count, r.index + 1);
      }
    }
    const auto mpp = roles.find("markers_per_plate");
    if (mpp != roles.end()) layout_.markers_per_plate = mpp->second;
    if (!any && !layout_.markers_per_plate) return;
    if (!any) {
      throw InputError::at_line(t_.source, t_.header_line, *layout_.markers_per_plate + 1,
                                "column 'markers_per_plate' without marker columns; expected "
                                "marker_<m>_x_m, _y_m, _z_m and _visible for every marker");
    }
    if (!layout_.markers_per_plate) {
      throw InputError::at_line(t_.source, t_.header_line, 0,
                                "missing column 'markers_per_plate': the log has marker columns");
    }
    layout_.marker.assign(count, {});
    for (std::size_t m = 0; m < count; ++m) {
      for (int a = 0; a < 4; ++a) {
        const std::string name = column_name(Kind::marker, m, a);
        const auto it = roles.find(name);
        if (it == roles.end()) {
          throw InputError::at_line(t_.source, t_.header_line, 0,
                                    "missing column '" + name + "': the log has markers 0.." +
                                        std::to_string(count - 1) +
                                        " and each needs _x_m, _y_m, _z_m and _visible");
        }
        layout_.marker[m][static_cast<std::size_t>(a)] = it->second;
      }
    }
  }

  // A dropout's position field that holds no position: empty, or NaN as MATLAB and NumPy write
  // it (any case). Infinities and text are still errors.
  static bool no_position(const std::string& f) {
    if (f.empty()) return true;
    if (f.size() != 3) return false;
    std::string lower(f);
    for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return lower == "nan";
  }

  double finite(std::size_t row, std::size_t col) const {
    const std::string& f = t_.rows[row][col];
    double v = 0.0;
    if (!detail::parse_double(f, v) || !std::isfinite(v)) {
      throw field_error(row, col, "expected a finite number, got " + detail::quoted(f));
    }
    return v;
  }

  void read_row(std::size_t r, ArmLog& log) {
    const std::vector<std::string>& row = t_.rows[r];
    ArmSample& s = log.samples[r];
    s.configuration = row[layout_.configuration];
    if (s.configuration != log.configuration) {
      throw field_error(r, layout_.configuration,
                        detail::quoted(s.configuration) + " differs from " +
                            detail::quoted(log.configuration) + " on line " +
                            std::to_string(t_.row_lines[0]) +
                            "; an arm log holds one arm configuration");
    }
    s.stamp_s = finite(r, layout_.time);
    if (r > 0 && !(s.stamp_s > log.samples[r - 1].stamp_s)) {
      throw field_error(r, layout_.time,
                        "time " + detail::to_text(s.stamp_s) + " s is not after " +
                            detail::to_text(log.samples[r - 1].stamp_s) + " s on line " +
                            std::to_string(t_.row_lines[r - 1]) +
                            "; expected strictly increasing times");
    }
    const auto numbers = [&](const std::vector<std::size_t>& cols, std::vector<double>& out) {
      out.resize(cols.size());
      for (std::size_t i = 0; i < cols.size(); ++i) out[i] = finite(r, cols[i]);
    };
    numbers(layout_.command, s.command_psi);
    numbers(layout_.pressure, s.pressure_psi);
    numbers(layout_.curvature, s.curvature_per_m);
    if (layout_.markers_per_plate) read_markers(r, s);
  }

  void read_markers(std::size_t r, ArmSample& s) {
    const std::size_t mcol = *layout_.markers_per_plate;
    const std::string& f = t_.rows[r][mcol];
    std::int64_t mpp = 0;
    const std::size_t count = layout_.marker.size();
    if (!detail::parse_int64(f, mpp) || mpp < 1 || count % static_cast<std::size_t>(mpp) != 0) {
      throw field_error(r, mcol,
                        "expected an integer >= 1 that divides the " + std::to_string(count) +
                            " markers, got " + detail::quoted(f));
    }
    if (r == 0) {
      markers_per_plate_ = static_cast<int>(mpp);
    } else if (mpp != markers_per_plate_) {
      throw field_error(r, mcol,
                        std::to_string(mpp) + " differs from " +
                            std::to_string(markers_per_plate_) + " on line " +
                            std::to_string(t_.row_lines[0]) + "; expected the same every row");
    }
    s.markers_m.assign(count, Eigen::Vector3d::Zero());
    s.marker_visible.assign(count, false);
    for (std::size_t m = 0; m < count; ++m) {
      const auto& cols = layout_.marker[m];
      const std::string& v = t_.rows[r][cols[3]];
      if (v != "0" && v != "1") {
        throw field_error(r, cols[3], "expected 0 (dropout) or 1 (seen), got " + detail::quoted(v));
      }
      const bool visible = v == "1";
      s.marker_visible[m] = visible;
      for (int a = 0; a < 3; ++a) {
        const std::size_t c = cols[static_cast<std::size_t>(a)];
        s.markers_m[m][a] = (!visible && no_position(t_.rows[r][c]))
                                ? std::numeric_limits<double>::quiet_NaN()
                                : finite(r, c);
      }
    }
  }

  CsvTable t_;
  std::vector<Role> roles_;  // per column
  Layout layout_;
  int markers_per_plate_ = 0;
};

// --- writing ---------------------------------------------------------------------------------

void check_log(const std::string& file, const ArmLog& log) {
  const auto fail = [&](const std::string& why) { return InputError::in_file(file, why); };
  if (log.configuration == kUnknownArmConfiguration) {
    if (log.segment_count < 1) {
      throw fail("segment_count " + std::to_string(log.segment_count) +
                 " of a log of the unknown configuration; expected at least 1");
    }
  } else {
    const ArmConfiguration config = parse_arm_configuration(log.configuration, file);
    if (config.segment_count() != log.segment_count) {
      throw fail("segment_count " + std::to_string(log.segment_count) + " does not match " +
                 "configuration " + log.configuration + " (" +
                 std::to_string(config.segment_count()) + " segments)");
    }
  }
  if (log.markers_per_plate < 0) {
    throw fail("markers_per_plate " + std::to_string(log.markers_per_plate) +
               " is negative; expected 0 (no markers) or more");
  }
  if (log.samples.empty()) throw fail("the log has no samples; an arm log holds at least one");
  const std::size_t actuators = 2 * static_cast<std::size_t>(log.segment_count);
  const std::size_t markers = log.samples[0].markers_m.size();
  if (log.markers_per_plate == 0 && markers != 0) {
    throw fail("sample 0 has " + std::to_string(markers) +
               " markers but markers_per_plate is 0; set markers_per_plate");
  }
  if (log.markers_per_plate > 0 &&
      (markers == 0 || markers % static_cast<std::size_t>(log.markers_per_plate) != 0)) {
    throw fail("sample 0 has " + std::to_string(markers) + " markers, not a positive multiple " +
               "of markers_per_plate " + std::to_string(log.markers_per_plate));
  }
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const ArmSample& s = log.samples[k];
    const std::string which = "sample " + std::to_string(k);
    if (s.configuration != log.configuration) {
      throw fail(which + " has configuration " + detail::quoted(s.configuration) + ", the log " +
                 detail::quoted(log.configuration) +
                 "; every sample carries the log's configuration");
    }
    const auto sized = [&](std::size_t n, std::size_t expected, const char* what) {
      if (n != expected) {
        throw fail(which + " has " + std::to_string(n) + " " + what + ", expected " +
                   std::to_string(expected));
      }
    };
    sized(s.command_psi.size(), actuators, "command pressures");
    sized(s.pressure_psi.size(), actuators, "measured pressures");
    sized(s.curvature_per_m.size(), static_cast<std::size_t>(log.segment_count), "curvatures");
    sized(s.markers_m.size(), markers, "markers (as sample 0)");
    sized(s.marker_visible.size(), markers, "marker visibilities");
    const auto all_finite = [&](const std::vector<double>& v, const char* what) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v[i])) {
          throw fail(which + " " + what + " " + std::to_string(i) + " is " + detail::to_text(v[i]) +
                     "; expected a finite number");
        }
      }
    };
    all_finite(s.command_psi, "command pressure");
    all_finite(s.pressure_psi, "measured pressure");
    all_finite(s.curvature_per_m, "curvature");
    for (std::size_t m = 0; m < markers; ++m) {
      if (s.marker_visible[m] && !s.markers_m[m].allFinite()) {
        throw fail(which + " marker " + std::to_string(m) +
                   " is visible with a non-finite position; expected finite metres");
      }
    }
    if (!std::isfinite(s.stamp_s)) throw fail(which + " time is not finite");
    if (k > 0 && !(s.stamp_s > log.samples[k - 1].stamp_s)) {
      throw fail(which + " time " + detail::to_text(s.stamp_s) + " s is not after " +
                 detail::to_text(log.samples[k - 1].stamp_s) + " s of sample " +
                 std::to_string(k - 1) + "; expected strictly increasing times");
    }
  }
}

}  // namespace

ArmLog read_arm_log(const std::filesystem::path& path) { return LogReader(read_csv(path)).read(); }

void write_arm_log(const std::filesystem::path& path, const ArmLog& log) {
  const std::string file = path.string();
  check_log(file, log);
  const std::size_t segments = static_cast<std::size_t>(log.segment_count);
  const std::size_t markers = log.samples[0].markers_m.size();
  std::string out = "time_s,configuration";
  for (Kind kind : {Kind::command, Kind::pressure}) {
    for (std::size_t i = 0; i < 2 * segments; ++i) out += "," + column_name(kind, i);
  }
  for (std::size_t s = 0; s < segments; ++s) out += "," + column_name(Kind::curvature, s);
  if (markers > 0) {
    out += ",markers_per_plate";
    for (std::size_t m = 0; m < markers; ++m) {
      for (int a = 0; a < 4; ++a) out += "," + column_name(Kind::marker, m, a);
    }
  }
  out += '\n';
  const std::string mpp = std::to_string(log.markers_per_plate);
  const auto number = [&out](double v) {
    out += ',';
    detail::append_shortest(out, v);
  };
  for (const ArmSample& s : log.samples) {
    detail::append_shortest(out, s.stamp_s);
    out += ',';
    out += s.configuration;
    for (double v : s.command_psi) number(v);
    for (double v : s.pressure_psi) number(v);
    for (double v : s.curvature_per_m) number(v);
    if (markers > 0) {
      out += ',';
      out += mpp;
      for (std::size_t m = 0; m < markers; ++m) {
        const bool visible = s.marker_visible[m];
        const bool known = s.markers_m[m].allFinite();
        for (int a = 0; a < 3; ++a) {
          if (known) {
            number(s.markers_m[m][a]);
          } else {
            out += ',';  // a dropout without a position
          }
        }
        out += visible ? ",1" : ",0";
      }
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

}  // namespace sb::io
