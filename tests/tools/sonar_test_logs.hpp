// Small sonar logs the tool tests write for the commands to read.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "core/io/sonar_image_log.hpp"
#include "core/types/sonar_frame.hpp"

namespace sb::test {

// Labelled 8 x 8 frames of constant intensity 10 k (frame k; frame 0 is all 0), stamped 0.1 s
// apart, written as an image log: a DCT + SVM scorer trains on them in a second.
inline void write_labelled_log(const std::filesystem::path& dir, const std::vector<bool>& labels) {
  std::vector<SonarFrame> frames(labels.size());
  for (std::size_t k = 0; k < labels.size(); ++k) {
    SonarPing& p = frames[k].ping;
    p.stamp_s = 0.1 * static_cast<double>(k);
    for (int c = 0; c < 8; ++c) p.bearings_rad.push_back(-0.35f + 0.1f * static_cast<float>(c));
    for (int i = 0; i < 8; ++i) p.ranges_m.push_back(1.0f + 0.5f * static_cast<float>(i));
    p.intensity = SonarPing::Image::Constant(8, 8, static_cast<float>(10 * k));
    frames[k].labelled = true;
    frames[k].informative = labels[k];
  }
  io::write_sonar_image_log(dir, frames);
}

}  // namespace sb::test
