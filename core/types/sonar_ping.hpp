// One imaging-sonar ping in polar form.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sb {

struct SonarPing {
  // Echo intensity, one row per range bin (near to far), one column per beam (left to right).
  using Image = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  double stamp_s = 0.0;
  std::uint64_t index = 0;
  Image intensity;
  std::vector<float> bearings_rad;  // one per beam (column), positive to starboard
  std::vector<float> ranges_m;      // centre of each range bin (row)
  double frequency_hz = 0.0;
  double sound_speed_mps = 1500.0;

  std::size_t beams() const { return static_cast<std::size_t>(intensity.cols()); }
  std::size_t range_bins() const { return static_cast<std::size_t>(intensity.rows()); }
  bool consistent() const {
    return bearings_rad.size() == beams() && ranges_m.size() == range_bins();
  }
};

}  // namespace sb
