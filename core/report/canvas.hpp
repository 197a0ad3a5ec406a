// The drawing surface figures are made on, and PNG in and out.
//
// A thin layer over OpenCV drawing (which stays inside canvas.cpp) with plain types: coordinates
// are pixels, origin at the top-left corner, x right and y down, pixel (c, r) centred on the
// integer point (c, r); fractional coordinates are kept to 1/16 pixel. Lines, circles and text are
// anti-aliased. Drawing is deterministic: the same calls give the same pixels and the same PNG
// bytes on every run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace sb::report {

using PngBytes = std::vector<std::uint8_t>;

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};

// Colour maps for scalar images; kGray maps low to black and high to white, the others are
// OpenCV's (matplotlib's viridis, inferno, magma and Google's turbo).
enum class Colormap { kGray, kViridis, kInferno, kMagma, kTurbo };

// An 8-bit RGB image, row-major, 3 bytes a pixel.
struct RgbImage {
  int rows = 0;
  int cols = 0;
  std::vector<std::uint8_t> pixels;  // rows * cols * 3 bytes: R, G, B

  // Pixel at row (0 at the top) and col (0 at the left), both in range.
  Rgb at(int row, int col) const {
    const std::size_t i = (static_cast<std::size_t>(row) * cols + col) * 3;
    return Rgb{pixels[i], pixels[i + 1], pixels[i + 2]};
  }
};

// Pixels of a PNG image (any bit depth or colour type, converted to 8-bit RGB). Throws InputError
// giving the byte count when png is not a readable PNG image.
RgbImage decode_png(const PngBytes& png);

// Writes PNG bytes to path through io::write_file_atomic (whole or not at all). Throws InputError
// naming path when it cannot be written.
void write_png(const std::filesystem::path& path, const PngBytes& png);

class Canvas {
 public:
  // A width_px x height_px image filled with background. Throws std::invalid_argument when a side
  // is outside 1..16384.
  Canvas(int width_px, int height_px, Rgb background);
  ~Canvas();
  Canvas(Canvas&&) noexcept;
  Canvas& operator=(Canvas&&) noexcept;

  int width() const;
  int height() const;

  // A straight line of thickness_px between two points.
  void line(double x0, double y0, double x1, double y1, Rgb color, int thickness_px);
  // Connected line segments through (xs[i], ys[i]); a non-finite coordinate breaks the line, and a
  // point with no finite neighbour is drawn as a dot of the line's thickness.
  void polyline(const std::vector<double>& xs, const std::vector<double>& ys, Rgb color,
                int thickness_px);
  // The rectangle between corners (x0, y0) and (x1, y1), both inclusive, outlined.
  void rect(int x0, int y0, int x1, int y1, Rgb color, int thickness_px);
  // The same rectangle filled; opacity below 1 blends color over what is there.
  void fill_rect(int x0, int y0, int x1, int y1, Rgb color, double opacity = 1.0);
  // A circle of radius_px around (x, y), filled or outlined with 1 pixel.
  void circle(double x, double y, double radius_px, Rgb color, bool filled);

  // Text is drawn in OpenCV's FONT_HERSHEY_SIMPLEX, which has ASCII glyphs only (other bytes show
  // as '?'). scale 1.0 gives capitals about 22 pixels tall.
  struct TextBox {
    int width = 0;
    int height = 0;    // from the baseline to the top of the tallest glyph
    int baseline = 0;  // below the baseline, for descenders
  };
  static TextBox measure(const std::string& text, double scale, int thickness);
  // Draws text with the point (x, y) at the place given by align_x (0 left edge, 0.5 centre, 1
  // right edge) and align_y (0 top, 0.5 middle, 1 baseline).
  void text(const std::string& text, int x, int y, double scale, Rgb color, int thickness,
            double align_x = 0.0, double align_y = 1.0);
  // Text turned 90 degrees counter-clockwise (reading upwards), centred on (x, y), for y-axis
  // titles. Left out when it does not fit inside the image.
  void text_upwards(const std::string& text, int x, int y, double scale, Rgb color, int thickness);

  // A rows x cols row-major scalar image scaled into the rectangle with top-left corner (x, y) and
  // size width_px x height_px: values are mapped linearly from [lo, hi] (clamped) onto the colour
  // map, non-finite values are drawn in nan_color. lo == hi maps every value to the low end.
  // Enlarging keeps cells sharp (nearest neighbour); shrinking averages (area).
  void scalar_image(const float* values, int rows, int cols, double lo, double hi, Colormap map,
                    Rgb nan_color, int x, int y, int width_px, int height_px);

  // Pixels as RGB, and the image as PNG bytes (zlib level 6, no metadata, so the bytes depend on
  // the pixels only).
  RgbImage pixels() const;
  PngBytes png() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sb::report
