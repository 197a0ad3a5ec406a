// The configuration classifier: checks, training through learn::fit, prediction and its weights
// file. The network itself is in arm_networks.cpp.
#include "estimators/softarm/config_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/random/stream.hpp"
#include "estimators/learn/checkpoint.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/softarm/arm_networks.hpp"
#include "estimators/softarm/net_meta.hpp"

namespace sb::est {

namespace {

constexpr const char* kFormat = "statebench-config-classifier-1";

void check_architecture(const ConfigClassifierArchitecture& a) {
  std::string problem;
  if (a.lstm_units < 1 || a.lstm_units > 1024) {
    problem = "LSTM units " + std::to_string(a.lstm_units) + " not in [1, 1024]";
  } else if (a.lstm_layers < 1 || a.lstm_layers > 8) {
    problem = "LSTM layers " + std::to_string(a.lstm_layers) + " not in [1, 8]";
  } else if (!(a.lstm_cell_clip >= 0 && std::isfinite(a.lstm_cell_clip))) {
    problem = "LSTM cell clip " + meta_number(a.lstm_cell_clip) + " is negative or not finite";
  } else if (!std::isfinite(a.lstm_forget_bias)) {
    problem = "LSTM forget-gate bias is not finite";
  } else if (!(a.fc_dropout >= 0 && a.fc_dropout < 1)) {
    problem = "dropout " + meta_number(a.fc_dropout) + " not in [0, 1)";
  }
  for (int u : a.fc_units) {
    if (u < 1 || u > 65536) problem = "dense layer of " + std::to_string(u) + " units";
  }
  if (!problem.empty()) throw std::invalid_argument("configuration classifier: " + problem);
}

void check_classes(const std::vector<std::string>& names) {
  if (names.size() < 2) {
    throw std::invalid_argument("configuration classifier: needs >= 2 classes, got " +
                                std::to_string(names.size()));
  }
  check_meta_names(names, "configuration classifier classes");
}

}  // namespace

std::string classifier_kind_name(ClassifierKind kind) {
  return kind == ClassifierKind::lstm ? "lstm" : "fc";
}

ClassifierKind parse_classifier_kind(const std::string& text, const std::string& where) {
  if (text == "lstm") return ClassifierKind::lstm;
  if (text == "fc") return ClassifierKind::fc;
  throw InputError(where + ": classifier kind '" + text + "' is neither 'lstm' nor 'fc'");
}

ConfigClassifier::ConfigClassifier(const ConfigClassifierArchitecture& architecture,
                                   std::vector<std::string> class_names,
                                   const SweepFeatureOptions& features, std::uint64_t seed)
    : architecture_(architecture), class_names_(std::move(class_names)), features_(features) {
  check_architecture(architecture_);
  check_classes(class_names_);
  check_sweep_feature_options(features_);
  learn::keep_tensor_memory();
  learn::seed_torch(seed);
  net_ = std::make_unique<SweepClassifierNet>(architecture_, features_.steps, kSweepFeatureCount,
                                              static_cast<int>(class_names_.size()));
}

ConfigClassifier::ConfigClassifier(ConfigClassifier&&) noexcept = default;
ConfigClassifier& ConfigClassifier::operator=(ConfigClassifier&&) noexcept = default;
ConfigClassifier::~ConfigClassifier() = default;

std::size_t ConfigClassifier::parameter_count() const { return net_->parameter_count(); }

int ConfigClassifier::class_index(const std::string& configuration) const {
  const auto it = std::find(class_names_.begin(), class_names_.end(), configuration);
  if (it == class_names_.end()) {
    throw InputError((source_.empty() ? std::string("configuration classifier") : source_) +
                     ": unknown configuration '" + configuration +
                     "'; known: " + list_names(class_names_));
  }
  return static_cast<int>(it - class_names_.begin());
}

std::vector<float> ConfigClassifier::probabilities(const std::vector<SweepSequence>& sweeps) const {
  const std::size_t per = static_cast<std::size_t>(features_.steps) * kSweepFeatureCount;
  std::vector<float> input;
  input.reserve(per * sweeps.size());
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    if (sweeps[i].steps != features_.steps || sweeps[i].values.size() != per) {
      throw std::invalid_argument("configuration classifier: sweep " + std::to_string(i) + " has " +
                                  std::to_string(sweeps[i].steps) + " steps, the network takes " +
                                  std::to_string(features_.steps));
    }
    input.insert(input.end(), sweeps[i].values.begin(), sweeps[i].values.end());
  }
  std::vector<float> p(sweeps.size() * class_names_.size());
  if (!sweeps.empty()) net_->probabilities(input.data(), static_cast<int>(sweeps.size()), p.data());
  return p;
}

std::vector<ConfigPrediction> ConfigClassifier::predict(
    const std::vector<SweepSequence>& sweeps) const {
  const std::vector<float> p = probabilities(sweeps);
  const std::size_t k = class_names_.size();
  std::vector<ConfigPrediction> out(sweeps.size());
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    ConfigPrediction& r = out[i];
    r.probabilities.assign(p.begin() + static_cast<std::ptrdiff_t>(i * k),
                           p.begin() + static_cast<std::ptrdiff_t>((i + 1) * k));
    for (const float q : r.probabilities) {
      if (!std::isfinite(q)) {
        throw InputError((source_.empty() ? std::string("configuration classifier") : source_) +
                         ": the class probabilities of sweep " + std::to_string(i) +
                         " are not finite (inputs far beyond any sweep's, or damaged weights)");
      }
    }
    r.class_index = static_cast<int>(
        std::max_element(r.probabilities.begin(), r.probabilities.end()) - r.probabilities.begin());
    r.configuration = class_names_[static_cast<std::size_t>(r.class_index)];
  }
  return out;
}

ConfigPrediction ConfigClassifier::predict(const SweepSequence& sweep) const {
  return predict(std::vector<SweepSequence>{sweep}).front();
}

ConfigPrediction ConfigClassifier::predict(const ArmLog& sweep, const std::string& where) const {
  return predict(sweep_features(sweep, features_, where));
}

double ConfigClassifier::accuracy(const LabelledSweeps& sweeps) const {
  if (sweeps.sweeps.empty()) return 0.0;
  if (sweeps.labels.size() != sweeps.sweeps.size()) {
    throw std::invalid_argument("configuration classifier: accuracy of " +
                                std::to_string(sweeps.sweeps.size()) + " sweeps with " +
                                std::to_string(sweeps.labels.size()) + " labels");
  }
  const std::vector<ConfigPrediction> p = predict(sweeps.sweeps);
  std::size_t right = 0;
  for (std::size_t i = 0; i < p.size(); ++i) right += p[i].class_index == sweeps.labels[i] ? 1 : 0;
  return static_cast<double>(right) / static_cast<double>(p.size());
}

namespace {

// Step-major inputs and int64 labels of a labelled set, checked against the network.
struct Flat {
  std::vector<float> x;
  std::vector<std::int64_t> y;
};

Flat flatten(const LabelledSweeps& set, int steps, std::size_t classes, const std::string& name) {
  if (set.sweeps.empty()) throw InputError("configuration classifier: empty " + name + " set");
  if (set.labels.size() != set.sweeps.size()) {
    throw std::invalid_argument("configuration classifier: " + name + " set has " +
                                std::to_string(set.sweeps.size()) + " sweeps and " +
                                std::to_string(set.labels.size()) + " labels");
  }
  const std::size_t per = static_cast<std::size_t>(steps) * kSweepFeatureCount;
  Flat f;
  f.x.reserve(per * set.sweeps.size());
  for (std::size_t i = 0; i < set.sweeps.size(); ++i) {
    const SweepSequence& s = set.sweeps[i];
    if (s.steps != steps || s.values.size() != per) {
      throw std::invalid_argument("configuration classifier: " + name + " sweep " +
                                  std::to_string(i) + " has " + std::to_string(s.steps) +
                                  " steps, the network takes " + std::to_string(steps));
    }
    const int label = set.labels[i];
    if (label < 0 || static_cast<std::size_t>(label) >= classes) {
      throw std::invalid_argument("configuration classifier: " + name + " label " +
                                  std::to_string(label) + " of sweep " + std::to_string(i) +
                                  " not in [0, " + std::to_string(classes) + ")");
    }
    f.x.insert(f.x.end(), s.values.begin(), s.values.end());
    f.y.push_back(label);
  }
  return f;
}

}  // namespace

ConfigTrainResult ConfigClassifier::train(const LabelledSweeps& train,
                                          const LabelledSweeps& validation,
                                          const ConfigTrainOptions& o,
                                          const learn::FitProgressCallback& progress) {
  if (!(o.learning_rate > 0) || o.threads < 1) {
    throw std::invalid_argument(
        "configuration classifier: learning rate must be > 0 and threads "
        ">= 1");
  }
  check_meta_names({o.data_hash}, "configuration classifier data hash");
  const std::size_t classes = class_names_.size();
  const Flat tr = flatten(train, features_.steps, classes, "training");
  const Flat va = flatten(validation, features_.steps, classes, "validation");
  learn::set_threads(o.threads, 1);
  learn::seed_torch(RandomStream(o.seed).substream("config_classifier/torch").next_u64());
  net_->start_training(o.learning_rate);

  const std::size_t per = static_cast<std::size_t>(features_.steps) * kSweepFeatureCount;
  std::vector<float> xb;
  std::vector<std::int64_t> yb;
  std::string best;
  learn::FitCallbacks cb;
  cb.train_batch = [&](const std::vector<std::size_t>& batch) {
    xb.clear();
    yb.clear();
    for (std::size_t i : batch) {
      xb.insert(xb.end(), tr.x.begin() + static_cast<std::ptrdiff_t>(i * per),
                tr.x.begin() + static_cast<std::ptrdiff_t>((i + 1) * per));
      yb.push_back(tr.y[i]);
    }
    return net_->train_batch(xb.data(), yb.data(), static_cast<int>(batch.size()));
  };
  cb.validation_loss = [&] {
    return net_->loss(va.x.data(), va.y.data(), static_cast<int>(va.y.size()));
  };
  cb.keep_best = [&] { best = net_->save(); };
  cb.restore_best = [&] { net_->load(best); };
  learn::FitOptions fo;
  fo.epochs = o.epochs;
  fo.patience = o.patience;
  fo.batch_size = o.batch_size;
  fo.seed = RandomStream(o.seed).substream("config_classifier/shuffle").next_u64();

  ConfigTrainResult r;
  r.fit = learn::fit(tr.y.size(), fo, cb, progress);
  r.epochs_run = static_cast<int>(r.fit.validation_loss.size());
  r.best_epoch = r.fit.best_epoch;
  r.validation_accuracy = accuracy(validation);
  r.train_sweeps = tr.y.size();
  r.validation_sweeps = va.y.size();

  data_hash_ = o.data_hash;
  train_meta_.clear();
  set_fit_meta(train_meta_, o.seed, o.learning_rate, o.batch_size, r.epochs_run, r.best_epoch,
               r.fit.best_validation_loss);
  train_meta_["train.validation_accuracy"] = meta_number(r.validation_accuracy);
  train_meta_["train.train_sweeps"] = std::to_string(r.train_sweeps);
  train_meta_["train.validation_sweeps"] = std::to_string(r.validation_sweeps);
  return r;
}

void ConfigClassifier::save(const std::string& path) const {
  learn::Checkpoint ck;
  auto& m = ck.meta;
  m = train_meta_;
  m["format"] = kFormat;
  m["kind"] = classifier_kind_name(architecture_.kind);
  m["arch.lstm_units"] = std::to_string(architecture_.lstm_units);
  m["arch.lstm_layers"] = std::to_string(architecture_.lstm_layers);
  m["arch.lstm_cell_clip"] = meta_number(architecture_.lstm_cell_clip);
  m["arch.lstm_forget_bias"] = meta_number(architecture_.lstm_forget_bias);
  m["arch.fc_units"] = meta_join(architecture_.fc_units);
  m["arch.fc_dropout"] = meta_number(architecture_.fc_dropout);
  m["arch.parameters"] = std::to_string(parameter_count());
  m["classes"] = meta_join(class_names_);
  m["features.steps"] = std::to_string(features_.steps);
  m["features.count"] = std::to_string(kSweepFeatureCount);
  m["features.pressure_scale_psi"] = meta_number(features_.pressure_scale_psi);
  m["features.curvature_scale_per_m"] = meta_number(features_.curvature_scale_per_m);
  m["features.segment"] = std::to_string(features_.segment);
  m["data.hash"] = data_hash_;
  ck.tensors = net_->save();
  learn::write_checkpoint(path, ck);
}

ConfigClassifier ConfigClassifier::load(const std::string& path) {
  learn::keep_tensor_memory();
  const learn::Checkpoint ck = learn::read_checkpoint(path, kFormat, "configuration-classifier");
  if (meta_int(ck, "features.count") != kSweepFeatureCount) {
    throw InputError::in_file(path, "features.count=" + ck.get("features.count") + "; expected " +
                                        std::to_string(kSweepFeatureCount) + " (u_base, κ_base)");
  }
  ConfigClassifier c;
  c.source_ = path;
  c.architecture_.kind = parse_classifier_kind(ck.get("kind"), path);
  c.architecture_.lstm_units = meta_int(ck, "arch.lstm_units");
  c.architecture_.lstm_layers = meta_int(ck, "arch.lstm_layers");
  c.architecture_.lstm_cell_clip = ck.number("arch.lstm_cell_clip");
  c.architecture_.lstm_forget_bias = ck.number("arch.lstm_forget_bias");
  c.architecture_.fc_units = meta_ints(ck, "arch.fc_units");
  c.architecture_.fc_dropout = ck.number("arch.fc_dropout");
  c.class_names_ = meta_names(ck, "classes");
  c.features_.steps = meta_int(ck, "features.steps");
  c.features_.pressure_scale_psi = ck.number("features.pressure_scale_psi");
  c.features_.curvature_scale_per_m = ck.number("features.curvature_scale_per_m");
  c.features_.segment = meta_int(ck, "features.segment");
  c.data_hash_ = ck.get("data.hash");
  try {
    check_architecture(c.architecture_);
    check_classes(c.class_names_);
    check_sweep_feature_options(c.features_);
  } catch (const std::invalid_argument& e) {
    throw InputError::in_file(path, e.what());
  }
  for (const auto& [key, value] : ck.meta) {
    if (key.rfind("train.", 0) == 0) c.train_meta_[key] = value;
  }
  c.net_ =
      std::make_unique<SweepClassifierNet>(c.architecture_, c.features_.steps, kSweepFeatureCount,
                                           static_cast<int>(c.class_names_.size()));
  try {
    c.net_->load(ck.tensors);
  } catch (const std::runtime_error& e) {
    throw InputError::in_file(path, "tensors do not fit the " + ck.get("kind") +
                                        " network its header describes: " + e.what());
  }
  return c;
}

}  // namespace sb::est
