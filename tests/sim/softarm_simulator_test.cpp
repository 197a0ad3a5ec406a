#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "sim/softarm/arm_simulator.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim {
namespace {

ArmSpec arm(const std::string& name) {
  return load_arm_spec(test::source_dir() / "models", name, "test");
}

ArmSimOptions exact() {
  ArmSimOptions o;
  o.manufacturing_variation = false;
  o.sensor_noise = false;
  o.marker_dropouts = false;
  o.hinge_friction = false;
  return o;
}

// Curvatures at the static equilibrium with the lift actuator of `segment` inflated to the relief.
std::vector<double> inflated(const ArmSpec& spec, int segment) {
  ArmSimulator sim(spec, exact(), RandomStream(1));
  std::vector<ValveCommand> v(static_cast<std::size_t>(sim.actuator_count()), ValveCommand::kVent);
  v[static_cast<std::size_t>(2 * segment)] = ValveCommand::kInflate;
  sim.set_valves(v);
  sim.advance(3.5);
  EXPECT_GT(sim.true_pressure_psi()[static_cast<std::size_t>(2 * segment)], 11.5);
  sim.settle();
  return sim.true_curvature_per_m();
}

TEST(SoftarmSimulator, GravityDroopsTheVentedArmMostAtTheBase) {
  for (const std::string name : {"80-65-50", "80-65-35", "80-50-35"}) {
    ArmSimulator sim(arm(name), exact(), RandomStream(1));
    const std::vector<double> k = sim.true_curvature_per_m();
    EXPECT_LT(k[0], k[1]) << name;
    EXPECT_LT(k[1], k[2]) << name;
    EXPECT_LT(k[2], 0.0) << name;
    EXPECT_LT(k[0], -0.8) << name;  // the distal segments' weight is clearly visible
    EXPECT_LT(sim.tip_position_m().z(), -0.15) << name;
  }
}

TEST(SoftarmSimulator, ASegmentCurvesLessWhenItCarriesOthers) {
  // Unloaded, several 1/m at 12 psi; narrower segments curve more.
  const double k80 = inflated(arm("80"), 0)[0];
  const double k50 = inflated(arm("50"), 0)[0];
  const double k35 = inflated(arm("35"), 0)[0];
  EXPECT_GT(k80, 3.0);
  EXPECT_GT(k50, k80);
  EXPECT_GT(k35, k50);
  // Loaded: the 50 mm segment carrying the 35 mm one, the 80 mm segment carrying two.
  EXPECT_LT(inflated(arm("80-50-35"), 1)[1], k50 - 0.3);
  const double base = inflated(arm("80-65-50"), 0)[0];
  EXPECT_LT(base, k80 - 0.5);
  EXPECT_GT(base, 2.0);  // but the arm still lifts
}

TEST(SoftarmSimulator, PressuresStayWithinTheValveRangeUnderAnyValveSequence) {
  ArmSimOptions o;
  o.links_per_segment = 4;
  ArmSimulator sim(arm("80-65-35"), o, RandomStream(5));
  RandomStream choice(9);
  // Blocks of 0.8 s: all six inflating together, then actuators 0 and 3 inflating towards the
  // relief while the others vent, or every valve random (changing every 80 ms).
  std::vector<ValveCommand> v(6, ValveCommand::kHold);
  double highest = 0.0;
  for (int i = 0; i < 2400; ++i) {
    const int block = i / 200;
    if (i % 20 == 0) {
      for (auto& c : v) c = static_cast<ValveCommand>(choice.uniform_index(3));
      if (block % 4 == 0) v.assign(6, ValveCommand::kInflate);
      if (block % 4 >= 1 && block != 5) {
        v.assign(6, ValveCommand::kVent);
        v[0] = v[3] = ValveCommand::kInflate;
      }
    }
    sim.set_valves(v);
    sim.advance(0.004);
    for (const double p : sim.true_pressure_psi()) {
      ASSERT_GE(p, 0.0);
      ASSERT_LE(p, 12.0);
      highest = std::max(highest, p);
    }
  }
  EXPECT_GT(highest, 11.0);  // the sequence came close to the relief
}

TEST(SoftarmPneumatics, NoVolumeLeavesZeroToTwelvePsiEvenWhenCompressed) {
  const ArmSpec spec = arm("80-65-50");
  Pneumatics pn(spec.pneumatics, 2);
  RandomStream rng(4);
  std::vector<ValveCommand> v(2);
  std::vector<double> volume = {20e-6, 20e-6};
  std::vector<double> rate = {0.0, 0.0};
  for (int i = 0; i < 20000; ++i) {
    if (i % 50 == 0) {
      for (auto& c : v) c = static_cast<ValveCommand>(rng.uniform_index(3));
      // Violent volume changes: the plates pushed in and pulled out.
      for (auto& r : rate) r = rng.uniform(-2e-5, 2e-5);
    }
    for (std::size_t a = 0; a < 2; ++a) {
      volume[a] = std::clamp(volume[a] + rate[a] * 1e-3, 5e-6, 40e-6);
    }
    pn.step(1e-3, 4, v, volume, rate);
    for (int a = 0; a < 2; ++a) {
      ASSERT_GE(pn.actuator_psi(a), 0.0);
      ASSERT_LE(pn.actuator_psi(a), 12.0);
      ASSERT_GE(pn.accumulator_psi(a), 0.0);
      ASSERT_LE(pn.accumulator_psi(a), 12.0);
    }
    ASSERT_LE(pn.manifold_psi(), 12.0);
  }
}

// A held actuator's gas stays in its accumulator and bladder while the bladder's volume moves:
// the gas is the pressure in the volume the step left it at (bladder_volume_m3), which is what the
// simulator's axial balance starts from with soft tubes. In the step's starting volume it would
// be off by the step's change, about 1e-3 of it here.
TEST(SoftarmPneumatics, AHeldBladdersGasIsItsPressureInTheVolumeTheStepLeftIt) {
  const PneumaticsSpec spec = arm("80-65-50").pneumatics;
  Pneumatics pn(spec, 1);
  std::vector<double> volume = {20e-6};
  std::vector<double> rate = {0.0};
  std::vector<ValveCommand> v = {ValveCommand::kInflate};
  while (pn.actuator_psi(0) < 6.0) pn.step(1e-3, 4, v, volume, rate);
  v[0] = ValveCommand::kHold;
  const double atm = pn.atmosphere_pa();
  const auto gas = [&] {  // times R T
    return (pn.accumulator_psi(0) * kPaPerPsi + atm) * spec.accumulator_volume_m3 +
           (pn.actuator_psi(0) * kPaPerPsi + atm) * pn.bladder_volume_m3(0);
  };
  pn.step(1e-3, 4, v, volume, rate);
  const double held = gas();
  RandomStream rng(7);
  double start_volume_error = 0.0;
  for (int i = 0; i < 2000; ++i) {
    if (i % 50 == 0) rate[0] = rng.uniform(-2e-5, 2e-5);  // the plates pushed in and pulled out
    const double start = volume[0];
    pn.step(1e-3, 4, v, volume, rate);
    volume[0] += rate[0] * 1e-3;  // where the step left it, the next step's start
    ASSERT_NEAR(pn.bladder_volume_m3(0), volume[0], 1e-18);
    ASSERT_LT(pn.actuator_psi(0), spec.relief_crack_psi);
    ASSERT_NEAR(gas() / held, 1.0, 1e-12) << i;
    const double at_start = (pn.actuator_psi(0) * kPaPerPsi + atm) * (start - volume[0]);
    start_volume_error = std::max(start_volume_error, std::abs(at_start) / held);
  }
  EXPECT_GT(start_volume_error, 5e-4);
}

TEST(SoftarmPneumatics, TheManifoldStartsWhereThePumpAndTheReliefBalance) {
  PneumaticsSpec p = arm("80-65-50").pneumatics;
  const double crack = p.relief_crack_psi, width = p.relief_full_psi - crack;
  // A pump stronger than the relief: the manifold sits where their flows meet, above the crack.
  p.pump_stall_psi = 15.0;
  const double g = (1.0 + crack / width) / (1.0 / 15.0 + 1.0 / width);
  EXPECT_NEAR(Pneumatics(p, 2).manifold_psi(), g, 1e-9);
  EXPECT_GT(g, crack);
  // A pump that stalls below the crack: the relief stays shut and the manifold at the stall.
  p.pump_stall_psi = 10.0;
  EXPECT_NEAR(Pneumatics(p, 2).manifold_psi(), 10.0, 1e-9);
  p.pump_stall_psi = 0.1;
  EXPECT_NEAR(Pneumatics(p, 2).manifold_psi(), 0.1, 1e-9);
}

TEST(SoftarmPneumatics, ARegulatedPortHoldsItsPressureAndFillsTheBladderThroughTheTube) {
  const ArmSpec spec = arm("80-65-50");
  Pneumatics pn(spec.pneumatics, 2);
  const std::vector<double> volume = {20e-6, 20e-6};
  const std::vector<double> rate = {0.0, 0.0};
  // Actuator 0 regulated at 8 psi with its valve venting; actuator 1 inflates through its valve.
  const std::vector<ValveCommand> v = {ValveCommand::kVent, ValveCommand::kInflate};
  pn.regulate(0, 8.0);
  EXPECT_TRUE(pn.regulated(0));
  EXPECT_FALSE(pn.regulated(1));
  double previous = pn.actuator_psi(0);
  for (int i = 0; i < 3000; ++i) {
    pn.step(1e-3, 4, v, volume, rate);
    ASSERT_DOUBLE_EQ(pn.accumulator_psi(0), 8.0);
    ASSERT_GE(pn.actuator_psi(0), previous);  // the bladder fills without overshoot
    ASSERT_LE(pn.actuator_psi(0), 8.0);
    previous = pn.actuator_psi(0);
  }
  EXPECT_NEAR(pn.actuator_psi(0), 8.0, 1e-3);
  EXPECT_GT(pn.actuator_psi(1), 11.0);  // the other actuator's valve still works
  // Released, the valve vents the line again.
  pn.regulate(0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(pn.regulated(0));
  for (int i = 0; i < 3000; ++i) pn.step(1e-3, 4, v, volume, rate);
  EXPECT_LT(pn.actuator_psi(0), 0.1);
  // fill sets the bladder at once; pressures outside the relief's range are refused.
  pn.regulate(1, 3.0, true);
  EXPECT_DOUBLE_EQ(pn.actuator_psi(1), 3.0);
  EXPECT_THROW(pn.regulate(1, -0.1), std::invalid_argument);
  EXPECT_THROW(pn.regulate(1, 12.5), std::invalid_argument);
  EXPECT_THROW(pn.regulate(2, 1.0), std::invalid_argument);
}

TEST(SoftarmPressureSensor, QuantisedFourteenBitReadings) {
  const ArmSpec spec = arm("80-65-50");
  const PressureSensor sensor(spec.pressure_sensor, 0.0);
  const double lsb = 15.0 / (0.8 * 16384.0);
  for (const double p : {0.0, 3.3, 7.77, 11.9}) {
    const double r = sensor.read(p, nullptr);
    EXPECT_NEAR(r, p, 0.5 * lsb + 1e-12);
    const double counts = r / lsb + 0.1 * 16384.0;  // the data sheet's 10 % offset
    EXPECT_NEAR(counts, std::round(counts), 1e-6);
  }
  RandomStream noise(3);
  double sum_sq = 0.0;
  for (int i = 0; i < 2000; ++i) sum_sq += std::pow(sensor.read(6.0, &noise) - 6.0, 2);
  EXPECT_NEAR(std::sqrt(sum_sq / 2000), 2.0 * lsb, 0.5 * lsb);  // 2 counts of noise
}

// The bytes of everything a sample holds.
std::string bytes(const ArmSample& s) {
  std::string b;
  const auto add = [&b](const void* p, std::size_t n) { b.append(static_cast<const char*>(p), n); };
  add(&s.stamp_s, sizeof(double));
  b += s.configuration;
  add(s.command_psi.data(), s.command_psi.size() * sizeof(double));
  add(s.pressure_psi.data(), s.pressure_psi.size() * sizeof(double));
  add(s.curvature_per_m.data(), s.curvature_per_m.size() * sizeof(double));
  for (const auto& m : s.markers_m) add(m.data(), 3 * sizeof(double));
  for (const bool v : s.marker_visible) b += v ? '1' : '0';
  return b;
}

std::string run(std::uint64_t seed) {
  ArmSimOptions o;
  o.links_per_segment = 5;
  ArmSimulator sim(arm("80-65-50"), o, RandomStream(seed));
  std::vector<ValveCommand> v(6, ValveCommand::kVent);
  v[0] = ValveCommand::kInflate;
  v[4] = ValveCommand::kInflate;
  sim.set_valves(v);
  std::string all;
  for (int i = 0; i < 60; ++i) {
    sim.advance(1.0 / 120.0);
    all += bytes(sim.sample());
  }
  return all;
}

TEST(SoftarmSimulator, SameSeedSameBytesOtherSeedOtherBytes) {
  const std::string a = run(42);
  const std::string b = run(42);
  const std::string c = run(43);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size()), 0);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size()), 0);
}

// The damping as armature (one factorisation a step) against MuJoCo's own implicit damping (two):
// the whole state, with friction, noise and the 10-link arm, equal bit for bit over 2 s, with
// fixed and with spatial tendons.
TEST(SoftarmSimulator, DampingInTheMassMatrixIsMujocosImplicitStepBitForBit) {
  for (const bool spatial : {false, true}) {
    std::string state[2];
    for (int variant = 0; variant < 2; ++variant) {
      ArmSimOptions o;
      o.spatial_tendons = spatial;
      o.damping_in_mass_matrix = variant == 0;
      ArmSimulator sim(arm("80-65-35"), o, RandomStream(5));
      std::vector<ValveCommand> v(6, ValveCommand::kVent);
      for (int phase = 0; phase < 8; ++phase) {
        v[0] = phase % 2 == 0 ? ValveCommand::kInflate : ValveCommand::kHold;
        v[3] = phase < 4 ? ValveCommand::kInflate : ValveCommand::kVent;
        v[4] = phase % 3 == 0 ? ValveCommand::kInflate : ValveCommand::kVent;
        sim.set_valves(v);
        sim.advance(0.25);
        state[variant] += bytes(sim.sample());
        for (const auto& p : sim.centre_line_m()) {
          state[variant].append(reinterpret_cast<const char*>(p.data()), 3 * sizeof(double));
        }
        const std::vector<double> e = sim.true_strain();
        state[variant].append(reinterpret_cast<const char*>(e.data()), e.size() * sizeof(double));
      }
      EXPECT_GT(std::abs(sim.true_curvature_per_m()[0]), 1.0) << spatial;  // it moved
    }
    ASSERT_EQ(state[0].size(), state[1].size());
    EXPECT_EQ(std::memcmp(state[0].data(), state[1].data(), state[0].size()), 0) << spatial;
  }
}

TEST(SoftarmSimulator, MocapCurvatureFollowsTheTrueCurvature) {
  ArmSimOptions o;  // noise and dropouts on
  ArmSimulator sim(arm("80-50-35"), o, RandomStream(8));
  std::vector<ValveCommand> v(6, ValveCommand::kVent);
  v[0] = ValveCommand::kInflate;
  v[4] = ValveCommand::kInflate;
  sim.set_valves(v);
  double worst = 0.0;
  for (int i = 0; i < 240; ++i) {
    sim.advance(1.0 / 120.0);
    if (i < 120) continue;  // the arm is moving fast in the first second
    const std::vector<double> truth = sim.true_curvature_per_m();
    const ArmSample s = sim.sample();
    for (std::size_t k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(s.curvature_per_m[k] - truth[k]));
    }
  }
  EXPECT_LT(worst, 0.15);
  const std::vector<double> truth = sim.true_curvature_per_m();
  EXPECT_GT(truth[2], 5.0);  // the tip bends a lot, and the fit keeps up
}

TEST(SoftarmSimulator, EverySampleAt120HzReadsItsOwnMocapFrame) {
  // The clock of a sensor ticks on the step that advance() stops on: 120 Hz at 1 kHz after 8, 9
  // and 8 steps, 120 ticks a second.
  SensorClock clock(120.0, 1e-3);
  std::vector<long long> ticks;
  for (long long step = 1; step <= 1000; ++step) {
    if (clock.ticks_at(step)) ticks.push_back(step);
  }
  ASSERT_EQ(ticks.size(), 120u);
  EXPECT_EQ(std::vector<long long>(ticks.begin(), ticks.begin() + 6),
            (std::vector<long long>{8, 17, 25, 33, 42, 50}));
  SensorClock every(1000.0, 1e-3);
  for (long long step = 1; step <= 50; ++step) EXPECT_TRUE(every.ticks_at(step)) << step;
  // So no sample of a moving arm at the mocap's rate repeats the frame before it.
  ArmSimOptions o;
  o.links_per_segment = 3;
  ArmSimulator sim(arm("80-65-50"), o, RandomStream(3));
  std::vector<ValveCommand> v(6, ValveCommand::kVent);
  v[0] = ValveCommand::kInflate;
  sim.set_valves(v);
  ArmSample previous = sim.sample();
  int repeated = 0;
  for (int i = 0; i < 120; ++i) {
    sim.advance(1.0 / 120.0);
    const ArmSample s = sim.sample();
    bool same = true;
    for (std::size_t m = 0; m < s.markers_m.size(); ++m) {
      if (!s.marker_visible[m] || !previous.marker_visible[m]) continue;
      same = same && s.markers_m[m] == previous.markers_m[m];
    }
    repeated += same ? 1 : 0;
    previous = s;
  }
  EXPECT_EQ(repeated, 0);
}

TEST(SoftarmSimulator, SettleFindsARestingState) {
  ArmSimulator sim(arm("80-65-50"), exact(), RandomStream(1));
  const std::vector<double> before = sim.true_curvature_per_m();
  sim.advance(0.3);
  const std::vector<double> after = sim.true_curvature_per_m();
  for (std::size_t s = 0; s < 3; ++s) EXPECT_NEAR(after[s], before[s], 1e-5);
}

// An arm far too soft for its weight (E = 5 and 3 kPa, 75 and 125 times softer than ours) hangs
// down from its base; Newton's method from the straight arm finds no rest, the continuation in the
// weight does, and the state found is at rest.
TEST(SoftarmSimulator, AnArmTooSoftForItsWeightSettlesHangingDown) {
  for (const double modulus_pa : {5e3, 3e3}) {
    ArmSpec spec = arm("80-65-50");
    spec.actuator.youngs_modulus_pa = modulus_pa;
    ArmSimulator sim(spec, exact(), RandomStream(1));
    const Eigen::Vector3d tip = sim.tip_position_m();
    EXPECT_LT(tip.z(), -0.65) << modulus_pa;  // the arm is 0.72 m long
    const std::vector<double> before = sim.true_curvature_per_m();
    sim.advance(0.2);
    const std::vector<double> after = sim.true_curvature_per_m();
    for (std::size_t s = 0; s < 3; ++s) EXPECT_NEAR(after[s], before[s], 1e-4) << modulus_pa;
  }
}

// Tubes soft enough that the bladders' gas is the stiffer spring in the axial balance: exchanging
// the axial strain and the pressures one step late grew any disturbance about threefold a step,
// and an arm of 20 or 28.6 kPa vented at rest swung off it within 0.1 s (its curvature by up to
// 2 1/m in 0.5 s). Solved with the bladders, the arm holds its rest and inflates smoothly.
TEST(SoftarmSimulator, SoftTubesHoldTheirRestWithTheGasInTheAxialBalance) {
  // The shipped tubes stay below a ratio of 1, where the exchange converges.
  ArmSimulator shipped(arm("80-65-50"), exact(), RandomStream(1));
  for (int s = 0; s < 3; ++s) {
    EXPECT_GT(shipped.gas_spring_ratio(s), 0.5);
    EXPECT_LT(shipped.gas_spring_ratio(s), 1.0);
  }
  for (const double modulus_pa : {1e4, 2e4, 28610.0}) {
    ArmSpec spec = arm("80-65-50");
    spec.actuator.youngs_modulus_pa = modulus_pa;
    ArmSimulator sim(spec, exact(), RandomStream(1));
    for (int s = 0; s < 3; ++s) EXPECT_GT(sim.gas_spring_ratio(s), 10.0) << modulus_pa;
    const std::vector<double> rest = sim.true_curvature_per_m();
    sim.advance(1.0);
    for (std::size_t s = 0; s < 3; ++s) {
      EXPECT_NEAR(sim.true_curvature_per_m()[s], rest[s], 1e-6) << modulus_pa;
    }
    for (const double p : sim.true_pressure_psi()) EXPECT_LT(p, 1e-9) << modulus_pa;
    // Inflating the base lifts it. Held, the soft arm swings about its new rest, slowly, and
    // the swing decays.
    std::vector<ValveCommand> valves(6, ValveCommand::kVent);
    valves[0] = ValveCommand::kInflate;
    sim.set_valves(valves);
    sim.advance(1.0);
    valves[0] = ValveCommand::kHold;
    sim.set_valves(valves);
    double swing[2] = {0.0, 0.0};
    for (int window = 0; window < 2; ++window) {
      double lo = 1e9;
      double hi = -1e9;
      for (int i = 0; i < 200; ++i) {
        sim.advance(0.01);
        const std::vector<double> k = sim.true_curvature_per_m();
        for (const double x : k) ASSERT_TRUE(std::isfinite(x) && std::abs(x) < 10.0) << modulus_pa;
        EXPECT_GT(k[0], rest[0] + 4.0) << modulus_pa;
        lo = std::min(lo, k[0]);
        hi = std::max(hi, k[0]);
        for (const double p : sim.true_pressure_psi()) {
          EXPECT_GE(p, 0.0);
          EXPECT_LE(p, 12.0);
        }
      }
      swing[window] = hi - lo;
    }
    EXPECT_LT(swing[1], 0.9 * swing[0]) << modulus_pa;
    EXPECT_GT(sim.true_pressure_psi()[0], 0.5) << modulus_pa;
  }
}

// Links shorter than the actuator tubes are thick (a 10 mm segment of 10 links, or a 106 mm tube
// on the 24 mm links) still make a physical inertia that MuJoCo accepts.
TEST(SoftarmSimulator, LinksShorterThanTheTubeIsThickBuild) {
  ArmSpec short_segment = arm("80-65-50");
  short_segment.segments[0].length_m = 0.01;
  ArmSpec thick_tube = arm("80-65-50");
  thick_tube.actuator.wall_thickness_m = 0.05;
  for (const ArmSpec& spec : {short_segment, thick_tube}) {
    ArmSimulator sim(spec, exact(), RandomStream(1));
    sim.advance(0.05);
    for (const double k : sim.true_curvature_per_m()) EXPECT_TRUE(std::isfinite(k));
  }
}

TEST(SoftarmSimulator, AdvanceKeepsTimeOnTheStepGridAndChecksSizes) {
  ArmSimOptions o;
  o.links_per_segment = 3;
  ArmSimulator sim(arm("80-65-50"), o, RandomStream(1));
  for (int i = 0; i < 120; ++i) sim.advance(1.0 / 120.0);
  EXPECT_NEAR(sim.time_s(), 1.0, 1e-12);
  EXPECT_THROW(sim.set_valves(std::vector<ValveCommand>(5)), std::invalid_argument);
  EXPECT_THROW(sim.set_command_psi(std::vector<double>(7)), std::invalid_argument);
  EXPECT_THROW(sim.advance(-1.0), std::invalid_argument);
  EXPECT_THROW(sim.set_pump_speed(1.5), std::invalid_argument);
  o.links_per_segment = 1;
  EXPECT_THROW(ArmSimulator(arm("80-65-50"), o, RandomStream(1)), std::invalid_argument);
}

TEST(SoftarmSimulator, ManufacturingVariationIsPerSegmentType) {
  // The lab's 80 mm segment is the same object in every configuration.
  const RandomStream lab(77);
  const ArmInstance a = draw_instance(arm("80-65-50"), 10, lab);
  const ArmInstance b = draw_instance(arm("80-50-35"), 10, lab);
  EXPECT_EQ(a.stiffness_factor[0], b.stiffness_factor[0]);
  EXPECT_EQ(a.area_factor[0], b.area_factor[0]);
  EXPECT_EQ(a.friction_factor[3], b.friction_factor[3]);
  EXPECT_NE(a.stiffness_factor[1], b.stiffness_factor[1]);
  EXPECT_NE(a.stiffness_factor[0], 1.0);
}

}  // namespace
}  // namespace sb::sim
