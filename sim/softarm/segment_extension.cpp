#include "sim/softarm/segment_extension.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

namespace sb::sim {

namespace {

// The common strain c with g(c) = F_a(e_a + c) + F_b(e_b + c) = 0: safeguarded Newton from
// `start` (the sum of forces decreases strictly in c, from a push when both are compressed to a
// pull, also where the pressures fall as the bladders grow).
template <typename G>
double balance(const G& g, double start) {
  double lo = -0.6;
  double hi = 1.5;
  double c = std::clamp(start, lo, hi);
  for (int it = 0; it < 40; ++it) {
    const double value = g(c);
    if (std::abs(value) < 1e-11) break;
    (value > 0.0 ? lo : hi) = c;
    const double h = 1e-7;
    const double slope = (g(c + h) - g(c - h)) / (2.0 * h);
    double next = slope < 0.0 ? c - value / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - c) < 1e-13) {
      c = next;
      break;
    }
    c = next;
  }
  return c;
}

}  // namespace

SegmentExtension::SegmentExtension(const ArmLayout& layout, const mjModel_& model, bool enabled)
    : enabled_(enabled), layout_(&layout) {
  const int n = layout.links_per_segment;
  c_.assign(static_cast<std::size_t>(layout.segment_count), 0.0);
  for (int i = 0; i < layout.link_count(); ++i) {
    const int s = i / n;
    const double own = layout.segment[static_cast<std::size_t>(s)].link_length_m;
    if (i % n != 0) {
      offset_prev_m_.push_back(0.0);
      offset_own_m_.push_back(own);
    } else {
      const double prev =
          s == 0 ? 0.0 : 0.5 * layout.segment[static_cast<std::size_t>(s - 1)].link_length_m;
      offset_prev_m_.push_back(prev);
      offset_own_m_.push_back(0.5 * own);
    }
    com_x_m_.push_back(model.body_ipos[3 * (i + 1)]);
  }
  const int plates = layout.plates_per_segment();
  for (std::size_t p = 0; p < layout.plate_link.size(); ++p) {
    const int plate_segment = static_cast<int>(p) / plates;
    const int body = layout.plate_link[p];
    if (body >= 0 && body / n < plate_segment) {
      // The plate at the start of a segment sits on the previous segment's last body.
      const double prev = 0.5 * layout.segment[static_cast<std::size_t>(body / n)].link_length_m;
      plate_prev_m_.push_back(prev);
      plate_own_m_.push_back(layout.plate_x_m[p] - prev);
    } else {
      plate_prev_m_.push_back(0.0);
      plate_own_m_.push_back(layout.plate_x_m[p]);
    }
  }
  for (int k = 0; k < model.nsite; ++k) {
    site_body_.push_back(model.site_bodyid[k] - 1);  // link index, -1 = world
    site_x_m_.push_back(model.site_pos[3 * k]);
  }
}

void SegmentExtension::set_gas_springs(const std::vector<ActuatorLaw>& laws, double max_abs_pa) {
  gas_ratio_.assign(c_.size(), 0.0);
  for (std::size_t s = 0; s < c_.size(); ++s) {
    double gas = 0.0;
    double tube = 0.0;
    for (std::size_t a = 2 * s; a < 2 * s + 2; ++a) {
      const double area = laws[a].effective_area_m2();
      gas += max_abs_pa * area * area * laws[a].rest_length_m() / laws[a].volume_m3(0.0);
      tube += laws[a].small_strain_stiffness_n();
    }
    gas_ratio_[s] = gas / tube;
  }
}

void SegmentExtension::solve(const std::vector<ActuatorLaw>& laws,
                             const std::vector<double>& geometric_strain,
                             const std::vector<double>& pressure_psi) {
  solve_segments(laws, geometric_strain, pressure_psi, nullptr, 0.0, 0.0, nullptr);
}

void SegmentExtension::solve_with_bladders(const std::vector<ActuatorLaw>& laws,
                                           const std::vector<double>& geometric_strain,
                                           const std::vector<double>& reference_volume_m3,
                                           double atmosphere_pa, double max_gauge_psi,
                                           std::vector<double>& pressure_psi) {
  solve_segments(laws, geometric_strain, pressure_psi, &reference_volume_m3, atmosphere_pa,
                 max_gauge_psi, &pressure_psi);
}

void SegmentExtension::solve_segments(const std::vector<ActuatorLaw>& laws,
                                      const std::vector<double>& geometric_strain,
                                      const std::vector<double>& pressure_psi,
                                      const std::vector<double>* reference_volume_m3,
                                      double atmosphere_pa, double max_gauge_psi,
                                      std::vector<double>* followed_psi) {
  if (!enabled_) return;
  for (std::size_t s = 0; s < c_.size(); ++s) {
    const std::size_t a = 2 * s;
    const std::size_t b = 2 * s + 1;
    const double ea = geometric_strain[a];
    const double eb = geometric_strain[b];
    const bool follow = reference_volume_m3 && gas_spring_ratio(static_cast<int>(s)) >= 1.0;
    const double pa = pressure_psi[a];
    const double pb = pressure_psi[b];
    // The gauge pressure of actuator i at strain e: the step's start, or its gas, p_abs V_ref,
    // in the volume V(e).
    const auto gauge_psi = [&](std::size_t i, double p, double e) {
      if (!follow) return p;
      const double gas = (p * kPaPerPsi + atmosphere_pa) * (*reference_volume_m3)[i];
      return std::clamp((gas / laws[i].volume_m3(e) - atmosphere_pa) / kPaPerPsi, 0.0,
                        max_gauge_psi);
    };
    c_[s] = balance(
        [&](double c) {
          return laws[a].force_n(ea + c, gauge_psi(a, pa, ea + c)) +
                 laws[b].force_n(eb + c, gauge_psi(b, pb, eb + c));
        },
        c_[s]);
    if (follow) {
      (*followed_psi)[a] = gauge_psi(a, pa, ea + c_[s]);
      (*followed_psi)[b] = gauge_psi(b, pb, eb + c_[s]);
    }
  }
}

void SegmentExtension::reset() { c_.assign(c_.size(), 0.0); }

double SegmentExtension::body_offset_m(int body) const {
  const int n = layout_->links_per_segment;
  const int s = body / n;
  const auto i = static_cast<std::size_t>(body);
  const double prev = s == 0 ? 0.0 : c_[static_cast<std::size_t>(s - 1)];
  return offset_prev_m_[i] * (1.0 + prev) +
         offset_own_m_[i] * (1.0 + c_[static_cast<std::size_t>(s)]);
}

double SegmentExtension::plate_x_m(int plate) const {
  const auto p = static_cast<std::size_t>(plate);
  const int s = plate / layout_->plates_per_segment();
  const double own = c_[static_cast<std::size_t>(s)];
  const double prev = s == 0 ? 0.0 : c_[static_cast<std::size_t>(s - 1)];
  return plate_prev_m_[p] * (1.0 + prev) + plate_own_m_[p] * (1.0 + own);
}

double SegmentExtension::tip_x_m() const { return layout_->tip_x_m * (1.0 + c_.back()); }

void SegmentExtension::apply(mjModel_& model) const {
  if (!enabled_) return;
  const int n = layout_->links_per_segment;
  for (int i = 0; i < layout_->link_count(); ++i) {
    const double scale = 1.0 + c_[static_cast<std::size_t>(i / n)];
    model.body_pos[3 * (i + 1)] = body_offset_m(i);
    // Junction bodies hold pieces of two segments; their centre of mass follows the proximal one.
    model.body_ipos[3 * (i + 1)] = com_x_m_[static_cast<std::size_t>(i)] * scale;
  }
  for (std::size_t k = 0; k < site_body_.size(); ++k) {
    if (site_body_[k] < 0) continue;
    model.site_pos[3 * k] = site_x_m_[k] * (1.0 + c_[static_cast<std::size_t>(site_body_[k] / n)]);
  }
}

}  // namespace sb::sim
