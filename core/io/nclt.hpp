// University of Michigan North Campus Long-Term (NCLT) files: synchronised Velodyne HDL-32E scans
// (velodyne_sync/<utime>.bin), the raw packet stream (velodyne_hits.bin) and the ground-truth CSV
// (groundtruth_<date>.csv). See DESIGN.md section 4.
//
// Frames: NCLT keeps its own conventions and so do these readers. Scan points are in the Velodyne
// frame as NCLT stores it, which is z-down (x forward, y right, z down); ground truth is the pose
// of the body in a north-east-down world frame. Nothing is converted to z-up here.
//
// Readers throw sb::InputError naming the file and the line:column (CSV) or byte offset (binary)
// of the first problem, the value found and what was expected. Writers go through AtomicFile: on
// any error they throw InputError naming the target and leave no file behind.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/types/point_cloud.hpp"
#include "core/types/trajectory.hpp"

namespace sb::io {

// One 8-byte NCLT point record is uint16 x, y, z, uint8 intensity, uint8 laser id, with
// metres = value * kNcltScale_m + kNcltOffset_m. Representable range: [-100, 227.675] m per axis,
// resolution 5 mm.
constexpr double kNcltScale_m = 0.005;
constexpr double kNcltOffset_m = -100.0;
constexpr std::size_t kNcltPointBytes = 8;

// velodyne_hits.bin packet header: 4 x uint16 magic, uint32 hit count, uint64 utime, 4 bytes
// padding.
constexpr std::uint16_t kNcltHitsMagic = 44444;
constexpr std::size_t kNcltPacketHeaderBytes = 24;

// Reads velodyne_sync/<utime>.bin. xyz in metres (z-down NCLT Velodyne frame); intensity 0..255;
// ring = laser id (0..31 for the HDL-32E, the order of DESIGN.md's elevation table); time_s = 0
// (not stored); label = -1. Throws InputError::at_byte when the size is not a multiple of 8.
PointCloud read_nclt_sync_scan(const std::filesystem::path& path);

// Writes a cloud as velodyne_sync records. Coordinates are quantised to the nearest 5 mm step,
// intensity to the nearest integer; time and label are not stored. Throws InputError naming the
// target and the point when a coordinate lies outside [-100, 227.675] m (or is not finite), the
// intensity outside [0, 255] or the ring above 255. Reading back gives each coordinate within
// 2.5 mm; write -> read -> write is byte-exact.
void write_nclt_sync_scan(const std::filesystem::path& path, const PointCloud& cloud);

// One packet of velodyne_hits.bin: its time stamp (microseconds since the Unix epoch) and its
// hits, decoded as by read_nclt_sync_scan.
struct NcltPacket {
  std::uint64_t utime = 0;
  PointCloud cloud;
};

// Reads the whole packet stream into memory (a full NCLT session is gigabytes: split it first).
// Throws InputError::at_byte naming the packet's offset on a bad magic, a truncated header or a hit
// count that runs past the end of the file (checked before anything is allocated).
std::vector<NcltPacket> read_nclt_hits(const std::filesystem::path& path);

// Writes packets in the velodyne_hits.bin layout (padding bytes zero), quantising as
// write_nclt_sync_scan does, with the same errors. write -> read -> write is byte-exact.
void write_nclt_hits(const std::filesystem::path& path, const std::vector<NcltPacket>& packets);

// Reads an NCLT ground-truth CSV: utime, x, y, z (metres), roll, pitch, heading (radians), no
// header, body pose in the north-east-down world. stamp_s = utime * 1e-6; pose translation (x, y,
// z), rotation geom::from_euler_rpy(roll, pitch, heading). Rows holding a NaN (real files start
// with some) are skipped, their line numbers appended to nan_lines when given, for the caller to
// warn about; rows are kept in file order. Throws InputError::at_line on a malformed number, a
// row with another number of fields than 7, or a utime that is not after the one of the row
// before it (utimes must be strictly increasing).
Trajectory read_nclt_ground_truth(const std::filesystem::path& path,
                                  std::vector<std::size_t>* nan_lines = nullptr);

// Writes a trajectory in the ground-truth CSV layout: utime = round(stamp_s * 1e6), positions in
// the shortest exact text, angles (geom::euler_rpy) with 10 significant digits. Throws InputError
// when stamps and poses differ in count or a stamp is negative or not finite.
void write_nclt_ground_truth(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace sb::io
