// PNG figures for run reports: line plots, box plots and scalar images.
//
// Every figure is drawn on a Canvas and returned as PNG bytes, ready for write_png or
// HtmlReport::figure. The output depends on the input only: the same call gives the same bytes.
// Degenerate input draws an empty or flat figure rather than failing: empty series, values that
// are all equal, and NaN or infinite values (skipped; in a line they break it) are all fine. Text
// is ASCII (FONT_HERSHEY_SIMPLEX has no other glyphs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/report/axis.hpp"
#include "core/report/box_stats.hpp"
#include "core/report/canvas.hpp"

namespace sb::report {

// What every figure has.
struct FigureOptions {
  int width_px = 800;   // image size, 200 to 8000; throws std::invalid_argument outside
  int height_px = 500;  // 150 to 8000
  std::string title;    // above the plot; none when empty
  std::string x_label;  // axis titles, with the unit: "x [m]", "time [s]"; none when empty
  std::string y_label;
};

// One line of a line plot: points (x[i], y[i]). x and y have the same length; a point with a
// non-finite coordinate breaks the line there.
struct Series {
  std::string name;  // legend entry; a series with an empty name is left out of the legend
  std::vector<double> x;
  std::vector<double> y;
};

struct LinePlotOptions : FigureOptions {
  // One data unit spans as many pixels on x as on y, and both axes share one tick step: the
  // shape of a top-down trajectory is kept. The range of one axis grows to fill the plot area.
  bool equal_aspect = false;
  int line_width_px = 2;     // 1 to 10
  int marker_radius_px = 0;  // > 0 draws a dot at every point as well, 0 to 10
  bool legend = true;        // drawn in the plot corner that covers the fewest points
};

// Colour of series (or sample) index i: the 10 colours of matplotlib's "tab10" cycle, repeating
// after 10.
Rgb series_color(std::size_t index);

// Where line_plot puts its plot area and which data range it shows; line_plot draws with exactly
// this frame. Throws std::invalid_argument as line_plot does.
PlotFrame line_plot_frame(const std::vector<Series>& series, const LinePlotOptions& options = {});

// A line plot of the series over a white background: frame, grid and tick labels on both axes,
// axis titles, title and legend. Series i is drawn in series_color(i), in order, so later series
// lie on top. Throws std::invalid_argument naming the series when its x and y differ in length,
// or naming the option that is out of range.
PngBytes line_plot(const std::vector<Series>& series, const LinePlotOptions& options = {});

// One box of a box plot.
struct Sample {
  std::string name;  // under the box (smaller or cut short when the slot is narrow), "n=N" below
  std::vector<double> values;
};

struct BoxPlotOptions : FigureOptions {
  double box_width = 0.5;  // box width as a fraction of the space per sample, 0.05 to 1
};

// The frame box_plot draws with: sample i is centred on x = i, x spans [-0.5, n - 0.5], and y
// spans the finite values of all samples (fit_axis with the default margin).
PlotFrame box_plot_frame(const std::vector<Sample>& samples, const BoxPlotOptions& options = {});

// A box plot: per sample (box_stats), a box from q1 to q3 filled with a light tint of
// series_color(i) and outlined in it, the median as a black line 2 pixels thick across the box,
// whiskers with caps to the most extreme values within 1.5 IQR, and outliers as dots. A sample
// without finite values keeps its place and label but draws nothing.
PngBytes box_plot(const std::vector<Sample>& samples, const BoxPlotOptions& options = {});

struct ImageFigureOptions : FigureOptions {
  Colormap colormap = Colormap::kGray;
  // Values mapped to the ends of the colour map; NaN takes the smallest (largest) finite value of
  // the image. Values outside are clamped. An empty range (all values equal) widens by 10 % of the
  // value each side, as fit_axis does, so a flat image shows mid-map. Throws
  // std::invalid_argument when value_min > value_max.
  double value_min = std::numeric_limits<double>::quiet_NaN();
  double value_max = std::numeric_limits<double>::quiet_NaN();
  bool colorbar = true;  // a colour bar with value ticks right of the image
  // Data coordinates of the image's outer edges for the tick labels, e.g. bearing_deg left to
  // right and range_m top to bottom; NaN gives column and row numbers (0 at the left and top).
  double x_left = std::numeric_limits<double>::quiet_NaN();
  double x_right = std::numeric_limits<double>::quiet_NaN();
  double y_top = std::numeric_limits<double>::quiet_NaN();
  double y_bottom = std::numeric_limits<double>::quiet_NaN();
  bool keep_aspect = true;       // square pixels; false stretches the image over the plot area
  Rgb nan_color{255, 255, 255};  // drawn for non-finite values (e.g. outside a sonar fan)
};

// A rows x cols scalar image (row-major, row 0 at the top, data[r * cols + c]) with axes and
// colour bar. A 0 x 0 image draws the frame with "no data". Throws std::invalid_argument when
// rows or cols is negative, or data is null with rows * cols > 0.
PngBytes image_figure(const float* data, int rows, int cols,
                      const ImageFigureOptions& options = {});
PngBytes image_figure(const std::uint8_t* data, int rows, int cols,
                      const ImageFigureOptions& options = {});

}  // namespace sb::report
