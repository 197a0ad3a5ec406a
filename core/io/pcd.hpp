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
  // DATA binary_compressed, as PCL's savePCDFileBinaryCompressed writes it: uint32 compressed
  // size, uint32 uncompressed size, then the records field-major (all x, then all y, ...)
  // compressed with LZF (liblzf). At most 110 127 366 points (PCL's limit of 2/3 of 4 GiB).
  binary_compressed,
};

// Writes a PCD 0.7 file with FIELDS x y z intensity time ring label, SIZE 4 4 4 4 4 2 4, TYPE
// F F F F F U I, WIDTH = POINTS = cloud size, HEIGHT 1, VIEWPOINT identity. time is seconds
// (PointCloud::time_s). Every encoding gives back the same values: write -> read -> write is
// byte-exact. Throws InputError when the cloud is inconsistent, too large for the encoding, or the
// file cannot be written.
void write_pcd(const std::filesystem::path& path, const PointCloud& cloud,
               PcdEncoding encoding = PcdEncoding::binary);

// Reads a PCD file with DATA ascii, binary or binary_compressed. Header keys VERSION (.5, .6, 0.7),
// FIELDS (or the old COLUMNS), SIZE, TYPE, COUNT (default 1), WIDTH, HEIGHT (default 1), VIEWPOINT
// (read and ignored: points stay in the sensor frame as stored), POINTS (default WIDTH * HEIGHT).
// TYPE F (SIZE 4 or 8), I and U (SIZE 1, 2, 4 or 8). Fields mapped: x, y, z, intensity, time | t |
// timestamp, ring, label; fields with COUNT > 1 and unknown names (`_` padding, rgb, normals,
// curvature, ...) are skipped. A time field of TYPE F counts seconds (Velodyne's `time`), of TYPE
// U or I nanoseconds (Ouster's uint32 `t`); absolute times (beyond 1e5 s, e.g. Hesai's float64
// `timestamp`) are taken from the earliest point (detail::time_mapping). NaN points of
// organised clouds are kept. DATA binary_compressed is decompressed with liblzf (layout at
// PcdEncoding::binary_compressed; every field of the header, `_` padding included, has its plane).
// Throws InputError for an unknown key or TYPE letter (naming the header line and column), a
// header key given twice (FIELDS and COLUMNS count as one), SIZE/TYPE/COUNT lists that do not
// match FIELDS, a missing x, y or z, POINTS != WIDTH * HEIGHT, a POINTS count that needs more
// bytes than the file holds (checked before anything is allocated), data past the declared points
// (binary: naming the byte offset where it starts; ascii: the first line that is not blank; zero
// bytes after binary data are accepted, as PCL 1.13 pads the files of pcl::PCLPointCloud2 so), and,
// for binary_compressed, an uncompressed size other than POINTS x the record size, a compressed
// size beyond the file or too small for the uncompressed size, or LZF data that does not
// decompress to that size (each naming the byte offset; checked before allocating).
PointCloud read_pcd(const std::filesystem::path& path);

}  // namespace sb::io
