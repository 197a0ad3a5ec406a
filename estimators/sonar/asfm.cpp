#include "estimators/sonar/asfm.hpp"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "core/geometry/sonar_polar.hpp"
#include "core/metrics/umeyama.hpp"

namespace sb::est {

namespace {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// h(b, l) - m of eq. 5.1 for one click, whitened. The bearing residual is the signed angle from
// the measured to the predicted direction in the sonar's XY plane, atan2 of their cross and dot
// products, so it is wrapped to (-pi, pi] and smooth everywhere except at the sonar's origin.
struct BearingRangeFactor {
  double range_m, cos_b, sin_b, inv_sigma_r, inv_sigma_b;

  template <typename T>
  bool operator()(const T* q_ws, const T* t_ws, const T* l_w, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_ws);
    const Eigen::Map<const Vec3<T>> t(t_ws), l(l_w);
    const Vec3<T> p = q.conjugate() * (l - t);  // p = R^T (l - t)
    residual[0] = (p.norm() - T(range_m)) * T(inv_sigma_r);
    residual[1] = atan2(p.y() * T(cos_b) - p.x() * T(sin_b), p.x() * T(cos_b) + p.y() * T(sin_b)) *
                  T(inv_sigma_b);
    return true;
  }
};

// The sonar only sees within its vertical aperture: a click's landmark lies at an elevation
// |phi| <= limit in that frame. Zero inside, a whitened excess outside: a one-sided soft bound that
// keeps an elevation the parallax leaves loose from sliding out of the beam.
struct ApertureFactor {
  double limit_rad, inv_sigma;

  template <typename T>
  bool operator()(const T* q_ws, const T* t_ws, const T* l_w, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_ws);
    const Eigen::Map<const Vec3<T>> t(t_ws), l(l_w);
    const Vec3<T> p = q.conjugate() * (l - t);
    const T horizontal = sqrt(p.x() * p.x() + p.y() * p.y() + T(1e-12));
    const T phi = atan2(p.z(), horizontal);
    const T excess = (phi > T(0) ? phi : -phi) - T(limit_rad);
    residual[0] = excess > T(0) ? excess * T(inv_sigma) : T(0);
    return true;
  }
};

// g(b_i, b_i-1) - u_i: the relative pose T_a^-1 T_b against the one from navigation, rotation as
// twice the vector part of the error quaternion (the rotation vector for small errors),
// translation in the frame of pose a.
struct OdometryFactor {
  Eigen::Quaterniond q_ab;
  Eigen::Vector3d t_ab;
  double inv_sigma_m, inv_sigma_rad;

  template <typename T>
  bool operator()(const T* qa_p, const T* ta_p, const T* qb_p, const T* tb_p, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qa(qa_p), qb(qb_p);
    const Eigen::Map<const Vec3<T>> ta(ta_p), tb(tb_p);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    const Eigen::Quaternion<T> q_est = qa_inv * qb;
    const Vec3<T> t_est = qa_inv * (tb - ta);
    const Eigen::Quaternion<T> dq = q_ab.template cast<T>().conjugate() * q_est;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r.template head<3>() = (t_est - t_ab.template cast<T>()) * T(inv_sigma_m);
    r.template tail<3>() = T(2.0) * dq.vec() * T(inv_sigma_rad);
    return true;
  }
};

// |b_0 - prior|: translation in world axes, rotation as in OdometryFactor.
struct PriorFactor {
  Eigen::Quaterniond q_prior;
  Eigen::Vector3d t_prior;
  double inv_sigma_m, inv_sigma_rad;

  template <typename T>
  bool operator()(const T* q_p, const T* t_p, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_p);
    const Eigen::Map<const Vec3<T>> t(t_p);
    const Eigen::Quaternion<T> dq = q_prior.template cast<T>().conjugate() * q;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r.template head<3>() = (t - t_prior.template cast<T>()) * T(inv_sigma_m);
    r.template tail<3>() = T(2.0) * dq.vec() * T(inv_sigma_rad);
    return true;
  }
};

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument("solve_asfm: option " + std::string(name) + " = " +
                                std::to_string(value) + "; expected a finite value > 0");
  }
}

void require_non_negative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument("solve_asfm: option " + std::string(name) + " = " +
                                std::to_string(value) + "; expected a finite value >= 0");
  }
}

void check_options(const AsfmOptions& o) {
  require_positive(o.prior_sigma_m, "prior_sigma_m");
  require_positive(o.prior_sigma_rad, "prior_sigma_rad");
  require_positive(o.odometry_sigma_m, "odometry_sigma_m");
  require_positive(o.odometry_sigma_rad, "odometry_sigma_rad");
  require_non_negative(o.odometry_sigma_m_per_m, "odometry_sigma_m_per_m");
  require_non_negative(o.odometry_sigma_rad_per_m, "odometry_sigma_rad_per_m");
  require_positive(o.range_sigma_m, "range_sigma_m");
  require_positive(o.bearing_sigma_rad, "bearing_sigma_rad");
  require_non_negative(o.click_huber_sigmas, "click_huber_sigmas");
  require_non_negative(o.elevation_limit_rad, "elevation_limit_rad");
  require_positive(o.elevation_limit_sigma_rad, "elevation_limit_sigma_rad");
  if (o.initial_elevations_rad.empty()) {
    throw std::invalid_argument("solve_asfm: option initial_elevations_rad is empty");
  }
  for (double e : o.initial_elevations_rad) {
    if (!std::isfinite(e) || std::abs(e) >= 1.5) {
      throw std::invalid_argument("solve_asfm: option initial_elevations_rad holds " +
                                  std::to_string(e) + "; expected finite values within +-1.5 rad");
    }
  }
  if (o.max_iterations < 1) {
    throw std::invalid_argument("solve_asfm: option max_iterations = " +
                                std::to_string(o.max_iterations) + "; expected >= 1");
  }
  require_positive(o.function_tolerance, "function_tolerance");
  if (o.threads < 1) {
    throw std::invalid_argument("solve_asfm: option threads = " + std::to_string(o.threads) +
                                "; expected >= 1");
  }
}

// Validates the clicks and returns, per landmark id, the number of frames that see it.
std::map<int, int> count_views(const std::vector<AsfmFrame>& frames) {
  if (frames.empty()) throw std::invalid_argument("solve_asfm: no frames");
  std::map<int, int> views;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& clicks = frames[i].clicks;
    const std::string where = "solve_asfm: frame " + std::to_string(i);
    if (clicks.empty()) {
      throw std::invalid_argument(where + " has no clicks; pass annotated frames only");
    }
    std::set<int> seen;
    for (std::size_t k = 0; k < clicks.size(); ++k) {
      const SonarClick& c = clicks[k];
      const std::string click = where + " click " + std::to_string(k) + ": ";
      if (c.feature < 0) {
        throw std::invalid_argument(click + "feature id " + std::to_string(c.feature) +
                                    "; expected a landmark id >= 0");
      }
      if (!std::isfinite(c.range_m) || c.range_m <= 0.0) {
        throw std::invalid_argument(click + "range " + std::to_string(c.range_m) +
                                    " m; expected a finite range > 0");
      }
      if (!std::isfinite(c.bearing_rad)) {
        throw std::invalid_argument(click + "bearing is not finite");
      }
      if (!seen.insert(c.feature).second) {
        throw std::invalid_argument(click + "feature " + std::to_string(c.feature) +
                                    " is clicked twice in the same frame");
      }
      ++views[c.feature];
    }
  }
  return views;
}

// Validates the frames against eq. 5.2 and returns the single-view landmarks to drop (throws when
// there are some and dropping is off).
std::set<int> checked_dropped_landmarks(const std::vector<AsfmFrame>& frames,
                                        const AsfmOptions& options) {
  const std::map<int, int> views = count_views(frames);
  std::set<int> dropped;
  for (const auto& [id, n] : views) {
    if (n >= 2) continue;
    if (!options.drop_single_view_landmarks) {
      throw std::invalid_argument(
          "solve_asfm: landmark " + std::to_string(id) +
          " is seen in 1 frame only; its elevation is not observable (click it in a second frame "
          "or set drop_single_view_landmarks)");
    }
    dropped.insert(id);
  }
  const int n = static_cast<int>(frames.size());
  const int m = static_cast<int>(views.size() - dropped.size());
  if (m <= 3) {
    throw std::invalid_argument("solve_asfm: m = " + std::to_string(m) +
                                " landmarks seen in 2 or more frames; ASFM needs m >= 4 (the bound "
                                "n >= (3m - 6) / (2m - 6) has no solution for m <= 3)");
  }
  const int bound = min_frames_for_reconstruction(m);
  if (n < bound) {
    throw std::invalid_argument("solve_asfm: n = " + std::to_string(n) +
                                " frames for m = " + std::to_string(m) +
                                " landmarks; eq. 5.2 needs n >= " + std::to_string(bound) +
                                " ((3m - 6) / (2m - 6) rounded up)");
  }
  return dropped;
}

}  // namespace

int min_frames_for_reconstruction(int landmarks) {
  if (landmarks <= 3) {
    throw std::invalid_argument(
        "min_frames_for_reconstruction: m = " + std::to_string(landmarks) +
        " landmarks; n >= (3m - 6) / (2m - 6) has no solution for m <= 3 (each frame adds 6 "
        "pose unknowns and at most 2m <= 6 measurements): annotate at least 4 features");
  }
  const int num = 3 * landmarks - 6, den = 2 * landmarks - 6;
  return (num + den - 1) / den;
}

namespace {

// One Levenberg-Marquardt solve with every landmark started at `elevation_rad` in its first view.
AsfmResult solve_from(const std::vector<AsfmFrame>& frames, const AsfmOptions& options,
                      const std::set<int>& dropped, double elevation_rad) {
  const auto start = std::chrono::steady_clock::now();
  AsfmResult result;
  result.dropped_landmarks.assign(dropped.begin(), dropped.end());
  const int n = static_cast<int>(frames.size());

  // Parameters: per frame a unit quaternion (x, y, z, w, Eigen's order) and a translation.
  std::vector<Eigen::Quaterniond> q(frames.size());
  std::vector<Eigen::Vector3d> t(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    q[i] = Eigen::Quaterniond(frames[i].nav_pose.linear()).normalized();
    t[i] = frames[i].nav_pose.translation();
  }
  // Landmarks at one elevation (0 in the seed, section 5.2.5) in their first view.
  for (const AsfmFrame& f : frames) {
    for (const SonarClick& c : f.clicks) {
      if (dropped.count(c.feature) || result.landmarks.count(c.feature)) continue;
      result.landmarks[c.feature] =
          f.nav_pose * geom::sonar_point(c.range_m, c.bearing_rad, elevation_rad);
    }
  }
  result.initial_landmarks = result.landmarks;
  const int m = static_cast<int>(result.landmarks.size());

  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    problem.AddParameterBlock(q[i].coeffs().data(), 4, new ceres::EigenQuaternionManifold);
    problem.AddParameterBlock(t[i].data(), 3);
  }

  const geom::Pose& nav0 = frames[0].nav_pose;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PriorFactor, 6, 4, 3>(new PriorFactor{
          q[0], nav0.translation(), 1.0 / options.prior_sigma_m, 1.0 / options.prior_sigma_rad}),
      nullptr, q[0].coeffs().data(), t[0].data());

  for (std::size_t i = 1; i < frames.size(); ++i) {
    const geom::Pose rel = geom::between(frames[i - 1].nav_pose, frames[i].nav_pose);
    const double d = rel.translation().norm();
    const double sm = std::hypot(options.odometry_sigma_m, options.odometry_sigma_m_per_m * d);
    const double sr = std::hypot(options.odometry_sigma_rad, options.odometry_sigma_rad_per_m * d);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<OdometryFactor, 6, 4, 3, 4, 3>(new OdometryFactor{
            Eigen::Quaterniond(rel.linear()).normalized(), rel.translation(), 1.0 / sm, 1.0 / sr}),
        nullptr, q[i - 1].coeffs().data(), t[i - 1].data(), q[i].coeffs().data(), t[i].data());
  }

  // One loss shared by all click factors; the problem deletes it once (it counts references).
  ceres::LossFunction* loss = nullptr;
  if (options.click_huber_sigmas > 0.0) loss = new ceres::HuberLoss(options.click_huber_sigmas);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    for (const SonarClick& c : frames[i].clicks) {
      if (dropped.count(c.feature)) continue;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<BearingRangeFactor, 2, 4, 3, 3>(
              new BearingRangeFactor{c.range_m, std::cos(c.bearing_rad), std::sin(c.bearing_rad),
                                     1.0 / options.range_sigma_m, 1.0 / options.bearing_sigma_rad}),
          loss, q[i].coeffs().data(), t[i].data(), result.landmarks[c.feature].data());
      if (options.elevation_limit_rad > 0.0) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<ApertureFactor, 1, 4, 3, 3>(new ApertureFactor{
                options.elevation_limit_rad, 1.0 / options.elevation_limit_sigma_rad}),
            nullptr, q[i].coeffs().data(), t[i].data(), result.landmarks[c.feature].data());
      }
    }
  }

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // Landmarks are eliminated (Schur complement); the reduced pose system is small and dense for
  // the few frames ASFM is given, sparse for long streams.
  const bool sparse =
      n > 40 && ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE);
  solver.linear_solver_type = sparse ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.num_threads = options.threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;

  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  result.poses.resize(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    result.poses[i] = geom::Pose::Identity();
    result.poses[i].linear() = q[i].normalized().toRotationMatrix();
    result.poses[i].translation() = t[i];
  }
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  result.iterations = static_cast<int>(summary.iterations.size());
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.frames = n;
  result.landmark_count = m;
  result.report = summary.BriefReport();
  result.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

AsfmResult solve_asfm(const std::vector<AsfmFrame>& frames, const AsfmOptions& options) {
  check_options(options);
  const std::set<int> dropped = checked_dropped_landmarks(frames, options);
  // A point at +phi and at -phi gives the same click in one view; only parallax tells them
  // apart, and a start at 0 lies between the two basins. Every start is solved and the lowest
  // cost kept.
  AsfmResult best;
  double seconds = 0.0;
  bool first = true;
  for (double elevation : options.initial_elevations_rad) {
    AsfmResult r = solve_from(frames, options, dropped, elevation);
    seconds += r.solve_s;
    if (first || r.final_cost < best.final_cost) best = std::move(r);
    first = false;
  }
  best.solve_s = seconds;
  return best;
}

double dimension_sse_cm2(const std::map<int, Eigen::Vector3d>& estimated,
                         const std::vector<KnownDistance>& known) {
  if (known.empty()) throw std::invalid_argument("dimension_sse_cm2: no known distances");
  double sse = 0.0;
  for (const KnownDistance& k : known) {
    const auto a = estimated.find(k.a), b = estimated.find(k.b);
    if (a == estimated.end() || b == estimated.end()) {
      throw std::invalid_argument(
          "dimension_sse_cm2: known distance between landmarks " + std::to_string(k.a) + " and " +
          std::to_string(k.b) + ", but landmark " +
          std::to_string(a == estimated.end() ? k.a : k.b) + " is not estimated");
    }
    const double e_cm = 100.0 * ((a->second - b->second).norm() - k.distance_m);
    sse += e_cm * e_cm;
  }
  return sse;
}

double dimension_sse_cm2(const std::map<int, Eigen::Vector3d>& estimated,
                         const std::map<int, Eigen::Vector3d>& truth) {
  std::vector<int> shared;
  for (const auto& [id, p] : truth) {
    if (estimated.count(id)) shared.push_back(id);
  }
  if (shared.size() < 2) {
    throw std::invalid_argument("dimension_sse_cm2: " + std::to_string(shared.size()) +
                                " landmarks are both estimated and true; need at least 2");
  }
  std::vector<KnownDistance> known;
  for (std::size_t i = 0; i < shared.size(); ++i) {
    for (std::size_t j = i + 1; j < shared.size(); ++j) {
      known.push_back({shared[i], shared[j], (truth.at(shared[i]) - truth.at(shared[j])).norm()});
    }
  }
  return dimension_sse_cm2(estimated, known);
}

LandmarkError landmark_error(const std::map<int, Eigen::Vector3d>& estimated,
                             const std::map<int, Eigen::Vector3d>& truth) {
  std::vector<int> shared;
  for (const auto& [id, p] : truth) {
    if (estimated.count(id)) shared.push_back(id);
  }
  if (shared.empty()) {
    throw std::invalid_argument("landmark_error: no landmark is both estimated and true");
  }
  const auto n = static_cast<Eigen::Index>(shared.size());
  Eigen::Matrix3Xd est(3, n), ref(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    est.col(i) = estimated.at(shared[static_cast<std::size_t>(i)]);
    ref.col(i) = truth.at(shared[static_cast<std::size_t>(i)]);
  }
  const metrics::Alignment align = metrics::umeyama_alignment(est, ref, false);
  LandmarkError e;
  e.matched = static_cast<int>(n);
  double sum = 0.0, sum_aligned = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d = (est.col(i) - ref.col(i)).norm();
    const double da = (align.apply(est.col(i)) - ref.col(i)).norm();
    sum += d * d;
    sum_aligned += da * da;
    e.max_m = std::max(e.max_m, d);
    e.max_aligned_m = std::max(e.max_aligned_m, da);
  }
  e.rms_m = std::sqrt(sum / static_cast<double>(n));
  e.rms_aligned_m = std::sqrt(sum_aligned / static_cast<double>(n));
  return e;
}

}  // namespace sb::est
