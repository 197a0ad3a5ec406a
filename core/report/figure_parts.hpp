// The parts line_plot, box_plot and image_figure share: colours, font sizes, margins, ticks and
// titles. Internal to core/report (namespace detail); callers use figure.hpp.
#pragma once

#include <string>
#include <vector>

#include "core/report/axis.hpp"
#include "core/report/canvas.hpp"
#include "core/report/figure.hpp"

namespace sb::report::detail {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{40, 40, 40};  // frame, ticks and text; the box plot's median alone is black
constexpr Rgb kMuted{110, 110, 110};
constexpr Rgb kGrid{228, 228, 228};
constexpr Rgb kBlack{0, 0, 0};

// FONT_HERSHEY_SIMPLEX scales: tick labels about 10 px tall, axis titles 11 px, the title 15 px.
constexpr double kTickScale = 0.45;
constexpr double kLabelScale = 0.5;
constexpr double kTitleScale = 0.65;
constexpr int kTitleThickness = 2;
constexpr int kTickLength = 5;
constexpr int kPixelsPerTick = 90;  // tick steps give about one tick per this many pixels

// Space around the plot area, pixels.
struct Margins {
  int left = 0;
  int top = 0;
  int right = 0;
  int bottom = 0;
};

// A data-to-pixel mapping offset + scale * value; every figure axis is linear.
struct Linear {
  double offset = 0.0;
  double scale = 1.0;
  double operator()(double value) const { return offset + scale * value; }
};
Linear x_mapping(const PlotFrame& f);
Linear y_mapping(const PlotFrame& f);

// Throws std::invalid_argument naming figure when the size is out of range.
void check_options(const FigureOptions& o, const char* figure);

// Height of a line of text including descenders, and the widest of texts, in pixels.
int text_height(double scale, int thickness = 1);
int widest(const std::vector<std::string>& texts, double scale);
std::vector<std::string> tick_labels(const Axis& a);

// Margins: the title band above; ticks, tick_lines lines of labels and the x title below; the
// y title and the widest y tick label on the left.
int top_margin(const FigureOptions& o);
int bottom_margin(const FigureOptions& o, int tick_lines);
int left_margin(const FigureOptions& o, const std::vector<std::string>& y_labels);
// The frame lines for margins m (axes left at their defaults); the plot area keeps 10 px at least.
PlotFrame frame_from(const FigureOptions& o, const Margins& m);

void draw_title(Canvas& c, const FigureOptions& o, const PlotFrame& f);
void draw_axis_titles(Canvas& c, const FigureOptions& o, const PlotFrame& f);
void draw_frame(Canvas& c, const PlotFrame& f);
// "no data" in the middle of the plot area.
void draw_no_data(Canvas& c, const PlotFrame& f);

// Tick marks and labels of axis a below the horizontal edge at row edge_px, for ticks that map
// into columns lo_px..hi_px; with grid, light lines up to row grid_end_px.
void x_ticks(Canvas& c, const Axis& a, Linear to_px, int edge_px, int lo_px, int hi_px, bool grid,
             int grid_end_px);
// The same beside the vertical edge at column edge_px, labels to its left or (right_side) right.
void y_ticks(Canvas& c, const Axis& a, Linear to_px, int edge_px, int lo_px, int hi_px,
             bool right_side, bool grid, int grid_end_px);

// Widens [lo, hi] to take v when v is finite.
void extend(double v, double& lo, double& hi);
// color moved towards white: amount 1 keeps it, 0 gives white.
Rgb tint(Rgb color, double amount);

}  // namespace sb::report::detail
