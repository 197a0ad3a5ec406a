// Acoustic structure from motion (ASFM): the 3-D positions of features an operator clicked in
// several sonar frames, and the sonar poses, as the maximum a posteriori estimate of a factor
// graph (Huang and Kaess, "Towards acoustic structure from motion for imaging sonar", IROS 2015;
// dissertation eq. 5.1):
//
//   argmin  |b_0 - prior|^2_Lambda  +  sum_k |h(b_i, l_j) - m_k|^2_Xi  +  sum_i |g(b_i, b_i-1) -
//   u_i|^2
//
// with 6-DoF poses b_i (sonar -> world), 3-D landmarks l_j (world), a prior on the first pose, an
// odometry factor g between consecutive frames (their relative pose from navigation) and a
// bearing-range factor h for every click. The measurement of landmark l from pose (R, t) is
// p = R^T (l - t) = (X, Y, Z), bearing atan2(Y, X), range |p| (core/geometry/sonar_polar.hpp);
// the elevation asin(Z / r) is not measured, so it is recovered only from the parallax between
// views. Landmarks start at elevation 0 in the first frame that sees them (section 5.2.5), and
// Levenberg-Marquardt (Ceres) refines everything.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/sonar_frame.hpp"

namespace sb::est {

// One annotated frame: where navigation says the sonar was and what the operator clicked.
struct AsfmFrame {
  geom::Pose nav_pose = geom::Pose::Identity();  // sonar -> world, from navigation (DVL + INS)
  // SonarClick::feature is the landmark id (the same id in every frame that sees it); only
  // range_m and bearing_rad are used (beam and bin are the same click in pixels).
  std::vector<SonarClick> clicks;
};

struct AsfmOptions {
  // Standard deviations of the prior on the first pose, around its navigation pose: translation
  // in metres (world axes) and rotation in radians (small-angle vector). Small values pin the
  // gauge (the unobservable global pose) to navigation, which eq. 5.2 assumes ("fixing the first
  // frame"). Must be > 0.
  double prior_sigma_m = 1e-3;
  double prior_sigma_rad = 1e-3;

  // Standard deviations of the odometry factor between consecutive frames: the relative pose
  // T_(i-1)^-1 T_i from navigation, translation in the frame of pose i-1. The total is
  // sqrt(sigma^2 + (sigma_per_m * d)^2) with d the distance travelled between the two frames, so
  // a DVL + INS whose drift grows with distance is described by the _per_m terms. sigma_m and
  // sigma_rad must be > 0; the _per_m terms >= 0.
  double odometry_sigma_m = 0.02;
  double odometry_sigma_rad = 0.005;
  double odometry_sigma_m_per_m = 0.0;
  double odometry_sigma_rad_per_m = 0.0;

  // Standard deviations of one click: range in metres, bearing in radians. A click is uncertain
  // by about a pixel, so these are roughly the range bin and beam spacing (a Gemini 720i: a few
  // millimetres and 120 deg / 256 beams = 0.47 deg). Must be > 0.
  double range_sigma_m = 0.01;
  double bearing_sigma_rad = 0.005;

  // Huber loss on the click factors, in standard deviations of the whitened residual; 0 (the
  // default, as in the seed) is plain least squares. Set it (e.g. 3) to limit the pull of
  // mis-clicked features; it does not remove them.
  double click_huber_sigmas = 0.0;

  // The vertical aperture as a constraint: every clicked landmark lies within +-elevation_limit_rad
  // of the boresight plane of the frame that clicked it (half the sonar's vertical beamwidth),
  // enforced as a one-sided soft bound with elevation_limit_sigma_rad. 0 (the default, as Huang
  // and Kaess): no bound. Helps when few frames leave the elevation loose.
  double elevation_limit_rad = 0.0;
  double elevation_limit_sigma_rad = 0.005;
  // Elevations every landmark starts at in its first view, one solve each; the solution of lowest
  // cost is returned (its solve_s is the sum). The seed starts at 0 only; a few starts either
  // side of 0 avoid the mirror solution (+phi and -phi give the same click) that a start at 0
  // can fall into when few frames give little parallax.
  std::vector<double> initial_elevations_rad = {0.0};
  // Landmarks seen in only one frame have no parallax: their elevation is not observable. By
  // default they are an error; with this set they are dropped (with their clicks) before the
  // frame-count check and listed in AsfmResult::dropped_landmarks.
  bool drop_single_view_landmarks = false;

  // Levenberg-Marquardt: at most this many iterations; stop when the relative cost decrease of
  // an iteration falls below function_tolerance (Ceres' Solver::Options of the same names).
  int max_iterations = 100;
  double function_tolerance = 1e-10;
  // Threads for the Jacobian evaluation and the linear solver. One thread is fastest for
  // problems of a few frames.
  int threads = 1;
};

struct AsfmResult {
  std::vector<geom::Pose> poses;                     // sonar -> world, one per input frame
  std::map<int, Eigen::Vector3d> landmarks;          // world, metres, by landmark id
  std::map<int, Eigen::Vector3d> initial_landmarks;  // the starting guess of the kept solve
  std::vector<int> dropped_landmarks;                // single-view ids removed (see the option)
  double initial_cost = 0.0;  // 1/2 sum of squared whitened residuals, before and after
  double final_cost = 0.0;
  int iterations = 0;
  double solve_s = 0.0;    // wall time of building and solving the problem
  bool converged = false;  // a tolerance was met (not stopped by max_iterations or a failure)
  int frames = 0;
  int landmark_count = 0;
  std::string report;  // Ceres' one-line summary
};

// The least frame count n that constrains m landmarks seen from every frame when the first pose
// is fixed: 6 (n - 1) + 3 m <= 2 m n, that is n >= (3m - 6) / (2m - 6) (eq. 5.2), rounded up.
// m = 4 -> 3, 5 -> 3, 6 -> 2, 10 -> 2; for m >= 7 the bound is 2. For m <= 3 the inequality has
// no solution (each extra frame adds 6 unknowns and at most 6 measurements): throws
// std::invalid_argument.
int min_frames_for_reconstruction(int landmarks);

// Solves the ASFM factor graph, initialised from the navigation poses and elevation-0
// landmarks. Throws std::invalid_argument, naming the frame or click, when: there are no frames;
// a frame has no clicks; a click has a feature id < 0, a non-finite or non-positive range or a
// non-finite bearing; a frame clicks the same feature twice; a landmark is seen in one frame only
// (unless drop_single_view_landmarks); there are fewer than 4 landmarks; the frame count n is
// below min_frames_for_reconstruction(m); or an option is out of range.
AsfmResult solve_asfm(const std::vector<AsfmFrame>& frames, const AsfmOptions& options = {});

// --- Scoring a reconstruction ------------------------------------------------------------------

// A known distance on the object, between landmarks a and b (the "known object dimensions").
struct KnownDistance {
  int a = -1, b = -1;
  double distance_m = 0.0;
};

// Sum over the given pairs of (d_est - d_true)^2, in cm^2, with d_est the distance between the
// estimated landmarks (the seed's reconstruction SSE). Throws std::invalid_argument when a pair
// names a landmark that is not estimated, or there are no pairs.
double dimension_sse_cm2(const std::map<int, Eigen::Vector3d>& estimated,
                         const std::vector<KnownDistance>& known);
// The same over every pair of landmarks present in both maps (true distances from the true
// positions). Throws std::invalid_argument when fewer than two landmarks are shared.
double dimension_sse_cm2(const std::map<int, Eigen::Vector3d>& estimated,
                         const std::map<int, Eigen::Vector3d>& truth);

// Position errors of the landmarks present in both maps, in metres.
struct LandmarkError {
  int matched = 0;
  double rms_m = 0.0;  // as estimated, in the world frame
  double max_m = 0.0;
  double rms_aligned_m = 0.0;  // after the best rigid alignment (Umeyama, no scale) to the truth
  double max_aligned_m = 0.0;
};
// Throws std::invalid_argument when no landmark is shared.
LandmarkError landmark_error(const std::map<int, Eigen::Vector3d>& estimated,
                             const std::map<int, Eigen::Vector3d>& truth);

}  // namespace sb::est
