// The axial extension of the segments, condensed quasi-statically.
//
// A real segment has no backbone: its two actuators and the rigid plates between them carry all
// axial load. MuJoCo's chain (mjcf_builder.hpp) only bends, so every physics step this part
// solves each segment's axial balance for the common strain c of its centre line,
//   F_lift(e_lift + c, P_lift) + F_opposite(e_opposite + c, P_opposite) = 0,
// e the geometric strains of the bent, inextensible chain (+-t/2 times the bend over L), so that
// the actuators carry equal and opposite forces and the neutral axis lies where they put it (at
// the passive actuator for an unloaded segment: kappa t = free strain / (1 + c)). The axial mode
// of a segment (about 6 Hz with the distal segments on it) is far faster than its bending, which is
// why a static solution is enough; the distal weight's component along a segment (about 0.1 N
// against newtons of actuator force) is neglected. The geometry follows: every body offset, centre
// of mass and tendon site of a segment is scaled by 1 + c, so the markers, the tip and gravity see
// the lengthened arm.
#pragma once

#include <vector>

#include "sim/softarm/actuator_law.hpp"
#include "sim/softarm/mjcf_builder.hpp"

struct mjModel_;

namespace sb::sim {

class SegmentExtension {
 public:
  SegmentExtension() = default;
  // Records the nominal geometry of `model` (compiled from `layout`); enabled = false keeps
  // c = 0 (an inextensible centre line, the neutral axis midway between the actuators).
  SegmentExtension(const ArmLayout& layout, const mjModel_& model, bool enabled);

  // Solves c of every segment for the geometric strains (per actuator) and the gauge pressures.
  void solve(const std::vector<ActuatorLaw>& laws, const std::vector<double>& geometric_strain,
             const std::vector<double>& pressure_psi);
  // The ratio, per segment, of its bladders' gas stiffness to its tubes' elastic stiffness in the
  // axial balance, at rest strain and `max_abs_pa`: sum p A0^2 L / V0 over sum E A_w (isothermal
  // gas, d(p A0 h)/de = -p A0^2 h^2 L / V). Segments with a ratio of 1 or more solve with their
  // bladders (solve_with_bladders); the others keep the pressures of the step's start.
  void set_gas_springs(const std::vector<ActuatorLaw>& laws, double max_abs_pa);
  double gas_spring_ratio(int segment) const {
    return gas_ratio_.empty() ? 0.0 : gas_ratio_[static_cast<std::size_t>(segment)];
  }

  // The same as solve, with the gas of each bladder of a segment whose gas_spring_ratio is 1 or
  // more following c: a bladder at gauge pressure_psi[a] in the volume reference_volume_m3[a] is
  // at (p + atmosphere) V_ref / V(e + c) - atmosphere at the strain e + c (isothermal, as
  // Pneumatics), held in [0, max_gauge_psi]; pressure_psi receives those pressures at the solved
  // c. Within a physics step the gas is a spring in series with the elastomer. Taking the
  // pressures of the step's start instead (solve) exchanges c and the pressures one step late: a
  // fixed-point iteration whose error changes by about -ratio each step, so it converges below a
  // ratio of 1 (the shipped actuators: 0.85 at the relief's 12 psi) and can diverge above it
  // (the shipped geometry in tubes softer than about 320 kPa; arms of 10-29 kPa did).
  void solve_with_bladders(const std::vector<ActuatorLaw>& laws,
                           const std::vector<double>& geometric_strain,
                           const std::vector<double>& reference_volume_m3, double atmosphere_pa,
                           double max_gauge_psi, std::vector<double>& pressure_psi);
  // Writes the scaled body offsets, centres of mass and sites into `model`.
  void apply(mjModel_& model) const;
  // Forgets the previous solution (the next solve starts from c = 0).
  void reset();

  double axial_strain(int segment) const { return c_[static_cast<std::size_t>(segment)]; }
  const std::vector<double>& axial_strain() const { return c_; }
  // Geometry of the lengthened chain in the frames of ArmLayout: hinge i's offset along body i-1
  // (the world for i = 0), plate p's x on its body, and the tip's x on the last body.
  double body_offset_m(int body) const;
  double plate_x_m(int plate) const;
  double tip_x_m() const;

 private:
  // solve and solve_with_bladders; reference_volume_m3 null: the pressures are held.
  void solve_segments(const std::vector<ActuatorLaw>& laws,
                      const std::vector<double>& geometric_strain,
                      const std::vector<double>& pressure_psi,
                      const std::vector<double>* reference_volume_m3, double atmosphere_pa,
                      double max_gauge_psi, std::vector<double>* followed_psi);

  bool enabled_ = false;
  const ArmLayout* layout_ = nullptr;
  std::vector<double> c_;          // per segment
  std::vector<double> gas_ratio_;  // per segment; empty: none set
  // Nominal geometry: per body its offset split into the part scaled by the previous segment and
  // the part scaled by its own; its COM x; per site its body's segment and x.
  std::vector<double> offset_prev_m_;
  std::vector<double> offset_own_m_;
  std::vector<double> com_x_m_;
  std::vector<double> plate_prev_m_;
  std::vector<double> plate_own_m_;
  std::vector<int> site_body_;
  std::vector<double> site_x_m_;
};

}  // namespace sb::sim
