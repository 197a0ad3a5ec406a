// Root of a scalar function inside a sign-changing bracket: Boost.Math's TOMS 748 (Alefeld, Potra
// and Shi 1995; cubic inverse interpolation, double-length secant steps and bisection). It cannot
// diverge: every step keeps a bracket, and the bracket at least halves every few steps. The
// quasistatic model solves its equilibrium with nested calls of it. What is ours is the calling
// convention: brackets in either order, the end with the smaller |f| as the answer, and a variant
// that accepts the brackets round-off spoils.
#pragma once

#include <functional>

namespace sb::est::softarm {

struct BracketOptions {
  double x_tolerance = 0.0;  // absolute; 0 asks for the bracket to shrink to round-off
  int max_iterations = 200;  // evaluations of f; far more than round-off needs (about 20)
};

// A root of f between a and b (either order) where f(a) and f(b) differ in sign (or one is 0); fa
// and fb are f(a) and f(b), already evaluated. Returns the end of the final bracket with the
// smaller |f|. Throws std::invalid_argument when f(a) and f(b) have the same sign (the caller's
// bracketing is wrong, not the user's input).
double bracketed_root(const std::function<double(double)>& f, double a, double b, double fa,
                      double fb, const BracketOptions& options = {});

// bracketed_root where f changes sign between a and b; otherwise the end with the smaller |f|. For
// brackets that the mathematics guarantees but round-off can spoil when f is tiny at both ends
// (the quasistatic balances at pressures of a micro-psi): never throws.
double root_or_closest_end(const std::function<double(double)>& f, double a, double b, double fa,
                           double fb, const BracketOptions& options = {});

}  // namespace sb::est::softarm
