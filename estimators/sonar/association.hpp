// The association baseline of section 5.3.5, after Huang and Kaess: frames are proposed to the
// operator at random, without scoring them; an annotated frame is kept only when its clicks
// associate with the features already kept, otherwise it is discarded and another is proposed,
// until the minimum frame count for reconstruction is kept.
//
// Association rule (clicks_associate). A frame associates with the kept frames when
//  1. it has at least min_clicks clicks;
//  2. at least min_shared of them name a landmark that a kept frame clicked (the first kept frame
//     needs none: there is nothing to associate with yet); and
//  3. every click of an already-seen landmark is consistent with every earlier click of it: the
//     earlier click (r, theta) fixes the landmark only up to its elevation, so it is the arc
//     nav_pose_k * sonar_point(r, theta, phi), phi in [-elevation_half_aperture, +...]; projected
//     through the new frame's navigation pose, some point of the arc must fall within gate_sigmas
//     of the new click, |dr / range_sigma|^2 + |dtheta / bearing_sigma|^2 <= gate^2 (the arc is
//     sampled every elevation_step_rad).
// Clicks of landmarks no kept frame has seen are not tested (they start new landmarks). A
// mis-clicked feature (the operator names landmark j at another landmark's echo) falls off the
// arcs of j and fails rule 3.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "core/random/stream.hpp"
#include "estimators/sonar/asfm.hpp"

namespace sb::est {

struct AssociationOptions {
  int min_clicks = 3;  // rule 1, >= 1
  int min_shared = 3;  // rule 2, >= 1
  // Rule 3: the uncertainty of a predicted click, which is the click noise of both frames and the
  // navigation drift between them. Must be > 0.
  double range_sigma_m = 0.05;
  double bearing_sigma_rad = 0.015;
  double gate_sigmas = 3.0;  // > 0
  // Half the sonar's vertical aperture (a Gemini 720i: about 20 deg in all) and the sampling of
  // the elevation arc. Must be > 0.
  double elevation_half_aperture_rad = geom::deg2rad(10.0);
  double elevation_step_rad = 0.005;
  // Frames to keep before stopping; 0: min_frames_for_reconstruction of the landmarks kept so far
  // (eq. 5.2, counted once more than 3 landmarks are kept).
  int frames_needed = 0;
};

// Rules 1-3 above for `candidate` against the frames kept so far. Throws std::invalid_argument
// when an option is out of range.
bool clicks_associate(const std::vector<AsfmFrame>& kept, const AsfmFrame& candidate,
                      const AssociationOptions& options = {});

struct AssociationRun {
  std::vector<std::size_t> proposed;   // every frame shown to the operator, in order
  std::vector<std::size_t> kept;       // the frames whose clicks associated
  std::vector<AsfmFrame> kept_frames;  // their annotations, ready for solve_asfm
  bool reached = false;                // enough frames were kept before the stream's frames ran out
};

// Proposes frames 0 .. frame_count - 1 in a random order (a Fisher-Yates shuffle drawn from
// `rng`) without repeats; annotate(frame) is the operator's answer for a proposed frame. Stops
// when the kept count reaches the frames needed or every frame has been proposed. The kept frames
// may hold landmarks seen once: solve them with AsfmOptions::drop_single_view_landmarks. The same
// rng state and annotations give the same run.
AssociationRun run_association_baseline(std::size_t frame_count,
                                        const std::function<AsfmFrame(std::size_t frame)>& annotate,
                                        const AssociationOptions& options, RandomStream& rng);

}  // namespace sb::est
