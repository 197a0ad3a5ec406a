// Rigid registration of two point clouds: one Gauss-Newton ICP loop with a swappable factor
// (point-to-point, point-to-plane, GICP) and robust kernel, and four named methods on top.
//
// Each iteration k, with the estimate T_k (p_target = T p_source):
//   1. correspondences: for every source point s_i, the nearest target point q_j of T_k s_i
//      (k-d tree), kept when |T_k s_i - q_j| <= max_correspondence_distance_m;
//   2. the kernel scale: fixed (kernel_scale), or for IRLS the annealed MAD scale of the
//      residuals (robust_kernel.hpp);
//   3. the normal equations H = sum w_i J_i^T M_i J_i, g = sum w_i J_i^T M_i r_i (factors.hpp)
//      with the IRLS weights w_i = w(e_i), reduced in fixed chunks of source points combined in
//      order, so the result is bit-identical for any thread count;
//   4. Gauss-Newton: H xi = -g (LDLT), T_{k+1} = exp(xi) T_k;
//   5. stop when |rho| < translation_tolerance_m and |phi| < rotation_tolerance_rad, or after
//      max_iterations.
//
// Input: points with a NaN or infinite coordinate are dropped from both clouds before anything
// else (a documented filtering, not an error). Fewer than 6 finite points in either cloud, or
// fewer than 6 correspondences in an iteration, throw std::invalid_argument saying which and
// what to change; so do invalid options. Nothing else is checked per point. When an option left
// too little (fewer than 6 source points after the voxels, or fewer than 6 correspondences), the
// exception is a RegistrationOptionError naming it: source_voxel_m when the voxels are what
// leaves too little (the whole source would have enough), otherwise
// max_correspondence_distance_m.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/point_cloud.hpp"
#include "estimators/lidar/registration/point_geometry.hpp"
#include "estimators/lidar/registration/robust_kernel.hpp"

namespace sb::est {

enum class RegistrationFactor { kPointToPoint, kPointToPlane, kGicp };

struct RegistrationOptions {
  // Residual of one correspondence (factors.hpp). Default point-to-plane.
  RegistrationFactor factor = RegistrationFactor::kPointToPlane;
  // Robust kernel on the residual (robust_kernel.hpp). Default none (plain least squares).
  RobustKernel kernel = RobustKernel::kNone;
  // Kernel scale c when adaptive_scale is false, in the residual's unit: metres for the point
  // and plane factors, Mahalanobis units (sqrt(r^T M r)) for GICP. Default 0.1. Ignored by kNone.
  double kernel_scale = 0.1;
  // IRLS (Bergström & Edlund 2014): re-estimate the kernel scale from the residuals every
  // iteration with the annealed MAD schedule of robust_kernel.hpp. Default false.
  bool adaptive_scale = false;
  RobustScaleOptions scale;  // schedule of the adaptive scale

  // Correspondences farther apart than this are ignored, metres. Default 1.0, for LIDAR scans
  // 0.1 s apart; raise it for larger motions or a poor initial guess.
  double max_correspondence_distance_m = 1.0;
  // Iteration cap. Default 50.
  int max_iterations = 50;
  // Convergence: the last update moved less than both, metres and radians. Defaults 1e-4 and
  // 1e-4 (6 millidegrees); tighter values add iterations for changes far below LIDAR noise.
  double translation_tolerance_m = 1e-4;
  double rotation_tolerance_rad = 1e-4;

  // Neighbourhoods for target normals (plane), and target and source covariances (GICP).
  PointGeometryOptions geometry;
  // Keep one source point per cubic voxel of this edge (the first in cloud order), metres, before
  // registering. 0 keeps every point. Default 0; the presets set it (speed on 100k-point scans).
  double source_voxel_m = 0.0;
  // Threads of the correspondence search and the reduction (a tbb::task_arena). Default 2.
  int threads = 2;
};

struct RegistrationResult {
  geom::Pose transform = geom::Pose::Identity();  // source to target: p_target = T p_source
  int iterations = 0;                             // Gauss-Newton updates applied
  std::size_t inliers = 0;        // correspondences with nonzero weight in the last iteration
  std::size_t source_points = 0;  // source points registered (finite, after source_voxel_m)
  // Mean robust loss rho(e_i) over the correspondences of the last iteration, in the residual's
  // unit squared (m^2 for point and plane factors).
  double final_cost = 0.0;
  bool converged = false;  // stopped on the tolerances rather than on max_iterations
  double time_s = 0.0;     // wall time of the call, trees and normals included
};

// What register_clouds throws when an option that is valid in itself leaves too little of these
// clouds to register: option() is the RegistrationOptions field to change ("source_voxel_m" or
// "max_correspondence_distance_m"), and message(), what() without its "register_clouds: " prefix,
// begins with that name and says what to change. A caller that set the option from a key of its
// own can name the key.
class RegistrationOptionError : public std::invalid_argument {
 public:
  RegistrationOptionError(std::string option, const std::string& message)
      : std::invalid_argument("register_clouds: " + message),
        option_(std::move(option)),
        message_(message) {}
  const std::string& option() const { return option_; }
  const std::string& message() const { return message_; }

 private:
  std::string option_, message_;
};

// Registers source onto target from initial_guess (source to target). Throws
// std::invalid_argument on bad input or options (see the top of this file).
RegistrationResult register_clouds(const PointCloud& source, const PointCloud& target,
                                   const RegistrationOptions& options,
                                   const geom::Pose& initial_guess = geom::Pose::Identity());

// The named methods:
//   point-icp  point-to-point, no kernel (Besl & McKay)
//   plane-icp  point-to-plane, no kernel (Chen & Medioni)
//   irls-icp   point-to-plane with a Cauchy kernel and the annealed MAD scale (Bergström & Edlund)
//   gicp       plane-to-plane GICP, no kernel (Segal et al.)
// all with source_voxel_m = 0.5 (about 7.5k of KITTI's 122k points; 0.3 gives 0.2 cm less error
// on KITTI 07 at twice the time), max_correspondence_distance_m = 1.0, max_iterations = 50. Throws
// std::invalid_argument naming the valid methods for any other name.
RegistrationOptions registration_preset(const std::string& name);
std::vector<std::string> registration_methods();

}  // namespace sb::est
