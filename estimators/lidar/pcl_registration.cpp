// GCC 12 reports a false -Warray-bounds inside Eigen::umeyama<float> (an SSE load of a 3-vector,
// instantiated by PCL's SVD transformation estimation) even though both are system headers; the
// warning comes from the middle end after inlining, so it needs a file-wide pragma.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif

#include "estimators/lidar/pcl_registration.hpp"

#include <pcl/pcl_config.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sb::est {
namespace {

using Clock = std::chrono::steady_clock;
using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

// PCL keeps the iteration counter protected; this exposes it without changing behaviour.
template <typename Registration>
class Counted : public Registration {
 public:
  int iterations() const { return this->nr_iterations_; }
};

using Icp = Counted<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>;
using Gicp = Counted<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>;

std::string method_list() {
  std::string out;
  for (const auto& m : pcl_registration_methods()) out += (out.empty() ? "" : ", ") + m;
  return out;
}

void check_options(const PclRegistrationOptions& o) {
  std::ostringstream msg;
  msg << "register_with_pcl: ";
  if (!(std::isfinite(o.max_correspondence_m) && o.max_correspondence_m > 0.0)) {
    msg << "max_correspondence_m = " << o.max_correspondence_m << " m, expected finite and > 0";
  } else if (o.max_iterations < 1) {
    msg << "max_iterations = " << o.max_iterations << ", expected >= 1";
  } else if (!(std::isfinite(o.transformation_epsilon) && o.transformation_epsilon >= 0.0)) {
    msg << "transformation_epsilon = " << o.transformation_epsilon
        << " m^2, expected finite and >= 0";
  } else if (std::isnan(o.euclidean_fitness_epsilon)) {
    msg << "euclidean_fitness_epsilon = nan, expected a number (<= 0 turns it off)";
  } else if (o.threads < 0) {
    msg << "threads = " << o.threads << ", expected >= 0 (0 = library default)";
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

// The finite points of `cloud` as a PCL cloud; throws when too few remain.
PclCloud::Ptr to_pcl(const PointCloud& cloud, const char* role) {
  PclCloud::Ptr out(new PclCloud);
  out->reserve(cloud.size());
  for (const Eigen::Vector3f& p : cloud.xyz) {
    if (std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z())) {
      out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    }
  }
  if (out->size() < kPclRegistrationMinPoints) {
    std::ostringstream msg;
    msg << "register_with_pcl: the " << role << " cloud has " << out->size()
        << " finite points (of " << cloud.size() << "), expected at least "
        << kPclRegistrationMinPoints;
    throw std::invalid_argument(msg.str());
  }
  return out;
}

geom::Pose to_pose(const Eigen::Matrix4f& m) {
  const Eigen::Matrix4d d = m.cast<double>();
  geom::Pose pose = geom::Pose::Identity();
  pose.linear() = geom::orthonormalize(d.topLeftCorner<3, 3>());
  pose.translation() = d.topRightCorner<3, 1>();
  return pose;
}

// Runs a configured PCL registration and fills the parts of the result common to both methods.
template <typename Registration>
PclRegistrationResult align(Registration& reg, const PclCloud::Ptr& source,
                            const PclCloud::Ptr& target, const PclRegistrationOptions& options,
                            const geom::Pose& initial_guess, Clock::time_point start) {
  reg.setInputSource(source);
  reg.setInputTarget(target);
  reg.setMaxCorrespondenceDistance(options.max_correspondence_m);
  reg.setMaximumIterations(options.max_iterations);
  PclCloud aligned;
  reg.align(aligned, initial_guess.matrix().cast<float>());

  PclRegistrationResult result;
  result.time_s = std::chrono::duration<double>(Clock::now() - start).count();
  result.transform = to_pose(reg.getFinalTransformation());
  result.iterations = reg.iterations();
  result.fitness = reg.getFitnessScore(options.max_correspondence_m * options.max_correspondence_m);
  return result;
}

}  // namespace

std::vector<std::string> pcl_registration_methods() { return {"pcl-icp", "pcl-gicp"}; }

PclRegistrationResult register_with_pcl(const std::string& method, const PointCloud& source,
                                        const PointCloud& target,
                                        const PclRegistrationOptions& options,
                                        const geom::Pose& initial_guess) {
  const auto start = Clock::now();
  if (method != "pcl-icp" && method != "pcl-gicp") {
    throw std::invalid_argument("register_with_pcl: unknown method '" + method +
                                "', expected one of: " + method_list());
  }
  check_options(options);
  if (!initial_guess.matrix().allFinite()) {
    throw std::invalid_argument("register_with_pcl: the initial guess has non-finite entries");
  }
  const PclCloud::Ptr src = to_pcl(source, "source");
  const PclCloud::Ptr tgt = to_pcl(target, "target");

  if (method == "pcl-icp") {
    Icp icp;
    icp.setTransformationEpsilon(options.transformation_epsilon);
    // PCL's own "off" value; a relative MSE change is never below it.
    icp.setEuclideanFitnessEpsilon(options.euclidean_fitness_epsilon > 0.0
                                       ? options.euclidean_fitness_epsilon
                                       : -std::numeric_limits<double>::max());
    PclRegistrationResult result = align(icp, src, tgt, options, initial_guess, start);
    using Criteria = pcl::registration::DefaultConvergenceCriteria<float>;
    const auto state = icp.getConvergeCriteria()->getConvergenceState();
    result.converged = icp.hasConverged() && (state == Criteria::CONVERGENCE_CRITERIA_TRANSFORM ||
                                              state == Criteria::CONVERGENCE_CRITERIA_ABS_MSE ||
                                              state == Criteria::CONVERGENCE_CRITERIA_REL_MSE);
    return result;
  }

  Gicp gicp;
  // GICP's test is max |delta t_i| / epsilon < 1 on translation entries (metres).
  gicp.setTransformationEpsilon(std::sqrt(options.transformation_epsilon));
#if PCL_VERSION_COMPARE(>=, 1, 14, 0)
  gicp.setNumberOfThreads(static_cast<unsigned int>(options.threads));
#endif
  PclRegistrationResult result = align(gicp, src, tgt, options, initial_guess, start);
  // GICP 1.13 sets its converged flag on the iteration cap as well.
  result.converged = gicp.hasConverged() && result.iterations < options.max_iterations;
  return result;
}

}  // namespace sb::est
