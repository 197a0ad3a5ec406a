// The staged soft-arm simulator (sim/softarm, issue 5 "Targets: Speed"): the 3-segment arm with
// 10 links per segment at a 1 kHz physics step on one core, and the generation of calibration
// sweeps on 2 threads.
//
//   build/bench/statebench_softarm_bench --benchmark_counters_tabular=true
//
// real_time_factor = simulated seconds per wall second (target >= 1000). BM_BareMujoco steps the
// same compiled model with nothing of ours around it: the ceiling MuJoCo itself sets for this
// model; BM_BareMujocoOneHinge MuJoCo's fixed cost per step (a one-hinge model);
// BM_PlanarChainBound the chain's dynamics hand-written in O(n): the ceiling of any integrator.
// BM_CalibrationSweeps generates N sweeps per configuration of the three seed configurations on 2
// threads and extrapolates to the classification experiment's 2,250 (target <= 120 s), from the
// wall time and, for a shared machine, from the CPU time spread over the 2 threads.
// BM_QuasistaticForward and BM_QuasistaticInverse time the quasistatic model (estimators/softarm)
// on the table of the simulated actuator test: kappa for P, and u = P_qs(kappa, t), per call.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "estimators/softarm/quasistatic.hpp"
#include "sim/softarm/procedures.hpp"

namespace {

using namespace sb::sim;

const std::filesystem::path kModels = std::filesystem::path(STATEBENCH_SOURCE_DIR) / "models";

// CPU seconds of the whole process (every thread): on a shared machine the wall time of a 2-thread
// batch depends on who else runs, its CPU time much less.
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

ArmSimOptions variant(int v) {
  ArmSimOptions o;
  switch (v) {
    case 1:
      o.hinge_friction = false;
      break;
    case 2:
      o.spatial_tendons = true;
      break;
    case 3:
      o.mujoco_frictionloss = true;
      break;
    case 4:
      o.damping_in_mass_matrix = false;
      break;
    default:
      break;
  }
  return o;
}

const char* variant_name(int v) {
  switch (v) {
    case 1:
      return "no hinge friction";
    case 2:
      return "spatial tendons";
    case 3:
      return "MuJoCo frictionloss";
    case 4:
      return "MuJoCo's implicit damping";
    default:
      return "default: fixed tendons, Dahl friction";
  }
}

// Two simulated seconds a iteration: base and middle lift actuators cycling, everything sensed.
void BM_ArmRealTime(benchmark::State& state) {
  const int v = static_cast<int>(state.range(0));
  const ArmSpec spec = load_arm_spec(kModels, "80-65-50", "bench");
  ArmSimOptions o = variant(v);
  o.links_per_segment = static_cast<int>(state.range(1));
  ArmSimulator sim(spec, o, sb::RandomStream(1));
  std::vector<sb::ValveCommand> valves(6, sb::ValveCommand::kVent);
  double simulated = 0.0;
  int phase = 0;
  for (auto _ : state) {
    for (int k = 0; k < 4; ++k, ++phase) {
      valves[0] = phase % 2 == 0 ? sb::ValveCommand::kInflate : sb::ValveCommand::kVent;
      valves[2] = phase % 4 < 2 ? sb::ValveCommand::kInflate : sb::ValveCommand::kHold;
      sim.set_valves(valves);
      sim.advance(0.5);
    }
    benchmark::DoNotOptimize(sim.sample());
    simulated += 2.0;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.SetLabel(std::string(variant_name(v)) + ", " + std::to_string(o.links_per_segment) +
                 " links/segment");
}
// The target configuration (10 links per segment) in every variant, then coarser arms.
BENCHMARK(BM_ArmRealTime)
    ->Args({0, 10})
    ->Args({1, 10})
    ->Args({2, 10})
    ->Args({3, 10})
    ->Args({4, 10})
    ->Args({0, 5})
    ->Args({0, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The nominal 80-65-50 arm compiled with the default options, straight, its base lift motor at 3 N.
struct BareArm {
  MjModelPtr model;
  MjDataPtr data;
};
BareArm bare_arm() {
  const ArmSpec spec = load_arm_spec(kModels, "80-65-50", "bench");
  const ArmSimOptions o = variant(0);
  const ArmModel arm(spec, o, nominal_instance(spec, o.links_per_segment));
  BareArm b{copy_model(arm.model()), nullptr};
  b.data = make_data(*b.model);
  for (int a = 0; a < b.model->nu; ++a) b.data->ctrl[a] = a == 0 ? 3.0 : 0.0;
  return b;
}

// mj_step alone on the default model (no contacts), ctrl held constant: MuJoCo's implicit damping
// (0) and the damping as armature (1).
void BM_BareMujoco(benchmark::State& state) {
  const BareArm arm = bare_arm();
  mjModel* m = arm.model.get();
  mjData* d = arm.data.get();
  const bool implicit = state.range(0) == 0;
  if (!implicit) {
    // As ArmSimulator does it (damping_in_mass_matrix): one factorisation a step. The damping
    // force itself is left out here.
    move_damping_into_mass_matrix(*m);
  }
  double simulated = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) mj_step(m, d);
    simulated += 1000 * m->opt.timestep;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.SetLabel(implicit ? "mj_step, implicit damping" : "mj_step, damping as armature");
}
BENCHMARK(BM_BareMujoco)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// mj_step on a single damped hinge: MuJoCo's fixed cost per step.
void BM_BareMujocoOneHinge(benchmark::State& state) {
  const MjModelPtr m = load_mjcf_string(
      "<mujoco><option timestep=\"0.001\"><flag contact=\"disable\" constraint=\"disable\"/>"
      "</option><worldbody><body><joint type=\"hinge\" axis=\"0 1 0\" damping=\"0.1\" "
      "stiffness=\"1\"/><inertial pos=\"0.1 0 0\" mass=\"0.1\" diaginertia=\"1e-4 1e-4 "
      "1e-4\"/></body></worldbody></mujoco>");
  const MjDataPtr d = make_data(*m);
  double simulated = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) mj_step(m.get(), d.get());
    simulated += 1000 * m->opt.timestep;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.SetLabel("mj_step, 1 hinge");
}
BENCHMARK(BM_BareMujocoOneHinge)->Unit(benchmark::kMillisecond)->UseRealTime();

// The bound of any integrator of our own: a hand-written O(n) articulated-body step (Featherstone's
// algorithm in the plane the arm bends in, spatial vectors about the world origin) of the same
// compiled chain, semi-implicit Euler with the damping implicit as in MuJoCo's Euler, the motors'
// forces held. Not part of the simulator: it has no pneumatics, actuator law, friction or sensors,
// which take 2 us a step on their own. Counter max_angle_error_rad: its hinge angles against
// mj_step's over the first 2 s from the straight arm (max_angle_rad: the largest angle then).
class PlanarChainStep {
 public:
  explicit PlanarChainStep(const mjModel& m) : n_(m.nv), h_(m.opt.timestep), g_(-m.opt.gravity[2]) {
    for (int i = 0; i < n_; ++i) {
      const int b = i + 1;  // body i + 1 carries hinge i, the world is body 0
      offset_.push_back(m.body_pos[3 * b]);
      com_.push_back(m.body_ipos[3 * b]);
      mass_.push_back(m.body_mass[b]);
      inertia_.push_back(m.body_inertia[3 * b + 1]);  // about the hinge axis, through the COM
      stiffness_.push_back(m.jnt_stiffness[i]);
      spring_.push_back(m.qpos_spring[i]);
      damping_.push_back(m.dof_damping[i]);
    }
    q_.assign(n_, 0.0);
    v_.assign(n_, 0.0);
    force_.assign(n_, 0.0);
    s_.assign(2 * n_, 0.0);
    inertia_a_.assign(6 * n_, 0.0);
    bias_.assign(3 * n_, 0.0);
    c_.assign(2 * n_, 0.0);
    u_vec_.assign(3 * n_, 0.0);
    inv_d_.assign(n_, 0.0);
    u_.assign(n_, 0.0);
  }
  // Angles and velocities from MuJoCo's data, and its actuator forces, held from now on.
  void set_state(const mjData& d) {
    for (int i = 0; i < n_; ++i) {
      q_[i] = d.qpos[i];
      v_[i] = d.qvel[i];
      force_[i] = d.qfrc_actuator[i];
    }
  }
  const std::vector<double>& angles() const { return q_; }

  void step() {
    // Outward: hinge positions, body inertias about the origin, velocities, velocity products.
    // A motion vector is (w, vx, vz); hinge i's axis S = (1, z_i, -x_i).
    double px = 0.0, pz = 0.0, cos_h = 1.0, sin_h = 0.0, vw = 0.0, vx = 0.0, vz = 0.0;
    for (int i = 0; i < n_; ++i) {
      px += offset_[i] * cos_h;
      pz += offset_[i] * sin_h;
      const double cq = std::cos(q_[i]), sq = std::sin(q_[i]);
      const double c2 = cos_h * cq - sin_h * sq;
      sin_h = sin_h * cq + cos_h * sq;
      cos_h = c2;
      const double s1 = pz, s2 = -px;
      s_[2 * i] = s1;
      s_[2 * i + 1] = s2;
      const double cx = px + com_[i] * cos_h, cz = pz + com_[i] * sin_h, m = mass_[i];
      double* a = &inertia_a_[6 * i];  // (Iww, Iwx, Iwz, Ixx, Ixz, Izz)
      a[0] = inertia_[i] + m * (cx * cx + cz * cz);
      a[1] = -m * cz;
      a[2] = m * cx;
      a[3] = m;
      a[4] = 0.0;
      a[5] = m;
      const double qd = v_[i];
      vw += qd;
      vx += qd * s1;
      vz += qd * s2;
      double* c = &c_[2 * i];  // v x (S qd), whose angular part is 0 in the plane
      c[0] = (-vw * s2 + vz) * qd;
      c[1] = (vw * s1 - vx) * qd;
      const double fx = a[1] * vw + a[3] * vx;
      const double fz = a[2] * vw + a[5] * vz;
      double* p = &bias_[3 * i];  // v x* (I v)
      p[0] = vx * fz - vz * fx;
      p[1] = -vw * fz;
      p[2] = vw * fx;
    }
    // Inward: articulated inertias and bias forces; the armature h D makes the solve implicit.
    for (int i = n_ - 1; i >= 0; --i) {
      const double s1 = s_[2 * i], s2 = s_[2 * i + 1];
      const double* a = &inertia_a_[6 * i];
      double* u = &u_vec_[3 * i];
      u[0] = a[0] + a[1] * s1 + a[2] * s2;
      u[1] = a[1] + a[3] * s1 + a[4] * s2;
      u[2] = a[2] + a[4] * s1 + a[5] * s2;
      inv_d_[i] = 1.0 / (u[0] + u[1] * s1 + u[2] * s2 + h_ * damping_[i]);
      const double* p = &bias_[3 * i];
      const double tau = force_[i] - stiffness_[i] * (q_[i] - spring_[i]) - damping_[i] * v_[i];
      u_[i] = tau - (p[0] + p[1] * s1 + p[2] * s2);
      if (i == 0) break;
      const double k = inv_d_[i], uk = u_[i] * k;
      const double ia[6] = {a[0] - u[0] * u[0] * k, a[1] - u[0] * u[1] * k, a[2] - u[0] * u[2] * k,
                            a[3] - u[1] * u[1] * k, a[4] - u[1] * u[2] * k, a[5] - u[2] * u[2] * k};
      const double* c = &c_[2 * i];
      double* parent = &inertia_a_[6 * (i - 1)];
      for (int j = 0; j < 6; ++j) parent[j] += ia[j];
      double* pp = &bias_[3 * (i - 1)];
      pp[0] += p[0] + ia[1] * c[0] + ia[2] * c[1] + u[0] * uk;
      pp[1] += p[1] + ia[3] * c[0] + ia[4] * c[1] + u[1] * uk;
      pp[2] += p[2] + ia[4] * c[0] + ia[5] * c[1] + u[2] * uk;
    }
    // Outward: accelerations (gravity as the base accelerating up), then Euler.
    double a0 = 0.0, a1 = 0.0, a2 = g_;
    for (int i = 0; i < n_; ++i) {
      const double* c = &c_[2 * i];
      const double* u = &u_vec_[3 * i];
      a1 += c[0];
      a2 += c[1];
      const double qdd = (u_[i] - (u[0] * a0 + u[1] * a1 + u[2] * a2)) * inv_d_[i];
      a0 += qdd;
      a1 += qdd * s_[2 * i];
      a2 += qdd * s_[2 * i + 1];
      v_[i] += h_ * qdd;
      q_[i] += h_ * v_[i];
    }
  }

 private:
  int n_;
  double h_, g_;
  std::vector<double> offset_, com_, mass_, inertia_, stiffness_, spring_, damping_;
  std::vector<double> q_, v_, force_, s_, inertia_a_, bias_, c_, u_vec_, inv_d_, u_;
};

void BM_PlanarChainBound(benchmark::State& state) {
  const BareArm arm = bare_arm();
  mjModel* m = arm.model.get();
  mjData* d = arm.data.get();
  mj_forward(m, d);
  PlanarChainStep chain(*m);
  chain.set_state(*d);
  // Against MuJoCo over the first 2 s from straight, while the arm droops and bends.
  double worst = 0.0;
  double moved = 0.0;
  for (int k = 0; k < 2000; ++k) {
    chain.step();
    mj_step(m, d);
    for (int i = 0; i < m->nv; ++i) {
      worst = std::max(worst, std::abs(chain.angles()[static_cast<std::size_t>(i)] - d->qpos[i]));
      moved = std::max(moved, std::abs(d->qpos[i]));
    }
  }
  double simulated = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) chain.step();
    simulated += 1000 * m->opt.timestep;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["max_angle_error_rad"] = worst;
  state.counters["max_angle_rad"] = moved;
  state.SetLabel("hand-written O(n) chain dynamics, nothing else");
}
BENCHMARK(BM_PlanarChainBound)->Unit(benchmark::kMillisecond)->UseRealTime();

// N sweeps of each seed configuration on 2 threads, compiling each configuration once: one lab
// arm per configuration, as tools/softarm simulates them (arm_setup.hpp).
void BM_CalibrationSweeps(benchmark::State& state) {
  const int per_configuration = static_cast<int>(state.range(0));
  const ArmSimOptions o;
  SweepBatchOptions batch;
  batch.threads = 2;
  double simulated = 0.0;
  double wall = 0.0;
  double cpu = 0.0;
  int sweeps = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_s();
    const sb::RandomStream lab(2019);
    for (const std::string name : {"80-65-50", "80-65-35", "80-50-35"}) {
      const ArmSpec spec = load_arm_spec(kModels, name, "bench");
      const auto model =
          std::make_shared<const ArmModel>(spec, o, draw_instance(spec, o.links_per_segment, lab));
      for (const sb::ArmLog& log :
           calibration_sweeps(model, o, per_configuration, batch, lab.substream(name))) {
        simulated += log.samples.back().stamp_s - log.samples.front().stamp_s;
        ++sweeps;
      }
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cpu += process_cpu_s() - cpu_start;
  }
  state.counters["sweeps"] = sweeps;
  state.counters["simulated_s_per_sweep"] = simulated / sweeps;
  state.counters["wall_ms_per_sweep"] = 1e3 * wall / sweeps;
  state.counters["extrapolated_2250_s"] = wall / sweeps * 2250.0;
  // The same if both cores were free: CPU time spread over the 2 threads.
  state.counters["extrapolated_2250_2cores_s"] = cpu / 2.0 / sweeps * 2250.0;
}
BENCHMARK(BM_CalibrationSweeps)->Arg(16)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The quasistatic model of the runners: the shipped actuator's table from the simulated test.
const sb::est::softarm::QuasistaticModel& quasistatic_model() {
  static const sb::est::softarm::QuasistaticModel qs = [] {
    const ArmSpec spec = load_arm_spec(kModels, "80-65-50", "bench");
    return sb::est::softarm::QuasistaticModel(
        sb::est::softarm::ActuatorCurves(characterise_actuator(spec, CharacterisationOptions{})));
  }();
  return qs;
}

// 64 pressures across 0.1-12 psi on the 80 mm segment, one forward solve each.
void BM_QuasistaticForward(benchmark::State& state) {
  const auto& qs = quasistatic_model();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(qs.curvature_per_m(0.1 + 11.9 * (i % 64) / 63.0, 0.08));
    ++i;
  }
}
BENCHMARK(BM_QuasistaticForward)->Unit(benchmark::kMicrosecond);

// 64 curvatures across the 80 mm segment's reach, both signs, one inverse each.
void BM_QuasistaticInverse(benchmark::State& state) {
  const auto& qs = quasistatic_model();
  const double reach = qs.max_curvature_per_m(0.08);
  int i = 0;
  for (auto _ : state) {
    const double k = reach * (-0.98 + 1.96 * (i % 64) / 63.0);
    benchmark::DoNotOptimize(qs.pressure_psi(k, 0.08));
    ++i;
  }
}
BENCHMARK(BM_QuasistaticInverse)->Unit(benchmark::kMicrosecond);

}  // namespace
