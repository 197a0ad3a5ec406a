// Robust kernels (M-estimators) for registration and the robust scale of IRLS-ICP.
//
// Each kernel is a loss rho(e; c) of a residual e with scale c (in the residual's unit). The
// iteratively reweighted least squares (IRLS) step minimises sum_i w_i e_i^2 / 2 with the weight
// w(e) = rho'(e) / e of the current residuals, which has the same stationary points as
// sum_i rho(e_i) (Bergström & Edlund 2014, "Robust registration of point sets using iteratively
// reweighted least squares", Comput. Optim. Appl. 58(3); Zhang 1997, "Parameter estimation
// techniques", table 1, for the kernels).
//
//   kernel          rho(e)                                     w(e)
//   none            e^2 / 2                                    1
//   Huber           e^2/2 if |e| <= c, else c (|e| - c/2)      min(1, c / |e|)
//   Cauchy          c^2/2 log(1 + (e/c)^2)                     1 / (1 + (e/c)^2)
//   Tukey           c^2/6 (1 - (1 - (e/c)^2)^3), |e| < c       (1 - (e/c)^2)^2, 0 beyond c
//   Geman-McClure   (e^2/2) / (1 + (e/c)^2)                    1 / (1 + (e/c)^2)^2
//   Welsch          c^2/2 (1 - exp(-(e/c)^2))                  exp(-(e/c)^2)
#pragma once

#include <string>
#include <vector>

namespace sb::est {

enum class RobustKernel { kNone, kHuber, kCauchy, kTukey, kGemanMcClure, kWelsch };

// IRLS weight w(e) = rho'(e) / e, in [0, 1]. scale > 0 (ignored by kNone).
double robust_weight(RobustKernel kernel, double residual, double scale);

// Loss rho(e), in the residual's unit squared.
double robust_loss(RobustKernel kernel, double residual, double scale);

// Scale c, in units of the residuals' standard deviation, at which the kernel has 95% asymptotic
// efficiency for Gaussian residuals: Huber 1.345, Cauchy 2.3849, Tukey 4.6851, Geman-McClure
// 3.7874 (for the form above), Welsch 2.9846; 1 for kNone.
double robust_tuning_constant(RobustKernel kernel);

// "none", "huber", "cauchy", "tukey", "geman-mcclure", "welsch". Parsing throws
// std::invalid_argument naming the text and the valid names.
std::string robust_kernel_name(RobustKernel kernel);
RobustKernel parse_robust_kernel(const std::string& name);

// The annealed robust scale of IRLS-ICP. In iteration k (from 0) with residuals e_i:
//
//   sigma_k = 1.4826 * median_i |e_i|                      (MAD about 0: the standard deviation
//                                                           of Gaussian residuals, robustly)
//   c_k     = kappa * max(sigma_k, min_sigma) * max(1, anneal_start * anneal_rate^k)
//
// with kappa = robust_tuning_constant(kernel). The first iterations use a wide kernel (almost
// least squares, a wide basin while the residuals still mix misalignment and outliers); the
// factor shrinks geometrically to 1, after which c_k follows the residuals' own spread. The
// floor min_sigma keeps the weights finite when the clouds coincide.
struct RobustScaleOptions {
  // Floor of sigma_k, in the residual's unit (metres for point and plane factors). Default 0.005.
  double min_sigma = 0.005;
  // Multiplier of the scale in iteration 0. Default 4; 1 disables annealing.
  double anneal_start = 4.0;
  // Ratio of successive multipliers, in (0, 1]. Default 0.5 (4, 2, 1, 1, ...).
  double anneal_rate = 0.5;
};

// 1.4826 * median(|e|). Reorders abs_residuals (which must hold |e| values). 0 when empty.
double mad_sigma(std::vector<double>& abs_residuals);

// c_k of the schedule above from sigma_k = mad_sigma(...).
double irls_scale(RobustKernel kernel, double sigma, int iteration,
                  const RobustScaleOptions& options);

}  // namespace sb::est
