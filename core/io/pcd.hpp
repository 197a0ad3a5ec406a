// PCD point clouds (the Point Cloud Library's format), versions .5, .6 and 0.7.
//
// Readers throw sb::InputError naming the file and the header or data line (line:column) or the
// byte offset of binary data, the value found and what was expected. Writers go through
// AtomicFile: on any error they throw InputError naming the target and leave no file behind.
#pragma once

#include <filesystem>

#include "core/types/point_cloud.hpp"

namespace sb::io {

enum class PcdEncoding {
  ascii,   // DATA ascii: one point a line, floats in the shortest exact text
  binary,  // DATA binary: packed little-endian records
};

// Writes a PCD 0.7 file with FIELDS x y z intensity time ring label, SIZE 4 4 4 4 4 2 4, TYPE
// F F F F F U I, WIDTH = POINTS = cloud size, HEIGHT 1, VIEWPOINT identity. time is seconds
// (PointCloud::time_s). Both encodings give back the same values: write -> read -> write is
// byte-exact. Throws InputError when the cloud is inconsistent or the file cannot be written.
void write_pcd(const std::filesystem::path& path, const PointCloud& cloud,
               PcdEncoding encoding = PcdEncoding::binary);

// Reads a PCD file with DATA ascii or DATA binary. Header keys VERSION (.5, .6, 0.7), FIELDS (or
// the old COLUMNS), SIZE, TYPE, COUNT (default 1), WIDTH, HEIGHT (default 1), VIEWPOINT (read and
// ignored: points stay in the sensor frame as stored), POINTS (default WIDTH * HEIGHT). TYPE F
// (SIZE 4 or 8), I and U (SIZE 1, 2, 4 or 8). Fields mapped: x, y, z, intensity, time | t
// (seconds), ring, label; fields with COUNT > 1 and unknown names are skipped. NaN points of
// organised clouds are kept. Throws InputError for DATA binary_compressed (LZF, not supported:
// convert with `pcl_convert_pcd_ascii_binary IN OUT 1`), an unknown key or TYPE letter (naming the
// header line and column), a header key given twice (FIELDS and COLUMNS count as one), SIZE/TYPE/
// COUNT lists that do not match FIELDS, a missing x, y or z, POINTS != WIDTH * HEIGHT, a POINTS
// count that needs more bytes than the file holds (checked before anything is allocated), and
// data past the declared points (binary: naming the byte offset where it starts; ascii: the first
// line that is not blank).
PointCloud read_pcd(const std::filesystem::path& path);

}  // namespace sb::io
