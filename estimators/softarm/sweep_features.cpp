#include "estimators/softarm/sweep_features.hpp"

#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/parse_util.hpp"

namespace sb::est {

void check_sweep_feature_options(const SweepFeatureOptions& o) {
  if (o.steps < 2 || o.steps > 100000) {
    throw std::invalid_argument("sweep features: steps " + std::to_string(o.steps) +
                                " not in [2, 100000]");
  }
  if (!(o.pressure_scale_psi > 0 && std::isfinite(o.pressure_scale_psi)) ||
      !(o.curvature_scale_per_m > 0 && std::isfinite(o.curvature_scale_per_m))) {
    throw std::invalid_argument("sweep features: pressure and curvature scales must be positive");
  }
  if (o.segment < 0) {
    throw std::invalid_argument("sweep features: segment " + std::to_string(o.segment) + " < 0");
  }
}

SweepSequence sweep_features(const ArmLog& sweep, const SweepFeatureOptions& o,
                             const std::string& where) {
  check_sweep_feature_options(o);
  const std::size_t n = sweep.samples.size();
  // A sample read from a file is named by its line too.
  const auto fail = [&](std::size_t i, const std::string& why) {
    const std::string line =
        i < sweep.sample_lines.size() ? ":" + std::to_string(sweep.sample_lines[i]) : "";
    return InputError(where + line + ": sample " + std::to_string(i) + ": " + why);
  };
  if (n < 2) {
    throw InputError(where + ": a sweep needs at least 2 samples, it has " + std::to_string(n));
  }
  const auto actuator = static_cast<std::size_t>(2 * o.segment);
  const auto segment = static_cast<std::size_t>(o.segment);
  std::vector<double> t(n), u(n), k(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ArmSample& s = sweep.samples[i];
    if (s.pressure_psi.size() <= actuator) {
      throw fail(i, "has " + std::to_string(s.pressure_psi.size()) +
                        " actuator pressures; the swept lift actuator is number " +
                        std::to_string(actuator));
    }
    if (s.curvature_per_m.size() <= segment) {
      throw fail(i, "has " + std::to_string(s.curvature_per_m.size()) +
                        " segment curvatures; the swept segment is number " +
                        std::to_string(segment));
    }
    t[i] = s.stamp_s;
    u[i] = s.pressure_psi[actuator];
    k[i] = s.curvature_per_m[segment];
    if (!std::isfinite(t[i]) || !std::isfinite(u[i]) || !std::isfinite(k[i])) {
      throw fail(i, "time, pressure or curvature is not finite");
    }
    // The network reads floats: a value beyond one once scaled is named here, where it is, not
    // in the resampling below, between two samples.
    if (!std::isfinite(static_cast<float>(u[i] / o.pressure_scale_psi))) {
      throw fail(i, "pressure " + io::detail::to_text(u[i]) +
                        " psi is too large for the network's inputs");
    }
    if (!std::isfinite(static_cast<float>(k[i] / o.curvature_scale_per_m))) {
      throw fail(i, "curvature " + io::detail::to_text(k[i]) +
                        " 1/m is too large for the network's inputs");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw fail(i, "time " + std::to_string(t[i]) + " s does not follow " +
                        std::to_string(t[i - 1]) + " s; expected increasing time stamps");
    }
  }

  SweepSequence out;
  out.steps = o.steps;
  out.values.resize(static_cast<std::size_t>(o.steps) * kSweepFeatureCount);
  std::size_t j = 0;  // t[j] <= tk < t[j + 1] while walking forward
  for (int step = 0; step < o.steps; ++step) {
    double pu = u[n - 1], pk = k[n - 1];
    if (step < o.steps - 1) {
      const double tk = t[0] + (t[n - 1] - t[0]) * step / (o.steps - 1);
      while (j + 2 < n && t[j + 1] <= tk) ++j;
      const double a = (tk - t[j]) / (t[j + 1] - t[j]);
      pu = u[j] + a * (u[j + 1] - u[j]);
      pk = k[j] + a * (k[j + 1] - k[j]);
    }
    const auto fu = static_cast<float>(pu / o.pressure_scale_psi);
    const auto fk = static_cast<float>(pk / o.curvature_scale_per_m);
    if (!std::isfinite(fu) || !std::isfinite(fk)) {
      const std::size_t i = step < o.steps - 1 ? j : n - 1;
      throw fail(i, "pressure " + std::to_string(u[i]) + " psi or curvature " +
                        std::to_string(k[i]) +
                        " 1/m (or the next sample's) is too large for the network's inputs");
    }
    out.values[static_cast<std::size_t>(2 * step)] = fu;
    out.values[static_cast<std::size_t>(2 * step + 1)] = fk;
  }
  return out;
}

}  // namespace sb::est
