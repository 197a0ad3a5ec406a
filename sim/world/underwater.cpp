#include "sim/world/underwater.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "core/random/stream.hpp"
#include "sim/world/ground.hpp"
#include "sim/world/pipe_targets.hpp"
#include "sim/world/shapes.hpp"

namespace sb::sim {

namespace {

using scenario::Section;
using scenario::Value;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr float kWallThicknessM = 0.3f;
constexpr double kAnchorSizeM = 0.5, kAnchorHeightM = 0.4;
constexpr double kMaxCellsPerSide = 2000.0;

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

double half_height(const MooredParams& m) {
  return 0.5 * (m.shape == "cylinder" ? m.diameter_m : m.height_m);
}

// Checks that the schema's ranges cannot make alone; "" when fine, else what is wrong.
std::string pool_target_problem(const PoolParams& p, std::size_t i) {
  const PipeTargetParams& t = p.targets[i];
  const PipeShape shape = pipe_shape(t.shape);
  if (!(t.arm_m > 0.0) || !(t.pipe_diameter_m > 0.0) || t.leg_height_m < 0.0) {
    return "target sizes must be positive: arm_m " + fmt(t.arm_m) + ", pipe_diameter_m " +
           fmt(t.pipe_diameter_m) + ", leg_height_m " + fmt(t.leg_height_m) + " (>= 0)";
  }
  if (t.pipe_diameter_m > 0.25 * t.arm_m) {
    return "pipe_diameter_m " + fmt(t.pipe_diameter_m) + " is more than a quarter of arm_m " +
           fmt(t.arm_m);
  }
  const double r = pipe_target_radius_m(shape, t.arm_m, t.pipe_diameter_m);
  if (std::abs(t.x_m) + r > 0.5 * p.length_m || std::abs(t.y_m) + r > 0.5 * p.width_m) {
    return "target at x_m " + fmt(t.x_m) + ", y_m " + fmt(t.y_m) + " (radius " + fmt(r) +
           " m) does not fit in the pool (length_m " + fmt(p.length_m) + ", width_m " +
           fmt(p.width_m) + ", centred on 0, 0)";
  }
  if (t.leg_height_m + t.pipe_diameter_m > p.depth_m - 0.1) {
    return "target top at leg_height_m + pipe_diameter_m = " +
           fmt(t.leg_height_m + t.pipe_diameter_m) + " m reaches the surface (depth_m " +
           fmt(p.depth_m) + ")";
  }
  return "";
}

std::string pool_problem(const PoolParams& p) {
  if (!(p.length_m > 0.0) || !(p.width_m > 0.0) || !(p.depth_m > 0.0)) {
    return "pool sizes must be positive: length_m " + fmt(p.length_m) + ", width_m " +
           fmt(p.width_m) + ", depth_m " + fmt(p.depth_m);
  }
  return "";
}

std::string bay_problem(const BayParams& b) {
  if (!(b.depth_m > 0.0) || !(b.extent_m > 0.0) || !(b.cell_m > 0.0) || b.roughness_m < 0.0 ||
      !(b.roughness_wavelength_m > 0.0) || b.slope_rad < 0.0 || b.slope_rad >= 0.5 * kPi) {
    return "bay sizes must be positive (roughness_m >= 0) and slope_deg in [0, 90)";
  }
  if (b.extent_m / b.cell_m > kMaxCellsPerSide) {
    return "extent_m / cell_m = " + fmt(b.extent_m / b.cell_m) + " cells a side; at most " +
           fmt(kMaxCellsPerSide) + " (raise cell_m)";
  }
  const double half = 0.5 * b.extent_m;
  if (std::abs(b.block_x_m) > half - 1.0 || std::abs(b.block_y_m) > half - 1.0) {
    return "the block at block_x_m " + fmt(b.block_x_m) + ", block_y_m " + fmt(b.block_y_m) +
           " must lie at least 1 m inside the floor (extent_m " + fmt(b.extent_m) + ")";
  }
  const double shallow = -b.depth_m + std::tan(b.slope_rad) * half + b.roughness_m;
  if (shallow >= 0.0) {
    return "the floor reaches the surface at the shallow (north) edge: depth_m " + fmt(b.depth_m) +
           " with slope_deg " + fmt(b.slope_rad / kDegToRad) + " over extent_m " + fmt(b.extent_m) +
           "; raise depth_m or lower slope_deg or extent_m";
  }
  return "";
}

std::string moored_problem(const MooredParams& m) {
  if (m.shape != "box" && m.shape != "cylinder") {
    return "moored shape '" + m.shape + "'; expected box or cylinder";
  }
  if (!(m.length_m > 0.0) || !(m.width_m > 0.0) || !(m.height_m > 0.0) || !(m.diameter_m > 0.0) ||
      !(m.line_diameter_m > 0.0) || !(m.extent_m > 0.0)) {
    return "moored object sizes must be positive";
  }
  const double h = half_height(m);
  if (m.object_depth_m - h < 0.2) {
    return "the moored object (object_depth_m " + fmt(m.object_depth_m) + ", half height " +
           fmt(h) + " m) breaks the surface";
  }
  if (m.floor_depth_m < m.object_depth_m + h + kAnchorHeightM + 1.0) {
    return "floor_depth_m " + fmt(m.floor_depth_m) +
           " leaves less than 1 m of line below the object (object_depth_m " +
           fmt(m.object_depth_m) + ")";
  }
  const double half = 0.5 * m.extent_m - 1.0 - 0.5 * m.length_m;
  if (std::abs(m.x_m) > half || std::abs(m.y_m) > half) {
    return "the moored object at x_m " + fmt(m.x_m) + ", y_m " + fmt(m.y_m) +
           " must lie at least 1 m inside the floor (extent_m " + fmt(m.extent_m) + ")";
  }
  return "";
}

void require(const std::string& problem) {
  if (!problem.empty()) throw std::invalid_argument(problem);
}

geom::Pose placed(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  geom::Pose pose = geom::Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = position;
  return pose;
}

Eigen::Matrix3d yaw(double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// A downward-facing horizontal rectangle at height z_m (the water surface seen from below).
Mesh horizontal_quad(double x0, double y0, double x1, double y1, double z_m) {
  Mesh m;
  const float z = static_cast<float>(z_m);
  m.vertices = {{static_cast<float>(x0), static_cast<float>(y0), z},
                {static_cast<float>(x1), static_cast<float>(y0), z},
                {static_cast<float>(x1), static_cast<float>(y1), z},
                {static_cast<float>(x0), static_cast<float>(y1), z}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}};
  return m;
}

HeightField flat_floor(double half_extent_m, double z_m) {
  HeightField hf;
  hf.x0_m = -half_extent_m;
  hf.y0_m = -half_extent_m;
  hf.nx = hf.ny = 9;
  hf.cell_m = 2.0 * half_extent_m / 8.0;
  hf.z_m.assign(81, static_cast<float>(z_m));
  return hf;
}

void add_target(UnderwaterScene& s, World& world, const TargetModel& model, const geom::Pose& pose,
                const std::string& name, const Material& material,
                const Eigen::Vector3d& centre_m) {
  const int target = static_cast<int>(s.target_names.size());
  s.target_objects.push_back(
      world.add_static(model.mesh, pose, {name, ObjectClass::kUnlabeled, material}));
  s.target_names.push_back(name);
  s.target_centres.push_back(centre_m);
  for (std::size_t i = 0; i < model.features.size(); ++i) {
    s.features.push_back(pose * model.features[i]);
    s.feature_names.push_back(name + "/" + model.feature_names[i]);
    s.feature_target.push_back(target);
  }
}

void add_surface(UnderwaterScene& s, World& world, double half_x, double half_y) {
  s.surface_z_m = 0.0;
  s.surface_object = world.add_static(
      horizontal_quad(-half_x, -half_y, half_x, half_y, 0.0), geom::Pose::Identity(),
      {"water_surface", ObjectClass::kUnlabeled, underwater_materials::kWaterSurface});
}

void build_pool(const PoolParams& p, World& world, UnderwaterScene& s) {
  namespace mat = underwater_materials;
  require(pool_problem(p));
  for (std::size_t i = 0; i < p.targets.size(); ++i) require(pool_target_problem(p, i));
  const float hx = static_cast<float>(0.5 * p.length_m), hy = static_cast<float>(0.5 * p.width_m);
  const float d = static_cast<float>(p.depth_m), t = kWallThicknessM;
  const float top = 0.5f, h = d + t + top, zc = 0.5f * (top - d - t);

  s.floor_object = world.add_static(
      box_at({0.0f, 0.0f, -d - 0.5f * t}, {2 * (hx + t), 2 * (hy + t), t}), geom::Pose::Identity(),
      {"pool_floor", ObjectClass::kGround, mat::kConcrete});
  const Eigen::Vector3f walls[4][2] = {{{hx + 0.5f * t, 0.0f, zc}, {t, 2 * (hy + t), h}},
                                       {{-hx - 0.5f * t, 0.0f, zc}, {t, 2 * (hy + t), h}},
                                       {{0.0f, hy + 0.5f * t, zc}, {2 * hx, t, h}},
                                       {{0.0f, -hy - 0.5f * t, zc}, {2 * hx, t, h}}};
  const char* wall_names[4] = {"pool_wall_east", "pool_wall_west", "pool_wall_north",
                               "pool_wall_south"};
  for (int i = 0; i < 4; ++i) {
    s.wall_objects.push_back(world.add_static(box_at(walls[i][0], walls[i][1]),
                                              geom::Pose::Identity(),
                                              {wall_names[i], ObjectClass::kWall, mat::kConcrete}));
  }
  add_surface(s, world, hx + t, hy + t);
  s.floor = flat_floor(std::max(hx, hy), -p.depth_m);
  s.floor_z_m = -p.depth_m;

  for (std::size_t i = 0; i < p.targets.size(); ++i) {
    const PipeTargetParams& tp = p.targets[i];
    const PipeShape shape = pipe_shape(tp.shape);
    const TargetModel model = pipe_target(shape, tp.arm_m, tp.pipe_diameter_m, tp.leg_height_m);
    const Eigen::Vector3d centre(tp.x_m, tp.y_m, -p.depth_m);
    add_target(s, world, model, placed(centre, yaw(tp.yaw_rad)),
               std::string(pipe_shape_name(shape)) + std::to_string(i), mat::kPvc, centre);
  }
}

void build_bay(const BayParams& b, const RandomStream& root, World& world, UnderwaterScene& s) {
  require(bay_problem(b));
  const double half = 0.5 * b.extent_m;
  GroundParams g;
  g.amplitude_m = b.roughness_m;
  g.wavelength_m = b.roughness_wavelength_m;
  g.cell_m = b.cell_m;
  s.floor = make_ground(g, -half, -half, half, half, root.substream("underwater/bay/floor"));
  const double rise = std::tan(b.slope_rad);
  for (int iy = 0; iy < s.floor.ny; ++iy) {
    const double y = s.floor.y0_m + iy * s.floor.cell_m;
    for (int ix = 0; ix < s.floor.nx; ++ix) {
      s.floor.z_m[static_cast<std::size_t>(iy * s.floor.nx + ix)] +=
          static_cast<float>(-b.depth_m + rise * y);
    }
  }
  s.floor_object =
      world.add_static(terrain_mesh(s.floor), geom::Pose::Identity(),
                       {"bay_floor", ObjectClass::kGround, underwater_materials::kMud});
  add_surface(s, world, half, half);

  // The block rests on the slope: tilted with it (about x, the floor rises along y), then yawed.
  const Eigen::Vector3d base(b.block_x_m, b.block_y_m, s.floor.at(b.block_x_m, b.block_y_m));
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(b.slope_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  if (b.target == "cinder_block") {
    add_target(s, world, cinder_block(), placed(base, tilt * yaw(b.block_yaw_rad)),
               "cinder_block", underwater_materials::kCinderBlock, base);
  } else {
    const PipeShape shape = pipe_shape(b.target);
    add_target(s, world, pipe_target(shape, 1.0, 0.05), placed(base, tilt * yaw(b.block_yaw_rad)),
               std::string(pipe_shape_name(shape)) + "0", underwater_materials::kPvc, base);
  }
  s.floor_z_m = base.z();
}

void build_moored(const MooredParams& m, World& world, UnderwaterScene& s) {
  namespace mat = underwater_materials;
  require(moored_problem(m));
  const double half = 0.5 * m.extent_m;
  s.floor = flat_floor(half, -m.floor_depth_m);
  s.floor_object = world.add_static(terrain_mesh(s.floor), geom::Pose::Identity(),
                                    {"sea_floor", ObjectClass::kGround, mat::kMud});
  add_surface(s, world, half, half);

  const Eigen::Vector3d centre(m.x_m, m.y_m, -m.object_depth_m);
  const bool box = m.shape == "box";
  const TargetModel model = box ? box_target(m.length_m, m.width_m, m.height_m)
                                : cylinder_target(m.length_m, m.diameter_m);
  add_target(s, world, model, placed(centre, yaw(m.yaw_rad)),
             box ? "moored_box" : "moored_cylinder", mat::kPaintedSteel, centre);

  const double floor_z = -m.floor_depth_m;
  s.other_objects.push_back(world.add_static(
      box_at(Eigen::Vector3d(m.x_m, m.y_m, floor_z + 0.5 * kAnchorHeightM).cast<float>(),
             Eigen::Vector3d(kAnchorSizeM, kAnchorSizeM, kAnchorHeightM).cast<float>()),
      geom::Pose::Identity(), {"anchor", ObjectClass::kUnlabeled, mat::kConcrete}));
  const Eigen::Vector3d line_top = centre - Eigen::Vector3d(0.0, 0.0, half_height(m));
  const Eigen::Vector3d line_bottom(m.x_m, m.y_m, floor_z + kAnchorHeightM);
  s.other_objects.push_back(world.add_static(pipe_mesh(line_bottom, line_top, m.line_diameter_m, 6),
                                             geom::Pose::Identity(),
                                             {"mooring_line", ObjectClass::kPole, mat::kRope}));
  s.floor_z_m = floor_z;
}

// The origin of `v`, or of `fallback` when v came from a default (no line).
InputError error_at(const Value& v, const Value& fallback, const std::string& message) {
  const scenario::Origin& o = v.origin().line > 0 ? v.origin() : fallback.origin();
  return InputError::at_line(o.file, o.line, o.column, message);
}

double num(const Value& block, const char* key) { return block.at(key).as_double(); }

}  // namespace

std::vector<std::pair<int, int>> UnderwaterScene::dimension_pairs() const {
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < features.size(); ++i) {
    for (std::size_t j = i + 1; j < features.size(); ++j) {
      if (feature_target[i] == feature_target[j]) {
        out.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
  }
  return out;
}

double dimension_sse_m2(const UnderwaterScene& scene,
                        const std::vector<Eigen::Vector3d>& estimate_m,
                        const std::vector<bool>& present) {
  const std::size_t n = scene.features.size();
  if (estimate_m.size() != n || (!present.empty() && present.size() != n)) {
    throw std::invalid_argument("dimension_sse_m2: " + std::to_string(estimate_m.size()) +
                                " estimated points for " + std::to_string(n) + " features");
  }
  double sse = 0.0;
  for (const auto& [i, j] : scene.dimension_pairs()) {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
    if (!present.empty() && !(present[a] && present[b])) continue;
    const double e = (estimate_m[a] - estimate_m[b]).norm() - scene.feature_distances_m(i, j);
    sse += e * e;
  }
  return sse;
}

void add_underwater_schema(Section& u) {
  const UnderwaterParams d;
  u.add_choice("kind", {"pool", "bay", "moored"}, d.kind, "which underwater scene");
  u.add_int("seed", static_cast<std::int64_t>(d.seed), "seed of every random choice of the scene")
      .range(0, 9.0e15);

  const PoolParams p;
  Section& ps = u.add_section("pool", "concrete pool with PVC pipe targets (kind: pool)");
  ps.add_float("length_m", p.length_m, "m", "inside length along x").range(2.0, 200.0);
  ps.add_float("width_m", p.width_m, "m", "inside width along y").range(2.0, 200.0);
  ps.add_float("depth_m", p.depth_m, "m", "water depth; the floor is at z = -depth_m")
      .range(0.5, 50.0);
  const PipeTargetParams t;
  Section& ts = ps.add_list("targets", "pipe targets (none given: one X at the centre)");
  ts.add_choice("shape", {"x", "square", "triangle", "t"}, t.shape, "pipe frame shape");
  ts.add_float("x_m", t.x_m, "m", "centre, world x").range(-100.0, 100.0);
  ts.add_float("y_m", t.y_m, "m", "centre, world y").range(-100.0, 100.0);
  ts.add_float("yaw_deg", 0.0, "deg", "rotation about z").range(-360.0, 360.0);
  ts.add_float("arm_m", t.arm_m, "m", "X: pipe length; square, triangle: side; T: bar and stem")
      .range(0.1, 10.0);
  ts.add_float("pipe_diameter_m", t.pipe_diameter_m, "m", "outer pipe diameter").range(0.005, 0.5);
  ts.add_float("leg_height_m", t.leg_height_m, "m", "legs under the pipes, 0 = on the floor")
      .range(0.0, 5.0);

  const BayParams b;
  Section& bs = u.add_section("bay", "cinder block on a sloping muddy floor (kind: bay)");
  bs.add_float("depth_m", b.depth_m, "m", "water depth at x = y = 0").range(1.0, 200.0);
  bs.add_float("slope_deg", 5.0, "deg", "floor slope, rising to the north").range(0.0, 45.0);
  bs.add_float("roughness_m", b.roughness_m, "m", "peak height of the mud's bumps").range(0.0, 1.0);
  bs.add_float("roughness_wavelength_m", b.roughness_wavelength_m, "m", "size of the largest bumps")
      .range(0.1, 100.0);
  bs.add_float("extent_m", b.extent_m, "m", "side of the square floor").range(5.0, 500.0);
  bs.add_float("cell_m", b.cell_m, "m", "floor mesh spacing").range(0.02, 5.0);
  bs.add_float("block_x_m", b.block_x_m, "m", "block centre, world x").range(-250.0, 250.0);
  bs.add_float("block_y_m", b.block_y_m, "m", "block centre, world y").range(-250.0, 250.0);
  bs.add_float("block_yaw_deg", 30.0, "deg", "block rotation about z").range(-360.0, 360.0);
  bs.add_choice("target", {"cinder_block", "x", "square", "triangle", "t"}, b.target,
                "what lies on the slope: the cinder block or a pipe target");

  const MooredParams m;
  Section& ms = u.add_section("moored", "object held in mid-water by a line (kind: moored)");
  ms.add_float("floor_depth_m", m.floor_depth_m, "m", "water depth").range(2.0, 1000.0);
  ms.add_float("object_depth_m", m.object_depth_m, "m", "depth of the object's centre")
      .range(0.3, 500.0);
  ms.add_choice("shape", {"box", "cylinder"}, m.shape, "box, or a cylinder lying along its x");
  ms.add_float("x_m", m.x_m, "m", "world x").range(-500.0, 500.0);
  ms.add_float("y_m", m.y_m, "m", "world y").range(-500.0, 500.0);
  ms.add_float("yaw_deg", 0.0, "deg", "rotation about z").range(-360.0, 360.0);
  ms.add_float("length_m", m.length_m, "m", "along the object's x").range(0.05, 20.0);
  ms.add_float("width_m", m.width_m, "m", "box: along y").range(0.05, 20.0);
  ms.add_float("height_m", m.height_m, "m", "box: along z").range(0.05, 20.0);
  ms.add_float("diameter_m", m.diameter_m, "m", "cylinder diameter").range(0.02, 10.0);
  ms.add_float("line_diameter_m", m.line_diameter_m, "m", "mooring line").range(0.001, 0.1);
  ms.add_float("extent_m", m.extent_m, "m", "side of the square floor").range(10.0, 1000.0);
}

UnderwaterParams underwater_params(const Value& v) {
  UnderwaterParams p;
  p.kind = v.at("kind").as_string();
  p.seed = static_cast<std::uint64_t>(v.at("seed").as_int());

  const Value& pool = v.at("pool");
  p.pool.length_m = num(pool, "length_m");
  p.pool.width_m = num(pool, "width_m");
  p.pool.depth_m = num(pool, "depth_m");
  const Value& targets = pool.at("targets");
  if (!targets.items().empty()) p.pool.targets.clear();
  for (const Value& t : targets.items()) {
    PipeTargetParams tp;
    tp.shape = t.at("shape").as_string();
    tp.x_m = num(t, "x_m");
    tp.y_m = num(t, "y_m");
    tp.yaw_rad = num(t, "yaw_deg") * kDegToRad;
    tp.arm_m = num(t, "arm_m");
    tp.pipe_diameter_m = num(t, "pipe_diameter_m");
    tp.leg_height_m = num(t, "leg_height_m");
    p.pool.targets.push_back(tp);
  }

  const Value& bay = v.at("bay");
  p.bay.depth_m = num(bay, "depth_m");
  p.bay.slope_rad = num(bay, "slope_deg") * kDegToRad;
  p.bay.roughness_m = num(bay, "roughness_m");
  p.bay.roughness_wavelength_m = num(bay, "roughness_wavelength_m");
  p.bay.extent_m = num(bay, "extent_m");
  p.bay.cell_m = num(bay, "cell_m");
  p.bay.block_x_m = num(bay, "block_x_m");
  p.bay.block_y_m = num(bay, "block_y_m");
  p.bay.block_yaw_rad = num(bay, "block_yaw_deg") * kDegToRad;
  p.bay.target = bay.at("target").as_string();

  const Value& moored = v.at("moored");
  p.moored.floor_depth_m = num(moored, "floor_depth_m");
  p.moored.object_depth_m = num(moored, "object_depth_m");
  p.moored.shape = moored.at("shape").as_string();
  p.moored.x_m = num(moored, "x_m");
  p.moored.y_m = num(moored, "y_m");
  p.moored.yaw_rad = num(moored, "yaw_deg") * kDegToRad;
  p.moored.length_m = num(moored, "length_m");
  p.moored.width_m = num(moored, "width_m");
  p.moored.height_m = num(moored, "height_m");
  p.moored.diameter_m = num(moored, "diameter_m");
  p.moored.line_diameter_m = num(moored, "line_diameter_m");
  p.moored.extent_m = num(moored, "extent_m");

  // Only the chosen scene's block has to be consistent.
  if (p.kind == "pool") {
    std::string problem = pool_problem(p.pool);
    if (!problem.empty()) throw error_at(pool, v, "underwater.pool: " + problem);
    for (std::size_t i = 0; i < p.pool.targets.size(); ++i) {
      problem = pool_target_problem(p.pool, i);
      if (!problem.empty()) {
        const Value& at = targets.items().empty() ? pool : targets.items()[i];
        throw error_at(at, v, "underwater.pool.targets[" + std::to_string(i) + "]: " + problem);
      }
    }
  } else if (p.kind == "bay") {
    const std::string problem = bay_problem(p.bay);
    if (!problem.empty()) throw error_at(bay, v, "underwater.bay: " + problem);
  } else if (p.kind == "moored") {
    const std::string problem = moored_problem(p.moored);
    if (!problem.empty()) throw error_at(moored, v, "underwater.moored: " + problem);
  }
  return p;
}

UnderwaterScene build_underwater(const UnderwaterParams& params, World& world) {
  UnderwaterScene s;
  s.kind = params.kind;
  const RandomStream root(params.seed);
  if (params.kind == "pool") {
    build_pool(params.pool, world, s);
  } else if (params.kind == "bay") {
    build_bay(params.bay, root, world, s);
  } else if (params.kind == "moored") {
    build_moored(params.moored, world, s);
  } else {
    throw std::invalid_argument("unknown underwater scene kind '" + params.kind +
                                "'; expected pool, bay or moored");
  }
  s.target_centre = Eigen::Vector3d::Zero();
  for (const auto& c : s.target_centres) s.target_centre += c;
  if (!s.target_centres.empty()) s.target_centre /= static_cast<double>(s.target_centres.size());
  if (params.kind == "pool") s.floor_z_m = -params.pool.depth_m;
  if (params.kind == "bay") s.floor_z_m = s.floor.at(s.target_centre.x(), s.target_centre.y());

  const auto n = static_cast<Eigen::Index>(s.features.size());
  s.feature_distances_m.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      s.feature_distances_m(i, j) =
          (s.features[static_cast<std::size_t>(i)] - s.features[static_cast<std::size_t>(j)])
              .norm();
    }
  }
  return s;
}

}  // namespace sb::sim
