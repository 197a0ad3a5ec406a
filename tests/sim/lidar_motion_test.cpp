// Motion distortion: a scan taken while turning at 90 deg/s, deskewed with the ground-truth pose
// function and the per-point timestamps, matches the scan taken at rest; raw, it does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/lidar/sweep.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim {
namespace {

// The six faces of the box [lo, hi] (seen from inside and outside alike by the ray caster).
Mesh box_room(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  Mesh m;
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z)
        m.vertices.push_back({x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z()});
  // Vertex index = 4x + 2y + z.
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                 {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  return m;
}

constexpr double kTurnRate = geom::kPi / 2.0;  // 90 deg/s
constexpr double kStart = 1.0;

geom::Pose turning(double t) {
  geom::Pose p = geom::Pose::Identity();
  p.linear() = Eigen::AngleAxisd(kTurnRate * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.5, -0.3, 0.0);
  return p;
}

struct RingIndex {
  std::vector<std::vector<std::pair<double, Eigen::Vector3d>>> by_ring;  // (azimuth, point)
  explicit RingIndex(const PointCloud& c, int rings) : by_ring(rings) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d p = c.xyz[i].cast<double>();
      by_ring[c.ring[i]].push_back({std::atan2(p.y(), p.x()), p});
    }
    for (auto& r : by_ring) {
      std::sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    }
  }
  // Distance from q to the polyline of its ring's points bracketing q's azimuth; < 0 when none.
  double distance(const Eigen::Vector3d& q, int ring) const {
    const auto& r = by_ring[ring];
    const double az = std::atan2(q.y(), q.x());
    const auto it = std::lower_bound(r.begin(), r.end(), az,
                                     [](const auto& e, double a) { return e.first < a; });
    if (it == r.begin() || it == r.end()) return -1.0;
    const Eigen::Vector3d a = std::prev(it)->second, b = it->second;
    if (it->first - std::prev(it)->first > 0.01) return -1.0;  // a gap (a dropped or seam point)
    const Eigen::Vector3d ab = b - a;
    const double s = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + s * ab - q).norm();
  }
};

TEST(SimLidarMotion, DeskewedTurningScanMatchesTheScanAtRest) {
  World world(WorldOptions{1});
  world.add_static(box_room({-8, -6, -1.5}, {12, 9, 3}), geom::Pose::Identity(),
                   {"room", ObjectClass::kWall, {0.5f, 0.0f}});
  const LidarSpec spec = load_lidar_spec(find_lidar_spec("hdl32e", test::source_dir() / "models"));
  LidarSimOptions o;
  o.range_noise = false;  // isolate the motion distortion; quantisation (2 mm) stays on
  o.ray_drop = false;
  o.threads = 2;
  geom::Pose mount = geom::Pose::Identity();
  mount.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  const LidarSimulator sim(spec, mount, o);
  world.prepare(kStart, kStart + sim.sweep_duration_s());

  const RandomStream stream(7);
  const Scan rest = sim.sweep(
      world, [](double) { return turning(kStart); }, kStart, stream);
  const Scan moving = sim.sweep(world, turning, kStart, stream);
  ASSERT_GT(rest.cloud.size(), 60000u);
  ASSERT_EQ(moving.cloud.size(), rest.cloud.size());  // a closed room: every beam returns

  const RingIndex index(rest.cloud, spec.laser_count());
  const geom::Pose start_inv = geom::inverse(geom::compose(turning(kStart), mount));
  double sq_deskewed = 0.0, sq_raw = 0.0;
  std::size_t n_deskewed = 0, n_raw = 0;
  for (std::size_t i = 0; i < moving.cloud.size(); ++i) {
    const Eigen::Vector3d p = moving.cloud.xyz[i].cast<double>();
    const double t = kStart + moving.cloud.time_s[i];
    const Eigen::Vector3d q = start_inv * geom::compose(turning(t), mount) * p;
    const double d = index.distance(q, moving.cloud.ring[i]);
    if (d >= 0) {
      sq_deskewed += d * d;
      ++n_deskewed;
    }
    const double d_raw = index.distance(p, moving.cloud.ring[i]);
    if (d_raw >= 0) {
      sq_raw += d_raw * d_raw;
      ++n_raw;
    }
  }
  ASSERT_GT(n_deskewed, moving.cloud.size() * 9 / 10);
  ASSERT_GT(n_raw, moving.cloud.size() * 9 / 10);
  const double rms_deskewed = std::sqrt(sq_deskewed / n_deskewed);
  const double rms_raw = std::sqrt(sq_raw / n_raw);
  EXPECT_LT(rms_deskewed, 0.01) << "raw " << rms_raw;
  EXPECT_GT(rms_raw, 0.2) << "deskewed " << rms_deskewed;
}

}  // namespace
}  // namespace sb::sim
