#include "sim/lidar/sensor_spec.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"

namespace sb::sim {

namespace {

using scenario::Section;
using scenario::Value;

const Section& spec_schema() {
  static const Section schema = [] {
    Section s("a spinning multi-beam LIDAR");
    s.add_required_string("name", "short name, the file stem (hdl32e)");
    s.add_string("model", "", "human-readable model name");
    Section& lasers = s.add_section("lasers", "the beam table, by laser id");
    lasers.add_float_list("elevation_deg", {}, "deg", "elevation of each laser, positive up")
        .range(-90.0, 90.0);
    lasers
        .add_float_list("azimuth_offset_deg", {}, "deg",
                        "azimuth of each laser relative to the head; empty = all 0")
        .range(-180.0, 180.0);
    lasers
        .add_int("firing_blocks", 1,
                 "the table splits into this many consecutive blocks that fire in parallel; laser "
                 "k of each block fires at k * laser_spacing_us")
        .range(1, 16);
    Section& timing = s.add_section("timing", "firing schedule and spin");
    timing.add_float("laser_spacing_us", 1.152, "us", "time between two lasers of a block")
        .range(0.0, 1e3);
    timing.add_float("firing_cycle_us", 46.08, "us", "one firing of every laser").range(1e-3, 1e5);
    timing.add_float("rotation_rate_hz", 10.0, "hz", "revolutions per second").range(1.0, 50.0);
    Section& range = s.add_section("range", "range limits and resolution");
    range.add_float("min_range_m", 0.05, "m", "closest return").range(0.0, 100.0);
    range.add_float("max_range_m", 100.0, "m", "farthest return").range(0.1, 1000.0);
    range.add_float("resolution_m", 0.002, "m", "quantum of the reported range; 0 = none")
        .range(0.0, 0.1);
    Section& beam = s.add_section("beam", "beam shape");
    beam.add_float("divergence_mrad", 2.0, "mrad", "full angle of the beam cone").range(0.0, 50.0);
    Section& noise = s.add_section("noise", "range noise");
    noise.add_float("range_sigma_m", 0.02, "m", "Gaussian range noise").range(0.0, 1.0);
    noise.add_float("laser_bias_sigma_m", 0.01, "m", "spread of the per-laser offsets")
        .range(0.0, 1.0);
    noise.add_int("bias_seed", 0, "seed of the per-laser offsets").range(0.0, 1e18);
    Section& intensity = s.add_section("intensity", "intensity model (sensor_spec.hpp)");
    intensity.add_float("diffuse_scale", 100.0, "", "counts of a white Lambertian target")
        .range(0.0, 255.0);
    intensity.add_float("specular_scale", 255.0, "", "counts of a mirror seen along its normal")
        .range(0.0, 1e4);
    intensity.add_float("specular_exponent", 50.0, "", "Phong exponent").range(1.0, 1e4);
    intensity.add_float("reference_range_m", 10.0, "m", "no fall-off closer than this")
        .range(0.01, 1000.0);
    intensity.add_float("range_exponent", 0.5, "", "fall-off exponent beyond it").range(0.0, 4.0);
    Section& drop = s.add_section("drop", "ray-drop model (sensor_spec.hpp)");
    drop.add_float("base_probability", 0.005, "", "drop regardless of the target").range(0.0, 1.0);
    drop.add_float("detection_threshold", 0.004, "", "relative power detected half of the time")
        .range(1e-12, 1e6);
    drop.add_float("detection_softness", 0.3, "", "logistic width in ln(power); 0 = hard")
        .range(0.0, 10.0);
    return s;
  }();
  return schema;
}

std::vector<double> degrees_to_radians(const std::vector<double>& deg) {
  std::vector<double> rad(deg.size());
  for (std::size_t i = 0; i < deg.size(); ++i) rad[i] = geom::deg2rad(deg[i]);
  return rad;
}

}  // namespace

int LidarSpec::firings_per_revolution() const {
  // The small epsilon keeps 1 / (10 Hz * 46.08 us) = 2170.14 from flooring wrongly on rounding.
  return static_cast<int>(std::floor(1.0 / (rotation_rate_hz * firing_cycle_s) + 1e-9));
}

double LidarSpec::min_elevation_rad() const {
  return elevation_rad.empty() ? 0.0
                               : *std::min_element(elevation_rad.begin(), elevation_rad.end());
}

double LidarSpec::max_elevation_rad() const {
  return elevation_rad.empty() ? 0.0
                               : *std::max_element(elevation_rad.begin(), elevation_rad.end());
}

LidarSpec load_lidar_spec(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError::in_file(path.string(), "no such LIDAR spec file");
  }
  const Value doc = scenario::load_yaml_file(path);
  const Value v = scenario::validate(doc, spec_schema());

  LidarSpec spec;
  spec.source = path.string();
  spec.name = v.at("name").as_string();
  spec.model = v.at("model").as_string();

  const Value& lasers = v.at("lasers");
  const Value& elevation = lasers.at("elevation_deg");
  spec.elevation_rad = degrees_to_radians(elevation.as_doubles());
  const int n = spec.laser_count();
  if (n == 0) throw error_at(lasers, "'elevation_deg' must list the elevation of every laser");
  const Value& az = lasers.at("azimuth_offset_deg");
  spec.azimuth_offset_rad = degrees_to_radians(az.as_doubles());
  if (spec.azimuth_offset_rad.empty()) spec.azimuth_offset_rad.assign(n, 0.0);
  if (spec.laser_count() != static_cast<int>(spec.azimuth_offset_rad.size())) {
    throw error_at(az, "'azimuth_offset_deg' has " +
                           std::to_string(spec.azimuth_offset_rad.size()) +
                           " entries but 'elevation_deg' has " + std::to_string(n) +
                           "; give one per laser or none");
  }
  const Value& blocks_value = lasers.at("firing_blocks");
  const int blocks = static_cast<int>(blocks_value.as_int());
  if (n % blocks != 0) {
    throw error_at(blocks_value, "'firing_blocks' is " + std::to_string(blocks) +
                                     " but the table has " + std::to_string(n) +
                                     " lasers; the blocks must be of equal size");
  }

  const Value& timing = v.at("timing");
  const double spacing_s = timing.at("laser_spacing_us").as_double() * 1e-6;
  spec.firing_cycle_s = timing.at("firing_cycle_us").as_double() * 1e-6;
  spec.rotation_rate_hz = timing.at("rotation_rate_hz").as_double();
  const int per_block = n / blocks;
  if (spacing_s * per_block > spec.firing_cycle_s * (1.0 + 1e-9)) {
    throw error_at(timing.at("firing_cycle_us"),
                   "'firing_cycle_us' is shorter than the " + std::to_string(per_block) +
                       " lasers of a block take at 'laser_spacing_us' apart (" +
                       std::to_string(spacing_s * per_block * 1e6) + " us)");
  }
  spec.firing_offset_s.resize(n);
  for (int i = 0; i < n; ++i) spec.firing_offset_s[i] = (i % per_block) * spacing_s;

  const Value& range = v.at("range");
  spec.min_range_m = range.at("min_range_m").as_double();
  spec.max_range_m = range.at("max_range_m").as_double();
  spec.range_resolution_m = range.at("resolution_m").as_double();
  if (!(spec.max_range_m > spec.min_range_m)) {
    throw error_at(range.at("max_range_m"), "'max_range_m' must exceed 'min_range_m' (" +
                                                std::to_string(spec.min_range_m) + " m)");
  }
  spec.beam_divergence_rad = v.at("beam").at("divergence_mrad").as_double() * 1e-3;

  const Value& noise = v.at("noise");
  spec.noise.range_sigma_m = noise.at("range_sigma_m").as_double();
  spec.noise.laser_bias_sigma_m = noise.at("laser_bias_sigma_m").as_double();
  spec.noise.bias_seed = static_cast<std::uint64_t>(noise.at("bias_seed").as_int());

  const Value& in = v.at("intensity");
  spec.intensity.diffuse_scale = in.at("diffuse_scale").as_double();
  spec.intensity.specular_scale = in.at("specular_scale").as_double();
  spec.intensity.specular_exponent = in.at("specular_exponent").as_double();
  spec.intensity.reference_range_m = in.at("reference_range_m").as_double();
  spec.intensity.range_exponent = in.at("range_exponent").as_double();

  const Value& drop = v.at("drop");
  spec.drop.base_probability = drop.at("base_probability").as_double();
  spec.drop.detection_threshold = drop.at("detection_threshold").as_double();
  spec.drop.detection_softness = drop.at("detection_softness").as_double();
  return spec;
}

std::vector<std::string> lidar_spec_names(const std::filesystem::path& models_dir) {
  std::vector<std::string> names;
  const auto dir = models_dir / "sensors";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return names;
  // The folder holds sonar specs too: a LIDAR spec is the one with a top-level `lasers:` block.
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::string line;
    bool lidar = false;
    while (!lidar && std::getline(in, line)) lidar = line.rfind("lasers:", 0) == 0;
    if (lidar) names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path find_lidar_spec(const std::string& name,
                                      const std::filesystem::path& models_dir) {
  const auto path = models_dir / "sensors" / (name + ".yaml");
  if (std::filesystem::is_regular_file(path)) return path;
  const std::vector<std::string> names = lidar_spec_names(models_dir);
  std::string known;
  for (const auto& k : names) known += (known.empty() ? "" : ", ") + k;
  std::string msg = "unknown LIDAR '" + name + "'; known: " + (known.empty() ? "none" : known);
  const std::string near = scenario::nearest(name, names);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  throw InputError::in_file((models_dir / "sensors").string(), msg);
}

}  // namespace sb::sim
