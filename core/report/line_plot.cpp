// line_plot and line_plot_frame (declared in figure.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/report/figure.hpp"
#include "core/report/figure_parts.hpp"

namespace sb::report {

using namespace detail;  // the shared figure parts

namespace {

bool usable(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

void check_series(const std::vector<Series>& series, const LinePlotOptions& o) {
  check_options(o, "line_plot");
  if (o.line_width_px < 1 || o.line_width_px > 10 || o.marker_radius_px < 0 ||
      o.marker_radius_px > 10) {
    throw std::invalid_argument("line_plot: line_width_px " + std::to_string(o.line_width_px) +
                                ", marker_radius_px " + std::to_string(o.marker_radius_px) +
                                "; expected 1 to 10 and 0 to 10");
  }
  for (const auto& s : series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("line_plot: series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x values and " +
                                  std::to_string(s.y.size()) + " y values; expected equal counts");
    }
  }
}

// Both axes take the units per pixel u of the axis that needs more, so the other widens around
// its centre, and share one tick step.
void equalize(PlotFrame& f) {
  const double w = f.right_px - f.left_px;
  const double h = f.bottom_px - f.top_px;
  const double u = std::max((f.x.hi - f.x.lo) / w, (f.y.hi - f.y.lo) / h);
  const double cx = 0.5 * (f.x.lo + f.x.hi);
  const double cy = 0.5 * (f.y.lo + f.y.hi);
  f.x.lo = cx - 0.5 * u * w;
  f.x.hi = cx + 0.5 * u * w;
  f.y.lo = cy - 0.5 * u * h;
  f.y.hi = cy + 0.5 * u * h;
  f.x.step = f.y.step = nice_step(u * kPixelsPerTick, 1);
}

struct Box {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool holds(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

void draw_legend(Canvas& c, const std::vector<Series>& series, const PlotFrame& f,
                 const LinePlotOptions& o) {
  std::vector<std::size_t> named;
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (!series[i].name.empty()) named.push_back(i);
  }
  if (!o.legend || named.empty()) return;
  constexpr int kPad = 8, kSwatch = 24, kGap = 6, kInset = 8;
  const int row_h = text_height(kTickScale) + 6;
  int text_w = 0;
  for (const std::size_t i : named) {
    text_w = std::max(text_w, Canvas::measure(series[i].name, kTickScale, 1).width);
  }
  const int w = kPad + kSwatch + kGap + text_w + kPad;
  const int h = kPad + static_cast<int>(named.size()) * row_h;
  // Corners in order of preference; the first that covers the fewest points wins.
  const Box corners[4] = {
      {f.right_px - kInset - w, f.top_px + kInset, f.right_px - kInset, f.top_px + kInset + h},
      {f.left_px + kInset, f.top_px + kInset, f.left_px + kInset + w, f.top_px + kInset + h},
      {f.right_px - kInset - w, f.bottom_px - kInset - h, f.right_px - kInset,
       f.bottom_px - kInset},
      {f.left_px + kInset, f.bottom_px - kInset - h, f.left_px + kInset + w, f.bottom_px - kInset},
  };
  std::size_t covered[4] = {0, 0, 0, 0};
  for (const auto& s : series) {
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double px = f.x_to_px(s.x[k]), py = f.y_to_px(s.y[k]);
      for (int q = 0; q < 4; ++q) covered[q] += corners[q].holds(px, py);
    }
  }
  const Box& b = corners[std::min_element(covered, covered + 4) - covered];
  c.fill_rect(b.x0, b.y0, b.x1, b.y1, kWhite, 0.85);
  c.rect(b.x0, b.y0, b.x1, b.y1, Rgb{190, 190, 190}, 1);
  for (std::size_t r = 0; r < named.size(); ++r) {
    const Rgb color = series_color(named[r]);
    const int cy = b.y0 + kPad / 2 + static_cast<int>(r) * row_h + row_h / 2;
    const int sx = b.x0 + kPad;
    c.line(sx, cy, sx + kSwatch, cy, color, o.line_width_px);
    if (o.marker_radius_px > 0) c.circle(sx + kSwatch / 2.0, cy, o.marker_radius_px, color, true);
    c.text(series[named[r]].name, sx + kSwatch + kGap, cy, kTickScale, kInk, 1, 0.0, 0.5);
  }
}

}  // namespace

PlotFrame line_plot_frame(const std::vector<Series>& series, const LinePlotOptions& o) {
  check_series(series, o);
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = x_hi;
  for (const auto& s : series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      extend(s.x[i], x_lo, x_hi);
      extend(s.y[i], y_lo, y_hi);
    }
  }
  PlotFrame f;
  f.x = fit_axis(x_lo, x_hi);
  f.y = fit_axis(y_lo, y_hi);
  // The left margin depends on the y tick labels, and the ticks on the plot size: three passes
  // settle both.
  for (int pass = 0; pass < 3; ++pass) {
    Margins m;
    m.top = top_margin(o);
    m.bottom = bottom_margin(o, 1);
    m.left = left_margin(o, tick_labels(f.y));
    const auto x_labels = tick_labels(f.x);
    // Room for half the last x label, which is centred on its tick.
    m.right = x_labels.empty() ? 20 : std::max(20, widest({x_labels.back()}, kTickScale) / 2 + 6);
    f = frame_from(o, m);
    f.x = fit_axis(x_lo, x_hi, 0.05, std::max(2, (f.right_px - f.left_px) / kPixelsPerTick));
    f.y = fit_axis(y_lo, y_hi, 0.05, std::max(2, (f.bottom_px - f.top_px) / 60));
    if (o.equal_aspect) equalize(f);
  }
  return f;
}

PngBytes line_plot(const std::vector<Series>& series, const LinePlotOptions& o) {
  const PlotFrame f = line_plot_frame(series, o);
  Canvas c(o.width_px, o.height_px, kWhite);
  x_ticks(c, f.x, x_mapping(f), f.bottom_px, f.left_px, f.right_px, true, f.top_px);
  y_ticks(c, f.y, y_mapping(f), f.left_px, f.top_px, f.bottom_px, false, true, f.right_px);
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  bool any = false;
  std::vector<double> px, py;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    px.resize(s.x.size());
    py.resize(s.y.size());
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const bool ok = usable(s.x[k], s.y[k]);
      any = any || ok;
      px[k] = ok ? f.x_to_px(s.x[k]) : kNone;
      py[k] = ok ? f.y_to_px(s.y[k]) : kNone;
    }
    c.polyline(px, py, series_color(i), o.line_width_px);
    if (o.marker_radius_px == 0) continue;
    for (std::size_t k = 0; k < px.size(); ++k) {
      if (std::isfinite(px[k])) c.circle(px[k], py[k], o.marker_radius_px, series_color(i), true);
    }
  }
  if (!any) draw_no_data(c, f);
  draw_frame(c, f);
  draw_legend(c, series, f, o);
  draw_axis_titles(c, o, f);
  draw_title(c, o, f);
  return c.png();
}

}  // namespace sb::report
