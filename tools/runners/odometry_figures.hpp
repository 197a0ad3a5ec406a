// Figures of the odometry runner: the DAE's input and output projections side by side, and a
// registered pair seen from above with every source point coloured by its error.
#pragma once

#include <string>

#include "core/geometry/se3.hpp"
#include "core/report/canvas.hpp"
#include "core/types/point_cloud.hpp"

namespace sb::est {
class DaeFilter;
}

namespace sb::tools {

// The top-down projection of `cloud` (mean normalised height a pixel, empty pixels black) on the
// left, and on the right the same projection with only the pixels the DAE keeps.
report::PngBytes dae_projection_figure(const PointCloud& cloud, const est::DaeFilter& dae);

// Top-down overlay within 40 m of the target's sensor: the target scan in grey, and the source
// scan placed by `estimate` (source to target), each point coloured by the distance between where
// the estimate and where `truth` put it (under 5 cm, 5-20 cm, over 20 cm).
report::PngBytes registration_overlay_figure(const PointCloud& source, const PointCloud& target,
                                             const geom::Pose& estimate, const geom::Pose& truth,
                                             const std::string& method);

}  // namespace sb::tools
