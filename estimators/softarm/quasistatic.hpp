// The quasistatic model of one unloaded staged-arm segment (DESIGN.md section 4; dissertation
// section 4.2.2.1): the curvature a pressure gives, u = P_qs(kappa, t) and its inverse.
//
// A segment of width t is two identical longitudinal actuators t apart, joined by plates, bent to
// one constant curvature kappa; one actuator is pressurised to P, the other is passive.
//
// Sign convention (ours, ArmSample's): kappa >= 0 bends the segment away from the pressurised
// actuator, which extends. h_P in [0, t] is the distance from the pressurised actuator to the
// neutral axis, towards the passive one. Then (dissertation equation numbers; 4.5 and 4.6 with
// kappa -> -kappa, as the dissertation counts kappa towards the pressurised actuator)
//   kinematics  eps_P = h_P kappa,  eps_E = -(t - h_P) kappa                       (4.5, 4.6)
//   moments     F_P(eps_P, P) h_P - F_E(eps_E) (t - h_P) = 0                        (4.3)
//   energy      W_P(P, eps_P) - U_P(eps_P) - U_E(eps_E) = 0                         (4.4)
// with the forces in the table's convention (> 0 pushes the plates apart: the pressurised
// actuator pushes on its side of the neutral axis, the compressed passive one pushes back on the
// other),
// U_P = U_E = ActuatorCurves::strain_energy_j, and W_P counted from the free strain:
//   W_P(P, eps) = length * integral_eps^{eps_free(P)} F_P(e, P) de
// (the work the pressurised actuator still does on the plates while it extends from eps to its
// free strain). Why that reference: counted from rest length instead, the two balances coincide to
// first order at h_P = t for linear actuators and the solution is singular (a double root, so a
// slightly curved table moves it by the square root of the curvature, or removes it). From the
// free strain, the energy balance has a solution y(x) for every x in [0, x*] below and the moment
// balance changes sign on that interval, for every table ActuatorCurves accepts. For linear,
// equally stiff actuators this gives kappa t = 0.868 eps_free(P), against eps_free(P) for two bare
// springs joined by rigid plates.
//
// Solution: in the strains x = eps_P >= 0, y = eps_E <= 0 the moment balance times kappa reads
// x F_P(x) + y F_E(y) = 0 and the width drops out, so kappa t = x - y is a function of P alone and
// h_P = t x / (x - y). The solver nests three bracketed root searches (Boost.Math's TOMS 748,
// bracketed_root.hpp; no starting guess, cannot diverge): the energy balance gives y(x) on [0, x*]
// (x* where W_P = U_P), and the moment balance changes sign on that interval. Cost on the table of
// the simulated actuator test, one core of the 2-core development machine: about 13 us forward,
// 85 us inverse (a bracketed search over pressure of forward solves; BM_QuasistaticForward and
// BM_QuasistaticInverse in bench/softarm_bench.cpp).
#pragma once

#include "estimators/softarm/actuator_curves.hpp"

namespace sb::est::softarm {

struct QuasistaticOptions {
  // The highest pressure the model serves (the actuators' safe rating), psi. Must be > 0 and
  // within the characterisation table. Inverse answers beyond its reach are clamped to it.
  double max_pressure_psi = 12.0;
};

struct SegmentEquilibrium {
  double pressure_psi = 0.0;
  double curvature_per_m = 0.0;     // >= 0, away from the pressurised actuator
  double neutral_axis_m = 0.0;      // h_P, from the pressurised actuator towards the passive one
  double pressurised_strain = 0.0;  // eps_P >= 0
  double passive_strain = 0.0;      // eps_E <= 0 (compressed)
  double free_strain = 0.0;         // eps_free(P) of the pressurised actuator
  bool extrapolated = false;        // a strain lies beyond the table's strain grid
};

class QuasistaticModel {
 public:
  // Throws InputError when options.max_pressure_psi is not in (0, curves.max_pressure_psi()].
  explicit QuasistaticModel(ActuatorCurves curves, const QuasistaticOptions& options = {});

  // Forward model: the equilibrium at pressure P (0 .. max_pressure_psi) of a segment of width t
  // (metres, > 0). 0 psi gives the straight segment (kappa = 0, all strains 0; h_P, undefined
  // there, is reported as t / 2). Throws InputError naming the value for a pressure outside 0 ..
  // max_pressure_psi, a width that is not positive or a non-finite argument.
  SegmentEquilibrium solve(double pressure_psi, double width_m) const;
  // solve(pressure_psi, width_m).curvature_per_m: >= 0; for the opposite actuator negate it.
  double curvature_per_m(double pressure_psi, double width_m) const;

  // Inverse model u = P_qs(kappa, t): the pressure (psi, >= 0) that bends a segment of width t to
  // |kappa|. The sign of kappa says which actuator it is for (pressurised_actuator below): by the
  // symmetry of the segment the pressure is the same. A |kappa| beyond max_curvature_per_m(t) is
  // clamped: the answer is max_pressure_psi, the pressure that comes closest. Throws InputError for
  // a non-finite kappa or a width that is not positive. Round-off accurate:
  // curvature_per_m(pressure_psi(k, t), t) == |k| to about 1e-12 relative.
  double pressure_psi(double curvature_per_m, double width_m) const;

  // The curvature max_pressure_psi reaches on a segment of width t (1/m): the reachable range is
  // [-max, +max]. Throws InputError for a width that is not positive.
  double max_curvature_per_m(double width_m) const;

  const ActuatorCurves& curves() const { return curves_; }
  const QuasistaticOptions& options() const { return options_; }

 private:
  // kappa t at pressure P (dimensionless bending strain); also fills the equilibrium strains.
  double bending_strain(double pressure_psi, SegmentEquilibrium* out) const;

  ActuatorCurves curves_;
  QuasistaticOptions options_;
  double max_bending_strain_ = 0.0;  // kappa t at max_pressure_psi
};

// The actuator that a segment goal of curvature kappa pressurises: 2 * segment (the lift actuator)
// for kappa >= 0, 2 * segment + 1 for kappa < 0 (core/types/arm_sample.hpp).
int pressurised_actuator(int segment, double curvature_per_m);

}  // namespace sb::est::softarm
