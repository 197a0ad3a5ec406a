// The record of a lab's built segments: what manufacturing variation drew for each width.
#include <map>
#include <numeric>

#include "core/report/table.hpp"
#include "tools/softarm/arm_experiments.hpp"

namespace sb::tools {

void record_built_segments(const ArmLab& lab, RunContext& ctx) {
  report::Table t("Built segments of the lab");
  t.add_column("segment", report::NumberFormat::kFixed, 0)
      .add_column("stiffness / nominal", report::NumberFormat::kFixed, 3)
      .add_column("rest curvature (1/m)", report::NumberFormat::kFixed, 3)
      .add_column("lift area / nominal", report::NumberFormat::kFixed, 3)
      .add_column("opposite area / nominal", report::NumberFormat::kFixed, 3)
      .add_column("mean friction / nominal", report::NumberFormat::kFixed, 3);
  nlohmann::json& m = ctx.metrics["built_segments"];
  m["arm_seed"] = lab.arm_seed;
  // Every configuration stages the same segment of a width (arm_setup.hpp). The pressure sensors
  // belong to the board, by actuator channel (the configuration with the most channels has all).
  std::vector<double> sensor_offsets;
  std::map<int, std::vector<report::Cell>> rows;
  for (const auto& c : lab.configurations) {
    const sim::ArmInstance& in = lab.arms.at(c.name)->instance();
    if (in.sensor_offset_psi.size() > sensor_offsets.size()) sensor_offsets = in.sensor_offset_psi;
    const auto links = in.friction_factor.size() / static_cast<std::size_t>(c.segment_count());
    for (int s = 0; s < c.segment_count(); ++s) {
      const int w = c.segment_width_mm[static_cast<std::size_t>(s)];
      if (rows.count(w) != 0) continue;
      const auto i = static_cast<std::size_t>(s);
      const auto first = in.friction_factor.begin() + static_cast<std::ptrdiff_t>(i * links);
      const double friction =
          std::accumulate(first, first + static_cast<std::ptrdiff_t>(links), 0.0) /
          static_cast<double>(links);
      m[std::to_string(w) + "mm"] = {{"stiffness_factor", in.stiffness_factor[i]},
                                     {"rest_curvature_per_m", in.rest_curvature_per_m[i]},
                                     {"lift_area_factor", in.area_factor[2 * i]},
                                     {"opposite_area_factor", in.area_factor[2 * i + 1]},
                                     {"mean_friction_factor", friction}};
      rows[w] = {report::Cell(std::to_string(w) + " mm"),  report::Cell(in.stiffness_factor[i]),
                 report::Cell(in.rest_curvature_per_m[i]), report::Cell(in.area_factor[2 * i]),
                 report::Cell(in.area_factor[2 * i + 1]),  report::Cell(friction)};
    }
  }
  m["sensor_offset_psi"] = sensor_offsets;  // by actuator channel, base lift actuator first
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) t.add_row(it->second);
  ctx.tables.push_back(t);
  ctx.notes.push_back("The lab's segments are those of softarm.arm_seed " +
                      std::to_string(lab.arm_seed) +
                      ", drawn from the manufacturing spreads of models/arms; the quasistatic "
                      "model reads only the nominal actuator's characterisation.");
}

}  // namespace sb::tools
