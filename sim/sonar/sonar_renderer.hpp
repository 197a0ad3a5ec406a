// The forward-looking sonar renderer: samples the Embree world for one ping of a SonarSpec and
// produces the polar image (SonarPing). Model (SonarSpec), sampling (this file) and output
// (SonarPing) are kept apart, so a new sonar is a new spec file.
//
// The echo model, per beam (all intensities are linear and relative to the source intensity at
// 1 m, so 10 log10(echo) + source_level_db is the received level in dB re 1 uPa):
//  * Rays: rays_across_beam x rays_in_elevation per beam, evenly over the beam width and over
//    elevation_span x the vertical aperture, from the array's origin in the sonar frame (x forward,
//    y starboard, z down). Each ray stands for the solid angle dOmega = dtheta dphi cos(phi).
//  * Surface echo of a ray hitting at range r with incidence theta (between ray and normal) on a
//    material of reflectivity rho and specular fraction s:
//      e = mu * b(phi) * dOmega * [rho (1 - s) cos^2(theta) + s G exp(-(theta / theta_s)^2)]
//          / cos(theta) / r^2 * 10^(-alpha 2 r / 10)
//    (Lambert backscatter mu cos^2 on the patch r^2 dOmega / cos(theta), spread over r^4: a small
//    target falls as 40 log10 r + 2 alpha r). mu = lambert_mu_db, G = specular_gain,
//    theta_s = specular_lobe_rad, b the two-way vertical beam pattern
//      b(phi) = exp(-4 ln 2 (phi / vertical_aperture)^2)   (-3 dB at the aperture's edges).
//    A smooth face (s near 1) so returns only within a few degrees of normal incidence.
//  * Range footprint: a ray stands for the elevations phi -+ dphi / 2; its echo is spread evenly
//    over the ranges at which those two directions meet the tangent plane of its hit (at most
//    halving or doubling the range), or up to the crease where that plane meets the neighbour's
//    (another surface), so a floor fills every range bin up to a wall, not one bin a ray.
//    Multipath echoes are spread likewise, half-way to the ghosts of the elevation neighbours.
//  * Edges and corners: where neighbouring rays (in elevation or in bearing) are not continuous
//    (another object, normals further apart than edge_angle_rad, or the next hit off the tangent
//    plane by more than continuity_slope times their distance),
//    the nearer hit is an edge (a silhouette, a crease, a corner, a surface's boundary) and returns
//    like a line scatterer, whatever the face's specular fraction:
//      e_edge = mu * b(phi) * dtheta (or dphi) * edge_width_m * rho / r^3 * 10^(-alpha 2 r / 10).
//  * Multipath: at a hit with s > 0 the mirror ray is cast; where it hits a second surface that
//    the sonar sees directly, the paths sonar -> mirror -> P2 -> sonar (imaged in P2's beam) and
//    its reverse sonar -> P2 -> mirror -> sonar (imaged in the mirror point's beam) both return at
//    half the total path length, beyond the object's own range:
//      e = mu * sqrt(b(phi_1) b(phi_2)) * dOmega * s_1 * [rho_2 (1 - s_2) cos(theta_out)
//          + s_2 G exp(-(psi / 2 theta_s)^2)] / r_2^2 * 10^(-alpha L / 10),
//    r_2 the range of P2, L the total path, theta_out the angle between P2's normal and the way
//    back, psi between P2's mirror direction and the way back.
//  * Pulse blur: the echo is convolved along range with a box of c T / 2 (unit height, so a point
//    target keeps its level).
//  * Receiver: TVG (SonarSpec::tvg_log_coefficient log10 r + 2 alpha r) and gain_db, then the
//    noise floor noise_level_db is added (the noise after the gain, flat over range), then speckle
//    multiplies every pixel by an Exp(1) draw (fully developed speckle: the intensity of many
//    random-phase scatterers, so the amplitude is Rayleigh), then log compression:
//      value = round(255 clamp((10 log10 P - noise_level_db) / display_range_db, 0, 1)).
//  * Shadows come from the ray casting.
//
// The world must be prepare()d by the caller for a window holding stamp_s.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/random/stream.hpp"
#include "core/types/sonar_ping.hpp"
#include "sim/sonar/sonar_spec.hpp"
#include "sim/world/world.hpp"

namespace sb::sim {

struct SonarRenderOptions {
  // Sampling. The cost is about beams x rays_across_beam x rays_in_elevation rays (twice or
  // three times that with multipath); raise the counts for targets smaller than a ray's
  // footprint (dense rays for the physics tests, the defaults for real-time streams).
  int rays_across_beam = 2;  // rays over one beam's width (>= 1)
  // Rays over the elevation span (>= 2). 96 over twice a 20 deg aperture is 0.42 deg a ray,
  // 3 cm at 4 m: enough to hit a 5 cm pipe on the floor (32 misses most of them).
  int rays_in_elevation = 96;
  double elevation_span = 2.0;  // elevation range cast, in vertical apertures (b = -12 dB at 2)
  int threads = 2;              // worker threads; 0 = all cores
  // Effects (each can be switched off to isolate the others).
  bool multipath = true;   // one extra specular bounce
  bool speckle = true;     // Exp(1) intensity per pixel (Rayleigh amplitude)
  bool noise = true;       // the spec's noise floor
  bool pulse_blur = true;  // range convolution with c T / 2
  // Echo model constants (see the file comment).
  double lambert_mu_db = -10.0;     // 10 log10 mu: Lambert backscatter of a rho = 1 surface
  double specular_gain = 100.0;     // G: a mirror at normal incidence over a white Lambertian
  double specular_lobe_rad = 0.05;  // theta_s: width of the specular lobe (about 3 deg)
  double edge_width_m = 0.05;       // strength of an edge, as a Lambertian strip this wide
  double edge_angle_rad = 0.5236;   // normals further apart than this (30 deg) make a crease
  double continuity_slope = 0.3;    // the next hit lies within this * distance of the plane
};

// The highest ping rate the spec allows: min(max_ping_rate_hz, round_trip_rate_hz()).
double max_ping_rate_hz(const SonarSpec& spec);
// Throws std::invalid_argument naming the rate, both limits and the range they come from when
// rate_hz exceeds max_ping_rate_hz(spec) or is not positive.
void check_ping_rate(const SonarSpec& spec, double rate_hz);

// The pose (sonar -> world) of an array at position_m in the world (x east, y north, z up) whose
// boresight points at heading yaw_rad (counter-clockwise from east) and tilt_rad below the
// horizontal, with no roll.
geom::Pose sonar_pose(const Eigen::Vector3d& position_m, double yaw_rad, double tilt_rad);

class SonarRenderer {
 public:
  // Throws std::invalid_argument on options out of range or an inconsistent spec (beams < 1,
  // min_range_m >= max_range_m, ...). Keeps a reference to the world.
  SonarRenderer(const World& world, const SonarSpec& spec, const SonarRenderOptions& options = {});

  // One ping from the sonar at sonar_to_world (the array's pose, tilt included; FRD frame) at
  // time stamp_s. Same inputs give the same bytes whatever the thread count; thread-safe.
  // Speckle numbers come from rng.substream("sonar/ping/<index>").
  SonarPing render(const geom::Pose& sonar_to_world, double stamp_s, std::uint64_t index,
                   const RandomStream& rng) const;

  // The deterministic echo (rows = range bins, cols = beams): linear, relative to the source
  // intensity at 1 m, pulse blur included, before TVG, noise and speckle.
  SonarPing::Image echo(const geom::Pose& sonar_to_world, double stamp_s) const;
  // The received power just before log compression (linear, uPa^2: 10 log10 of it is the
  // displayed level in dB): echo with TVG and gain, plus noise, times speckle.
  SonarPing::Image received(const geom::Pose& sonar_to_world, double stamp_s, std::uint64_t index,
                            const RandomStream& rng) const;

  // The received power one pixel gets before speckle: TVG and gain applied to echo at range bin
  // `bin`, plus the noise floor.
  double mean_power(double echo, int bin) const;
  // 8-bit log compression of a received power (0..255, integral).
  float compress(double power) const;

  const SonarSpec& spec() const { return spec_; }
  const SonarRenderOptions& options() const { return options_; }
  const std::vector<float>& bearings_rad() const { return bearings_rad_; }
  const std::vector<float>& ranges_m() const { return ranges_m_; }

 private:
  struct Chunk;
  struct Engine;  // the thread arena and the per-thread scratch
  enum class Stage { kEcho, kReceived, kImage };
  // Beam-major images: buffer[beam * range_bins + bin].
  void cast_chunk(int chunk, const geom::Pose& pose, float ray_time, Chunk& c) const;
  void run(const geom::Pose& pose, double stamp_s, std::uint64_t index, const RandomStream* rng,
           Stage stage, SonarPing::Image* out) const;

  const World& world_;
  SonarSpec spec_;
  SonarRenderOptions options_;
  std::vector<float> bearings_rad_;  // beam centres, port (negative) to starboard
  std::vector<float> ranges_m_;      // bin centres
  std::vector<float> ray_dtheta_;    // bearing offset of each ray across a beam
  std::vector<float> ray_pattern_;   // b(phi)
  std::vector<float> ray_cos_phi_, ray_sin_phi_;
  std::vector<float> half_cos_phi_, half_sin_phi_;  // at phi -+ dphi / 2: [2k] lower, [2k+1] upper
  std::vector<float> gain_;                         // source level, TVG and gain a bin, linear
  double noise_power_ = 0.0;
  double dtheta_ = 0.0, dphi_ = 0.0;  // angular steps of the rays
  double mu_ = 0.1;
  int blur_bins_ = 1;
  std::shared_ptr<Engine> engine_;
};

}  // namespace sb::sim
