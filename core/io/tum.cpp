#include "core/io/tum.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

Trajectory read_tum(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = read_file(path);
  Trajectory traj;
  std::vector<detail::Token> tokens;
  detail::LineCursor lines(text);
  detail::Line line;
  static const char* const kWhat[8] = {"a finite time in seconds",
                                       "a finite tx",
                                       "a finite ty",
                                       "a finite tz",
                                       "a finite qx",
                                       "a finite qy",
                                       "a finite qz",
                                       "a finite qw"};
  std::size_t previous_line = 0;
  std::string previous_text;
  while (lines.next(line)) {
    if (detail::blank_or_comment(line.text)) continue;
    // A comma-separated line is another format: a EuRoC/ASL ground-truth CSV holds the same
    // numbers with the scalar of the quaternion first and the time in nanoseconds, and an 8-field
    // CSV cannot tell which order it is in, so it is not read as TUM.
    if (const std::size_t comma = line.text.find(','); comma != std::string_view::npos) {
      throw InputError::at_line(
          file, line.number, comma + 1,
          "fields separated by ','; expected TUM's 8 numbers separated by spaces (t tx ty tz qx "
          "qy qz qw, t in seconds). A EuRoC/ASL CSV (#timestamp [ns], p_RS_R_x, ..., q_RS_w, "
          "q_RS_x, ...) is not TUM: its quaternion starts with w and its times are nanoseconds; "
          "convert it to t tx ty tz qx qy qz qw in seconds");
    }
    detail::split_whitespace(line.text, tokens);
    if (tokens.size() != 8) {
      throw InputError::at_line(
          file, line.number, 1,
          "expected 8 numbers (t tx ty tz qx qy qz qw), got " + std::to_string(tokens.size()));
    }
    double v[8];
    for (int k = 0; k < 8; ++k) v[k] = detail::finite_double_at(file, line, tokens[k], kWhat[k]);
    // Associating by stamp and interpolating need time order; a stamp that goes back (or repeats)
    // is a merged or mis-sorted file, refused here where its line is still known. Strict, as the
    // KITTI times are.
    // The times are named as the file writes them: two that differ in text but not as doubles
    // (19-digit nanosecond counts 100 ns apart) would otherwise print as one number.
    if (!traj.stamps_s.empty() && !(v[0] > traj.stamps_s.back())) {
      const std::string text(tokens[0].text);
      const std::string same = v[0] == traj.stamps_s.back() && text != previous_text
                                   ? "; as doubles (about 16 significant digits) both are " +
                                         detail::to_text(v[0]) +
                                         ": nanosecond stamps? TUM times are seconds"
                                   : "";
      throw InputError::at_line(file, line.number, tokens[0].column,
                                "time " + text + " s is not after the previous " + previous_text +
                                    " s (line " + std::to_string(previous_line) +
                                    "); expected strictly increasing times" + same);
    }
    previous_line = line.number;
    previous_text = std::string(tokens[0].text);
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // Eigen's constructor takes w first
    const double norm = q.norm();
    if (!(norm >= 0.9 && norm <= 1.1)) {
      throw InputError::at_line(file, line.number, tokens[4].column,
                                "quaternion (qx qy qz qw) has norm " + detail::to_text(norm) +
                                    ", expected a unit quaternion (norm within 0.9..1.1); are "
                                    "the columns in TUM order, scalar last?");
    }
    q.coeffs() /= norm;
    geom::Pose pose = geom::Pose::Identity();
    pose.linear() = q.toRotationMatrix();
    pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    traj.push_back(v[0], pose);
  }
  return traj;
}

void write_tum(const std::filesystem::path& path, const Trajectory& trajectory) {
  const std::string file = path.string();
  if (trajectory.stamps_s.size() != trajectory.poses.size()) {
    throw InputError::in_file(file, "trajectory has " + std::to_string(trajectory.stamps_s.size()) +
                                        " stamps and " + std::to_string(trajectory.poses.size()) +
                                        " poses; expected one stamp per pose");
  }
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const geom::Pose& T = trajectory.poses[i];
    detail::append_shortest(out, trajectory.stamps_s[i]);
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      detail::append_shortest(out, T.translation()[k]);
    }
    const Eigen::Quaterniond q(T.linear());
    const double c[4] = {q.x(), q.y(), q.z(), q.w()};
    for (double v : c) {
      out += ' ';
      detail::append_shortest(out, v);
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

}  // namespace sb::io
