// Configuration classifier of the staged soft arm (dissertation chapter 4.2.1 and Experiment 1):
// one calibration sweep of the base segment, (u_base, κ_base) over time (sweep_features.hpp),
// tells which arm configuration is mounted, and with it the load state of every segment
// (arm_load_state in core/types/arm_configuration.hpp).
//
// Two networks, as in the seed (Tables 4.1 and 4.2):
// - "lstm": lstm30 - lstm30 - dense3 softmax, 11,373 trainable parameters on 2 features. The LSTM
//   layers follow Keras' LSTM(activation='relu'): gates i, f, o are sigmoids of W x + U h + b with
//   one bias per gate (no second recurrent bias as in torch::nn::LSTM), the cell input and the
//   output use ReLU instead of tanh: c' = f c + i relu(g), h' = o relu(c'). Initialisation as in
//   Keras: Glorot-uniform input kernels, orthogonal recurrent kernels, zero biases except the
//   forget gate's. The class is read from the last step's hidden state of the last layer.
//   Two departures from Keras, both kept in the architecture so a run can undo them:
//   - The forget-gate bias starts at 3, not 1 (a chrono-style initialisation, Tallec & Ollivier
//     2018): at sigmoid(1) = 0.73 a cell keeps 4 % of itself after 10 of the 100 steps, so what
//     the ramp showed is gone once the arm has vented, and the class must be read from the last
//     few near-zero samples. Training on synthetic sweeps then sat at chance for 5-15 epochs and
//     mostly collapsed to dead ReLU units; from 3 it learnt in the first epochs (9 of 10 seeds
//     reached 100 % validation accuracy within 15 epochs, tests/estimators/softarm_learn_test).
//   - The cell state is clipped at lstm_cell_clip (TensorFlow's LSTMCell cell_clip). A ReLU cell
//     has no bound of its own (c only grows while f is near 1); without the clip 1 of 3 such runs
//     diverged. 0 turns it off (the seed's cell).
// - "fc": dense512 - dense256 - dense64 (ReLU, 20 % dropout each) - dense3 softmax on the flattened
//   100 x 2 sequence, 250,883 trainable parameters.
// Training: Adam, cross-entropy, mini-batches, early stopping on the validation loss (learn::fit).
// The const members (predictions) may run on several threads at once; training takes the object
// alone.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/types/arm_sample.hpp"
#include "estimators/learn/fit.hpp"
#include "estimators/softarm/sweep_features.hpp"

namespace sb::est {

class SweepClassifierNet;  // arm_networks.hpp (LibTorch inside)

enum class ClassifierKind { lstm, fc };

// "lstm" or "fc".
std::string classifier_kind_name(ClassifierKind kind);
// Parses "lstm" or "fc". Throws InputError naming `where`, the text and the valid kinds.
ClassifierKind parse_classifier_kind(const std::string& text, const std::string& where);

struct ConfigClassifierArchitecture {
  ClassifierKind kind = ClassifierKind::lstm;
  int lstm_units = 30;                         // units per LSTM layer (seed: 30; in [1, 1024])
  int lstm_layers = 2;                         // stacked LSTM layers (seed: 2; in [1, 8])
  double lstm_cell_clip = 5.0;                 // upper bound of the cell state (0: none; >= 0)
  double lstm_forget_bias = 3.0;               // initial forget-gate bias (Keras: 1; finite)
  std::vector<int> fc_units = {512, 256, 64};  // hidden dense layers of "fc" (each in [1, 65536])
  double fc_dropout = 0.2;                     // after every hidden dense layer, training only

  static ConfigClassifierArchitecture lstm() { return {}; }
  static ConfigClassifierArchitecture fc() {
    ConfigClassifierArchitecture a;
    a.kind = ClassifierKind::fc;
    return a;
  }
};

// Sweeps with their class indices (into ConfigClassifier::class_names()).
struct LabelledSweeps {
  std::vector<SweepSequence> sweeps;
  std::vector<int> labels;
};

struct ConfigTrainOptions {
  int epochs = 500;    // upper bound (seed: up to 500 with early stopping)
  int patience = 60;   // epochs without a better validation loss before stopping
  int batch_size = 8;  // sweeps per Adam step
  // Adam step size. Keras' 1e-3 with batches of 32 left the LSTM stalled with two of the three
  // simulated configurations merged (patience 20 and 60); 3e-4 with batches of 8 separates them.
  double learning_rate = 3e-4;
  std::uint64_t seed = 1;          // shuffling and dropout
  int threads = 2;                 // torch intra-op threads (inter-op: 1)
  std::string data_hash = "none";  // provenance of the training data, stored in the weights file
};

struct ConfigTrainResult {
  learn::FitResult fit;  // per-epoch losses (mean cross-entropy), best epoch, early stop
  int epochs_run = 0;
  int best_epoch = 0;
  double validation_accuracy = 0.0;  // of the kept (best) weights, in [0, 1]
  std::size_t train_sweeps = 0;
  std::size_t validation_sweeps = 0;
};

struct ConfigPrediction {
  int class_index = -1;               // the most probable class
  std::string configuration;          // its name, e.g. "80-65-35"
  std::vector<double> probabilities;  // softmax output, one per class
};

class ConfigClassifier {
 public:
  // A network with random weights (torch's generator seeded with `seed`) for the given classes
  // (configuration names such as "80-65-50"; >= 2, distinct, without ',' or newlines). Throws
  // std::invalid_argument on a bad architecture, class list or feature options.
  ConfigClassifier(const ConfigClassifierArchitecture& architecture,
                   std::vector<std::string> class_names, const SweepFeatureOptions& features = {},
                   std::uint64_t seed = 1);

  // Reads a weights file written by save(). Throws InputError naming the file when it is missing,
  // not a configuration-classifier file, or its tensors do not fit the network its header
  // describes.
  static ConfigClassifier load(const std::string& path);
  // Writes weights and header (kind, architecture, class names, feature options, data hash and the
  // last training's summary) atomically. Throws InputError naming the file on a write failure.
  void save(const std::string& path) const;

  ConfigClassifier(ConfigClassifier&&) noexcept;
  ConfigClassifier& operator=(ConfigClassifier&&) noexcept;
  ~ConfigClassifier();

  // Trains in place and keeps the best epoch's weights. Sets the torch threads and seeds torch.
  // Throws InputError when either set is empty and std::invalid_argument when a sweep's step
  // count is not features().steps, labels and sweeps differ in number, a label is out of range, or
  // an option is out of range.
  ConfigTrainResult train(const LabelledSweeps& train, const LabelledSweeps& validation,
                          const ConfigTrainOptions& options = {},
                          const learn::FitProgressCallback& progress = {});

  // Class probabilities of one resampled sweep. Throws std::invalid_argument when its step count
  // is not features().steps, and InputError naming the sweep (its index in a batch) when the
  // probabilities are not finite, rather than name a class for them.
  ConfigPrediction predict(const SweepSequence& sweep) const;
  // As predict(sweep_features(sweep, features(), where)); errors as sweep_features.
  ConfigPrediction predict(const ArmLog& sweep,
                           const std::string& where = "calibration sweep") const;
  // One batched forward pass.
  std::vector<ConfigPrediction> predict(const std::vector<SweepSequence>& sweeps) const;
  // Fraction of sweeps whose most probable class is their label.
  double accuracy(const LabelledSweeps& sweeps) const;

  // Index of a configuration name. Throws InputError naming it and the known classes.
  int class_index(const std::string& configuration) const;

  std::size_t parameter_count() const;  // trainable parameters
  const ConfigClassifierArchitecture& architecture() const { return architecture_; }
  const std::vector<std::string>& class_names() const { return class_names_; }
  const SweepFeatureOptions& features() const { return features_; }
  const std::string& data_hash() const { return data_hash_; }
  const std::string& source() const { return source_; }  // weights file ("" when built here)

 private:
  ConfigClassifier() = default;
  std::vector<float> probabilities(const std::vector<SweepSequence>& sweeps) const;

  std::unique_ptr<SweepClassifierNet> net_;
  ConfigClassifierArchitecture architecture_;
  std::vector<std::string> class_names_;
  SweepFeatureOptions features_;
  std::string data_hash_ = "none";
  std::string source_;
  std::map<std::string, std::string> train_meta_;  // "train.*" header entries of the last training
};

}  // namespace sb::est
