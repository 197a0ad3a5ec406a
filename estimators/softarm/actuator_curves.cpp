#include "estimators/softarm/actuator_curves.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "estimators/softarm/bracketed_root.hpp"

namespace sb::est::softarm {

namespace {

constexpr double kTareFraction = 0.05;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

InputError table_error(const std::string& why) {
  return InputError("actuator characterisation: " + why);
}

void check_grid(const std::vector<double>& v, const char* name, const char* unit) {
  if (v.size() < 2) {
    throw table_error(std::string(name) + " has " + std::to_string(v.size()) +
                      " entries; expected at least 2");
  }
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      throw table_error(std::string(name) + "[" + std::to_string(k) + "] is not finite");
    }
    if (k > 0 && !(v[k] > v[k - 1])) {
      throw table_error(std::string(name) + "[" + std::to_string(k) + "] = " + num(v[k]) + unit +
                        " is not above " + name + "[" + std::to_string(k - 1) +
                        "] = " + num(v[k - 1]) + unit + "; expected strictly ascending values");
    }
  }
}

// The cubic Hermite in pressure on the interval [x[k], x[k+1]] of per-row values row_value(i)
// (forces or row integrals), with three-point slopes (exact for quadratics): centred inside,
// one-sided at the ends. Reads only the (at most four) rows around the interval.
struct HermitePiece {
  double y0 = 0.0, y1 = 0.0, m0 = 0.0, m1 = 0.0, h = 1.0;
};

template <class RowValue>
HermitePiece hermite_piece(const std::vector<double>& x, std::size_t k, const RowValue& row_value) {
  const std::size_t n = x.size();
  const std::size_t lo = k == 0 ? 0 : k - 1;
  const std::size_t hi = std::min(n - 1, k + 2);
  std::array<double, 4> v{};
  for (std::size_t i = lo; i <= hi; ++i) v[i - lo] = row_value(i);
  const auto at = [&](std::size_t i) { return v[i - lo]; };
  const auto secant = [&](std::size_t i) { return (at(i + 1) - at(i)) / (x[i + 1] - x[i]); };
  const auto slope = [&](std::size_t i) {
    if (n == 2) return secant(0);
    if (i == 0) {
      const double h0 = x[1] - x[0], h1 = x[2] - x[1];
      return ((2 * h0 + h1) * secant(0) - h0 * secant(1)) / (h0 + h1);
    }
    if (i == n - 1) {
      const double h0 = x[n - 1] - x[n - 2], h1 = x[n - 2] - x[n - 3];
      return ((2 * h0 + h1) * secant(n - 2) - h0 * secant(n - 3)) / (h0 + h1);
    }
    const double hl = x[i] - x[i - 1], hr = x[i + 1] - x[i];
    return (hr * secant(i - 1) + hl * secant(i)) / (hl + hr);
  };
  return {at(k), at(k + 1), slope(k), slope(k + 1), x[k + 1] - x[k]};
}

// Whether the piece never falls across its interval: the least of its derivative, a quadratic in
// the interval's parameter, is not below 0 (up to rounding).
bool never_falls(const HermitePiece& c) {
  const double d = (c.y1 - c.y0) / c.h;
  const double a = 3 * c.m0 + 3 * c.m1 - 6 * d, b = 6 * d - 4 * c.m0 - 2 * c.m1;
  double least = std::min(c.m0, c.m1);
  if (a > 0.0) {
    const double s = -b / (2 * a);
    if (s > 0.0 && s < 1.0) least = std::min(least, c.m0 + s * (b + a * s));
  }
  return least >= -1e-9 * (std::abs(d) + std::abs(c.m0) + std::abs(c.m1));
}

// The interpolation in pressure at p of per-row values: the Hermite piece of p's interval, or
// the straight line between its two rows where `linear` says so for that interval.
template <class RowValue>
double across_pressure(const std::vector<double>& x, const std::vector<char>& linear, double p,
                       const RowValue& row_value) {
  const std::size_t n = x.size();
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), p) - x.begin()) - 1, n - 2);
  const double s = (p - x[k]) / (x[k + 1] - x[k]);
  if (linear[k]) return (1 - s) * row_value(k) + s * row_value(k + 1);
  const HermitePiece c = hermite_piece(x, k, row_value);
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * c.y0 + (s3 - 2 * s2 + s) * c.h * c.m0 + (-2 * s3 + 3 * s2) * c.y1 +
         (s3 - s2) * c.h * c.m1;
}

}  // namespace

ActuatorCurves::ActuatorCurves(const ActuatorCharacterisation& table)
    : length_m_(table.length_m), pressure_psi_(table.pressure_psi), strain_(table.strain) {
  if (!std::isfinite(length_m_) || !(length_m_ > 0.0)) {
    throw table_error("length_m " + num(length_m_) + " is not a positive length in metres");
  }
  check_grid(pressure_psi_, "pressure_psi", " psi");
  check_grid(strain_, "strain", "");
  if (pressure_psi_[0] != 0.0) {
    throw table_error("pressure_psi[0] = " + num(pressure_psi_[0]) +
                      " psi; expected 0 (the first row is the passive, unpressurised force)");
  }
  if (!(strain_.front() <= 0.0 && strain_.back() >= 0.0)) {
    throw table_error("the strains " + num(strain_.front()) + " .. " + num(strain_.back()) +
                      " do not include 0 (rest length); expected a grid around it");
  }
  const Eigen::MatrixXd& f = table.force_n;
  const auto rows = static_cast<Eigen::Index>(pressure_psi_.size());
  const auto cols = static_cast<Eigen::Index>(strain_.size());
  if (f.rows() != rows || f.cols() != cols) {
    throw table_error("force_n is " + std::to_string(f.rows()) + " x " + std::to_string(f.cols()) +
                      "; expected " + std::to_string(rows) + " x " + std::to_string(cols) +
                      " (pressures x strains)");
  }
  const auto at = [&](Eigen::Index i, Eigen::Index j) {
    return "force_n(" + std::to_string(i) + ", " + std::to_string(j) + ") at " +
           num(pressure_psi_[static_cast<std::size_t>(i)]) + " psi, strain " +
           num(strain_[static_cast<std::size_t>(j)]);
  };
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      if (!std::isfinite(f(i, j))) throw table_error(at(i, j) + " is not finite");
      if (j > 0 && !(f(i, j) < f(i, j - 1))) {
        throw table_error(at(i, j) + " = " + num(f(i, j)) + " N is not below " + at(i, j - 1) +
                          " = " + num(f(i, j - 1)) +
                          " N; expected each row to fall strictly with strain");
      }
      if (i > 0 && f(i, j) < f(i - 1, j)) {
        throw table_error(at(i, j) + " = " + num(f(i, j)) + " N is below " + at(i - 1, j) + " = " +
                          num(f(i - 1, j)) +
                          " N; expected the force to grow (or stay) with pressure");
      }
    }
  }
  const auto row_values = [&](Eigen::Index i, double offset) {
    std::vector<double> v(static_cast<std::size_t>(cols));
    for (Eigen::Index j = 0; j < cols; ++j) v[static_cast<std::size_t>(j)] = f(i, j) - offset;
    return v;
  };
  tare_n_ = Pchip(strain_, row_values(0, 0.0)).value(0.0);
  const double largest = f.cwiseAbs().maxCoeff();
  if (std::abs(tare_n_) > kTareFraction * largest) {
    throw table_error("the passive force at zero strain is " + num(tare_n_) +
                      " N, over 5 % of the largest force " + num(largest) +
                      " N; expected about 0 N at rest length (is strain 0 the rest length?)");
  }
  rows_.reserve(pressure_psi_.size());
  for (Eigen::Index i = 0; i < rows; ++i) rows_.emplace_back(strain_, row_values(i, tare_n_));
  for (std::size_t i = 1; i < rows_.size(); ++i) {
    if (!(rows_[i].value(0.0) > 0.0)) {
      throw table_error("the blocked force at " + num(pressure_psi_[i]) + " psi (strain 0) is " +
                        num(rows_[i].value(0.0)) +
                        " N after the tare; expected a pressurised actuator to push");
    }
  }
  // A Hermite piece may overshoot where the force grows unevenly with pressure (a table whose
  // force barely rises over the first psi and then climbs, say), and push less at a pressure
  // between two rows than at the row below. Such an interval is interpolated linearly instead.
  // It is tested at every strain of the grid and the middle of each step of it. (Beyond the grid
  // the rows continue along their end slopes, which need not keep the rows in order: there no
  // interpolation between them could.)
  std::vector<double> probes;
  for (std::size_t j = 0; j < strain_.size(); ++j) {
    probes.push_back(strain_[j]);
    if (j + 1 < strain_.size()) probes.push_back(0.5 * (strain_[j] + strain_[j + 1]));
  }
  linear_in_pressure_.assign(pressure_psi_.size() - 1, 0);
  for (std::size_t k = 0; k + 1 < pressure_psi_.size(); ++k) {
    for (double e : probes) {
      const auto force = [&](std::size_t i) { return rows_[i].value(e); };
      if (!never_falls(hermite_piece(pressure_psi_, k, force))) {
        linear_in_pressure_[k] = 1;
        break;
      }
    }
  }
}

void ActuatorCurves::check_pressure(double pressure_psi, const char* what) const {
  if (!(pressure_psi >= 0.0 && pressure_psi <= pressure_psi_.back())) {
    throw InputError(std::string(what) + ": pressure " + num(pressure_psi) +
                     " psi is outside the characterised 0 .. " + num(pressure_psi_.back()) +
                     " psi");
  }
}

double ActuatorCurves::force_n(double strain, double pressure_psi) const {
  check_pressure(pressure_psi, "actuator force");
  if (!std::isfinite(strain)) throw InputError("actuator force: strain is not finite");
  if (pressure_psi == 0.0) return rows_[0].value(strain);
  return across_pressure(pressure_psi_, linear_in_pressure_, pressure_psi,
                         [&](std::size_t i) { return rows_[i].value(strain); });
}

double ActuatorCurves::passive_force_n(double strain) const {
  if (!std::isfinite(strain)) throw InputError("passive actuator force: strain is not finite");
  return rows_[0].value(strain);
}

double ActuatorCurves::work_j(double pressure_psi, double strain) const {
  check_pressure(pressure_psi, "actuator work");
  if (!std::isfinite(strain)) throw InputError("actuator work: strain is not finite");
  return length_m_ * across_pressure(pressure_psi_, linear_in_pressure_, pressure_psi,
                                     [&](std::size_t i) { return rows_[i].integral(0.0, strain); });
}

double ActuatorCurves::strain_energy_j(double strain) const {
  if (!std::isfinite(strain)) throw InputError("actuator strain energy: strain is not finite");
  return -length_m_ * rows_[0].integral(0.0, strain);
}

double ActuatorCurves::free_strain(double pressure_psi) const {
  check_pressure(pressure_psi, "actuator free strain");
  if (pressure_psi == 0.0) return 0.0;
  const auto f = [&](double e) { return force_n(e, pressure_psi); };
  const double f0 = f(0.0);
  if (f0 == 0.0) return 0.0;
  // Step away from zero strain, doubling, until the force changes sign; the rows continue
  // linearly with a falling slope, so this ends.
  const double dir = f0 > 0.0 ? 1.0 : -1.0;
  double step = std::max(std::abs(dir > 0 ? strain_.back() : strain_.front()), 1e-3);
  double lo = 0.0, flo = f0, hi = dir * step, fhi = f(hi);
  for (int k = 0; k < 200 && (fhi > 0.0) == (flo > 0.0) && fhi != 0.0; ++k) {
    lo = hi;
    flo = fhi;
    step *= 2.0;
    hi = dir * step;
    fhi = f(hi);
  }
  return root_or_closest_end(f, lo, hi, flo, fhi);
}

}  // namespace sb::est::softarm
