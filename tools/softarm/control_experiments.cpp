#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/io/parse_util.hpp"
#include "core/metrics/summary.hpp"
#include "core/report/figure.hpp"
#include "core/report/format.hpp"
#include "estimators/softarm/actuator_curves.hpp"
#include "estimators/softarm/kinematics.hpp"
#include "sim/softarm/procedures.hpp"
#include "tools/softarm/arm_experiments.hpp"

namespace sb::tools {

namespace {

using Key = std::pair<int, std::string>;  // segment width (mm), load state

// Curvatures a segment reached in the training sweeps (every sample, steady or not; the lift
// side: from its vented droop, or straight, to 12 psi), cut to the 5 % to 90 % quantiles: the top
// of a sweep is where the relief holds the line and the arm is still moving, not a state it
// holds.
std::map<Key, est::softarm::CurvatureRange> reachable_ranges(const std::vector<LoadTuple>& tuples) {
  std::map<Key, std::vector<double>> k;
  for (const auto& t : tuples) k[{t.width_mm, t.load_state}].push_back(t.curvature_per_m);
  std::map<Key, est::softarm::CurvatureRange> out;
  for (auto& [key, v] : k) {
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[static_cast<std::size_t>(q * (v.size() - 1))]; };
    out[key] = {std::max(0.0, at(0.05)), at(0.90)};
  }
  return out;
}

// Box-plot labels: the slot under a box holds about a dozen characters.
std::string short_name(ArmMethod m) {
  switch (m) {
    case ArmMethod::kCurvatureControl:
      return "curv.";
    case ArmMethod::kQuasistatic:
      return "qs";
    case ArmMethod::kQuasistaticLoad:
      return "qs+load";
    case ArmMethod::kIndividualFit:
      return "curves";
    case ArmMethod::kSurfaceFit:
      return "surface";
    case ArmMethod::kQuasistaticPosedLoad:
      return "qs+posed";
  }
  return "?";
}

// A centre line (m) as a side-view series (x, z in cm).
report::Series side_view(const std::string& name, const std::vector<Eigen::Vector3d>& line_m) {
  report::Series out{name, {}, {}};
  for (const auto& q : line_m) {
    out.x.push_back(100.0 * q.x());
    out.y.push_back(100.0 * q.z());
  }
  return out;
}

std::string pm(const metrics::Summary& s, int digits) {
  return report::format_number(s.mean, report::NumberFormat::kFixed, digits) + " ± " +
         report::format_number(s.count > 1 ? s.std : 0.0, report::NumberFormat::kFixed, digits);
}

nlohmann::json summary_json(const metrics::Summary& s) {
  return {{"mean", s.mean}, {"std", s.count > 1 ? s.std : 0.0}, {"max", s.max}, {"count", s.count}};
}

template <typename F>
void parallel(int threads, std::size_t n, const F& f) {
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i < r.end(); ++i) f(i);
                      });
  });
}

// One drive of one arm by one method. `active`: the segments with goals; the others are vented.
ArmDriveResult drive(const ArmLab& lab, const ArmModels& models, ArmMethod method,
                     const ArmConfiguration& believed, sim::ArmSimulator& arm,
                     const std::vector<double>& goal_per_m, const std::vector<bool>& active) {
  if (method == ArmMethod::kCurvatureControl)
    return drive_to_curvatures(arm, goal_per_m, lab.drive, active);
  return drive_to_pressures(
      arm, models.actuator_goals_psi(method, believed, goal_per_m, lab.drive.pressure, active),
      lab.drive);
}

// Random reachable arm states: every segment's lift actuator driven to a pressure drawn from
// [psi.first, psi.second] and held for the drive's duration on a fresh arm; the state it settles
// in (the simulator's ground truth) is the goal, so each goal is a state the arm holds. `tips`
// gets the tip of each goal state, `first_centre_line` the centre line of the first.
std::vector<std::vector<double>> held_pressure_goals(
    const ArmLab& lab, const ArmConfiguration& c, std::size_t n,
    const std::pair<double, double>& psi, RandomStream& rng, std::vector<Eigen::Vector3d>& tips,
    std::vector<Eigen::Vector3d>& first_centre_line) {
  std::vector<std::vector<double>> pressures(n);
  for (auto& p : pressures) {
    p.assign(static_cast<std::size_t>(2 * c.segment_count()), 0.0);
    for (int s = 0; s < c.segment_count(); ++s)
      p[static_cast<std::size_t>(2 * s)] = rng.uniform(psi.first, psi.second);
  }
  std::vector<std::vector<double>> goals(n);
  tips.assign(n, Eigen::Vector3d::Zero());
  parallel(lab.threads, n, [&](std::size_t j) {
    const auto arm = lab.simulator("end-effector-pose", c.name, j);
    const ArmDriveResult held = drive_to_pressures(*arm, pressures[j], lab.drive);
    goals[j] = held.curvature_per_m;
    tips[j] = held.tip_m;
    if (j == 0) first_centre_line = held.centre_line_m;
  });
  return goals;
}

}  // namespace

ArmModels build_arm_models(const ArmLab& lab, const scenario::Value& l, RunContext& ctx,
                           bool posed) {
  ArmModels models;
  // The force characterisation of the actuator, measured on the simulated test stand.
  const sim::ArmSpec& spec = lab.spec(lab.configurations.front().name);
  const ActuatorCharacterisation table =
      sim::characterise_actuator(spec, sim::CharacterisationOptions{});
  models.qs.emplace(est::softarm::ActuatorCurves(table));
  for (const auto& c : lab.configurations) {
    nlohmann::json reach;
    for (int s = 0; s < c.segment_count(); ++s)
      reach.push_back(models.qs->max_curvature_per_m(c.width_m(s)));
    ctx.metrics["quasistatic"]["max_curvature_per_m"][c.name] = reach;
  }

  // Load-model data from training sweeps of every configuration. The seed's methods and the
  // posed networks each select their tuples (LoadTupleOptions) from the same samples.
  std::vector<LoadTuple> tuples, posed_tuples, swept;
  const auto n = static_cast<std::size_t>(l.at("training_sweeps").as_int());
  LoadTupleOptions every_sample;
  every_sample.steady_band_psi = l.at("steady_band_psi").as_double();
  LoadTupleOptions select = every_sample;
  select.steady_window_s = l.at("steady_window_s").as_double();
  LoadTupleOptions posed_select = every_sample;
  posed_select.steady_window_s = l.at("posed_steady_window_s").as_double();
  for (const auto& c : lab.configurations) {
    const auto logs =
        simulate_training_sweeps(lab, c.name, "load-training", 0, n, training_sweep_options(l));
    const auto all = load_tuples(logs, every_sample);
    swept.insert(swept.end(), all.begin(), all.end());
    const auto selected = [&](const LoadTupleOptions& o) {
      return o.steady_window_s > 0.0 ? load_tuples(logs, o) : all;
    };
    const auto t = selected(select);
    tuples.insert(tuples.end(), t.begin(), t.end());
    if (posed) {
      const auto p =
          posed_select.steady_window_s == select.steady_window_s ? t : selected(posed_select);
      posed_tuples.insert(posed_tuples.end(), p.begin(), p.end());
    }
  }
  const auto log_count = [](const std::vector<LoadTuple>& v, const char* which) {
    std::map<Key, std::size_t> count;
    for (const auto& t : v) count[{t.width_mm, t.load_state}]++;
    for (const auto& [k, c] : count)
      spdlog::info("{}: {} mm, load state {}: {} tuples", which, k.first, k.second, c);
  };
  log_count(tuples, "load data");
  if (posed) log_count(posed_tuples, "posed load data");
  // Every segment of every configuration needs samples: the load models fit them and the goal
  // ranges come from them. A segment whose lift actuator never reads above min_psi (sensors
  // offset by more than the sweeps' pressures, a pump that cannot fill the actuators) has none.
  const auto require = [&](const std::vector<LoadTuple>& v, const std::string& which) {
    std::map<Key, std::size_t> count;
    for (const auto& t : v) count[{t.width_mm, t.load_state}]++;
    for (const auto& c : lab.configurations) {
      for (int s = 0; s < c.segment_count(); ++s) {
        const Key key{c.segment_width_mm[static_cast<std::size_t>(s)], arm_load_state(c, s)};
        if (count[key] > 0) continue;
        const auto& o = l.at("training_sweeps").origin();
        throw InputError::at_line(
            o.file, o.line, o.column,
            "the training sweeps of " + c.name + " (" + std::to_string(n) +
                " a configuration) give no " + which + " of its " + std::to_string(key.first) +
                " mm segment (load state " + key.second +
                ") with the lift actuator reading above " +
                io::detail::to_text(every_sample.min_psi) +
                " psi; the load models need some. More sweeps, or pressure sensors and "
                "pneumatics that let the arm be swept (pneumatics.yaml beside " +
                lab.spec(c.name).source + ")");
      }
    }
  };
  require(swept, "sample");
  require(tuples, "steady sample");
  if (posed) require(posed_tuples, "steady sample");
  // At most tuples_per_load_state per (width, load state), evenly spaced over the sweeps.
  const auto keep = static_cast<std::size_t>(l.at("tuples_per_load_state").as_int());
  const auto thin = [keep](std::vector<LoadTuple>& v) {
    std::map<Key, std::vector<LoadTuple>> by;
    for (auto& t : v) by[{t.width_mm, t.load_state}].push_back(std::move(t));
    v.clear();
    for (auto& [key, w] : by) {
      const std::size_t n = std::min(keep, w.size());
      for (std::size_t i = 0; i < n; ++i) v.push_back(w[i * w.size() / n]);
    }
  };
  thin(tuples);
  thin(posed_tuples);
  thin(swept);
  models.swept = swept;
  // Held out: every k-th tuple of each (width, load state), the seed's 1000 / 200 split.
  const double frac = l.at("validation_fraction").as_double();
  const std::size_t every =
      std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(1.0 / frac)));
  const auto split = [every](const std::vector<LoadTuple>& v, std::vector<LoadTuple>& train,
                             std::vector<LoadTuple>& validation) {
    for (std::size_t i = 0; i < v.size(); ++i)
      (i % every == 0 ? validation : train).push_back(v[i]);
  };
  std::vector<LoadTuple> train, validation, posed_train, posed_validation;
  split(tuples, train, validation);
  models.tuples = tuples;

  fit_polynomial_baselines(train, models);

  std::map<int, std::vector<est::LoadSample>> tr, va, posed_tr, posed_va;
  for (const auto& t : train) tr[t.width_mm].push_back(load_sample(*models.qs, t));
  for (const auto& t : validation) va[t.width_mm].push_back(load_sample(*models.qs, t));
  // The posed networks read the pose in the same sample: tuples where mocap lost a segment are
  // left out of their data (after the split, as `statebench train arm-load --posed` does).
  split(posed_tuples, posed_train, posed_validation);
  const auto add_posed = [&](const std::vector<LoadTuple>& v,
                             std::map<int, std::vector<est::LoadSample>>& to) {
    for (const auto& t : v)
      if (pose_is_finite(t.pose)) to[t.width_mm].push_back(load_sample(*models.qs, t));
  };
  add_posed(posed_train, posed_tr);
  add_posed(posed_validation, posed_va);

  report::Table fit_table("Load models on held-out sweep data (RMS of u − P_qs, psi)");
  fit_table.add_column("segment", report::NumberFormat::kFixed, 0)
      .add_column("load states", report::NumberFormat::kFixed, 0)
      .add_column("train / validation tuples", report::NumberFormat::kFixed, 0)
      .add_column("deep network", report::NumberFormat::kFixed, 3)
      .add_column("individual fits", report::NumberFormat::kFixed, 3)
      .add_column("surface fit", report::NumberFormat::kFixed, 3)
      .add_column("quasistatic only", report::NumberFormat::kFixed, 3);
  if (posed) fit_table.add_column("posed network", report::NumberFormat::kFixed, 3);
  const std::string weights_dir = l.at("weights_dir").as_string();
  // A load network of width w: read from weights_dir, or trained on `samples` (and saved into the
  // run folder).
  const auto network = [&](int w, est::LoadModelInputs inputs,
                           const std::vector<est::LoadSample>& samples,
                           const std::vector<est::LoadSample>& held_out) {
    const std::string file = load_network_file(inputs, w);
    const std::string stream = load_network_stream(inputs);
    if (!weights_dir.empty()) {
      est::LoadModel m = est::LoadModel::load((std::filesystem::path(weights_dir) / file).string());
      if (m.architecture().inputs != inputs) {
        throw InputError::in_file(
            m.source(), "its network reads " +
                            est::load_model_inputs_name(m.architecture().inputs) + ", not " +
                            est::load_model_inputs_name(inputs));
      }
      return m;
    }
    est::LoadModelArchitecture arch;
    arch.inputs = inputs;
    est::LoadModel m(w, est::load_states_for_width(lab.configurations, w), arch, {},
                     ctx.rng.substream(stream + "-init/" + std::to_string(w)).seed());
    est::LoadModelTrainOptions o;
    o.epochs = static_cast<int>(l.at("epochs").as_int());
    o.patience = static_cast<int>(l.at("patience").as_int());
    o.seed = ctx.rng.substream(stream + "-train/" + std::to_string(w)).seed();
    o.threads = lab.threads;
    o.data_hash = "scenario-seed-" + std::to_string(ctx.rng.seed());
    const auto r = m.train(samples, held_out, o);
    spdlog::info("{}: {} epochs, validation RMS {:.3f} psi", file, r.epochs_run,
                 r.validation_rms_psi);
    if (ctx.scenario.at("softarm").at("save_models").as_bool()) {
      std::filesystem::create_directories(ctx.dir / "models");
      m.save((ctx.dir / "models" / file).string());
    }
    return m;
  };
  for (auto& [w, samples] : tr) {
    const std::vector<std::string> states = est::load_states_for_width(lab.configurations, w);
    models.load.emplace(w, network(w, est::LoadModelInputs::kLoadState, samples, va[w]));
    if (posed) {
      models.posed_load.emplace(
          w, network(w, est::LoadModelInputs::kLoadStateAndPose, posed_tr[w], posed_va[w]));
    }
    const auto rms = [&](ArmMethod m) {
      const bool by_pose = m == ArmMethod::kQuasistaticPosedLoad;
      double sum = 0;
      std::size_t count = 0;
      for (const auto& t : by_pose ? posed_validation : validation) {
        if (t.width_mm != w || (by_pose && !pose_is_finite(t.pose))) continue;
        const double e =
            models.pressure_psi(m, w, t.load_state, t.curvature_per_m, t.pose) - t.pressure_psi;
        sum += e * e;
        ++count;
      }
      return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, count)));
    };
    const double net = rms(ArmMethod::kQuasistaticLoad), ind = rms(ArmMethod::kIndividualFit),
                 sur = rms(ArmMethod::kSurfaceFit), qs = rms(ArmMethod::kQuasistatic);
    std::string st;
    for (const auto& s : states) st += (st.empty() ? "" : ", ") + s;
    std::vector<report::Cell> row;
    row.emplace_back(std::to_string(w) + " mm");
    row.emplace_back(st);
    row.emplace_back(std::to_string(samples.size()) + " / " + std::to_string(va[w].size()));
    for (double x : {net, ind, sur, qs}) row.emplace_back(x);
    auto& metric = ctx.metrics["load_fit"][std::to_string(w) + "mm"];
    metric = {{"network_rms_psi", net},         {"individual_rms_psi", ind},
              {"surface_rms_psi", sur},         {"quasistatic_rms_psi", qs},
              {"train_tuples", samples.size()}, {"validation_tuples", va[w].size()}};
    if (posed) {
      const double pn = rms(ArmMethod::kQuasistaticPosedLoad);
      row.emplace_back(pn);
      metric["posed_network_rms_psi"] = pn;
      metric["posed_train_tuples"] = posed_tr[w].size();
      metric["posed_validation_tuples"] = posed_va[w].size();
    }
    fit_table.add_row(row);
  }
  ctx.tables.push_back(fit_table);
  return models;
}

void run_load_model_experiment(const ArmLab& lab, const ArmModels& models, const scenario::Value& l,
                               RunContext& ctx) {
  const auto ranges = reachable_ranges(models.swept);
  const auto n_goals = static_cast<std::size_t>(l.at("goals").as_int());
  std::vector<ArmMethod> methods;
  for (const auto& m : l.at("methods").items())
    methods.push_back(parse_arm_method(m.text(), m.where()));

  // Every loaded segment (all but the tip) of every configuration: one load state each.
  struct Case {
    const ArmConfiguration* config;
    int segment;
    double goal;
    std::size_t index;
  };
  std::vector<Case> cases;
  for (const auto& c : lab.configurations) {
    for (int s = 0; s + 1 < c.segment_count(); ++s) {
      const auto& r =
          ranges.at({c.segment_width_mm[static_cast<std::size_t>(s)], arm_load_state(c, s)});
      for (std::size_t j = 0; j < n_goals; ++j) {
        const double a =
            n_goals > 1 ? static_cast<double>(j) / static_cast<double>(n_goals - 1) : 0.5;
        cases.push_back({&c, s, r.min_per_m + a * (r.max_per_m - r.min_per_m), cases.size()});
      }
    }
  }
  std::map<std::pair<ArmMethod, int>, std::vector<double>> errors;           // method, width
  std::map<std::pair<ArmMethod, int>, std::vector<double>> measured_errors;  // as mocap sees it
  double max_commanded = 0.0;
  for (ArmMethod method : methods) {
    std::vector<double> err(cases.size()), merr(cases.size());
    std::vector<double> cmd(cases.size());
    parallel(lab.threads, cases.size(), [&](std::size_t i) {
      const Case& k = cases[i];
      const auto arm = lab.simulator("load-goal", k.config->name, i);
      std::vector<double> goal(static_cast<std::size_t>(k.config->segment_count()), 0.0);
      std::vector<bool> active(goal.size(), false);
      goal[static_cast<std::size_t>(k.segment)] = k.goal;
      active[static_cast<std::size_t>(k.segment)] = true;
      const ArmDriveResult r = drive(lab, models, method, *k.config, *arm, goal, active);
      err[i] = std::fabs(r.curvature_per_m[static_cast<std::size_t>(k.segment)] - k.goal);
      merr[i] = std::fabs(r.measured_curvature_per_m[static_cast<std::size_t>(k.segment)] - k.goal);
      cmd[i] = r.max_commanded_psi;
    });
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const int w = cases[i].config->segment_width_mm[static_cast<std::size_t>(cases[i].segment)];
      errors[{method, w}].push_back(err[i]);
      measured_errors[{method, w}].push_back(merr[i]);
      max_commanded = std::max(max_commanded, cmd[i]);
    }
    spdlog::info("load-model experiment: {} done ({} goals)", arm_method_name(method),
                 cases.size());
  }
  std::vector<int> widths;
  for (const auto& [key, v] : errors)
    if (std::find(widths.begin(), widths.end(), key.second) == widths.end())
      widths.push_back(key.second);
  std::sort(widths.rbegin(), widths.rend());
  report::Table t("Single-segment curvature error |κ − κ_goal| (1/m), all load states of a width");
  t.add_column("method", report::NumberFormat::kFixed, 0);
  for (int w : widths) {
    t.add_column(std::to_string(w) + " mm mean", report::NumberFormat::kFixed, 0);
    t.add_column(std::to_string(w) + " mm max", report::NumberFormat::kFixed, 3);
  }
  std::vector<report::Sample> box;
  for (ArmMethod m : methods) {
    std::vector<report::Cell> row;
    row.emplace_back(arm_method_name(m));
    for (int w : widths) {
      const auto& v = errors[{m, w}];
      const metrics::Summary s = metrics::summarize(v);
      row.push_back(pm(s, 3));
      row.push_back(s.max);
      ctx.metrics["load_model"][arm_method_name(m)][std::to_string(w) + "mm"] = summary_json(s);
      ctx.metrics["load_model"][arm_method_name(m)][std::to_string(w) + "mm"]["measured"] =
          summary_json(metrics::summarize(measured_errors[{m, w}]));
      box.push_back({std::to_string(w) + " mm " + short_name(m), v});
    }
    t.add_row(row);
  }
  ctx.metrics["load_model"]["max_commanded_psi"] = max_commanded;
  ctx.tables.push_back(t);
  if (ctx.scenario.find_path("outputs.figures")->as_bool()) {
    report::BoxPlotOptions bo;
    bo.title = "Single-segment curvature error by method and segment width";
    bo.y_label = "|curvature error| [1/m]";
    bo.width_px = std::max(900, 125 * static_cast<int>(box.size()));
    ctx.figures.push_back({"load_model_error.png",
                           "Curvature error of each loaded segment driven to its goals, by segment "
                           "width and method (curv.: curvature control, curves: individual fits, "
                           "surface: surface fit, qs+load: load network, qs: quasistatic only, "
                           "qs+posed: posed load network).",
                           report::box_plot(box, bo)});
  }
}

void run_end_effector_experiment(const ArmLab& lab, const ArmModels& models,
                                 const est::ConfigClassifier& classifier, const scenario::Value& e,
                                 RunContext& ctx) {
  const auto ranges = reachable_ranges(models.swept);
  const auto n_goals = static_cast<std::size_t>(e.at("goals").as_int());
  std::vector<ArmMethod> methods;
  for (const auto& m : e.at("methods").items())
    methods.push_back(parse_arm_method(m.text(), m.where()));
  const bool held_pressures = e.at("goal_poses").as_string() == "held-pressures";
  // goal_min_psi < goal_max_psi: SoftarmRunner::check rejects the scenario otherwise.
  const std::pair<double, double> goal_psi{e.at("goal_min_psi").as_double(),
                                           e.at("goal_max_psi").as_double()};
  // A method per row; mean ± std and max per configuration.
  const auto per_configuration = [&](const std::string& title) {
    report::Table table(title);
    table.add_column("method", report::NumberFormat::kFixed, 0);
    for (const auto& c : lab.configurations) {
      table.add_column(c.name + " mean", report::NumberFormat::kFixed, 0);
      table.add_column(c.name + " max", report::NumberFormat::kFixed, 3);
    }
    return table;
  };
  report::Table t =
      per_configuration("End-effector error (cm) against the constant-curvature target");
  // Held goals are states the arm was in: the distance from that state's tip leaves out the floor
  // the constant-curvature target puts under every method (the segments lengthen as they bend).
  report::Table held_table =
      per_configuration("Tip error (cm) against the tip of the held goal state");
  // The targets side by side: each method's mean error minus curvature control's, and
  // their ratio, from the constant-curvature target and from the goal's tip.
  const std::string cc_name = arm_method_name(ArmMethod::kCurvatureControl);
  const bool against_cc =
      std::find(methods.begin(), methods.end(), ArmMethod::kCurvatureControl) != methods.end();
  report::Table vs_table("Mean error against curvature control's (cm more, and times as far)");
  vs_table.add_column("method", report::NumberFormat::kFixed, 0);
  for (const auto& c : lab.configurations) {
    vs_table.add_column(c.name + " from the target", report::NumberFormat::kFixed, 0);
    if (held_pressures)
      vs_table.add_column(c.name + " from the goal's tip", report::NumberFormat::kFixed, 0);
  }
  std::map<ArmMethod, std::vector<report::Cell>> rows;
  std::map<ArmMethod, std::vector<report::Cell>> held_rows;
  std::map<ArmMethod, std::vector<report::Cell>> vs_rows;
  for (ArmMethod m : methods) {
    rows[m].emplace_back(arm_method_name(m));
    held_rows[m].emplace_back(arm_method_name(m));
    vs_rows[m].emplace_back(arm_method_name(m));
  }
  std::vector<report::Sample> box;
  std::vector<report::Series> arm_figure;
  int correct = 0;
  double max_commanded = 0.0;
  for (const auto& c : lab.configurations) {
    // Calibration: one sweep of the base segment on this arm, classified once.
    const ArmLog sweep =
        sim::calibration_sweep(*lab.simulator("calibration", c.name, 0), sim::SweepOptions{});
    const est::ConfigPrediction p = classifier.predict(sweep);
    const ArmConfiguration believed = parse_arm_configuration(p.configuration, classifier.source());
    correct += p.configuration == c.name ? 1 : 0;
    ctx.metrics["end_effector"][c.name]["classified_as"] = p.configuration;
    spdlog::info("calibration sweep of {} classified as {}", c.name, p.configuration);

    std::vector<est::softarm::CurvatureRange> r;
    std::vector<double> lengths;
    for (int s = 0; s < c.segment_count(); ++s) {
      r.push_back(
          ranges.at({c.segment_width_mm[static_cast<std::size_t>(s)], arm_load_state(c, s)}));
      lengths.push_back(lab.spec(c.name).segments[static_cast<std::size_t>(s)].length_m);
    }
    RandomStream goal_rng = ctx.rng.substream("softarm/end-effector-goals/" + c.name);
    std::vector<std::vector<double>> goals;
    std::vector<Eigen::Vector3d> goal_tips, goal_line;
    if (held_pressures) {
      goals = held_pressure_goals(lab, c, n_goals, goal_psi, goal_rng, goal_tips, goal_line);
    } else {
      for (std::size_t j = 0; j < n_goals; ++j)
        goals.push_back(est::softarm::random_curvatures_per_m(r, goal_rng));
    }
    const std::vector<bool> all(static_cast<std::size_t>(c.segment_count()), true);
    for (ArmMethod m : methods) {
      std::vector<double> err(goals.size()), cmd(goals.size()), kerr(goals.size());
      std::vector<double> held_err(goal_tips.size());
      std::vector<ArmDriveResult> first(1);
      parallel(lab.threads, goals.size(), [&](std::size_t j) {
        const auto arm = lab.simulator("end-effector", c.name, j);
        const ArmDriveResult res = drive(lab, models, m, believed, *arm, goals[j], all);
        const Eigen::Vector3d target = est::softarm::tip_position_m(lengths, goals[j]);
        err[j] = 100.0 * (res.tip_m - target).norm();
        if (held_pressures) held_err[j] = 100.0 * (res.tip_m - goal_tips[j]).norm();
        for (std::size_t s = 0; s < goals[j].size(); ++s)
          kerr[j] += std::fabs(res.curvature_per_m[s] - goals[j][s]) /
                     static_cast<double>(goals[j].size());
        cmd[j] = res.max_commanded_psi;
        if (j == 0) first[0] = res;
      });
      const metrics::Summary s = metrics::summarize(err);
      rows[m].push_back(pm(s, 2));
      rows[m].push_back(s.max);
      ctx.metrics["end_effector"][c.name][arm_method_name(m)] = summary_json(s);
      // The mean over segments of |kappa - kappa_goal| (ground truth), 1/m.
      ctx.metrics["end_effector"][c.name][arm_method_name(m)]["curvature_error_per_m"] =
          summary_json(metrics::summarize(kerr));
      if (held_pressures) {
        // The distance from the tip of the held goal state, cm.
        const metrics::Summary h = metrics::summarize(held_err);
        held_rows[m].push_back(pm(h, 2));
        held_rows[m].push_back(h.max);
        ctx.metrics["end_effector"][c.name][arm_method_name(m)]["goal_tip_error_cm"] =
            summary_json(h);
      }
      box.push_back({c.name + " " + short_name(m), err});
      for (double x : cmd) max_commanded = std::max(max_commanded, x);
      if (&c == &lab.configurations.front())
        arm_figure.push_back(side_view(arm_method_name(m), first[0].centre_line_m));
      spdlog::info("end-effector {} {}: {} cm (max {:.2f})", c.name, arm_method_name(m), pm(s, 2),
                   s.max);
    }
    if (against_cc) {
      nlohmann::json& by_method = ctx.metrics["end_effector"][c.name];
      // Writes minus_curvature_control_cm and over_curvature_control into `mine`; the cell.
      const auto compare = [](nlohmann::json& mine, const nlohmann::json& cc) {
        const double a = mine["mean"].get<double>(), b = cc["mean"].get<double>();
        mine["minus_curvature_control_cm"] = a - b;
        std::string cell = report::format_number(a - b, report::NumberFormat::kFixed, 2);
        if (a - b >= 0.0) cell = "+" + cell;
        if (b > 0.0) {
          mine["over_curvature_control"] = a / b;
          cell += " (" + report::format_number(a / b, report::NumberFormat::kFixed, 2) + "x)";
        } else {
          // No ratio to an error of zero (curvature control ended on the goal state itself): the
          // metric is there, undefined, and a gate on it fails as undefined.
          mine["over_curvature_control"] = nullptr;
        }
        return cell;
      };
      for (ArmMethod m : methods) {
        if (m == ArmMethod::kCurvatureControl) continue;
        nlohmann::json& mine = by_method[arm_method_name(m)];
        vs_rows[m].emplace_back(compare(mine, by_method[cc_name]));
        if (held_pressures) {
          vs_rows[m].emplace_back(
              compare(mine["goal_tip_error_cm"], by_method[cc_name]["goal_tip_error_cm"]));
        }
      }
    }
    if (&c == &lab.configurations.front()) {
      const auto shape = est::softarm::forward_kinematics(lengths, goals.front());
      arm_figure.push_back(side_view("constant-curvature target", shape.centre_line_m));
      if (!goal_line.empty()) arm_figure.push_back(side_view("held goal state", goal_line));
    }
  }
  for (ArmMethod m : methods) t.add_row(rows[m]);
  ctx.tables.push_back(t);
  if (held_pressures) {
    for (ArmMethod m : methods) held_table.add_row(held_rows[m]);
    ctx.tables.push_back(held_table);
  }
  if (against_cc && methods.size() > 1) {
    for (ArmMethod m : methods)
      if (m != ArmMethod::kCurvatureControl) vs_table.add_row(vs_rows[m]);
    ctx.tables.push_back(vs_table);
  }
  ctx.metrics["end_effector"]["calibration_correct"] = correct;
  ctx.metrics["end_effector"]["configurations"] = lab.configurations.size();
  ctx.metrics["end_effector"]["max_commanded_psi"] = max_commanded;
  if (ctx.scenario.find_path("outputs.figures")->as_bool()) {
    report::BoxPlotOptions bo;
    bo.title = "End-effector error by method and configuration";
    bo.y_label = "end-effector error [cm]";
    bo.width_px = std::max(900, 125 * static_cast<int>(box.size()));
    ctx.figures.push_back({"end_effector_error.png",
                           "Distance of the arm's tip from the constant-curvature target of each "
                           "random goal, by configuration and method (curv.: curvature control, "
                           "qs: quasistatic model only, qs+load: quasistatic plus load network, "
                           "qs+posed: quasistatic plus posed load network).",
                           report::box_plot(box, bo)});
    report::LinePlotOptions lo;
    lo.title = "Arm " + lab.configurations.front().name + " at its first goal";
    lo.x_label = "x [cm]";
    lo.y_label = "z [cm]";
    lo.equal_aspect = true;
    lo.marker_radius_px = 2;
    ctx.figures.push_back({"arm_pose.png",
                           "Side view of the arm's centre line at the end of each method's drive "
                           "to the same goal, with the constant-curvature target and, for held "
                           "goals, the goal state itself (the arm's tip is measured from both).",
                           report::line_plot(arm_figure, lo)});
  }
}

}  // namespace sb::tools
