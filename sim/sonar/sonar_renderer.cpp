#include "sim/sonar/sonar_renderer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sb::sim {

namespace {

constexpr int kBeamsPerChunk = 4;  // fixed, so the summation order never depends on threads

// Where a multipath echo lands in another chunk's beam.
struct RemoteDeposit {
  int beam;
  float lo_m, range_m, hi_m;  // half the energy over [lo, range], half over [range, hi]
  float energy;
};

// Echo deposits into one beam's column of range bins; bin i spans [min + i dr, min + (i+1) dr).
class Column {
 public:
  Column(float* bins, int n, double min_range_m, double bin_m)
      : bins_(bins), n_(n), min_m_(min_range_m), inv_bin_(1.0 / bin_m) {}

  // A point echo, split linearly between the two nearest bin centres.
  void point(double range_m, double energy) const {
    const double x = (range_m - min_m_) * inv_bin_ - 0.5;
    if (!(x > -1.0 && x < n_)) return;
    const double f = std::floor(x);
    const int i = static_cast<int>(f);
    const double w = x - f;
    if (i >= 0) bins_[i] += static_cast<float>(energy * (1.0 - w));
    if (i + 1 < n_) bins_[i + 1] += static_cast<float>(energy * w);
  }

  // An echo spread evenly over [a_m, b_m] (either order).
  void interval(double a_m, double b_m, double energy) const {
    double ya = (std::min(a_m, b_m) - min_m_) * inv_bin_;
    double yb = (std::max(a_m, b_m) - min_m_) * inv_bin_;
    const double len = yb - ya;
    if (len < 1e-3) {
      point(0.5 * (a_m + b_m), energy);
      return;
    }
    if (yb <= 0.0 || ya >= n_) return;
    const double density = energy / len;
    ya = std::max(ya, 0.0);
    yb = std::min(yb, static_cast<double>(n_));
    const int i0 = static_cast<int>(ya);
    const int i1 = std::min(n_ - 1, static_cast<int>(yb));
    for (int i = i0; i <= i1; ++i) {
      const double lo = std::max(ya, static_cast<double>(i));
      const double hi = std::min(yb, static_cast<double>(i + 1));
      if (hi > lo) bins_[i] += static_cast<float>(density * (hi - lo));
    }
  }

 private:
  float* bins_;
  int n_;
  double min_m_, inv_bin_;
};

void set_ray(RayBatch& b, std::size_t i, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
             float time) {
  b.ox[i] = o.x();
  b.oy[i] = o.y();
  b.oz[i] = o.z();
  b.dx[i] = d.x();
  b.dy[i] = d.y();
  b.dz[i] = d.z();
  b.time[i] = time;
}

// A ray's hit in world coordinates.
struct Hit {
  bool hit = false;
  float range_m = 0.0f;
  int object = -1;
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // facing the sonar side
};

}  // namespace

struct SonarRenderer::Chunk {
  RayBatch rays;
  std::vector<RayHit> hits;
  std::vector<Hit> h;
  std::vector<Eigen::Vector3f> dir;  // world directions of the primary rays
  RayBatch mirror;
  std::vector<RayHit> mirror_hits;
  std::vector<int> mirror_of;  // primary ray of each mirror ray
  RayBatch vis;
  std::vector<RayHit> vis_hits;
  std::vector<int> vis_of;              // mirror ray of each visibility ray
  std::vector<float> col_cos, col_sin;  // bearing of each local column
  // Multipath echo of each primary ray: range (< 0: none), energy, second object, its beam.
  std::vector<float> ghost_r, ghost_e;
  std::vector<int> ghost_object, ghost_beam;
  std::vector<RemoteDeposit> remote;
  std::vector<float> blurred;
  std::vector<float> power, draw;
  float* echo = nullptr;  // the chunk's beams in the beam-major buffer
};

struct SonarRenderer::Engine {
  explicit Engine(int threads) : arena(threads > 0 ? threads : tbb::task_arena::automatic) {}
  tbb::task_arena arena;
  tbb::enumerable_thread_specific<Chunk> scratch;
};

namespace {

double db_to_linear(double db) { return std::pow(10.0, db / 10.0); }

constexpr float kDbPerLog2 = 3.01029996f;  // 10 log10(2)

// y[i] = log2(x[i]) within 2e-5 for positive normal x (the image's 8 bits need 0.2 dB): the
// exponent plus the atanh series of the mantissa, in a loop the compiler vectorises. Pure
// arithmetic, so the same on every machine.
void fast_log2_array(const float* x, float* y, int n) {
  for (int i = 0; i < n; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, x + i, sizeof bits);
    const float exponent = static_cast<float>(static_cast<std::int32_t>(bits >> 23) - 127);
    bits = (bits & 0x7fffffu) | 0x3f800000u;
    float m;
    std::memcpy(&m, &bits, sizeof m);
    const float t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
    y[i] = exponent +
           1.44269504f * t * (2.0f + t2 * (2.0f / 3.0f + t2 * (2.0f / 5.0f + t2 * (2.0f / 7.0f))));
  }
}

}  // namespace

double max_ping_rate_hz(const SonarSpec& spec) {
  return std::min(spec.max_ping_rate_hz, spec.round_trip_rate_hz());
}

void check_ping_rate(const SonarSpec& spec, double rate_hz) {
  const double limit = max_ping_rate_hz(spec);
  if (!(rate_hz > 0.0) || rate_hz > limit * (1.0 + 1e-9)) {
    std::ostringstream msg;
    msg << "sonar '" << spec.name << "': ping rate " << rate_hz << " Hz is not within (0, " << limit
        << "] Hz; the unit allows " << spec.max_ping_rate_hz << " Hz and the round trip to "
        << spec.max_range_m << " m at " << spec.sound_speed_mps << " m/s allows "
        << spec.round_trip_rate_hz() << " Hz (lower the rate or the maximum range)";
    throw std::invalid_argument(msg.str());
  }
}

geom::Pose sonar_pose(const Eigen::Vector3d& position_m, double yaw_rad, double tilt_rad) {
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const double ct = std::cos(tilt_rad), st = std::sin(tilt_rad);
  const Eigen::Vector3d forward(ct * cy, ct * sy, -st);
  const Eigen::Vector3d starboard(sy, -cy, 0.0);
  geom::Pose pose = geom::Pose::Identity();
  pose.linear().col(0) = forward;
  pose.linear().col(1) = starboard;
  pose.linear().col(2) = forward.cross(starboard);
  pose.translation() = position_m;
  return pose;
}

SonarRenderer::SonarRenderer(const World& world, const SonarSpec& spec,
                             const SonarRenderOptions& options)
    : world_(world), spec_(spec), options_(options) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("sonar renderer ('" + spec_.name + "'): " + what);
  };
  if (spec_.beams < 1 || spec_.range_bins < 1) fail("beams and range_bins must be >= 1");
  if (!(spec_.max_range_m > spec_.min_range_m) || spec_.min_range_m < 0.0) {
    fail("the range window must satisfy 0 <= min_range_m < max_range_m");
  }
  if (!(spec_.horizontal_fov_rad > 0.0) || !(spec_.beam_width_rad > 0.0) ||
      !(spec_.vertical_aperture_rad > 0.0) || !(spec_.sound_speed_mps > 0.0)) {
    fail("sector, beam width, vertical aperture and sound speed must be > 0");
  }
  if (options_.rays_across_beam < 1) fail("rays_across_beam must be >= 1");
  if (options_.rays_in_elevation < 2) fail("rays_in_elevation must be >= 2");
  if (!(options_.elevation_span > 0.0) ||
      options_.elevation_span * spec_.vertical_aperture_rad >= geom::kPi) {
    fail("elevation_span must be > 0 and span less than 180 deg");
  }
  if (options_.threads < 0) fail("threads must be >= 0");
  if (options_.specular_gain < 0.0 || !(options_.specular_lobe_rad > 0.0) ||
      options_.edge_width_m < 0.0 || options_.continuity_slope < 0.0) {
    fail("specular_gain, edge_width_m, continuity_slope >= 0 and specular_lobe_rad > 0");
  }

  const double spacing = spec_.horizontal_fov_rad / spec_.beams;
  for (int b = 0; b < spec_.beams; ++b) {
    bearings_rad_.push_back(
        static_cast<float>(-0.5 * spec_.horizontal_fov_rad + (b + 0.5) * spacing));
  }
  const double bin = spec_.bin_size_m();
  for (int i = 0; i < spec_.range_bins; ++i) {
    ranges_m_.push_back(static_cast<float>(spec_.min_range_m + (i + 0.5) * bin));
  }
  const int u_n = options_.rays_across_beam, k_n = options_.rays_in_elevation;
  dtheta_ = spec_.beam_width_rad / u_n;
  for (int u = 0; u < u_n; ++u) {
    ray_dtheta_.push_back(static_cast<float>((u + 0.5) * dtheta_ - 0.5 * spec_.beam_width_rad));
  }
  const double span = options_.elevation_span * spec_.vertical_aperture_rad;
  dphi_ = span / k_n;
  const double w = spec_.vertical_aperture_rad;
  for (int k = 0; k < k_n; ++k) {
    const double phi = -0.5 * span + (k + 0.5) * dphi_;
    ray_pattern_.push_back(
        static_cast<float>(std::exp(-4.0 * std::log(2.0) * (phi / w) * (phi / w))));
    ray_cos_phi_.push_back(static_cast<float>(std::cos(phi)));
    ray_sin_phi_.push_back(static_cast<float>(std::sin(phi)));
    for (double side : {-0.5, 0.5}) {
      half_cos_phi_.push_back(static_cast<float>(std::cos(phi + side * dphi_)));
      half_sin_phi_.push_back(static_cast<float>(std::sin(phi + side * dphi_)));
    }
  }
  mu_ = db_to_linear(options_.lambert_mu_db);
  for (int i = 0; i < spec_.range_bins; ++i) {
    const double r = std::max(1e-3, static_cast<double>(ranges_m_[i]));
    const double tvg_db =
        spec_.tvg_log_coefficient * std::log10(r) + 2.0 * spec_.absorption_db_per_m * r;
    gain_.push_back(
        static_cast<float>(db_to_linear(spec_.source_level_db + tvg_db + spec_.gain_db)));
  }
  noise_power_ = options_.noise ? db_to_linear(spec_.noise_level_db) : 0.0;
  const double blur_m = 0.5 * spec_.sound_speed_mps * spec_.pulse_length_s;
  blur_bins_ = options_.pulse_blur ? std::max(1, static_cast<int>(std::lround(blur_m / bin))) : 1;
  engine_ = std::make_shared<Engine>(options_.threads);
}

double SonarRenderer::mean_power(double echo, int bin) const {
  return echo * gain_[static_cast<std::size_t>(bin)] + noise_power_;
}

float SonarRenderer::compress(double power) const {
  // The same arithmetic as the image loop in run().
  float x = std::max(static_cast<float>(power), std::numeric_limits<float>::min());
  fast_log2_array(&x, &x, 1);
  const float scale = static_cast<float>(255.0 / spec_.display_range_db);
  const float v = std::min(
      std::max((kDbPerLog2 * x - static_cast<float>(spec_.noise_level_db)) * scale, 0.0f), 255.0f);
  return static_cast<float>(static_cast<int>(v + 0.5f));
}

void SonarRenderer::cast_chunk(int chunk, const geom::Pose& pose, float ray_time, Chunk& c) const {
  const int u_n = options_.rays_across_beam, k_n = options_.rays_in_elevation;
  const int bins = spec_.range_bins;
  const int b0 = chunk * kBeamsPerChunk;
  const int b1 = std::min(spec_.beams, b0 + kBeamsPerChunk);
  const int c0 = b0 * u_n;
  const int cols = (b1 - b0) * u_n + 1;  // local column 0: the left neighbour of the chunk
  const std::size_t n = static_cast<std::size_t>(cols) * k_n;
  const Eigen::Matrix3f rot = pose.linear().cast<float>();
  const Eigen::Matrix3f rot_t = rot.transpose();
  const Eigen::Vector3f o = pose.translation().cast<float>();
  const float max_r = static_cast<float>(spec_.max_range_m);

  c.rays.resize(n);
  c.hits.resize(n);
  c.h.resize(n);
  c.dir.resize(n);
  c.col_cos.resize(static_cast<std::size_t>(cols));
  c.col_sin.resize(static_cast<std::size_t>(cols));
  for (int lc = 0; lc < cols; ++lc) {
    const int gc = std::max(0, c0 - 1 + lc);
    const float theta = bearings_rad_[static_cast<std::size_t>(gc / u_n)] +
                        ray_dtheta_[static_cast<std::size_t>(gc % u_n)];
    const float ct = std::cos(theta), st = std::sin(theta);
    c.col_cos[static_cast<std::size_t>(lc)] = ct;
    c.col_sin[static_cast<std::size_t>(lc)] = st;
    for (int k = 0; k < k_n; ++k) {
      const std::size_t i = static_cast<std::size_t>(lc) * k_n + k;
      const float cp = ray_cos_phi_[static_cast<std::size_t>(k)];
      const Eigen::Vector3f d = rot * Eigen::Vector3f(cp * ct, cp * st, ray_sin_phi_[k]);
      c.dir[i] = d;
      set_ray(c.rays, i, o, d, ray_time);
    }
  }
  world_.intersect(c.rays, 0, n, 1e-3f, 3.0f * max_r, c.hits.data());
  for (std::size_t i = 0; i < n; ++i) {
    const RayHit& rh = c.hits[i];
    Hit& h = c.h[i];
    h.hit = rh.hit();
    if (!h.hit) continue;
    h.range_m = rh.range_m;
    h.object = rh.object;
    h.normal = rh.normal;
    h.point = o + rh.range_m * c.dir[i];
  }

  const float cos_crease = static_cast<float>(std::cos(options_.edge_angle_rad));
  const float slope = static_cast<float>(options_.continuity_slope);
  // One surface between the hits of rays i and j (no edge between them).
  const auto continuous = [&](std::size_t i, std::size_t j) {
    const Hit& a = c.h[i];
    const Hit& b = c.h[j];
    if (!a.hit || !b.hit || a.object != b.object) return false;
    if (a.normal.dot(b.normal) < cos_crease) return false;
    const Eigen::Vector3f delta = b.point - a.point;
    const float off = std::max(std::abs(a.normal.dot(delta)), std::abs(b.normal.dot(delta)));
    return off <= slope * delta.norm() + 1e-3f;
  };
  // Range of the edge between two hits on different surfaces: where their tangent planes meet
  // in the plane of the two rays, when that line lies between the rays (a crease or a corner,
  // convex or concave); else -1 (a silhouette against something behind).
  const auto crease_range = [&](std::size_t i, std::size_t j) {
    const Hit& a = c.h[i];
    const Hit& b = c.h[j];
    const float nearer = std::min(a.range_m, b.range_m), none = -1.0f;
    const Eigen::Vector3f m = c.dir[i].cross(c.dir[j]);
    Eigen::Matrix3f planes;
    planes.row(0) = a.normal.transpose();
    planes.row(1) = b.normal.transpose();
    planes.row(2) = m.transpose();
    const float det = planes.determinant();
    if (std::abs(det) < 1e-9f * m.norm()) return none;
    const Eigen::Vector3f x =
        planes.inverse() * Eigen::Vector3f(a.normal.dot(a.point), b.normal.dot(b.point), m.dot(o));
    const Eigen::Vector3f u = x - o;
    const float r = u.norm();
    if (c.dir[i].cross(u).dot(m) < 0.0f || u.cross(c.dir[j]).dot(m) < 0.0f ||
        u.dot(c.dir[i]) <= 0) {
      return none;
    }
    return r <= 1.01f * std::max(a.range_m, b.range_m) + 0.01f && r >= 0.5f * nearer ? r : none;
  };
  const double alpha =
      spec_.absorption_db_per_m * std::log(10.0) / 10.0;  // 10^(-a L / 10) = e^(-alpha L)
  const auto loss = [&](double path_m) { return std::exp(-alpha * path_m); };
  const double g_spec = options_.specular_gain, lobe = options_.specular_lobe_rad;
  const auto material = [&](int object) -> const Material& {
    return world_.object_unchecked(object).material;
  };

  for (int lc = 1; lc < cols; ++lc) {
    const int gc = c0 - 1 + lc;
    const int beam = gc / u_n;
    const Column col(c.echo + static_cast<std::size_t>(beam - b0) * bins, bins, spec_.min_range_m,
                     spec_.bin_size_m());
    const std::size_t base = static_cast<std::size_t>(lc) * k_n;
    const float ct = c.col_cos[static_cast<std::size_t>(lc)];
    const float st = c.col_sin[static_cast<std::size_t>(lc)];
    for (int k = 0; k < k_n; ++k) {
      const std::size_t i = base + k;
      const Hit& h = c.h[i];
      if (!h.hit) continue;
      const float cp_ct = ray_cos_phi_[k] * ct, cp_st = ray_cos_phi_[k] * st;
      const Material& m = material(h.object);
      const double cos_t = std::clamp(-static_cast<double>(c.dir[i].dot(h.normal)), 0.0, 1.0);
      const double t = std::acos(cos_t);
      const double sigma = m.reflectivity * (1.0 - m.specular) * cos_t * cos_t +
                           m.specular * g_spec * std::exp(-(t / lobe) * (t / lobe));
      const double r = h.range_m;
      const double d_omega = dtheta_ * dphi_ * ray_cos_phi_[k];
      const double e =
          mu_ * ray_pattern_[k] * d_omega * sigma / std::max(cos_t, 0.05) / (r * r) * loss(2 * r);
      // Where phi -+ dphi / 2 meet the tangent plane: r (n.d) / (n.d'), within [r / 2, 2 r].
      const Eigen::Vector3f n_s = rot_t * h.normal;
      const float n_d = n_s.x() * cp_ct + n_s.y() * cp_st + n_s.z() * ray_sin_phi_[k];
      double ends[2];
      for (int side = 0; side < 2; ++side) {
        const std::size_t hk = static_cast<std::size_t>(2 * k + side);
        const float n_h =
            half_cos_phi_[hk] * (n_s.x() * ct + n_s.y() * st) + n_s.z() * half_sin_phi_[hk];
        ends[side] = n_h < -1e-6f ? std::clamp(r * n_d / n_h, 0.5 * r, 2.0 * r) : 2.0 * r;
        // Up to a crease or corner with the neighbour's surface, so corners are not left dark.
        const int kn = side == 0 ? k - 1 : k + 1;
        if (kn < 0 || kn >= k_n) continue;
        const std::size_t j = base + static_cast<std::size_t>(kn);
        if (!c.h[j].hit || continuous(i, j)) continue;
        const float crease = crease_range(i, j);
        if (crease > 0.0f) ends[side] = crease;
      }
      col.interval(ends[0], r, 0.5 * e);
      col.interval(r, ends[1], 0.5 * e);
    }
    if (options_.edge_width_m <= 0.0) continue;
    // Edges between neighbours that do not share a surface: at their crease, else at the nearer
    // hit (a silhouette), with the nearer hit's reflectivity.
    const auto edge = [&](std::size_t i, std::size_t j, int k, double extent_rad) {
      if ((!c.h[i].hit && !c.h[j].hit) || continuous(i, j)) return;
      const std::size_t e_i =
          !c.h[j].hit || (c.h[i].hit && c.h[i].range_m <= c.h[j].range_m) ? i : j;
      const Hit& h = c.h[e_i];
      const float crease = c.h[i].hit && c.h[j].hit ? crease_range(i, j) : -1.0f;
      const double r = crease > 0.0f ? crease : h.range_m;
      col.point(r, mu_ * ray_pattern_[k] * extent_rad * options_.edge_width_m *
                       material(h.object).reflectivity / (r * r * r) * loss(2 * r));
    };
    for (int k = 0; k + 1 < k_n; ++k) edge(base + k, base + k + 1, k, dtheta_);
    if (gc >= 1) {
      for (int k = 0; k < k_n; ++k) {
        edge(base - k_n + k, base + k, k, dphi_ * ray_cos_phi_[k]);
      }
    }
  }

  c.remote.clear();
  if (!options_.multipath) return;
  // Mirror rays from every specular hit inside the window.
  c.mirror.resize(n);
  c.mirror_of.clear();
  std::size_t m_n = 0;
  for (std::size_t i = static_cast<std::size_t>(k_n); i < n; ++i) {
    const Hit& h = c.h[i];
    if (!h.hit || h.range_m > max_r || material(h.object).specular <= 0.0f) continue;
    const Eigen::Vector3f d = c.dir[i] - 2.0f * c.dir[i].dot(h.normal) * h.normal;
    const Eigen::Vector3f p = h.point + 1e-3f * h.normal;
    set_ray(c.mirror, m_n, p, d, ray_time);
    c.mirror_of.push_back(static_cast<int>(i));
    ++m_n;
  }
  if (m_n == 0) return;
  c.mirror_hits.resize(m_n);
  world_.intersect(c.mirror, 0, m_n, 1e-3f, 2.0f * max_r, c.mirror_hits.data());
  // Is each second hit P2 in direct view of the sonar?
  c.vis.resize(m_n);
  c.vis_of.clear();
  std::size_t v_n = 0;
  for (std::size_t m = 0; m < m_n; ++m) {
    const RayHit& rh = c.mirror_hits[m];
    if (!rh.hit()) continue;
    const Hit& h1 = c.h[static_cast<std::size_t>(c.mirror_of[m])];
    const Eigen::Vector3f p2 =
        Eigen::Vector3f(c.mirror.ox[m], c.mirror.oy[m], c.mirror.oz[m]) +
        rh.range_m * Eigen::Vector3f(c.mirror.dx[m], c.mirror.dy[m], c.mirror.dz[m]);
    const Eigen::Vector3f v = p2 - o;
    const float r3 = v.norm();
    if (h1.range_m + rh.range_m + r3 > 2.0f * max_r || r3 < 1e-3f) continue;
    const Eigen::Vector3f d = v / r3;
    set_ray(c.vis, v_n, o, d, ray_time);
    c.vis_of.push_back(static_cast<int>(m));
    ++v_n;
  }
  if (v_n == 0) return;
  c.vis_hits.resize(v_n);
  world_.intersect(c.vis, 0, v_n, 1e-3f, 2.0f * max_r, c.vis_hits.data());
  c.ghost_r.assign(n, -1.0f);
  c.ghost_e.resize(n);
  c.ghost_object.resize(n);
  c.ghost_beam.resize(n);
  const double spacing = spec_.horizontal_fov_rad / spec_.beams;
  const double w = spec_.vertical_aperture_rad;
  for (std::size_t q = 0; q < v_n; ++q) {
    const std::size_t m = static_cast<std::size_t>(c.vis_of[q]);
    const std::size_t i = static_cast<std::size_t>(c.mirror_of[m]);
    const RayHit& rh2 = c.mirror_hits[m];
    const Eigen::Vector3f back(-c.vis.dx[q], -c.vis.dy[q], -c.vis.dz[q]);
    const Eigen::Vector3f d2(c.mirror.dx[m], c.mirror.dy[m], c.mirror.dz[m]);
    const Eigen::Vector3f p2 =
        Eigen::Vector3f(c.mirror.ox[m], c.mirror.oy[m], c.mirror.oz[m]) + rh2.range_m * d2;
    const float r3 = (p2 - o).norm();
    const RayHit& seen = c.vis_hits[q];
    if (seen.hit() && seen.range_m < r3 - std::max(0.01f, 1e-3f * r3)) continue;  // occluded
    const double cos_out = rh2.normal.dot(back);
    if (cos_out <= 0.0) continue;
    const Eigen::Vector3f mirrored = d2 - 2.0f * d2.dot(rh2.normal) * rh2.normal;
    const double psi = std::acos(std::clamp(static_cast<double>(mirrored.dot(back)), -1.0, 1.0));
    const Material& m1 = material(c.h[i].object);
    const Material& m2 = material(rh2.object);
    const int k = static_cast<int>(i % static_cast<std::size_t>(k_n));
    const Eigen::Vector3f p2s = rot_t * (p2 - o);
    const double phi2 = std::asin(std::clamp(static_cast<double>(p2s.z() / r3), -1.0, 1.0));
    const double b2 = std::exp(-4.0 * std::log(2.0) * (phi2 / w) * (phi2 / w));
    const double path = static_cast<double>(c.h[i].range_m) + rh2.range_m + r3;
    const double sigma = m2.reflectivity * (1.0 - m2.specular) * cos_out +
                         m2.specular * g_spec * std::exp(-(psi / (2 * lobe)) * (psi / (2 * lobe)));
    const double d_omega = dtheta_ * dphi_ * ray_cos_phi_[k];
    const double e = mu_ * std::sqrt(ray_pattern_[k] * b2) * d_omega * m1.specular * sigma /
                     (static_cast<double>(r3) * r3) * loss(path);
    const double theta2 = std::atan2(p2s.y(), p2s.x());
    c.ghost_r[i] = static_cast<float>(0.5 * path);
    c.ghost_e[i] = static_cast<float>(e);
    c.ghost_object[i] = rh2.object;
    c.ghost_beam[i] =
        static_cast<int>(std::floor((theta2 + 0.5 * spec_.horizontal_fov_rad) / spacing));
  }
  // Each ghost spread half-way to its elevation neighbours' ghosts on the same object (mirrored
  // where one is missing). The reverse path returns through the mirror point, into this ray's
  // own beam; the forward path straight from P2, into the beam of P2's bearing.
  for (int lc = 1; lc < cols; ++lc) {
    const int beam1 = (c0 - 1 + lc) / u_n;
    const Column col(c.echo + static_cast<std::size_t>(beam1 - b0) * bins, bins, spec_.min_range_m,
                     spec_.bin_size_m());
    const std::size_t base = static_cast<std::size_t>(lc) * k_n;
    for (int k = 0; k < k_n; ++k) {
      const std::size_t i = base + k;
      const float g = c.ghost_r[i];
      if (g < 0.0f) continue;
      const auto neighbour = [&](int kk) {
        if (kk < 0 || kk >= k_n) return -1.0f;
        const std::size_t j = base + kk;
        return c.ghost_r[j] >= 0.0f && c.ghost_object[j] == c.ghost_object[i] ? c.ghost_r[j]
                                                                              : -1.0f;
      };
      const float below = neighbour(k - 1), above = neighbour(k + 1);
      float lo = below >= 0.0f ? 0.5f * (below + g) : -1.0f;
      float hi = above >= 0.0f ? 0.5f * (above + g) : -1.0f;
      if (lo < 0.0f) lo = hi >= 0.0f ? 2.0f * g - hi : g;
      if (hi < 0.0f) hi = 2.0f * g - lo;
      col.interval(lo, g, 0.5 * c.ghost_e[i]);
      col.interval(g, hi, 0.5 * c.ghost_e[i]);
      const int beam2 = c.ghost_beam[i];
      if (beam2 >= 0 && beam2 < spec_.beams) c.remote.push_back({beam2, lo, g, hi, c.ghost_e[i]});
    }
  }
}

void SonarRenderer::run(const geom::Pose& pose, double stamp_s, std::uint64_t index,
                        const RandomStream* rng, Stage stage, SonarPing::Image* out) const {
  const int bins = spec_.range_bins, beams = spec_.beams;
  const int chunks = (beams + kBeamsPerChunk - 1) / kBeamsPerChunk;
  std::vector<float> echo(static_cast<std::size_t>(beams) * bins, 0.0f);
  std::vector<std::vector<RemoteDeposit>> remote(static_cast<std::size_t>(chunks));
  const float ray_time = world_.ray_time(stamp_s);
  out->resize(bins, beams);
  const RandomStream ping_rng =
      rng != nullptr ? rng->substream("sonar/ping/" + std::to_string(index)) : RandomStream(0);
  const int half = (blur_bins_ - 1) / 2;

  // Blur, receiver and compression for the beams of one chunk, row by row (the output is
  // row-major).
  const auto finish_chunk = [&](int ci, Chunk& c) {
    const int b0 = ci * kBeamsPerChunk, nb = std::min(beams, b0 + kBeamsPerChunk) - b0;
    c.blurred.resize(static_cast<std::size_t>(nb) * bins);
    const float* e = echo.data() + static_cast<std::size_t>(b0) * bins;
    if (blur_bins_ > 1) {
      // Box of blur_bins_ bins, unit height: running sum over [i - half, i - half + n).
      for (int b = 0; b < nb; ++b) {
        const float* col = e + static_cast<std::size_t>(b) * bins;
        float* dst = c.blurred.data() + static_cast<std::size_t>(b) * bins;
        double sum = 0.0;
        for (int j = 0; j < std::min(bins, blur_bins_ - half - 1); ++j) sum += col[j];
        for (int i = 0; i < bins; ++i) {
          const int add = i - half + blur_bins_ - 1, drop = i - half - 1;
          if (add < bins) sum += col[add];
          if (drop >= 0) sum -= col[drop];
          dst[i] = static_cast<float>(std::max(0.0, sum));
        }
      }
      e = c.blurred.data();
    }
    if (stage == Stage::kEcho) {
      for (int i = 0; i < bins; ++i) {
        for (int b = 0; b < nb; ++b) (*out)(i, b0 + b) = e[static_cast<std::size_t>(b) * bins + i];
      }
      return;
    }
    // Per beam, in contiguous arrays the compiler vectorises: mean power, speckle, compression.
    c.power.resize(static_cast<std::size_t>(nb) * bins);
    c.draw.resize(static_cast<std::size_t>(bins));
    const float noise = static_cast<float>(noise_power_);
    const float nl = static_cast<float>(spec_.noise_level_db);
    const float scale = static_cast<float>(255.0 / spec_.display_range_db);
    for (int b = 0; b < nb; ++b) {
      const float* eb = e + static_cast<std::size_t>(b) * bins;
      float* p = c.power.data() + static_cast<std::size_t>(b) * bins;
      for (int i = 0; i < bins; ++i) p[i] = eb[i] * gain_[static_cast<std::size_t>(i)] + noise;
      if (options_.speckle) {
        RandomStream speckle = ping_rng.substream(std::to_string(b0 + b));
        float* u = c.draw.data();
        for (int i = 0; i < bins; ++i) u[i] = static_cast<float>(1.0 - speckle.uniform());
        fast_log2_array(u, u, bins);
        for (int i = 0; i < bins; ++i) p[i] *= -0.693147181f * u[i];  // Exp(1)
      }
      if (stage == Stage::kImage) {
        // Powers below the smallest normal float (only without noise) compress to 0.
        for (int i = 0; i < bins; ++i) p[i] = std::max(p[i], std::numeric_limits<float>::min());
        fast_log2_array(p, p, bins);
        for (int i = 0; i < bins; ++i) {
          const float v = std::min(std::max((kDbPerLog2 * p[i] - nl) * scale, 0.0f), 255.0f);
          p[i] = static_cast<float>(static_cast<int>(v + 0.5f));
        }
      }
    }
    for (int i = 0; i < bins; ++i) {
      for (int b = 0; b < nb; ++b) {
        (*out)(i, b0 + b) = c.power[static_cast<std::size_t>(b) * bins + i];
      }
    }
  };

  engine_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, chunks, 1), [&](const tbb::blocked_range<int>& r) {
      Chunk& c = engine_->scratch.local();
      for (int ci = r.begin(); ci < r.end(); ++ci) {
        c.echo = echo.data() + static_cast<std::size_t>(ci) * kBeamsPerChunk * bins;
        cast_chunk(ci, pose, ray_time, c);
        remote[static_cast<std::size_t>(ci)] = c.remote;
      }
    });
  });
  for (const auto& list : remote) {
    for (const RemoteDeposit& d : list) {
      const Column col(echo.data() + static_cast<std::size_t>(d.beam) * bins, bins,
                       spec_.min_range_m, spec_.bin_size_m());
      col.interval(d.lo_m, d.range_m, 0.5 * d.energy);
      col.interval(d.range_m, d.hi_m, 0.5 * d.energy);
    }
  }
  engine_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, chunks, 1), [&](const tbb::blocked_range<int>& r) {
      Chunk& c = engine_->scratch.local();
      for (int ci = r.begin(); ci < r.end(); ++ci) {
        finish_chunk(ci, c);
      }
    });
  });
}

SonarPing SonarRenderer::render(const geom::Pose& sonar_to_world, double stamp_s,
                                std::uint64_t index, const RandomStream& rng) const {
  SonarPing ping;
  ping.stamp_s = stamp_s;
  ping.index = index;
  ping.bearings_rad = bearings_rad_;
  ping.ranges_m = ranges_m_;
  ping.frequency_hz = spec_.frequency_hz;
  ping.sound_speed_mps = spec_.sound_speed_mps;
  run(sonar_to_world, stamp_s, index, &rng, Stage::kImage, &ping.intensity);
  return ping;
}

SonarPing::Image SonarRenderer::echo(const geom::Pose& sonar_to_world, double stamp_s) const {
  SonarPing::Image out;
  run(sonar_to_world, stamp_s, 0, nullptr, Stage::kEcho, &out);
  return out;
}

SonarPing::Image SonarRenderer::received(const geom::Pose& sonar_to_world, double stamp_s,
                                         std::uint64_t index, const RandomStream& rng) const {
  SonarPing::Image out;
  run(sonar_to_world, stamp_s, index, &rng, Stage::kReceived, &out);
  return out;
}

}  // namespace sb::sim
