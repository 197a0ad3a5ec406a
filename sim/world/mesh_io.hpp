// Triangle meshes from and to files: Wavefront OBJ (through tinyobjloader) and PLY with faces.
//
// Only geometry is read: vertex positions and faces (polygons are split into triangle fans);
// normals, texture coordinates and materials are ignored, since the World takes its material per
// object. Units are whatever the file holds; statebench's own meshes are in metres.
#pragma once

#include <filesystem>

#include "sim/world/world.hpp"

namespace sb::sim {

// Reads an OBJ file. A missing file, a line tinyobjloader rejects, a face with fewer than three
// vertices or a vertex index outside the file's vertices is an sb::InputError naming the file and
// the line ("file.obj:12: ...").
Mesh load_obj(const std::filesystem::path& path);

// Reads a PLY file (format ascii 1.0 or binary_little_endian 1.0) with an element `vertex`
// holding float or double x, y, z (other properties skipped) and an element `face` holding a list
// `vertex_indices` (or `vertex_index`) of int/uint. Errors are sb::InputError naming the file and
// the header line, the ascii line, or the binary byte offset.
Mesh load_ply_mesh(const std::filesystem::path& path);

// load_obj or load_ply_mesh by the extension (.obj, .ply, any case); another extension is an
// InputError.
Mesh load_mesh(const std::filesystem::path& path);

// Writes `mesh` as OBJ (`v x y z` with 9 significant digits, so that floats read back exactly,
// then `f a b c`, 1-based), after a comment line `# header_comment` when that is not empty. The
// file appears whole or not at all (io::write_file_atomic); throws InputError naming it when it
// cannot be written.
void save_obj(const Mesh& mesh, const std::filesystem::path& path,
              const std::string& header_comment = "");

}  // namespace sb::sim
