// One LIDAR sweep with its acquisition time.
#pragma once

#include <cstdint>
#include <string>

#include "core/types/point_cloud.hpp"

namespace sb {

struct Scan {
  double stamp_s = 0.0;     // start of the sweep; per-point offsets are in cloud.time_s
  std::uint64_t index = 0;  // position in its sequence
  std::string frame = "lidar";
  PointCloud cloud;
};

}  // namespace sb
