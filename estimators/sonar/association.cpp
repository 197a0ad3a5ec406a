#include "estimators/sonar/association.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/geometry/sonar_polar.hpp"

namespace sb::est {

namespace {

void check_options(const AssociationOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("association: option " + std::string(name) + " = " +
                                  std::to_string(v) + "; expected a finite value > 0");
    }
  };
  if (o.min_clicks < 1 || o.min_shared < 1) {
    throw std::invalid_argument("association: min_clicks = " + std::to_string(o.min_clicks) +
                                ", min_shared = " + std::to_string(o.min_shared) +
                                "; expected both >= 1");
  }
  if (o.frames_needed < 0) {
    throw std::invalid_argument("association: frames_needed = " + std::to_string(o.frames_needed) +
                                "; expected >= 0");
  }
  positive(o.range_sigma_m, "range_sigma_m");
  positive(o.bearing_sigma_rad, "bearing_sigma_rad");
  positive(o.gate_sigmas, "gate_sigmas");
  positive(o.elevation_half_aperture_rad, "elevation_half_aperture_rad");
  positive(o.elevation_step_rad, "elevation_step_rad");
}

// Smallest squared normalised distance between `click` (seen from the sonar at world->sonar
// transform `world_to_sonar`) and the elevation arc of `earlier`, clicked from `earlier_pose`.
double arc_distance2(const geom::Pose& earlier_pose, const SonarClick& earlier,
                     const geom::Pose& world_to_sonar, const SonarClick& click,
                     const AssociationOptions& o) {
  const int steps =
      static_cast<int>(std::ceil(2.0 * o.elevation_half_aperture_rad / o.elevation_step_rad));
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= steps; ++k) {
    const double phi =
        -o.elevation_half_aperture_rad + 2.0 * o.elevation_half_aperture_rad * k / steps;
    const Eigen::Vector3d world =
        earlier_pose * geom::sonar_point(earlier.range_m, earlier.bearing_rad, phi);
    const geom::SonarPolar p = geom::sonar_polar(world_to_sonar * world);
    const double dr = (p.range_m - click.range_m) / o.range_sigma_m;
    const double db =
        std::remainder(p.bearing_rad - click.bearing_rad, 2.0 * geom::kPi) / o.bearing_sigma_rad;
    best = std::min(best, dr * dr + db * db);
  }
  return best;
}

}  // namespace

bool clicks_associate(const std::vector<AsfmFrame>& kept, const AsfmFrame& candidate,
                      const AssociationOptions& options) {
  check_options(options);
  if (static_cast<int>(candidate.clicks.size()) < options.min_clicks) return false;
  if (kept.empty()) return true;

  const geom::Pose world_to_sonar = geom::inverse(candidate.nav_pose);
  const double gate2 = options.gate_sigmas * options.gate_sigmas;
  int shared = 0;
  for (const SonarClick& click : candidate.clicks) {
    bool seen = false;
    for (const AsfmFrame& frame : kept) {
      for (const SonarClick& earlier : frame.clicks) {
        if (earlier.feature != click.feature) continue;
        seen = true;
        if (arc_distance2(frame.nav_pose, earlier, world_to_sonar, click, options) > gate2) {
          return false;
        }
      }
    }
    shared += seen ? 1 : 0;
  }
  return shared >= options.min_shared;
}

AssociationRun run_association_baseline(std::size_t frame_count,
                                        const std::function<AsfmFrame(std::size_t frame)>& annotate,
                                        const AssociationOptions& options, RandomStream& rng) {
  check_options(options);
  if (!annotate) throw std::invalid_argument("run_association_baseline: no annotator given");

  std::vector<std::size_t> order(frame_count);
  for (std::size_t i = 0; i < frame_count; ++i) order[i] = i;
  for (std::size_t i = frame_count; i > 1; --i) {
    std::swap(order[i - 1], order[static_cast<std::size_t>(rng.uniform_index(i))]);
  }

  AssociationRun run;
  std::set<int> landmarks;
  auto enough = [&]() {
    if (options.frames_needed > 0) {
      return static_cast<int>(run.kept.size()) >= options.frames_needed;
    }
    const int m = static_cast<int>(landmarks.size());
    return m > 3 && static_cast<int>(run.kept.size()) >= min_frames_for_reconstruction(m);
  };
  for (std::size_t frame : order) {
    if (enough()) break;
    run.proposed.push_back(frame);
    AsfmFrame annotation = annotate(frame);
    if (!clicks_associate(run.kept_frames, annotation, options)) continue;
    for (const SonarClick& c : annotation.clicks) landmarks.insert(c.feature);
    run.kept.push_back(frame);
    run.kept_frames.push_back(std::move(annotation));
  }
  run.reached = enough();
  return run;
}

}  // namespace sb::est
