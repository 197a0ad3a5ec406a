#include "estimators/softarm/poly_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/parse_util.hpp"  // shortest round-trip number text, shared with the readers

namespace sb::est::softarm {

namespace {

constexpr int kMaxOrder = 12;

void check_order(int order, const char* what) {
  if (order < 0 || order > kMaxOrder) {
    throw InputError(std::string(what) + ": order " + std::to_string(order) + " is outside 0 .. " +
                     std::to_string(kMaxOrder));
  }
}

void check_samples(const std::vector<const std::vector<double>*>& columns,
                   const std::vector<const char*>& names, const char* what) {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c]->size() != columns[0]->size()) {
      throw InputError(std::string(what) + ": " + std::to_string(columns[c]->size()) + " " +
                       names[c] + " values for " + std::to_string(columns[0]->size()) + " " +
                       names[0] + " values; expected one per sample");
    }
    for (std::size_t i = 0; i < columns[c]->size(); ++i) {
      if (!std::isfinite((*columns[c])[i])) {
        throw InputError(std::string(what) + ": " + names[c] + " of sample " + std::to_string(i) +
                         " is " + io::detail::to_text((*columns[c])[i]) +
                         "; expected a finite number");
      }
    }
  }
}

// The range of v onto [-1, 1]; a single value maps to 0.
InputScaling scaling_of(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  InputScaling s;
  s.center = 0.5 * (*lo + *hi);
  s.scale = *hi > *lo ? 0.5 * (*hi - *lo) : 1.0;
  return s;
}

std::size_t distinct(const std::vector<double>& v) {
  return std::set<double>(v.begin(), v.end()).size();
}

// Least squares A c = b with a rank check; under-determined is an InputError.
std::vector<double> solve_least_squares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                        const std::string& what) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < a.cols()) {
    throw InputError(what + ": under-determined: the samples fix only " +
                     std::to_string(qr.rank()) + " of the " + std::to_string(a.cols()) +
                     " coefficients; add samples that spread over more curvatures");
  }
  const Eigen::VectorXd c = qr.solve(b);
  return std::vector<double>(c.data(), c.data() + c.size());
}

double horner(const std::vector<double>& c, double z) {
  double u = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) u = u * z + *it;
  return u;
}

// Whitespace tokens with a cursor that names its position in errors.
class Tokens {
 public:
  Tokens(const std::string& text, std::string where) : where_(std::move(where)) {
    std::istringstream in(text);
    for (std::string t; in >> t;) tokens_.push_back(t);
  }
  InputError error(const std::string& expected) const {
    const std::string got = next_ < tokens_.size() ? "'" + tokens_[next_] + "'" : "the end";
    return InputError(where_ + ": token " + std::to_string(next_ + 1) + ": expected " + expected +
                      ", got " + got);
  }
  void keyword(const char* word) {
    if (next_ >= tokens_.size() || tokens_[next_] != word) {
      throw error(std::string("'") + word + "'");
    }
    ++next_;
  }
  double number() {
    double v = 0.0;
    if (next_ < tokens_.size()) {
      const std::string& t = tokens_[next_];
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(v)) {
        ++next_;
        return v;
      }
    }
    throw error("a finite number");
  }
  int integer(int lo, int hi) {
    const double v = number();
    --next_;
    if (v != std::floor(v) || v < lo || v > hi) {
      throw error("an integer in " + std::to_string(lo) + " .. " + std::to_string(hi));
    }
    ++next_;
    return static_cast<int>(v);
  }
  double positive() {
    const double v = number();
    if (!(v > 0.0)) {
      --next_;
      throw error("a positive scale");
    }
    return v;
  }
  void end() const {
    if (next_ != tokens_.size()) throw error("the end of the text");
  }

 private:
  std::string where_;
  std::vector<std::string> tokens_;
  std::size_t next_ = 0;
};

}  // namespace

// --- PolynomialCurve -------------------------------------------------------------------------

PolynomialCurve::PolynomialCurve(InputScaling curvature, std::vector<double> coefficients)
    : scaling_(curvature), coefficients_(std::move(coefficients)) {}

PolynomialCurve PolynomialCurve::fit(const std::vector<double>& curvature_per_m,
                                     const std::vector<double>& pressure_psi, int order) {
  const char* what = "polynomial curve fit";
  check_order(order, what);
  check_samples({&curvature_per_m, &pressure_psi}, {"curvature", "pressure"}, what);
  const std::size_t terms = static_cast<std::size_t>(order) + 1;
  const std::size_t unique = distinct(curvature_per_m);
  if (unique < terms) {
    throw InputError(std::string(what) +
                     ": under-determined: " + std::to_string(curvature_per_m.size()) +
                     " samples with " + std::to_string(unique) +
                     " distinct curvatures cannot fix the " + std::to_string(terms) +
                     " coefficients of an order-" + std::to_string(order) + " polynomial");
  }
  const InputScaling s = scaling_of(curvature_per_m);
  const auto n = static_cast<Eigen::Index>(curvature_per_m.size());
  Eigen::MatrixXd a(n, static_cast<Eigen::Index>(terms));
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double z = s(curvature_per_m[static_cast<std::size_t>(i)]);
    double zk = 1.0;
    for (std::size_t k = 0; k < terms; ++k, zk *= z) a(i, static_cast<Eigen::Index>(k)) = zk;
    b(i) = pressure_psi[static_cast<std::size_t>(i)];
  }
  return PolynomialCurve(s, solve_least_squares(a, b, what));
}

double PolynomialCurve::operator()(double curvature_per_m) const {
  return horner(coefficients_, scaling_(curvature_per_m));
}

std::vector<double> PolynomialCurve::raw_coefficients() const {
  // u = sum_k c_k ((kappa - m) / s)^k, expanded binomially.
  const std::size_t n = coefficients_.size();
  std::vector<double> a(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double ck = coefficients_[k] / std::pow(scaling_.scale, static_cast<double>(k));
    double binom = 1.0;  // C(k, j)
    for (std::size_t j = 0; j <= k; ++j) {
      a[j] += ck * binom * std::pow(-scaling_.center, static_cast<double>(k - j));
      binom = binom * static_cast<double>(k - j) / static_cast<double>(j + 1);
    }
  }
  return a;
}

std::string PolynomialCurve::to_string() const {
  std::string out = "poly1 order " + std::to_string(order()) + " center ";
  io::detail::append_shortest(out, scaling_.center);
  out += " scale ";
  io::detail::append_shortest(out, scaling_.scale);
  out += " coefficients";
  for (double c : coefficients_) {
    out += ' ';
    io::detail::append_shortest(out, c);
  }
  return out;
}

PolynomialCurve PolynomialCurve::from_string(const std::string& text, const std::string& where) {
  Tokens t(text, where);
  t.keyword("poly1");
  t.keyword("order");
  const int order = t.integer(0, kMaxOrder);
  InputScaling s;
  t.keyword("center");
  s.center = t.number();
  t.keyword("scale");
  s.scale = t.positive();
  t.keyword("coefficients");
  std::vector<double> c(static_cast<std::size_t>(order) + 1);
  for (double& v : c) v = t.number();
  t.end();
  return PolynomialCurve(s, std::move(c));
}

// --- PolynomialSurface -----------------------------------------------------------------------

PolynomialSurface::PolynomialSurface(int load_order, int order, InputScaling load,
                                     InputScaling curvature, std::vector<double> coefficients)
    : load_order_(load_order),
      order_(order),
      load_(load),
      curvature_(curvature),
      coefficients_(std::move(coefficients)) {
  if (load_order < 0 || order < load_order || order > kMaxOrder ||
      coefficients_.size() != static_cast<std::size_t>(term_count(load_order, order))) {
    throw std::invalid_argument(
        "polynomial surface: load order " + std::to_string(load_order) + ", order " +
        std::to_string(order) + " and " + std::to_string(coefficients_.size()) +
        " coefficients do not agree (0 <= load order <= order <= " + std::to_string(kMaxOrder) +
        ")");
  }
}

int PolynomialSurface::term_count(int load_order, int order) {
  int n = 0;
  for (int a = 0; a <= load_order; ++a) n += order - a + 1;
  return n;
}

PolynomialSurface PolynomialSurface::fit(const std::vector<double>& load_state,
                                         const std::vector<double>& curvature_per_m,
                                         const std::vector<double>& pressure_psi, int order) {
  const char* what = "polynomial surface fit";
  check_order(order, what);
  check_samples({&load_state, &curvature_per_m, &pressure_psi},
                {"load state", "curvature", "pressure"}, what);
  if (load_state.empty()) throw InputError(std::string(what) + ": no samples");
  const int load_order = std::min(order, static_cast<int>(distinct(load_state)) - 1);
  const int terms = term_count(load_order, order);
  if (load_state.size() < static_cast<std::size_t>(terms)) {
    throw InputError(std::string(what) + ": under-determined: " +
                     std::to_string(load_state.size()) + " samples cannot fix the " +
                     std::to_string(terms) + " coefficients of the surface (load order " +
                     std::to_string(load_order) + ", order " + std::to_string(order) + ")");
  }
  const InputScaling ls = scaling_of(load_state);
  const InputScaling ks = scaling_of(curvature_per_m);
  const auto n = static_cast<Eigen::Index>(load_state.size());
  Eigen::MatrixXd a(n, terms);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double zs = ls(load_state[k]), zk = ks(curvature_per_m[k]);
    Eigen::Index col = 0;
    double za = 1.0;
    for (int p = 0; p <= load_order; ++p, za *= zs) {
      double zb = za;
      for (int q = 0; q <= order - p; ++q, zb *= zk) a(i, col++) = zb;
    }
    b(i) = pressure_psi[k];
  }
  return PolynomialSurface(load_order, order, ls, ks, solve_least_squares(a, b, what));
}

double PolynomialSurface::operator()(double load_state, double curvature_per_m) const {
  const double zs = load_(load_state), zk = curvature_(curvature_per_m);
  double u = 0.0, za = 1.0;
  std::size_t col = 0;
  for (int p = 0; p <= load_order_; ++p, za *= zs) {
    const int m = order_ - p;
    std::vector<double>::const_iterator first =
        coefficients_.begin() + static_cast<std::ptrdiff_t>(col);
    double v = 0.0;
    for (int q = m; q >= 0; --q) v = v * zk + first[q];
    u += za * v;
    col += static_cast<std::size_t>(m + 1);
  }
  return u;
}

std::string PolynomialSurface::to_string() const {
  std::string out =
      "poly2 load_order " + std::to_string(load_order_) + " order " + std::to_string(order_);
  const std::pair<const char*, double> fields[] = {{" load_center ", load_.center},
                                                   {" load_scale ", load_.scale},
                                                   {" curvature_center ", curvature_.center},
                                                   {" curvature_scale ", curvature_.scale}};
  for (const auto& [name, v] : fields) {
    out += name;
    io::detail::append_shortest(out, v);
  }
  out += " coefficients";
  for (double c : coefficients_) {
    out += ' ';
    io::detail::append_shortest(out, c);
  }
  return out;
}

PolynomialSurface PolynomialSurface::from_string(const std::string& text,
                                                 const std::string& where) {
  Tokens t(text, where);
  t.keyword("poly2");
  t.keyword("load_order");
  const int load_order = t.integer(0, kMaxOrder);
  t.keyword("order");
  const int order = t.integer(load_order, kMaxOrder);
  InputScaling ls, ks;
  t.keyword("load_center");
  ls.center = t.number();
  t.keyword("load_scale");
  ls.scale = t.positive();
  t.keyword("curvature_center");
  ks.center = t.number();
  t.keyword("curvature_scale");
  ks.scale = t.positive();
  t.keyword("coefficients");
  std::vector<double> c(static_cast<std::size_t>(term_count(load_order, order)));
  for (double& v : c) v = t.number();
  t.end();
  return PolynomialSurface(load_order, order, ls, ks, std::move(c));
}

double load_state_number(const std::string& load_state) {
  if (load_state == "none") return 0.0;
  double sum = 0.0;
  std::size_t begin = 0;
  while (begin <= load_state.size()) {
    const std::size_t end = std::min(load_state.find('-', begin), load_state.size());
    const std::string part = load_state.substr(begin, end - begin);
    if (part.empty() || part.size() > 5 ||
        part.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError("load state '" + load_state + "': '" + part +
                       "' is not a width in mm; expected 'none' or widths such as 65-50");
    }
    sum += std::stod(part);
    begin = end + 1;
  }
  return sum;
}

}  // namespace sb::est::softarm
