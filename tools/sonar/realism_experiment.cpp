// The realism report (issue: real logs): simulated frames beside real ones, compared by their
// intensity histogram, the speckle fit of the whole image (Rayleigh and K distribution) and the
// mean intensity against range, and the frame scorer run on the real frames unchanged.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "core/geometry/sonar_fan.hpp"
#include "core/geometry/sonar_polar.hpp"
#include "core/io/sonar_log.hpp"
#include "core/metrics/sonar_realism.hpp"
#include "core/report/canvas.hpp"
#include "core/report/figure.hpp"
#include "core/report/format.hpp"
#include "tools/sonar/sonar_experiments.hpp"
#include "tools/sonar/sonar_scoring.hpp"

namespace sb::tools {

namespace {

constexpr int kFanWidthPx = 600;
// The tallest fan drawn: a sector reaching about 0.9 deg from the centre line at most (a fan of
// width w is w / (2 sin(half sector)) pixels tall), so that no narrow log asks for gigabytes.
constexpr int kMaxFanHeightPx = 20000;

// What the report needs of the real log, found before anything is simulated or written: its
// statistics and the fan of its first ping. A log the readers accept can still defeat them (every
// intensity 0, a sector whose outer beam edges reach 90 deg): that is bad input, named by its log.
struct RealSide {
  metrics::RealismStats stats;
  geom::FanImage fan;
};

RealSide compare_real(const std::vector<SonarPing>& real, const std::string& real_path,
                      const metrics::RealismOptions& ro) {
  const auto num = [](double x) {
    return report::format_number(x, report::NumberFormat::kGeneral, 4);
  };
  const auto refuse = [&](const std::string& why) {
    return InputError::in_file(real_path, "cannot be compared with simulated pings: " + why);
  };
  for (std::size_t k = 0; k < real.size(); ++k) {
    if (real[k].beams() < 2 || real[k].range_bins() < 2) {
      throw refuse("ping " + std::to_string(k) + " is " + std::to_string(real[k].range_bins()) +
                   " x " + std::to_string(real[k].beams()) +
                   " (range bins x beams); expected at least 2 of each");
    }
  }
  RealSide out;
  try {
    out.stats = metrics::realism_stats(real, ro);
  } catch (const std::invalid_argument& e) {
    throw refuse(e.what());
  }
  const SonarPing& p = real.front();
  const double left = geom::bearing_of_beam(p, -0.5);
  const double right = geom::bearing_of_beam(p, static_cast<double>(p.beams()) - 0.5);
  const double half = std::max(std::abs(left), std::abs(right));
  const double r_max = geom::range_of_bin(p, static_cast<double>(p.range_bins()) - 0.5);
  if (!(half < 0.5 * geom::kPi) || !(r_max > 0.0) || !std::isfinite(r_max)) {
    throw refuse("ping 0's outer beam edges reach " + num(geom::rad2deg(half)) +
                 " deg and its last range bin " + num(r_max) +
                 " m; a fan needs a sector narrower than 180 deg and finite positive ranges");
  }
  if (!(static_cast<double>(kFanWidthPx - 1) / (2.0 * std::sin(half)) <= kMaxFanHeightPx)) {
    throw refuse("ping 0's sector reaches only " + num(geom::rad2deg(half)) +
                 " deg from the centre line; its " + std::to_string(kFanWidthPx) +
                 "-pixel fan would be taller than " + std::to_string(kMaxFanHeightPx) + " pixels");
  }
  try {
    out.fan = geom::fan_image(p, kFanWidthPx);
  } catch (const std::invalid_argument& e) {
    throw refuse(e.what());
  }
  return out;
}

report::PngBytes side_by_side(const geom::FanImage& a, const SonarPing& simulated) {
  const int w = kFanWidthPx;
  const geom::FanImage b = geom::fan_image(simulated, w);
  const int h = std::max(a.height, b.height);
  report::Canvas canvas(2 * w + 30, h + 50, report::Rgb{255, 255, 255});
  for (int k = 0; k < 2; ++k) {
    const geom::FanImage& f = k == 0 ? a : b;
    const std::vector<float> v(f.gray.begin(), f.gray.end());
    canvas.scalar_image(v.data(), f.height, f.width, 0.0, 255.0, report::Colormap::kGray,
                        report::Rgb{0, 0, 0}, k * (w + 30), 50 + h - f.height, f.width, f.height);
    canvas.text(k == 0 ? "real" : "simulated", k * (w + 30) + 10, 35, 0.9, report::Rgb{0, 0, 0}, 2,
                0.0, 1.0);
  }
  return canvas.png();
}

// The real log of sonar.realism.real, read and checked as the report needs it.
struct RealLog {
  std::string path;
  std::vector<SonarPing> pings;
  RealSide side;
};

RealLog read_real_log(const scenario::Value& s) {
  const scenario::Value& r = s.at("realism");
  RealLog log;
  log.path = r.at("real").as_string();
  if (log.path.empty()) {
    const auto& o = r.origin();
    throw InputError::at_line(o.file, o.line, o.column,
                              "sonar.realism.real must name a real log (an Oculus message file, "
                              "an ARIS file or an image-folder log)");
  }
  log.pings = io::read_sonar_log(log.path);
  if (log.pings.empty()) throw InputError::in_file(log.path, "holds no ping");
  metrics::RealismOptions ro;
  ro.range_bands = static_cast<std::size_t>(r.at("range_bands").as_int());
  log.side = compare_real(log.pings, log.path, ro);
  return log;
}

}  // namespace

void check_realism_experiment(const scenario::Value& s) { read_real_log(s); }

void run_realism_experiment(const SonarLab& lab, const scenario::Value& s, RunContext& ctx) {
  const scenario::Value& r = s.at("realism");
  const RealLog real_log = read_real_log(s);
  const std::string& real_path = real_log.path;
  const std::vector<SonarPing>& real = real_log.pings;
  const RealSide& real_side = real_log.side;
  metrics::RealismOptions ro;
  ro.range_bands = static_cast<std::size_t>(r.at("range_bands").as_int());
  const double duration = s.at("duration_s").as_double();
  const SonarPass pass =
      simulate_pass(lab, lab.scene, lab.path, duration, lab.stream("realism", 0));
  std::vector<SonarPing> simulated;
  for (const auto& f : pass.frames) simulated.push_back(f.ping);

  const metrics::RealismStats& a = real_side.stats;
  const metrics::RealismStats b = metrics::realism_stats(simulated, ro);
  const double distance = metrics::histogram_distance(a.histogram, b.histogram);

  report::Table t("Realism: " + std::to_string(real.size()) + " real ping(s) of " +
                  std::filesystem::path(real_path).filename().string() + " beside " +
                  std::to_string(simulated.size()) + " simulated " + lab.spec.name + " pings");
  t.add_column("statistic").add_column("real", report::NumberFormat::kGeneral, 4);
  t.add_column("simulated", report::NumberFormat::kGeneral, 4);
  auto row = [&](const std::string& name, double x, double y) { t.add_row({name, x, y}); };
  row("range bins", static_cast<double>(real[0].range_bins()),
      static_cast<double>(simulated[0].range_bins()));
  row("beams", static_cast<double>(real[0].beams()), static_cast<double>(simulated[0].beams()));
  row("mean intensity", a.speckle.mean, b.speckle.mean);
  row("Rayleigh sigma", a.speckle.rayleigh_sigma, b.speckle.rayleigh_sigma);
  row("Rayleigh KS distance", a.speckle.rayleigh_ks, b.speckle.rayleigh_ks);
  row("K-distribution shape nu", a.speckle.k_shape, b.speckle.k_shape);
  row("K-distribution KS distance", a.speckle.k_ks, b.speckle.k_ks);
  t.add_row({std::string("histogram distance (total variation)"), distance, distance});
  ctx.tables.push_back(t);
  auto fit_json = [](const metrics::RealismStats& x) {
    return nlohmann::json{{"mean", x.speckle.mean},
                          {"rayleigh_sigma", x.speckle.rayleigh_sigma},
                          {"rayleigh_ks", x.speckle.rayleigh_ks},
                          {"k_shape", std::isfinite(x.speckle.k_shape) ? x.speckle.k_shape : -1.0},
                          {"k_ks", x.speckle.k_ks}};
  };
  ctx.metrics["realism"] = {{"real", fit_json(a)},
                            {"simulated", fit_json(b)},
                            {"histogram_distance", distance},
                            {"real_pings", real.size()},
                            {"simulated_pings", simulated.size()}};

  // The histograms and the range profiles, real beside simulated.
  report::Series ha{"real", {}, {}}, hb{"simulated", {}, {}};
  for (int k = 0; k < 256; ++k) {
    ha.x.push_back(k);
    ha.y.push_back(a.histogram.fraction[static_cast<std::size_t>(k)]);
    hb.x.push_back(k);
    hb.y.push_back(b.histogram.fraction[static_cast<std::size_t>(k)]);
  }
  report::LinePlotOptions ho;
  ho.title = "intensity histogram";
  ho.x_label = "image value";
  ho.y_label = "fraction of pixels";
  ctx.figures.push_back({"realism_histogram.png", "Intensity histograms, real and simulated.",
                         report::line_plot({ha, hb}, ho)});
  report::Series pa{"real", a.range_profile.range_m, a.range_profile.mean_intensity};
  report::Series pb{"simulated", b.range_profile.range_m, b.range_profile.mean_intensity};
  report::LinePlotOptions po;
  po.title = "mean intensity against range";
  po.x_label = "range [m]";
  po.y_label = "mean image value";
  ctx.figures.push_back(
      {"realism_range.png", "Mean intensity against range.", report::line_plot({pa, pb}, po)});
  ctx.figures.push_back({"realism_frames.png", "A real frame beside a simulated one (fan images).",
                         side_by_side(real_side.fan, simulated[simulated.size() / 2])});

  // The scorer runs on the real frames as on simulated ones.
  if (!s.at("scorer").at("weights").as_string().empty()) {
    const est::FrameScorer scorer = obtain_scorer(lab, s.at("scorer"), ctx);
    std::vector<const SonarPing*> p;
    for (const auto& ping : real) p.push_back(&ping);
    const std::vector<double> scores = scorer.score(p);
    double mean = 0.0;
    for (double x : scores) mean += x / static_cast<double>(scores.size());
    ctx.metrics["realism"]["real_scores_mean"] = mean;
    ctx.metrics["realism"]["real_scores_first"] = scores.front();
    ctx.notes.push_back("The " + est::scorer_kind_name(scorer.kind()) +
                        " scorer gives the real ping(s) a mean score of " +
                        report::format_number(mean, report::NumberFormat::kFixed, 3) + ".");
  }
}

}  // namespace sb::tools
