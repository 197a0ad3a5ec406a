// The odometry runner's methods: a pre-processing (none, sor, voxel, dae, dae-points, dae-centroid,
// dae-voxel) joined to a registration method (point-icp, plane-icp, irls-icp, gicp, pcl-icp,
// pcl-gicp) by '+', as in "dae+plane-icp". A method without '+' has no pre-processing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/scenario/value.hpp"
#include "core/types/point_cloud.hpp"

namespace sb::est {
class DaeFilter;
}

namespace sb::tools {

struct MethodResult {
  geom::Pose transform = geom::Pose::Identity();  // source to target
  double registration_s = 0.0;
  int iterations = 0;
  bool converged = false;
};

class OdometryMethod {
 public:
  // `config` is the resolved `odometry` section (filter parameters, DAE weights). Throws
  // InputError naming `where` for an unknown name.
  OdometryMethod(const std::string& name, const scenario::Value& config,
                 const scenario::Value& where);
  ~OdometryMethod();
  OdometryMethod(OdometryMethod&&) noexcept;

  const std::string& name() const { return name_; }
  const std::string& preprocessing() const { return pre_; }
  // The network of a dae, dae-points, dae-centroid or dae-voxel pre-processing; nullptr for the
  // others.
  const est::DaeFilter* dae() const;
  // The pre-processed cloud and the seconds it took (0 for none: the runner keeps a copy of the
  // scan, which is not part of the method).
  PointCloud preprocess(const PointCloud& cloud, double* seconds) const;
  MethodResult align(const PointCloud& source, const PointCloud& target,
                     const geom::Pose& guess) const;

 private:
  struct Impl;
  std::string name_, pre_, reg_;
  std::unique_ptr<Impl> impl_;
};

std::vector<std::string> preprocessing_names();
std::vector<std::string> registration_names();

}  // namespace sb::tools
