// Ground height on a regular grid: the uneven ground of a procedural world, as the vehicle
// dynamics (Bullet) and the ground mesh both see it.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace sb::sim {

struct HeightField {
  double x0_m = 0.0, y0_m = 0.0;  // world position of sample (0, 0)
  double cell_m = 1.0;            // grid spacing
  int nx = 0, ny = 0;             // samples along x and y
  std::vector<float> z_m;         // nx * ny heights, row-major in y: z_m[iy * nx + ix]

  bool empty() const { return nx < 2 || ny < 2; }
  float sample(int ix, int iy) const {
    ix = std::clamp(ix, 0, nx - 1);
    iy = std::clamp(iy, 0, ny - 1);
    return z_m[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) +
               static_cast<std::size_t>(ix)];
  }
  // Bilinear height at (x, y); clamped to the border outside the grid; 0 when empty.
  float at(double x_m, double y_m) const {
    if (empty()) return 0.0f;
    const double gx = (x_m - x0_m) / cell_m, gy = (y_m - y0_m) / cell_m;
    const int ix = static_cast<int>(std::floor(gx)), iy = static_cast<int>(std::floor(gy));
    const float fx = static_cast<float>(std::clamp(gx - ix, 0.0, 1.0));
    const float fy = static_cast<float>(std::clamp(gy - iy, 0.0, 1.0));
    const float a = sample(ix, iy) * (1 - fx) + sample(ix + 1, iy) * fx;
    const float b = sample(ix, iy + 1) * (1 - fx) + sample(ix + 1, iy + 1) * fx;
    return a * (1 - fy) + b * fy;
  }
};

}  // namespace sb::sim
