// Axis ranges, tick positions and the mapping from data to pixels that every figure uses.
//
// Ticks follow the usual 1-2-5 rule: the step is 1, 2 or 5 times a power of ten and ticks sit at
// its multiples, so labels read 0, 0.5, 1.0 rather than 0.13, 0.63.
#pragma once

#include <string>
#include <vector>

namespace sb::report {

// A shown data range and its tick step.
struct Axis {
  double lo = 0.0;    // data value at the low end (left or bottom edge of the plot area)
  double hi = 1.0;    // data value at the high end; always > lo
  double step = 0.2;  // tick spacing, 1, 2 or 5 times a power of ten

  // Multiples of step in [lo, hi], ascending.
  std::vector<double> ticks() const;
  // Text of a tick value with as many decimals as step needs ("0.5", "12"), or in scientific
  // notation when the range reaches 1e6 or the step is below 1e-4.
  std::string tick_label(double value) const;
};

// 1, 2 or 5 times a power of ten, near span / target_ticks. span > 0, target_ticks >= 1.
double nice_step(double span, int target_ticks);

// The range to show data in [data_min, data_max]: widened by margin times the span on each side
// (0.05 keeps the extreme points off the frame), with a step for about target_ticks ticks.
// Degenerate input never gives an empty range: non-finite bounds (no data) give [0, 1], and equal
// bounds v give v +- 10% of |v| (v +- 0.5 for v = 0).
Axis fit_axis(double data_min, double data_max, double margin = 0.05, int target_ticks = 6);

// The plot area of a figure in pixels and the data range it shows. Pixel coordinates have their
// origin at the top-left corner of the image, x to the right and y down, with pixel (c, r) centred
// on the integer point (c, r); left_px..right_px and top_px..bottom_px are the frame lines.
struct PlotFrame {
  int left_px = 0;
  int top_px = 0;
  int right_px = 1;
  int bottom_px = 1;
  Axis x;
  Axis y;

  // Pixel column of data x: x.lo maps to left_px and x.hi to right_px, linearly in between.
  double x_to_px(double value) const {
    return left_px + (value - x.lo) / (x.hi - x.lo) * (right_px - left_px);
  }
  // Pixel row of data y: y.lo maps to bottom_px and y.hi to top_px, linearly in between.
  double y_to_px(double value) const {
    return bottom_px - (value - y.lo) / (y.hi - y.lo) * (bottom_px - top_px);
  }
};

}  // namespace sb::report
