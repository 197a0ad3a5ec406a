// Ground truth of one simulated sonar frame: where each of the scene's features falls in the
// polar image, whether the sonar can see it, and whether the frame is informative.
//
// A feature is visible when it is in view (bearing inside the ping's beams, elevation inside the
// vertical aperture, range inside the window), unoccluded (the ray from the sonar reaches it
// before anything else, within a tolerance) and bright enough (its echo stands snr_threshold_db
// above the frame's noise floor near its range). A frame is informative when at least
// min_visible_features features are visible (the seed's rule: three clear features identify a
// target).
//
// The sonar frame is x forward along the tilted boresight, y starboard, z down
// (core/types/sonar_frame.hpp): the mounting tilt is already part of the pose, so elevation is
// measured from the boresight and the aperture is symmetric about it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/sonar_frame.hpp"
#include "sim/sonar/sonar_spec.hpp"
#include "sim/world/world.hpp"

namespace sb::sim {

struct FrameTruthOptions {
  // A feature is visible when its peak echo is at least this far above the noise floor (dB).
  double snr_threshold_db = 6.0;
  // Visible features a frame needs to be informative.
  int min_visible_features = 3;
  // A ray hit closer than the feature by more than this (metres) occludes it. Covers the pipe
  // wall and the mesh's facets around a feature point.
  double occlusion_tolerance_m = 0.05;
  // The feature's echo is the brightest pixel within this many pixels (square window, both axes)
  // of its true pixel: the range blur and the beam width spread a point over a few pixels.
  int search_radius_px = 2;
  // Rows either side of the feature's row whose median is the noise floor; 0 or less: the median
  // of the whole image.
  int noise_band_bins = 25;
  // Full vertical aperture (radians), centred on the boresight.
  double vertical_aperture_rad = 0.349;
  // Range window (metres); max_range_m <= min_range_m: the extent of the ping's range table.
  double min_range_m = 0.0;
  double max_range_m = 0.0;
  // Echo levels over the noise floor span this many dB across image values 0..255.
  double display_range_db = 60.0;
};

// The options for a sonar as specified: its aperture, range window and log compression.
FrameTruthOptions frame_truth_options(const SonarSpec& spec);

// Labels `frame`, whose ping is already rendered: sets true_pose = sonar_to_world, has_truth,
// labelled, informative, and one SonarFeatureTruth per entry of `features_world_m` (feature id =
// index). `world` must be prepare()d (occlusion rays are cast at its window's start).
// Throws std::invalid_argument when the ping is empty or its tables disagree with its image, or
// an option is out of range (search_radius_px < 0, display_range_db <= 0, aperture <= 0).
void label_frame(const World& world, const std::vector<Eigen::Vector3d>& features_world_m,
                 const geom::Pose& sonar_to_world, const FrameTruthOptions& options,
                 SonarFrame& frame);

// The noise floor (image counts) label_frame uses at row `bin`: the median of rows
// [bin - band, bin + band] (clamped to the image), or of the whole image when band <= 0.
float noise_floor(const SonarPing& ping, int bin, int band);

}  // namespace sb::sim
