// Writes a simulated LIDAR sequence in the KITTI odometry layout (and optionally NCLT's), so that
// the readers of core/io — and every tool that reads KITTI — read it back.
//
//   DIR/velodyne/000000.bin    float32 x y z reflectance (sensor frame at each firing, like KITTI)
//   DIR/labels/000000.label    uint32 per point, SemanticKITTI layout (or labels/000000.npy)
//   DIR/timestamps/000000.npy  float32 per point: seconds since the start of the sweep
//   DIR/ply/000000.ply         every per-point field, for viewers
//   DIR/poses.txt              camera-0 poses relative to frame 0 (KITTI convention, via calib Tr)
//   DIR/calib.txt              Tr: velodyne to camera 0
//   DIR/times.txt              sweep start times, seconds
//   DIR/nclt/velodyne_sync/<utime>.bin, DIR/nclt/ground_truth.csv   (NCLT layout, optional)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/scan.hpp"

namespace sb::tools {

struct DatasetOptions {
  enum class Labels { kNone, kLabel, kNpy };
  Labels labels = Labels::kLabel;
  bool timestamps = true;
  bool ply = false;
  bool nclt = false;
  // Velodyne-to-camera transform written as calib.txt's Tr; poses.txt holds Tr T_0^-1 T_k Tr^-1.
  geom::Pose tr = geom::Pose::Identity();
  double nclt_start_utime_s = 1.3e9;  // NCLT stamps are microseconds since the Unix epoch
};

class DatasetWriter {
 public:
  DatasetWriter(std::filesystem::path dir, DatasetOptions options);
  // One sweep: its cloud and the LIDAR pose in the world at the sweep's start.
  void add(const Scan& scan, const geom::Pose& lidar_pose_world);
  // Writes poses, times, calib (and the NCLT ground truth).
  void finish();
  std::size_t count() const { return poses_.size(); }

  // The same in pieces, for a sharded generation: sweep k's files alone (each sweep's files
  // depend on that sweep only), and the sequence files from every sweep's pose and start time.
  void write_sweep(std::size_t k, const Scan& scan) const;
  void write_sequence(const std::vector<geom::Pose>& lidar_poses_world,
                      const std::vector<double>& stamps_s) const;
  // The files write_sweep writes for sweep k starting at stamp_s, relative to the folder.
  std::vector<std::string> sweep_files(std::size_t k, double stamp_s) const;

 private:
  std::uint64_t nclt_utime(double stamp_s) const;

  std::filesystem::path dir_;
  DatasetOptions options_;
  std::vector<geom::Pose> poses_;
  std::vector<double> stamps_s_;
};

// KITTI's default Tr: the camera looks along the LIDAR's x with its y pointing down (a pure axis
// change, no offset); a generated dataset may give another mount.
geom::Pose default_velo_to_cam();

}  // namespace sb::tools
