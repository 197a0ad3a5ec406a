// The force, work and strain-energy curves of one longitudinal soft actuator, derived from its
// blocked-force / free-strain characterisation table (core/types/actuator_characterisation.hpp)
// and nothing else. The quasistatic segment model (estimators/softarm/quasistatic) is built on
// them.
//
// Interpolation: each pressure row is a monotone cubic in strain (Pchip: C1, no overshoot,
// continued linearly beyond the strain grid); between rows the force is a cubic Hermite in
// pressure with three-point slopes (C1, exact for forces linear or quadratic in pressure). Where
// that cubic would fall with pressure between two rows on the strain grid (it can overshoot when
// the force grows unevenly with pressure), the interval between those rows is linear in pressure
// instead, so more pressure never gives less force. Either way the pressure interpolation is
// linear in the rows, with weights that do not depend on strain, so the work integral of the
// interpolated force is the same interpolation of the exact row integrals: no quadrature anywhere.
//
// Tare: the table is re-zeroed so that the passive force is exactly 0 at zero strain (a load
// cell offset of up to 5 % of the largest force is accepted and removed from every entry); zero
// strain is the rest length.
//
// Sign conventions (those of the table): strain > 0 is extension; a force > 0 pushes the end
// plates apart. Energies in joules, forces in newtons.
#pragma once

#include <vector>

#include "core/types/actuator_characterisation.hpp"
#include "estimators/softarm/pchip.hpp"

namespace sb::est::softarm {

class ActuatorCurves {
 public:
  // Validates the table and builds the interpolants. Throws InputError naming the entry and what
  // was expected when: length_m is not finite and > 0; fewer than 2 pressures or strains; the
  // pressures do not start at 0 or do not strictly ascend; the strains do not strictly ascend or
  // do not bracket 0; force_n is not pressures x strains; a value is not finite; a row does not
  // strictly fall with strain (an actuator pushes less the more it extends); a row pushes less
  // than the row below it at some strain (more pressure never means less force); a pressurised
  // row does not push at zero strain; the passive force at zero strain exceeds the 5 % tare.
  explicit ActuatorCurves(const ActuatorCharacterisation& table);

  // F_P(strain, P): the force at pressure P (0 .. max_pressure_psi()), newtons. Throws
  // InputError for a pressure outside the table or a non-finite argument.
  double force_n(double strain, double pressure_psi) const;
  // F_E(strain) = F_P(strain, 0): the passive elastic force (> 0 when compressed, < 0 stretched).
  double passive_force_n(double strain) const;

  // W_P(P, strain): work the actuator's force does on its end plates while it extends at constant
  // pressure P from rest length to `strain`: length_m * integral_0^strain F_P(e, P) de, joules.
  // Reference: rest length (strain 0, W_P = 0). The quasistatic model measures the work from the
  // free strain instead: W_P(P, free_strain(P)) - W_P(P, strain).
  double work_j(double pressure_psi, double strain) const;

  // U(strain): elastic strain energy stored in an actuator at `strain`:
  // -length_m * integral_0^strain F_E(e) de >= 0, zero at rest length, joules. The two actuators
  // of a segment are alike, so this is both U_P (of the pressurised actuator) and U_E (of the
  // passive one) of the quasistatic model.
  double strain_energy_j(double strain) const;

  // The strain at which F_P(strain, P) = 0 (the actuator extends freely); 0 at 0 psi. Beyond the
  // strain grid the rows continue linearly (see Pchip), so there is always exactly one.
  double free_strain(double pressure_psi) const;

  double length_m() const { return length_m_; }
  double max_pressure_psi() const { return pressure_psi_.back(); }
  double min_strain() const { return strain_.front(); }  // the grid: beyond it, extrapolated
  double max_strain() const { return strain_.back(); }
  double tare_n() const { return tare_n_; }  // the offset removed from every force
  // Whether the interval between pressure rows k and k + 1 is interpolated linearly (the cubic
  // would have fallen with pressure there) rather than by the cubic Hermite.
  bool linear_between_rows(std::size_t k) const { return linear_in_pressure_.at(k) != 0; }

 private:
  void check_pressure(double pressure_psi, const char* what) const;

  double length_m_ = 0.0;
  double tare_n_ = 0.0;
  std::vector<double> pressure_psi_, strain_;
  std::vector<Pchip> rows_;               // force against strain, one per pressure
  std::vector<char> linear_in_pressure_;  // per interval between rows: 1 where linear, not cubic
};

}  // namespace sb::est::softarm
