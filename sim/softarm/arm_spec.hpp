// The physical description of a staged soft arm, loaded from the spec files in models/arms/:
// the actuator and its elastomer, the segment types, the mount, the manufacturing spread, the
// pneumatic board and the motion capture. Every value in the files names its source or states its
// assumption; the loader checks types, units (in the key names) and ranges. The defaults below
// are the values of the repository's files.
//
// All values are SI inside (metres, kilograms, pascals, seconds, radians) except pressures, which
// stay in psi as everywhere in the soft-arm code (the seed's unit).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/types/arm_configuration.hpp"

namespace sb::scenario {
class Section;
}

namespace sb::sim {

// One extending actuator: an elastomer tube in a braided sleeve (models/arms/actuator.yaml).
struct ActuatorSpec {
  std::string name;
  double length_m = 0.240;
  double inner_diameter_m = 0.006;
  double wall_thickness_m = 0.0015;
  double density_kg_per_m3 = 1070.0;
  double youngs_modulus_pa = 375e3;    // small-strain axial modulus of the tube in its sleeve
  double locking_invariant = 1.0;      // Gent J_m: the elastic force stiffens as I1 - 3 -> J_m
  double relaxation_time_s = 0.3;      // viscous damping = relaxation time x stiffness
  double inflated_diameter_m = 0.012;  // the sleeve's inner diameter, which bounds the bladder
  double braid_angle_rad = 1.2217305;  // braid angle to the axis at rest (70 deg)
  double sheath_mass_kg = 0.0012;
  double end_fittings_mass_kg = 0.0015;
  double max_pressure_psi = 12.0;

  double outer_diameter_m() const { return inner_diameter_m + 2.0 * wall_thickness_m; }
  // Cross-section of the tube wall, m^2.
  double wall_area_m2() const;
  // Area that turns pressure into axial force at zero strain (McKibben relation, see
  // actuator_law.hpp), m^2.
  double effective_area_m2() const;
  // Strain at which the braid locks and the pressure force vanishes.
  double lock_strain() const;
  // Mass of tube, sleeve and fittings, kg.
  double mass_kg() const;
  // Bending stiffness E I of the tube about its own axis, N m^2.
  double tube_flexural_rigidity_n_m2() const;
};

// One segment type (models/arms/segment_<width>mm.yaml).
struct SegmentSpec {
  int width_mm = 0;  // distance between the two actuators' axes
  double length_m = 0.240;
  int plate_count = 6;         // evenly spaced, both end plates included
  double plate_mass_kg = 0.0;  // each
  std::string source;          // the file it came from

  double width_m() const { return width_mm * 1e-3; }
};

struct MountSpec {
  double gravity_m_per_s2 = 9.81;
  double weight_fraction = 0.2;  // share of the weight that loads the bending (see arm.yaml)
};

// Per-instance variation, drawn once per simulated arm (sim/softarm/arm_instance.hpp).
struct ManufacturingSpec {
  double stiffness_sigma = 0.05;             // relative, per segment
  double area_sigma = 0.03;                  // relative, per actuator
  double rest_curvature_sigma_per_m = 0.08;  // per segment
};

// Dry hinge friction (Dahl model, sim/softarm/hinge_friction.hpp).
struct FrictionSpec {
  double curvature_band_per_m = 0.03;  // friction moment = band x hinge stiffness x link length
  double sigma = 0.25;                 // relative spread from hinge to hinge
  double presliding_stiffness_ratio = 10.0;
};

// The pneumatic board (models/arms/pneumatics.yaml, model in sim/softarm/pneumatics.hpp).
struct PneumaticsSpec {
  double temperature_k = 293.15;
  double atmosphere_pa = 101325.0;
  double pump_free_flow_m3_per_s = 2.5e-3 / 60.0;  // free air, 2.5 L/min
  double pump_stall_psi = 15.0;
  double manifold_volume_m3 = 10e-6;
  double relief_crack_psi = 11.9;
  double relief_full_psi = 12.0;
  double inflate_orifice_m = 0.0006;  // effective diameter
  double vent_orifice_m = 0.0006;
  double critical_pressure_ratio = 0.5;
  double accumulator_volume_m3 = 5e-6;
  double tube_bore_m = 0.001;
  double tube_length_m = 1.0;
};

// The pressure sensors (models/arms/pneumatics.yaml `sensor`).
struct PressureSensorSpec {
  std::string model;
  double range_psi = 15.0;
  int bits = 14;  // counts from 10 % to 90 % of 2^bits span the range
  double noise_counts = 2.0;
  double offset_sigma_psi = 0.015;
};

// The motion capture (models/arms/mocap.yaml).
struct MocapSpec {
  std::vector<double> marker_offsets_y_m;  // one per marker of a plate
  double noise_sigma_m = 3e-4;
  double dropout_start_probability = 0.004;   // per visible marker and frame
  double dropout_recover_probability = 0.25;  // per lost marker and frame

  int markers_per_plate() const { return static_cast<int>(marker_offsets_y_m.size()); }
};

struct ArmSpec {
  ArmConfiguration configuration;     // name and widths, base first
  std::vector<SegmentSpec> segments;  // one per segment of the configuration, base first
  ActuatorSpec actuator;
  MountSpec mount;
  ManufacturingSpec manufacturing;
  FrictionSpec friction;
  PneumaticsSpec pneumatics;
  PressureSensorSpec pressure_sensor;
  MocapSpec mocap;
  std::vector<std::string> known_configurations;  // arm.yaml `configurations`
  std::string source;                             // arm.yaml it came from

  int segment_count() const { return static_cast<int>(segments.size()); }
  int actuator_count() const { return 2 * segment_count(); }
};

// Loads models_dir/arms/arm.yaml and the files it names, and builds the arm of `configuration`
// ("80-65-50": widths in mm, base first). `where` names the origin of the configuration text in
// messages (a "file:line" prefix or a description). Throws sb::InputError naming file:line for a
// bad key, a wrong type or an out-of-range value in any spec file, for a configuration in arm.yaml
// that does not taper, and naming `where` for a configuration that is not widths joined by '-', a
// segment wider than the one below it, or a width with no segment type (listing the known ones).
ArmSpec load_arm_spec(const std::filesystem::path& models_dir, const std::string& configuration,
                      const std::string& where);

// The configurations listed in models_dir/arms/arm.yaml, in file order.
std::vector<std::string> arm_configuration_names(const std::filesystem::path& models_dir);

// The schema the loader checks a spec file of one kind against ("arm", "actuator", "segment",
// "pneumatics" or "mocap"), with every key's range; for tools and tests that walk the values.
// Throws std::invalid_argument for another kind.
const scenario::Section& arm_spec_schema(const std::string& kind);

}  // namespace sb::sim
