#include "sim/softarm/arm_simulator.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/parse_util.hpp"

namespace sb::sim {

void check_arm_sim_options(const ArmSimOptions& o) {
  const auto fail = [](const std::string& what) {
    return std::invalid_argument("ArmSimOptions: " + what);
  };
  if (!(o.physics_dt_s > 0.0 && o.physics_dt_s <= 0.01)) {
    throw fail("physics_dt_s must be in (0, 0.01] s, got " + std::to_string(o.physics_dt_s));
  }
  if (o.links_per_segment < 2) throw fail("links_per_segment must be >= 2");
  if (!(o.mocap_rate_hz > 0.0)) throw fail("mocap_rate_hz must be > 0");
  if (!(o.pressure_rate_hz > 0.0)) throw fail("pressure_rate_hz must be > 0");
  if (o.pneumatic_substeps < 1) throw fail("pneumatic_substeps must be >= 1");
}

namespace {

ArmInstance make_instance(const ArmSpec& spec, const ArmSimOptions& o, const RandomStream& s) {
  check_arm_sim_options(o);
  return o.manufacturing_variation ? draw_instance(spec, o.links_per_segment, s.substream("arm"))
                                   : nominal_instance(spec, o.links_per_segment);
}

}  // namespace

ArmSimulator::ArmSimulator(const ArmSpec& spec, const ArmSimOptions& options,
                           const RandomStream& stream)
    : ArmSimulator(spec, options, make_instance(spec, options, stream), stream) {}

ArmSimulator::ArmSimulator(const ArmSpec& spec, const ArmSimOptions& options,
                           const ArmInstance& instance, const RandomStream& stream)
    : ArmSimulator(std::make_shared<const ArmModel>(spec, options, instance), options, stream) {}

ArmSimulator::ArmSimulator(std::shared_ptr<const ArmModel> model, const ArmSimOptions& options,
                           const RandomStream& stream)
    : arm_(std::move(model)),
      options_(options),
      model_(copy_model(arm_->model())),
      data_(make_data(*model_)),
      extension_(arm_->layout(), *model_, options.axial_extension),
      pneumatics_(arm_->spec().pneumatics, arm_->spec().actuator_count()),
      pressure_noise_(stream.substream("pressure")),
      mocap_(arm_->spec().mocap, arm_->spec().segment_count(), arm_->layout().plates_per_segment(),
             options.sensor_noise, options.marker_dropouts, stream.substream("mocap")) {
  check_arm_sim_options(options);
  const ArmSpec& spec = arm_->spec();
  const ArmInstance& inst = arm_->instance();
  const ArmLayout& layout = arm_->layout();
  if (layout.links_per_segment != options.links_per_segment ||
      arm_->mjcf_options().spatial_tendons != options.spatial_tendons ||
      arm_->mjcf_options().mujoco_frictionloss !=
          (options.hinge_friction && options.mujoco_frictionloss) ||
      model_->opt.timestep != options.physics_dt_s) {
    throw std::invalid_argument("ArmSimulator: the options differ from the compiled arm's");
  }
  const int actuators = spec.actuator_count();
  for (int a = 0; a < actuators; ++a) {
    const auto s = static_cast<std::size_t>(a / 2);
    laws_.emplace_back(spec.actuator, inst.area_factor[static_cast<std::size_t>(a)],
                       inst.stiffness_factor[s]);
    sensors_.emplace_back(spec.pressure_sensor,
                          inst.sensor_offset_psi[static_cast<std::size_t>(a)]);
  }
  extension_.set_gas_springs(laws_,
                             pneumatics_.atmosphere_pa() + pneumatics_.max_gauge_psi() * kPaPerPsi);
  dahl_ = options.hinge_friction && !options.mujoco_frictionloss;
  if (dahl_) {
    std::vector<double> sigma0;
    for (int i = 0; i < layout.link_count(); ++i) {
      const HingeMechanics& h =
          layout.segment[static_cast<std::size_t>(i / layout.links_per_segment)];
      sigma0.push_back(spec.friction.presliding_stiffness_ratio * h.stiffness_n_m_per_rad);
    }
    friction_ = HingeFriction(layout.hinge_friction_n_m, sigma0);
  }
  if (options.damping_in_mass_matrix && (model_->opt.disableflags & mjDSBL_CONSTRAINT) != 0) {
    damping_ = move_damping_into_mass_matrix(*model_);  // the arm has no armature of its own
  }
  valves_.assign(static_cast<std::size_t>(actuators), ValveCommand::kVent);
  command_psi_.assign(static_cast<std::size_t>(actuators), 0.0);
  readings_psi_.assign(static_cast<std::size_t>(actuators), 0.0);
  strain_.assign(static_cast<std::size_t>(actuators), 0.0);
  bending_strain_.assign(static_cast<std::size_t>(actuators), 0.0);
  pressure_psi_.assign(static_cast<std::size_t>(actuators), 0.0);
  previous_strain_.assign(static_cast<std::size_t>(actuators), 0.0);
  volume_m3_.assign(static_cast<std::size_t>(actuators), 0.0);
  volume_rate_m3_per_s_.assign(static_cast<std::size_t>(actuators), 0.0);
  friction_torque_.assign(static_cast<std::size_t>(layout.link_count()), 0.0);
  pressure_clock_ = SensorClock(options.pressure_rate_hz, options.physics_dt_s);
  mocap_clock_ = SensorClock(options.mocap_rate_hz, options.physics_dt_s);

  if (options.start_settled) {
    settle();
  } else {
    mj_fwdPosition(model_.get(), data_.get());
    apply_actuator_forces();
  }
  previous_strain_ = strain_;
  sample_pressures();
  capture_mocap();
}

ArmSimulator::~ArmSimulator() = default;

void ArmSimulator::set_valves(const std::vector<ValveCommand>& valves) {
  if (valves.size() != valves_.size()) {
    throw std::invalid_argument("ArmSimulator::set_valves: " + std::to_string(valves.size()) +
                                " valve commands for " + std::to_string(valves_.size()) +
                                " actuators");
  }
  valves_ = valves;
}

void ArmSimulator::set_command_psi(const std::vector<double>& goal_psi) {
  if (goal_psi.size() != command_psi_.size()) {
    throw std::invalid_argument(
        "ArmSimulator::set_command_psi: " + std::to_string(goal_psi.size()) + " goals for " +
        std::to_string(command_psi_.size()) + " actuators");
  }
  command_psi_ = goal_psi;
}

void ArmSimulator::set_pump_speed(double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("ArmSimulator::set_pump_speed: fraction must be in [0, 1], got " +
                                std::to_string(fraction));
  }
  pneumatics_.set_pump_speed(fraction);
}

void ArmSimulator::regulate_pressures(const std::vector<double>& gauge_psi, bool fill_bladders) {
  const int n = actuator_count();
  if (gauge_psi.empty()) {
    for (int a = 0; a < n; ++a) pneumatics_.regulate(a, std::numeric_limits<double>::quiet_NaN());
    return;
  }
  if (static_cast<int>(gauge_psi.size()) != n) {
    throw std::invalid_argument("ArmSimulator::regulate_pressures: expected " + std::to_string(n) +
                                " pressures, got " + std::to_string(gauge_psi.size()));
  }
  // Every pressure is checked before any is set, so that a refused vector changes nothing.
  for (int a = 0; a < n; ++a) {
    const double p = gauge_psi[static_cast<std::size_t>(a)];
    if (!(p >= 0.0 && p <= pneumatics_.max_gauge_psi())) {
      throw std::invalid_argument("ArmSimulator::regulate_pressures: actuator " +
                                  std::to_string(a) + " at " + std::to_string(p) +
                                  " psi is outside 0.." +
                                  std::to_string(pneumatics_.max_gauge_psi()) + " psi");
    }
  }
  for (int a = 0; a < n; ++a) {
    pneumatics_.regulate(a, gauge_psi[static_cast<std::size_t>(a)], fill_bladders);
  }
}

double ArmSimulator::time_s() const { return static_cast<double>(steps_) * options_.physics_dt_s; }

void ArmSimulator::advance(double duration_s) {
  if (!(duration_s >= 0.0)) {
    throw std::invalid_argument("ArmSimulator::advance: duration must be >= 0 s");
  }
  requested_s_ += duration_s;
  const long long target = std::llround(requested_s_ / options_.physics_dt_s);
  while (steps_ < target) step();
}

void ArmSimulator::apply_actuator_forces(bool bladders_follow) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const ArmLayout& layout = arm_->layout();
  std::vector<double>& pressure = pressure_psi_;
  for (int a = 0; a < m->nu; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const double rest = layout.actuator_rest_length_m[i];
    double length = d->ten_length[a] + layout.tendon_length_offset_m[i];
    if (options_.spatial_tendons) {
      // The sites move with the segment's length: take the lengthening out of the chords.
      length -= arm_->spec().segments[i / 2].length_m * extension_.axial_strain(a / 2);
    }
    bending_strain_[i] = (length - rest) / rest;
    pressure[i] = pneumatics_.actuator_psi(a);
  }
  if (bladders_follow) {
    // Each bladder's gas as the pneumatics' step left it: its pressure in the volume the step
    // carried it to (the step's start plus its rate over the step), not the start's volume, which
    // would count that change twice.
    extension_.solve_with_bladders(laws_, bending_strain_, pneumatics_.bladder_volumes_m3(),
                                   pneumatics_.atmosphere_pa(), pneumatics_.max_gauge_psi(),
                                   pressure);
  } else {
    extension_.solve(laws_, bending_strain_, pressure);
  }
  for (int a = 0; a < m->nu; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const double e = bending_strain_[i];
    strain_[i] = e + extension_.axial_strain(a / 2);
    const double k_lin = layout.segment[i / 2].actuator_linear_stiffness_n;
    d->ctrl[a] = laws_[i].force_n(strain_[i], pressure[i]) + k_lin * e;
  }
}

void ArmSimulator::step() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const double dt = options_.physics_dt_s;
  mj_step1(m, d);
  // MuJoCo's dof dampers, which follow the joint springs in its passive forces.
  for (std::size_t i = 0; i < damping_.size(); ++i) d->qfrc_passive[i] -= damping_[i] * d->qvel[i];
  // The bladders at the start of the step: the strain the forces of the last step left.
  for (int a = 0; a < m->nu; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const double rest = arm_->layout().actuator_rest_length_m[i];
    double length = d->ten_length[a] + arm_->layout().tendon_length_offset_m[i];
    if (!options_.spatial_tendons) {
      length += arm_->spec().segments[i / 2].length_m * extension_.axial_strain(a / 2);
    }
    const double e = (length - rest) / rest;
    volume_m3_[i] = laws_[i].volume_m3(e);
    volume_rate_m3_per_s_[i] = (volume_m3_[i] - laws_[i].volume_m3(previous_strain_[i])) / dt;
    previous_strain_[i] = e;
  }
  pneumatics_.step(dt, options_.pneumatic_substeps, valves_, volume_m3_, volume_rate_m3_per_s_);
  apply_actuator_forces(true);
  if (dahl_) {
    friction_.step(d->qvel, dt, friction_torque_.data());
    for (int i = 0; i < m->nv; ++i) {
      d->qfrc_applied[i] = friction_torque_[static_cast<std::size_t>(i)];
    }
  }
  mj_step2(m, d);
  extension_.apply(*model_);
  ++steps_;
  if (pressure_clock_.ticks_at(steps_)) sample_pressures();
  if (mocap_clock_.ticks_at(steps_)) capture_mocap();
}

void ArmSimulator::settle() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const int nv = m->nv;
  // The generalised forces at rest in q with the weight scaled by `gravity` (at zero velocity
  // MuJoCo's bias force is the weight's alone).
  const auto residual = [&](const Eigen::VectorXd& q, double gravity, Eigen::VectorXd& r) {
    for (int i = 0; i < nv; ++i) {
      d->qpos[i] = q(i);
      d->qvel[i] = 0.0;
      d->qfrc_applied[i] = 0.0;
    }
    mj_fwdPosition(m, d);
    apply_actuator_forces();
    // The geometry of that axial strain, and the forces again on it, until they agree (at once
    // for fixed tendons; spatial tendons' chords depend weakly on the segments' lengths).
    for (int pass = 0; pass < 20; ++pass) {
      const std::vector<double> before = extension_.axial_strain();
      extension_.apply(*model_);
      mj_fwdPosition(m, d);
      apply_actuator_forces();
      double change = 0.0;
      for (std::size_t s = 0; s < before.size(); ++s) {
        change = std::max(change, std::abs(extension_.axial_strain()[s] - before[s]));
      }
      if (change < 1e-15) break;
    }
    mj_fwdVelocity(m, d);
    mj_fwdActuation(m, d);
    for (int i = 0; i < nv; ++i) {
      r(i) = d->qfrc_passive[i] + d->qfrc_actuator[i] - gravity * d->qfrc_bias[i];
    }
  };
  const double tolerance = 1e-10;
  // Newton's method with a backtracking line search from q; true when it converged.
  const auto newton = [&](Eigen::VectorXd& q, double gravity, Eigen::VectorXd& r) {
    Eigen::VectorXd r_trial(nv), q_trial(nv), r_step(nv);
    Eigen::MatrixXd jac(nv, nv);
    residual(q, gravity, r);
    bool converged = r.lpNorm<Eigen::Infinity>() < tolerance;
    for (int it = 0; it < 40 && !converged; ++it) {
      const double h = 1e-7;
      for (int j = 0; j < nv; ++j) {
        q_trial = q;
        q_trial(j) += h;
        residual(q_trial, gravity, r_step);
        jac.col(j) = (r_step - r) / h;
      }
      const Eigen::VectorXd delta = jac.partialPivLu().solve(-r);
      double alpha = 1.0;
      bool accepted = false;
      for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
        q_trial = q + alpha * delta;
        residual(q_trial, gravity, r_trial);
        if (r_trial.norm() < r.norm()) {
          accepted = true;
          break;
        }
      }
      if (!accepted) break;
      q = q_trial;
      r = r_trial;
      converged = r.lpNorm<Eigen::Infinity>() < tolerance;
    }
    return converged;
  };
  Eigen::VectorXd start(nv), q(nv), r(nv);
  for (int i = 0; i < nv; ++i) start(i) = d->qpos[i];
  q = start;
  bool converged = newton(q, 1.0, r);
  if (!converged) {
    // A soft or long arm droops far from where it starts: follow the equilibrium as its weight
    // grows from none, halving the increment where Newton's method does not converge.
    q = start;
    converged = newton(q, 0.0, r);
    double gravity = 0.0;
    double increment = 0.125;
    while (converged && gravity < 1.0) {
      const double next = std::min(1.0, gravity + increment);
      Eigen::VectorXd trial = q;
      if (newton(trial, next, r)) {
        q = trial;
        gravity = next;
        increment = std::min(0.25, 2.0 * increment);
      } else if (increment > 1.0 / 4096.0) {
        increment *= 0.5;
      } else {
        converged = false;
      }
    }
    if (converged) converged = newton(q, 1.0, r);
  }
  if (!converged) {
    throw InputError(
        arm_->spec().source + ": arm configuration '" + arm_->spec().configuration.name +
        "': the arm finds no static equilibrium under its weight at its pressures (residual " +
        io::detail::to_text(r.lpNorm<Eigen::Infinity>()) +
        " N m); its segments may be too soft or too long to carry it");
  }
  residual(q, 1.0, r);
  for (int i = 0; i < nv; ++i) {
    d->qvel[i] = 0.0;
    d->qacc[i] = 0.0;
    d->qfrc_applied[i] = 0.0;
  }
  friction_.reset();
  previous_strain_ = strain_;
}

void ArmSimulator::sample_pressures() {
  RandomStream* noise = options_.sensor_noise ? &pressure_noise_ : nullptr;
  for (int a = 0; a < actuator_count(); ++a) {
    readings_psi_[static_cast<std::size_t>(a)] =
        sensors_[static_cast<std::size_t>(a)].read(pneumatics_.accumulator_psi(a), noise);
  }
}

namespace {

// Hinge positions and body headings of the planar chain from the joint angles: hinge i sits at
// body_offset[i] along body i-1 (the world for i = 0); body i points at the sum of angles 0..i.
void chain_kinematics(const ArmLayout& layout, const SegmentExtension& extension,
                      const double* qpos, std::vector<Eigen::Vector3d>& hinge,
                      std::vector<double>& heading) {
  const auto links = static_cast<std::size_t>(layout.link_count());
  hinge.resize(links);
  heading.resize(links);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double angle = 0.0;
  for (std::size_t i = 0; i < links; ++i) {
    p += extension.body_offset_m(static_cast<int>(i)) *
         Eigen::Vector3d(std::cos(angle), 0.0, std::sin(angle));
    angle += qpos[i];
    hinge[i] = p;
    heading[i] = angle;
  }
}

Eigen::Vector3d on_body(const std::vector<Eigen::Vector3d>& hinge,
                        const std::vector<double>& heading, int body, double x) {
  if (body < 0) return Eigen::Vector3d(x, 0.0, 0.0);
  const auto i = static_cast<std::size_t>(body);
  return hinge[i] + x * Eigen::Vector3d(std::cos(heading[i]), 0.0, std::sin(heading[i]));
}

}  // namespace

std::vector<Eigen::Vector3d> ArmSimulator::centre_line_m() const {
  std::vector<Eigen::Vector3d> hinge;
  std::vector<double> heading;
  chain_kinematics(arm_->layout(), extension_, data_->qpos, hinge, heading);
  std::vector<Eigen::Vector3d> p;
  p.reserve(hinge.size() + 2);
  p.push_back(Eigen::Vector3d::Zero());
  p.insert(p.end(), hinge.begin(), hinge.end());
  p.push_back(on_body(hinge, heading, arm_->layout().link_count() - 1, extension_.tip_x_m()));
  return p;
}

std::vector<Eigen::Vector3d> ArmSimulator::plate_points() const {
  std::vector<Eigen::Vector3d> hinge;
  std::vector<double> heading;
  chain_kinematics(arm_->layout(), extension_, data_->qpos, hinge, heading);
  std::vector<Eigen::Vector3d> points(arm_->layout().plate_link.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    points[p] = on_body(hinge, heading, arm_->layout().plate_link[p],
                        extension_.plate_x_m(static_cast<int>(p)));
  }
  return points;
}

void ArmSimulator::capture_mocap() { mocap_.capture(time_s(), plate_points()); }

ArmSample ArmSimulator::sample() const {
  ArmSample s;
  s.stamp_s = time_s();
  s.configuration = arm_->spec().configuration.name;
  s.command_psi = command_psi_;
  s.pressure_psi = readings_psi_;
  const MocapFrame& f = mocap_.latest();
  s.curvature_per_m = f.curvature_per_m;
  s.markers_m = f.markers_m;
  s.marker_visible = f.marker_visible;
  return s;
}

std::vector<double> ArmSimulator::true_curvature_per_m() const {
  std::vector<double> k(static_cast<std::size_t>(segment_count()), 0.0);
  const int n = arm_->layout().links_per_segment;
  for (int s = 0; s < segment_count(); ++s) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += data_->qpos[s * n + j];
    k[static_cast<std::size_t>(s)] =
        sum / (arm_->spec().segments[static_cast<std::size_t>(s)].length_m *
               (1.0 + extension_.axial_strain(s)));
  }
  return k;
}

std::vector<double> ArmSimulator::true_pressure_psi() const {
  std::vector<double> p(static_cast<std::size_t>(actuator_count()));
  for (int a = 0; a < actuator_count(); ++a)
    p[static_cast<std::size_t>(a)] = pneumatics_.actuator_psi(a);
  return p;
}

std::vector<double> ArmSimulator::true_strain() const { return strain_; }

Eigen::Vector3d ArmSimulator::tip_position_m() const { return centre_line_m().back(); }

}  // namespace sb::sim
