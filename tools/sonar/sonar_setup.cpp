#include "tools/sonar/sonar_setup.hpp"

#include <cmath>
#include <map>

#include "core/error.hpp"
#include "core/geometry/se3.hpp"
#include "sim/world/world.hpp"
#include "tools/runners/lidar_setup.hpp"

namespace sb::tools {

void add_sonar_lab_schema(scenario::Section& s) {
  s.add_string("sensor", "gemini_720i", "sonar spec in models/sensors (file stem)");
  s.add_float("max_range_m", 12.0, "m",
              "range window the operator set (the spec's own maximum is the limit)")
      .range(0.5, 1000.0);
  s.add_int("range_bins", 1000, "range bins of the image").range(8, 20000);
  s.add_float("ping_rate_hz", 10.0, "hz", "pings per second (the round trip bounds it)")
      .range(0.01, 1000.0);
  s.add_int("threads", 2, "threads of the renderer and the estimators").range(1, 256);
  scenario::Section& r = s.add_section("render", "the renderer's sampling and effects");
  const sim::SonarRenderOptions d;
  r.add_int("rays_across_beam", d.rays_across_beam, "rays over one beam's width").range(1, 64);
  r.add_int("rays_in_elevation", d.rays_in_elevation, "rays over the elevation span")
      .range(2, 1024);
  r.add_bool("multipath", d.multipath, "one extra specular bounce");
  r.add_bool("speckle", d.speckle, "Rayleigh speckle");
  r.add_bool("noise", d.noise, "the spec's noise floor");
  r.add_bool("pulse_blur", d.pulse_blur, "range blur of the pulse length");
  sim::add_rov_schema(s.add_section("rov", "the ROV carrying the sonar (sim/platform/rov)"));
  sim::add_navigation_schema(
      s.add_section("navigation", "DVL + INS navigation (sim/platform/dvl_ins)"));
  scenario::Section& t = s.add_section("truth", "which features a frame shows (sim/sonar)");
  const sim::FrameTruthOptions dt;
  // The peak of a few dozen speckle pixels alone stands about 7 dB over their median: 12 dB
  // asks for an echo a human would see.
  t.add_float("snr_threshold_db", 12.0, "db", "a visible feature's echo over the noise floor")
      .range(0.0, 100.0);
  t.add_int("min_visible_features", dt.min_visible_features,
            "visible features of one target that make a frame informative")
      .range(1, 100);
  scenario::Section& a = s.add_section("annotator", "the simulated operator (sim/sonar)");
  const sim::AnnotatorOptions da;
  // Draws below seconds_min are drawn again, so a mean below it has no draws to give.
  a.add_float("seconds_mean", da.seconds_mean, "", "seconds per frame, mean")
      .range(da.seconds_min, 600.0);
  a.add_float("seconds_std", da.seconds_std, "", "seconds per frame, std").range(0.0, 600.0);
  a.add_float("click_sigma_px", da.click_sigma_px, "", "hand noise per axis, pixels")
      .range(0.0, 100.0);
  a.add_float("misclick_search_px", da.misclick_search_px, "",
              "a mis-click takes the brightest pixel within this radius")
      .range(0.0, 1000.0);
  sim::add_underwater_schema(s.add_section("underwater", "the scene (sim/world/underwater)"));
  sim::add_inspection_schema(s.add_section("path", "the inspection path (sim/platform)"));
}

SonarLab make_sonar_lab(const scenario::Value& s, const RandomStream& root) {
  SonarLab lab;
  lab.root = root;
  const scenario::Value& sensor = s.at("sensor");
  const std::filesystem::path spec_file = models_dir() / "sensors" / (sensor.as_string() + ".yaml");
  if (!std::filesystem::exists(spec_file)) {
    throw InputError::at_line(sensor.origin().file, sensor.origin().line, sensor.origin().column,
                              "no sonar spec '" + sensor.as_string() + "' (looked for " +
                                  spec_file.filename().string() +
                                  " in the models' sensors folder)");
  }
  lab.spec = sim::load_sonar_spec(spec_file);
  const scenario::Value& range = s.at("max_range_m");
  if (range.as_double() > lab.spec.max_range_m || range.as_double() <= lab.spec.min_range_m) {
    throw InputError::at_line(range.origin().file, range.origin().line, range.origin().column,
                              "max_range_m " + range.as_string() + " is outside the " +
                                  lab.spec.name + "'s range window (" +
                                  std::to_string(lab.spec.min_range_m) + ", " +
                                  std::to_string(lab.spec.max_range_m) + "] m");
  }
  lab.spec.max_range_m = range.as_double();
  lab.spec.range_bins = static_cast<int>(s.at("range_bins").as_int());
  lab.ping_rate_hz = s.at("ping_rate_hz").as_double();
  try {
    sim::check_ping_rate(lab.spec, lab.ping_rate_hz);
  } catch (const std::invalid_argument& e) {
    const auto& o = s.at("ping_rate_hz").origin();
    throw InputError::at_line(o.file, o.line, o.column, e.what());
  }
  const scenario::Value& r = s.at("render");
  lab.render.rays_across_beam = static_cast<int>(r.at("rays_across_beam").as_int());
  lab.render.rays_in_elevation = static_cast<int>(r.at("rays_in_elevation").as_int());
  lab.render.multipath = r.at("multipath").as_bool();
  lab.render.speckle = r.at("speckle").as_bool();
  lab.render.noise = r.at("noise").as_bool();
  lab.render.pulse_blur = r.at("pulse_blur").as_bool();
  lab.render.threads = static_cast<int>(s.at("threads").as_int());
  lab.rov = sim::rov_spec(s.at("rov"));
  lab.navigation = sim::dvl_ins_spec(s.at("navigation"));
  lab.truth = sim::frame_truth_options(lab.spec);
  lab.truth.snr_threshold_db = s.at("truth").at("snr_threshold_db").as_double();
  lab.truth.min_visible_features =
      static_cast<int>(s.at("truth").at("min_visible_features").as_int());
  const scenario::Value& a = s.at("annotator");
  lab.annotator.seconds_mean = a.at("seconds_mean").as_double();
  lab.annotator.seconds_std = a.at("seconds_std").as_double();
  lab.annotator.click_sigma_px = a.at("click_sigma_px").as_double();
  lab.annotator.misclick_search_px = a.at("misclick_search_px").as_double();
  lab.scene = sim::underwater_params(s.at("underwater"));
  lab.path = sim::inspection_params(s.at("path"), "sonar.path");
  return lab;
}

namespace {

// Informative when one target shows enough of its own features: three features of three
// different targets do not identify any of them.
bool informative_by_target(const SonarFrame& frame, const sim::UnderwaterScene& scene,
                           int min_visible) {
  std::map<int, int> visible;
  for (const auto& f : frame.features) {
    if (f.visible) ++visible[scene.feature_target.at(static_cast<std::size_t>(f.feature))];
  }
  for (const auto& [target, n] : visible)
    if (n >= min_visible) return true;
  return false;
}

}  // namespace

SonarPass simulate_pass(const SonarLab& lab, const sim::UnderwaterParams& scene_params,
                        const sim::InspectionPathParams& path, double duration_s,
                        const RandomStream& stream,
                        const std::function<void(std::size_t)>& progress) {
  SonarPass pass;
  pass.duration_s = duration_s;
  sim::World world;
  pass.scene = sim::build_underwater(scene_params, world);
  world.prepare(0.0, duration_s);
  const sim::RovRun run =
      sim::simulate_rov(lab.rov, path, duration_s, lab.ping_rate_hz, stream.substream("rov"));
  const geom::Pose mount = sim::sonar_mount_pose(lab.rov.sonar_offset_m, lab.spec.tilt_rad);
  const Trajectory nav =
      sim::simulate_navigation(run.truth, lab.navigation, stream.substream("navigation"));
  const sim::SonarRenderer renderer(world, lab.spec, lab.render);
  const RandomStream pings = stream.substream("pings");
  pass.vehicle_truth = run.truth;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const double t = run.truth.stamps_s[k];
    if (t > duration_s) break;
    const geom::Pose sonar_true = run.truth.poses[k] * mount;
    SonarFrame frame;
    frame.ping = renderer.render(sonar_true, t, k, pings);
    sim::label_frame(world, pass.scene.features, sonar_true, lab.truth, frame);
    frame.informative = informative_by_target(frame, pass.scene, lab.truth.min_visible_features);
    const double t_nav = std::clamp(t, nav.stamps_s.front(), nav.stamps_s.back());
    frame.nav_pose = nav.at(t_nav) * mount;
    frame.has_navigation = true;
    pass.sonar_nav.push_back(t, frame.nav_pose);
    pass.frames.push_back(std::move(frame));
    if (progress) progress(pass.frames.size());
  }
  return pass;
}

sim::InspectionPathParams random_inspection(const Eigen::Vector2d& centre_m, double depth_min_m,
                                            double depth_max_m, double duration_s,
                                            RandomStream& rng) {
  sim::InspectionPathParams p;
  p.depth_m = rng.uniform(depth_min_m, depth_max_m);
  // A bob within the depth band, so frames see the target from several heights.
  p.depth_amplitude_m =
      rng.uniform(0.0, 0.5) * std::min(p.depth_m - depth_min_m, depth_max_m - p.depth_m);
  p.depth_period_s = rng.uniform(15.0, 40.0);
  const double pi = 3.14159265358979323846;
  if (rng.bernoulli(0.5)) {
    p.kind = sim::InspectionKind::Orbit;
    p.orbit_centre_m = centre_m;
    p.orbit_radius_m = rng.uniform(3.0, 8.0);
    const double speed = geom::deg2rad(rng.uniform(3.0, 8.0));
    p.orbit_angular_speed_rad_s = rng.bernoulli(0.5) ? speed : -speed;
    p.orbit_start_angle_rad = rng.uniform(-pi, pi);
  } else {
    p.kind = sim::InspectionKind::Pass;
    const double heading = rng.uniform(-pi, pi);
    const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d side(-along.y(), along.x());
    const double offset = rng.uniform(2.0, 7.0) * (rng.bernoulli(0.5) ? 1.0 : -1.0);
    p.pass_speed_mps = rng.uniform(0.15, 0.4);
    const double half = 0.5 * p.pass_speed_mps * duration_s;
    const double shift = rng.uniform(-0.5, 0.5) * half;
    p.pass_start_m = centre_m + side * offset + along * (shift - half);
    p.pass_end_m = centre_m + side * offset + along * (shift + half);
    p.pass_facing = rng.bernoulli(0.5) ? sim::PassFacing::Target : sim::PassFacing::Along;
    p.pass_target_m = centre_m;
  }
  return p;
}

}  // namespace sb::tools
