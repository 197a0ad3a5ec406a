#include "tools/runners/lidar_setup.hpp"

#include <algorithm>
#include <cstdlib>

#include "core/error.hpp"
#include "sim/lidar/sensor_spec.hpp"
#include "sim/world/mesh_io.hpp"

namespace sb::tools {

namespace {

using scenario::error_at;

std::filesystem::path spec_path(const scenario::Value& lidar) {
  const std::string file = lidar.at("sensor_file").as_string();
  if (!file.empty()) return file;
  try {
    return sim::find_lidar_spec(lidar.at("sensor").as_string(), models_dir());
  } catch (const InputError& e) {
    throw error_at(lidar.at("sensor"), e.what());
  }
}

geom::Pose mount_of(const scenario::Value& lidar) {
  const Eigen::Vector3d xyz = lidar.at("mount_xyz_m").as_vector3();
  const Eigen::Vector3d rpy = lidar.at("mount_rpy_deg").as_vector3();
  geom::Pose m = geom::Pose::Identity();
  m.linear() =
      geom::from_euler_rpy(geom::deg2rad(rpy.x()), geom::deg2rad(rpy.y()), geom::deg2rad(rpy.z()));
  m.translation() = xyz;
  return m;
}

sim::LidarSimOptions options_of(const scenario::Value& o) {
  sim::LidarSimOptions s;
  s.rolling_shutter = o.at("rolling_shutter").as_bool();
  s.range_noise = o.at("range_noise").as_bool();
  s.range_quantisation = o.at("range_quantisation").as_bool();
  s.ray_drop = o.at("ray_drop").as_bool();
  s.intensity_quantisation = o.at("intensity_quantisation").as_bool();
  s.beam_divergence_samples = static_cast<int>(o.at("beam_divergence_samples").as_int());
  s.return_mode = o.at("return_mode").as_string() == "last" ? sim::LidarReturnMode::kLast
                                                            : sim::LidarReturnMode::kStrongest;
  s.spurious_return_rate = o.at("spurious_return_rate").as_double();
  s.training_noise = o.at("training_noise").as_bool();
  s.training_noise_fraction = o.at("training_noise_fraction").as_double();
  s.firing_stride = static_cast<int>(o.at("firing_stride").as_int());
  s.threads = static_cast<int>(o.at("threads").as_int());
  return s;
}

const std::vector<std::string>& class_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (int c = 0; c <= static_cast<int>(sim::ObjectClass::kFurniture); ++c) {
      n.push_back(sim::class_name(static_cast<sim::ObjectClass>(c)));
    }
    return n;
  }();
  return names;
}

sim::ObjectClass class_of(const std::string& name) {
  const auto& names = class_names();
  const auto it = std::find(names.begin(), names.end(), name);
  return static_cast<sim::ObjectClass>(it - names.begin());
}

sim::Mesh load_object_mesh(const scenario::Value& object) {
  const scenario::Value& file = object.at("mesh");
  try {
    return sim::load_mesh(file.as_string());
  } catch (const InputError& e) {
    throw error_at(file, std::string("mesh of this object: ") + e.what());
  } catch (const std::exception& e) {
    throw error_at(file, std::string("mesh of this object: ") + e.what());
  }
}

geom::Pose object_pose(const scenario::Value& object) {
  const Eigen::Vector3d xyz = object.at("xyz_m").as_vector3();
  const Eigen::Vector3d rpy = object.at("rpy_deg").as_vector3();
  geom::Pose p = geom::Pose::Identity();
  p.linear() =
      geom::from_euler_rpy(geom::deg2rad(rpy.x()), geom::deg2rad(rpy.y()), geom::deg2rad(rpy.z()));
  p.translation() = xyz;
  return p;
}

}  // namespace

std::filesystem::path models_dir() {
  if (const char* env = std::getenv("STATEBENCH_MODELS")) return env;
  return STATEBENCH_MODELS_DIR;
}

void add_lidar_sections(scenario::Section& top) {
  sim::add_world_schema(top.add_section("world", "the procedural world the sensor sees"));
  sim::add_platform_schema(top.add_section("platform", "what carries the sensor, and its route"));
  scenario::Section& obj = top.add_list("objects", "meshes of your own placed in the world");
  obj.add_required_path("mesh", "OBJ or PLY mesh file, metres");
  obj.add_vector3("xyz_m", 0, 0, 0, "m", "position in the world").range(-1e5, 1e5);
  obj.add_vector3("rpy_deg", 0, 0, 0, "deg", "roll, pitch, yaw").range(-360, 360);
  obj.add_choice("class", class_names(), "building", "semantic class of its points");
  obj.add_float("reflectivity", 0.4, "", "diffuse reflectance").range(0.0, 1.0);
  obj.add_float("specular", 0.0, "", "mirror-like fraction").range(0.0, 1.0);
  scenario::Section& l = top.add_section("lidar", "the LIDAR, its mount and the sweeps");
  l.add_string("sensor", "hdl64e_s2", "spec name in models/sensors (hdl32e, hdl64e_s2, vlp16)");
  l.add_path("sensor_file", "", "a spec file of your own; overrides 'sensor'");
  l.add_vector3("mount_xyz_m", 0.0, 0.0, 1.73, "m", "sensor position on the platform")
      .range(-10.0, 10.0);
  l.add_vector3("mount_rpy_deg", 0.0, 0.0, 0.0, "deg", "sensor roll, pitch, yaw on the platform")
      .range(-180.0, 180.0);
  l.add_int("sweeps", 10, "revolutions to simulate").range(1, 1e6);
  l.add_float("start_s", 1.0, "s", "time of the first sweep on the platform's trajectory")
      .range(0.0, 1e6);
  scenario::Section& o = l.add_section("options", "effects of the simulation");
  o.add_bool("rolling_shutter", true, "cast each firing from the pose at its own time");
  o.add_bool("range_noise", true, "Gaussian range noise and per-laser bias");
  o.add_bool("range_quantisation", true, "ranges rounded to the device's resolution");
  o.add_bool("ray_drop", true, "returns lost by incidence, range and reflectivity");
  o.add_bool("intensity_quantisation", true, "intensities rounded to 0..255 counts");
  o.add_int("beam_divergence_samples", 1, "rays per beam across its divergence cone").range(1, 64);
  o.add_choice("return_mode", {"strongest", "last"}, "strongest", "which sample a beam reports");
  o.add_float("spurious_return_rate", 0.0, "", "fraction of beams with a spurious return")
      .range(0.0, 1.0);
  o.add_bool("training_noise", false, "add uniform noise points in the field of view (DAE)");
  o.add_float("training_noise_fraction", 0.15, "", "noise points as a fraction of the scan")
      .range(0.0, 10.0);
  o.add_int("firing_stride", 1, "keep every n-th firing (fast tests)").range(1, 1000);
  o.add_int("threads", 2, "threads casting rays; results do not depend on it").range(0, 256);
}

void check_lidar_sections(const scenario::Value& resolved) {
  const scenario::Value& lidar = resolved.at("lidar");
  sim::load_lidar_spec(spec_path(lidar));
  const scenario::Value& world = resolved.at("world");
  if (world.at("kind").as_string() == "campus") {
    const scenario::Value& lo = world.at("campus").at("building_height_min_m");
    const scenario::Value& hi = world.at("campus").at("building_height_max_m");
    if (lo.as_double() > hi.as_double()) {
      throw error_at(lo, "world.campus.building_height_min_m " + lo.text() +
                             " is above building_height_max_m " + hi.text());
    }
  }
  sim::check_platform(resolved.at("platform"));
  for (const auto& object : resolved.at("objects").items()) load_object_mesh(object);
}

geom::Pose LidarSetup::platform_pose(double t_s) const {
  const Trajectory& gt = platform.ground_truth;
  return gt.at(std::clamp(t_s, gt.stamps_s.front(), gt.stamps_s.back()));
}

std::unique_ptr<LidarSetup> make_lidar_setup(const scenario::Value& resolved,
                                             const RandomStream& root, int threads) {
  auto setup = std::make_unique<LidarSetup>();
  const scenario::Value& lidar = resolved.at("lidar");
  sim::LidarSimOptions options = options_of(lidar.at("options"));
  if (threads > 0) options.threads = threads;
  setup->built = sim::build_world(resolved.at("world"), setup->world);
  for (const auto& object : resolved.at("objects").items()) {
    const std::string file = object.at("mesh").as_string();
    setup->world.add_static(
        load_object_mesh(object), object_pose(object),
        sim::ObjectInfo{std::filesystem::path(file).stem().string(),
                        class_of(object.at("class").as_string()),
                        sim::Material{static_cast<float>(object.at("reflectivity").as_double()),
                                      static_cast<float>(object.at("specular").as_double())}});
  }
  setup->platform = sim::simulate_platform(resolved.at("platform"), setup->built.ground,
                                           root.substream("platform"));
  setup->lidar = std::make_unique<sim::LidarSimulator>(sim::load_lidar_spec(spec_path(lidar)),
                                                       mount_of(lidar), options);
  setup->sweeps = static_cast<std::size_t>(lidar.at("sweeps").as_int());
  setup->start_s = lidar.at("start_s").as_double();
  setup->sweep_s = setup->lidar->sweep_duration_s();
  const double end = setup->sweep_start_s(setup->sweeps);
  const double gt_end = setup->platform.ground_truth.stamps_s.back();
  if (end > gt_end) {
    const auto& o = lidar.at("sweeps").origin();
    throw InputError::at_line(o.file, o.line, o.column,
                              std::to_string(setup->sweeps) + " sweeps from start_s end at " +
                                  std::to_string(end) + " s, after the platform's trajectory (" +
                                  std::to_string(gt_end) + " s); fewer sweeps or a longer route");
  }
  return setup;
}

Scan simulate_sweep(LidarSetup& setup, std::size_t k, const RandomStream& root) {
  const double t0 = setup.sweep_start_s(k);
  setup.world.prepare(t0, t0 + setup.sweep_s, 2);
  const RandomStream stream = root.substream("lidar/sweep").substream(std::to_string(k));
  Scan scan = setup.lidar->sweep(
      setup.world, [&setup](double t) { return setup.platform_pose(t); }, t0, stream, k);
  scan.index = k;
  scan.stamp_s = t0;
  return scan;
}

}  // namespace sb::tools
