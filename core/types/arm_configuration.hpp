// Staged soft-arm configurations: the segment widths from the base to the tip, and the load state
// of each segment (which segments hang beyond it). Shared by the simulator, the logs and the
// estimators.
#pragma once

#include <string>
#include <vector>

namespace sb {

struct ArmConfiguration {
  std::string name;  // "80-65-50": widths in mm, base first
  std::vector<int> segment_width_mm;

  int segment_count() const { return static_cast<int>(segment_width_mm.size()); }
  double width_m(int segment) const {
    return segment_width_mm[static_cast<std::size_t>(segment)] * 1e-3;
  }
};

// The configuration an arm log gives for an arm not yet identified: a rig's calibration sweep,
// recorded to find out which arm is mounted (docs/arm-log.md). It is no configuration: nothing
// parses it, and only the configuration classifier reads such a log.
inline constexpr const char* kUnknownArmConfiguration = "unknown";

// Parses "80-65-50". Throws InputError naming `where` (a file:line prefix or a description) when
// the text is not widths in mm joined by '-', a width is not positive, or a segment is wider than
// the one below it (staged arms taper towards the tip).
ArmConfiguration parse_arm_configuration(const std::string& name, const std::string& where);

// The load state of segment `segment`: the widths of the segments distal to it joined by '-'
// ("65-50" for the base of 80-65-50), "none" for the tip segment.
std::string arm_load_state(const ArmConfiguration& configuration, int segment);

}  // namespace sb
