// The control-input models the soft-arm experiments compare (dissertation section 4.3): each maps
// a segment's curvature goal to the pressure of its lift actuator.
//   quasistatic           u = P_qs(kappa, t)                      (the unloaded model alone)
//   quasistatic+load      u = P_qs(kappa, t) + P_load_t(s, kappa) (the seed's method: a network)
//   individual-fit        u = P_qs(kappa, t) + f_{t,s}(kappa)     (a 6th-order curve per load
//   state) surface-fit           u = P_qs(kappa, t) + g_t(s, kappa)      (one 6th-order surface per
//   width)
// All three learned terms fit the same target, the load pressure u - P_qs(kappa, t), from the same
// sweep data, so the comparison is of the load models alone. Curvature control (mocap feedback)
// needs no model.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/types/arm_configuration.hpp"
#include "core/types/arm_sample.hpp"
#include "estimators/softarm/controllers.hpp"
#include "estimators/softarm/load_model.hpp"
#include "estimators/softarm/poly_fit.hpp"
#include "estimators/softarm/quasistatic.hpp"

namespace sb::tools {

enum class ArmMethod {
  kCurvatureControl,
  kQuasistatic,
  kQuasistaticLoad,
  kIndividualFit,
  kSurfaceFit,
  kQuasistaticPosedLoad
};

// "curvature-control", "quasistatic", "quasistatic+load", "individual-fit", "surface-fit",
// "quasistatic+posed-load".
std::string arm_method_name(ArmMethod m);
ArmMethod parse_arm_method(const std::string& name, const std::string& where);
std::vector<std::string> arm_method_names();

using est::SegmentPose;
// The pose around `segment` of an arm with these per-segment curvatures (any may be NaN): the sum
// of the curvatures of segments 0..segment-1 and the curvatures of the segments beyond it.
SegmentPose segment_pose(const std::vector<double>& curvature_per_m, int segment);
bool pose_is_finite(const SegmentPose& pose);

// One (u, kappa) pair of a segment in a known load state, from a sweep.
struct LoadTuple {
  int width_mm = 0;
  std::string load_state;
  double curvature_per_m = 0.0;  // measured (motion capture)
  double pressure_psi = 0.0;     // measured, on the segment's lift actuator
  SegmentPose pose;              // measured in the same sample (NaN where mocap lost a segment)
};

// Which sweep samples become load-model tuples.
struct LoadTupleOptions {
  // The lift actuator's reading must be above this. Default 0.2 psi (a vented line reads within
  // the sensor's offset of 0).
  double min_psi = 0.2;
  // With steady_window_s > 0, steady samples only: the reading must have stayed within
  // steady_band_psi of the sample's own over the steady_window_s before it. While a valve is
  // open the board-side reading runs ahead of the actuator (the tube lag) and the segment is
  // still moving, so such a sample is no equilibrium of (load state, kappa, u). Default 0: every
  // sample, as the seed trained on whole sweeps (docs/softarm.md has both measured). 0.025 s is
  // three frames at 120 Hz.
  double steady_window_s = 0.0;
  double steady_band_psi = 0.05;
};

// The steady window of the posed networks' tuples by default (softarm.load_model.
// posed_steady_window_s, `statebench train arm-load --posed`): 0.1 s, the tube's lag, so a
// tuple is a state the segment holds at that pressure with the others in that pose.
inline constexpr double kPosedSteadyWindow_s = 0.1;

// Every sample of each log that passes `options` for a segment, one tuple a segment (load states
// from the log's configuration). Throws std::invalid_argument for a negative option.
std::vector<LoadTuple> load_tuples(const std::vector<ArmLog>& logs,
                                   const LoadTupleOptions& options = {});

// u - P_qs(kappa, t) of a tuple; P_qs is signed: a curvature below 0 (a drooping segment) counts
// as the opposite actuator's pressure, negated.
double load_pressure_psi(const est::softarm::QuasistaticModel& qs, const LoadTuple& t);
double signed_qs_psi(const est::softarm::QuasistaticModel& qs, double curvature_per_m,
                     double width_m);
// The quasistatic model of an actuator table on disk (core/io/actuator_table.hpp). Throws
// InputError naming the file when it is missing ("no such file; expected <what>"), does not read,
// or holds forces the model rejects (est::softarm::ActuatorCurves).
est::softarm::QuasistaticModel read_quasistatic_model(const std::filesystem::path& table,
                                                      const std::string& what);

// A load network's weights file name (arm_load_<width>mm.pt, arm_posed_load_<width>mm.pt) and the
// prefix of its random substreams, as the runner and `statebench train arm-load` both use them.
std::string load_network_file(est::LoadModelInputs inputs, int width_mm);
std::string load_network_stream(est::LoadModelInputs inputs);

// A tuple as a training sample of the load network (target u - P_qs(kappa, t)).
est::LoadSample load_sample(const est::softarm::QuasistaticModel& qs, const LoadTuple& t);

struct ArmModels {
  std::optional<est::softarm::QuasistaticModel> qs;
  std::map<int, est::LoadModel> load;        // by width (mm)
  std::map<int, est::LoadModel> posed_load;  // by width; LoadModelInputs::kLoadStateAndPose
  std::map<std::pair<int, std::string>, est::softarm::PolynomialCurve> curves;  // width, state
  std::map<int, est::softarm::PolynomialSurface> surfaces;                      // by width
  std::vector<LoadTuple> tuples;  // the sweep data they were fitted on (train and validation)
  // The same sweeps' samples above 0.2 psi, steady or not, thinned as the tuples are (the
  // curvature ranges the experiments draw goals from).
  std::vector<LoadTuple> swept;

  // The lift actuator's pressure for a segment's curvature goal by a model method (not clamped);
  // `pose` is read by quasistatic+posed-load alone. Throws InputError when the method's model for
  // this width or load state is missing.
  double pressure_psi(ArmMethod method, int width_mm, const std::string& load_state,
                      double curvature_per_m, const SegmentPose& pose = {}) const;
  // The model's signed pressure per segment for per-segment curvature goals (not clamped): u >= 0
  // for the lift actuator, u < 0 as |u| for the opposite one; 0 for a segment whose `active`
  // entry is false. A posed network reads the pose from expected_curvatures_per_m.
  std::vector<double> segment_pressures_psi(ArmMethod method, const ArmConfiguration& configuration,
                                            const std::vector<double>& goal_curvature_per_m,
                                            const std::vector<bool>& active = {}) const;
  // Per-actuator goals (psi) for per-segment curvature goals, clamped into the safe range: a
  // positive model pressure on the lift actuator, a negative one (a goal below what the vented
  // segment reaches) as its magnitude on the opposite actuator. `active` (empty: every segment)
  // names the segments with goals; the others are vented (both goals 0). The pressures are
  // segment_pressures_psi's, placed by actuator_goals_from_pressures.
  std::vector<double> actuator_goals_psi(ArmMethod method, const ArmConfiguration& configuration,
                                         const std::vector<double>& goal_curvature_per_m,
                                         const est::softarm::PressureControlOptions& o,
                                         const std::vector<bool>& active = {}) const;
  // The curvatures `method` expects of the arm when the `active` segments (empty: every
  // segment) hold their goals and the others are vented. An active segment is at its goal (for a
  // posed network, at most the quasistatic model's reach, where a goal lies beyond it); a
  // vented one rests where the model's pressure for it is zero, which for a loaded segment is
  // a droop below straight. Only a posed network's pressure depends on the other segments, so
  // for every other method the vented segments' entries are the goals, unread.
  std::vector<double> expected_curvatures_per_m(ArmMethod method,
                                                const ArmConfiguration& configuration,
                                                const std::vector<double>& goal_curvature_per_m,
                                                const std::vector<bool>& active) const;
};

// Per-actuator goals from signed per-segment pressures (segment_pressures_psi): |u| on the
// lift actuator 2s for u >= 0, on 2s + 1 otherwise, clamped into the safe range; the other
// actuator 0. Segments whose `active` entry is false get 0 on both.
std::vector<double> actuator_goals_from_pressures(const std::vector<double>& segment_pressure_psi,
                                                  const est::softarm::PressureControlOptions& o,
                                                  const std::vector<bool>& active = {});

// Fits the curve and surface baselines from tuples (per width and load state; order 6).
void fit_polynomial_baselines(const std::vector<LoadTuple>& tuples, ArmModels& models,
                              int order = 6);

}  // namespace sb::tools
