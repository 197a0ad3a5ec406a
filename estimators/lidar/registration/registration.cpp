#include "estimators/lidar/registration/registration.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <unordered_set>

#include "estimators/lidar/registration/factors.hpp"
#include "estimators/lidar/registration/kdtree.hpp"

namespace sb::est {
namespace {

constexpr std::uint32_t kNoMatch = std::numeric_limits<std::uint32_t>::max();
// Source points per reduction chunk. Fixed, so the order of the floating-point sums (within a
// chunk, then chunk by chunk) does not depend on the number of threads.
constexpr std::size_t kChunk = 512;
constexpr std::size_t kMinPoints = 6;  // six unknowns

std::string num(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("register_clouds: " + message);
}

void validate(const RegistrationOptions& o) {
  require(o.max_iterations >= 1,
          "max_iterations = " + std::to_string(o.max_iterations) + ", expected >= 1");
  require(std::isfinite(o.max_correspondence_distance_m) && o.max_correspondence_distance_m > 0,
          "max_correspondence_distance_m = " + num(o.max_correspondence_distance_m) +
              ", expected a positive distance in metres");
  require(o.translation_tolerance_m >= 0 && o.rotation_tolerance_rad >= 0,
          "translation_tolerance_m and rotation_tolerance_rad must be >= 0");
  require(o.threads >= 1, "threads = " + std::to_string(o.threads) + ", expected >= 1");
  require(o.source_voxel_m >= 0 && std::isfinite(o.source_voxel_m),
          "source_voxel_m = " + num(o.source_voxel_m) + ", expected >= 0 (0 keeps every point)");
  require(o.kernel == RobustKernel::kNone || o.adaptive_scale || o.kernel_scale > 0,
          "kernel_scale = " + num(o.kernel_scale) + ", expected > 0 for kernel " +
              robust_kernel_name(o.kernel));
  require(o.geometry.neighbours >= 3 && o.geometry.neighbours <= 64,
          "geometry.neighbours = " + std::to_string(o.geometry.neighbours) + ", expected 3..64");
  require(o.geometry.covariance_epsilon > 0 && o.geometry.covariance_scale_m2 > 0,
          "geometry.covariance_epsilon and covariance_scale_m2 must be > 0");
  require(o.scale.min_sigma > 0 && o.scale.anneal_start >= 1 && o.scale.anneal_rate > 0 &&
              o.scale.anneal_rate <= 1,
          "scale: expected min_sigma > 0, anneal_start >= 1 and anneal_rate in (0, 1]");
}

// Points with three finite coordinates; the rest are dropped (documented in the header).
std::vector<Eigen::Vector3f> finite_points(const PointCloud& cloud) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(cloud.size());
  for (const Eigen::Vector3f& p : cloud.xyz)
    if (p.allFinite()) out.push_back(p);
  return out;
}

// First point of each occupied voxel, in cloud order (deterministic).
std::vector<Eigen::Vector3f> voxel_subsample(const std::vector<Eigen::Vector3f>& points,
                                             double voxel_m) {
  if (voxel_m <= 0) return points;
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(points.size());
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  constexpr std::int64_t kHalf = 1 << 20;  // 21 bits an axis: +-1M voxels
  for (const Eigen::Vector3f& p : points) {
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t v = static_cast<std::int64_t>(std::floor(p[a] / voxel_m));
      const std::int64_t c = std::clamp<std::int64_t>(v + kHalf, 0, 2 * kHalf - 1);
      key = (key << 21) | static_cast<std::uint64_t>(c);
    }
    if (seen.insert(key).second) out.push_back(p);
  }
  return out;
}

template <class F>
void parallel_chunks(std::size_t n, const F& body) {
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t c = r.begin(); c != r.end(); ++c)
                        body(c, c * kChunk, std::min(n, (c + 1) * kChunk));
                    });
}

// Buffers of one registration, sized once before the loop (no allocation inside it).
struct Problem {
  std::vector<Eigen::Vector3f> source;
  const std::vector<Eigen::Vector3f>* all_source = nullptr;  // finite, before source_voxel_m
  const KdTree* target = nullptr;
  std::vector<PointGeometry> target_geometry;  // filled on demand for matched target points
  std::vector<std::uint8_t> has_geometry;
  std::vector<std::uint32_t> pending;
  std::vector<Eigen::Vector3d> moved;  // T_k s_i
  std::vector<std::uint32_t> match;    // target index or kNoMatch
  std::vector<double> abs_error;       // e_i, or -1 without a match
  std::vector<double> inlier_error;    // the e_i of the matches, for the MAD
  std::vector<LinearSystem> partial;   // one per chunk
};

// Normals and covariances of the matched target points not computed yet. Which points is
// decided serially in source order and each is a function of its index alone: deterministic.
void ensure_target_geometry(Problem& pb, const PointGeometryOptions& options) {
  pb.pending.clear();
  for (std::uint32_t j : pb.match) {
    if (j == kNoMatch || pb.has_geometry[j]) continue;
    pb.has_geometry[j] = 1;
    pb.pending.push_back(j);
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pb.pending.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t t = r.begin(); t != r.end(); ++t) {
                        const std::uint32_t j = pb.pending[t];
                        pb.target_geometry[j] =
                            estimate_point_geometry(*pb.target, pb.target->points()[j], options);
                      }
                    });
}

template <class Factor>
void run_loop(Factor factor, Problem& pb, const RegistrationOptions& o, geom::Pose T,
              RegistrationResult& result) {
  const std::size_t n = pb.source.size();
  const double max_d2 = o.max_correspondence_distance_m * o.max_correspondence_distance_m;
  // Exactly the matches of the d2 <= max_d2 test in float: the largest float not above max_d2.
  float max_d2f = static_cast<float>(max_d2);
  if (static_cast<double>(max_d2f) > max_d2) max_d2f = std::nextafter(max_d2f, 0.0f);
  std::fill(pb.match.begin(), pb.match.end(), kNoMatch);
  for (int it = 0; it < o.max_iterations; ++it) {
    // 1. Correspondences: nearest target point of each moved source point.
    parallel_chunks(n, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector3d p = T * pb.source[i].cast<double>();
        pb.moved[i] = p;
        // The previous match bounds the search: the same nearest point, found faster.
        std::uint32_t j = pb.match[i];
        float d2 = 0.0f;
        pb.match[i] = pb.target->nearest_within(p.cast<float>(), max_d2f, j, d2) ? j : kNoMatch;
      }
    });
    std::size_t matches = 0;
    for (std::uint32_t j : pb.match) matches += j != kNoMatch;
    if (matches < kMinPoints && o.source_voxel_m > 0 && pb.all_source->size() > n) {
      // Would every source point have given enough? Then the voxels are what to change.
      std::size_t all_matches = 0;
      for (const Eigen::Vector3f& s : *pb.all_source) {
        std::uint32_t j = kNoMatch;
        float d2 = 0.0f;
        all_matches +=
            pb.target->nearest_within((T * s.cast<double>()).cast<float>(), max_d2f, j, d2);
      }
      if (all_matches >= kMinPoints) {
        throw RegistrationOptionError(
            "source_voxel_m",
            "source_voxel_m = " + num(o.source_voxel_m) + " leaves " + std::to_string(n) +
                " of the " + std::to_string(pb.all_source->size()) +
                " finite source points, of which " + std::to_string(matches) +
                " have a target point within the correspondence distance (" +
                num(o.max_correspondence_distance_m) + " m) in iteration " + std::to_string(it) +
                ", where " + std::to_string(all_matches) +
                " of all the points do (need at least 6): give a smaller source_voxel_m (0 "
                "keeps every point)");
      }
    }
    if (matches < kMinPoints)
      throw RegistrationOptionError(
          "max_correspondence_distance_m",
          "max_correspondence_distance_m = " + num(o.max_correspondence_distance_m) +
              " m leaves only " + std::to_string(matches) + " of " + std::to_string(n) +
              " source points with a target point in iteration " + std::to_string(it) +
              " (need at least 6): give a closer initial guess or a larger distance");
    if constexpr (Factor::kNeedsTargetGeometry) ensure_target_geometry(pb, o.geometry);
    if constexpr (std::is_same_v<Factor, GicpFactor>) factor.rotation = T.linear();

    // 2. Kernel scale: fixed, or the annealed MAD scale of the current residuals (IRLS).
    double scale = o.kernel_scale;
    if (o.adaptive_scale && o.kernel != RobustKernel::kNone) {
      parallel_chunks(n, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i)
          pb.abs_error[i] =
              pb.match[i] == kNoMatch ? -1.0 : factor.error(pb.moved[i], pb.match[i], i);
      });
      pb.inlier_error.clear();  // capacity n: no allocation
      for (double e : pb.abs_error)
        if (e >= 0) pb.inlier_error.push_back(e);
      scale = irls_scale(o.kernel, mad_sigma(pb.inlier_error), it, o.scale);
    }

    // 3. Normal equations, reduced chunk by chunk in a fixed order.
    parallel_chunks(n, [&](std::size_t c, std::size_t begin, std::size_t end) {
      LinearSystem& s = pb.partial[c];
      s = LinearSystem{};
      for (std::size_t i = begin; i < end; ++i) {
        const std::uint32_t j = pb.match[i];
        if (j == kNoMatch) continue;
        const double e = factor.error(pb.moved[i], j, i);
        const double w = robust_weight(o.kernel, e, scale);
        s.cost += robust_loss(o.kernel, e, scale);
        if (w <= 0.0) continue;
        ++s.inliers;
        factor.linearize(pb.moved[i], j, i, w, s);
      }
    });
    LinearSystem sum;
    for (const LinearSystem& s : pb.partial) sum += s;
    result.inliers = sum.inliers;
    result.final_cost = sum.cost / static_cast<double>(matches);
    if (sum.inliers < kMinPoints)
      throw std::invalid_argument("register_clouds: only " + std::to_string(sum.inliers) +
                                  " correspondences keep a nonzero robust weight (need at least "
                                  "6): use a wider kernel_scale or another kernel");

    // 4. Gauss-Newton step H xi = -g on the tangent, applied on the left.
    const Eigen::LDLT<Matrix6d> ldlt(sum.H);
    const Vector6d xi = ldlt.solve(-sum.g);
    if (ldlt.info() != Eigen::Success || !xi.allFinite()) break;  // degenerate geometry
    T = geom::compose(geom::exp_se3(xi), T);
    result.iterations = it + 1;

    // 5. Stop on a small update.
    if (xi.head<3>().norm() < o.translation_tolerance_m &&
        xi.tail<3>().norm() < o.rotation_tolerance_rad) {
      result.converged = true;
      break;
    }
  }
  result.transform = T;
}

}  // namespace

RegistrationResult register_clouds(const PointCloud& source, const PointCloud& target,
                                   const RegistrationOptions& options,
                                   const geom::Pose& initial_guess) {
  const auto start = std::chrono::steady_clock::now();
  validate(options);
  require(initial_guess.matrix().allFinite(), "initial_guess has a non-finite entry");
  std::vector<Eigen::Vector3f> source_all = finite_points(source);
  std::vector<Eigen::Vector3f> target_points = finite_points(target);
  require(source_all.size() >= kMinPoints, "source has " + std::to_string(source_all.size()) +
                                               " finite points of " +
                                               std::to_string(source.size()) + ", need at least 6");
  require(target_points.size() >= kMinPoints,
          "target has " + std::to_string(target_points.size()) + " finite points of " +
              std::to_string(target.size()) + ", need at least 6");

  RegistrationResult result;
  tbb::task_arena arena(options.threads);
  arena.execute([&] {
    Problem pb;
    pb.source = voxel_subsample(source_all, options.source_voxel_m);
    pb.all_source = &source_all;
    const std::size_t n = pb.source.size();
    if (n < kMinPoints) {
      throw RegistrationOptionError(
          "source_voxel_m", "source_voxel_m = " + num(options.source_voxel_m) + " leaves " +
                                std::to_string(n) + " of the " + std::to_string(source_all.size()) +
                                " finite source points, one per voxel (need at least 6): give a "
                                "smaller source_voxel_m (0 keeps every point)");
    }
    const KdTree target_tree(std::move(target_points));
    pb.target = &target_tree;
    pb.moved.resize(n);
    pb.match.resize(n);
    pb.abs_error.resize(n);
    pb.inlier_error.reserve(n);
    pb.partial.resize((n + kChunk - 1) / kChunk);
    pb.pending.reserve(n);
    result.source_points = n;
    if (options.factor != RegistrationFactor::kPointToPoint) {
      pb.target_geometry.resize(target_tree.size());
      pb.has_geometry.assign(target_tree.size(), 0);
    }

    switch (options.factor) {
      case RegistrationFactor::kPointToPoint:
        run_loop(PointToPointFactor{&target_tree.points()}, pb, options, initial_guess, result);
        break;
      case RegistrationFactor::kPointToPlane:
        run_loop(PointToPlaneFactor{&target_tree.points(), &pb.target_geometry}, pb, options,
                 initial_guess, result);
        break;
      case RegistrationFactor::kGicp: {
        // Source covariances from the neighbours in the whole (finite) source cloud.
        const KdTree source_tree(std::move(source_all));
        pb.all_source = &source_tree.points();
        std::vector<Eigen::Matrix3d> source_cov(n);
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, n, 64),
            [&](const tbb::blocked_range<std::size_t>& r) {
              for (std::size_t i = r.begin(); i != r.end(); ++i)
                source_cov[i] =
                    estimate_point_geometry(source_tree, pb.source[i], options.geometry).covariance;
            });
        GicpFactor f;
        f.target = &target_tree.points();
        f.target_geometry = &pb.target_geometry;
        f.source_covariance = &source_cov;
        run_loop(f, pb, options, initial_guess, result);
        break;
      }
    }
  });
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<std::string> registration_methods() {
  return {"point-icp", "plane-icp", "irls-icp", "gicp"};
}

RegistrationOptions registration_preset(const std::string& name) {
  RegistrationOptions o;
  o.source_voxel_m = 0.5;
  o.max_correspondence_distance_m = 1.0;
  o.max_iterations = 50;
  if (name == "point-icp") {
    o.factor = RegistrationFactor::kPointToPoint;
  } else if (name == "plane-icp") {
    o.factor = RegistrationFactor::kPointToPlane;
  } else if (name == "irls-icp") {
    o.factor = RegistrationFactor::kPointToPlane;
    o.kernel = RobustKernel::kCauchy;
    o.adaptive_scale = true;
  } else if (name == "gicp") {
    o.factor = RegistrationFactor::kGicp;
  } else {
    std::string valid;
    for (const std::string& m : registration_methods()) valid += (valid.empty() ? "" : ", ") + m;
    throw std::invalid_argument("unknown registration method '" + name + "': expected one of " +
                                valid);
  }
  return o;
}

}  // namespace sb::est
