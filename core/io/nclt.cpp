#include "core/io/nclt.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {

using detail::Line;
using detail::Token;

// Decodes n records starting at p into the first n points of cloud (already sized).
void decode_points(const char* p, std::size_t n, PointCloud& cloud) {
  for (std::size_t i = 0; i < n; ++i, p += kNcltPointBytes) {
    const auto metres = [](std::uint16_t v) {
      return static_cast<float>(v * kNcltScale_m + kNcltOffset_m);
    };
    cloud.xyz[i] = Eigen::Vector3f(metres(detail::load_le<std::uint16_t>(p)),
                                   metres(detail::load_le<std::uint16_t>(p + 2)),
                                   metres(detail::load_le<std::uint16_t>(p + 4)));
    cloud.intensity[i] = static_cast<std::uint8_t>(p[6]);
    cloud.ring[i] = static_cast<std::uint8_t>(p[7]);
  }
}

std::uint16_t quantise_axis(float value_m, std::size_t point, char axis, const std::string& file) {
  const double steps = std::round((static_cast<double>(value_m) - kNcltOffset_m) / kNcltScale_m);
  if (!(steps >= 0.0 && steps <= 65535.0)) {
    throw InputError::in_file(file, std::string("point ") + std::to_string(point) + ": " + axis +
                                        " = " + detail::to_text(value_m) +
                                        " m cannot be stored; NCLT records hold [-100, 227.675] m "
                                        "in 5 mm steps");
  }
  return static_cast<std::uint16_t>(steps);
}

void encode_points(const PointCloud& cloud, const std::string& file, std::string& out) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    detail::append_le(out, quantise_axis(p.x(), i, 'x', file));
    detail::append_le(out, quantise_axis(p.y(), i, 'y', file));
    detail::append_le(out, quantise_axis(p.z(), i, 'z', file));
    const double intensity = std::round(static_cast<double>(cloud.intensity[i]));
    if (!(intensity >= 0.0 && intensity <= 255.0)) {
      throw InputError::in_file(file, "point " + std::to_string(i) + ": intensity " +
                                          detail::to_text(cloud.intensity[i]) +
                                          " cannot be stored; expected 0..255");
    }
    if (cloud.ring[i] > 255) {
      throw InputError::in_file(file, "point " + std::to_string(i) + ": ring " +
                                          std::to_string(cloud.ring[i]) +
                                          " cannot be stored; expected a laser id 0..255");
    }
    out += static_cast<char>(static_cast<std::uint8_t>(intensity));
    out += static_cast<char>(static_cast<std::uint8_t>(cloud.ring[i]));
  }
}

}  // namespace

PointCloud read_nclt_sync_scan(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  const std::size_t n = bytes.size() / kNcltPointBytes;
  if (bytes.size() % kNcltPointBytes != 0) {
    throw InputError::at_byte(
        file, n * kNcltPointBytes,
        "incomplete point record: " + std::to_string(bytes.size() - n * kNcltPointBytes) +
            " bytes left, expected 8 per point (uint16 x, y, z, uint8 "
            "intensity, laser id)");
  }
  PointCloud cloud;
  cloud.resize(n);
  decode_points(bytes.data(), n, cloud);
  return cloud;
}

void write_nclt_sync_scan(const std::filesystem::path& path, const PointCloud& cloud) {
  const std::string file = path.string();
  detail::require_consistent(cloud, file);
  std::string out;
  out.reserve(cloud.size() * kNcltPointBytes);
  encode_points(cloud, file, out);
  write_file_atomic(path, out);
}

std::vector<NcltPacket> read_nclt_hits(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  std::vector<NcltPacket> packets;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t left = bytes.size() - pos;
    if (left < kNcltPacketHeaderBytes) {
      throw InputError::at_byte(
          file, pos,
          "incomplete packet header: " + std::to_string(left) + " bytes left, expected 24");
    }
    const char* h = bytes.data() + pos;
    for (int k = 0; k < 4; ++k) {
      const auto magic = detail::load_le<std::uint16_t>(h + 2 * k);
      if (magic != kNcltHitsMagic) {
        throw InputError::at_byte(file, pos,
                                  "bad packet magic: word " + std::to_string(k) + " is " +
                                      std::to_string(magic) +
                                      ", expected 44444 (0xad9c) in all four; not a "
                                      "velodyne_hits.bin stream, or a corrupt packet");
      }
    }
    const std::uint64_t hits = detail::load_le<std::uint32_t>(h + 8);
    const std::uint64_t utime = detail::load_le<std::uint64_t>(h + 12);
    const std::size_t room = (left - kNcltPacketHeaderBytes) / kNcltPointBytes;
    if (hits > room) {
      throw InputError::at_byte(file, pos,
                                "packet declares " + std::to_string(hits) + " hits (" +
                                    std::to_string(hits * kNcltPointBytes) +
                                    " bytes) but the file ends after " + std::to_string(room) +
                                    " more records (at byte " + std::to_string(bytes.size()) +
                                    "); truncated file?");
    }
    NcltPacket packet;
    packet.utime = utime;
    packet.cloud.resize(hits);
    decode_points(h + kNcltPacketHeaderBytes, hits, packet.cloud);
    packets.push_back(std::move(packet));
    pos += kNcltPacketHeaderBytes + hits * kNcltPointBytes;
  }
  return packets;
}

void write_nclt_hits(const std::filesystem::path& path, const std::vector<NcltPacket>& packets) {
  const std::string file = path.string();
  std::string out;
  for (std::size_t k = 0; k < packets.size(); ++k) {
    const PointCloud& cloud = packets[k].cloud;
    detail::require_consistent(cloud, file);
    if (cloud.size() > 0xffffffffu) {
      throw InputError::in_file(file, "packet " + std::to_string(k) + " holds " +
                                          std::to_string(cloud.size()) +
                                          " hits, more than a uint32 count can say");
    }
    for (int w = 0; w < 4; ++w) detail::append_le(out, kNcltHitsMagic);
    detail::append_le(out, static_cast<std::uint32_t>(cloud.size()));
    detail::append_le(out, packets[k].utime);
    detail::append_le(out, std::uint32_t{0});
    encode_points(cloud, file, out);
  }
  write_file_atomic(path, out);
}

Trajectory read_nclt_ground_truth(const std::filesystem::path& path,
                                  std::vector<std::size_t>* nan_lines) {
  const std::string file = path.string();
  const std::string text = read_file(path);
  Trajectory traj;
  std::vector<Token> fields;
  detail::LineCursor lines(text);
  Line line;
  static const char* const kNames[7] = {"utime", "x", "y", "z", "roll", "pitch", "heading"};
  std::size_t previous_line = 0;
  std::string previous_utime;
  while (lines.next(line)) {
    if (detail::blank_or_comment(line.text)) continue;
    detail::split_delimited(line.text, ',', fields);
    if (fields.size() != 7) {
      throw InputError::at_line(file, line.number, 1,
                                "expected 7 comma-separated fields (utime, x, y, z, roll, pitch, "
                                "heading), got " +
                                    std::to_string(fields.size()));
    }
    double v[7];
    bool has_nan = false;
    for (int k = 0; k < 7; ++k) {
      const std::string what = std::string("a number (") + kNames[k] + ")";
      v[k] = detail::double_at(file, line, fields[k], what.c_str());
      if (std::isnan(v[k])) has_nan = true;
      if (std::isinf(v[k])) {
        throw InputError::at_line(file, line.number, fields[k].column,
                                  "expected a finite " + std::string(kNames[k]) + ", got " +
                                      detail::quoted(fields[k].text));
      }
    }
    if (has_nan) {
      if (nan_lines) nan_lines->push_back(line.number);
      continue;
    }
    // utime is an integer count of microseconds; parse it exactly when it is written as one.
    std::uint64_t utime = 0;
    const double stamp_s = detail::parse_uint64(fields[0].text, utime)
                               ? static_cast<double>(utime) * 1e-6
                               : v[0] * 1e-6;
    // Associating by stamp needs time order; a utime that goes back (or repeats) is a merged or
    // mis-sorted file, refused here where its line is still known. Strict, as the KITTI times are.
    // Distinct microsecond counts stay distinct and ordered as seconds (1 us is above the ulp of
    // any stamp before the year 2200), so comparing the seconds is exact.
    if (!traj.stamps_s.empty() && !(stamp_s > traj.stamps_s.back())) {
      throw InputError::at_line(
          file, line.number, fields[0].column,
          "utime " + std::string(fields[0].text) + " is not after the previous " + previous_utime +
              " (line " + std::to_string(previous_line) + "); expected strictly increasing utimes");
    }
    previous_line = line.number;
    previous_utime = std::string(fields[0].text);
    geom::Pose pose = geom::Pose::Identity();
    pose.linear() = geom::from_euler_rpy(v[4], v[5], v[6]);
    pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    traj.push_back(stamp_s, pose);
  }
  return traj;
}

void write_nclt_ground_truth(const std::filesystem::path& path, const Trajectory& trajectory) {
  const std::string file = path.string();
  if (trajectory.stamps_s.size() != trajectory.poses.size()) {
    throw InputError::in_file(file, "trajectory has " + std::to_string(trajectory.stamps_s.size()) +
                                        " stamps and " + std::to_string(trajectory.poses.size()) +
                                        " poses; expected one stamp per pose");
  }
  std::string out;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const double us = std::round(trajectory.stamps_s[i] * 1e6);
    if (!(us >= 0.0 && us < 1.8e19)) {
      throw InputError::in_file(file, "pose " + std::to_string(i) + ": stamp " +
                                          detail::to_text(trajectory.stamps_s[i]) +
                                          " s cannot be a utime; expected a finite stamp >= 0");
    }
    out += std::to_string(static_cast<std::uint64_t>(us));
    const Eigen::Vector3d t = trajectory.poses[i].translation();
    for (int k = 0; k < 3; ++k) {
      out += ',';
      detail::append_shortest(out, t[k]);
    }
    const Eigen::Vector3d rpy = geom::euler_rpy(trajectory.poses[i].linear());
    for (int k = 0; k < 3; ++k) {
      out += ',';
      detail::append_printf(out, "%.10g", rpy[k]);
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

}  // namespace sb::io
