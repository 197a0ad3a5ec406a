#include "sim/softarm/mjcf_builder.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/softarm/actuator_law.hpp"

namespace sb::sim {

namespace {

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

void check(const ArmSpec& spec, const ArmInstance& instance, int links_per_segment) {
  if (links_per_segment < 2) {
    throw std::invalid_argument("MJCF builder: links_per_segment must be >= 2, got " +
                                std::to_string(links_per_segment));
  }
  const auto s = static_cast<std::size_t>(spec.segment_count());
  const auto a = static_cast<std::size_t>(spec.actuator_count());
  if (s == 0) throw std::invalid_argument("MJCF builder: the arm has no segments");
  if (instance.stiffness_factor.size() != s || instance.rest_curvature_per_m.size() != s ||
      instance.area_factor.size() != a ||
      instance.friction_factor.size() != s * static_cast<std::size_t>(links_per_segment)) {
    throw std::invalid_argument("MJCF builder: the instance was drawn for another arm layout");
  }
}

// Mass properties of one body about its COM, in the body frame (diagonal by symmetry).
struct LinkMass {
  double mass_kg = 0.0;
  double com_x_m = 0.0;
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();
};

struct MassPart {
  double m;
  Eigen::Vector3d p;
  Eigen::Vector3d i;  // about its own COM
};

// The two actuators of segment `segment` between x0 and x1 of a body, as thin rods at +-t/2.
void add_actuator_rods(const ArmSpec& spec, int segment, double x0, double x1,
                       std::vector<MassPart>& parts) {
  const SegmentSpec& seg = spec.segments[static_cast<std::size_t>(segment)];
  const double len = x1 - x0;
  const double m = spec.actuator.mass_kg() * len / seg.length_m;
  const double ro = 0.5 * spec.actuator.outer_diameter_m();
  const double ri = 0.5 * spec.actuator.inner_diameter_m;
  // About the tube's axis (x) a hollow cylinder; about the hinge axis (y) a thin rod: as in
  // Euler-Bernoulli bending, the cross-sections carry no rotary inertia of their own. The arm
  // moves in its plane, so only the mass and the inertia about y enter its dynamics. About z the
  // rod's inertia is raised to the axial one where that is larger (pieces shorter than
  // sqrt(6 (ro^2 + ri^2))), so that the body's inertia stays physical (A + B >= C, which MuJoCo
  // checks) for short links and the half-link pieces at the segments' ends.
  const double axial = m * (ro * ro + ri * ri) / 2.0;
  const double rod = m * len * len / 12.0;
  const Eigen::Vector3d own(axial, rod, std::max(rod, axial));
  const double half_t = 0.5 * seg.width_m();
  parts.push_back({m, {0.5 * (x0 + x1), 0.0, -half_t}, own});
  parts.push_back({m, {0.5 * (x0 + x1), 0.0, half_t}, own});
}

LinkMass body_mass(const ArmSpec& spec, int body, const ArmLayout& layout) {
  const int n = layout.links_per_segment;
  const int s = body / n;
  const int k = body % n;
  const double l = layout.segment[static_cast<std::size_t>(s)].link_length_m;
  std::vector<MassPart> parts;
  if (k < n - 1) {
    add_actuator_rods(spec, s, 0.0, l, parts);
  } else {
    add_actuator_rods(spec, s, 0.0, 0.5 * l, parts);
    if (s + 1 < layout.segment_count) {
      const double l_next = layout.segment[static_cast<std::size_t>(s + 1)].link_length_m;
      add_actuator_rods(spec, s + 1, 0.5 * l, 0.5 * l + 0.5 * l_next, parts);
    }
  }
  for (std::size_t p = 0; p < layout.plate_link.size(); ++p) {
    if (layout.plate_link[p] != body) continue;
    const int plate_segment = static_cast<int>(p) / layout.plates_per_segment();
    const SegmentSpec& ps = spec.segments[static_cast<std::size_t>(plate_segment)];
    const double m = ps.plate_mass_kg;
    const double h = ps.width_m();
    // A thin bar across the segment (along z).
    parts.push_back(
        {m, {layout.plate_x_m[p], 0.0, 0.0}, {m * h * h / 12.0, m * h * h / 12.0, 0.0}});
  }
  LinkMass out;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (const auto& part : parts) {
    out.mass_kg += part.m;
    com += part.m * part.p;
  }
  com /= out.mass_kg;
  out.com_x_m = com.x();
  for (const auto& part : parts) {
    const Eigen::Vector3d d = part.p - com;
    out.inertia.x() += part.i.x() + part.m * (d.y() * d.y() + d.z() * d.z());
    out.inertia.y() += part.i.y() + part.m * (d.x() * d.x() + d.z() * d.z());
    out.inertia.z() += part.i.z() + part.m * (d.x() * d.x() + d.y() * d.y());
  }
  return out;
}

// z offset of actuator a's tendon from the centre line.
double actuator_z(const ArmSpec& spec, int actuator) {
  const double half_t = 0.5 * spec.segments[static_cast<std::size_t>(actuator / 2)].width_m();
  return actuator % 2 == 0 ? -half_t : half_t;
}

}  // namespace

HingeMechanics hinge_mechanics(const ArmSpec& spec, const ArmInstance& instance, int segment,
                               int links_per_segment) {
  const SegmentSpec& seg = spec.segments[static_cast<std::size_t>(segment)];
  const double factor = instance.stiffness_factor[static_cast<std::size_t>(segment)];
  HingeMechanics h;
  h.link_length_m = seg.length_m / links_per_segment;
  h.actuator_offset_m = 0.5 * seg.width_m();
  h.actuator_linear_stiffness_n =
      ActuatorLaw(spec.actuator, 1.0, factor).small_strain_stiffness_n();
  const double tube_ei = spec.actuator.tube_flexural_rigidity_n_m2() * factor;
  h.stiffness_n_m_per_rad =
      (2.0 * h.actuator_linear_stiffness_n * h.actuator_offset_m * h.actuator_offset_m +
       2.0 * tube_ei) /
      h.link_length_m;
  h.damping_n_m_s_per_rad = spec.actuator.relaxation_time_s * h.stiffness_n_m_per_rad;
  h.rest_angle_rad =
      instance.rest_curvature_per_m[static_cast<std::size_t>(segment)] * h.link_length_m;
  return h;
}

ArmLayout arm_layout(const ArmSpec& spec, const ArmInstance& instance, const MjcfOptions& options) {
  const int n = options.links_per_segment;
  check(spec, instance, n);
  ArmLayout layout;
  layout.segment_count = spec.segment_count();
  layout.links_per_segment = n;
  for (int s = 0; s < spec.segment_count(); ++s) {
    const HingeMechanics h = hinge_mechanics(spec, instance, s, n);
    layout.segment.push_back(h);
    for (int k = 0; k < n; ++k) {
      const double f = instance.friction_factor[static_cast<std::size_t>(s * n + k)];
      layout.hinge_friction_n_m.push_back(spec.friction.curvature_band_per_m *
                                          h.stiffness_n_m_per_rad * h.link_length_m * f);
    }
  }
  for (int a = 0; a < spec.actuator_count(); ++a) {
    const int s = a / 2;
    const SegmentSpec& seg = spec.segments[static_cast<std::size_t>(s)];
    // Unequal actuator lengths make the rest curvature: the lift actuator is longer for > 0.
    const double sign = a % 2 == 0 ? 1.0 : -1.0;
    const double kappa_rest = instance.rest_curvature_per_m[static_cast<std::size_t>(s)];
    layout.actuator_rest_length_m.push_back(seg.length_m *
                                            (1.0 + sign * kappa_rest * 0.5 * seg.width_m()));
    // Fixed tendon: length L + sum(coef * angle); spatial: the chords of k L / n, k = 0..n, whose
    // straight length is L as well.
    layout.tendon_length_offset_m.push_back(options.spatial_tendons ? 0.0 : seg.length_m);
  }
  for (int s = 0; s < spec.segment_count(); ++s) {
    const double l = layout.segment[static_cast<std::size_t>(s)].link_length_m;
    for (int k = 0; k < n; ++k) {
      if (k > 0) {
        layout.body_offset_m.push_back(l);
      } else if (s == 0) {
        layout.body_offset_m.push_back(0.5 * l);
      } else {
        layout.body_offset_m.push_back(
            0.5 * layout.segment[static_cast<std::size_t>(s - 1)].link_length_m + 0.5 * l);
      }
    }
  }
  layout.tip_x_m = 0.5 * layout.segment.back().link_length_m;
  for (int s = 0; s < spec.segment_count(); ++s) {
    const SegmentSpec& seg = spec.segments[static_cast<std::size_t>(s)];
    if (seg.plate_count != spec.segments[0].plate_count) {
      throw std::invalid_argument("MJCF builder: every segment must have the same plate count");
    }
    const double l = layout.segment[static_cast<std::size_t>(s)].link_length_m;
    for (int j = 0; j < seg.plate_count; ++j) {
      const double arc = seg.length_m * j / (seg.plate_count - 1);
      if (arc < 0.5 * l) {
        // Before the segment's first hinge: on the world (base) or the previous segment's last
        // body.
        if (s == 0) {
          layout.plate_link.push_back(-1);
          layout.plate_x_m.push_back(arc);
        } else {
          layout.plate_link.push_back(s * n - 1);
          layout.plate_x_m.push_back(
              0.5 * layout.segment[static_cast<std::size_t>(s - 1)].link_length_m + arc);
        }
        continue;
      }
      const int k = std::min(static_cast<int>(std::floor((arc - 0.5 * l) / l + 1e-9)), n - 1);
      layout.plate_link.push_back(s * n + k);
      layout.plate_x_m.push_back(arc - (k + 0.5) * l);
    }
  }
  return layout;
}

std::string build_arm_mjcf(const ArmSpec& spec, const ArmInstance& instance,
                           const MjcfOptions& options) {
  const ArmLayout layout = arm_layout(spec, instance, options);
  const int n = options.links_per_segment;
  const double gravity = spec.mount.gravity_m_per_s2 * spec.mount.weight_fraction;
  std::string x;
  x += "<mujoco model=\"staged_soft_arm_" + spec.configuration.name + "\">\n";
  x += "  <compiler angle=\"radian\"/>\n";
  x += "  <option timestep=\"" + num(options.timestep_s) +
       "\" integrator=\"Euler\" gravity=\"0 0 " + num(-gravity) + "\">\n";
  x += std::string("    <flag contact=\"disable\" equality=\"disable\" limit=\"disable\"") +
       (options.mujoco_frictionloss ? "" : " constraint=\"disable\"") + "/>\n";
  x += "  </option>\n  <worldbody>\n";

  const auto site_name = [](int actuator, int index) {
    return "site" + std::to_string(actuator) + "_" + std::to_string(index);
  };
  // Spatial tendon sites at arc k L / n of each segment: site 0 on the body before the segment's
  // first hinge (the world for segment 0), site k >= 1 in the middle of body s n + k - 1.
  const auto sites = [&](int s, int k, double x, const std::string& indent_text) {
    std::string out;
    for (int a = 2 * s; a < 2 * s + 2; ++a) {
      out += indent_text + "<site name=\"" + site_name(a, k) + "\" pos=\"" + num(x) + " 0 " +
             num(actuator_z(spec, a)) + "\" size=\"0.002\"/>\n";
    }
    return out;
  };
  if (options.spatial_tendons) x += sites(0, 0, 0.0, "    ");
  std::string indent = "    ";
  for (int s = 0; s < spec.segment_count(); ++s) {
    const HingeMechanics& h = layout.segment[static_cast<std::size_t>(s)];
    for (int k = 0; k < n; ++k) {
      const int i = s * n + k;
      const LinkMass m = body_mass(spec, i, layout);
      x += indent + "<body name=\"link" + std::to_string(i) + "\" pos=\"" +
           num(layout.body_offset_m[static_cast<std::size_t>(i)]) + " 0 0\">\n";
      indent += "  ";
      x += indent + "<inertial pos=\"" + num(m.com_x_m) + " 0 0\" mass=\"" + num(m.mass_kg) +
           "\" diaginertia=\"" + num(m.inertia.x()) + " " + num(m.inertia.y()) + " " +
           num(m.inertia.z()) + "\"/>\n";
      x += indent + "<joint name=\"hinge" + std::to_string(i) +
           "\" type=\"hinge\" axis=\"0 -1 0\" stiffness=\"" + num(h.stiffness_n_m_per_rad) +
           "\" damping=\"" + num(h.damping_n_m_s_per_rad) + "\" springref=\"" +
           num(h.rest_angle_rad) + "\"";
      if (options.mujoco_frictionloss) {
        x +=
            " frictionloss=\"" + num(layout.hinge_friction_n_m[static_cast<std::size_t>(i)]) + "\"";
      }
      x += "/>\n";
      if (options.spatial_tendons) {
        x += sites(s, k + 1, 0.5 * h.link_length_m, indent);
        if (k == n - 1 && s + 1 < spec.segment_count()) {
          x += sites(s + 1, 0, 0.5 * h.link_length_m, indent);
        }
      }
    }
  }
  for (int i = layout.link_count() - 1; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    x += indent + "</body>\n";
  }
  x += "  </worldbody>\n  <tendon>\n";
  for (int a = 0; a < spec.actuator_count(); ++a) {
    const int s = a / 2;
    const std::string name = "tendon" + std::to_string(a);
    if (options.spatial_tendons) {
      x += "    <spatial name=\"" + name + "\">\n";
      for (int k = 0; k <= n; ++k) x += "      <site site=\"" + site_name(a, k) + "\"/>\n";
      x += "    </spatial>\n";
    } else {
      x += "    <fixed name=\"" + name + "\">\n";
      const double coef = -actuator_z(spec, a);  // the actuator below the centre line lengthens
      for (int k = 0; k < n; ++k) {
        x += "      <joint joint=\"hinge" + std::to_string(s * n + k) + "\" coef=\"" + num(coef) +
             "\"/>\n";
      }
      x += "    </fixed>\n";
    }
  }
  x += "  </tendon>\n  <actuator>\n";
  for (int a = 0; a < spec.actuator_count(); ++a) {
    x += "    <motor name=\"actuator" + std::to_string(a) + "\" tendon=\"tendon" +
         std::to_string(a) + "\" gear=\"1\" ctrllimited=\"false\"/>\n";
  }
  x += "  </actuator>\n</mujoco>\n";
  return x;
}

}  // namespace sb::sim
