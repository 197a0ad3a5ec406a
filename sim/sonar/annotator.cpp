#include "sim/sonar/annotator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "core/geometry/sonar_polar.hpp"

namespace sb::sim {

namespace {

constexpr int kMaxRedraws = 64;

SonarClick click_at(const SonarPing& ping, int feature, double beam, double bin) {
  SonarClick c;
  c.feature = feature;
  c.beam = std::clamp(beam, 0.0, static_cast<double>(ping.beams() - 1));
  c.bin = std::clamp(bin, 0.0, static_cast<double>(ping.range_bins() - 1));
  c.bearing_rad = geom::bearing_of_beam(ping, c.beam);
  c.range_m = geom::range_of_bin(ping, c.bin);
  return c;
}

}  // namespace

Eigen::Vector2i brightest_near(const SonarPing& ping, double beam, double bin, double radius_px) {
  const int cols = static_cast<int>(ping.beams()), rows = static_cast<int>(ping.range_bins());
  const double cb = std::clamp(beam, 0.0, static_cast<double>(cols - 1));
  const double cr = std::clamp(bin, 0.0, static_cast<double>(rows - 1));
  const int reach = static_cast<int>(std::floor(radius_px));
  const int c0 = static_cast<int>(std::lround(cb)), r0 = static_cast<int>(std::lround(cr));
  Eigen::Vector2i best(c0, r0);
  float best_value = ping.intensity(r0, c0);
  for (int y = std::max(0, r0 - reach); y <= std::min(rows - 1, r0 + reach); ++y) {
    for (int x = std::max(0, c0 - reach); x <= std::min(cols - 1, c0 + reach); ++x) {
      const double dx = x - cb, dy = y - cr;
      if (dx * dx + dy * dy > radius_px * radius_px) continue;
      const float v = ping.intensity(y, x);
      if (v > best_value ||
          (v == best_value && (y < best.y() || (y == best.y() && x < best.x())))) {
        best_value = v;
        best = Eigen::Vector2i(x, y);
      }
    }
  }
  return best;
}

SonarAnnotation annotate(const SonarFrame& frame, std::size_t frame_index,
                         const AnnotatorOptions& options, RandomStream& rng) {
  if (!frame.has_truth || !frame.labelled) {
    throw InputError("frame " + std::to_string(frame_index) +
                     " has no ground truth: the simulated annotator clicks simulated frames "
                     "labelled by label_frame, not real ones");
  }
  if (options.seconds_std < 0.0 || options.seconds_min < 0.0 || options.click_sigma_px < 0.0 ||
      options.misclick_search_px < 0.0 || !(options.seconds_mean >= options.seconds_min)) {
    throw std::invalid_argument(
        "annotate: seconds_std, seconds_min, click_sigma_px and misclick_search_px must be >= 0 "
        "and seconds_mean >= seconds_min");
  }
  const SonarPing& ping = frame.ping;
  if (ping.beams() == 0 || ping.range_bins() == 0 || !ping.consistent()) {
    throw std::invalid_argument("annotate: frame " + std::to_string(frame_index) +
                                " has an empty ping or tables that disagree with its image");
  }

  SonarAnnotation out;
  out.frame = frame_index;
  double seconds = rng.normal(options.seconds_mean, options.seconds_std);
  for (int i = 0; i < kMaxRedraws && seconds < options.seconds_min; ++i) {
    seconds = rng.normal(options.seconds_mean, options.seconds_std);
  }
  out.duration_s = std::max(seconds, options.seconds_min);

  for (const SonarFeatureTruth& f : frame.features) {
    if (!f.in_view) continue;
    const double beam = geom::beam_of_bearing(ping, f.bearing_rad);
    const double bin = geom::bin_of_range(ping, f.range_m);
    if (f.visible) {
      const double db = rng.normal(0.0, options.click_sigma_px);
      const double dr = rng.normal(0.0, options.click_sigma_px);
      out.clicks.push_back(click_at(ping, f.feature, beam + db, bin + dr));
    } else if (!frame.informative) {
      const Eigen::Vector2i p = brightest_near(ping, beam, bin, options.misclick_search_px);
      out.clicks.push_back(click_at(ping, f.feature, p.x(), p.y()));
    }
  }
  return out;
}

}  // namespace sb::sim
