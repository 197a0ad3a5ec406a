// A simulated sonar operator: clicks the features of a labelled frame in the polar image and
// takes a human's time to do it.
//
// On every frame the operator clicks each visible feature at its true pixel plus Gaussian hand
// noise. On a frame that is not informative the operator also clicks the features that are in
// view but not visible, at the brightest pixel near where each truly is (speckle or a multipath
// ghost taken for the feature): a mis-click. Features out of view are never clicked. The time per
// frame is Gaussian (the seed measured 2.63 +- 0.23 s for the X target), truncated below.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "core/random/stream.hpp"
#include "core/types/sonar_frame.hpp"

namespace sb::sim {

struct AnnotatorOptions {
  double seconds_mean = 2.63;   // time per frame, mean (s)
  double seconds_std = 0.23;    // and standard deviation (s)
  double seconds_min = 0.5;     // draws below this are drawn again (s)
  double click_sigma_px = 1.0;  // hand noise per image axis (pixels, beam and bin)
  // A mis-click lands on the brightest pixel within this radius (pixels, a disc) of the feature's
  // true pixel.
  double misclick_search_px = 15.0;
};

// The annotation of `frame` (labelled by label_frame), stamped with `frame_index`. Clicks follow
// the feature order; pixel positions are clamped into the image and their range and bearing read
// from the ping's tables. Draws from `rng` only (same seed, same clicks).
// Throws InputError when the frame has no ground truth (a real frame needs a real operator) and
// std::invalid_argument for negative options or a ping whose tables disagree with its image.
SonarAnnotation annotate(const SonarFrame& frame, std::size_t frame_index,
                         const AnnotatorOptions& options, RandomStream& rng);

// The brightest pixel (beam, bin) within `radius_px` (a disc) of pixel (beam, bin), the centre
// clamped into the image first; the first in row-major order on a tie.
Eigen::Vector2i brightest_near(const SonarPing& ping, double beam, double bin, double radius_px);

}  // namespace sb::sim
