// box_plot and box_plot_frame (declared in figure.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/report/figure.hpp"
#include "core/report/figure_parts.hpp"

namespace sb::report {

using namespace detail;  // the shared figure parts

namespace {

constexpr double kCountScale = 0.4;

void check_box_options(const BoxPlotOptions& o) {
  check_options(o, "box_plot");
  if (!(o.box_width >= 0.05 && o.box_width <= 1.0)) {
    throw std::invalid_argument("box_plot: box_width " + std::to_string(o.box_width) +
                                "; expected a fraction of the space per sample, 0.05 to 1");
  }
}

// text centred on cx and fitted into max_px: a smaller font first, then (cut) cut short with "..";
// text that still does not fit is left out.
void draw_slot_label(Canvas& c, const std::string& text, int cx, int y, int max_px, double scale,
                     Rgb color, bool cut) {
  while (scale > 0.34 && Canvas::measure(text, scale, 1).width > max_px) scale -= 0.05;
  std::string shown = text;
  for (std::size_t keep = text.size();
       cut && keep > 1 && Canvas::measure(shown, scale, 1).width > max_px;) {
    shown = text.substr(0, --keep) + "..";
  }
  if (Canvas::measure(shown, scale, 1).width > max_px) return;
  c.text(shown, cx, y, scale, color, 1, 0.5, 0.0);
}

void draw_box(Canvas& c, const PlotFrame& f, const BoxStats& s, double cx, double half, Rgb color) {
  const int x0 = static_cast<int>(std::lround(cx - half));
  const int x1 = static_cast<int>(std::lround(cx + half));
  const int y_q3 = static_cast<int>(std::lround(f.y_to_px(s.q3)));
  const int y_q1 = static_cast<int>(std::lround(f.y_to_px(s.q1)));
  const double cap = 0.5 * half;
  const double y_low = f.y_to_px(s.whisker_low), y_high = f.y_to_px(s.whisker_high);
  c.line(cx, y_q1, cx, y_low, color, 2);
  c.line(cx - cap, y_low, cx + cap, y_low, color, 2);
  c.line(cx, y_q3, cx, y_high, color, 2);
  c.line(cx - cap, y_high, cx + cap, y_high, color, 2);
  c.fill_rect(x0, y_q3, x1, y_q1, tint(color, 0.35));
  c.rect(x0, y_q3, x1, y_q1, color, 2);
  const double y_median = f.y_to_px(s.median);
  c.line(x0, y_median, x1, y_median, kBlack, 2);
  for (const double v : s.outliers) c.circle(cx, f.y_to_px(v), 3.0, color, true);
}

}  // namespace

PlotFrame box_plot_frame(const std::vector<Sample>& samples, const BoxPlotOptions& o) {
  check_box_options(o);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : samples) {
    for (const double v : s.values) extend(v, lo, hi);
  }
  PlotFrame f;
  f.y = fit_axis(lo, hi);
  for (int pass = 0; pass < 2; ++pass) {
    Margins m;
    m.top = top_margin(o);
    m.bottom = bottom_margin(o, 2);  // the name and the count
    m.left = left_margin(o, tick_labels(f.y));
    m.right = 20;
    f = frame_from(o, m);
    f.y = fit_axis(lo, hi, 0.05, std::max(2, (f.bottom_px - f.top_px) / 60));
  }
  f.x.lo = -0.5;
  f.x.hi = std::max(static_cast<double>(samples.size()), 1.0) - 0.5;
  f.x.step = 1.0;
  return f;
}

PngBytes box_plot(const std::vector<Sample>& samples, const BoxPlotOptions& o) {
  const PlotFrame f = box_plot_frame(samples, o);
  Canvas c(o.width_px, o.height_px, kWhite);
  y_ticks(c, f.y, y_mapping(f), f.left_px, f.top_px, f.bottom_px, false, true, f.right_px);
  const double slot_px = f.x_to_px(1.0) - f.x_to_px(0.0);
  const int label_y = f.bottom_px + kTickLength + 5;
  bool any = false;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double cx = f.x_to_px(static_cast<double>(i));
    const int label_x = static_cast<int>(std::lround(cx));
    c.line(cx, f.bottom_px, cx, f.bottom_px + kTickLength, kInk, 1);
    const int max_px = static_cast<int>(slot_px) - 6;
    draw_slot_label(c, samples[i].name, label_x, label_y, max_px, kTickScale, kInk, true);
    const BoxStats s = box_stats(samples[i].values);
    draw_slot_label(c, "n=" + std::to_string(s.count), label_x,
                    label_y + text_height(kTickScale) + 4, max_px, kCountScale, kMuted, false);
    if (s.count == 0) continue;
    any = true;
    draw_box(c, f, s, cx, 0.5 * o.box_width * slot_px, series_color(i));
  }
  if (!any) draw_no_data(c, f);
  draw_frame(c, f);
  draw_axis_titles(c, o, f);
  draw_title(c, o, f);
  return c.png();
}

}  // namespace sb::report
