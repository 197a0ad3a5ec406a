// Pieces shared by dae.cpp (inference) and dae_train.cpp (training); not part of the public API.
#pragma once

#include <map>
#include <string>

#include "estimators/lidar/dae.hpp"

namespace sb::est {

inline constexpr const char* kDaeFormat = "statebench-dae-1";

// Network input of a projection: the height plane, then the occupancy plane (2 * size^2 floats).
void dae_input_planes(const TopDownProjection& projection, float* out);

// Throws InputError prefixed by `where` for a width, stride, dropout or L2 out of range, or a
// projection size the pooling stages cannot divide.
void check_architecture(const DaeArchitecture& architecture, const ProjectionParams& projection,
                        const std::string& where);

// The header entries every DAE weights file carries (read back by DaeFilter::load).
std::map<std::string, std::string> dae_checkpoint_meta(const DaeArchitecture& architecture,
                                                       const ProjectionParams& projection,
                                                       double threshold,
                                                       const std::string& data_manifest_hash);

// Shortest text that reads back to the same double.
std::string dae_number(double value);

}  // namespace sb::est
