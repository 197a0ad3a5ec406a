// The learned load model: input encoding, training through learn::fit, prediction and its weights
// file. The network itself is in arm_networks.cpp.
#include "estimators/softarm/load_model.hpp"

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

constexpr const char* kFormat = "statebench-load-model-1";

void check_setup(int width_mm, const std::vector<std::string>& states,
                 const LoadModelArchitecture& a, const LoadModelScales& s) {
  const std::string what = "load model";
  if (width_mm < 1 || width_mm > 10000) {
    throw std::invalid_argument(what + ": width " + std::to_string(width_mm) +
                                " mm not in [1, 10000]");
  }
  if (states.empty()) throw std::invalid_argument(what + ": needs >= 1 load state");
  check_meta_names(states, what + " load states");
  for (int u : a.hidden) {
    if (u < 1 || u > 65536) {
      throw std::invalid_argument(what + ": dense layer of " + std::to_string(u) + " units");
    }
  }
  if (!(a.dropout >= 0 && a.dropout < 1)) {
    throw std::invalid_argument(what + ": dropout " + meta_number(a.dropout) + " not in [0, 1)");
  }
  if (!(s.curvature_scale_per_m > 0 && std::isfinite(s.curvature_scale_per_m)) ||
      !(s.pressure_scale_psi > 0 && std::isfinite(s.pressure_scale_psi))) {
    throw std::invalid_argument(what + ": curvature and pressure scales must be positive");
  }
}

// Segments a load state names ("none": 0, "65-50": 2).
int state_segments(const std::string& state) {
  if (state == "none") return 0;
  return 1 + static_cast<int>(std::count(state.begin(), state.end(), '-'));
}

int max_distal(const std::vector<std::string>& states) {
  int n = 0;
  for (const auto& s : states) n = std::max(n, state_segments(s));
  return n;
}

// One-hot load state, κ; with the pose also the proximal sum and the distal curvatures.
int input_count(const std::vector<std::string>& states, LoadModelInputs inputs) {
  const int base = static_cast<int>(states.size()) + 1;
  return inputs == LoadModelInputs::kLoadState ? base : base + 1 + max_distal(states);
}

}  // namespace

std::string load_model_inputs_name(LoadModelInputs inputs) {
  return inputs == LoadModelInputs::kLoadState ? "load-state" : "load-state+pose";
}

LoadModelInputs parse_load_model_inputs(const std::string& name, const std::string& where) {
  if (name == "load-state") return LoadModelInputs::kLoadState;
  if (name == "load-state+pose") return LoadModelInputs::kLoadStateAndPose;
  throw InputError(where + ": load-model inputs '" + name +
                   "' are neither 'load-state' nor 'load-state+pose'");
}

std::vector<std::string> load_states_for_width(const std::vector<ArmConfiguration>& configurations,
                                               int width_mm) {
  std::vector<std::string> out;
  for (const ArmConfiguration& c : configurations) {
    for (int s = 0; s < c.segment_count(); ++s) {
      if (c.segment_width_mm[static_cast<std::size_t>(s)] != width_mm) continue;
      const std::string state = arm_load_state(c, s);
      if (std::find(out.begin(), out.end(), state) == out.end()) out.push_back(state);
    }
  }
  return out;
}

LoadModel::LoadModel(int width_mm, std::vector<std::string> load_states,
                     const LoadModelArchitecture& architecture, const LoadModelScales& scales,
                     std::uint64_t seed)
    : width_mm_(width_mm),
      load_states_(std::move(load_states)),
      architecture_(architecture),
      scales_(scales) {
  check_setup(width_mm_, load_states_, architecture_, scales_);
  learn::keep_tensor_memory();
  learn::seed_torch(seed);
  net_ = std::make_unique<LoadRegressorNet>(architecture_,
                                            input_count(load_states_, architecture_.inputs));
}

LoadModel::LoadModel(LoadModel&&) noexcept = default;
LoadModel& LoadModel::operator=(LoadModel&&) noexcept = default;
LoadModel::~LoadModel() = default;

std::size_t LoadModel::parameter_count() const { return net_->parameter_count(); }

int LoadModel::distal_inputs() const {
  return architecture_.inputs == LoadModelInputs::kLoadState ? 0 : max_distal(load_states_);
}

int LoadModel::load_state_index(const std::string& load_state) const {
  const auto it = std::find(load_states_.begin(), load_states_.end(), load_state);
  if (it == load_states_.end()) {
    throw InputError((source_.empty() ? std::string("load model") : source_) +
                     ": unknown load state '" + load_state + "' for the " +
                     std::to_string(width_mm_) +
                     " mm segment; known load states: " + list_names(load_states_));
  }
  return static_cast<int>(it - load_states_.begin());
}

std::vector<float> LoadModel::inputs(const std::vector<LoadSample>& samples, bool targets) const {
  const std::size_t per = static_cast<std::size_t>(input_count(load_states_, architecture_.inputs));
  const std::size_t states = load_states_.size();
  const auto distal = static_cast<std::size_t>(distal_inputs());
  const bool pose = architecture_.inputs == LoadModelInputs::kLoadStateAndPose;
  const double k_scale = scales_.curvature_scale_per_m;
  std::vector<float> x(per * samples.size(), 0.0f);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const LoadSample& s = samples[i];
    const std::string which =
        "load model: sample " + std::to_string(i) + " (load state '" + s.load_state + "')";
    bool finite = std::isfinite(s.curvature_per_m) && (!targets || std::isfinite(s.delta_psi));
    const std::vector<double>& beyond = s.pose.distal_curvature_per_m;
    if (pose) {
      finite = finite && std::isfinite(s.pose.proximal_curvature_per_m);
      for (double k : beyond) finite = finite && std::isfinite(k);
      if (beyond.size() > distal) {
        throw InputError(which + " has " + std::to_string(beyond.size()) +
                         " distal curvatures; the network reads at most " + std::to_string(distal));
      }
    }
    if (!finite) {
      throw InputError(which + (targets ? " has a non-finite curvature or pressure"
                                        : " has a non-finite curvature"));
    }
    float* row = x.data() + i * per;
    row[load_state_index(s.load_state)] = 1.0f;
    row[states] = static_cast<float>(s.curvature_per_m / k_scale);
    if (!pose) continue;
    row[states + 1] = static_cast<float>(s.pose.proximal_curvature_per_m / k_scale);
    for (std::size_t j = 0; j < beyond.size(); ++j)
      row[states + 2 + j] = static_cast<float>(beyond[j] / k_scale);
  }
  return x;
}

std::vector<double> LoadModel::predict_psi(const std::vector<LoadSample>& queries) const {
  const std::vector<float> x = inputs(queries, false);
  std::vector<float> y(queries.size());
  if (!queries.empty()) net_->predict(x.data(), static_cast<int>(queries.size()), y.data());
  std::vector<double> out(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) out[i] = y[i] * scales_.pressure_scale_psi;
  return out;
}

std::vector<double> LoadModel::predict_psi(const std::string& load_state,
                                           const std::vector<double>& curvature_per_m) const {
  std::vector<LoadSample> samples(curvature_per_m.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    samples[i].load_state = load_state;
    samples[i].curvature_per_m = curvature_per_m[i];
  }
  load_state_index(load_state);  // an unknown state is an error even for no curvatures
  return predict_psi(samples);
}

double LoadModel::predict_psi(const std::string& load_state, double curvature_per_m) const {
  return predict_psi(load_state, std::vector<double>{curvature_per_m}).front();
}

double LoadModel::rms_error_psi(const std::vector<LoadSample>& samples) const {
  if (samples.empty()) return 0.0;
  const std::vector<float> x = inputs(samples, true);
  std::vector<float> y(samples.size());
  net_->predict(x.data(), static_cast<int>(samples.size()), y.data());
  double sum = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double e = y[i] * scales_.pressure_scale_psi - samples[i].delta_psi;
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(samples.size()));
}

LoadModelTrainResult LoadModel::train(const std::vector<LoadSample>& train,
                                      const std::vector<LoadSample>& validation,
                                      const LoadModelTrainOptions& o,
                                      const learn::FitProgressCallback& progress) {
  if (!(o.learning_rate > 0) || o.threads < 1) {
    throw std::invalid_argument("load model: learning rate must be > 0 and threads >= 1");
  }
  check_meta_names({o.data_hash}, "load model data hash");
  if (train.empty() || validation.empty()) {
    throw InputError("load model: needs training and validation samples, got " +
                     std::to_string(train.size()) + " and " + std::to_string(validation.size()));
  }
  const std::size_t per = static_cast<std::size_t>(input_count(load_states_, architecture_.inputs));
  const std::vector<float> tx = inputs(train, true), vx = inputs(validation, true);
  std::vector<float> ty(train.size()), vy(validation.size());
  for (std::size_t i = 0; i < train.size(); ++i) {
    ty[i] = static_cast<float>(train[i].delta_psi / scales_.pressure_scale_psi);
  }
  for (std::size_t i = 0; i < validation.size(); ++i) {
    vy[i] = static_cast<float>(validation[i].delta_psi / scales_.pressure_scale_psi);
  }
  learn::set_threads(o.threads, 1);
  learn::seed_torch(RandomStream(o.seed).substream("load_model/torch").next_u64());
  net_->start_training(o.learning_rate);

  std::vector<float> xb, yb;
  std::string best;
  learn::FitCallbacks cb;
  cb.train_batch = [&](const std::vector<std::size_t>& batch) {
    xb.clear();
    yb.clear();
    for (std::size_t i : batch) {
      xb.insert(xb.end(), tx.begin() + static_cast<std::ptrdiff_t>(i * per),
                tx.begin() + static_cast<std::ptrdiff_t>((i + 1) * per));
      yb.push_back(ty[i]);
    }
    return net_->train_batch(xb.data(), yb.data(), static_cast<int>(batch.size()));
  };
  cb.validation_loss = [&] {
    return net_->loss(vx.data(), vy.data(), static_cast<int>(vy.size()));
  };
  cb.keep_best = [&] { best = net_->save(); };
  cb.restore_best = [&] { net_->load(best); };
  learn::FitOptions fo;
  fo.epochs = o.epochs;
  fo.patience = o.patience;
  fo.batch_size = o.batch_size;
  fo.seed = RandomStream(o.seed).substream("load_model/shuffle").next_u64();

  LoadModelTrainResult r;
  r.fit = learn::fit(train.size(), fo, cb, progress);
  r.epochs_run = static_cast<int>(r.fit.validation_loss.size());
  r.best_epoch = r.fit.best_epoch;
  r.validation_rms_psi = rms_error_psi(validation);
  r.train_samples = train.size();
  r.validation_samples = validation.size();

  data_hash_ = o.data_hash;
  train_meta_.clear();
  set_fit_meta(train_meta_, o.seed, o.learning_rate, o.batch_size, r.epochs_run, r.best_epoch,
               r.fit.best_validation_loss);
  train_meta_["train.validation_rms_psi"] = meta_number(r.validation_rms_psi);
  train_meta_["train.train_samples"] = std::to_string(r.train_samples);
  train_meta_["train.validation_samples"] = std::to_string(r.validation_samples);
  return r;
}

void LoadModel::save(const std::string& path) const {
  learn::Checkpoint ck;
  auto& m = ck.meta;
  m = train_meta_;
  m["format"] = kFormat;
  m["width_mm"] = std::to_string(width_mm_);
  m["load_states"] = meta_join(load_states_);
  m["arch.hidden"] = meta_join(architecture_.hidden);
  m["arch.dropout"] = meta_number(architecture_.dropout);
  m["arch.inputs"] = load_model_inputs_name(architecture_.inputs);
  m["arch.parameters"] = std::to_string(parameter_count());
  m["scales.curvature_per_m"] = meta_number(scales_.curvature_scale_per_m);
  m["scales.pressure_psi"] = meta_number(scales_.pressure_scale_psi);
  m["data.hash"] = data_hash_;
  ck.tensors = net_->save();
  learn::write_checkpoint(path, ck);
}

LoadModel LoadModel::load(const std::string& path) {
  learn::keep_tensor_memory();
  const learn::Checkpoint ck = learn::read_checkpoint(path, kFormat, "load-model");
  LoadModel lm;
  lm.source_ = path;
  lm.width_mm_ = meta_int(ck, "width_mm");
  lm.load_states_ = meta_names(ck, "load_states");
  lm.architecture_.hidden = meta_ints(ck, "arch.hidden");
  lm.architecture_.dropout = ck.number("arch.dropout");
  // Files written before the pose inputs existed have no key: they read the load state alone.
  const auto inputs = ck.meta.find("arch.inputs");
  if (inputs != ck.meta.end())
    lm.architecture_.inputs = parse_load_model_inputs(inputs->second, path + ": arch.inputs");
  lm.scales_.curvature_scale_per_m = ck.number("scales.curvature_per_m");
  lm.scales_.pressure_scale_psi = ck.number("scales.pressure_psi");
  lm.data_hash_ = ck.get("data.hash");
  try {
    check_setup(lm.width_mm_, lm.load_states_, lm.architecture_, lm.scales_);
  } catch (const std::invalid_argument& e) {
    throw InputError::in_file(path, e.what());
  }
  for (const auto& [key, value] : ck.meta) {
    if (key.rfind("train.", 0) == 0) lm.train_meta_[key] = value;
  }
  lm.net_ = std::make_unique<LoadRegressorNet>(
      lm.architecture_, input_count(lm.load_states_, lm.architecture_.inputs));
  try {
    lm.net_->load(ck.tensors);
  } catch (const std::runtime_error& e) {
    throw InputError::in_file(path, "tensors do not fit the network its header describes (" +
                                        std::to_string(lm.load_states_.size()) +
                                        " load states, inputs " +
                                        load_model_inputs_name(lm.architecture_.inputs) +
                                        ", hidden " + ck.get("arch.hidden") + "): " + e.what());
  }
  return lm;
}

}  // namespace sb::est
