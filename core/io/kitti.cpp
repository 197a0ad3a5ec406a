#include "core/io/kitti.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {
using detail::Line;
using detail::LineCursor;
using detail::Token;

// KITTI prints 6 to 9 significant digits, so the rotation blocks of real files are orthonormal to
// about 1e-6. A thousand times that still tells round-off from a block that is no rotation at all
// (zeros, a scaled identity, a projection matrix), which the SVD projection would otherwise turn
// into some rotation without a word.
constexpr double kRotationTolerance = 1e-3;

// Empty when the rotation block R of a row-major 3x4 matrix is a rotation up to the printed
// precision; else how it fails to be one, for the caller to put in its message.
std::string rotation_problem(const double* m) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = m[4 * r + c];
  }
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off <= kRotationTolerance)) {
    return "max |R^T R - I| = " + detail::to_text(off) + ", expected at most " +
           detail::to_text(kRotationTolerance);
  }
  const double det = R.determinant();
  if (!(det > 0.0)) {
    return "det(R) = " + detail::to_text(det) + " (a reflection), expected +1";
  }
  return {};
}

// The error about entry key of calib, at the entry's line when the calib was read from a file (a
// KittiCalib filled in code has no lines).
InputError calib_error(const KittiCalib& calib, const std::string& key,
                       const std::string& message) {
  const auto it = calib.lines.find(key);
  if (it == calib.lines.end()) {
    return InputError::in_file(calib.source, "'" + key + ":' " + message);
  }
  return InputError::at_line(calib.source, it->second, 0, "'" + key + ":' " + message);
}
}  // namespace

PointCloud read_kitti_scan(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  const std::size_t n = bytes.size() / kKittiPointBytes;
  if (bytes.size() % kKittiPointBytes != 0) {
    throw InputError::at_byte(
        file, n * kKittiPointBytes,
        "incomplete point record: " + std::to_string(bytes.size() - n * kKittiPointBytes) +
            " bytes left, expected 16 per point (float32 x, y, z, reflectance); file size " +
            std::to_string(bytes.size()) + " is not a multiple of 16");
  }
  PointCloud cloud;
  cloud.resize(n);
  const char* p = bytes.data();
  for (std::size_t i = 0; i < n; ++i, p += kKittiPointBytes) {
    cloud.xyz[i] = Eigen::Vector3f(detail::load_le<float>(p), detail::load_le<float>(p + 4),
                                   detail::load_le<float>(p + 8));
    cloud.intensity[i] = detail::load_le<float>(p + 12);
  }
  return cloud;
}

void write_kitti_scan(const std::filesystem::path& path, const PointCloud& cloud) {
  detail::require_consistent(cloud, path.string());
  std::string out;
  out.reserve(cloud.size() * kKittiPointBytes);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    detail::append_le(out, cloud.xyz[i].x());
    detail::append_le(out, cloud.xyz[i].y());
    detail::append_le(out, cloud.xyz[i].z());
    detail::append_le(out, cloud.intensity[i]);
  }
  write_file_atomic(path, out);
}

std::vector<geom::Pose> read_kitti_poses(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = read_file(path);
  std::vector<geom::Pose> poses;
  std::vector<Token> tokens;
  LineCursor lines(text);
  Line line;
  while (lines.next(line)) {
    if (detail::blank_or_comment(line.text)) continue;
    detail::split_whitespace(line.text, tokens);
    if (tokens.size() != 12 && tokens.size() != 13) {
      throw InputError::at_line(file, line.number, 1,
                                "expected 12 numbers (row-major 3x4 pose) or 13 (index or time, "
                                "then the pose), got " +
                                    std::to_string(tokens.size()));
    }
    const std::size_t first = tokens.size() - 12;
    if (first == 1) detail::double_at(file, line, tokens[0], "a frame index or time");
    double m[12];
    for (std::size_t k = 0; k < 12; ++k) {
      m[k] = detail::finite_double_at(file, line, tokens[first + k], "a finite pose entry");
    }
    const std::string problem = rotation_problem(m);
    if (!problem.empty()) {
      throw InputError::at_line(
          file, line.number, tokens[first].column,
          "the rotation block R (pose entries 1-3, 5-7, 9-11) is not a rotation: " + problem);
    }
    poses.push_back(geom::from_3x4(m));
  }
  return poses;
}

void write_kitti_poses(const std::filesystem::path& path, const std::vector<geom::Pose>& poses) {
  std::string out;
  out.reserve(poses.size() * 12 * 17);
  for (const auto& T : poses) {
    double m[12];
    geom::to_3x4(T, m);
    for (int k = 0; k < 12; ++k) {
      if (k > 0) out += ' ';
      detail::append_printf(out, "%.9e", m[k]);
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

namespace {

// Times with the line each came from, for error messages about their order.
std::vector<double> read_times(const std::string& file, std::vector<std::size_t>* line_numbers) {
  const std::string text = read_file(file);
  std::vector<double> times;
  std::vector<Token> tokens;
  LineCursor lines(text);
  Line line;
  while (lines.next(line)) {
    if (detail::blank_or_comment(line.text)) continue;
    detail::split_whitespace(line.text, tokens);
    if (tokens.size() != 1 && tokens.size() != 2) {
      throw InputError::at_line(file, line.number, 1,
                                "expected one number (time in seconds) or two (index, time), got " +
                                    std::to_string(tokens.size()) + " fields");
    }
    if (tokens.size() == 2) detail::double_at(file, line, tokens[0], "a frame index");
    times.push_back(
        detail::finite_double_at(file, line, tokens.back(), "a finite time in seconds"));
    if (line_numbers) line_numbers->push_back(line.number);
  }
  return times;
}

}  // namespace

std::vector<double> read_kitti_times(const std::filesystem::path& path) {
  return read_times(path.string(), nullptr);
}

void write_kitti_times(const std::filesystem::path& path, const std::vector<double>& times_s) {
  std::string out;
  for (double t : times_s) {
    detail::append_shortest(out, t);
    out += '\n';
  }
  write_file_atomic(path, out);
}

geom::Pose KittiCalib::pose(const std::string& key) const {
  const auto it = entries.find(key);
  if (it == entries.end()) {
    throw InputError::in_file(source, "no '" + key + ":' line");
  }
  if (it->second.size() != 12) {
    throw InputError::in_file(source, "'" + key + ":' holds " + std::to_string(it->second.size()) +
                                          " numbers, expected 12 (row-major 3x4)");
  }
  const std::string problem = rotation_problem(it->second.data());
  if (!problem.empty()) {
    throw calib_error(*this, key,
                      "is not a rigid transform [R | t]: R is not a rotation: " + problem);
  }
  return geom::from_3x4(it->second.data());
}

geom::Pose KittiCalib::velo_to_cam() const {
  if (entries.count("Tr")) return pose("Tr");
  if (entries.count("Tr_velo_to_cam")) return pose("Tr_velo_to_cam");
  const auto r = entries.find("R");
  const auto t = entries.find("T");
  if (r != entries.end() && t != entries.end() && r->second.size() == 9 && t->second.size() == 3) {
    const auto& R = r->second;
    const auto& T = t->second;
    const double m[12] = {R[0], R[1], R[2], T[0], R[3], R[4], R[5], T[1], R[6], R[7], R[8], T[2]};
    const std::string problem = rotation_problem(m);
    if (!problem.empty()) throw calib_error(*this, "R", "is not a rotation: " + problem);
    return geom::from_3x4(m);
  }
  throw InputError::in_file(source,
                            "no Velodyne-to-camera transform: expected a 'Tr:' line (12 numbers), "
                            "'Tr_velo_to_cam:', or 'R:' (9) and 'T:' (3)");
}

KittiCalib read_kitti_calib(const std::filesystem::path& path) {
  KittiCalib calib;
  calib.source = path.string();
  const std::string& file = calib.source;
  const std::string text = read_file(path);
  std::vector<Token> tokens;
  LineCursor lines(text);
  Line line;
  while (lines.next(line)) {
    if (detail::blank_or_comment(line.text)) continue;
    const std::size_t colon = line.text.find(':');
    if (colon != std::string_view::npos)
      detail::split_whitespace(line.text.substr(0, colon), tokens);
    if (colon == std::string_view::npos || tokens.size() != 1) {
      throw InputError::at_line(file, line.number, 1,
                                "expected 'Key: numbers', got " + detail::quoted(line.text));
    }
    const std::string key(tokens[0].text);
    if (key == "calib_time") continue;  // a date in KITTI's raw calib files, not numbers
    detail::split_whitespace(line.text.substr(colon + 1), tokens);
    for (auto& t : tokens) t.column += colon + 1;
    std::vector<double> values;
    values.reserve(tokens.size());
    for (const auto& t : tokens) {
      const double v = detail::double_at(file, line, t, "a number");
      if (!std::isfinite(v)) {
        throw InputError::at_line(file, line.number, t.column,
                                  "expected a finite number, got " + detail::quoted(t.text));
      }
      values.push_back(v);
    }
    calib.entries[key] = std::move(values);
    calib.lines[key] = line.number;
  }
  return calib;
}

Trajectory read_kitti_trajectory(const std::filesystem::path& poses_path,
                                 const std::filesystem::path& times_path) {
  Trajectory traj;
  traj.poses = read_kitti_poses(poses_path);
  // The files print 7 significant digits, so their rotations are orthonormal to about 1e-7 only;
  // a trajectory holds rigid transforms, and composing them would otherwise show that rounding
  // as rotation error (about 0.003 deg/100 m on sequence 07).
  for (auto& p : traj.poses) p.linear() = geom::orthonormalize(p.linear());
  if (times_path.empty()) {
    traj.stamps_s.resize(traj.poses.size());
    for (std::size_t i = 0; i < traj.poses.size(); ++i) traj.stamps_s[i] = 0.1 * i;
    return traj;
  }
  const std::string times_file = times_path.string();
  std::vector<std::size_t> line_numbers;
  traj.stamps_s = read_times(times_file, &line_numbers);
  if (traj.stamps_s.size() != traj.poses.size()) {
    throw InputError::in_file(times_file, "holds " + std::to_string(traj.stamps_s.size()) +
                                              " times, expected one per pose of " +
                                              poses_path.string() + " (" +
                                              std::to_string(traj.poses.size()) + ")");
  }
  for (std::size_t i = 1; i < traj.stamps_s.size(); ++i) {
    if (!(traj.stamps_s[i] > traj.stamps_s[i - 1])) {
      throw InputError::at_line(
          times_file, line_numbers[i], 0,
          "time " + detail::to_text(traj.stamps_s[i]) + " s is not after the previous " +
              detail::to_text(traj.stamps_s[i - 1]) + " s; expected strictly increasing times");
    }
  }
  return traj;
}

}  // namespace sb::io
