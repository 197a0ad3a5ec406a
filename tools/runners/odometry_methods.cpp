#include "tools/runners/odometry_methods.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/lidar/dae.hpp"
#include "estimators/lidar/filters.hpp"
#include "estimators/lidar/pcl_registration.hpp"
#include "estimators/lidar/registration/registration.hpp"

namespace sb::tools {

namespace {

bool is_pcl(const std::string& reg) { return reg.rfind("pcl-", 0) == 0; }

}  // namespace

struct OdometryMethod::Impl {
  est::SorOptions sor;
  est::VoxelOptions voxel;
  std::optional<est::DaeFilter> dae;
  est::RegistrationOptions ours;
  est::PclRegistrationOptions pcl;
  // Where odometry.registration's keys were set, by the RegistrationOptions field they fill.
  std::map<std::string, std::pair<std::string, scenario::Origin>> option_keys;
};

std::vector<std::string> preprocessing_names() {
  return {"sor", "voxel", "dae", "dae-points", "dae-centroid", "dae-voxel"};
}

std::vector<std::string> registration_names() {
  std::vector<std::string> names = est::registration_methods();
  for (const auto& n : est::pcl_registration_methods()) names.push_back(n);
  return names;
}

OdometryMethod::OdometryMethod(const std::string& name, const scenario::Value& config,
                               const scenario::Value& where)
    : name_(name), impl_(std::make_unique<Impl>()) {
  const auto plus = name.find('+');
  pre_ = plus == std::string::npos ? "none" : name.substr(0, plus);
  reg_ = plus == std::string::npos ? name : name.substr(plus + 1);
  const auto fail = [&](const std::string& msg) {
    return InputError::at_line(where.origin().file, where.origin().line, where.origin().column,
                               msg);
  };
  const auto regs = registration_names();
  if (std::find(regs.begin(), regs.end(), reg_) == regs.end()) {
    throw fail("unknown registration method '" + reg_ + "'");
  }
  const scenario::Value& r = config.at("registration");
  if (is_pcl(reg_)) {
    impl_->pcl.max_correspondence_m = r.at("max_correspondence_m").as_double();
    impl_->pcl.max_iterations = static_cast<int>(r.at("max_iterations").as_int());
    impl_->pcl.threads = static_cast<int>(r.at("threads").as_int());
  } else {
    impl_->ours = est::registration_preset(reg_);
    impl_->ours.max_correspondence_distance_m = r.at("max_correspondence_m").as_double();
    impl_->ours.max_iterations = static_cast<int>(r.at("max_iterations").as_int());
    impl_->ours.threads = static_cast<int>(r.at("threads").as_int());
    impl_->ours.source_voxel_m = r.at("source_voxel_m").as_double();
    impl_->option_keys["source_voxel_m"] = {"source_voxel_m", r.at("source_voxel_m").origin()};
    impl_->option_keys["max_correspondence_distance_m"] = {"max_correspondence_m",
                                                           r.at("max_correspondence_m").origin()};
    impl_->ours.geometry.neighbours = static_cast<int>(r.at("normal_neighbours").as_int());
  }
  impl_->sor.mean_k = static_cast<int>(config.at("sor").at("mean_k").as_int());
  impl_->sor.std_multiplier = config.at("sor").at("std_multiplier").as_double();
  impl_->voxel.leaf_m = config.at("voxel").at("leaf_m").as_double();
  if (pre_ == "dae" || pre_ == "dae-points" || pre_ == "dae-centroid" || pre_ == "dae-voxel") {
    const std::string weights = config.at("dae").at("weights").as_string();
    if (weights.empty()) throw fail("method '" + name + "' needs odometry.dae.weights");
    learn::set_threads(static_cast<int>(r.at("threads").as_int()));
    impl_->dae = est::DaeFilter::load(weights);
    impl_->dae->set_threshold(config.at("dae").at("threshold").as_double());
    const scenario::Value& device = config.at("dae").at("device");
    try {
      impl_->dae->set_device(learn::parse_device(device.as_string()));
      impl_->dae->set_voxel_cells(static_cast<int>(config.at("dae").at("voxel_cells").as_int()));
      impl_->dae->set_precision(
          est::parse_dae_precision(config.at("dae").at("precision").as_string()));
    } catch (const InputError& e) {
      throw InputError::at_line(device.origin().file, device.origin().line, device.origin().column,
                                e.what());
    }
  } else if (pre_ != "none" && pre_ != "sor" && pre_ != "voxel") {
    throw fail("unknown pre-processing '" + pre_ + "'");
  }
}

OdometryMethod::~OdometryMethod() = default;

const est::DaeFilter* OdometryMethod::dae() const { return impl_->dae ? &*impl_->dae : nullptr; }
OdometryMethod::OdometryMethod(OdometryMethod&&) noexcept = default;

PointCloud OdometryMethod::preprocess(const PointCloud& cloud, double* seconds) const {
  const auto start = std::chrono::steady_clock::now();
  PointCloud out;
  if (pre_ == "sor") {
    out = est::statistical_outlier_removal(cloud, impl_->sor).cloud;
  } else if (pre_ == "voxel") {
    out = est::voxel_grid(cloud, impl_->voxel).cloud;
  } else if (pre_ == "dae") {
    out = impl_->dae->filter(cloud, est::DaeMode::projection);
  } else if (pre_ == "dae-points") {
    out = impl_->dae->filter(cloud, est::DaeMode::points);
  } else if (pre_ == "dae-centroid") {
    out = impl_->dae->filter(cloud, est::DaeMode::centroid);
  } else if (pre_ == "dae-voxel") {
    out = impl_->dae->filter(cloud, est::DaeMode::voxel);
  } else {
    if (seconds) *seconds = 0.0;
    return cloud;
  }
  if (seconds) {
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return out;
}

MethodResult OdometryMethod::align(const PointCloud& source, const PointCloud& target,
                                   const geom::Pose& guess) const {
  MethodResult m;
  try {
    if (is_pcl(reg_)) {
      const auto r = est::register_with_pcl(reg_, source, target, impl_->pcl, guess);
      m.transform = r.transform;
      m.registration_s = r.time_s;
      m.iterations = r.iterations;
      m.converged = r.converged;
    } else {
      const auto r = est::register_clouds(source, target, impl_->ours, guess);
      m.transform = r.transform;
      m.registration_s = r.time_s;
      m.iterations = r.iterations;
      m.converged = r.converged;
    }
  } catch (const est::RegistrationOptionError& e) {
    // An option that leaves these scans too little to register (voxels too large, a distance
    // too short for the guess): only known once they are registered, named at its key.
    const auto key = impl_->option_keys.find(e.option());
    if (key == impl_->option_keys.end()) throw InputError(name_ + ": " + e.what());
    const auto& [name, at] = key->second;
    throw InputError::at_line(
        at.file, at.line, at.column,
        name_ + ": odometry.registration." + name + e.message().substr(e.option().size()));
  } catch (const std::invalid_argument& e) {
    throw InputError(name_ + ": " + e.what());
  }
  return m;
}

}  // namespace sb::tools
