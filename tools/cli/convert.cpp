#include "tools/cli/convert.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

#include "core/error.hpp"
#include "core/io/csv.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "core/io/npy.hpp"
#include "core/io/pcd.hpp"
#include "core/io/ply.hpp"
#include "tools/cli/train_common.hpp"

namespace sb::tools {

namespace {

std::string format_of(const std::string& given, const std::string& path) {
  if (!given.empty()) return given;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".bin") return "kitti";
  if (ext == ".ply") return "ply";
  if (ext == ".pcd") return "pcd";
  if (ext == ".csv" || ext == ".txt") return "text";
  if (ext == ".npy") return "npy";
  throw UsageError("cannot tell the format of '" + path +
                   "' from its extension; give --from or --to (point clouds: kitti, nclt, "
                   "nclt-hits, ply, pcd, text, npy; sonar logs: oculus, aris, sonar-images)");
}

// "(2, 3)", as NumPy prints a shape.
std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string out = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) {
    if (k > 0) out += ", ";
    out += std::to_string(shape[k]);
  }
  return out + (shape.size() == 1 ? ",)" : ")");
}

PointCloud read_npy_cloud(const std::string& path) {
  const io::NpyArray a = io::read_npy(path);
  // Each check names the one thing wrong, so that the fix (a reshape, more columns, a C-order
  // copy) is plain from the message.
  if (a.shape.size() != 2) {
    throw InputError::in_file(path,
                              "expected a 2-dimensional N x 3 (or wider) array of x, y, z [, "
                              "intensity], got shape " +
                                  shape_text(a.shape) + " with " + std::to_string(a.shape.size()) +
                                  " dimensions");
  }
  if (a.shape[1] < 3) {
    throw InputError::in_file(path, "expected at least 3 columns (x, y, z [, intensity]), got " +
                                        std::to_string(a.shape[1]) + " (shape " +
                                        shape_text(a.shape) + ")");
  }
  if (a.fortran_order) {
    throw InputError::in_file(path, "array of shape " + shape_text(a.shape) +
                                        " is stored in Fortran (column-major) order, which is not "
                                        "read; expected C order (save np.ascontiguousarray(a))");
  }
  std::vector<double> v;
  if (a.dtype == io::npy_descr<float>()) {
    const auto f = a.values<float>();
    v.assign(f.begin(), f.end());
  } else if (a.dtype == io::npy_descr<double>()) {
    v = a.values<double>();
  } else {
    throw InputError::in_file(path, "expected float32 or float64 values, got dtype " + a.dtype);
  }
  const std::size_t n = a.shape[0], cols = a.shape[1];
  PointCloud cloud;
  cloud.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cloud.xyz[i] = Eigen::Vector3d(v[i * cols], v[i * cols + 1], v[i * cols + 2]).cast<float>();
    if (cols > 3) cloud.intensity[i] = static_cast<float>(v[i * cols + 3]);
  }
  return cloud;
}

void write_npy_cloud(const std::string& path, const PointCloud& c) {
  std::vector<float> v;
  v.reserve(c.size() * 7);
  for (std::size_t i = 0; i < c.size(); ++i) {
    v.insert(v.end(), {c.xyz[i].x(), c.xyz[i].y(), c.xyz[i].z(), c.intensity[i], c.time_s[i],
                       static_cast<float>(c.ring[i]), static_cast<float>(c.label[i])});
  }
  io::write_npy(path, v, {c.size(), 7});
}

void write_text_cloud(const std::string& path, const PointCloud& c) {
  std::vector<std::vector<std::string>> rows;
  rows.reserve(c.size());
  char buf[7][32];
  for (std::size_t i = 0; i < c.size(); ++i) {
    std::snprintf(buf[0], 32, "%.9g", c.xyz[i].x());
    std::snprintf(buf[1], 32, "%.9g", c.xyz[i].y());
    std::snprintf(buf[2], 32, "%.9g", c.xyz[i].z());
    std::snprintf(buf[3], 32, "%.9g", c.intensity[i]);
    std::snprintf(buf[4], 32, "%.9g", c.time_s[i]);
    std::snprintf(buf[5], 32, "%u", static_cast<unsigned>(c.ring[i]));
    std::snprintf(buf[6], 32, "%d", static_cast<int>(c.label[i]));
    rows.push_back({buf[0], buf[1], buf[2], buf[3], buf[4], buf[5], buf[6]});
  }
  io::write_csv(path, {"x", "y", "z", "intensity", "time", "ring", "label"}, rows);
}

PointCloud read_cloud(const std::string& format, const std::string& path) {
  if (format == "kitti") return io::read_kitti_scan(path);
  if (format == "nclt") return io::read_nclt_sync_scan(path);
  if (format == "nclt-hits") {
    PointCloud all;
    const auto packets = io::read_nclt_hits(path);
    for (const auto& p : packets) {
      // Signed: a packet stamped before the first one gets a negative time, where the unsigned
      // difference would wrap to about 1.8e13 s.
      const std::uint64_t first = packets[0].utime;
      const double dt_us = p.utime >= first ? static_cast<double>(p.utime - first)
                                            : -static_cast<double>(first - p.utime);
      const float dt = static_cast<float>(1e-6 * dt_us);
      for (std::size_t i = 0; i < p.cloud.size(); ++i) {
        all.push_back(p.cloud.xyz[i], p.cloud.intensity[i], dt, p.cloud.ring[i], p.cloud.label[i]);
      }
    }
    return all;
  }
  if (format == "ply") return io::read_ply(path);
  if (format == "pcd") return io::read_pcd(path);
  if (format == "text") return io::read_point_cloud_text(path);
  if (format == "npy") return read_npy_cloud(path);
  throw UsageError("unknown input format '" + format + "'");
}

void write_cloud(const std::string& format, const std::string& path, const PointCloud& cloud,
                 io::PcdEncoding pcd_encoding) {
  if (format == "kitti") return io::write_kitti_scan(path, cloud);
  if (format == "nclt") return io::write_nclt_sync_scan(path, cloud);
  if (format == "ply") return io::write_ply(path, cloud);
  if (format == "pcd") {
    return io::write_pcd(path, cloud, pcd_encoding);
  }
  if (format == "text") return write_text_cloud(path, cloud);
  if (format == "npy") return write_npy_cloud(path, cloud);
  throw UsageError("cannot write format '" + format + "'");
}

}  // namespace

const std::vector<std::string>& cloud_formats() {
  static const std::vector<std::string> names = {"kitti", "nclt", "nclt-hits", "ply",
                                                 "pcd",   "text", "npy"};
  return names;
}

int convert_cloud(const ConvertOptions& o) {
  const std::string from = format_of(o.from, o.in);
  const std::string to = format_of(o.to, o.out);
  if (to == "nclt-hits") throw UsageError("writing nclt-hits needs packets; write nclt instead");
  if (o.ascii && o.compressed) {
    throw UsageError("--ascii and --compressed exclude each other; give one (PCD output)");
  }
  refuse_overwrite(o.out, o.out, o.force);
  const PointCloud cloud = read_cloud(from, o.in);
  write_cloud(to, o.out, cloud,
              o.ascii        ? io::PcdEncoding::ascii
              : o.compressed ? io::PcdEncoding::binary_compressed
                             : io::PcdEncoding::binary);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(0), hi = lo;
  if (!cloud.empty()) {
    lo = hi = cloud.xyz[0];
    for (const auto& p : cloud.xyz) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  std::printf("%s (%s) -> %s (%s): %zu points, x [%.3f, %.3f] y [%.3f, %.3f] z [%.3f, %.3f] m\n",
              o.in.c_str(), from.c_str(), o.out.c_str(), to.c_str(), cloud.size(), lo.x(), hi.x(),
              lo.y(), hi.y(), lo.z(), hi.z());
  return 0;
}

}  // namespace sb::tools
