#include "sim/lidar/return_model.hpp"

namespace sb::sim {

std::vector<double> lidar_laser_biases(const LidarSpec& spec) {
  RandomStream stream = RandomStream(spec.noise.bias_seed).substream("lidar/laser_bias");
  std::vector<double> bias(static_cast<std::size_t>(spec.laser_count()));
  for (double& b : bias) b = stream.normal(0.0, spec.noise.laser_bias_sigma_m);
  return bias;
}

}  // namespace sb::sim
