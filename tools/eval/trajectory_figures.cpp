#include "tools/eval/trajectory_figures.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

#include "core/report/figure.hpp"

namespace sb::tools {

namespace {

const char* kAxisNames[3] = {"x", "y", "z"};

// The two axes along which the ground truth spreads most: the plane to look at it from.
std::array<int, 2> plot_axes(const Trajectory& gt) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : gt.poses) {
    lo = lo.cwiseMin(p.translation());
    hi = hi.cwiseMax(p.translation());
  }
  const Eigen::Vector3d extent = hi - lo;
  std::array<int, 3> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return extent(a) > extent(b); });
  std::array<int, 2> axes = {order[0], order[1]};
  std::sort(axes.begin(), axes.end());
  return axes;
}

report::Series path_series(const std::string& name, const Trajectory& t,
                           const std::array<int, 2>& axes, const metrics::Alignment* align) {
  report::Series s;
  s.name = name;
  for (const auto& p : t.poses) {
    const Eigen::Vector3d q = align ? align->apply(p.translation()) : p.translation();
    s.x.push_back(q(axes[0]));
    s.y.push_back(q(axes[1]));
  }
  return s;
}

}  // namespace

std::vector<Figure> trajectory_figures(const Trajectory& est, const Trajectory& gt,
                                       const metrics::AteResult& ate, const metrics::RpeResult& rpe,
                                       const metrics::KittiDrift& drift) {
  std::vector<Figure> figures;
  const auto axes = plot_axes(gt);

  report::LinePlotOptions top;
  top.title = std::string("Trajectory in the ") + kAxisNames[axes[0]] + "-" + kAxisNames[axes[1]] +
              " plane";
  top.x_label = std::string(kAxisNames[axes[0]]) + " [m]";
  top.y_label = std::string(kAxisNames[axes[1]]) + " [m]";
  top.equal_aspect = true;
  figures.push_back({"trajectory.png",
                     "Ground truth and estimate (aligned as for ATE), seen from above.",
                     report::line_plot({path_series("ground truth", gt, axes, nullptr),
                                        path_series("estimate", est, axes, &ate.alignment)},
                                       top)});

  const std::vector<double> along = gt.path_lengths_m();
  report::Series ate_series{"ATE", along, ate.errors_m};
  report::Series rpe_series{"RPE translation", {}, {}};
  for (std::size_t k = 0; k < rpe.errors.size(); ++k) {
    rpe_series.x.push_back(along[rpe.last_index[k]]);
    rpe_series.y.push_back(rpe.errors[k].translation_m);
  }
  report::LinePlotOptions err;
  err.title = "Error along the path";
  err.x_label = "distance travelled [m]";
  err.y_label = "error [m]";
  figures.push_back({"error_along_path.png",
                     "Absolute position error after alignment, and the relative translation "
                     "error of each RPE pair, against the distance travelled.",
                     report::line_plot({ate_series, rpe_series}, err)});

  if (drift.valid()) {
    std::vector<report::Sample> samples;
    for (const auto& l : drift.per_length) {
      char name[32];
      std::snprintf(name, sizeof(name), "%g m", l.length_m);
      report::Sample s{name, {}};
      for (const auto& seg : drift.segments) {
        if (seg.length_m == l.length_m) s.values.push_back(100.0 * seg.translation_error_per_m);
      }
      samples.push_back(s);
    }
    report::BoxPlotOptions box;
    box.title = "KITTI translational error by segment length";
    box.x_label = "segment length";
    box.y_label = "translational error [%]";
    figures.push_back({"kitti_drift.png",
                       "Translational error of every KITTI segment, by segment length.",
                       report::box_plot(samples, box)});
  }
  return figures;
}

}  // namespace sb::tools
