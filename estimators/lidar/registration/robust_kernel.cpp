#include "estimators/lidar/registration/robust_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sb::est {

double robust_weight(RobustKernel kernel, double residual, double scale) {
  const double u = residual / scale;
  const double u2 = u * u;
  switch (kernel) {
    case RobustKernel::kNone:
      return 1.0;
    case RobustKernel::kHuber:
      return std::abs(u) <= 1.0 ? 1.0 : 1.0 / std::abs(u);
    case RobustKernel::kCauchy:
      return 1.0 / (1.0 + u2);
    case RobustKernel::kTukey: {
      if (u2 >= 1.0) return 0.0;
      const double t = 1.0 - u2;
      return t * t;
    }
    case RobustKernel::kGemanMcClure: {
      const double t = 1.0 + u2;
      return 1.0 / (t * t);
    }
    case RobustKernel::kWelsch:
      return std::exp(-u2);
  }
  return 1.0;
}

double robust_loss(RobustKernel kernel, double residual, double scale) {
  const double e2 = residual * residual;
  const double c2 = scale * scale;
  const double u2 = e2 / c2;
  switch (kernel) {
    case RobustKernel::kNone:
      return 0.5 * e2;
    case RobustKernel::kHuber: {
      const double a = std::abs(residual);
      return a <= scale ? 0.5 * e2 : scale * (a - 0.5 * scale);
    }
    case RobustKernel::kCauchy:
      return 0.5 * c2 * std::log1p(u2);
    case RobustKernel::kTukey: {
      if (u2 >= 1.0) return c2 / 6.0;
      const double t = 1.0 - u2;
      return c2 / 6.0 * (1.0 - t * t * t);
    }
    case RobustKernel::kGemanMcClure:
      return 0.5 * e2 / (1.0 + u2);
    case RobustKernel::kWelsch:
      return 0.5 * c2 * (1.0 - std::exp(-u2));
  }
  return 0.5 * e2;
}

double robust_tuning_constant(RobustKernel kernel) {
  switch (kernel) {
    case RobustKernel::kNone:
      return 1.0;
    case RobustKernel::kHuber:
      return 1.345;
    case RobustKernel::kCauchy:
      return 2.3849;
    case RobustKernel::kTukey:
      return 4.6851;
    case RobustKernel::kGemanMcClure:
      return 3.7874;
    case RobustKernel::kWelsch:
      return 2.9846;
  }
  return 1.0;
}

namespace {
constexpr RobustKernel kAllKernels[] = {RobustKernel::kNone,         RobustKernel::kHuber,
                                        RobustKernel::kCauchy,       RobustKernel::kTukey,
                                        RobustKernel::kGemanMcClure, RobustKernel::kWelsch};
}

std::string robust_kernel_name(RobustKernel kernel) {
  switch (kernel) {
    case RobustKernel::kNone:
      return "none";
    case RobustKernel::kHuber:
      return "huber";
    case RobustKernel::kCauchy:
      return "cauchy";
    case RobustKernel::kTukey:
      return "tukey";
    case RobustKernel::kGemanMcClure:
      return "geman-mcclure";
    case RobustKernel::kWelsch:
      return "welsch";
  }
  return "none";
}

RobustKernel parse_robust_kernel(const std::string& name) {
  std::string valid;
  for (RobustKernel k : kAllKernels) {
    if (robust_kernel_name(k) == name) return k;
    valid += (valid.empty() ? "" : ", ") + robust_kernel_name(k);
  }
  throw std::invalid_argument("unknown robust kernel '" + name + "': expected one of " + valid);
}

double mad_sigma(std::vector<double>& abs_residuals) {
  if (abs_residuals.empty()) return 0.0;
  const auto mid = abs_residuals.begin() + static_cast<std::ptrdiff_t>(abs_residuals.size() / 2);
  std::nth_element(abs_residuals.begin(), mid, abs_residuals.end());
  return 1.4826 * *mid;
}

double irls_scale(RobustKernel kernel, double sigma, int iteration,
                  const RobustScaleOptions& options) {
  const double anneal =
      std::max(1.0, options.anneal_start * std::pow(options.anneal_rate, iteration));
  return robust_tuning_constant(kernel) * std::max(sigma, options.min_sigma) * anneal;
}

}  // namespace sb::est
