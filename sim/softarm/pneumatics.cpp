#include "sim/softarm/pneumatics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/geometry/se3.hpp"
#include "sim/softarm/actuator_law.hpp"

namespace sb::sim {

namespace {

constexpr double kGasConstant = 287.05;  // J / (kg K), dry air
constexpr double kGamma = 1.4;
constexpr double kAirViscosity = 1.81e-5;  // Pa s at 20 C
constexpr double kLaminarRatio = 0.995;

// Limits a transfer of mass dm (kg, from a to b) to half of what equalises the two pressures.
// v_b <= 0 means b is the atmosphere (infinite volume).
double limited(double dm, double p_a, double v_a, double p_b, double v_b, double rt) {
  const double inv = 1.0 / v_a + (v_b > 0.0 ? 1.0 / v_b : 0.0);
  const double equalise = (p_a - p_b) / (rt * inv);
  if (equalise >= 0.0) return std::clamp(dm, 0.0, 0.5 * equalise);
  return std::clamp(dm, 0.5 * equalise, 0.0);
}

}  // namespace

Pneumatics::Pneumatics(const PneumaticsSpec& spec, int actuator_count)
    : spec_(spec),
      rt_(kGasConstant * spec.temperature_k),
      rho_atm_(spec.atmosphere_pa / (kGasConstant * spec.temperature_k)),
      p_atm_(spec.atmosphere_pa),
      p_max_(spec.atmosphere_pa + spec.relief_full_psi * kPaPerPsi),
      choked_coefficient_(std::sqrt(kGamma / (kGasConstant * spec.temperature_k)) *
                          std::pow(2.0 / (kGamma + 1.0), (kGamma + 1.0) / (2.0 * (kGamma - 1.0)))),
      inflate_area_m2_(geom::kPi * spec.inflate_orifice_m * spec.inflate_orifice_m / 4.0),
      vent_area_m2_(geom::kPi * spec.vent_orifice_m * spec.vent_orifice_m / 4.0),
      tube_resistance_(128.0 * kAirViscosity * spec.tube_length_m /
                       (geom::kPi * std::pow(spec.tube_bore_m, 4))),
      accumulator_pa_(static_cast<std::size_t>(actuator_count), spec.atmosphere_pa),
      actuator_pa_(static_cast<std::size_t>(actuator_count), spec.atmosphere_pa),
      bladder_m3_(static_cast<std::size_t>(actuator_count), 0.0),
      regulated_pa_(static_cast<std::size_t>(actuator_count),
                    std::numeric_limits<double>::quiet_NaN()) {
  // Manifold where pump flow (1 - g / stall) and relief flow (g - crack) / (full - crack) meet;
  // a pump that stalls before the relief cracks holds the manifold at its stall pressure.
  const double stall = spec.pump_stall_psi;
  const double width = spec.relief_full_psi - spec.relief_crack_psi;
  const double g = stall <= spec.relief_crack_psi
                       ? stall
                       : (1.0 + spec.relief_crack_psi / width) / (1.0 / stall + 1.0 / width);
  manifold_pa_ = p_atm_ + std::clamp(g, 0.0, spec.relief_full_psi) * kPaPerPsi;
}

double Pneumatics::orifice_flow(double area_m2, double p_from, double p_to) const {
  const double sign = p_from >= p_to ? 1.0 : -1.0;
  const double up = std::max(p_from, p_to);
  const double down = std::min(p_from, p_to);
  const double r = down / up;
  const double b = spec_.critical_pressure_ratio;
  const auto phi = [b](double x) {
    if (x <= b) return 1.0;
    const double q = (x - b) / (1.0 - b);
    return std::sqrt(std::max(0.0, 1.0 - q * q));
  };
  const double shape =
      r <= kLaminarRatio ? phi(r) : phi(kLaminarRatio) * (1.0 - r) / (1.0 - kLaminarRatio);
  return sign * area_m2 * up * choked_coefficient_ * shape;
}

double Pneumatics::relief_flow(double p) const {
  const double gauge_psi = (p - p_atm_) / kPaPerPsi;
  if (gauge_psi <= spec_.relief_crack_psi) return 0.0;
  return rho_atm_ * spec_.pump_free_flow_m3_per_s * (gauge_psi - spec_.relief_crack_psi) /
         (spec_.relief_full_psi - spec_.relief_crack_psi);
}

double Pneumatics::tube_flow(double p_from, double p_to) const {
  return (p_from * p_from - p_to * p_to) / (2.0 * rt_ * tube_resistance_);
}

void Pneumatics::step(double dt_s, int substeps, const std::vector<ValveCommand>& valves,
                      const std::vector<double>& volume_m3,
                      const std::vector<double>& volume_rate_m3_per_s) {
  const std::size_t n = actuator_pa_.size();
  if (valves.size() != n || volume_m3.size() != n || volume_rate_m3_per_s.size() != n) {
    throw std::invalid_argument("Pneumatics::step: expected " + std::to_string(n) +
                                " valves, volumes and volume rates");
  }
  if (substeps < 1) throw std::invalid_argument("Pneumatics::step: substeps must be >= 1");
  const double h = dt_s / substeps;
  const double vm = spec_.manifold_volume_m3;
  const double va = spec_.accumulator_volume_m3;
  for (int sub = 0; sub < substeps; ++sub) {
    const double pump_gauge_psi = (manifold_pa_ - p_atm_) / kPaPerPsi;
    double dm_manifold = h * pump_speed_ * rho_atm_ * spec_.pump_free_flow_m3_per_s *
                         std::max(0.0, 1.0 - pump_gauge_psi / spec_.pump_stall_psi);
    dm_manifold -= limited(h * relief_flow(manifold_pa_), manifold_pa_, vm, p_atm_, 0.0, rt_);
    for (std::size_t a = 0; a < n; ++a) {
      double& pacc = accumulator_pa_[a];
      double& pact = actuator_pa_[a];
      const double v_now = volume_m3[a] + volume_rate_m3_per_s[a] * h * sub;
      const double v_next = std::max(1e-9, v_now + volume_rate_m3_per_s[a] * h);
      if (!std::isnan(regulated_pa_[a])) {
        // The source holds the port; only the tube and the bladder move. The transfer is limited
        // as from the bladder into a volume without bound.
        pacc = regulated_pa_[a];
        const double dm_tube = -limited(h * tube_flow(pact, pacc), pact, v_now, pacc, 0.0, rt_);
        const double dm_act =
            dm_tube - limited(h * relief_flow(pact), pact, v_now, p_atm_, 0.0, rt_);
        pact = std::clamp((pact * v_now + rt_ * dm_act) / v_next, p_atm_, p_max_);
        bladder_m3_[a] = v_next;
        continue;
      }
      double dm_acc = 0.0;
      if (valves[a] == ValveCommand::kInflate) {
        const double dm = limited(h * orifice_flow(inflate_area_m2_, manifold_pa_, pacc),
                                  manifold_pa_, vm, pacc, va, rt_);
        dm_acc += dm;
        dm_manifold -= dm;
      } else if (valves[a] == ValveCommand::kVent) {
        dm_acc -=
            limited(h * orifice_flow(vent_area_m2_, pacc, p_atm_), pacc, va, p_atm_, 0.0, rt_);
      }
      dm_acc -= limited(h * relief_flow(pacc), pacc, va, p_atm_, 0.0, rt_);
      const double dm_tube = limited(h * tube_flow(pacc, pact), pacc, va, pact, v_now, rt_);
      dm_acc -= dm_tube;
      double dm_act = dm_tube - limited(h * relief_flow(pact), pact, v_now, p_atm_, 0.0, rt_);
      pacc = std::clamp(pacc + rt_ * dm_acc / va, p_atm_, p_max_);
      // Isothermal: the bladder's gas mass changes by dm_act while its volume changes.
      pact = std::clamp((pact * v_now + rt_ * dm_act) / v_next, p_atm_, p_max_);
      bladder_m3_[a] = v_next;
    }
    manifold_pa_ = std::clamp(manifold_pa_ + rt_ * dm_manifold / vm, p_atm_, p_max_);
  }
}

void Pneumatics::regulate(int actuator, double gauge_psi, bool fill) {
  if (actuator < 0 || actuator >= actuator_count()) {
    throw std::invalid_argument("Pneumatics::regulate: no actuator " + std::to_string(actuator));
  }
  const auto a = static_cast<std::size_t>(actuator);
  if (std::isnan(gauge_psi)) {
    regulated_pa_[a] = gauge_psi;
    return;
  }
  if (!(gauge_psi >= 0.0 && gauge_psi <= spec_.relief_full_psi)) {
    throw std::invalid_argument("Pneumatics::regulate: actuator " + std::to_string(actuator) +
                                " at " + std::to_string(gauge_psi) + " psi is outside 0.." +
                                std::to_string(spec_.relief_full_psi) + " psi");
  }
  regulated_pa_[a] = std::min(p_atm_ + gauge_psi * kPaPerPsi, p_max_);
  accumulator_pa_[a] = regulated_pa_[a];
  if (fill) actuator_pa_[a] = regulated_pa_[a];
}

bool Pneumatics::regulated(int actuator) const {
  return !std::isnan(regulated_pa_.at(static_cast<std::size_t>(actuator)));
}

double Pneumatics::actuator_psi(int actuator) const {
  return (actuator_pa_.at(static_cast<std::size_t>(actuator)) - p_atm_) / kPaPerPsi;
}

double Pneumatics::bladder_volume_m3(int actuator) const {
  return bladder_m3_.at(static_cast<std::size_t>(actuator));
}

double Pneumatics::accumulator_psi(int actuator) const {
  return (accumulator_pa_.at(static_cast<std::size_t>(actuator)) - p_atm_) / kPaPerPsi;
}

double Pneumatics::manifold_psi() const { return (manifold_pa_ - p_atm_) / kPaPerPsi; }

PressureSensor::PressureSensor(const PressureSensorSpec& spec, double offset_psi)
    : spec_(spec),
      offset_psi_(offset_psi),
      counts_min_(0.1 * std::ldexp(1.0, spec.bits)),
      counts_span_(0.8 * std::ldexp(1.0, spec.bits)),
      counts_max_(std::ldexp(1.0, spec.bits) - 1.0) {}

double PressureSensor::read(double true_psi, RandomStream* noise) const {
  double counts = counts_min_ + (true_psi + offset_psi_) / spec_.range_psi * counts_span_;
  if (noise != nullptr) counts += noise->normal(0.0, spec_.noise_counts);
  counts = std::clamp(std::round(counts), 0.0, counts_max_);
  return (counts - counts_min_) / counts_span_ * spec_.range_psi;
}

}  // namespace sb::sim
