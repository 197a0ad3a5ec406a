#include "tools/sonar/sonar_figures.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/geometry/sonar_fan.hpp"
#include "core/report/figure.hpp"

namespace sb::tools {

report::PngBytes fan_with_clicks_png(const SonarFrame& frame, const SonarAnnotation& annotation) {
  const geom::FanImage fan = geom::fan_image(frame.ping, 800);
  std::vector<float> values(fan.gray.begin(), fan.gray.end());
  report::Canvas canvas(fan.width, fan.height + 40, report::Rgb{255, 255, 255});
  canvas.scalar_image(values.data(), fan.height, fan.width, 0.0, 255.0, report::Colormap::kGray,
                      report::Rgb{0, 0, 0}, 0, 40, fan.width, fan.height);
  for (const auto& f : frame.features) {
    if (!f.visible) continue;
    const Eigen::Vector2d p = geom::fan_pixel(fan, f.range_m, f.bearing_rad);
    canvas.circle(p.x(), p.y() + 40, 7, report::Rgb{220, 40, 40}, false);
  }
  for (const auto& c : annotation.clicks) {
    const Eigen::Vector2d p = geom::fan_pixel_of_polar(fan, frame.ping, c.beam, c.bin);
    canvas.circle(p.x(), p.y() + 40, 3, report::Rgb{40, 220, 40}, true);
  }
  canvas.text("frame " + std::to_string(annotation.frame) + ": clicks (green), true visible " +
                  "features (red)",
              10, 28, 0.7, report::Rgb{0, 0, 0}, 1, 0.0, 1.0);
  return canvas.png();
}

report::PngBytes precision_recall_png(const metrics::PrecisionRecallCurve& curve, double t_info,
                                      const std::string& title) {
  report::Series pr{"precision-recall", curve.recall, curve.precision};
  report::Series op{"T_info", {}, {}};
  // The operating point: the last curve point whose threshold is still >= T_info.
  for (std::size_t i = 0; i < curve.thresholds.size(); ++i) {
    if (curve.thresholds[i] >= t_info) {
      op.x = {curve.recall[i]};
      op.y = {curve.precision[i]};
    }
  }
  report::LinePlotOptions o;
  o.title = title;
  o.x_label = "recall";
  o.y_label = "precision";
  o.marker_radius_px = 0;
  std::vector<report::Series> series{pr};
  if (!op.x.empty()) {
    // A short cross around the operating point, drawn as two strokes.
    const double d = 0.02;
    series.push_back({"T_info = " + std::to_string(t_info).substr(0, 5),
                      {op.x[0] - d, op.x[0] + d, NAN, op.x[0], op.x[0]},
                      {op.y[0], op.y[0], NAN, op.y[0] - d, op.y[0] + d}});
  }
  return report::line_plot(series, o);
}

report::PngBytes reconstruction_png(const std::map<int, Eigen::Vector3d>& estimated,
                                    const std::map<int, Eigen::Vector3d>& truth,
                                    const std::string& title) {
  report::Series t{"true features", {}, {}}, e{"reconstructed", {}, {}}, link{"", {}, {}};
  for (const auto& [id, p] : truth) {
    t.x.push_back(p.x());
    t.y.push_back(p.y());
    t.x.push_back(NAN);
    t.y.push_back(NAN);
  }
  for (const auto& [id, p] : estimated) {
    e.x.push_back(p.x());
    e.y.push_back(p.y());
    e.x.push_back(NAN);
    e.y.push_back(NAN);
    const auto it = truth.find(id);
    if (it != truth.end()) {
      link.x.insert(link.x.end(), {it->second.x(), p.x(), NAN});
      link.y.insert(link.y.end(), {it->second.y(), p.y(), NAN});
    }
  }
  report::LinePlotOptions o;
  o.title = title;
  o.x_label = "x [m]";
  o.y_label = "y [m]";
  o.equal_aspect = true;
  o.marker_radius_px = 5;
  o.line_width_px = 1;
  // The error links first, so the feature markers lie on top of their ends.
  return report::line_plot({link, t, e}, o);
}

}  // namespace sb::tools
