#include "core/io/sonar_annotations.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/geometry/sonar_polar.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/report/format.hpp"

namespace sb::io {

std::vector<SonarAnnotation> read_sonar_annotations(const std::filesystem::path& path,
                                                    const std::vector<SonarFrame>& frames) {
  const CsvTable t = read_csv(path);
  const std::size_t c_frame = t.column("frame"), c_feature = t.column("feature"),
                    c_beam = t.column("beam"), c_bin = t.column("bin");
  std::size_t c_seconds = t.header.size();
  for (std::size_t c = 0; c < t.header.size(); ++c)
    if (t.header[c] == "seconds") c_seconds = c;
  std::map<std::size_t, SonarAnnotation> by_frame;
  std::map<std::size_t, std::set<int>> seen;
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    const std::size_t line = t.row_lines[r];
    auto finite = [&](std::size_t c) {
      const double v = t.number(r, c);
      if (!std::isfinite(v)) {
        throw InputError::at_line(t.source, line, c + 1,
                                  "'" + t.header[c] + "' is " + t.rows[r][c] +
                                      "; expected a "
                                      "finite number");
      }
      return v;
    };
    const double frame_v = finite(c_frame), feature_v = finite(c_feature);
    if (frame_v < 0 || frame_v != std::floor(frame_v) ||
        frame_v >= static_cast<double>(frames.size())) {
      throw InputError::at_line(t.source, line, c_frame + 1,
                                "frame " + t.rows[r][c_frame] + " is not a frame of the log (" +
                                    std::to_string(frames.size()) + " frames, 0-based)");
    }
    constexpr double kMaxFeature = std::numeric_limits<int>::max();
    if (feature_v < 0 || feature_v != std::floor(feature_v) || feature_v > kMaxFeature) {
      throw InputError::at_line(t.source, line, c_feature + 1,
                                "feature " + t.rows[r][c_feature] +
                                    "; expected a landmark id, an integer in 0..2147483647");
    }
    const auto k = static_cast<std::size_t>(frame_v);
    const int feature = static_cast<int>(feature_v);
    const SonarPing& ping = frames[k].ping;
    const double beam = finite(c_beam), bin = finite(c_bin);
    if (!geom::in_image(ping, beam, bin)) {
      throw InputError::at_line(t.source, line, c_beam + 1,
                                "click (beam " + t.rows[r][c_beam] + ", bin " + t.rows[r][c_bin] +
                                    ") lies outside frame " + std::to_string(k) + "'s image of " +
                                    std::to_string(ping.beams()) + " beams x " +
                                    std::to_string(ping.range_bins()) + " bins (beam in [-0.5, " +
                                    std::to_string(ping.beams()) + " - 0.5], bin likewise)");
    }
    if (!seen[k].insert(feature).second) {
      throw InputError::at_line(
          t.source, line, c_feature + 1,
          "feature " + std::to_string(feature) + " is clicked twice in frame " + std::to_string(k));
    }
    SonarAnnotation& a = by_frame[k];
    a.frame = k;
    if (c_seconds < t.header.size() && a.clicks.empty()) a.duration_s = finite(c_seconds);
    SonarClick c;
    c.feature = feature;
    c.beam = beam;
    c.bin = bin;
    c.bearing_rad = geom::bearing_of_beam(ping, beam);
    c.range_m = geom::range_of_bin(ping, bin);
    a.clicks.push_back(c);
  }
  std::vector<SonarAnnotation> out;
  for (auto& [k, a] : by_frame) out.push_back(std::move(a));
  return out;
}

void write_sonar_annotations(const std::filesystem::path& path,
                             const std::vector<SonarAnnotation>& annotations) {
  std::ostringstream out;
  out << "frame,feature,beam,bin,seconds\n";
  auto num = [](double v) { return report::format_number(v, report::NumberFormat::kGeneral, 17); };
  for (const auto& a : annotations)
    for (const auto& c : a.clicks)
      out << a.frame << ',' << c.feature << ',' << num(c.beam) << ',' << num(c.bin) << ','
          << num(a.duration_s) << '\n';
  write_file_atomic(path, out.str());
}

}  // namespace sb::io
