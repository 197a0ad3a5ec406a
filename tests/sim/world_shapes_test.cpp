#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/geometry/se3.hpp"
#include "sim/world/shapes.hpp"

namespace sb::sim {
namespace {

// Every edge of a closed, consistently oriented mesh is used once in each direction.
bool closed_and_consistent(const Mesh& m) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++edges[{t(k), t((k + 1) % 3)}];
  }
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    const auto back = edges.find({e.second, e.first});
    if (back == edges.end() || back->second != 1) return false;
  }
  return true;
}

TEST(SimWorldShapes, BoxIsClosedOutwardWithExactVolume) {
  const Mesh m = box(2.0f, 3.0f, 4.0f);
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m), 24.0, 1e-5);
  const auto [lo, hi] = bounds(m);
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3f(-1, -1.5, 0)));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3f(1, 1.5, 4)));
}

TEST(SimWorldShapes, CylinderConeAndSphereVolumesMatchTheAnalyticOnes) {
  const double pi = geom::kPi;
  // An inscribed n-gon has area (n/2) r^2 sin(2 pi / n): the exact polyhedral volume.
  const int n = 64;
  const double polygon = 0.5 * n * std::sin(2 * pi / n);
  const Mesh cyl = cylinder(0.5f, 2.0f, n);
  EXPECT_TRUE(closed_and_consistent(cyl));
  EXPECT_NEAR(signed_volume(cyl), polygon * 0.25 * 2.0, 1e-5);
  EXPECT_NEAR(signed_volume(cyl), pi * 0.25 * 2.0, 0.005 * pi * 0.5);
  const Mesh con = cone(1.0f, 3.0f, n);
  EXPECT_TRUE(closed_and_consistent(con));
  EXPECT_NEAR(signed_volume(con), polygon * 3.0 / 3.0, 1e-5);
  const Mesh fr = frustum(1.0f, 0.5f, 2.0f, n);
  EXPECT_TRUE(closed_and_consistent(fr));
  EXPECT_NEAR(signed_volume(fr), pi * 2.0 / 3.0 * (1 + 0.5 + 0.25), 0.005 * 3.7);
  const Mesh sphere = icosphere(2.0f, 4);
  EXPECT_EQ(sphere.triangle_count(), 20u * 256u);
  EXPECT_TRUE(closed_and_consistent(sphere));
  const double v = 4.0 / 3.0 * pi * 8.0;
  EXPECT_LT(signed_volume(sphere), v);  // inscribed
  EXPECT_NEAR(signed_volume(sphere), v, 0.01 * v);
  for (const auto& p : sphere.vertices) EXPECT_NEAR(p.norm(), 2.0f, 1e-5f);
}

TEST(SimWorldShapes, PrismOfAnLShapeAndAGableHouse) {
  // L shape: 4 x 4 square minus its 2 x 2 upper-right quadrant: area 12.
  const std::vector<Eigen::Vector2f> l = {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};
  const Mesh m = prism(l, 3.0f);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m), 36.0, 1e-4);
  EXPECT_EQ(m.triangle_count(), 2 * 6 + 2 * 4u);
  std::vector<Eigen::Vector2f> cw(l.rbegin(), l.rend());
  EXPECT_THROW(prism(cw, 3.0f), std::invalid_argument);

  // 10 x 6 x 3 walls, roof rising 3 * tan(pitch) over the 6 m width.
  const float pitch = 0.5f;
  const Mesh house = gable_house(10.0f, 6.0f, 3.0f, pitch);
  const double rise = 3.0 * std::tan(pitch);
  EXPECT_NEAR(signed_volume(house), 180.0 + 0.5 * 6.0 * rise * 10.0, 1e-3);
  EXPECT_NEAR(bounds(house).second.z(), 3.0 + rise, 1e-5);
}

TEST(SimWorldShapes, TerrainMeshMatchesTheHeightFieldAndFacesUp) {
  HeightField hf;
  hf.x0_m = -1.0;
  hf.y0_m = 2.0;
  hf.cell_m = 0.5;
  hf.nx = 5;
  hf.ny = 4;
  for (int i = 0; i < hf.nx * hf.ny; ++i) hf.z_m.push_back(0.01f * static_cast<float>(i % 7));
  const Mesh m = terrain_mesh(hf);
  EXPECT_EQ(m.triangle_count(), 2u * 4u * 3u);
  for (int iy = 0; iy < hf.ny; ++iy) {
    for (int ix = 0; ix < hf.nx; ++ix) {
      const auto& v = m.vertices[static_cast<std::size_t>(iy * hf.nx + ix)];
      EXPECT_FLOAT_EQ(v.z(), hf.at(v.x(), v.y()));
    }
  }
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f n =
        (m.vertices[t(1)] - m.vertices[t(0)]).cross(m.vertices[t(2)] - m.vertices[t(0)]);
    EXPECT_GT(n.z(), 0.0f);
  }
  const Mesh half = terrain_mesh(hf, [](double x, double) { return x < 0.0; });
  EXPECT_EQ(half.triangle_count(), 2u * 2u * 3u);
}

}  // namespace
}  // namespace sb::sim
