// The actuator curves and the quasistatic segment model on synthetic characterisation tables.
//
// Laws (tests/estimators/softarm_tables.hpp): a = 0.195 N/psi, k = 9 N, length 0.24 m;
//   linear      F_P(e, P) = a P - k e
//   stiffening  F_P(e, P) = a P - k (e + 2 e^3)
// and F_E(e) = F_P(e, 0). For the linear law the model has a closed form: with the free strain
// x_f = a P / k, the moment balance x F_P(x) + y F_E(y) = 0 gives y^2 = x (x_f - x) and the energy
// balance (x_f - x)^2 = x^2 + y^2, so x = r x_f with r = (3 - sqrt 5) / 2, y = -x_f sqrt(sqrt 5 -
// 2) and kappa t = x - y = 0.867834 x_f.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "estimators/softarm/actuator_curves.hpp"
#include "estimators/softarm/bracketed_root.hpp"
#include "estimators/softarm/pchip.hpp"
#include "estimators/softarm/quasistatic.hpp"
#include "tests/estimators/softarm_tables.hpp"

namespace {

using sb::est::softarm::ActuatorCurves;
using sb::est::softarm::QuasistaticModel;
using sb::est::softarm::SegmentEquilibrium;
using sb::test::kActuatorLengthM;
using sb::test::kPushPerPsi;
using sb::test::kStiffnessN;

const double kWidthsM[4] = {0.080, 0.065, 0.050, 0.035};
const double kRatio = (3.0 - std::sqrt(5.0)) / 2.0;
const double kCompression = std::sqrt(std::sqrt(5.0) - 2.0);

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const sb::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an sb::InputError";
  return {};
}

QuasistaticModel linear_model() {
  return QuasistaticModel(ActuatorCurves(sb::test::tabulate(sb::test::linear_force_n)));
}

QuasistaticModel stiffening_model() {
  return QuasistaticModel(ActuatorCurves(sb::test::tabulate(sb::test::stiffening_force_n)));
}

TEST(SoftarmCurves, ReproduceTheStiffeningLawBetweenTheNodes) {
  const ActuatorCurves c(sb::test::tabulate(sb::test::stiffening_force_n));
  double force_err = 0.0, work_err = 0.0, energy_err = 0.0;
  for (double p = 0.0; p <= 12.0; p += 0.37) {
    for (double e = -0.55; e <= 0.55; e += 0.013) {
      force_err =
          std::max(force_err, std::abs(c.force_n(e, p) - sb::test::stiffening_force_n(e, p)));
      // W_P = L (a P e - k (e^2 / 2 + e^4 / 2)), U = L k (e^2 / 2 + e^4 / 2).
      const double elastic = kStiffnessN * (0.5 * e * e + 0.5 * e * e * e * e);
      work_err = std::max(
          work_err, std::abs(c.work_j(p, e) - kActuatorLengthM * (kPushPerPsi * p * e - elastic)));
      energy_err =
          std::max(energy_err, std::abs(c.strain_energy_j(e) - kActuatorLengthM * elastic));
    }
  }
  // Measured: 1.4e-5 N (forces up to 6 N), 1.1e-7 J and 1.1e-7 J (energies up to 0.2 J).
  EXPECT_LT(force_err, 5e-5);
  EXPECT_LT(work_err, 5e-7);
  EXPECT_LT(energy_err, 5e-7);
  EXPECT_EQ(c.tare_n(), 0.0);
  EXPECT_EQ(c.passive_force_n(0.0), 0.0);
  EXPECT_EQ(c.strain_energy_j(0.0), 0.0);
  EXPECT_EQ(c.free_strain(0.0), 0.0);
  // Free strain at 12 psi: the root of k (e + 2 e^3) = 12 a.
  double e = 0.2;
  for (int i = 0; i < 50; ++i) {
    e -= (kStiffnessN * (e + 2 * e * e * e) - 12 * kPushPerPsi) / (kStiffnessN * (1 + 6 * e * e));
  }
  EXPECT_NEAR(c.free_strain(12.0), e, 1e-5);
  std::printf("curves: max error force %.3g N, work %.3g J, energy %.3g J; free strain %.6f\n",
              force_err, work_err, energy_err, c.free_strain(12.0));
}

TEST(SoftarmCurves, PchipStaysMonotoneAndIntegratesItsPiecesExactly) {
  // Falling data with a sharp knee (a plain cubic spline overshoots here).
  const std::vector<double> x = {-0.6, -0.3, -0.1, 0.0, 0.05, 0.1, 0.4, 0.6};
  const std::vector<double> y = {9.0, 8.9, 8.8, 2.0, 1.9, 1.8, 1.7, -3.0};
  const sb::est::softarm::Pchip f(x, y);
  double prev = f.value(-1.0);
  for (double e = -1.0; e <= 1.0; e += 1e-4) {
    const double v = f.value(e);
    ASSERT_LE(v, prev + 1e-15) << e;
    prev = v;
  }
  EXPECT_EQ(f.value(0.05), 1.9);
  // Against a fine midpoint sum (error O(h^2) = 1e-10 here), inside and beyond the table.
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{
           {-0.55, 0.33}, {0.01, 0.02}, {-0.9, 0.8}, {0.45, -0.2}}) {
    double sum = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) sum += f.value(a + (b - a) * (i + 0.5) / n);
    EXPECT_NEAR(f.integral(a, b), sum * (b - a) / n, 1e-9) << a << " " << b;
  }
  // A short span near zero keeps its relative precision: the integral of about -9 e over [0, d].
  const sb::est::softarm::Pchip line({-0.6, 0.0, 0.6}, {5.4, 0.0, -5.4});
  EXPECT_NEAR(line.integral(0.0, 1e-9), -4.5e-18, 1e-30);
}

TEST(SoftarmCurves, LinearLawIsExactAndTheTareRemovesAnOffset) {
  // A load-cell offset of 0.05 N on every entry is removed (0.05 N < 5 % of 7.74 N).
  const ActuatorCurves c(
      sb::test::tabulate([](double e, double p) { return sb::test::linear_force_n(e, p) + 0.05; }));
  EXPECT_NEAR(c.tare_n(), 0.05, 1e-15);
  for (double p : {0.0, 0.5, 3.3, 7.0, 12.0}) {
    for (double e : {-0.9, -0.31, 0.0, 0.123, 0.7}) {  // also beyond the grid: linear continuation
      EXPECT_NEAR(c.force_n(e, p), sb::test::linear_force_n(e, p), 1e-12) << p << " " << e;
      EXPECT_NEAR(c.work_j(p, e),
                  kActuatorLengthM * (kPushPerPsi * p * e - 0.5 * kStiffnessN * e * e), 1e-13);
    }
    EXPECT_NEAR(c.free_strain(p), kPushPerPsi * p / kStiffnessN, 1e-14);
  }
}

TEST(SoftarmCurves, ForceThatGrowsUnevenlyWithPressureNeverFallsBetweenRows) {
  // Rows at 0, 2, 4 and 12 psi of a push that grows with the cube of the pressure: the Hermite's
  // one-sided slope at 0 psi is negative there, so between 0 and 2 psi it would push less than
  // the passive row (down to -3.6 mN at zero strain). That interval is linear instead; the others
  // stay cubic.
  sb::ActuatorCharacterisation t;
  t.length_m = kActuatorLengthM;
  t.pressure_psi = {0.0, 2.0, 4.0, 12.0};
  for (int j = 0; j <= 60; ++j) t.strain.push_back(-0.6 + 0.02 * j);
  const auto law = [](double e, double p) {
    return kPushPerPsi * p * p * p / 144.0 - kStiffnessN * e;
  };
  t.force_n.resize(4, 61);
  for (Eigen::Index i = 0; i < 4; ++i) {
    for (Eigen::Index j = 0; j < 61; ++j) {
      t.force_n(i, j) =
          law(t.strain[static_cast<std::size_t>(j)], t.pressure_psi[static_cast<std::size_t>(i)]);
    }
  }
  const ActuatorCurves c(t);
  EXPECT_TRUE(c.linear_between_rows(0));
  EXPECT_FALSE(c.linear_between_rows(2));
  for (double e : {-0.9, -0.3, 0.0, 0.25, 0.8}) {
    double previous = c.force_n(e, 0.0);
    for (double p = 0.05; p <= 12.0; p += 0.05) {
      const double f = c.force_n(e, p);
      EXPECT_GE(f, previous - 1e-12) << e << " " << p;
      previous = f;
    }
  }
  EXPECT_GT(c.force_n(0.0, 0.5), 0.0);
  EXPECT_GT(c.free_strain(0.5), 0.0);
  // The work is still the integral of the interpolated force, on both kinds of interval.
  for (double p : {0.7, 3.1, 9.0}) {
    double sum = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) sum += c.force_n(0.3 * (i + 0.5) / n, p);
    EXPECT_NEAR(c.work_j(p, 0.3), kActuatorLengthM * sum * 0.3 / n, 1e-9) << p;
  }
  // So the quasistatic model's curvature grows with pressure, and its inverse with curvature.
  const QuasistaticModel m(c);
  double kappa = 0.0;
  for (double p = 0.1; p <= 12.0; p += 0.1) {
    const double next = m.curvature_per_m(p, 0.080);
    EXPECT_GT(next, kappa) << p;
    kappa = next;
  }
  double psi = 0.0;
  for (double k = 0.05; k < m.max_curvature_per_m(0.080); k += 0.05) {
    const double next = m.pressure_psi(k, 0.080);
    EXPECT_GT(next, psi) << k;
    psi = next;
  }
  // A law linear in pressure keeps the cubic everywhere (and is reproduced exactly, above).
  const ActuatorCurves line(sb::test::tabulate(sb::test::linear_force_n));
  for (std::size_t k = 0; k < 12; ++k) EXPECT_FALSE(line.linear_between_rows(k)) << k;
}

TEST(SoftarmCurves, InvalidTablesAreRejectedWithTheEntry) {
  const auto good = [] { return sb::test::tabulate(sb::test::linear_force_n); };
  auto t = good();
  t.pressure_psi[5] = t.pressure_psi[4];
  EXPECT_NE(error_of([&] { ActuatorCurves c(t); })
                .find("actuator characterisation: pressure_psi[5] = 4 psi is not above "
                      "pressure_psi[4] = 4 psi; expected strictly ascending values"),
            std::string::npos);
  t = good();
  t.pressure_psi[0] = 0.5;
  EXPECT_NE(error_of([&] { ActuatorCurves c(t); }).find("pressure_psi[0] = 0.5 psi; expected 0"),
            std::string::npos);
  t = good();
  t.force_n.conservativeResize(t.force_n.rows(), t.force_n.cols() - 1);
  EXPECT_NE(error_of([&] { ActuatorCurves c(t); }).find("force_n is 13 x 60; expected 13 x 61"),
            std::string::npos);
  t = good();
  t.force_n(3, 7) = std::nan("");
  EXPECT_NE(error_of([&] { ActuatorCurves c(t); }).find("force_n(3, 7) at 3 psi"),
            std::string::npos);
  t = good();
  t.force_n(2, 10) = t.force_n(2, 9);
  EXPECT_NE(
      error_of([&] { ActuatorCurves c(t); }).find("expected each row to fall strictly with strain"),
      std::string::npos);
  t = good();
  t.force_n(6, 0) = t.force_n(5, 0) - 0.01;
  EXPECT_NE(error_of([&] {
              ActuatorCurves c(t);
            }).find("expected the force to grow (or stay) with pressure"),
            std::string::npos);
  t = good();
  t.force_n.array() += 1.0;
  EXPECT_NE(error_of([&] {
              ActuatorCurves c(t);
            }).find("the passive force at zero strain is 1 N, over 5 %"),
            std::string::npos);
  t = good();
  for (double& s : t.strain) s += 0.7;
  EXPECT_NE(error_of([&] { ActuatorCurves c(t); }).find("do not include 0 (rest length)"),
            std::string::npos);
  t = good();
  t.length_m = 0.0;
  EXPECT_NE(error_of([&] { ActuatorCurves c(t); }).find("length_m 0 is not a positive length"),
            std::string::npos);
  const ActuatorCurves c(good());
  EXPECT_NE(error_of([&] {
              c.force_n(0.1, 12.5);
            }).find("pressure 12.5 psi is outside the characterised 0 .. 12 psi"),
            std::string::npos);
}

TEST(SoftarmQuasistatic, LinearLawMatchesTheClosedForm) {
  const QuasistaticModel q = linear_model();
  double worst = 0.0;
  for (double p : {0.25, 1.0, 4.5, 9.0, 12.0}) {
    const double x_free = kPushPerPsi * p / kStiffnessN;
    for (double t : kWidthsM) {
      const SegmentEquilibrium e = q.solve(p, t);
      const double kappa = x_free * (kRatio + kCompression) / t;
      worst = std::max(worst, std::abs(e.curvature_per_m - kappa) / kappa);
      EXPECT_NEAR(e.pressurised_strain, kRatio * x_free, 1e-12);
      EXPECT_NEAR(e.passive_strain, -kCompression * x_free, 1e-12);
      EXPECT_NEAR(e.neutral_axis_m, t * kRatio / (kRatio + kCompression), 1e-12);
      EXPECT_NEAR(e.free_strain, x_free, 1e-14);
      EXPECT_FALSE(e.extrapolated);
    }
  }
  EXPECT_LT(worst, 1e-11);
  std::printf("linear law: max relative curvature error against the closed form %.3g\n", worst);
}

TEST(SoftarmQuasistatic, SolutionSatisfiesMomentAndEnergyBalances) {
  const QuasistaticModel q = stiffening_model();
  const ActuatorCurves& c = q.curves();
  double moment = 0.0, energy = 0.0;
  for (double p = 0.5; p <= 12.0; p += 0.5) {
    for (double t : kWidthsM) {
      const SegmentEquilibrium e = q.solve(p, t);
      const double h = e.neutral_axis_m, k = e.curvature_per_m;
      ASSERT_GT(k, 0.0);
      ASSERT_GT(h, 0.0);
      ASSERT_LT(h, t);
      // Kinematics (ours): eps_P = h kappa, eps_E = -(t - h) kappa.
      EXPECT_NEAR(e.pressurised_strain, h * k, 1e-14);
      EXPECT_NEAR(e.passive_strain, -(t - h) * k, 1e-14);
      // F_P h - F_E (t - h) = 0 and W_P(P, eps_P) - U_P - U_E = 0, W_P from the free strain.
      moment = std::max(moment, std::abs(c.force_n(e.pressurised_strain, p) * h -
                                         c.passive_force_n(e.passive_strain) * (t - h)));
      const double w = c.work_j(p, e.free_strain) - c.work_j(p, e.pressurised_strain);
      energy = std::max(energy, std::abs(w - c.strain_energy_j(e.pressurised_strain) -
                                         c.strain_energy_j(e.passive_strain)));
    }
  }
  // Measured: 3.5e-17 N m and 3.5e-18 J (forces of a few newtons, energies of 0.01 J).
  EXPECT_LT(moment, 1e-14);
  EXPECT_LT(energy, 1e-14);
  std::printf("balances: max moment residual %.3g N m, energy residual %.3g J\n", moment, energy);
}

TEST(SoftarmQuasistatic, ForwardAndInverseAgreeAndPressureRisesWithCurvature) {
  const QuasistaticModel q = stiffening_model();
  double worst_k = 0.0, worst_p = 0.0;
  for (double t : kWidthsM) {
    const double k_max = q.max_curvature_per_m(t);
    double last = -1.0;
    for (int i = 0; i <= 40; ++i) {
      const double kappa = k_max * i / 40.0;
      const double p = q.pressure_psi(kappa, t);
      EXPECT_GT(p, last) << "P(kappa) must rise: t " << t << " kappa " << kappa;
      last = p;
      worst_k = std::max(worst_k, std::abs(q.curvature_per_m(p, t) - kappa));
      // The opposite actuator by symmetry: the same pressure for -kappa.
      EXPECT_EQ(q.pressure_psi(-kappa, t), p);
    }
    for (double p = 0.0; p <= 12.0; p += 0.75) {
      worst_p = std::max(worst_p, std::abs(q.pressure_psi(q.curvature_per_m(p, t), t) - p));
    }
  }
  EXPECT_LT(worst_k, 1e-6);
  EXPECT_LT(worst_p, 1e-6);
  std::printf("forward/inverse: max |kappa error| %.3g 1/m, max |pressure error| %.3g psi\n",
              worst_k, worst_p);
}

// kappa t of the stiffening law solved from the analytic forces and energies (no table, no
// interpolation) by nested bisection: the ground truth for the table-based model.
double stiffening_bending_strain(double p) {
  const double a = kPushPerPsi, k = kStiffnessN, len = kActuatorLengthM;
  const auto force = [&](double e, double pp) { return a * pp - k * (e + 2 * e * e * e); };
  const auto energy = [&](double e) { return len * k * (0.5 * e * e + 0.5 * e * e * e * e); };
  const auto work = [&](double e) { return len * a * p * e - energy(e); };
  const auto bisect = [](const std::function<double(double)>& f, double lo, double hi) {
    const bool rising = f(hi) > f(lo);
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      ((f(mid) > 0.0) == rising ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double x_free = bisect([&](double e) { return force(e, p); }, 0.0, 2.0);
  const auto passive_energy = [&](double x) { return work(x_free) - work(x) - energy(x); };
  const double x_star = bisect(passive_energy, 0.0, x_free);
  const auto y_of = [&](double x) {
    const double target = passive_energy(x);
    return target <= 0.0 ? 0.0 : bisect([&](double y) { return energy(y) - target; }, -2.0, 0.0);
  };
  const double x = bisect(
      [&](double xx) {
        const double y = y_of(xx);
        return xx * force(xx, p) + y * force(y, 0.0);
      },
      0.0, x_star);
  return x - y_of(x);
}

TEST(SoftarmQuasistatic, ZeroPressureIsStraightAndReachShrinksWithWidth) {
  const QuasistaticModel q = stiffening_model();
  for (double t : kWidthsM) {
    const SegmentEquilibrium e = q.solve(0.0, t);
    EXPECT_EQ(e.curvature_per_m, 0.0);
    EXPECT_EQ(e.pressurised_strain, 0.0);
    EXPECT_EQ(e.passive_strain, 0.0);
    EXPECT_EQ(q.pressure_psi(0.0, t), 0.0);
  }
  // Reach at 12 psi: kappa t is the same for every width; the table-based model agrees with the
  // table-free solve of the law to the interpolation error (measured 8e-7 relative).
  const double truth = stiffening_bending_strain(12.0);
  double reach[4];
  for (int i = 0; i < 4; ++i) {
    reach[i] = q.max_curvature_per_m(kWidthsM[i]);
    EXPECT_NEAR(reach[i] * kWidthsM[i], reach[0] * kWidthsM[0], 1e-15);
    EXPECT_EQ(q.curvature_per_m(12.0, kWidthsM[i]), reach[i]);
    EXPECT_NEAR(reach[i], truth / kWidthsM[i], 1e-5 * reach[i]);
  }
  EXPECT_NEAR(reach[0], 2.7011, 1e-4);  // 80 mm
  EXPECT_NEAR(reach[1], 3.3244, 1e-4);  // 65 mm
  EXPECT_NEAR(reach[2], 4.3217, 1e-4);  // 50 mm
  EXPECT_NEAR(reach[3], 6.1739, 1e-4);  // 35 mm
  double worst = 0.0;
  for (double p = 1.0; p <= 12.0; p += 1.0) {
    const double model = q.curvature_per_m(p, 0.05) * 0.05;
    worst = std::max(worst, std::abs(model - stiffening_bending_strain(p)) / model);
  }
  // Measured: 3.5e-5 (the largest at low pressure, where the strains span few table nodes).
  EXPECT_LT(worst, 1e-4);
  std::printf(
      "reach at 12 psi (1/m): 80 mm %.4f, 65 mm %.4f, 50 mm %.4f, 35 mm %.4f; "
      "kappa t %.7f (table-free %.7f, relative %.2g); max relative deviation 1..12 psi "
      "%.3g\n",
      reach[0], reach[1], reach[2], reach[3], reach[0] * kWidthsM[0], truth,
      std::abs(reach[0] * kWidthsM[0] - truth) / truth, worst);
  // The linear law's closed form: 0.867834 * 0.26 / t.
  const QuasistaticModel lin = linear_model();
  for (double t : kWidthsM) {
    EXPECT_NEAR(lin.max_curvature_per_m(t),
                (kRatio + kCompression) * 12 * kPushPerPsi / kStiffnessN / t, 1e-11);
  }
}

TEST(SoftarmQuasistatic, TinyPressuresAndCurvaturesStayAccurate) {
  // Near 0 psi the energies are of order P^2: the integrals must not lose them to cancellation.
  // kappa is proportional to P there, so kappa / P is constant.
  const QuasistaticModel q = stiffening_model();
  const double slope = q.curvature_per_m(1e-3, 0.05) / 1e-3;
  double worst_ratio = 0.0, worst_back = 0.0;
  for (double p : {1e-12, 1e-10, 1e-8, 1e-6, 1e-4}) {
    const double k = q.curvature_per_m(p, 0.05);
    worst_ratio = std::max(worst_ratio, std::abs(k / p - slope) / slope);
    worst_back = std::max(worst_back, std::abs(q.pressure_psi(k, 0.05) - p) / p);
  }
  // Measured: 6.8e-5 (at 1e-12 psi, strains of 1e-14) and 5.8e-9.
  EXPECT_LT(worst_ratio, 1e-4);
  EXPECT_LT(worst_back, 1e-6);
  std::printf("tiny pressures: kappa / P constant to %.2g, inverse round trip to %.2g\n",
              worst_ratio, worst_back);
}

TEST(SoftarmQuasistatic, UnreachableCurvatureIsClampedToTheMaximumPressure) {
  const QuasistaticModel q = stiffening_model();
  const double t = 0.05;
  const double k_max = q.max_curvature_per_m(t);
  EXPECT_EQ(q.pressure_psi(k_max * 1.5, t), 12.0);
  EXPECT_EQ(q.pressure_psi(-k_max * 3.0, t), 12.0);
  EXPECT_LT(q.pressure_psi(k_max * 0.999, t), 12.0);
  EXPECT_EQ(sb::est::softarm::pressurised_actuator(1, 2.0), 2);
  EXPECT_EQ(sb::est::softarm::pressurised_actuator(1, -2.0), 3);
  EXPECT_EQ(sb::est::softarm::pressurised_actuator(2, 0.0), 4);
}

TEST(SoftarmQuasistatic, BeyondTheStrainGridTheRowsContinueLinearlyAndSaySo) {
  // The linear law on a grid of strains -0.05 .. 0.05 only: the 12 psi equilibrium needs
  // eps_P = 0.099 and eps_E = -0.126, outside it, yet linear continuation is exact for this law.
  const QuasistaticModel q(
      ActuatorCurves(sb::test::tabulate(sb::test::linear_force_n, -0.05, 0.05, 0.01)));
  const SegmentEquilibrium e = q.solve(12.0, 0.05);
  EXPECT_TRUE(e.extrapolated);
  const double x_free = 12 * kPushPerPsi / kStiffnessN;
  EXPECT_NEAR(e.curvature_per_m, x_free * (kRatio + kCompression) / 0.05, 1e-10);
  EXPECT_FALSE(q.solve(1.0, 0.05).extrapolated);
}

TEST(SoftarmQuasistatic, InvalidArgumentsNameTheValue) {
  const QuasistaticModel q = linear_model();
  EXPECT_NE(error_of([&] {
              q.solve(12.5, 0.05);
            }).find("pressure 12.5 psi is outside the model's 0 .. 12 psi"),
            std::string::npos);
  EXPECT_NE(error_of([&] { q.solve(-0.5, 0.05); }).find("pressure -0.5 psi"), std::string::npos);
  EXPECT_NE(error_of([&] {
              q.curvature_per_m(3.0, 0.0);
            }).find("segment width 0 m is not a positive width"),
            std::string::npos);
  EXPECT_NE(error_of([&] { q.pressure_psi(std::nan(""), 0.05); }).find("curvature nan 1/m"),
            std::string::npos);
  sb::est::softarm::QuasistaticOptions o;
  o.max_pressure_psi = 15.0;
  EXPECT_NE(error_of([&] {
              QuasistaticModel m(ActuatorCurves(sb::test::tabulate(sb::test::linear_force_n)), o);
            }).find("max_pressure_psi 15 psi is outside the characterised (0, 12] psi"),
            std::string::npos);
}

// The bracketed search under the quasistatic model (Boost.Math's TOMS 748 with our calling
// convention): round-off roots whichever way the bracket is given, a tolerance that is honoured,
// and a same-sign bracket refused, or answered by its nearer end where round-off may have spoilt
// it.
TEST(SoftarmBracketedRoot, FindsTheRootToRoundOffInEitherOrderAndRefusesASameSignBracket) {
  using sb::est::softarm::bracketed_root;
  using sb::est::softarm::BracketOptions;
  using sb::est::softarm::root_or_closest_end;
  int calls = 0;
  const auto f = [&](double x) {
    ++calls;
    return std::exp(x) - 2.0;
  };
  const double ln2 = std::log(2.0);
  const double up = bracketed_root(f, 0.0, 3.0, f(0.0), f(3.0));
  const double down = bracketed_root(f, 3.0, 0.0, f(3.0), f(0.0));
  EXPECT_LE(std::abs(up - ln2), 2.0 * std::numeric_limits<double>::epsilon());
  EXPECT_LE(std::abs(down - ln2), 2.0 * std::numeric_limits<double>::epsilon());
  // The fifth power of x - 0.37: flat at its root, the hard case for interpolation, still found
  // to round-off within the default 200 evaluations.
  const auto flat = [](double x) { return std::pow(x - 0.37, 5); };
  EXPECT_NEAR(bracketed_root(flat, 0.0, 1.0, flat(0.0), flat(1.0)), 0.37, 1e-15);
  // A tolerance of 1e-3 stops the search far sooner than round-off.
  calls = 0;
  const double coarse = bracketed_root(f, 0.0, 3.0, f(0.0), f(3.0), BracketOptions{1e-3, 200});
  const int coarse_calls = calls;
  calls = 0;
  bracketed_root(f, 0.0, 3.0, f(0.0), f(3.0));
  EXPECT_NEAR(coarse, ln2, 1e-3);
  EXPECT_LT(coarse_calls, calls);
  // An end that is a root is returned as it is.
  EXPECT_EQ(bracketed_root(f, ln2, 3.0, 0.0, f(3.0)), ln2);
  // The same sign at both ends: the caller's bracket is wrong.
  EXPECT_THROW(bracketed_root(f, 1.0, 3.0, f(1.0), f(3.0)), std::invalid_argument);
  // root_or_closest_end never throws: with no sign change it answers the end with the smaller |f|.
  EXPECT_EQ(root_or_closest_end(f, 1.0, 3.0, f(1.0), f(3.0)), 1.0);
  EXPECT_EQ(root_or_closest_end(f, 3.0, 1.0, f(3.0), f(1.0)), 1.0);
  EXPECT_LE(std::abs(root_or_closest_end(f, 3.0, 0.0, f(3.0), f(0.0)) - ln2),
            2.0 * std::numeric_limits<double>::epsilon());
}

}  // namespace
