// The training noise of the denoising-autoencoder work: points scattered uniformly at random
// within a LIDAR's field of view, added to a clean scan so that the network learns to mask them.
#pragma once

#include <cstddef>

#include "core/random/stream.hpp"
#include "core/types/point_cloud.hpp"
#include "sim/lidar/sensor_spec.hpp"

namespace sb::sim {

// Writes noise points into cloud entries [begin, end) (the cloud is already sized): azimuth uniform
// in [0, 2 pi), elevation uniform between the spec's lowest and highest laser, range uniform in
// [min_range_m, max_range_m), time_s uniform in [0, sweep_duration_s), ring = the laser of the
// nearest elevation, intensity uniform integer 0..255, label = encode_label(kNoiseClass, -1). Draws
// from `stream` only.
void write_lidar_training_noise(const LidarSpec& spec, double sweep_duration_s,
                                RandomStream& stream, PointCloud* cloud, std::size_t begin,
                                std::size_t end);

}  // namespace sb::sim
