// Primitive triangle meshes for procedural worlds: boxes, cylinders, cones, spheres, extruded
// footprints (buildings, with an optional gable roof) and the terrain mesh of a height field.
//
// All sizes are metres. Every closed shape has counter-clockwise triangles seen from outside
// (outward normals), so its signed volume is positive. Shapes stand on z = 0 unless said otherwise.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "sim/world/height_field.hpp"
#include "sim/world/world.hpp"

namespace sb::sim {

// Axis-aligned box [-sx/2, sx/2] x [-sy/2, sy/2] x [0, sz]; 12 triangles.
Mesh box(float sx_m, float sy_m, float sz_m);
// The same box, centred on `centre_m` (all three axes centred).
Mesh box_at(const Eigen::Vector3f& centre_m, const Eigen::Vector3f& size_m);

// Capped frustum along +z from z = 0 (radius r_bottom_m) to z = height_m (radius r_top_m > 0),
// `segments` (>= 3) around; a cylinder when the radii are equal. 4 * segments triangles.
Mesh frustum(float r_bottom_m, float r_top_m, float height_m, int segments);
inline Mesh cylinder(float radius_m, float height_m, int segments) {
  return frustum(radius_m, radius_m, height_m, segments);
}
// Cone with its base disc at z = 0 and the apex at z = height_m; 2 * segments triangles.
Mesh cone(float radius_m, float height_m, int segments);

// Sphere centred at the origin: an icosahedron subdivided `subdivisions` times (0..6), vertices
// on the sphere; 20 * 4^subdivisions triangles (1280 at 3).
Mesh icosphere(float radius_m, int subdivisions);

// A simple polygon `footprint_m` (x, y; counter-clockwise seen from above, not self-intersecting,
// convex or not) extruded from z = 0 to z = height_m, with flat caps (ear clipping).
Mesh prism(const std::vector<Eigen::Vector2f>& footprint_m, float height_m);

// A house: walls of length_m (x) by width_m (y) centred on the origin, wall_height_m high, and a
// gable roof with its ridge along x, the roof planes rising at roof_pitch_rad (0: flat roof).
Mesh gable_house(float length_m, float width_m, float wall_height_m, float roof_pitch_rad);

// The terrain of `ground`: one vertex a sample, two upward-facing triangles a cell. With `keep`,
// only the cells whose centre (x, y) it accepts (to split road and grass into objects). The mesh
// matches HeightField::at exactly at the samples; inside a cell it differs from the bilinear
// surface by at most a quarter of the cell's twist |z00 + z11 - z10 - z01|.
Mesh terrain_mesh(const HeightField& ground,
                  const std::function<bool(double x_m, double y_m)>& keep = {});

// Vertices scaled about the origin (per axis).
Mesh scaled(const Mesh& mesh, const Eigen::Vector3f& scale);
// Signed volume (m^3) by the divergence theorem: positive for a closed, outward mesh.
double signed_volume(const Mesh& mesh);
// Axis-aligned bounds of the vertices; (min, max); both zero for an empty mesh.
std::pair<Eigen::Vector3f, Eigen::Vector3f> bounds(const Mesh& mesh);

}  // namespace sb::sim
