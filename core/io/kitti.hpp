// KITTI odometry files: Velodyne scans (velodyne/NNNNNN.bin), ground-truth poses (poses/XX.txt),
// frame times (times.txt) and calibration (calib.txt). See DESIGN.md section 4.
//
// Every reader throws sb::InputError naming the file and the line and column (text) or byte offset
// (binary) of the first problem, the value found and what was expected. Every writer goes through
// AtomicFile: on any error it throws InputError naming the target and leaves no file behind.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/point_cloud.hpp"
#include "core/types/trajectory.hpp"

namespace sb::io {

// Bytes per point of a KITTI scan: float32 x, y, z, reflectance, little-endian.
constexpr std::size_t kKittiPointBytes = 16;

// Reads a KITTI Velodyne scan. xyz in metres in the Velodyne frame (x forward, y left, z up);
// intensity = reflectance (0..1); time_s = 0 (KITTI odometry scans are already
// motion-compensated); ring = 0 (not stored); label = -1.
// Throws InputError::at_byte naming the offset of the incomplete last record when the file size is
// not a multiple of 16.
PointCloud read_kitti_scan(const std::filesystem::path& path);

// Writes xyz and intensity as a KITTI scan (time, ring and label are not stored). Reading the file
// back gives the same floats, so write -> read -> write is byte-exact. Throws InputError when the
// cloud is inconsistent (see PointCloud::consistent) or the file cannot be written.
void write_kitti_scan(const std::filesystem::path& path, const PointCloud& cloud);

// Reads KITTI poses: one pose a line, 12 numbers of the row-major 3x4 matrix [R | t] (t in
// metres), or 13 numbers whose first (a frame index or time) is ignored. Blank lines and lines
// starting with '#' are skipped. Matrices are kept as read (not re-orthonormalised; see
// geom::orthonormalize). Throws InputError::at_line on a malformed or non-finite number, a line
// with another count of numbers, or a rotation block R that is not a rotation to the printed
// precision (max |R^T R - I| above 1e-3, or det(R) <= 0).
std::vector<geom::Pose> read_kitti_poses(const std::filesystem::path& path);

// Writes 12 numbers a line in %.9e format (10 significant digits, the KITTI devkit layout);
// write -> read -> write is byte-exact.
void write_kitti_poses(const std::filesystem::path& path, const std::vector<geom::Pose>& poses);

// Reads frame times in seconds: one number a line, or two ("index time", the index ignored).
// Blank and '#' lines are skipped. Throws InputError::at_line on anything else.
std::vector<double> read_kitti_times(const std::filesystem::path& path);

// Writes one time a line in the shortest text that reads back to the same double (exact).
void write_kitti_times(const std::filesystem::path& path, const std::vector<double>& times_s);

// The "Key: numbers" lines of a KITTI calib.txt (P0..P3, Tr, or the raw-data calib files' R, T,
// ...). Lines starting with '#' and the raw files' "calib_time:" line are skipped.
struct KittiCalib {
  std::string source;                                  // the file it was read from
  std::map<std::string, std::vector<double>> entries;  // key (without ':') -> numbers in order
  std::map<std::string, std::size_t> lines;            // key -> the line its numbers came from

  // The 12-number entry key as a rigid transform. Throws InputError naming source when the key is
  // missing or does not hold 12 numbers, and naming its line when the rotation block is not a
  // rotation (as read_kitti_poses checks it; a projection matrix P0..P3 is no pose).
  geom::Pose pose(const std::string& key) const;

  // Velodyne-to-camera-0 transform Tr (p_cam = Tr * p_velo): the entry "Tr", else
  // "Tr_velo_to_cam", else the raw files' R (9 numbers) and T (3). Throws InputError naming source
  // when none is there, and naming the line of Tr, Tr_velo_to_cam or R when its rotation is not a
  // rotation. LIDAR-frame poses are Tr^-1 * P * Tr (Trajectory::conjugated).
  geom::Pose velo_to_cam() const;
};

// Reads a calib file. Throws InputError::at_line on a line that is not "Key: numbers" and on a
// number that is not finite (nan, inf).
KittiCalib read_kitti_calib(const std::filesystem::path& path);

// Poses as a Trajectory of camera 0 in the frame of camera 0 at frame 0, each rotation projected
// onto SO(3) (the files round them to 7 digits; read_kitti_poses keeps them as printed). Stamps
// come from times_path, or are frame index * 0.1 s (KITTI's 10 Hz) when times_path is empty. Throws
// InputError when the two files differ in length or the times are not strictly increasing.
Trajectory read_kitti_trajectory(const std::filesystem::path& poses_path,
                                 const std::filesystem::path& times_path = {});

}  // namespace sb::io
