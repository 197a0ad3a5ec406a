#include "sim/softarm/arm_spec.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "core/io/parse_util.hpp"
#include "core/scenario/schema.hpp"
#include "core/scenario/value.hpp"

namespace sb::sim {

namespace {

using scenario::Section;
using scenario::Value;

constexpr double kPi = geom::kPi;

const Section& arm_schema() {
  static const Section schema = [] {
    Section s("a staged soft arm: segment types, configurations, mount, variation");
    s.add_required_path("actuator", "the actuator spec file");
    s.add_required_path("pneumatics", "the pneumatic board spec file");
    s.add_required_path("mocap", "the motion-capture spec file");
    s.add_string_list("segment_types", {}, {}, "one spec file per segment type");
    s.add_string_list("configurations", {}, {}, "tapered configurations, widths in mm base first");
    Section& mount = s.add_section("mount", "how the arm is held");
    mount.add_optional_float("gravity_m_per_s2", "m_per_s2", "gravitational acceleration")
        .range(0.0, 20.0);
    mount.add_optional_float("weight_fraction", "", "share of the weight that loads the bending")
        .range(0.0, 1.0);
    Section& m = s.add_section("manufacturing", "per-instance variation");
    m.add_optional_float("stiffness_sigma", "", "relative spread of segment stiffness")
        .range(0.0, 0.5);
    m.add_optional_float("area_sigma", "", "relative spread of actuator area").range(0.0, 0.5);
    m.add_optional_float("rest_curvature_sigma_per_m", "per_m", "spread of rest curvature")
        .range(0.0, 5.0);
    Section& f = s.add_section("friction", "dry hinge friction");
    f.add_optional_float("curvature_band_per_m", "per_m", "curvature offset held by friction")
        .range(0.0, 2.0);
    f.add_optional_float("sigma", "", "relative spread from hinge to hinge").range(0.0, 1.0);
    f.add_optional_float("presliding_stiffness_ratio", "", "Dahl stiffness / hinge stiffness")
        .range(0.1, 100.0);
    return s;
  }();
  return schema;
}

const Section& actuator_schema() {
  static const Section schema = [] {
    Section s("a longitudinal extending actuator");
    s.add_required_string("name", "short name");
    Section& g = s.add_section("geometry", "tube geometry");
    g.add_optional_float("length_m", "m", "rest length").range(0.01, 2.0);
    g.add_optional_float("inner_diameter_m", "m", "bore").range(1e-4, 0.1);
    g.add_optional_float("wall_thickness_m", "m", "wall").range(1e-5, 0.05);
    Section& m = s.add_section("material", "elastomer");
    m.add_optional_float("density_kg_per_m3", "kg_per_m3", "density").range(100.0, 5000.0);
    m.add_optional_float("youngs_modulus_kpa", "kpa", "small-strain modulus").range(1.0, 1e5);
    m.add_optional_float("locking_invariant", "", "Gent J_m").range(0.05, 1e4);
    m.add_optional_float("relaxation_time_s", "s", "viscous relaxation time").range(1e-4, 10.0);
    Section& sh = s.add_section("sheath", "braided sleeve");
    sh.add_optional_float("inflated_diameter_m", "m", "sleeve inner diameter").range(1e-4, 0.1);
    sh.add_optional_float("braid_angle_deg", "deg", "braid angle to the axis at rest")
        .range(55.0, 89.0);
    sh.add_optional_float("mass_kg", "kg", "sleeve mass").range(0.0, 1.0);
    sh.add_optional_float("end_fittings_mass_kg", "kg", "end plugs and fitting").range(0.0, 1.0);
    Section& p = s.add_section("pressure", "pressure range");
    p.add_optional_float("max_psi", "psi", "highest allowed pressure").range(0.1, 100.0);
    return s;
  }();
  return schema;
}

const Section& segment_schema() {
  static const Section schema = [] {
    Section s("one segment type");
    s.add_required_int("width_mm", "distance between the actuator axes").range(5, 500);
    s.add_optional_float("length_m", "m", "segment length").range(0.01, 2.0);
    Section& p = s.add_section("plates", "radial support plates");
    p.add_int("count", 6, "plates, both end plates included").range(3, 50);
    p.add_optional_float("mass_kg", "kg", "mass of one plate").range(0.0, 1.0);
    return s;
  }();
  return schema;
}

const Section& pneumatics_schema() {
  static const Section schema = [] {
    Section s("the pneumatic board");
    Section& air = s.add_section("air", "air");
    air.add_optional_float("temperature_k", "k", "temperature").range(200.0, 400.0);
    air.add_optional_float("atmosphere_kpa", "kpa", "ambient pressure").range(50.0, 120.0);
    Section& pump = s.add_section("pump", "the diaphragm pump");
    pump.add_optional_float("free_flow_l_per_min", "l_per_min", "free-air flow").range(0.01, 100.0);
    pump.add_optional_float("stall_psi", "psi", "shut-off pressure").range(0.1, 100.0);
    pump.add_optional_float("manifold_volume_cm3", "cm3", "manifold volume").range(0.1, 1e4);
    Section& relief = s.add_section("relief", "relief valves");
    relief.add_optional_float("crack_psi", "psi", "opening pressure").range(0.0, 100.0);
    relief.add_optional_float("full_psi", "psi", "fully open, the hard bound").range(0.1, 100.0);
    Section& valves = s.add_section("valves", "solenoid valves");
    valves.add_optional_float("inflate_orifice_m", "m", "effective diameter").range(1e-5, 0.01);
    valves.add_optional_float("vent_orifice_m", "m", "effective diameter").range(1e-5, 0.01);
    valves.add_optional_float("critical_pressure_ratio", "", "ISO 6358 b").range(0.05, 0.95);
    Section& tube = s.add_section("tube", "accumulator tube");
    tube.add_optional_float("accumulator_volume_cm3", "cm3", "board-side volume").range(0.1, 1e4);
    tube.add_optional_float("bore_m", "m", "tube bore").range(1e-4, 0.05);
    tube.add_optional_float("length_m", "m", "tube length").range(0.01, 100.0);
    Section& sensor = s.add_section("sensor", "pressure sensors");
    sensor.add_required_string("model", "sensor model");
    sensor.add_optional_float("range_psi", "psi", "full scale").range(0.1, 1000.0);
    sensor.add_int("bits", 14, "output resolution").range(4, 24);
    sensor.add_optional_float("noise_counts", "counts", "white noise, standard deviation")
        .range(0.0, 1e4);
    sensor.add_optional_float("offset_sigma_psi", "psi", "per-sensor offset spread")
        .range(0.0, 10.0);
    return s;
  }();
  return schema;
}

const Section& mocap_schema() {
  static const Section schema = [] {
    Section s("the motion capture");
    Section& m = s.add_section("markers", "markers on each plate");
    m.add_float_list("offsets_y_m", {}, "m", "offset of each marker across the bending plane")
        .range(-1.0, 1.0);
    Section& n = s.add_section("noise", "position noise");
    n.add_optional_float("sigma_m", "m", "standard deviation per coordinate").range(0.0, 0.1);
    Section& d = s.add_section("dropouts", "lost markers");
    d.add_optional_float("start_probability", "", "per visible marker and frame").range(0.0, 1.0);
    d.add_optional_float("recover_probability", "", "per lost marker and frame").range(0.0, 1.0);
    return s;
  }();
  return schema;
}

// A number the file must give (optional keys in the schema, required here so that a missing
// physical value is an error rather than a silent default).
double need(const Value& section, const std::string& key) {
  const Value* v = section.find(key);
  if (v == nullptr) throw error_at(section, "missing '" + key + "'");
  return v->as_double();
}

Value load_checked(const std::filesystem::path& path, const Section& schema,
                   const std::string& what) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError::in_file(path.string(), "no such " + what + " spec file");
  }
  return scenario::validate(scenario::load_yaml_file(path), schema);
}

// `max_psi_at` and `length_at` receive where the pressure limit and the length are written.
ActuatorSpec read_actuator(const std::filesystem::path& path, std::string& max_psi_at,
                           std::string& length_at) {
  const Value v = load_checked(path, actuator_schema(), "actuator");
  ActuatorSpec a;
  a.name = v.at("name").as_string();
  const Value& g = v.at("geometry");
  a.length_m = need(g, "length_m");
  length_at = g.at("length_m").where();
  a.inner_diameter_m = need(g, "inner_diameter_m");
  a.wall_thickness_m = need(g, "wall_thickness_m");
  const Value& m = v.at("material");
  a.density_kg_per_m3 = need(m, "density_kg_per_m3");
  a.youngs_modulus_pa = need(m, "youngs_modulus_kpa") * 1e3;
  a.locking_invariant = need(m, "locking_invariant");
  a.relaxation_time_s = need(m, "relaxation_time_s");
  const Value& sh = v.at("sheath");
  a.inflated_diameter_m = need(sh, "inflated_diameter_m");
  a.braid_angle_rad = geom::deg2rad(need(sh, "braid_angle_deg"));
  a.sheath_mass_kg = need(sh, "mass_kg");
  a.end_fittings_mass_kg = need(sh, "end_fittings_mass_kg");
  a.max_pressure_psi = need(v.at("pressure"), "max_psi");
  max_psi_at = v.at("pressure").at("max_psi").where();
  if (!(a.inflated_diameter_m >= a.inner_diameter_m)) {
    throw error_at(sh.at("inflated_diameter_m"),
                   "'inflated_diameter_m' must be at least the tube's inner diameter (" +
                       io::detail::to_text(a.inner_diameter_m) + " m)");
  }
  return a;
}

// `count_at` and `length_at` receive where the plate count and the length are written
// ("file:line:column"), for messages that compare segments.
SegmentSpec read_segment(const std::filesystem::path& path, std::string& count_at,
                         std::string& length_at) {
  const Value v = load_checked(path, segment_schema(), "segment");
  SegmentSpec s;
  s.source = path.string();
  s.width_mm = static_cast<int>(v.at("width_mm").as_int());
  s.length_m = need(v, "length_m");
  length_at = v.at("length_m").where();
  const Value& p = v.at("plates");
  s.plate_count = static_cast<int>(p.at("count").as_int());
  count_at = p.at("count").where();
  s.plate_mass_kg = need(p, "mass_kg");
  return s;
}

// `relief_full_at` receives where the relief valves' hard bound is written.
void read_pneumatics(const std::filesystem::path& path, PneumaticsSpec& pn,
                     PressureSensorSpec& sensor, std::string& relief_full_at) {
  const Value v = load_checked(path, pneumatics_schema(), "pneumatics");
  const Value& air = v.at("air");
  pn.temperature_k = need(air, "temperature_k");
  pn.atmosphere_pa = need(air, "atmosphere_kpa") * 1e3;
  const Value& pump = v.at("pump");
  pn.pump_free_flow_m3_per_s = need(pump, "free_flow_l_per_min") * 1e-3 / 60.0;
  pn.pump_stall_psi = need(pump, "stall_psi");
  pn.manifold_volume_m3 = need(pump, "manifold_volume_cm3") * 1e-6;
  const Value& relief = v.at("relief");
  pn.relief_crack_psi = need(relief, "crack_psi");
  pn.relief_full_psi = need(relief, "full_psi");
  relief_full_at = relief.at("full_psi").where();
  if (!(pn.relief_full_psi > pn.relief_crack_psi)) {
    throw error_at(relief.at("full_psi"), "'full_psi' must exceed 'crack_psi' (" +
                                              io::detail::to_text(pn.relief_crack_psi) + " psi)");
  }
  const Value& valves = v.at("valves");
  pn.inflate_orifice_m = need(valves, "inflate_orifice_m");
  pn.vent_orifice_m = need(valves, "vent_orifice_m");
  pn.critical_pressure_ratio = need(valves, "critical_pressure_ratio");
  const Value& tube = v.at("tube");
  pn.accumulator_volume_m3 = need(tube, "accumulator_volume_cm3") * 1e-6;
  pn.tube_bore_m = need(tube, "bore_m");
  pn.tube_length_m = need(tube, "length_m");
  const Value& s = v.at("sensor");
  sensor.model = s.at("model").as_string();
  sensor.range_psi = need(s, "range_psi");
  sensor.bits = static_cast<int>(s.at("bits").as_int());
  sensor.noise_counts = need(s, "noise_counts");
  sensor.offset_sigma_psi = need(s, "offset_sigma_psi");
}

MocapSpec read_mocap(const std::filesystem::path& path) {
  const Value v = load_checked(path, mocap_schema(), "mocap");
  MocapSpec m;
  const Value& offsets = v.at("markers").at("offsets_y_m");
  m.marker_offsets_y_m = offsets.as_doubles();
  if (m.marker_offsets_y_m.empty()) {
    throw error_at(offsets, "'offsets_y_m' must list at least one marker a plate");
  }
  m.noise_sigma_m = need(v.at("noise"), "sigma_m");
  const Value& d = v.at("dropouts");
  m.dropout_start_probability = need(d, "start_probability");
  m.dropout_recover_probability = need(d, "recover_probability");
  // A marker lost for good: within seconds no marker is seen and no curvature can be fitted.
  if (m.dropout_start_probability > 0.0 && !(m.dropout_recover_probability > 0.0)) {
    throw error_at(d.at("recover_probability"),
                   "'recover_probability' is 0 while 'start_probability' is " +
                       io::detail::to_text(m.dropout_start_probability) +
                       ": every lost marker would stay lost; give it a chance above 0, or set "
                       "both to 0 for no dropouts");
  }
  return m;
}

std::filesystem::path arm_file(const std::filesystem::path& models_dir) {
  return models_dir / "arms" / "arm.yaml";
}

}  // namespace

double ActuatorSpec::wall_area_m2() const {
  const double ro = 0.5 * outer_diameter_m();
  const double ri = 0.5 * inner_diameter_m;
  return kPi * (ro * ro - ri * ri);
}

double ActuatorSpec::effective_area_m2() const {
  const double c2 = std::cos(braid_angle_rad) * std::cos(braid_angle_rad);
  const double s2 = 1.0 - c2;
  return kPi * inflated_diameter_m * inflated_diameter_m / 4.0 * (1.0 - 3.0 * c2) / s2;
}

double ActuatorSpec::lock_strain() const {
  const double c = std::cos(braid_angle_rad);
  return 1.0 / std::sqrt(3.0 * c * c) - 1.0;
}

double ActuatorSpec::mass_kg() const {
  return density_kg_per_m3 * wall_area_m2() * length_m + sheath_mass_kg + end_fittings_mass_kg;
}

double ActuatorSpec::tube_flexural_rigidity_n_m2() const {
  const double ro = 0.5 * outer_diameter_m();
  const double ri = 0.5 * inner_diameter_m;
  return youngs_modulus_pa * kPi * (ro * ro * ro * ro - ri * ri * ri * ri) / 4.0;
}

const scenario::Section& arm_spec_schema(const std::string& kind) {
  if (kind == "arm") return arm_schema();
  if (kind == "actuator") return actuator_schema();
  if (kind == "segment") return segment_schema();
  if (kind == "pneumatics") return pneumatics_schema();
  if (kind == "mocap") return mocap_schema();
  throw std::invalid_argument("arm_spec_schema: no spec file kind '" + kind + "'");
}

std::vector<std::string> arm_configuration_names(const std::filesystem::path& models_dir) {
  const auto path = arm_file(models_dir);
  const Value v = load_checked(path, arm_schema(), "arm");
  std::vector<std::string> names;
  for (const auto& item : v.at("configurations").items()) names.push_back(item.as_string());
  return names;
}

ArmSpec load_arm_spec(const std::filesystem::path& models_dir, const std::string& configuration,
                      const std::string& where) {
  const auto path = arm_file(models_dir);
  const Value v = load_checked(path, arm_schema(), "arm");
  ArmSpec spec;
  spec.source = path.string();

  // The listed configurations must themselves be valid tapered arms.
  for (const auto& item : v.at("configurations").items()) {
    parse_arm_configuration(item.as_string(), item.where());
    spec.known_configurations.push_back(item.as_string());
  }

  std::map<int, SegmentSpec> types;
  std::map<int, std::string> count_at, length_at;  // by width
  const Value& list = v.at("segment_types");
  if (list.items().empty()) throw error_at(list, "'segment_types' must list at least one file");
  for (const auto& item : list.items()) {
    const std::filesystem::path file = path.parent_path() / item.as_string();
    std::string at, length;
    SegmentSpec s = read_segment(file, at, length);
    if (types.count(s.width_mm) != 0) {
      throw error_at(item, "segment type '" + item.as_string() + "' has width " +
                               std::to_string(s.width_mm) + " mm, as " +
                               types.at(s.width_mm).source + " does; each width once");
    }
    types.emplace(s.width_mm, s);
    count_at.emplace(s.width_mm, at);
    length_at.emplace(s.width_mm, length);
  }

  spec.configuration = parse_arm_configuration(configuration, where);
  for (const int w : spec.configuration.segment_width_mm) {
    const auto it = types.find(w);
    if (it == types.end()) {
      std::string known;
      for (auto t = types.begin(); t != types.end(); ++t) {
        known += (known.empty() ? "" : ", ") + std::to_string(t->first);
      }
      throw InputError(where + ": arm configuration '" + configuration + "': no segment type " +
                       std::to_string(w) + " mm wide; known widths (" + path.string() +
                       "): " + known);
    }
    spec.segments.push_back(it->second);
  }
  // The motion capture and the arm-log format (docs/arm-log.md) place the same number of plates
  // on every segment.
  const SegmentSpec& base = spec.segments.front();
  for (const SegmentSpec& seg : spec.segments) {
    if (seg.plate_count != base.plate_count) {
      throw InputError(
          count_at.at(seg.width_mm) + ": the " + std::to_string(seg.width_mm) + " mm segment has " +
          std::to_string(seg.plate_count) + " plates, the base's " + std::to_string(base.width_mm) +
          " mm segment " + std::to_string(base.plate_count) + " (" + count_at.at(base.width_mm) +
          "); the segments of arm configuration '" + configuration + "' need the same plate count");
    }
  }

  std::string max_psi_at, actuator_length_at;
  std::string relief_full_at;
  spec.actuator = read_actuator(v.at("actuator").as_string(), max_psi_at, actuator_length_at);
  // A segment is its two actuators between the base and tip plates: its length is theirs (the
  // simulator takes the strains from the one and the bladders' volume and mass from the other).
  for (const SegmentSpec& seg : spec.segments) {
    if (std::abs(seg.length_m - spec.actuator.length_m) > 1e-9 * spec.actuator.length_m) {
      throw InputError(length_at.at(seg.width_mm) + ": the " + std::to_string(seg.width_mm) +
                       " mm segment is " + io::detail::to_text(seg.length_m) +
                       " m long, its actuators " + io::detail::to_text(spec.actuator.length_m) +
                       " m (" + actuator_length_at + "); a segment is as long as its actuators");
    }
  }
  read_pneumatics(v.at("pneumatics").as_string(), spec.pneumatics, spec.pressure_sensor,
                  relief_full_at);
  if (!(spec.pneumatics.relief_full_psi <= spec.actuator.max_pressure_psi + 1e-12)) {
    throw InputError(relief_full_at + ": relief 'full_psi' (" +
                     io::detail::to_text(spec.pneumatics.relief_full_psi) +
                     " psi) exceeds the actuator's max_psi (" +
                     io::detail::to_text(spec.actuator.max_pressure_psi) + " psi, " + max_psi_at +
                     ")");
  }
  spec.mocap = read_mocap(v.at("mocap").as_string());

  const Value& mount = v.at("mount");
  spec.mount.gravity_m_per_s2 = need(mount, "gravity_m_per_s2");
  spec.mount.weight_fraction = need(mount, "weight_fraction");
  const Value& m = v.at("manufacturing");
  spec.manufacturing.stiffness_sigma = need(m, "stiffness_sigma");
  spec.manufacturing.area_sigma = need(m, "area_sigma");
  spec.manufacturing.rest_curvature_sigma_per_m = need(m, "rest_curvature_sigma_per_m");
  const Value& f = v.at("friction");
  spec.friction.curvature_band_per_m = need(f, "curvature_band_per_m");
  spec.friction.sigma = need(f, "sigma");
  spec.friction.presliding_stiffness_ratio = need(f, "presliding_stiffness_ratio");
  return spec;
}

}  // namespace sb::sim
