// Learned load model of one segment width (dissertation chapter 4.2.2.2, Table 4.4): the pressure a
// loaded segment needs beyond the quasistatic model, ΔP = u − P_qs(κ, t), as a function of the load
// state s (which segments hang beyond it) and the curvature κ, so that the controller commands
// u_t = P_qs(κ, t) + P_load_t(s, κ) (equation 4.2).
//
// One network per segment width: input the one-hot load state over that width's known load states
// and κ / curvature_scale_per_m; dense128 ReLU (10 % dropout), dense32 ReLU (10 % dropout), dense1
// linear giving ΔP / pressure_scale_psi. Dense layers start Glorot-uniform with zero biases (Keras'
// defaults). Training: Adam, mean squared error, early stopping on the validation loss. The caller
// computes the targets with the quasistatic model; this file knows nothing of it. The const members
// (predictions) may run on several threads at once; training takes the object alone.
//
// Beyond the seed, a network may also read the arm's pose around the segment
// (LoadModelInputs::kLoadStateAndPose): the load a segment carries depends on how the segments
// beyond it are bent (where their weight hangs) and on the tilt of its own base, which (load
// state, κ) cannot tell apart. docs/softarm.md (Experiment 3) has both measured.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/types/arm_configuration.hpp"
#include "estimators/learn/fit.hpp"

namespace sb::est {

class LoadRegressorNet;  // arm_networks.hpp (LibTorch inside)

// What the network reads besides its load state's one-hot code and κ.
enum class LoadModelInputs {
  kLoadState,         // nothing else: the seed's (s, κ)
  kLoadStateAndPose,  // also the pose around the segment (SegmentPose)
};

// "load-state", "load-state+pose".
std::string load_model_inputs_name(LoadModelInputs inputs);
// Throws InputError naming `where` and the known names for another text.
LoadModelInputs parse_load_model_inputs(const std::string& name, const std::string& where);

struct LoadModelArchitecture {
  std::vector<int> hidden = {128, 32};  // ReLU dense layers (seed: 128, 32; each in [1, 65536])
  double dropout = 0.1;                 // after every hidden layer, training only (seed: 10 %)
  LoadModelInputs inputs = LoadModelInputs::kLoadState;
};

struct LoadModelScales {
  double curvature_scale_per_m = 5.0;  // κ input is κ / this (> 0)
  double pressure_scale_psi = 12.0;    // network output times this is ΔP in psi (> 0)
};

// The arm's pose around a segment, as kLoadStateAndPose networks read it: the sum of the
// curvatures of the segments below it (its base's tilt divided by the segment length, when the
// segments share a length) and the curvature of each segment beyond it, nearest first (at most
// as many as the network's longest load state names; a missing one counts as 0, straight).
struct SegmentPose {
  double proximal_curvature_per_m = 0.0;
  std::vector<double> distal_curvature_per_m;
};

// One training tuple: the segment's load state, its curvature and the target ΔP.
struct LoadSample {
  std::string load_state;  // e.g. "65-50", "none"
  double curvature_per_m = 0.0;
  double delta_psi = 0.0;  // u − P_qs(κ, t)
  SegmentPose pose;        // read only by kLoadStateAndPose networks
};

struct LoadModelTrainOptions {
  int epochs = 200;                // upper bound (seed: up to 200)
  int patience = 20;               // epochs without a better validation loss before stopping
  int batch_size = 32;             // samples per Adam step
  double learning_rate = 1e-3;     // Adam step size
  std::uint64_t seed = 1;          // shuffling and dropout
  int threads = 2;                 // torch intra-op threads (inter-op: 1)
  std::string data_hash = "none";  // provenance of the training data, stored in the weights file
};

struct LoadModelTrainResult {
  learn::FitResult fit;  // per-epoch losses: mean squared error in normalised units (ΔP / scale)^2
  int epochs_run = 0;
  int best_epoch = 0;
  double validation_rms_psi = 0.0;  // RMS error of the kept (best) weights, psi
  std::size_t train_samples = 0;
  std::size_t validation_samples = 0;
};

class LoadModel {
 public:
  // A network with random weights (torch's generator seeded with `seed`) for a segment of
  // `width_mm` and its known load states (>= 1, distinct, without ',' or newlines). Throws
  // std::invalid_argument on a bad width, load-state list, architecture or scales.
  LoadModel(int width_mm, std::vector<std::string> load_states,
            const LoadModelArchitecture& architecture = {}, const LoadModelScales& scales = {},
            std::uint64_t seed = 1);

  // Reads a weights file written by save(). Throws InputError naming the file when it is missing,
  // not a load-model file, or its tensors do not fit the network its header describes.
  static LoadModel load(const std::string& path);
  // Writes weights and header (width, load states, architecture, scales, data hash, last
  // training's summary) atomically. Throws InputError naming the file on a write failure.
  void save(const std::string& path) const;

  LoadModel(LoadModel&&) noexcept;
  LoadModel& operator=(LoadModel&&) noexcept;
  ~LoadModel();

  // Trains in place and keeps the best epoch's weights. Sets the torch threads and seeds torch.
  // Throws InputError when a set is empty or a sample names an unknown load state (naming it and
  // the known ones) or holds a non-finite value; std::invalid_argument on bad options.
  LoadModelTrainResult train(const std::vector<LoadSample>& train,
                             const std::vector<LoadSample>& validation,
                             const LoadModelTrainOptions& options = {},
                             const learn::FitProgressCallback& progress = {});

  // ΔP in psi for a load state and curvature (evaluation mode), the pose straight. Throws
  // InputError naming an unknown load state and listing the known ones.
  double predict_psi(const std::string& load_state, double curvature_per_m) const;
  // ΔP in psi for each sample's load state, curvature and pose (delta_psi is not read). Throws
  // InputError for an unknown load state, a non-finite value or too many distal curvatures.
  std::vector<double> predict_psi(const std::vector<LoadSample>& queries) const;
  // One batched forward pass over many curvatures of one load state.
  std::vector<double> predict_psi(const std::string& load_state,
                                  const std::vector<double>& curvature_per_m) const;
  // RMS of predict_psi − delta_psi over the samples, psi (0 for none).
  double rms_error_psi(const std::vector<LoadSample>& samples) const;

  // Index of a load state. Throws InputError naming it and listing the known ones.
  int load_state_index(const std::string& load_state) const;

  std::size_t parameter_count() const;  // trainable parameters
  int width_mm() const { return width_mm_; }
  const std::vector<std::string>& load_states() const { return load_states_; }
  const LoadModelArchitecture& architecture() const { return architecture_; }
  // How many distal curvatures a kLoadStateAndPose network reads (0 for kLoadState): the most
  // segments any of its load states names.
  int distal_inputs() const;
  const LoadModelScales& scales() const { return scales_; }
  const std::string& data_hash() const { return data_hash_; }
  const std::string& source() const { return source_; }  // weights file ("" when built here)

 private:
  LoadModel() = default;
  // The network's inputs for samples; `targets`: their delta_psi is read too (checked finite).
  std::vector<float> inputs(const std::vector<LoadSample>& samples, bool targets) const;

  std::unique_ptr<LoadRegressorNet> net_;
  int width_mm_ = 0;
  std::vector<std::string> load_states_;
  LoadModelArchitecture architecture_;
  LoadModelScales scales_;
  std::string data_hash_ = "none";
  std::string source_;
  std::map<std::string, std::string> train_meta_;
};

// The load states a segment of `width_mm` takes in the given configurations, in order of first
// appearance (for 80 mm in 80-65-50, 80-65-35, 80-50-35: "65-50", "65-35", "50-35").
std::vector<std::string> load_states_for_width(const std::vector<ArmConfiguration>& configurations,
                                               int width_mm);

}  // namespace sb::est
