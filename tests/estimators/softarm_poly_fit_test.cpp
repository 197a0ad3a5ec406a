// The polynomial-fit baselines on data made from known polynomials.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "core/error.hpp"
#include "core/random/stream.hpp"
#include "estimators/softarm/poly_fit.hpp"

namespace {

using sb::est::softarm::load_state_number;
using sb::est::softarm::PolynomialCurve;
using sb::est::softarm::PolynomialSurface;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const sb::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an sb::InputError";
  return {};
}

// u(kappa) = sum a_k kappa^k: a pressure curve over kappa in [-1, 7] 1/m of a few psi.
const std::vector<double> kTruth = {1.5, 0.8, -0.3, 0.12, 0.02, -0.004, 0.0003};

double truth(double kappa) {
  double u = 0.0;
  for (auto it = kTruth.rbegin(); it != kTruth.rend(); ++it) u = u * kappa + *it;
  return u;
}

// u(s, kappa) with degree 2 in s and total degree 6: s is a load-state number (85 .. 115).
double surface_truth(double s, double kappa) {
  const double z = (s - 100.0) / 15.0;
  return truth(kappa) + z * (0.4 + 0.05 * kappa - 0.002 * std::pow(kappa, 5)) +
         z * z * (0.1 - 0.01 * kappa * kappa);
}

TEST(SoftarmPolyFit, RecoversAKnownSixthOrderPolynomial) {
  sb::RandomStream rng(7);
  std::vector<double> k, u;
  for (int i = 0; i < 50; ++i) {
    k.push_back(-1.0 + 8.0 * i / 49.0 + rng.uniform(-0.02, 0.02));
    u.push_back(truth(k.back()));
  }
  const PolynomialCurve fit = PolynomialCurve::fit(k, u);
  EXPECT_EQ(fit.order(), 6);
  const std::vector<double> raw = fit.raw_coefficients();
  double coeff_err = 0.0, pred_err = 0.0;
  for (std::size_t j = 0; j < kTruth.size(); ++j) {
    coeff_err = std::max(coeff_err, std::abs(raw[j] - kTruth[j]) / std::abs(kTruth[j]));
  }
  for (double x = -1.0; x <= 7.0; x += 0.01)
    pred_err = std::max(pred_err, std::abs(fit(x) - truth(x)));
  // Measured: 2.9e-14 relative and 2.1e-14 psi.
  EXPECT_LT(coeff_err, 1e-8);
  EXPECT_LT(pred_err, 1e-10);
  std::printf("curve fit: max relative coefficient error %.3g, max prediction error %.3g psi\n",
              coeff_err, pred_err);
}

TEST(SoftarmPolyFit, NoisyDataFitsToBelowTheNoise) {
  sb::RandomStream rng(11);
  std::vector<double> k, u;
  for (int i = 0; i < 1000; ++i) {
    k.push_back(rng.uniform(-1.0, 7.0));
    u.push_back(truth(k.back()) + rng.normal(0.0, 0.1));
  }
  const PolynomialCurve fit = PolynomialCurve::fit(k, u);
  double rms = 0.0;
  int n = 0;
  for (double x = -1.0; x <= 7.0; x += 0.01, ++n) rms += std::pow(fit(x) - truth(x), 2);
  rms = std::sqrt(rms / n);
  // 7 coefficients from 1000 samples of sigma 0.1: about 0.1 sqrt(7 / 1000) = 0.008 psi
  // (measured 0.0087).
  EXPECT_LT(rms, 0.02);
  std::printf("noisy curve fit (sigma 0.1 psi, 1000 samples): rms error %.4f psi\n", rms);
}

TEST(SoftarmPolyFit, UnderDeterminedAndInvalidFitsAreRejected) {
  const std::vector<double> six = {0, 1, 2, 3, 4, 5};
  EXPECT_NE(error_of([&] { PolynomialCurve::fit(six, six); })
                .find("polynomial curve fit: under-determined: 6 samples with 6 distinct "
                      "curvatures cannot fix the 7 coefficients of an order-6 polynomial"),
            std::string::npos);
  std::vector<double> repeated;
  for (int i = 0; i < 20; ++i) repeated.push_back(i % 4);
  EXPECT_NE(error_of([&] {
              PolynomialCurve::fit(repeated, repeated);
            }).find("20 samples with 4 distinct curvatures"),
            std::string::npos);
  std::vector<double> k(10, 1.0), u(9, 1.0);
  for (int i = 0; i < 10; ++i) k[static_cast<std::size_t>(i)] = i;
  EXPECT_NE(error_of([&] {
              PolynomialCurve::fit(k, u);
            }).find("9 pressure values for 10 curvature values"),
            std::string::npos);
  u.push_back(std::nan(""));
  EXPECT_NE(error_of([&] {
              PolynomialCurve::fit(k, u);
            }).find("pressure of sample 9 is nan; expected a finite number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { PolynomialCurve::fit(k, k, 13); }).find("order 13 is outside 0 .. 12"),
            std::string::npos);
  // A lower order needs fewer samples.
  EXPECT_NO_THROW(PolynomialCurve::fit(six, six, 5));
}

TEST(SoftarmPolyFit, CurveTextRoundTripIsBitExact) {
  std::vector<double> k, u;
  for (int i = 0; i < 30; ++i) {
    k.push_back(0.1 + i / 7.0);
    u.push_back(std::sqrt(1.0 + k.back()));
  }
  const PolynomialCurve fit = PolynomialCurve::fit(k, u);
  const std::string text = fit.to_string();
  const PolynomialCurve back = PolynomialCurve::from_string(text, "fits.txt:3");
  EXPECT_EQ(back.to_string(), text);
  EXPECT_EQ(back.coefficients(), fit.coefficients());
  for (double x = 0.0; x < 4.5; x += 0.1) EXPECT_EQ(back(x), fit(x));
  EXPECT_EQ(text.substr(0, 22), "poly1 order 6 center 2");

  EXPECT_NE(error_of([] {
              PolynomialCurve::from_string("poly1 order 1 center 1 scale 0 coefficients 1 2",
                                           "f:1");
            }).find("f:1: token 7: expected a positive scale, got '0'"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              PolynomialCurve::from_string("poly1 order 2 center 1 scale 1 coefficients 1 2",
                                           "f:2");
            }).find("f:2: token 11: expected a finite number, got the end"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              PolynomialCurve::from_string("poly1 order 0 center 1 scale 1 coefficients 1 9", "f");
            }).find("f: token 10: expected the end of the text, got '9'"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              PolynomialCurve::from_string("poly2 order 0", "f");
            }).find("f: token 1: expected 'poly1', got 'poly2'"),
            std::string::npos);
}

TEST(SoftarmPolyFit, SurfaceRecoversAKnownSurfaceOverThreeLoadStates) {
  std::vector<double> s, k, u;
  for (double load : {85.0, 100.0, 115.0}) {
    for (int i = 0; i < 40; ++i) {
      s.push_back(load);
      k.push_back(-1.0 + 8.0 * i / 39.0);
      u.push_back(surface_truth(load, k.back()));
    }
  }
  const PolynomialSurface fit = PolynomialSurface::fit(s, k, u);
  EXPECT_EQ(fit.load_order(), 2);  // three load states
  EXPECT_EQ(fit.order(), 6);
  EXPECT_EQ(fit.coefficients().size(), 7u + 6u + 5u);
  double err = 0.0;
  for (double load : {85.0, 100.0, 115.0}) {
    for (double x = -1.0; x <= 7.0; x += 0.013) {
      err = std::max(err, std::abs(fit(load, x) - surface_truth(load, x)));
    }
  }
  EXPECT_LT(err, 1e-10);
  std::printf("surface fit: max prediction error %.3g psi\n", err);

  const std::string text = fit.to_string();
  const PolynomialSurface back = PolynomialSurface::from_string(text, "surface");
  EXPECT_EQ(back.to_string(), text);
  EXPECT_EQ(back(97.0, 2.5), fit(97.0, 2.5));
  EXPECT_EQ(text.substr(0, 30), "poly2 load_order 2 order 6 loa");
}

TEST(SoftarmPolyFit, SurfaceOverOneLoadStateIsTheCurveFit) {
  std::vector<double> s, k, u;
  for (int i = 0; i < 25; ++i) {
    s.push_back(35.0);
    k.push_back(0.3 * i);
    u.push_back(truth(k.back()) + 0.01 * std::sin(7.0 * i));
  }
  const PolynomialSurface surface = PolynomialSurface::fit(s, k, u);
  const PolynomialCurve curve = PolynomialCurve::fit(k, u);
  EXPECT_EQ(surface.load_order(), 0);
  for (double x = 0.0; x <= 7.2; x += 0.1) EXPECT_NEAR(surface(35.0, x), curve(x), 1e-11);
}

TEST(SoftarmPolyFit, UnderDeterminedSurfaceIsRejected) {
  // Three load states with three curvatures each: 9 samples for 18 coefficients.
  std::vector<double> s, k;
  for (double load : {85.0, 100.0, 115.0}) {
    for (double x : {0.0, 1.0, 2.0}) {
      s.push_back(load);
      k.push_back(x);
    }
  }
  EXPECT_NE(error_of([&] {
              PolynomialSurface::fit(s, k, k);
            }).find("under-determined: 9 samples cannot fix the 18 coefficients"),
            std::string::npos);
  // Enough samples, but only 3 distinct curvatures: the curvature powers are not fixed.
  std::vector<double> s2, k2;
  for (int r = 0; r < 4; ++r) {
    s2.insert(s2.end(), s.begin(), s.end());
    k2.insert(k2.end(), k.begin(), k.end());
  }
  EXPECT_NE(error_of([&] {
              PolynomialSurface::fit(s2, k2, k2);
            }).find("under-determined: the samples fix only"),
            std::string::npos);
}

TEST(SoftarmPolyFit, SurfaceWhoseCoefficientsDoNotMatchItsOrdersIsRefused) {
  // load order 1, order 6: 7 + 6 = 13 terms.
  EXPECT_EQ(PolynomialSurface::term_count(1, 6), 13);
  EXPECT_NO_THROW(PolynomialSurface(1, 6, {}, {}, std::vector<double>(13, 0.5)));
  EXPECT_THROW(PolynomialSurface(1, 6, {}, {}, std::vector<double>(12, 0.5)),
               std::invalid_argument);
  EXPECT_THROW(PolynomialSurface(3, 2, {}, {}, std::vector<double>(3, 0.5)), std::invalid_argument);
  EXPECT_THROW(PolynomialSurface(-1, 2, {}, {}, {}), std::invalid_argument);
}

TEST(SoftarmPolyFit, LoadStateNumbersOrderByTheCarriedWidths) {
  EXPECT_EQ(load_state_number("none"), 0.0);
  EXPECT_EQ(load_state_number("35"), 35.0);
  EXPECT_EQ(load_state_number("65-50"), 115.0);
  EXPECT_EQ(load_state_number("50-35"), 85.0);
  EXPECT_NE(
      error_of([] { load_state_number("65-"); }).find("load state '65-': '' is not a width in mm"),
      std::string::npos);
}

}  // namespace
