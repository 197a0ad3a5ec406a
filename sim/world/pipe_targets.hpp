// The targets of the underwater scenes as meshes with their distinctive features: PVC pipe frames
// shaped as X, square, triangle and T (the pool targets of the seed experiments), a two-core
// cinder block, and a moored box or cylinder.
//
// Each target is built in its own frame (metres, z up); the scene places it. A feature is a point
// a person clicks in a sonar image: a pipe end, a pipe joint, a corner. Pipe features lie on top
// of the pipe (axis height + radius), where the sound from a sonar above the target meets it
// first; that keeps the ray from the sonar to the feature clear of the pipe's own wall.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/world/world.hpp"

namespace sb::sim {

enum class PipeShape { kX, kSquare, kTriangle, kT };

// "x", "square", "triangle", "t" and back. pipe_shape throws std::invalid_argument naming the
// value and the valid names for anything else.
PipeShape pipe_shape(const std::string& name);
const char* pipe_shape_name(PipeShape shape);

struct TargetModel {
  Mesh mesh;                              // in the target frame
  std::vector<Eigen::Vector3d> features;  // in the target frame, metres
  std::vector<std::string> feature_names;
};

// A straight pipe (closed cylinder, `segments` around) of diameter_m from a_m to b_m.
Mesh pipe_mesh(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, double diameter_m,
               int segments = 12);

// A pipe frame standing on z = 0 (the floor), its pipe axes at z = leg_height_m + diameter / 2,
// centred on the origin (the middle of its bounding box in x and y). Shapes, side or arm a:
//   X         two crossing pipes of length a along the diagonals (+-45 deg from x); features: the
//             four ends ((a/2)(cos, sin) of 45, 135, 225, 315 deg) and the centre joint
//   square    four pipes, corners at (+-a/2, +-a/2); features: the corners, counter-clockwise
//             from (+a/2, +a/2)
//   triangle  equilateral, side a, centroid at the origin, first corner on +x at a / sqrt(3);
//             features: the corners, counter-clockwise
//   T         a crossbar of length a along y at x = +a/2 and a stem of length a along -x from its
//             middle; features: the bar ends (+a/2, +-a/2), the joint (+a/2, 0), the stem end
//             (-a/2, 0)
// With leg_height_m > 0 a vertical leg of the same pipe holds up every end and corner.
// Throws std::invalid_argument when a size is not positive (leg_height_m: negative) or the
// diameter is more than a quarter of the arm.
TargetModel pipe_target(PipeShape shape, double arm_m, double pipe_diameter_m,
                        double leg_height_m = 0.0, int segments = 12);

// Radius (metres) of the circle about the origin that holds a pipe target's footprint, pipe
// wall included.
double pipe_target_radius_m(PipeShape shape, double arm_m, double pipe_diameter_m);

// A standard two-core cinder block: 0.39 m long (x), 0.19 m wide (y), 0.19 m high (z), standing
// on z = 0, centred in x and y; 3 cm shells and webs around two vertical cores of 0.15 x 0.13 m.
// Features: the eight outer corners, the bottom four first, each four counter-clockwise from
// (+x, +y).
inline constexpr double kCinderLengthM = 0.39, kCinderWidthM = 0.19, kCinderHeightM = 0.19;
TargetModel cinder_block();

// A box length_m (x) by width_m (y) by height_m (z) centred on the origin; features: the eight
// corners, bottom four then top four, each counter-clockwise from (+x, +y).
TargetModel box_target(double length_m, double width_m, double height_m);

// A cylinder lying along x, length_m long, centred on the origin. Features per end cap
// (+x end first): the rim's top point and its two side points (+y, then -y).
TargetModel cylinder_target(double length_m, double diameter_m, int segments = 24);

}  // namespace sb::sim
