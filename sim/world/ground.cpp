#include "sim/world/ground.hpp"

#include <cmath>
#include <stdexcept>

namespace sb::sim {

namespace {

// One octave: random values in [-1, 1] on a lattice of spacing `wavelength`, blended smoothly.
class ValueNoise {
 public:
  ValueNoise(double x0, double y0, double wx, double wy, double wavelength, RandomStream& rng)
      : x0_(x0), y0_(y0), step_(wavelength) {
    nx_ = static_cast<int>(std::ceil(wx / step_)) + 2;
    ny_ = static_cast<int>(std::ceil(wy / step_)) + 2;
    values_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
    for (auto& v : values_) v = rng.uniform(-1.0, 1.0);
  }
  double at(double x, double y) const {
    const double gx = (x - x0_) / step_, gy = (y - y0_) / step_;
    const int ix = std::min(static_cast<int>(gx), nx_ - 2),
              iy = std::min(static_cast<int>(gy), ny_ - 2);
    const double fx = fade(gx - ix), fy = fade(gy - iy);
    const double a = value(ix, iy) * (1 - fx) + value(ix + 1, iy) * fx;
    const double b = value(ix, iy + 1) * (1 - fx) + value(ix + 1, iy + 1) * fx;
    return a * (1 - fy) + b * fy;
  }

 private:
  static double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
  double value(int ix, int iy) const {
    return values_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
                   static_cast<std::size_t>(ix)];
  }
  double x0_, y0_, step_;
  int nx_ = 0, ny_ = 0;
  std::vector<double> values_;
};

}  // namespace

HeightField make_ground(const GroundParams& params, double x_min_m, double y_min_m, double x_max_m,
                        double y_max_m, RandomStream rng) {
  if (!(params.cell_m > 0) || !(x_max_m > x_min_m) || !(y_max_m > y_min_m)) {
    throw std::invalid_argument("make_ground: cell_m must be > 0 and the area not empty");
  }
  HeightField hf;
  hf.x0_m = x_min_m;
  hf.y0_m = y_min_m;
  hf.cell_m = params.cell_m;
  hf.nx = static_cast<int>(std::ceil((x_max_m - x_min_m) / params.cell_m)) + 1;
  hf.ny = static_cast<int>(std::ceil((y_max_m - y_min_m) / params.cell_m)) + 1;
  hf.z_m.assign(static_cast<std::size_t>(hf.nx) * static_cast<std::size_t>(hf.ny), 0.0f);
  if (params.amplitude_m <= 0) return hf;
  const double wx = (hf.nx - 1) * hf.cell_m, wy = (hf.ny - 1) * hf.cell_m;
  std::vector<ValueNoise> octaves;
  const double weights[3] = {1.0, 0.5, 0.25};
  for (int o = 0; o < 3; ++o) {
    RandomStream s = rng.substream("octave" + std::to_string(o));
    octaves.emplace_back(x_min_m, y_min_m, wx, wy, params.wavelength_m / (1 << o), s);
  }
  const double scale = params.amplitude_m / (weights[0] + weights[1] + weights[2]);
  for (int iy = 0; iy < hf.ny; ++iy) {
    for (int ix = 0; ix < hf.nx; ++ix) {
      const double x = x_min_m + ix * hf.cell_m, y = y_min_m + iy * hf.cell_m;
      double z = 0;
      for (int o = 0; o < 3; ++o) z += weights[o] * octaves[o].at(x, y);
      hf.z_m[static_cast<std::size_t>(iy) * static_cast<std::size_t>(hf.nx) +
             static_cast<std::size_t>(ix)] = static_cast<float>(scale * z);
    }
  }
  return hf;
}

}  // namespace sb::sim
