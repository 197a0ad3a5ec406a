// PLY point clouds (Stanford polygon format, vertices only).
//
// Readers throw sb::InputError naming the file and the header line (line:column) or the byte
// offset of binary data, the value found and what was expected. Writers go through AtomicFile: on
// any error they throw InputError naming the target and leave no file behind.
#pragma once

#include <filesystem>

#include "core/types/point_cloud.hpp"

namespace sb::io {

// Writes format binary_little_endian 1.0 with one vertex element of properties float x, y, z
// (metres), float intensity, float time (seconds, PointCloud::time_s), ushort ring, int label.
// write -> read -> write gives the same bytes. Throws InputError when the cloud is inconsistent or
// the file cannot be written.
void write_ply(const std::filesystem::path& path, const PointCloud& cloud);

// Reads the vertex element of a PLY file in format ascii 1.0, binary_little_endian 1.0 or
// binary_big_endian 1.0 (each property byte-swapped). Property types: char uchar short ushort int
// uint float double, or int8 uint8 int16 uint16 int32 uint32 float32 float64. Property names
// mapped: x, y, z; intensity | reflectance | scalar_intensity; time | t | timestamp; ring |
// laser_id; label, in any case (CloudCompare's scalar_Intensity). A time property of type float or
// double counts seconds, of an integer type nanoseconds; absolute times (beyond 1e5 s) are taken
// from the earliest vertex (detail::time_mapping). Other properties are skipped; attributes without
// a property keep PointCloud::resize's defaults (0, label -1). The vertex element must be the first
// element; later elements (faces, ...) are ignored. Throws InputError for a list property in the
// vertex element, a missing x, y or z, an unknown type or keyword (naming the header line), a value
// that does not fit its attribute (e.g. a negative ring), a vertex count that needs more bytes than
// the file holds (naming the byte offset where the data ends; checked before anything is
// allocated), and, when no element is declared after the vertices, data past them (binary: naming
// the byte offset where it starts; ascii: the first line that is not blank).
PointCloud read_ply(const std::filesystem::path& path);

}  // namespace sb::io
