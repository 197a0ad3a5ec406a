// Synthetic scans for the DAE tests: a sensor 1.5 m above flat ground inside a 16 m square, with
// ground rings, walls and boxes (the clean structure) and no noise (the trainer adds it).
#pragma once

#include <cmath>
#include <vector>

#include "core/random/stream.hpp"
#include "core/types/point_cloud.hpp"
#include "estimators/lidar/dae.hpp"

namespace sb::est::test {

inline PointCloud synthetic_scan(std::uint64_t seed) {
  RandomStream rng(seed);
  PointCloud c;
  const double kPi = 3.14159265358979323846;
  // Ground rings, one every 0.9 m, 0.5 degree apart in azimuth.
  for (double r = 1.5; r < 7.5; r += 0.9) {
    const double offset = rng.uniform(0.0, 0.01);
    for (int k = 0; k < 720; ++k) {
      const double a = 2 * kPi * k / 720 + offset;
      c.push_back(Eigen::Vector3f(r * std::cos(a), r * std::sin(a), -1.5f));
    }
  }
  // Two walls (vertical planes) of random orientation and distance.
  for (int w = 0; w < 2; ++w) {
    const double a = rng.uniform(0.0, 2 * kPi), d = rng.uniform(3.0, 7.0);
    const double len = rng.uniform(3.0, 6.0);
    const Eigen::Vector2d n(std::cos(a), std::sin(a)), t(-n.y(), n.x());
    for (double s = -len / 2; s < len / 2; s += 0.05) {
      for (double z = -1.4; z < 1.0; z += 0.4) {
        const Eigen::Vector2d p = d * n + s * t;
        c.push_back(Eigen::Vector3d(p.x(), p.y(), z).cast<float>());
      }
    }
  }
  // Three boxes: their tops, 0.5-1.2 m wide.
  for (int b = 0; b < 3; ++b) {
    const double cx = rng.uniform(-5.5, 5.5), cy = rng.uniform(-5.5, 5.5);
    const double half = rng.uniform(0.25, 0.6), z = rng.uniform(-1.0, 0.5);
    for (double x = -half; x <= half; x += 0.08) {
      for (double y = -half; y <= half; y += 0.08) {
        c.push_back(Eigen::Vector3d(cx + x, cy + y, z).cast<float>());
      }
    }
  }
  return c;
}

inline std::vector<PointCloud> synthetic_scans(int n, std::uint64_t seed) {
  std::vector<PointCloud> out;
  for (int i = 0; i < n; ++i) out.push_back(synthetic_scan(seed * 1000 + i));
  return out;
}

// The tiny setting of the tests: a 64 x 64 projection (+-8 m at 25 cm), the light network at 4/8
// channels, one thread (faster than two on a busy 2-core machine for images this small).
inline DaeTrainOptions tiny_options() {
  DaeTrainOptions o;
  o.projection.range_m = 8.0;
  o.projection.cell_m = 0.25;
  o.architecture = DaeArchitecture{4, 2, 0.1, 0.001};
  o.epochs = 25;
  o.patience = 25;
  o.batch_size = 1;
  o.learning_rate = 1e-2;
  o.threads = 1;
  o.validation_fraction = 0.2;
  o.seed = 7;
  return o;
}

}  // namespace sb::est::test
