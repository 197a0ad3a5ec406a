// A small fixed sonar log for the sonar fuzz targets: `count` frames of 16 beams (120 deg) x 20
// range bins (0..10 m), stamps 0.1 s apart, with navigation and labels, so that the image-log
// writer emits every optional column and the annotation reader has frames to look clicks up in.
#pragma once

#include <cmath>
#include <vector>

#include "core/types/sonar_frame.hpp"

namespace sb::fuzz {

inline std::vector<SonarFrame> small_sonar_log(std::size_t count) {
  constexpr int kBeams = 16;
  constexpr int kBins = 20;
  const double fov_rad = 120.0 * M_PI / 180.0;
  std::vector<SonarFrame> frames(count);
  for (std::size_t k = 0; k < count; ++k) {
    SonarPing& ping = frames[k].ping;
    ping.stamp_s = 0.1 * static_cast<double>(k);
    ping.index = k;
    ping.intensity.resize(kBins, kBeams);
    for (int r = 0; r < kBins; ++r) {
      for (int c = 0; c < kBeams; ++c) {
        ping.intensity(r, c) = static_cast<float>((r * 13 + c * 7 + static_cast<int>(k)) % 256);
      }
    }
    for (int c = 0; c < kBeams; ++c) {
      ping.bearings_rad.push_back(static_cast<float>(-fov_rad / 2 + (c + 0.5) * fov_rad / kBeams));
    }
    for (int r = 0; r < kBins; ++r) ping.ranges_m.push_back(static_cast<float>((r + 0.5) * 0.5));
    frames[k].has_navigation = true;
    frames[k].nav_pose.translation() = Eigen::Vector3d(0.5 * static_cast<double>(k), 0.0, -2.0);
    frames[k].labelled = true;
    frames[k].informative = k % 2 == 0;
  }
  return frames;
}

}  // namespace sb::fuzz
