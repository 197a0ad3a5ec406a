// The campus world (NCLT-like). Layout, for a square of side S centred on the origin: a path loop
// (rounded square of half side 0.3 S) with an east-west path across it, a parking lot east of the
// loop, buildings and trees on the grass wherever they keep clear of paths and of each other,
// light poles and benches beside the loop, and pedestrians walking the loop.
#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/random/stream.hpp"
#include "sim/world/ground.hpp"
#include "sim/world/models.hpp"
#include "sim/world/route.hpp"
#include "sim/world/shapes.hpp"
#include "sim/world/world_builder.hpp"

namespace sb::sim {

namespace {

struct Layout {
  double half = 0;  // S / 2
  double path_half_width = 0;
  Polyline loop;
  Eigen::Vector2d lot_min, lot_max;  // parking lot (asphalt)
};

Layout layout_of(const WorldParams& p) {
  Layout l;
  l.half = 0.5 * p.size_m;
  l.path_half_width = 0.5 * p.campus.path_width_m;
  const double r = 0.3 * p.size_m;
  l.loop = rounded_rectangle(r, r, 0.08 * p.size_m);
  l.lot_min = Eigen::Vector2d(r + l.path_half_width + 4.0, -0.12 * p.size_m);
  l.lot_max = Eigen::Vector2d(l.lot_min.x() + 0.12 * p.size_m, 0.12 * p.size_m);
  return l;
}

bool on_path(const Layout& l, const Eigen::Vector2d& q, double margin) {
  const double w = l.path_half_width + margin;
  if (std::abs(q.y()) < w && std::abs(q.x()) < l.loop.points()[0].x() + w) return true;
  return l.loop.distance_m(q) < w;
}

bool in_lot(const Layout& l, const Eigen::Vector2d& q, double margin) {
  return q.x() > l.lot_min.x() - margin && q.x() < l.lot_max.x() + margin &&
         q.y() > l.lot_min.y() - margin && q.y() < l.lot_max.y() + margin;
}

struct Circle {
  Eigen::Vector2d c;
  double r;
};

// Whether a disc of radius r at q keeps clear of the border, the paths, the lot and `taken`.
bool free_at(const Layout& l, const std::vector<Circle>& taken, const Eigen::Vector2d& q,
             double r) {
  if (std::abs(q.x()) > l.half - r || std::abs(q.y()) > l.half - r) return false;
  if (on_path(l, q, r + 0.5) || in_lot(l, q, r + 0.5)) return false;
  for (const auto& t : taken) {
    if ((t.c - q).norm() < t.r + r + 1.0) return false;
  }
  return true;
}

// Windows on every wall of a footprint: glass panes 1.4 m x 1.5 m, 3 m apart, one row per 3.5 m
// floor, centred on the wall plane (they stand 3 cm proud of it).
Mesh windows(const std::vector<Eigen::Vector2f>& footprint, double height_m) {
  Mesh m;
  const Mesh pane = box_at(Eigen::Vector3f::Zero(), {1.4f, 0.06f, 1.5f});
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    const Eigen::Vector2d a = footprint[i].cast<double>();
    const Eigen::Vector2d b = footprint[(i + 1) % footprint.size()].cast<double>();
    const double len = (b - a).norm();
    const Eigen::Vector2d u = (b - a) / len;
    const int count = static_cast<int>((len - 2.0) / 3.0);
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector2d c = a + u * (1.0 + (len - 2.0) * (k + 0.5) / count);
      for (double z = 1.8; z + 1.5 < height_m; z += 3.5) {
        m.append(pane, yaw_pose(c.x(), c.y(), z, std::atan2(u.y(), u.x())));
      }
    }
  }
  return m;
}

// A lumpy crown: a unit icosphere with every vertex pushed in or out by up to 12%, then scaled.
Mesh crown(int subdivisions, const Eigen::Vector3f& radii_m, RandomStream& rng) {
  Mesh m = icosphere(1.0f, subdivisions);
  for (auto& v : m.vertices) v *= static_cast<float>(1.0 + 0.12 * rng.uniform(-1.0, 1.0));
  return scaled(m, radii_m);
}

}  // namespace

std::vector<Eigen::Vector2d> campus_route(const WorldParams& params) {
  return layout_of(params).loop.points();
}

void build_campus(const WorldParams& params, World& world, BuiltWorld& out) {
  const CampusParams& c = params.campus;
  if (c.building_height_min_m > c.building_height_max_m) {
    throw std::invalid_argument(
        "campus: building_height_min_m " + std::to_string(c.building_height_min_m) +
        " exceeds building_height_max_m " + std::to_string(c.building_height_max_m));
  }
  const Layout l = layout_of(params);
  const RandomStream root(params.seed);
  WorldBuilder b(world, out);

  // Ground: paths (concrete), the lot (asphalt) and grass, one height field under all three.
  out.ground =
      make_ground(params.ground, -l.half, -l.half, l.half, l.half, root.substream("campus/ground"));
  const HeightField& hf = out.ground;
  b.add_ground(terrain_mesh(hf,
                            [&](double x, double y) {
                              return on_path(l, {x, y}, 0.0);
                            }),
               "paths", ObjectClass::kGround, materials::kConcrete);
  b.add_ground(terrain_mesh(hf,
                            [&](double x, double y) {
                              return !on_path(l, {x, y}, 0.0) && in_lot(l, {x, y}, 0.0);
                            }),
               "parking lot", ObjectClass::kGround, materials::kAsphalt);
  b.add_ground(terrain_mesh(hf,
                            [&](double x, double y) {
                              return !on_path(l, {x, y}, 0.0) && !in_lot(l, {x, y}, 0.0);
                            }),
               "grass", ObjectClass::kGround, materials::kGrass);

  std::vector<Circle> taken;
  const double loop_len = l.loop.length_m();
  auto beside_loop = [&](double s, double offset) {
    const Eigen::Vector2d t = l.loop.tangent(s);
    const Eigen::Vector2d outward(t.y(), -t.x());  // the loop runs counter-clockwise
    return std::make_pair(Eigen::Vector2d(l.loop.at(s) + offset * outward), outward);
  };

  const Mesh pole = models::light_pole();
  for (int k = 0; k < c.light_pole_count; ++k) {
    const auto [q, outward] =
        beside_loop(loop_len * k / c.light_pole_count, l.path_half_width + 0.7);
    b.add_static(
        pole, yaw_pose(q.x(), q.y(), hf.at(q.x(), q.y()), std::atan2(-outward.y(), -outward.x())),
        "light pole " + std::to_string(k), ObjectClass::kPole, materials::kPaintedMetal);
    taken.push_back({q, 0.3});
  }
  const Mesh bench = models::bench();
  for (int k = 0; k < c.bench_count; ++k) {
    const auto [q, outward] =
        beside_loop(loop_len * (k + 0.5) / c.bench_count, -(l.path_half_width + 1.0));
    b.add_static(bench,
                 yaw_pose(q.x(), q.y(), hf.at(q.x(), q.y()), std::atan2(outward.y(), outward.x())),
                 "bench " + std::to_string(k), ObjectClass::kBench, materials::kWood);
    taken.push_back({q, 1.0});
  }

  // Parked cars: two rows across the lot, slots taken in a seeded random order.
  RandomStream car_rng = root.substream("campus/cars");
  std::vector<geom::Pose> slots;
  for (const double x : {l.lot_min.x() + 4.0, l.lot_max.x() - 4.0}) {
    for (double y = l.lot_min.y() + 2.0; y < l.lot_max.y() - 2.0; y += 2.8) {
      slots.push_back(
          yaw_pose(x, y, hf.at(x, y), x < 0.5 * (l.lot_min.x() + l.lot_max.x()) ? 0 : geom::kPi));
    }
  }
  const Mesh car = models::car();
  for (int k = 0; k < c.parked_car_count && !slots.empty(); ++k) {
    const std::size_t i = car_rng.uniform_index(slots.size());
    b.add_static(car, slots[i], "parked car " + std::to_string(k), ObjectClass::kCar,
                 materials::kCarPaint);
    slots.erase(slots.begin() + static_cast<std::ptrdiff_t>(i));
  }

  // Buildings: rectangles or L shapes, nearly axis-aligned, dropped where they fit.
  RandomStream bld_rng = root.substream("campus/buildings");
  const double scale = std::min(1.0, params.size_m / 200.0);
  for (int k = 0, tries = 0; k < c.building_count && tries < 200 * (c.building_count + 1);
       ++tries) {
    const double lx = scale * bld_rng.uniform(12.0, 35.0), ly = scale * bld_rng.uniform(10.0, 25.0);
    const bool l_shape = bld_rng.bernoulli(0.4);
    const double yaw = bld_rng.uniform(-0.3, 0.3);
    const double height = bld_rng.uniform(c.building_height_min_m, c.building_height_max_m);
    const Eigen::Vector2d q(bld_rng.uniform(-l.half, l.half), bld_rng.uniform(-l.half, l.half));
    const double radius = 0.5 * std::hypot(lx, ly);
    if (!free_at(l, taken, q, radius + 2.0)) continue;
    const float x = static_cast<float>(0.5 * lx), y = static_cast<float>(0.5 * ly);
    std::vector<Eigen::Vector2f> fp = {{-x, -y}, {x, -y}, {x, y}, {-x, y}};
    if (l_shape) fp = {{-x, -y}, {x, -y}, {x, 0}, {0, 0}, {0, y}, {-x, y}};
    float z0 = std::numeric_limits<float>::infinity();
    const geom::Pose flat = yaw_pose(q.x(), q.y(), 0.0, yaw);
    for (const auto& p : fp) {
      const Eigen::Vector3d w = flat * Eigen::Vector3d(p.x(), p.y(), 0.0);
      z0 = std::min(z0, hf.at(w.x(), w.y()));
    }
    const geom::Pose pose = yaw_pose(q.x(), q.y(), z0 - 0.3, yaw);
    const std::string name = "building " + std::to_string(k);
    b.add_static(prism(fp, static_cast<float>(height + 0.3)), pose, name, ObjectClass::kBuilding,
                 materials::kFacade);
    b.add_static(windows(fp, height), pose, name + " windows", ObjectClass::kBuilding,
                 materials::kGlass);
    taken.push_back({q, radius});
    ++k;
  }

  // Trees: a tapered trunk and a lumpy crown that keeps off the paths.
  RandomStream tree_rng = root.substream("campus/trees");
  for (int k = 0, tries = 0; k < c.tree_count && tries < 50 * (c.tree_count + 1); ++tries) {
    const double rc = tree_rng.uniform(1.5, 3.0), trunk_h = tree_rng.uniform(2.0, 3.5);
    const double rt = tree_rng.uniform(0.12, 0.25);
    const Eigen::Vector2d q(tree_rng.uniform(-l.half, l.half), tree_rng.uniform(-l.half, l.half));
    RandomStream shape_rng = tree_rng.substream("crown" + std::to_string(k));
    if (!free_at(l, taken, q, rc)) continue;
    const double z = hf.at(q.x(), q.y());
    const std::string name = "tree " + std::to_string(k);
    b.add_static(frustum(static_cast<float>(rt), static_cast<float>(0.6 * rt),
                         static_cast<float>(trunk_h + 0.6 * rc + 0.2), 10),
                 yaw_pose(q.x(), q.y(), z - 0.2, 0.0), name + " trunk", ObjectClass::kTrunk,
                 materials::kBark);
    const Eigen::Vector3f radii(static_cast<float>(rc), static_cast<float>(rc),
                                static_cast<float>(rc * tree_rng.uniform(0.8, 1.2)));
    b.add_static(crown(c.crown_subdivisions, radii, shape_rng),
                 yaw_pose(q.x(), q.y(), z + trunk_h + radii.z(), 0.0), name + " crown",
                 ObjectClass::kVegetation, materials::kFoliage);
    taken.push_back({q, rc});
    ++k;
  }

  // Pedestrians walk the loop, either way round, each at its own lateral offset and start.
  RandomStream ped_rng = root.substream("campus/pedestrians");
  const auto ground = std::make_shared<HeightField>(hf);
  const auto loop = std::make_shared<Polyline>(l.loop);
  const Mesh person = models::pedestrian();
  for (int k = 0; k < c.pedestrian_count; ++k) {
    const double s0 = ped_rng.uniform(0.0, loop_len);
    const double dir = ped_rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double offset = ped_rng.uniform(-0.3, 0.3) * c.path_width_m;
    const double speed = c.pedestrian_speed_mps * ped_rng.uniform(0.8, 1.2);
    MotionFn motion = [=](double t) {
      const double s = s0 + dir * speed * t;
      const Eigen::Vector2d tan = loop->tangent(s) * dir;
      const Eigen::Vector2d p = loop->at(s) + offset * Eigen::Vector2d(tan.y(), -tan.x()) * dir;
      return yaw_pose(p.x(), p.y(), ground->at(p.x(), p.y()), std::atan2(tan.y(), tan.x()));
    };
    b.add_actor(person, std::move(motion), "pedestrian " + std::to_string(k),
                ObjectClass::kPedestrian, materials::kClothing);
  }
}

}  // namespace sb::sim
