// The residential world (KITTI-like street). Layout: a two-lane road along x through y = 0,
// curbs and sidewalks on both sides, then one lot per lot_width_m on each side with a front fence
// (a gap for the driveway), a lawn with trees and a house with a gable roof facing the street.
// Parked cars line both road edges; moving cars drive a loop: the right-hand lane (y < 0) towards
// +x, a U-turn at the end, back along the other lane.
#include <cmath>
#include <memory>

#include "core/random/stream.hpp"
#include "sim/world/ground.hpp"
#include "sim/world/models.hpp"
#include "sim/world/route.hpp"
#include "sim/world/shapes.hpp"
#include "sim/world/world_builder.hpp"

namespace sb::sim {

namespace {

constexpr double kLotDepthM = 30.0;  // from the sidewalk to the back of a lot

// Lateral offset of a lane centre: clear of the cars parked along the edge (1.8 m wide cars).
double lane_y(const ResidentialParams& r) {
  return std::max(1.0, 0.5 * (0.5 * r.street_width_m - 1.9));
}

Polyline lane_loop(const WorldParams& p) {
  const double y = lane_y(p.residential);
  return rounded_rectangle(0.5 * p.size_m - 5.0, y, y);
}

// Lowest ground under the segment from a to b (ends and middle).
float lowest(const HeightField& hf, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d m = 0.5 * (a + b);
  return std::min({hf.at(a.x(), a.y()), hf.at(b.x(), b.y()), hf.at(m.x(), m.y())});
}

// A thin wall (curb or fence) from a to b along x, `height_m` above the lowest ground, sunk 0.1 m.
void add_strip(WorldBuilder& b, const HeightField& hf, double x0, double x1, double y,
               double thickness_m, double height_m, const std::string& name, ObjectClass cls,
               const Material& mat) {
  const float z0 = lowest(hf, {x0, y}, {x1, y}) - 0.1f;
  const float zmax = std::max(hf.at(x0, y), hf.at(x1, y));
  b.add_static(box(static_cast<float>(x1 - x0), static_cast<float>(thickness_m),
                   static_cast<float>(zmax - z0 + height_m)),
               yaw_pose(0.5 * (x0 + x1), y, z0, 0.0), name, cls, mat);
}

}  // namespace

std::vector<Eigen::Vector2d> residential_route(const WorldParams& params) {
  const double y = -lane_y(params.residential), end = 0.5 * params.size_m - 5.0;
  std::vector<Eigen::Vector2d> pts;
  for (double x = -end; x < end; x += 10.0) pts.emplace_back(x, y);
  pts.emplace_back(end, y);
  return pts;
}

void build_residential(const WorldParams& params, World& world, BuiltWorld& out) {
  const ResidentialParams& r = params.residential;
  const double half_l = 0.5 * params.size_m, road = 0.5 * r.street_width_m;
  const double walk = road + r.sidewalk_width_m, half_w = walk + kLotDepthM;
  const RandomStream root(params.seed);
  WorldBuilder b(world, out);

  out.ground = make_ground(params.ground, -half_l, -half_w, half_l, half_w,
                           root.substream("residential/ground"));
  const HeightField& hf = out.ground;
  b.add_ground(terrain_mesh(hf, [&](double, double y) { return std::abs(y) < road; }), "road",
               ObjectClass::kGround, materials::kAsphalt);
  b.add_ground(
      terrain_mesh(hf, [&](double, double y) { return std::abs(y) >= road && std::abs(y) < walk; }),
      "sidewalks", ObjectClass::kGround, materials::kConcrete);
  b.add_ground(terrain_mesh(hf, [&](double, double y) { return std::abs(y) >= walk; }), "lawns",
               ObjectClass::kGround, materials::kGrass);

  // Curbs: 15 cm high and wide, in 5 m pieces that follow the ground.
  for (const double side : {-1.0, 1.0}) {
    for (double x = -half_l; x < half_l - 1e-6; x += 5.0) {
      add_strip(b, hf, x, std::min(x + 5.0, half_l), side * (road + 0.075), 0.15, 0.15, "curb",
                ObjectClass::kCurb, materials::kConcrete);
    }
  }

  // Lots: fence, house and its street-side windows.
  RandomStream house_rng = root.substream("residential/houses");
  const Mesh pane = box_at(Eigen::Vector3f::Zero(), {1.2f, 0.06f, 1.3f});
  const int lots = static_cast<int>(params.size_m / r.lot_width_m);
  for (const double side : {-1.0, 1.0}) {
    for (int k = 0; k < lots; ++k) {
      const double x0 = -half_l + k * r.lot_width_m, xc = x0 + 0.5 * r.lot_width_m;
      const std::string lot = (side < 0 ? "south lot " : "north lot ") + std::to_string(k);
      if (r.fence_height_m > 0) {
        add_strip(b, hf, x0 + 0.5, x0 + r.lot_width_m - 3.5, side * (walk + 1.0), 0.05,
                  r.fence_height_m, lot + " fence", ObjectClass::kFence, materials::kWood);
      }
      const double length = house_rng.uniform(0.5, 0.75) * r.lot_width_m;
      const double depth = house_rng.uniform(7.0, 11.0), walls = house_rng.uniform(2.8, 6.0);
      const double pitch = house_rng.uniform(0.35, 0.7);
      const double x = xc + house_rng.uniform(-1.0, 1.0);
      const double y = side * (walk + 6.0 + 0.5 * depth + house_rng.uniform(0.0, 3.0));
      float z0 = std::numeric_limits<float>::infinity();
      for (const double dx : {-0.5, 0.5}) {
        for (const double dy : {-0.5, 0.5})
          z0 = std::min(z0, hf.at(x + dx * length, y + dy * depth));
      }
      const geom::Pose pose = yaw_pose(x, y, z0 - 0.3, side < 0 ? 0.0 : geom::kPi);
      b.add_static(gable_house(static_cast<float>(length), static_cast<float>(depth),
                               static_cast<float>(walls + 0.3), static_cast<float>(pitch)),
                   pose, lot + " house", ObjectClass::kBuilding, materials::kPlaster);
      // +y of the house frame faces the street on both sides (north houses are turned by pi).
      Mesh glass;
      for (double z = 1.3; z + 1.3 < walls; z += 2.8) {
        for (const double wx : {-0.25, 0.25}) {
          glass.append(pane, yaw_pose(wx * length, 0.5 * depth, z, 0.0));
        }
      }
      if (!glass.triangles.empty()) {
        b.add_static(glass, pose, lot + " windows", ObjectClass::kBuilding, materials::kGlass);
      }
    }
  }

  // Trees on the lawns between fence and house.
  RandomStream tree_rng = root.substream("residential/trees");
  for (int k = 0; k < r.tree_count; ++k) {
    const double side = tree_rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double x = tree_rng.uniform(-half_l + 3.0, half_l - 3.0);
    const double y = side * (walk + tree_rng.uniform(2.5, 4.5));
    const double rc = tree_rng.uniform(1.2, 2.0), trunk_h = tree_rng.uniform(1.8, 3.0);
    const double z = hf.at(x, y);
    const std::string name = "tree " + std::to_string(k);
    b.add_static(frustum(0.15f, 0.1f, static_cast<float>(trunk_h + 0.8 * rc), 10),
                 yaw_pose(x, y, z - 0.2, 0.0), name + " trunk", ObjectClass::kTrunk,
                 materials::kBark);
    b.add_static(scaled(icosphere(1.0f, 2), Eigen::Vector3f(rc, rc, rc * 1.1)),
                 yaw_pose(x, y, z + trunk_h + rc, 0.0), name + " crown", ObjectClass::kVegetation,
                 materials::kFoliage);
  }

  // Parked cars along both edges, facing the traffic direction, at least 6 m apart.
  RandomStream car_rng = root.substream("residential/parked");
  std::vector<Eigen::Vector2d> parked;
  const Mesh car = models::car();
  for (int k = 0, tries = 0; k < r.parked_car_count && tries < 100 * (r.parked_car_count + 1);
       ++tries) {
    const double side = car_rng.bernoulli(0.5) ? 1.0 : -1.0;
    const Eigen::Vector2d q(car_rng.uniform(-half_l + 4.0, half_l - 4.0), side * (road - 0.95));
    bool clear = true;
    for (const auto& p : parked) clear = clear && (p - q).norm() > 6.0;
    if (!clear) continue;
    parked.push_back(q);
    b.add_static(car, yaw_pose(q.x(), q.y(), hf.at(q.x(), q.y()), side < 0 ? 0.0 : geom::kPi),
                 "parked car " + std::to_string(k), ObjectClass::kCar, materials::kCarPaint);
    ++k;
  }

  // Moving cars, spread evenly along the lane loop.
  RandomStream move_rng = root.substream("residential/moving");
  const auto loop = std::make_shared<Polyline>(lane_loop(params));
  const auto ground = std::make_shared<HeightField>(hf);
  for (int k = 0; k < r.moving_car_count; ++k) {
    const double s0 = loop->length_m() * (k + move_rng.uniform(0.0, 0.5)) / r.moving_car_count;
    const double speed = r.moving_car_speed_mps * move_rng.uniform(0.9, 1.1);
    MotionFn motion = [=](double t) {
      const double s = s0 + speed * t;
      const Eigen::Vector2d p = loop->at(s), tan = loop->tangent(s);
      return yaw_pose(p.x(), p.y(), ground->at(p.x(), p.y()), std::atan2(tan.y(), tan.x()));
    };
    b.add_actor(car, std::move(motion), "moving car " + std::to_string(k), ObjectClass::kCar,
                materials::kCarPaint);
  }
}

}  // namespace sb::sim
