#include "sim/sonar/frame_truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/geometry/sonar_polar.hpp"

namespace sb::sim {

namespace {

void check(const SonarPing& ping, const FrameTruthOptions& o) {
  if (ping.beams() == 0 || ping.range_bins() == 0 || !ping.consistent()) {
    throw std::invalid_argument(
        "label_frame: the ping must hold an image with one bearing per column and one range per "
        "row; got " +
        std::to_string(ping.range_bins()) + " x " + std::to_string(ping.beams()) + " pixels, " +
        std::to_string(ping.bearings_rad.size()) + " bearings, " +
        std::to_string(ping.ranges_m.size()) + " ranges");
  }
  if (o.search_radius_px < 0 || !(o.display_range_db > 0.0) || !(o.vertical_aperture_rad > 0.0) ||
      o.min_visible_features < 0 || o.occlusion_tolerance_m < 0.0) {
    throw std::invalid_argument(
        "label_frame: search_radius_px, min_visible_features and occlusion_tolerance_m must be "
        ">= 0, display_range_db and vertical_aperture_rad > 0");
  }
}

// Brightest image value within `radius` pixels (square window) of pixel (beam, bin).
float peak_near(const SonarPing& ping, double beam, double bin, int radius) {
  const int cols = static_cast<int>(ping.beams()), rows = static_cast<int>(ping.range_bins());
  const int c = static_cast<int>(std::lround(beam)), r = static_cast<int>(std::lround(bin));
  float best = 0.0f;
  for (int y = std::max(0, r - radius); y <= std::min(rows - 1, r + radius); ++y) {
    for (int x = std::max(0, c - radius); x <= std::min(cols - 1, c + radius); ++x) {
      best = std::max(best, ping.intensity(y, x));
    }
  }
  return best;
}

}  // namespace

FrameTruthOptions frame_truth_options(const SonarSpec& spec) {
  FrameTruthOptions o;
  o.vertical_aperture_rad = spec.vertical_aperture_rad;
  o.min_range_m = spec.min_range_m;
  o.max_range_m = spec.max_range_m;
  o.display_range_db = spec.display_range_db;
  return o;
}

float noise_floor(const SonarPing& ping, int bin, int band) {
  const int rows = static_cast<int>(ping.range_bins());
  const int r0 = band > 0 ? std::clamp(bin - band, 0, rows - 1) : 0;
  const int r1 = band > 0 ? std::clamp(bin + band, 0, rows - 1) : rows - 1;
  const auto cols = static_cast<std::ptrdiff_t>(ping.beams());
  std::vector<float> values(ping.intensity.data() + r0 * cols,
                            ping.intensity.data() + (r1 + 1) * cols);
  if (values.empty()) return 0.0f;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

void label_frame(const World& world, const std::vector<Eigen::Vector3d>& features_world_m,
                 const geom::Pose& sonar_to_world, const FrameTruthOptions& options,
                 SonarFrame& frame) {
  const SonarPing& ping = frame.ping;
  check(ping, options);
  frame.true_pose = sonar_to_world;
  frame.has_truth = true;
  frame.labelled = true;
  frame.features.assign(features_world_m.size(), SonarFeatureTruth{});

  const auto [lo_bearing, hi_bearing] =
      std::minmax(ping.bearings_rad.front(), ping.bearings_rad.back());
  double min_range = options.min_range_m, max_range = options.max_range_m;
  if (!(max_range > min_range)) {
    min_range = std::min(ping.ranges_m.front(), ping.ranges_m.back());
    max_range = std::max(ping.ranges_m.front(), ping.ranges_m.back());
  }
  const double half_aperture = 0.5 * options.vertical_aperture_rad;
  const double db_per_count = options.display_range_db / 255.0;
  const geom::Pose world_to_sonar = sonar_to_world.inverse();
  const Eigen::Vector3f origin = sonar_to_world.translation().cast<float>();
  const float whole_floor =
      options.noise_band_bins > 0 ? 0.0f : noise_floor(ping, 0, options.noise_band_bins);

  // One occlusion ray per feature, cast together.
  const std::size_t n = features_world_m.size();
  std::vector<Eigen::Vector3f> origins(n, origin), directions(n, Eigen::Vector3f::UnitX());
  std::vector<double> times(n, world.window_begin_s());
  std::vector<float> ranges(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = features_world_m[i] - sonar_to_world.translation();
    ranges[i] = static_cast<float>(d.norm());
    if (ranges[i] > 0.0f) directions[i] = (d / d.norm()).cast<float>();
  }
  float far = 0.0f;
  for (float r : ranges) far = std::max(far, r);
  std::vector<RayHit> hits(n);
  if (n > 0) {
    world.intersect(origins.data(), directions.data(), times.data(), n, 0.0f,
                    far + static_cast<float>(options.occlusion_tolerance_m) + 1.0f, hits.data());
  }

  int visible = 0;
  for (std::size_t i = 0; i < n; ++i) {
    SonarFeatureTruth& f = frame.features[i];
    f.feature = static_cast<int>(i);
    f.world_m = features_world_m[i];
    const geom::SonarPolar polar = geom::sonar_polar(world_to_sonar * features_world_m[i]);
    f.range_m = polar.range_m;
    f.bearing_rad = polar.bearing_rad;
    f.elevation_rad = polar.elevation_rad;
    f.in_view = polar.range_m >= min_range && polar.range_m <= max_range &&
                polar.bearing_rad >= lo_bearing && polar.bearing_rad <= hi_bearing &&
                std::abs(polar.elevation_rad) <= half_aperture;
    f.occluded = hits[i].hit() && static_cast<double>(hits[i].range_m) <
                                      polar.range_m - options.occlusion_tolerance_m;
    const double beam = geom::beam_of_bearing(ping, polar.bearing_rad);
    const double bin = geom::bin_of_range(ping, polar.range_m);
    f.snr_db = 0.0;
    if (geom::in_image(ping, beam, bin)) {
      const float floor =
          options.noise_band_bins > 0
              ? noise_floor(ping, static_cast<int>(std::lround(bin)), options.noise_band_bins)
              : whole_floor;
      const float peak = peak_near(ping, beam, bin, options.search_radius_px);
      f.snr_db = static_cast<double>(peak - floor) * db_per_count;
    }
    f.visible = f.in_view && !f.occluded && f.snr_db >= options.snr_threshold_db;
    visible += f.visible ? 1 : 0;
  }
  frame.informative = visible >= options.min_visible_features;
}

}  // namespace sb::sim
