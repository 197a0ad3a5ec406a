// Reference paths an ROV flies to inspect a target with a forward-looking sonar.
//
//   orbit  circle of radius_m round centre_m at a constant angular speed, the bow facing the
//          centre (the target stays on the sonar boresight);
//   pass   straight line from start_m to end_m at speed_mps, the bow along the line or towards
//          target_m; the reference stops at end_m and holds there;
//   hover  station keeping at point_m with a fixed heading; any drift comes from the water current
//          the vehicle's controller fights (rov.hpp).
//
// All three fly at one height, z = surface_z_m - depth_m, in the world frame (x east, y north,
// z up). Headings are yaw about world z, counter-clockwise from east. The reference is level
// (roll = pitch = 0): the vehicle's attitude comes from its dynamics.
//
// The scenario block (add_inspection_schema), every key with its unit:
//
//   inspection:
//     kind: orbit                  # orbit | pass | hover
//     depth_m: 2.0                 # below the surface
//     surface_z_m: 0.0             # world z of the water surface
//     orbit: {centre_m: [0, 0], radius_m: 3, angular_speed_deg_s: 6, start_angle_deg: -90}
//     pass: {start_m: [-5, -3], end_m: [5, -3], speed_mps: 0.25, facing: along, target_m: [0, 0]}
//     hover: {point_m: [0, -3], heading_deg: 90}
#pragma once

#include <Eigen/Core>
#include <string>

#include "core/geometry/se3.hpp"
#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"

namespace sb::sim {

enum class InspectionKind { Orbit, Pass, Hover };
enum class PassFacing { Along, Target };

struct InspectionPathParams {
  InspectionKind kind = InspectionKind::Hover;
  double depth_m = 2.0;      // vehicle depth below the surface, metres (default 2 m)
  double surface_z_m = 0.0;  // world z of the water surface, metres (default 0)
  // Every kind may bob: depth(t) = depth_m + depth_amplitude_m sin(2 pi t / depth_period_s), so
  // that the sonar sees the target from several heights (the elevation ASFM must recover).
  double depth_amplitude_m = 0.0;  // default 0: level
  double depth_period_s = 20.0;    // must be > 0

  // Orbit.
  Eigen::Vector2d orbit_centre_m = Eigen::Vector2d::Zero();  // world (x, y) of the target
  double orbit_radius_m = 3.0;                               // default 3 m; must be > 0
  // Signed: positive flies counter-clockwise seen from above (default 6 deg/s, a 60 s lap).
  double orbit_angular_speed_rad_s = geom::deg2rad(6.0);
  // Bearing of the vehicle from the centre at t = 0, counter-clockwise from east (default -90 deg:
  // south of the centre, facing north).
  double orbit_start_angle_rad = geom::deg2rad(-90.0);

  // Pass.
  Eigen::Vector2d pass_start_m = Eigen::Vector2d(-5.0, -3.0);  // world (x, y) of A
  Eigen::Vector2d pass_end_m = Eigen::Vector2d(5.0, -3.0);     // world (x, y) of B; != A
  double pass_speed_mps = 0.25;                                // along A -> B, must be > 0
  PassFacing pass_facing = PassFacing::Along;
  Eigen::Vector2d pass_target_m = Eigen::Vector2d::Zero();  // facing Target: looked at

  // Hover.
  Eigen::Vector2d hover_point_m = Eigen::Vector2d(0.0, -3.0);  // world (x, y)
  double hover_heading_rad = geom::deg2rad(90.0);              // yaw, default 90 deg (north)
};

// World z of the path at t = 0 (the mean height): surface_z_m - depth_m.
double inspection_height_m(const InspectionPathParams& path);
// World z of the path at time t_s, the bob included.
double inspection_height_m(const InspectionPathParams& path, double t_s);

// The reference body pose (body -> world) at time t_s >= 0 (t_s < 0 gives the pose at 0): level,
// heading as described above. Throws std::invalid_argument on a radius or speed <= 0 or a pass
// whose start and end coincide (inspection_params already rejects them in scenarios).
geom::Pose inspection_reference(const InspectionPathParams& path, double t_s);

// Seconds the path takes: one orbit lap, the pass from A to B, 0 for hover.
double inspection_duration_s(const InspectionPathParams& path);

// Adds the keys above to `section` (the schema of the `inspection` block, not its parent).
void add_inspection_schema(scenario::Section& section);

// The parameters of a validated `inspection` block (degrees converted to radians). Throws
// InputError naming file:line:column for what the schema cannot check: a point that is not two
// numbers [x, y], a pass whose start and end coincide, a pass facing a target that lies on it.
// `key_path` is the block's dotted path in the scenario ("sonar.path"), for the messages.
InspectionPathParams inspection_params(const scenario::Value& resolved_inspection_block,
                                       const std::string& key_path = "inspection");

}  // namespace sb::sim
