#include "core/geometry/sonar_fan.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/geometry/se3.hpp"
#include "core/geometry/sonar_polar.hpp"

namespace sb::geom {

namespace {

// Fractional index of a value in a monotonic table: direct when the table is evenly spaced (the
// simulator's and most units' grids), else the interpolating search of sonar_polar.hpp.
class TableIndex {
 public:
  TableIndex(const std::vector<float>& table, double (*search)(const SonarPing&, double),
             const SonarPing& ping)
      : ping_(ping), search_(search) {
    const std::size_t n = table.size();
    first_ = table.front();
    step_ = n > 1 ? (static_cast<double>(table.back()) - first_) / static_cast<double>(n - 1) : 1.0;
    even_ = n > 1 && step_ != 0.0;
    for (std::size_t i = 0; even_ && i < n; ++i) {
      even_ =
          std::abs(table[i] - (first_ + step_ * static_cast<double>(i))) <= 1e-4 * std::abs(step_);
    }
  }
  double operator()(double v) const { return even_ ? (v - first_) / step_ : search_(ping_, v); }

 private:
  const SonarPing& ping_;
  double (*search_)(const SonarPing&, double);
  double first_ = 0.0, step_ = 1.0;
  bool even_ = false;
};

}  // namespace

FanImage fan_image(const SonarPing& ping, int width_px) {
  if (!ping.consistent() || ping.beams() == 0 || ping.range_bins() == 0) {
    throw std::invalid_argument(
        "fan_image: the ping is empty or its bearing/range tables do not "
        "match its image size");
  }
  if (width_px < 8) {
    throw std::invalid_argument("fan_image: width_px is " + std::to_string(width_px) +
                                "; it must be >= 8");
  }
  const double beams = static_cast<double>(ping.beams());
  const double bins = static_cast<double>(ping.range_bins());
  // Outer edges of the sector and of the range window (half a pixel beyond the extreme centres).
  const double left = bearing_of_beam(ping, -0.5), right = bearing_of_beam(ping, beams - 0.5);
  const double r_max = range_of_bin(ping, bins - 0.5);
  const double half = std::max(std::abs(left), std::abs(right));
  if (!(half < kPi / 2) || !(r_max > 0.0)) {
    throw std::invalid_argument(
        "fan_image: the sector must be narrower than 180 deg and the "
        "ranges positive");
  }
  FanImage fan;
  fan.width = width_px;
  fan.metres_per_px = 2.0 * r_max * std::sin(half) / (width_px - 1);
  fan.height = static_cast<int>(std::ceil(r_max / fan.metres_per_px)) + 1;
  fan.apex_column = 0.5 * (width_px - 1);
  fan.apex_row = fan.height - 1;

  cv::Mat map_x(fan.height, fan.width, CV_32F), map_y(fan.height, fan.width, CV_32F);
  const TableIndex beam_of(ping.bearings_rad, &beam_of_bearing, ping);
  const TableIndex bin_of(ping.ranges_m, &bin_of_range, ping);
  for (int row = 0; row < fan.height; ++row) {
    float* mx = map_x.ptr<float>(row);
    float* my = map_y.ptr<float>(row);
    for (int col = 0; col < fan.width; ++col) {
      const Eigen::Vector2d rb = fan_polar(fan, col, row);
      const double beam = beam_of(rb.y()), bin = bin_of(rb.x());
      const bool in = in_image(ping, beam, bin);
      // Inside the fan, clamp to the outermost pixel centres so the edges are not blended with
      // the black border.
      mx[col] = in ? static_cast<float>(std::clamp(beam, 0.0, beams - 1)) : -10.0f;
      my[col] = in ? static_cast<float>(std::clamp(bin, 0.0, bins - 1)) : -10.0f;
    }
  }
  const cv::Mat polar(static_cast<int>(ping.intensity.rows()),
                      static_cast<int>(ping.intensity.cols()), CV_32F,
                      const_cast<float*>(ping.intensity.data()));
  cv::Mat fan_f;
  cv::remap(polar, fan_f, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat fan_u8;
  fan_f.convertTo(fan_u8, CV_8U);
  fan.gray.assign(fan_u8.datastart, fan_u8.dataend);
  return fan;
}

Eigen::Vector2d fan_pixel(const FanImage& fan, double range_m, double bearing_rad) {
  return {fan.apex_column + range_m * std::sin(bearing_rad) / fan.metres_per_px,
          fan.apex_row - range_m * std::cos(bearing_rad) / fan.metres_per_px};
}

Eigen::Vector2d fan_pixel_of_polar(const FanImage& fan, const SonarPing& ping, double beam,
                                   double bin) {
  return fan_pixel(fan, range_of_bin(ping, bin), bearing_of_beam(ping, beam));
}

Eigen::Vector2d fan_polar(const FanImage& fan, double column, double row) {
  const double starboard = (column - fan.apex_column) * fan.metres_per_px;
  const double forward = (fan.apex_row - row) * fan.metres_per_px;
  return {std::hypot(starboard, forward), std::atan2(starboard, forward)};
}

}  // namespace sb::geom
