// image_figure (declared in figure.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/report/figure.hpp"
#include "core/report/figure_parts.hpp"

namespace sb::report {

using namespace detail;  // the shared figure parts

namespace {

constexpr int kBarGap = 14;  // between the image and the colour bar
constexpr int kBarWidth = 16;

void check_image(const float* data, int rows, int cols, const ImageFigureOptions& o) {
  check_options(o, "image_figure");
  if (rows < 0 || cols < 0 || (data == nullptr && static_cast<long long>(rows) * cols > 0)) {
    throw std::invalid_argument("image_figure: " + std::to_string(rows) + " x " +
                                std::to_string(cols) + " image" +
                                (data == nullptr ? " without data" : "") +
                                "; expected rows, cols >= 0 and rows * cols values");
  }
  if (o.value_min > o.value_max) {
    throw std::invalid_argument("image_figure: value_min " + std::to_string(o.value_min) +
                                " > value_max " + std::to_string(o.value_max) +
                                "; expected value_min <= value_max");
  }
}

// The value range mapped onto the colour map: the options where given, else the finite values.
// Values all equal (or none) widen as an axis would, so they land mid-map and the colour bar still
// spans a range.
Axis value_range(const float* data, std::size_t n, const ImageFigureOptions& o) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) extend(data[i], lo, hi);
  if (std::isfinite(o.value_min)) lo = o.value_min;
  if (std::isfinite(o.value_max)) hi = o.value_max;
  if (lo > hi) std::swap(lo, hi);  // one bound given, beyond every value
  return fit_axis(lo, hi, 0.0);
}

PngBytes draw(const float* data, int rows, int cols, const ImageFigureOptions& o) {
  check_image(data, rows, cols, o);
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  const Axis values = value_range(data, n, o);
  // Tick values of the image's outer edges.
  const bool has_x = std::isfinite(o.x_left) && std::isfinite(o.x_right) && o.x_left != o.x_right;
  const bool has_y = std::isfinite(o.y_top) && std::isfinite(o.y_bottom) && o.y_top != o.y_bottom;
  const double xl = has_x ? o.x_left : 0.0, xr = has_x ? o.x_right : std::max(cols, 1);
  const double yt = has_y ? o.y_top : 0.0, yb = has_y ? o.y_bottom : std::max(rows, 1);

  // Margins from the tick labels, which depend on the space left: two passes settle both.
  Axis xa = fit_axis(std::min(xl, xr), std::max(xl, xr), 0.0);
  Axis ya = fit_axis(std::min(yt, yb), std::max(yt, yb), 0.0);
  Axis bar = values;
  Margins m;
  m.top = top_margin(o);
  m.bottom = bottom_margin(o, 1);
  int area_w = 0, area_h = 0;
  for (int pass = 0; pass < 2; ++pass) {
    m.left = left_margin(o, tick_labels(ya));
    m.right = 16;
    if (o.colorbar) {
      m.right += kBarGap + kBarWidth + kTickLength + 4 + widest(tick_labels(bar), kTickScale);
    }
    area_w = std::max(o.width_px - m.left - m.right, 10);
    area_h = std::max(o.height_px - m.top - m.bottom, 10);
    xa = fit_axis(std::min(xl, xr), std::max(xl, xr), 0.0, std::max(2, area_w / kPixelsPerTick));
    ya = fit_axis(std::min(yt, yb), std::max(yt, yb), 0.0, std::max(2, area_h / 60));
    bar = fit_axis(values.lo, values.hi, 0.0, std::max(2, area_h / 60));
  }
  int iw = area_w, ih = area_h;
  if (o.keep_aspect && rows > 0 && cols > 0) {
    const double s =
        std::min(static_cast<double>(area_w) / cols, static_cast<double>(area_h) / rows);
    iw = std::max(1, static_cast<int>(std::lround(cols * s)));
    ih = std::max(1, static_cast<int>(std::lround(rows * s)));
  }
  const int x0 = m.left + (area_w - iw) / 2;  // centred in the space the margins leave
  const int y0 = m.top + (area_h - ih) / 2;

  Canvas c(o.width_px, o.height_px, kWhite);
  PlotFrame f;  // the line around the image
  f.left_px = x0 - 1;
  f.top_px = y0 - 1;
  f.right_px = x0 + iw;
  f.bottom_px = y0 + ih;
  if (n > 0) {
    c.scalar_image(data, rows, cols, values.lo, values.hi, o.colormap, o.nan_color, x0, y0, iw, ih);
  } else {
    draw_no_data(c, f);
  }
  draw_frame(c, f);
  // x_left lies on the left side of column 0 (pixel x0 - 0.5), x_right on the right of the last.
  const double sx = iw / (xr - xl), sy = ih / (yb - yt);
  x_ticks(c, xa, Linear{x0 - 0.5 - sx * xl, sx}, f.bottom_px, f.left_px, f.right_px, false, 0);
  y_ticks(c, ya, Linear{y0 - 0.5 - sy * yt, sy}, f.left_px, f.top_px, f.bottom_px, false, false, 0);
  if (o.colorbar) {
    const int bx = f.right_px + kBarGap;
    std::vector<float> ramp(static_cast<std::size_t>(ih));
    for (int r = 0; r < ih; ++r)
      ramp[r] = static_cast<float>(bar.hi - (r + 0.5) / ih * (bar.hi - bar.lo));
    c.scalar_image(ramp.data(), ih, 1, values.lo, values.hi, o.colormap, o.nan_color, bx, y0,
                   kBarWidth, ih);
    c.rect(bx - 1, y0 - 1, bx + kBarWidth, y0 + ih, kInk, 1);
    const double sb = -ih / (bar.hi - bar.lo);
    y_ticks(c, bar, Linear{y0 - 0.5 - sb * bar.hi, sb}, bx + kBarWidth, y0 - 1, y0 + ih, true,
            false, 0);
  }
  draw_axis_titles(c, o, f);
  draw_title(c, o, f);
  return c.png();
}

}  // namespace

PngBytes image_figure(const float* data, int rows, int cols, const ImageFigureOptions& options) {
  return draw(data, rows, cols, options);
}

PngBytes image_figure(const std::uint8_t* data, int rows, int cols,
                      const ImageFigureOptions& options) {
  std::vector<float> values;
  if (data != nullptr && rows > 0 && cols > 0) {
    values.assign(data, data + static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  }
  return draw(data == nullptr ? nullptr : values.data(), rows, cols, options);
}

}  // namespace sb::report
