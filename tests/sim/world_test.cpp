#include "sim/world/world.hpp"

#include <gtest/gtest.h>

namespace sb::sim {
namespace {

// A square of side 2 * half in the z = 0 plane, facing +z.
Mesh square(float half) {
  Mesh m;
  m.vertices = {{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

geom::Pose at(double x, double y, double z) {
  geom::Pose p = geom::Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

TEST(SimWorld, StaticPlaneRangeNormalAndObject) {
  World world(WorldOptions{1});
  const int ground =
      world.add_static(square(50), at(0, 0, -2), {"ground", ObjectClass::kGround, {}});
  world.prepare(0.0, 0.1);
  std::vector<Eigen::Vector3f> o(20, Eigen::Vector3f(0, 0, 0)), d;
  std::vector<double> t(20, 0.05);
  for (int i = 0; i < 20; ++i) d.push_back(Eigen::Vector3f(0.1f * i - 1.0f, 0, -1).normalized());
  std::vector<RayHit> hits(20);
  world.intersect(o.data(), d.data(), t.data(), o.size(), 0.0f, 100.0f, hits.data());
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(hits[i].hit()) << i;
    EXPECT_EQ(hits[i].object, ground);
    EXPECT_NEAR(hits[i].range_m, 2.0f / -d[i].z(), 1e-5f) << i;
    EXPECT_NEAR(hits[i].normal.z(), 1.0f, 1e-6f);
  }
  // Looking up: nothing. Beyond far_m: nothing.
  const Eigen::Vector3f up(0, 0, 1);
  const double t0 = 0.0;
  RayHit h;
  world.intersect(o.data(), &up, &t0, 1, 0.0f, 100.0f, &h);
  EXPECT_FALSE(h.hit());
  world.intersect(o.data(), d.data(), t.data(), 1, 0.0f, 1.0f, &h);
  EXPECT_FALSE(h.hit());
  EXPECT_EQ(world.triangle_count(), 2u);
}

TEST(SimWorld, ActorMovesDuringTheWindow) {
  World world(WorldOptions{1});
  // A wall facing -x that slides from x = 10 to x = 20 between t = 0 and t = 1.
  Mesh wall = square(5);
  const geom::Pose face_x = [] {
    geom::Pose p = geom::Pose::Identity();
    p.linear() = Eigen::AngleAxisd(geom::kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    return p;
  }();
  Mesh standing;
  standing.append(wall, face_x);
  const int id = world.add_actor(standing, [](double t) { return at(10.0 + 10.0 * t, 0, 0); },
                                 {"wall", ObjectClass::kBuilding, {}});
  world.prepare(0.0, 1.0);
  const Eigen::Vector3f o(0, 0, 0), d(1, 0, 0);
  for (double t : {0.0, 0.25, 0.5, 1.0}) {
    RayHit h;
    world.intersect(&o, &d, &t, 1, 0.0f, 100.0f, &h);
    ASSERT_TRUE(h.hit()) << t;
    EXPECT_EQ(h.object, id);
    EXPECT_NEAR(h.range_m, 10.0 + 10.0 * t, 1e-4) << t;
    EXPECT_NEAR(h.normal.x(), -1.0f, 1e-6f);
  }
  // The next window re-keys the actor.
  world.prepare(1.0, 2.0);
  const double t = 2.0;
  RayHit h;
  world.intersect(&o, &d, &t, 1, 0.0f, 100.0f, &h);
  EXPECT_NEAR(h.range_m, 30.0, 1e-4);
}

TEST(SimWorld, BadMeshIsRejected) {
  World world;
  Mesh m = square(1);
  m.triangles.push_back({0, 1, 7});
  EXPECT_THROW(world.add_static(m, at(0, 0, 0), {"broken", ObjectClass::kWall, {}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace sb::sim
