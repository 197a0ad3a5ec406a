#include "core/report/figure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/report/figure_parts.hpp"

namespace sb::report {

Rgb series_color(std::size_t index) {
  static constexpr Rgb kTab10[10] = {
      {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207},
  };
  return kTab10[index % 10];
}

namespace detail {

Linear x_mapping(const PlotFrame& f) {
  const double scale = (f.right_px - f.left_px) / (f.x.hi - f.x.lo);
  return Linear{f.left_px - scale * f.x.lo, scale};
}

Linear y_mapping(const PlotFrame& f) {
  const double scale = -(f.bottom_px - f.top_px) / (f.y.hi - f.y.lo);
  return Linear{f.bottom_px - scale * f.y.lo, scale};
}

void check_options(const FigureOptions& o, const char* figure) {
  if (o.width_px < 200 || o.width_px > 8000 || o.height_px < 150 || o.height_px > 8000) {
    throw std::invalid_argument(std::string(figure) + ": size " + std::to_string(o.width_px) +
                                " x " + std::to_string(o.height_px) +
                                " px; expected width 200 to 8000 and height 150 to 8000");
  }
}

int text_height(double scale, int thickness) {
  const Canvas::TextBox b = Canvas::measure("Ag", scale, thickness);
  return b.height + b.baseline;
}

int widest(const std::vector<std::string>& texts, double scale) {
  int w = 0;
  for (const auto& t : texts) w = std::max(w, Canvas::measure(t, scale, 1).width);
  return w;
}

std::vector<std::string> tick_labels(const Axis& a) {
  std::vector<std::string> out;
  for (const double t : a.ticks()) out.push_back(a.tick_label(t));
  return out;
}

int top_margin(const FigureOptions& o) {
  if (o.title.empty()) return 18;
  return 14 + text_height(kTitleScale, kTitleThickness) + 12;
}

int bottom_margin(const FigureOptions& o, int tick_lines) {
  int m = kTickLength + 6 + tick_lines * (text_height(kTickScale) + 4) + 10;
  if (!o.x_label.empty()) m += text_height(kLabelScale) + 6;
  return m;
}

int left_margin(const FigureOptions& o, const std::vector<std::string>& y_labels) {
  int m = 12 + widest(y_labels, kTickScale) + 6 + kTickLength;
  if (!o.y_label.empty()) m += text_height(kLabelScale) + 10;
  return m;
}

PlotFrame frame_from(const FigureOptions& o, const Margins& m) {
  PlotFrame f;
  f.left_px = m.left;
  f.top_px = m.top;
  f.right_px = std::max(o.width_px - 1 - m.right, m.left + 10);
  f.bottom_px = std::max(o.height_px - 1 - m.bottom, m.top + 10);
  return f;
}

void draw_title(Canvas& c, const FigureOptions& o, const PlotFrame& f) {
  if (o.title.empty()) return;
  c.text(o.title, (f.left_px + f.right_px) / 2, 14, kTitleScale, kInk, kTitleThickness, 0.5, 0.0);
}

void draw_axis_titles(Canvas& c, const FigureOptions& o, const PlotFrame& f) {
  if (!o.x_label.empty()) {
    c.text(o.x_label, (f.left_px + f.right_px) / 2, c.height() - 10, kLabelScale, kInk, 1, 0.5,
           1.0);
  }
  if (!o.y_label.empty()) {
    c.text_upwards(o.y_label, 12 + text_height(kLabelScale) / 2, (f.top_px + f.bottom_px) / 2,
                   kLabelScale, kInk, 1);
  }
}

void draw_frame(Canvas& c, const PlotFrame& f) {
  c.rect(f.left_px, f.top_px, f.right_px, f.bottom_px, kInk, 1);
}

void draw_no_data(Canvas& c, const PlotFrame& f) {
  c.text("no data", (f.left_px + f.right_px) / 2, (f.top_px + f.bottom_px) / 2, kLabelScale, kMuted,
         1, 0.5, 0.5);
}

void x_ticks(Canvas& c, const Axis& a, Linear to_px, int edge_px, int lo_px, int hi_px, bool grid,
             int grid_end_px) {
  for (const double t : a.ticks()) {
    const double px = to_px(t);
    if (px < lo_px - 0.5 || px > hi_px + 0.5) continue;
    if (grid) c.line(px, grid_end_px, px, edge_px, kGrid, 1);
    c.line(px, edge_px, px, edge_px + kTickLength, kInk, 1);
    c.text(a.tick_label(t), static_cast<int>(std::lround(px)), edge_px + kTickLength + 5,
           kTickScale, kInk, 1, 0.5, 0.0);
  }
}

void y_ticks(Canvas& c, const Axis& a, Linear to_px, int edge_px, int lo_px, int hi_px,
             bool right_side, bool grid, int grid_end_px) {
  const int dir = right_side ? 1 : -1;
  for (const double t : a.ticks()) {
    const double py = to_px(t);
    if (py < lo_px - 0.5 || py > hi_px + 0.5) continue;
    if (grid) c.line(edge_px, py, grid_end_px, py, kGrid, 1);
    c.line(edge_px, py, edge_px + dir * kTickLength, py, kInk, 1);
    c.text(a.tick_label(t), edge_px + dir * (kTickLength + 4), static_cast<int>(std::lround(py)),
           kTickScale, kInk, 1, right_side ? 0.0 : 1.0, 0.5);
  }
}

void extend(double v, double& lo, double& hi) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

Rgb tint(Rgb color, double amount) {
  auto mix = [amount](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(255.0 - (255.0 - v) * amount));
  };
  return Rgb{mix(color.r), mix(color.g), mix(color.b)};
}

}  // namespace detail

}  // namespace sb::report
