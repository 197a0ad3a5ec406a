#include "sim/platform/vehicle.hpp"

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Vehicle/btRaycastVehicle.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace sb::sim {

namespace {

constexpr double kGravity = 9.81;

// A Bullet world holding the static ground: the HeightField as a terrain shape, or a plane.
class GroundWorld {
 public:
  explicit GroundWorld(const HeightField& ground)
      : dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    world_.setGravity(btVector3(0, 0, static_cast<btScalar>(-kGravity)));
    btTransform origin;
    origin.setIdentity();
    if (ground.empty()) {
      shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
    } else {
      heights_ = ground.z_m;
      const auto [lo, hi] = std::minmax_element(heights_.begin(), heights_.end());
      // Padded so that a flat field still has a non-degenerate box; Bullet centres the field
      // between the given limits.
      const float min_h = *lo - 1.0f, max_h = *hi + 1.0f;
      auto terrain = std::make_unique<btHeightfieldTerrainShape>(
          ground.nx, ground.ny, heights_.data(), min_h, max_h, 2, false);
      terrain->setLocalScaling(
          btVector3(static_cast<btScalar>(ground.cell_m), static_cast<btScalar>(ground.cell_m), 1));
      origin.setOrigin(
          btVector3(static_cast<btScalar>(ground.x0_m + 0.5 * (ground.nx - 1) * ground.cell_m),
                    static_cast<btScalar>(ground.y0_m + 0.5 * (ground.ny - 1) * ground.cell_m),
                    0.5f * (min_h + max_h)));
      shape_ = std::move(terrain);
    }
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape_.get());
    info.m_startWorldTransform = origin;
    info.m_friction = 1.0;
    body_ = std::make_unique<btRigidBody>(info);
    world_.addRigidBody(body_.get());
  }
  ~GroundWorld() {
    for (auto& b : bodies_) world_.removeRigidBody(b.get());
    world_.removeRigidBody(body_.get());
  }
  GroundWorld(const GroundWorld&) = delete;
  GroundWorld& operator=(const GroundWorld&) = delete;

  btDiscreteDynamicsWorld& world() { return world_; }
  void keep(std::unique_ptr<btRigidBody> b, std::unique_ptr<btCollisionShape> s) {
    world_.addRigidBody(b.get());
    bodies_.push_back(std::move(b));
    shapes_.push_back(std::move(s));
  }
  // Ground height under (x, y) by a vertical ray; fallback when the ray misses.
  double height_at(double x, double y, double fallback) {
    const btVector3 from(static_cast<btScalar>(x), static_cast<btScalar>(y), 1e4f);
    const btVector3 to(static_cast<btScalar>(x), static_cast<btScalar>(y), -1e4f);
    btCollisionWorld::ClosestRayResultCallback hit(from, to);
    world_.rayTest(from, to, hit);
    return hit.hasHit() ? static_cast<double>(hit.m_hitPointWorld.z()) : fallback;
  }

 private:
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  std::vector<float> heights_;
  std::unique_ptr<btCollisionShape> shape_;
  std::unique_ptr<btRigidBody> body_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
};

geom::Pose to_pose(const btTransform& t) {
  geom::Pose p = geom::Pose::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.linear()(r, c) = b[r][c];
  p.translation() = Eigen::Vector3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
  p.linear() = geom::orthonormalize(p.linear());
  return p;
}

void check_sim(const VehicleSimSpec& sim) {
  if (!(sim.step_hz > 0.0) || !(sim.record_hz > 0.0) || !(sim.settle_s >= 0.0) ||
      !(sim.tail_s >= 0.0)) {
    throw std::invalid_argument("vehicle simulation: step_hz and record_hz must be > 0");
  }
}

// Pure pursuit and speed PID, shared by both vehicles.
class PathFollower {
 public:
  PathFollower(const WaypointTrajectory& route, const PathFollowerSpec& spec)
      : route_(route), spec_(spec) {}

  // Progress along the route of the reference point p (rear axle / axle).
  double update_progress(const Eigen::Vector3d& p) {
    s_ = route_.spline().closest_s(p, s_, 2.0);
    s_ = std::clamp(s_, 0.0, route_.route_length_m());
    // Cross-track: the horizontal offset across the path tangent (not along it past the ends).
    const Eigen::Vector2d d = (p - route_.point_at_arc(s_)).head<2>();
    const Eigen::Vector2d t = route_.spline().tangent(s_).head<2>().normalized();
    cross_track_.push_back(std::abs(t.x() * d.y() - t.y() * d.x()));
    return s_;
  }
  double progress() const { return s_; }

  // Path curvature command, 1/m, for a body at pose `ref` (the reference point, heading x).
  double curvature(const geom::Pose& ref, double speed_mps) const {
    const double ld = spec_.lookahead_min_m + spec_.lookahead_time_s * std::max(speed_mps, 0.0);
    const Eigen::Vector3d target = route_.point_at_arc(std::min(s_ + ld, route_.route_length_m()));
    const Eigen::Vector3d local = ref.linear().transpose() * (target - ref.translation());
    const double dist = local.head<2>().norm();
    if (dist < 0.05) return 0.0;
    const double alpha = std::atan2(local.y(), local.x());
    return 2.0 * std::sin(alpha) / dist;  // pure pursuit: kappa = 2 sin(alpha) / L_d
  }

  // Commanded speed at time t: the profile plus the progress correction, never negative.
  double speed_command(double t_s) const {
    const double behind = route_.arc_length_at(t_s) - s_;
    return std::max(0.0, route_.speed_at(t_s) + spec_.progress_gain_per_s * behind);
  }

  // Speed PID with the profile's acceleration as feed-forward: the commanded acceleration, m/s^2.
  double acceleration(double t_s, double v_cmd, double v, double dt) {
    const double e = v_cmd - v;
    integral_ = std::clamp(integral_ + e * dt, -2.0, 2.0);
    const double a_ref = (route_.speed_at(t_s + dt) - route_.speed_at(t_s)) / dt;
    return a_ref + spec_.speed_kp_per_s * e + spec_.speed_ki_per_s2 * integral_;
  }
  void reset_integral() { integral_ = 0.0; }

  void fill_stats(VehicleRun& run) const {
    double sum = 0.0, mx = 0.0;
    for (double d : cross_track_) {
      sum += d * d;
      mx = std::max(mx, d);
    }
    run.max_cross_track_m = mx;
    run.rms_cross_track_m =
        cross_track_.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(cross_track_.size()));
  }

 private:
  const WaypointTrajectory& route_;
  PathFollowerSpec spec_;
  double s_ = 0.0;
  double integral_ = 0.0;
  std::vector<double> cross_track_;
};

// Records interpolated samples at record_hz between physics steps.
class Recorder {
 public:
  Recorder(VehicleRun& run, double record_hz) : run_(run), record_hz_(record_hz) {}
  void step(double t0, const geom::Pose& p0, double l0, double r0, double t1, const geom::Pose& p1,
            double l1, double r1) {
    for (;;) {
      const double t = static_cast<double>(next_) / record_hz_;
      if (t > t1 + 1e-12) return;
      if (t >= t0 - 1e-12) {
        const double a = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
        run_.ground_truth.push_back(t, geom::interpolate(p0, p1, a));
        run_.encoders.stamps_s.push_back(t);
        run_.encoders.left_rad.push_back(l0 + a * (l1 - l0));
        run_.encoders.right_rad.push_back(r0 + a * (r1 - r0));
      }
      ++next_;
    }
  }

 private:
  VehicleRun& run_;
  double record_hz_;
  std::size_t next_ = 0;
};

}  // namespace

VehicleRun simulate_car(const WaypointTrajectory& route, const HeightField& ground,
                        const CarSpec& car, const PathFollowerSpec& follower_spec,
                        const VehicleSimSpec& sim) {
  check_sim(sim);
  if (!(car.mass_kg > 0) || !(car.wheelbase_m > 0) || !(car.track_m > 0) ||
      !(car.wheel_radius_m > 0) || !(car.suspension_frequency_hz > 0)) {
    throw std::invalid_argument("car: mass, wheelbase, track, wheel radius must be > 0");
  }
  GroundWorld world(ground);
  const double dt = 1.0 / sim.step_hz;
  const double half_wb = 0.5 * car.wheelbase_m;

  // Chassis placed with its rear axle on the route start, wheels just touching.
  const geom::Pose start = route.pose_at_arc(0.0);
  const Eigen::Vector3d heading = start.linear().col(0);
  Eigen::Vector3d centre = start.translation() + half_wb * heading;
  centre.z() = world.height_at(centre.x(), centre.y(), start.translation().z()) +
               car.wheel_radius_m + car.suspension_rest_m + 0.5 * car.chassis_height_m;
  const double yaw = std::atan2(heading.y(), heading.x());

  auto box =
      std::make_unique<btBoxShape>(btVector3(static_cast<btScalar>(0.5 * car.chassis_length_m),
                                             static_cast<btScalar>(0.5 * car.chassis_width_m),
                                             static_cast<btScalar>(0.5 * car.chassis_height_m)));
  btVector3 inertia(0, 0, 0);
  box->calculateLocalInertia(static_cast<btScalar>(car.mass_kg), inertia);
  btTransform t0;
  t0.setIdentity();
  t0.setOrigin(btVector3(static_cast<btScalar>(centre.x()), static_cast<btScalar>(centre.y()),
                         static_cast<btScalar>(centre.z())));
  t0.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(yaw)));
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(car.mass_kg), nullptr,
                                                box.get(), inertia);
  info.m_startWorldTransform = t0;
  auto chassis_owned = std::make_unique<btRigidBody>(info);
  btRigidBody* chassis = chassis_owned.get();
  chassis->setActivationState(DISABLE_DEACTIVATION);
  world.keep(std::move(chassis_owned), std::move(box));

  // Bullet scales spring and damper by the chassis mass: with four wheels the heave frequency is
  // omega^2 = 4 k and the damping ratio zeta = 4 c / (2 omega).
  const double omega = 2.0 * geom::kPi * car.suspension_frequency_hz;
  btRaycastVehicle::btVehicleTuning tuning;
  tuning.m_suspensionStiffness = static_cast<btScalar>(omega * omega / 4.0);
  tuning.m_suspensionDamping = static_cast<btScalar>(car.suspension_damping_ratio * omega / 2.0);
  tuning.m_suspensionCompression = tuning.m_suspensionDamping;
  tuning.m_maxSuspensionTravelCm = static_cast<btScalar>(100.0 * car.suspension_travel_m);
  tuning.m_frictionSlip = static_cast<btScalar>(car.tyre_friction);
  tuning.m_maxSuspensionForce = static_cast<btScalar>(10.0 * car.mass_kg * kGravity);
  btDefaultVehicleRaycaster raycaster(&world.world());
  btRaycastVehicle vehicle(tuning, chassis, &raycaster);
  vehicle.setCoordinateSystem(1, 2, 0);  // right = y (as Bullet calls it), up = z, forward = x
  const btVector3 down(0, 0, -1), axle(0, -1, 0);
  const auto z_conn = static_cast<btScalar>(-0.5 * car.chassis_height_m);
  const auto rest = static_cast<btScalar>(car.suspension_rest_m);
  const auto radius = static_cast<btScalar>(car.wheel_radius_m);
  const auto hx = static_cast<btScalar>(half_wb), hy = static_cast<btScalar>(0.5 * car.track_m);
  // 0 front left, 1 front right, 2 rear left, 3 rear right.
  const btVector3 connections[4] = {
      {hx, hy, z_conn}, {hx, -hy, z_conn}, {-hx, hy, z_conn}, {-hx, -hy, z_conn}};
  for (int i = 0; i < 4; ++i) {
    btWheelInfo& w = vehicle.addWheel(connections[i], down, axle, rest, radius, tuning, i < 2);
    w.m_rollInfluence = static_cast<btScalar>(car.roll_influence);
    w.m_wheelsDampingRelaxation = tuning.m_suspensionDamping;
    w.m_wheelsDampingCompression = tuning.m_suspensionDamping;
  }
  world.world().addVehicle(&vehicle);

  const double max_steer = geom::deg2rad(car.max_steer_deg);
  const auto brake_all = [&](double impulse) {
    for (int i = 0; i < 4; ++i) {
      vehicle.setBrake(static_cast<btScalar>(impulse), i);
      vehicle.applyEngineForce(0, i);
    }
  };
  const double hold_brake = 0.25 * car.mass_kg * kGravity * dt;
  brake_all(hold_brake);
  const int settle_steps = static_cast<int>(std::ceil(sim.settle_s * sim.step_hz));
  for (int i = 0; i < settle_steps; ++i) world.world().stepSimulation(static_cast<btScalar>(dt), 0);

  VehicleRun run;
  run.encoders.wheel_radius_m = car.wheel_radius_m;
  run.encoders.track_m = car.track_m;
  run.encoders.axle_x_m = -half_wb;
  Recorder recorder(run, sim.record_hz);
  PathFollower follower(route, follower_spec);
  const geom::Pose rear_offset(Eigen::Translation3d(-half_wb, 0.0, 0.0));
  const double rot0_l = vehicle.getWheelInfo(2).m_rotation;
  const double rot0_r = vehicle.getWheelInfo(3).m_rotation;

  geom::Pose pose = to_pose(chassis->getWorldTransform());
  double enc_l = 0.0, enc_r = 0.0;
  const double t_end = route.duration_s() + sim.tail_s;
  const auto steps = static_cast<long>(std::ceil(t_end * sim.step_hz));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const geom::Pose rear = pose * rear_offset;
    follower.update_progress(rear.translation());
    const btVector3 vel = chassis->getLinearVelocity();
    const double v = Eigen::Vector3d(vel.x(), vel.y(), vel.z()).dot(pose.linear().col(0));
    const double steer =
        std::clamp(std::atan(car.wheelbase_m * follower.curvature(rear, v)), -max_steer, max_steer);
    vehicle.setSteeringValue(static_cast<btScalar>(steer), 0);
    vehicle.setSteeringValue(static_cast<btScalar>(steer), 1);
    const double v_cmd = follower.speed_command(t);
    if (v_cmd < 0.05 && std::abs(v) < 0.3) {
      follower.reset_integral();
      brake_all(hold_brake);
    } else {
      const double force = car.mass_kg * follower.acceleration(t, v_cmd, v, dt);
      for (int i = 0; i < 4; ++i) vehicle.setBrake(0, i);
      vehicle.applyEngineForce(static_cast<btScalar>(0.5 * force), 2);
      vehicle.applyEngineForce(static_cast<btScalar>(0.5 * force), 3);
    }
    world.world().stepSimulation(static_cast<btScalar>(dt), 0);
    const geom::Pose next = to_pose(chassis->getWorldTransform());
    const double next_l = vehicle.getWheelInfo(2).m_rotation - rot0_l;
    const double next_r = vehicle.getWheelInfo(3).m_rotation - rot0_r;
    recorder.step(t, pose, enc_l, enc_r, t + dt, next, next_l, next_r);
    pose = next;
    enc_l = next_l;
    enc_r = next_r;
  }
  world.world().removeVehicle(&vehicle);
  follower.fill_stats(run);
  return run;
}

VehicleRun simulate_segway(const WaypointTrajectory& route, const HeightField& ground,
                           const SegwaySpec& segway, const PathFollowerSpec& follower_spec,
                           const VehicleSimSpec& sim) {
  check_sim(sim);
  if (!(segway.track_m > 0) || !(segway.wheel_radius_m > 0) || !(segway.max_accel_mps2 > 0)) {
    throw std::invalid_argument("segway: track, wheel radius and acceleration must be > 0");
  }
  GroundWorld world(ground);
  const double dt = 1.0 / sim.step_hz;
  const double b = segway.track_m, r = segway.wheel_radius_m;
  const double max_yaw_rate = geom::deg2rad(segway.max_yaw_rate_deg_s);

  const geom::Pose start = route.pose_at_arc(0.0);
  double x = start.translation().x(), y = start.translation().y();
  double yaw = std::atan2(start.linear()(1, 0), start.linear()(0, 0));
  double v = 0.0, lean_accel = 0.0, wheel_l = 0.0, wheel_r = 0.0;
  double z_fallback = start.translation().z();

  // Axle pose from the two wheel contacts under the current (x, y, yaw).
  const auto contact_pose = [&]() {
    const Eigen::Vector2d left(-std::sin(yaw), std::cos(yaw));
    const Eigen::Vector2d pl = Eigen::Vector2d(x, y) + 0.5 * b * left;
    const Eigen::Vector2d pr = Eigen::Vector2d(x, y) - 0.5 * b * left;
    const double zl = world.height_at(pl.x(), pl.y(), z_fallback);
    const double zr = world.height_at(pr.x(), pr.y(), z_fallback);
    z_fallback = 0.5 * (zl + zr);
    const double roll = std::atan2(zl - zr, b);
    const double pitch = std::atan(lean_accel / kGravity);
    geom::Pose p = geom::Pose::Identity();
    p.linear() = geom::from_euler_rpy(roll, pitch, yaw);
    p.translation() = Eigen::Vector3d(x, y, 0.5 * (zl + zr) + r);
    return p;
  };

  VehicleRun run;
  run.encoders.wheel_radius_m = r;
  run.encoders.track_m = b;
  run.encoders.axle_x_m = 0.0;
  Recorder recorder(run, sim.record_hz);
  PathFollower follower(route, follower_spec);
  geom::Pose pose = contact_pose();
  const double t_end = route.duration_s() + sim.tail_s;
  const auto steps = static_cast<long>(std::ceil(t_end * sim.step_hz));
  const double lean_alpha = dt / (segway.lean_time_constant_s + dt);
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    follower.update_progress(pose.translation());
    const double v_cmd = follower.speed_command(t);
    double a = 0.0;
    if (v_cmd < 0.02 && std::abs(v) < 0.05) {
      follower.reset_integral();
      a = -v / dt;
    } else {
      a = std::clamp(follower.acceleration(t, v_cmd, v, dt), -segway.max_accel_mps2,
                     segway.max_accel_mps2);
    }
    const double v_next = v + a * dt;
    const double omega =
        std::clamp(v_next * follower.curvature(pose, v_next), -max_yaw_rate, max_yaw_rate);
    const double ds = 0.5 * (v + v_next) * dt, dyaw = omega * dt;
    // Wheel rotations of a differential drive (no slip), then the circular arc they drive.
    const double prev_l = wheel_l, prev_r = wheel_r;
    wheel_l += (ds - 0.5 * b * dyaw) / r;
    wheel_r += (ds + 0.5 * b * dyaw) / r;
    const double half = 0.5 * dyaw;
    const double chord = ds * (std::abs(half) < 1e-9 ? 1.0 : std::sin(half) / half);
    x += chord * std::cos(yaw + half);
    y += chord * std::sin(yaw + half);
    yaw += dyaw;
    v = v_next;
    lean_accel += lean_alpha * (a - lean_accel);
    const geom::Pose next = contact_pose();
    recorder.step(t, pose, prev_l, prev_r, t + dt, next, wheel_l, wheel_r);
    pose = next;
  }
  follower.fill_stats(run);
  return run;
}

}  // namespace sb::sim
