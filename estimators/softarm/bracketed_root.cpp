#include "estimators/softarm/bracketed_root.hpp"

#include <algorithm>
#include <boost/math/policies/policy.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

namespace sb::est::softarm {

namespace {

// The bracket is checked before Boost sees it; anything Boost still objects to throws.
using Policy = boost::math::policies::policy<
    boost::math::policies::domain_error<boost::math::policies::throw_on_error>>;

}  // namespace

double bracketed_root(const std::function<double(double)>& f, double a, double b, double fa,
                      double fb, const BracketOptions& options) {
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  if ((fa > 0.0) == (fb > 0.0)) {
    throw std::invalid_argument("bracketed_root: f(a) and f(b) have the same sign");
  }
  if (b < a) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  // Boost's final bracket has at each end the last point it evaluated on that side of the root:
  // keep their values, so that the end with the smaller |f| is picked without evaluating f again.
  double lo = a, flo = fa, hi = b, fhi = fb;  // lo on f(a)'s side of the root, hi on f(b)'s
  const auto g = [&](double x) {
    const double v = f(x);
    if (v != 0.0 && (v > 0.0) == (fa > 0.0)) {
      lo = x;
      flo = v;
    } else {
      hi = x;
      fhi = v;
    }
    return v;
  };
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const auto small_enough = [&](double x0, double x1) {
    return std::abs(x1 - x0) <=
           4.0 * kEps * std::max(std::abs(x0), std::abs(x1)) + options.x_tolerance;
  };
  std::uintmax_t evaluations = static_cast<std::uintmax_t>(std::max(options.max_iterations, 1));
  const auto [x0, x1] =
      boost::math::tools::toms748_solve(g, a, b, fa, fb, small_enough, evaluations, Policy());
  if (x0 == x1) return x0;  // f is 0 there
  const double f0 = x0 == lo ? flo : f(x0);
  const double f1 = x1 == hi ? fhi : f(x1);
  return std::abs(f0) <= std::abs(f1) ? x0 : x1;
}

double root_or_closest_end(const std::function<double(double)>& f, double a, double b, double fa,
                           double fb, const BracketOptions& options) {
  if (fa == 0.0 || fb == 0.0 || (fa > 0.0) != (fb > 0.0)) {
    return bracketed_root(f, a, b, fa, fb, options);
  }
  return std::abs(fa) <= std::abs(fb) ? a : b;
}

}  // namespace sb::est::softarm
