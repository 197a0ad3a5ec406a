#include "core/report/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace sb::report {

namespace {

constexpr int kShift = 4;  // fractional bits of OpenCV drawing coordinates: 1/16 pixel
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }

// Fixed-point drawing coordinate, clamped far outside any image so that int never overflows.
int fixed(double v) {
  return static_cast<int>(std::lround(std::clamp(v, -1e6, 1e6) * (1 << kShift)));
}

cv::Point fixed_point(double x, double y) { return cv::Point(fixed(x), fixed(y)); }

}  // namespace

struct Canvas::Impl {
  cv::Mat image;  // CV_8UC3, BGR as OpenCV draws
};

RgbImage decode_png(const PngBytes& png) {
  cv::Mat bgr_image;
  if (!png.empty()) {
    const cv::Mat raw(1, static_cast<int>(png.size()), CV_8UC1,
                      const_cast<std::uint8_t*>(png.data()));
    bgr_image = cv::imdecode(raw, cv::IMREAD_COLOR);
  }
  if (bgr_image.empty()) {
    throw InputError("decode_png: " + std::to_string(png.size()) +
                     " bytes are not a readable PNG image");
  }
  RgbImage out;
  out.rows = bgr_image.rows;
  out.cols = bgr_image.cols;
  out.pixels.resize(static_cast<std::size_t>(out.rows) * out.cols * 3);
  cv::Mat rgb(out.rows, out.cols, CV_8UC3, out.pixels.data());
  cv::cvtColor(bgr_image, rgb, cv::COLOR_BGR2RGB);
  return out;
}

void write_png(const std::filesystem::path& path, const PngBytes& png) {
  io::write_file_atomic(path,
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

Canvas::Canvas(int width_px, int height_px, Rgb background) : impl_(std::make_unique<Impl>()) {
  if (width_px < 1 || width_px > 16384 || height_px < 1 || height_px > 16384) {
    throw std::invalid_argument("Canvas: size " + std::to_string(width_px) + " x " +
                                std::to_string(height_px) + " px; expected 1 to 16384 a side");
  }
  impl_->image = cv::Mat(height_px, width_px, CV_8UC3, bgr(background));
}

Canvas::~Canvas() = default;
Canvas::Canvas(Canvas&&) noexcept = default;
Canvas& Canvas::operator=(Canvas&&) noexcept = default;

int Canvas::width() const { return impl_->image.cols; }
int Canvas::height() const { return impl_->image.rows; }

void Canvas::line(double x0, double y0, double x1, double y1, Rgb color, int thickness_px) {
  cv::line(impl_->image, fixed_point(x0, y0), fixed_point(x1, y1), bgr(color), thickness_px,
           cv::LINE_AA, kShift);
}

void Canvas::polyline(const std::vector<double>& xs, const std::vector<double>& ys, Rgb color,
                      int thickness_px) {
  const std::size_t n = std::min(xs.size(), ys.size());
  std::vector<std::vector<cv::Point>> runs(1);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(xs[i]) && std::isfinite(ys[i])) {
      runs.back().push_back(fixed_point(xs[i], ys[i]));
    } else if (!runs.back().empty()) {
      runs.emplace_back();
    }
  }
  std::vector<std::vector<cv::Point>> lines;
  for (auto& run : runs) {
    if (run.size() >= 2) {
      lines.push_back(std::move(run));
    } else if (run.size() == 1) {
      // A lone point would vanish as a zero-length line.
      const double radius = std::max(1.0, 0.5 * thickness_px) * (1 << kShift);
      cv::circle(impl_->image, run[0], static_cast<int>(radius), bgr(color), cv::FILLED,
                 cv::LINE_AA, kShift);
    }
  }
  if (!lines.empty()) {
    cv::polylines(impl_->image, lines, false, bgr(color), thickness_px, cv::LINE_AA, kShift);
  }
}

void Canvas::rect(int x0, int y0, int x1, int y1, Rgb color, int thickness_px) {
  cv::rectangle(impl_->image, cv::Point(x0, y0), cv::Point(x1, y1), bgr(color), thickness_px,
                cv::LINE_8);
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb color, double opacity) {
  const cv::Rect bounds(0, 0, width(), height());
  const cv::Rect r = cv::Rect(cv::Point(std::min(x0, x1), std::min(y0, y1)),
                              cv::Point(std::max(x0, x1) + 1, std::max(y0, y1) + 1)) &
                     bounds;
  if (r.empty()) return;
  cv::Mat roi = impl_->image(r);
  if (opacity >= 1.0) {
    roi.setTo(bgr(color));
  } else {
    const cv::Mat layer(roi.size(), roi.type(), bgr(color));
    cv::addWeighted(layer, std::max(opacity, 0.0), roi, 1.0 - std::max(opacity, 0.0), 0.0, roi);
  }
}

void Canvas::circle(double x, double y, double radius_px, Rgb color, bool filled) {
  cv::circle(impl_->image, fixed_point(x, y), fixed(radius_px), bgr(color), filled ? cv::FILLED : 1,
             cv::LINE_AA, kShift);
}

Canvas::TextBox Canvas::measure(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  return TextBox{size.width, size.height, baseline};
}

void Canvas::text(const std::string& text, int x, int y, double scale, Rgb color, int thickness,
                  double align_x, double align_y) {
  const TextBox box = measure(text, scale, thickness);
  const int left = x - static_cast<int>(std::lround(align_x * box.width));
  const int base = y + static_cast<int>(std::lround((1.0 - align_y) * box.height));
  cv::putText(impl_->image, text, cv::Point(left, base), kFont, scale, bgr(color), thickness,
              cv::LINE_AA);
}

void Canvas::text_upwards(const std::string& text, int x, int y, double scale, Rgb color,
                          int thickness) {
  const TextBox box = measure(text, scale, thickness);
  // The region the turned text covers; it is turned clockwise, written on level, and turned back,
  // so anti-aliasing blends with the real background.
  const int w = box.height + box.baseline + 2;  // across the text line
  const int h = box.width + 2;                  // along it
  const cv::Rect r = cv::Rect(x - w / 2, y - h / 2, w, h) & cv::Rect(0, 0, width(), height());
  if (r.width != w || r.height != h) return;  // does not fit; leave the title out
  cv::Mat level;
  cv::rotate(impl_->image(r), level, cv::ROTATE_90_CLOCKWISE);
  cv::putText(level, text, cv::Point(1, 1 + box.height), kFont, scale, bgr(color), thickness,
              cv::LINE_AA);
  cv::Mat upright;
  cv::rotate(level, upright, cv::ROTATE_90_COUNTERCLOCKWISE);
  upright.copyTo(impl_->image(r));
}

void Canvas::scalar_image(const float* values, int rows, int cols, double lo, double hi,
                          Colormap map, Rgb nan_color, int x, int y, int width_px, int height_px) {
  if (rows <= 0 || cols <= 0 || width_px <= 0 || height_px <= 0) return;
  const cv::Mat in(rows, cols, CV_32FC1, const_cast<float*>(values));
  cv::Mat gray(rows, cols, CV_8UC1);
  cv::Mat bad(rows, cols, CV_8UC1, cv::Scalar(0));
  const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
  for (int r = 0; r < rows; ++r) {
    const float* src = in.ptr<float>(r);
    std::uint8_t* dst = gray.ptr<std::uint8_t>(r);
    for (int c = 0; c < cols; ++c) {
      const double v = src[c];
      if (!std::isfinite(v)) {
        dst[c] = 0;
        bad.at<std::uint8_t>(r, c) = 255;
      } else {
        dst[c] = static_cast<std::uint8_t>(std::lround(std::clamp((v - lo) * scale, 0.0, 255.0)));
      }
    }
  }
  cv::Mat colored;
  switch (map) {
    case Colormap::kGray:
      cv::cvtColor(gray, colored, cv::COLOR_GRAY2BGR);
      break;
    case Colormap::kViridis:
      cv::applyColorMap(gray, colored, cv::COLORMAP_VIRIDIS);
      break;
    case Colormap::kInferno:
      cv::applyColorMap(gray, colored, cv::COLORMAP_INFERNO);
      break;
    case Colormap::kMagma:
      cv::applyColorMap(gray, colored, cv::COLORMAP_MAGMA);
      break;
    case Colormap::kTurbo:
      cv::applyColorMap(gray, colored, cv::COLORMAP_TURBO);
      break;
  }
  colored.setTo(bgr(nan_color), bad);
  const bool enlarging = width_px >= cols && height_px >= rows;
  cv::Mat scaled;
  cv::resize(colored, scaled, cv::Size(width_px, height_px), 0, 0,
             enlarging ? cv::INTER_NEAREST : cv::INTER_AREA);
  const cv::Rect target(x, y, width_px, height_px);
  const cv::Rect visible = target & cv::Rect(0, 0, width(), height());
  if (visible.empty()) return;
  scaled(visible - target.tl()).copyTo(impl_->image(visible));
}

RgbImage Canvas::pixels() const {
  RgbImage out;
  out.rows = height();
  out.cols = width();
  out.pixels.resize(static_cast<std::size_t>(out.rows) * out.cols * 3);
  cv::Mat rgb(out.rows, out.cols, CV_8UC3, out.pixels.data());
  cv::cvtColor(impl_->image, rgb, cv::COLOR_BGR2RGB);
  return out;
}

PngBytes Canvas::png() const {
  std::vector<std::uint8_t> bytes;
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, 6};
  if (!cv::imencode(".png", impl_->image, bytes, params)) {
    throw std::runtime_error("Canvas::png: OpenCV could not encode a " + std::to_string(width()) +
                             " x " + std::to_string(height()) + " image as PNG");
  }
  return bytes;
}

}  // namespace sb::report
