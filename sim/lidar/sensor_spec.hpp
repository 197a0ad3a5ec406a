// The physical model of a spinning multi-beam LIDAR (Velodyne HDL-32E, HDL-64E S2, VLP-16): beam
// geometry, firing timing, range limits and the parameters of the noise, intensity and ray-drop
// models. Loaded from a spec file in models/sensors/; a new sensor is a new file, not new code.
//
// All values are SI inside: radians, seconds, metres. The files carry the units in their key names
// (`_deg`, `_us`, `_m`, `_mrad`, `_hz`), see models/sensors/hdl32e.yaml for a commented example.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sb::sim {

// Range noise: measured range = true range + bias[laser] + N(0, range_sigma_m^2), then quantised.
struct LidarRangeNoiseSpec {
  double range_sigma_m = 0.02;       // standard deviation of the per-return Gaussian noise
  double laser_bias_sigma_m = 0.01;  // spread of the fixed per-laser offsets, drawn once
  std::uint64_t bias_seed = 0;       // seed of the stream the per-laser offsets come from
};

// Intensity (0..255 device counts) of a return from a surface of reflectivity rho, specular
// fraction s, incidence angle theta (between the beam and the surface normal) at range r:
//   I = [diffuse_scale * rho * (1 - s) * cos(theta)
//        + specular_scale * s * max(0, cos(2 theta))^specular_exponent]
//       * (reference_range_m / max(r, reference_range_m))^range_exponent,
// clamped to 0..255. The first term is Lambertian, the second a Phong lobe around the mirror
// direction (a monostatic sensor sees the mirror direction at 2 theta).
struct LidarIntensitySpec {
  double diffuse_scale =
      100.0;  // counts of a white (rho = 1) Lambertian target at normal incidence
  double specular_scale = 255.0;  // counts of a perfect mirror seen along its normal
  double specular_exponent = 50;  // Phong exponent of the specular lobe
  double reference_range_m = 10;  // no range fall-off closer than this
  double range_exponent = 0.5;    // what is left of the 1/r^2 loss after the device's compensation
};

// Ray drop: a return is detected with probability
//   p_detect = 1 / (1 + exp(-(ln P - ln detection_threshold) / detection_softness)),
// P = optical(rho, s, theta) * (reference_range_m / r)^2 the relative received power (optical is
// the bracket of the intensity model divided by diffuse_scale), and lost for any reason with
// base_probability: p_drop = 1 - (1 - base_probability) * p_detect. So returns drop at grazing
// incidence, at long range and on dark surfaces.
struct LidarDropSpec {
  double base_probability = 0.005;
  double detection_threshold = 0.004;  // relative received power detected half of the time
  double detection_softness = 0.3;     // width of the logistic in ln P; 0 = a hard threshold
};

struct LidarSpec {
  std::string name;    // short name, the file stem ("hdl32e")
  std::string model;   // human-readable ("Velodyne HDL-32E")
  std::string source;  // file it was loaded from ("" when built in code)

  std::vector<double> elevation_rad;       // by laser id; positive up
  std::vector<double> azimuth_offset_rad;  // by laser id; added to the head azimuth
  std::vector<double> firing_offset_s;     // by laser id: time of the laser within a firing cycle
  double firing_cycle_s = 46.08e-6;        // one firing of every laser
  double rotation_rate_hz = 10.0;          // revolutions per second
  double min_range_m = 0.05;
  double max_range_m = 100.0;
  double range_resolution_m = 0.002;  // quantum of the reported range; 0 = none
  double beam_divergence_rad = 2e-3;  // full angle of the beam cone

  LidarRangeNoiseSpec noise;
  LidarIntensitySpec intensity;
  LidarDropSpec drop;

  int laser_count() const { return static_cast<int>(elevation_rad.size()); }
  // Whole firing cycles in one revolution: floor(1 / (rotation_rate_hz * firing_cycle_s)).
  int firings_per_revolution() const;
  double revolution_s() const { return 1.0 / rotation_rate_hz; }
  double min_elevation_rad() const;
  double max_elevation_rad() const;
};

// Reads and checks a spec file (YAML, schema in sensor_spec.cpp). Throws sb::InputError naming
// file:line:column for unknown keys (with the nearest valid one), wrong types, out-of-range values
// and inconsistent tables (a firing sequence longer than the firing cycle, lists of the wrong
// length).
LidarSpec load_lidar_spec(const std::filesystem::path& path);

// The spec file of a sensor by name: models_dir / "sensors" / (name + ".yaml"), models_dir being
// the repository's models/ folder. Throws sb::InputError listing the known names (and the nearest
// one) when there is no such file.
std::filesystem::path find_lidar_spec(const std::string& name,
                                      const std::filesystem::path& models_dir);

// Names of the spec files in models_dir / "sensors", sorted.
std::vector<std::string> lidar_spec_names(const std::filesystem::path& models_dir);

}  // namespace sb::sim
