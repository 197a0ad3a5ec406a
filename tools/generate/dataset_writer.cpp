#include "tools/generate/dataset_writer.hpp"

#include <cmath>
#include <cstdio>

#include "core/io/atomic_file.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "core/io/npy.hpp"
#include "core/io/ply.hpp"
#include "core/types/trajectory.hpp"

namespace sb::tools {

namespace {

std::string frame_name(std::size_t index, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06zu%s", index, ext);
  return buf;
}

// NCLT's frames are x forward, y right, z down (sensor and body), and north-east-down (world).
const Eigen::Matrix3d kFluToFrd = Eigen::Vector3d(1, -1, -1).asDiagonal();
Eigen::Matrix3d enu_to_ned() {
  Eigen::Matrix3d m;
  m << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return m;
}

}  // namespace

geom::Pose default_velo_to_cam() {
  geom::Pose tr = geom::Pose::Identity();
  // camera x = -lidar y, camera y = -lidar z, camera z = lidar x.
  tr.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return tr;
}

DatasetWriter::DatasetWriter(std::filesystem::path dir, DatasetOptions options)
    : dir_(std::move(dir)), options_(options) {}

void DatasetWriter::add(const Scan& scan, const geom::Pose& lidar_pose_world) {
  write_sweep(poses_.size(), scan);
  poses_.push_back(lidar_pose_world);
  stamps_s_.push_back(scan.stamp_s);
}

void DatasetWriter::finish() { write_sequence(poses_, stamps_s_); }

std::uint64_t DatasetWriter::nclt_utime(double stamp_s) const {
  return static_cast<std::uint64_t>(std::llround((options_.nclt_start_utime_s + stamp_s) * 1e6));
}

std::vector<std::string> DatasetWriter::sweep_files(std::size_t k, double stamp_s) const {
  std::vector<std::string> files = {"velodyne/" + frame_name(k, ".bin")};
  if (options_.labels == DatasetOptions::Labels::kLabel) {
    files.push_back("labels/" + frame_name(k, ".label"));
  } else if (options_.labels == DatasetOptions::Labels::kNpy) {
    files.push_back("labels/" + frame_name(k, ".npy"));
  }
  if (options_.timestamps) files.push_back("timestamps/" + frame_name(k, ".npy"));
  if (options_.ply) files.push_back("ply/" + frame_name(k, ".ply"));
  if (options_.nclt) {
    files.push_back("nclt/velodyne_sync/" + std::to_string(nclt_utime(stamp_s)) + ".bin");
  }
  return files;
}

void DatasetWriter::write_sweep(std::size_t k, const Scan& scan) const {
  const PointCloud& c = scan.cloud;
  io::write_kitti_scan(dir_ / "velodyne" / frame_name(k, ".bin"), c);
  if (options_.labels == DatasetOptions::Labels::kLabel) {
    std::string bytes(c.size() * 4, '\0');
    for (std::size_t i = 0; i < c.size(); ++i) {
      const auto v = static_cast<std::uint32_t>(c.label[i]);
      for (int b = 0; b < 4; ++b) bytes[4 * i + b] = static_cast<char>((v >> (8 * b)) & 0xFF);
    }
    io::write_file_atomic(dir_ / "labels" / frame_name(k, ".label"), bytes);
  } else if (options_.labels == DatasetOptions::Labels::kNpy) {
    io::write_npy(dir_ / "labels" / frame_name(k, ".npy"), c.label, {c.size()});
  }
  if (options_.timestamps) {
    io::write_npy(dir_ / "timestamps" / frame_name(k, ".npy"), c.time_s, {c.size()});
  }
  if (options_.ply) io::write_ply(dir_ / "ply" / frame_name(k, ".ply"), c);
  if (options_.nclt) {
    PointCloud frd = c;
    for (auto& p : frd.xyz) p = Eigen::Vector3f(p.x(), -p.y(), -p.z());
    io::write_nclt_sync_scan(
        dir_ / "nclt" / "velodyne_sync" / (std::to_string(nclt_utime(scan.stamp_s)) + ".bin"), frd);
  }
}

void DatasetWriter::write_sequence(const std::vector<geom::Pose>& poses,
                                   const std::vector<double>& stamps_s) const {
  const geom::Pose tr_inv = geom::inverse(options_.tr);
  const geom::Pose first_inv = poses.empty() ? geom::Pose::Identity() : geom::inverse(poses[0]);
  std::vector<geom::Pose> camera;
  camera.reserve(poses.size());
  for (const auto& p : poses) {
    camera.push_back(
        geom::compose(geom::compose(options_.tr, geom::compose(first_inv, p)), tr_inv));
  }
  io::write_kitti_poses(dir_ / "poses.txt", camera);
  io::write_kitti_times(dir_ / "times.txt", stamps_s);
  double m[12];
  geom::to_3x4(options_.tr, m);
  std::string calib = "Tr:";
  for (double v : m) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), " %.12e", v);
    calib += buf;
  }
  io::write_file_atomic(dir_ / "calib.txt", calib + "\n");
  if (options_.nclt) {
    Trajectory gt;
    geom::Pose ned = geom::Pose::Identity();
    ned.linear() = enu_to_ned();
    geom::Pose frd = geom::Pose::Identity();
    frd.linear() = kFluToFrd;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      gt.push_back(options_.nclt_start_utime_s + stamps_s[k],
                   geom::compose(geom::compose(ned, poses[k]), frd));
    }
    io::write_nclt_ground_truth(dir_ / "nclt" / "ground_truth.csv", gt);
  }
}

}  // namespace sb::tools
