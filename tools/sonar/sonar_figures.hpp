// Figures of the sonar experiments, as PNG bytes for the run report.
#pragma once

#include <map>
#include <vector>

#include "core/metrics/classification.hpp"
#include "core/report/canvas.hpp"
#include "core/types/sonar_frame.hpp"

namespace sb::tools {

// The fan image of a frame with the operator's clicks (green) and the true feature positions of
// the visible features (red rings).
report::PngBytes fan_with_clicks_png(const SonarFrame& frame, const SonarAnnotation& annotation);

// The precision-recall curve with the operating point T_info marked.
report::PngBytes precision_recall_png(const metrics::PrecisionRecallCurve& curve, double t_info,
                                      const std::string& title);

// Reconstructed landmarks against the true ones, top-down (world x, y), metres.
report::PngBytes reconstruction_png(const std::map<int, Eigen::Vector3d>& estimated,
                                    const std::map<int, Eigen::Vector3d>& truth,
                                    const std::string& title);

}  // namespace sb::tools
