// Underwater scenes for the sonar simulator, each a scenario block with its own parameters:
//   pool    a concrete pool (floor, four walls) holding PVC pipe targets shaped as X, square,
//           triangle and T, standing on the floor or on short legs
//   bay     a cinder block on a sloping, gently rough muddy floor
//   moored  a box or cylinder held in mid-water by a thin line from an anchor on a floor far
//           below (no floor near it, so no floor shadow behind it)
// Every scene has the water surface as a horizontal mirror (specular 1, reflectivity 0) at z = 0,
// so the renderer can bounce multipath off it. World frame: x east, y north, z up, metres; the
// floor lies below z = 0. Radians inside (the scenario block gives degrees, `_deg`). Everything
// random comes from RandomStream(seed) sub-streams.
//
// The `underwater:` block (add_underwater_schema adds these keys; defaults in brackets):
//   kind: pool | bay | moored [pool]
//   seed [1]
//   pool:   length_m [20] (x), width_m [10] (y), depth_m [3],
//           targets: list of {shape: x | square | triangle | t [x], x_m [0], y_m [0],
//                    yaw_deg [0], arm_m [1], pipe_diameter_m [0.05], leg_height_m [0]}
//           (an empty or missing list: one X at the centre)
//   bay:    depth_m [8] (at x = y = 0), slope_deg [5] (the floor rises to the north),
//           roughness_m [0.02], roughness_wavelength_m [2], extent_m [40], cell_m [0.25],
//           block_x_m [0], block_y_m [0], block_yaw_deg [30],
//           target: cinder_block | x | square | triangle | t [cinder_block]
//   moored: floor_depth_m [30], object_depth_m [6] (of the object's centre), shape: box |
//           cylinder [box], x_m [0], y_m [0], yaw_deg [0], length_m [1], width_m [0.5],
//           height_m [0.5] (box), diameter_m [0.4] (cylinder), line_diameter_m [0.012],
//           extent_m [80]
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"
#include "sim/world/height_field.hpp"
#include "sim/world/world.hpp"

namespace sb::sim {

// Acoustic materials at 0.7-3 MHz, assumed, not measured: rough concrete and a cinder block
// scatter diffusely; smooth PVC and painted steel are mostly mirror-like, so they return from
// edges and ends; mud absorbs; the water surface (air above) is a near-perfect mirror.
namespace underwater_materials {
inline constexpr Material kConcrete{0.50f, 0.15f};
inline constexpr Material kPvc{0.10f, 0.85f};
inline constexpr Material kWaterSurface{0.0f, 1.0f};
inline constexpr Material kMud{0.12f, 0.02f};
inline constexpr Material kCinderBlock{0.60f, 0.05f};
inline constexpr Material kPaintedSteel{0.25f, 0.70f};
inline constexpr Material kRope{0.20f, 0.0f};
}  // namespace underwater_materials

struct PipeTargetParams {
  std::string shape = "x";      // x | square | triangle | t (sim/world/pipe_targets.hpp)
  double x_m = 0.0, y_m = 0.0;  // centre of the target on the pool floor
  double yaw_rad = 0.0;         // rotation of the target frame about +z
  double arm_m = 1.0;           // X: pipe length; square, triangle: side; T: bar and stem length
  double pipe_diameter_m = 0.05;
  double leg_height_m = 0.0;  // 0: the pipes lie on the floor
};

struct PoolParams {
  double length_m = 20.0;  // inside, along x
  double width_m = 10.0;   // inside, along y
  double depth_m = 3.0;    // floor at z = -depth_m
  std::vector<PipeTargetParams> targets{PipeTargetParams{}};
};

struct BayParams {
  double depth_m = 8.0;                 // water depth at x = y = 0
  double slope_rad = 0.0872664625997;   // 5 deg; the floor rises towards +y
  double roughness_m = 0.02;            // peak height of the seeded value noise on the slope
  double roughness_wavelength_m = 2.0;  // size of its largest bumps
  double extent_m = 40.0;               // side of the square floor, centred on the origin
  double cell_m = 0.25;                 // floor mesh spacing
  double block_x_m = 0.0, block_y_m = 0.0;
  double block_yaw_rad = 0.523598775598;  // 30 deg
  // What lies on the slope at block_x/y_m: the cinder block, or a PVC pipe target
  // (x | square | triangle | t, arm 1 m, pipe 5 cm) for data of the bay without the block.
  std::string target = "cinder_block";
};

struct MooredParams {
  double floor_depth_m = 30.0;
  double object_depth_m = 6.0;  // depth of the object's centre below the surface
  std::string shape = "box";    // box | cylinder (lying along its x axis)
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  double length_m = 1.0;
  double width_m = 0.5, height_m = 0.5;  // box
  double diameter_m = 0.4;               // cylinder
  double line_diameter_m = 0.012;
  double extent_m = 80.0;  // side of the square floor and surface
};

struct UnderwaterParams {
  std::string kind = "pool";  // pool | bay | moored
  std::uint64_t seed = 1;
  PoolParams pool;
  BayParams bay;
  MooredParams moored;
};

// What a built scene tells the renderer, the platform and the scoring: the features (landmarks),
// the objects, and the true object dimensions as distances between features.
struct UnderwaterScene {
  std::string kind;
  std::vector<Eigen::Vector3d> features;        // world frame, metres; feature id = index
  std::vector<std::string> feature_names;       // "<target>/<feature>", e.g. "x0/end_1"
  std::vector<int> feature_target;              // index into target_names, per feature
  std::vector<std::string> target_names;        // "x0", "square1", "cinder_block", "moored_box"
  std::vector<int> target_objects;              // World object id, per target
  std::vector<Eigen::Vector3d> target_centres;  // per target, on the floor or the object's centre
  Eigen::Vector3d target_centre = Eigen::Vector3d::Zero();  // mean of target_centres
  double surface_z_m = 0.0;
  double floor_z_m = 0.0;  // floor height under target_centre
  HeightField floor;       // floor height over the scene (DVL bottom lock, altitude keeping)
  int floor_object = -1, surface_object = -1;
  std::vector<int> wall_objects;        // pool walls
  std::vector<int> other_objects;       // anchor and mooring line
  Eigen::MatrixXd feature_distances_m;  // true |f_i - f_j|, features x features

  double distance_m(std::size_t i, std::size_t j) const { return feature_distances_m(i, j); }
  // The known object dimensions: every pair (i < j) of features of the same target.
  std::vector<std::pair<int, int>> dimension_pairs() const;
};

// Sum over dimension_pairs() of (|e_i - e_j| - true distance)^2, in m^2: how well a
// reconstruction `estimate_m` (one point per feature id) reproduces the object's dimensions,
// independent of where it put the object. With `present`, pairs with a missing feature are
// skipped. Throws std::invalid_argument when a size differs from the feature count.
double dimension_sse_m2(const UnderwaterScene& scene,
                        const std::vector<Eigen::Vector3d>& estimate_m,
                        const std::vector<bool>& present = {});

// Adds the keys above to `section` (the `underwater:` block of a scenario).
void add_underwater_schema(scenario::Section& section);
// The typed parameters of a validated block. Throws InputError naming the file and line for
// values that the schema's ranges cannot catch alone (a target outside the pool, a diameter over
// a quarter of the arm, a block above the surface, a floor that reaches the surface).
UnderwaterParams underwater_params(const scenario::Value& resolved_block);

// Builds the scene into `world` (which may already hold objects; call world.prepare() before
// casting rays). Throws std::invalid_argument for the inconsistent parameters listed above.
UnderwaterScene build_underwater(const UnderwaterParams& params, World& world);

}  // namespace sb::sim
