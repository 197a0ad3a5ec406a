// The pneumatic board of the staged arm: one pump, a valve pair per actuator, the accumulator
// tube to each actuator, relief valves, and the pressure sensors.
//
// Lumped isothermal model (air as an ideal gas at the spec's temperature T; p absolute inside):
//   every volume V holds mass m = p V / (R T); dp/dt = (R T mdot_in - p dV/dt) / V.
// Volumes: the pump manifold; per actuator the board-side accumulator (where the sensor sits)
// and the actuator's bladder, whose volume follows the actuator's strain (ActuatorLaw::volume_m3,
// so the gas does work F dL on the plates).
// Flows (mass flow, kg/s):
//   pump -> manifold   rho_atm Q_free max(0, 1 - p_gauge / p_stall)           (linear pump curve)
//   relief (manifold, every accumulator and actuator) -> atmosphere
//                      rho_atm Q_free (p_gauge - p_crack) / (p_full - p_crack), when above crack
//   valve "inflate": manifold -> accumulator through the inflate orifice;
//   valve "vent": accumulator -> atmosphere through the vent orifice; "hold": closed.
//   orifice (ISO 6358 form, ideal-gas choked flow; A = pi d^2 / 4 of the effective diameter):
//     mdot = A p_up sqrt(gamma / (R T)) (2 / (gamma + 1))^((gamma + 1) / (2 (gamma - 1))) phi(r),
//     r = p_down / p_up, phi = 1 when r <= b, sqrt(1 - ((r - b) / (1 - b))^2) above, and linear
//     in (1 - r) above r = 0.995 (the laminar end, which keeps the integration smooth);
//   tube accumulator -> actuator: laminar compressible (Poiseuille at the mean density),
//     mdot = (p_acc^2 - p_act^2) / (2 R T R_h),  R_h = 128 mu L / (pi d^4).
// Integration: explicit substeps; each transfer is limited to half of what would equalise the two
// pressures (so it never overshoots), and every pressure is held inside
// [atmosphere, atmosphere + relief full_psi]: no gauge pressure leaves 0..12 psi under any valve
// sequence.
// A regulated actuator (regulate) has its accumulator held at a given pressure in place of its
// valve and the pump: replaying a log drives the arm with the log's recorded readings this way.
#pragma once

#include <vector>

#include "core/random/stream.hpp"
#include "core/types/arm_sample.hpp"
#include "sim/softarm/arm_spec.hpp"

namespace sb::sim {

class Pneumatics {
 public:
  // All volumes at atmosphere except the manifold, which starts where the running pump and the
  // relief valve balance.
  Pneumatics(const PneumaticsSpec& spec, int actuator_count);

  // Advances by dt_s in `substeps` equal substeps. valves: one per actuator; volume_m3 and
  // volume_rate_m3_per_s: each actuator's bladder volume and its rate of change, held over the
  // step. Sizes are checked (std::invalid_argument).
  void step(double dt_s, int substeps, const std::vector<ValveCommand>& valves,
            const std::vector<double>& volume_m3, const std::vector<double>& volume_rate_m3_per_s);

  // Pump speed as a fraction of full speed (scales its flow), in [0, 1]; starts at 1.
  void set_pump_speed(double fraction) { pump_speed_ = fraction; }

  // An ideal pressure source at an actuator's board port, where its sensor sits: the accumulator
  // is held at gauge_psi (in [0, relief full_psi], std::invalid_argument otherwise) and the
  // actuator's valve is ignored, while the tube and the bladder behind it run as before (the
  // tube is fed by a source of unbounded volume). NaN hands the actuator back to its valve, its
  // accumulator staying where it was. fill: the bladder takes the pressure at once as well.
  void regulate(int actuator, double gauge_psi, bool fill = false);
  bool regulated(int actuator) const;

  int actuator_count() const { return static_cast<int>(actuator_pa_.size()); }
  // Gauge pressures in psi.
  double actuator_psi(int actuator) const;
  double accumulator_psi(int actuator) const;
  double manifold_psi() const;
  // The bladder volume (m^3) that actuator_psi refers to: where the last step's volume and rate
  // took it (0 before the first step). The gas in the bladder is (actuator_psi + atmosphere) times
  // this volume over R T.
  double bladder_volume_m3(int actuator) const;
  const std::vector<double>& bladder_volumes_m3() const { return bladder_m3_; }
  // The ambient pressure (Pa, absolute) and the relief's bound on every gauge pressure (psi).
  double atmosphere_pa() const { return p_atm_; }
  double max_gauge_psi() const { return spec_.relief_full_psi; }

 private:
  double orifice_flow(double area_m2, double p_from, double p_to) const;
  double relief_flow(double p) const;
  double tube_flow(double p_from, double p_to) const;

  PneumaticsSpec spec_;
  double rt_;                  // R T, J/kg
  double rho_atm_;             // kg/m^3
  double p_atm_;               // Pa
  double p_max_;               // Pa, absolute: atmosphere + relief full
  double choked_coefficient_;  // sqrt(gamma / (R T)) (2 / (gamma + 1))^(...), s/m
  double inflate_area_m2_;
  double vent_area_m2_;
  double tube_resistance_;  // R_h, Pa s / m^3
  double manifold_pa_;
  double pump_speed_ = 1.0;
  std::vector<double> accumulator_pa_;
  std::vector<double> actuator_pa_;
  std::vector<double> bladder_m3_;
  std::vector<double> regulated_pa_;  // per actuator, absolute; NaN: the valve decides
};

// A pressure sensor of the board: the spec's transfer function (counts from 10 % to 90 % of
// 2^bits over 0..range_psi), a fixed offset, white noise in counts, quantisation and saturation.
class PressureSensor {
 public:
  PressureSensor(const PressureSensorSpec& spec, double offset_psi);
  // The reading in psi for a true gauge pressure; noise is drawn from `noise` unless it is null.
  double read(double true_psi, RandomStream* noise) const;

 private:
  PressureSensorSpec spec_;
  double offset_psi_;
  double counts_min_;   // 10 % of 2^bits
  double counts_span_;  // 80 % of 2^bits
  double counts_max_;   // 2^bits - 1
};

}  // namespace sb::sim
