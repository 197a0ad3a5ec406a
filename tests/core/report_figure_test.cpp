#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/report/figure.hpp"

namespace sb::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<Series> two_waves() {
  Series a{"sin", {}, {}};
  Series b{"cos", {}, {}};
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.05 * i;
    a.x.push_back(t);
    a.y.push_back(std::sin(t));
    b.x.push_back(t);
    b.y.push_back(2.0 * std::cos(t));
  }
  return {a, b};
}

std::size_t count_color(const RgbImage& img, Rgb color) {
  std::size_t n = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) n += img.at(r, c) == color;
  }
  return n;
}

TEST(ReportLinePlot, DecodesToRequestedSizeAndIsDeterministic) {
  LinePlotOptions o;
  o.width_px = 640;
  o.height_px = 400;
  o.title = "Waves";
  o.x_label = "time [s]";
  o.y_label = "value [m]";
  const PngBytes first = line_plot(two_waves(), o);
  const PngBytes second = line_plot(two_waves(), o);
  EXPECT_EQ(first, second);
  const RgbImage img = decode_png(first);
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 400);
}

TEST(ReportLinePlot, DrawsEachSeriesInItsColourWhereTheAxesMapIt) {
  LinePlotOptions o;
  o.legend = false;  // so that only the lines can supply the series colours
  const auto series = two_waves();
  const RgbImage img = decode_png(line_plot(series, o));
  const PlotFrame f = line_plot_frame(series, o);
  ASSERT_EQ(img.cols, 800);
  ASSERT_EQ(img.rows, 500);
  EXPECT_NE(series_color(0), series_color(1));
  for (std::size_t i = 0; i < series.size(); ++i) {
    // A 2-pixel line across some 700 columns covers well over 500 pixels in full colour.
    EXPECT_GT(count_color(img, series_color(i)), 500u) << series[i].name;
    // Where the axes put sample 30 (t = 1.5, far from where the waves cross), the pixel is the
    // series colour.
    const int c = static_cast<int>(std::lround(f.x_to_px(series[i].x[30])));
    const int r = static_cast<int>(std::lround(f.y_to_px(series[i].y[30])));
    EXPECT_EQ(img.at(r, c), series_color(i)) << series[i].name;
  }
  // Data stays inside the frame: x spans the data plus 5 % on each side.
  EXPECT_NEAR(f.x.lo, -0.5, 1e-12);
  EXPECT_NEAR(f.x.hi, 10.5, 1e-12);
  EXPECT_EQ(img.at(5, 5), (Rgb{255, 255, 255}));
}

TEST(ReportLinePlot, EqualAspectSharesScaleAndStep) {
  Series loop{"trajectory", {0, 10, 10, 0, 0}, {0, 0, 2, 2, 0}};
  LinePlotOptions o;
  o.equal_aspect = true;
  const PlotFrame f = line_plot_frame({loop}, o);
  const double ux = (f.x.hi - f.x.lo) / (f.right_px - f.left_px);
  const double uy = (f.y.hi - f.y.lo) / (f.bottom_px - f.top_px);
  EXPECT_NEAR(ux, uy, 1e-12 * ux);
  EXPECT_EQ(f.x.step, f.y.step);
  EXPECT_LE(f.x.lo, 0.0);
  EXPECT_GE(f.x.hi, 10.0);
  EXPECT_LE(f.y.lo, 0.0);
  EXPECT_GE(f.y.hi, 2.0);
  EXPECT_EQ(decode_png(line_plot({loop}, o)).cols, 800);
}

TEST(ReportLinePlot, DegenerateInputDrawsWithoutFailing) {
  LinePlotOptions o;
  const std::vector<std::vector<Series>> cases = {
      {},
      {Series{"empty", {}, {}}},
      {Series{"flat", {1, 2, 3}, {5, 5, 5}}},
      {Series{"one point", {3}, {4}}},
      {Series{"nan", {kNaN, kNaN}, {kNaN, 1.0}}},
      {Series{"gaps", {0, 1, kNaN, 3, 4}, {0, 1, 2, std::numeric_limits<double>::infinity(), 4}}},
  };
  for (const auto& c : cases) {
    const RgbImage img = decode_png(line_plot(c, o));
    EXPECT_EQ(img.cols, 800);
    EXPECT_EQ(img.rows, 500);
    const PlotFrame f = line_plot_frame(c, o);
    EXPECT_LT(f.x.lo, f.x.hi);
    EXPECT_LT(f.y.lo, f.y.hi);
    EXPECT_TRUE(std::isfinite(f.x.lo) && std::isfinite(f.y.hi));
  }
  // Equal values get a range around them.
  const PlotFrame flat = line_plot_frame(cases[2], o);
  EXPECT_NEAR(flat.y.lo, 4.5, 1e-12);
  EXPECT_NEAR(flat.y.hi, 5.5, 1e-12);
}

TEST(ReportLinePlot, RejectsMismatchedSeriesAndBadSizes) {
  EXPECT_THROW(line_plot({Series{"bad", {1, 2}, {1}}}), std::invalid_argument);
  LinePlotOptions o;
  o.width_px = 10;
  EXPECT_THROW(line_plot({}, o), std::invalid_argument);
}

TEST(ReportBoxStats, QuartilesWhiskersAndOutliers) {
  const BoxStats a = box_stats({10, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, kNaN});
  EXPECT_EQ(a.count, 11u);
  EXPECT_DOUBLE_EQ(a.median, 5.0);
  EXPECT_DOUBLE_EQ(a.q1, 2.5);
  EXPECT_DOUBLE_EQ(a.q3, 7.5);
  EXPECT_DOUBLE_EQ(a.whisker_low, 0.0);
  EXPECT_DOUBLE_EQ(a.whisker_high, 10.0);
  EXPECT_TRUE(a.outliers.empty());
  // numpy.percentile([2, 3, 4, 5, 6, 20], [25, 50, 75]) = 3.25, 4.5, 5.75; fence 5.75 + 3.75.
  const BoxStats b = box_stats({2, 3, 4, 5, 6, 20});
  EXPECT_DOUBLE_EQ(b.q1, 3.25);
  EXPECT_DOUBLE_EQ(b.median, 4.5);
  EXPECT_DOUBLE_EQ(b.q3, 5.75);
  EXPECT_DOUBLE_EQ(b.whisker_high, 6.0);
  EXPECT_EQ(b.outliers, std::vector<double>{20.0});
  EXPECT_EQ(box_stats({}).count, 0u);
  EXPECT_TRUE(std::isnan(box_stats({kNaN}).median));
}

TEST(ReportBoxPlot, MedianLineSitsOnTheMappedRow) {
  const std::vector<Sample> samples = {
      {"uniform", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
      {"skewed", {2, 3, 4, 5, 6, 20}},
  };
  BoxPlotOptions o;
  o.title = "Errors";
  o.y_label = "error [m]";
  const PlotFrame f = box_plot_frame(samples, o);
  // All values span [0, 20]; the axis adds 5 % each side.
  EXPECT_NEAR(f.y.lo, -1.0, 1e-12);
  EXPECT_NEAR(f.y.hi, 21.0, 1e-12);
  const PngBytes png = box_plot(samples, o);
  EXPECT_EQ(png, box_plot(samples, o));
  const RgbImage img = decode_png(png);
  ASSERT_EQ(img.cols, 800);
  ASSERT_EQ(img.rows, 500);
  const double medians[2] = {5.0, 4.5};
  for (int i = 0; i < 2; ++i) {
    const double expected_row = f.top_px + (21.0 - medians[i]) / 22.0 * (f.bottom_px - f.top_px);
    EXPECT_NEAR(f.y_to_px(medians[i]), expected_row, 1e-9);
    // The median is the only pure black inside the plot area on the box's centre column.
    const int col = static_cast<int>(std::lround(f.x_to_px(i)));
    double sum = 0.0;
    int n = 0;
    for (int r = f.top_px + 2; r < f.bottom_px - 1; ++r) {
      if (img.at(r, col) == (Rgb{0, 0, 0})) {
        sum += r;
        ++n;
      }
    }
    ASSERT_GT(n, 0) << samples[i].name;
    EXPECT_NEAR(sum / n, expected_row, 0.75) << samples[i].name;
  }
  // The outlier 20 of the second sample is a dot in its colour.
  const int oc = static_cast<int>(std::lround(f.x_to_px(1)));
  const int orow = static_cast<int>(std::lround(f.y_to_px(20.0)));
  EXPECT_EQ(img.at(orow, oc), series_color(1));
}

TEST(ReportBoxPlot, EmptyAndConstantSamplesDraw) {
  const RgbImage img =
      decode_png(box_plot({{"none", {}}, {"constant", {3, 3, 3}}, {"nan", {kNaN}}}));
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(decode_png(box_plot({})).rows, 500);
}

TEST(ReportImageFigure, FloatAndByteImagesDraw) {
  std::vector<float> ping(64 * 32);
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 32; ++c) ping[r * 32 + c] = static_cast<float>(r * c);
  }
  ping[0] = std::numeric_limits<float>::quiet_NaN();
  ImageFigureOptions o;
  o.colormap = Colormap::kViridis;
  o.nan_color = Rgb{255, 0, 255};
  o.title = "ping";
  const PngBytes png = image_figure(ping.data(), 64, 32, o);
  EXPECT_EQ(png, image_figure(ping.data(), 64, 32, o));
  const RgbImage img = decode_png(png);
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 500);
  EXPECT_GT(count_color(img, Rgb{255, 0, 255}), 10u);  // the NaN cell, enlarged

  std::vector<std::uint8_t> bytes(20 * 30, 7);  // all equal
  const RgbImage flat = decode_png(image_figure(bytes.data(), 20, 30));
  EXPECT_EQ(flat.rows, 500);
  EXPECT_EQ(decode_png(image_figure(static_cast<const float*>(nullptr), 0, 0)).cols, 800);
  EXPECT_THROW(image_figure(static_cast<const float*>(nullptr), 2, 2), std::invalid_argument);
  ImageFigureOptions bad;
  bad.value_min = 2.0;
  bad.value_max = 1.0;
  EXPECT_THROW(image_figure(ping.data(), 64, 32, bad), std::invalid_argument);
}

TEST(ReportAxis, NiceStepsAndLabels) {
  EXPECT_DOUBLE_EQ(nice_step(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(nice_step(1.0, 4), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(700.0, 7), 100.0);
  Axis a{-0.5, 10.5, 2.0};
  EXPECT_EQ(a.ticks(), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  Axis b{0.0, 1.0, 0.2};
  EXPECT_EQ(b.ticks().size(), 6u);
  EXPECT_EQ(b.tick_label(b.ticks()[3]), "0.6");
  Axis c{0.0, 3e6, 5e5};
  EXPECT_EQ(c.tick_label(1.5e6), "1.5e+06");
  const Axis none = fit_axis(kNaN, kNaN);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 1.0);
  const Axis zero = fit_axis(0.0, 0.0);
  EXPECT_EQ(zero.lo, -0.5);
  EXPECT_EQ(zero.hi, 0.5);
}

}  // namespace
}  // namespace sb::report
