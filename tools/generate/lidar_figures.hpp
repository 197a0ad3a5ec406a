// Pictures of a LIDAR scan: the DAE's top-down projection (600 x 600, 25 cm, +-75 m, mean
// height a pixel) and a range image (lasers by elevation down the rows, azimuth across).
#pragma once

#include <cstdint>
#include <vector>

#include "core/types/point_cloud.hpp"

namespace sb::tools {

std::vector<std::uint8_t> top_down_png(const PointCloud& cloud);
// `elevations_rad`: the sensor's laser table, by laser id (ring).
std::vector<std::uint8_t> range_image_png(const PointCloud& cloud,
                                          const std::vector<double>& elevations_rad,
                                          int azimuth_bins = 1024);

}  // namespace sb::tools
