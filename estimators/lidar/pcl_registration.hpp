// The PCL reference registrations, behind a plain API so that our own ICP family can be compared
// against them on the same clouds:
//   pcl-icp   pcl::IterativeClosestPoint<PointXYZ, PointXYZ> (point-to-point, SVD per iteration)
//   pcl-gicp  pcl::GeneralizedIterativeClosestPoint<PointXYZ, PointXYZ> (Segal et al. 2009,
//             plane-to-plane covariances from 20 neighbours, BFGS per iteration)
// Both run in single precision inside PCL; the result is returned in double with its rotation
// re-orthonormalised.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/point_cloud.hpp"

namespace sb::est {

struct PclRegistrationOptions {
  // Pairs farther apart than this are not correspondences, metres (default 1.0, finite, > 0).
  // Must cover the initial error of the guess; smaller values reject more outliers.
  double max_correspondence_m = 1.0;
  // Iteration cap (count, default 50, >= 1). Reaching it does not count as converged (see
  // PclRegistrationResult::converged).
  int max_iterations = 50;
  // Stop when one iteration moves the transform by less than this, as a squared translation,
  // square metres (default 1e-8, i.e. 0.1 mm; >= 0). pcl-icp uses it as PCL's translation
  // threshold (squared norm of the incremental translation) and its rotation threshold as
  // cos(angle) >= 1 - epsilon. pcl-gicp compares the largest change of a translation entry with
  // an absolute threshold, so it receives sqrt(epsilon) m; its rotation threshold stays PCL's
  // default (2e-3 on the largest change of a rotation-matrix entry).
  double transformation_epsilon = 1e-8;
  // pcl-icp only: stop when the mean squared correspondence distance changes by less than this
  // fraction between iterations (unitless, default 1e-8; <= 0 turns it off, which is PCL's own
  // default). pcl-gicp has no such criterion and ignores it.
  double euclidean_fitness_epsilon = 1e-8;
  // Worker threads (default 0 = the library's choice, >= 0). PCL 1.13 takes no thread count for
  // either method: pcl::IterativeClosestPoint is serial and GICP gained setNumberOfThreads only in
  // PCL 1.14. With PCL >= 1.14 it is passed to pcl-gicp; otherwise it is accepted and ignored.
  int threads = 0;
};

struct PclRegistrationResult {
  // Source to target: p_target = transform * p_source (the initial guess included).
  geom::Pose transform = geom::Pose::Identity();
  // True when PCL stopped on a convergence criterion before the iteration cap. (PCL itself also
  // reports convergence when the cap is reached; that case is false here, and a pcl-icp run that
  // ran out of correspondences is false too.)
  bool converged = false;
  // Iterations run (both methods expose PCL's iteration counter, so never -1 here).
  int iterations = -1;
  // PCL's fitness score: mean squared distance from each transformed source point to its nearest
  // target point, over the pairs closer than max_correspondence_m, square metres.
  double fitness = 0.0;
  // Wall time of the conversion to PCL, tree building and alignment, seconds (the fitness score's
  // extra nearest-neighbour pass is not included).
  double time_s = 0.0;
};

// Fewest finite points a cloud needs: pcl-gicp estimates each point's covariance from its 20
// nearest neighbours and fails on smaller clouds.
constexpr std::size_t kPclRegistrationMinPoints = 20;

// Registers source onto target with `method` ("pcl-icp" or "pcl-gicp"), starting from
// initial_guess (source to target). NaN and infinite points are dropped before PCL sees them.
// Throws std::invalid_argument for an unknown method (naming the valid ones), options out of
// range, a non-finite initial guess, or a cloud with fewer than kPclRegistrationMinPoints finite
// points. Only xyz is read; the other attributes are not used.
PclRegistrationResult register_with_pcl(const std::string& method, const PointCloud& source,
                                        const PointCloud& target,
                                        const PclRegistrationOptions& options = {},
                                        const geom::Pose& initial_guess = geom::Pose::Identity());

// The method names register_with_pcl accepts, in a fixed order: {"pcl-icp", "pcl-gicp"}.
std::vector<std::string> pcl_registration_methods();

}  // namespace sb::est
