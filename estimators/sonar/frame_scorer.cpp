// The sonar frame scorer: frame preparation, checks, training (learn::fit for the networks, the
// DCT-SVM directly), scoring and the weights file. The networks are in scorer_networks.cpp, the
// DCT-SVM in dct_svm.cpp.
#include "estimators/sonar/frame_scorer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/error.hpp"
#include "core/metrics/classification.hpp"
#include "core/random/stream.hpp"
#include "estimators/learn/checkpoint.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/sonar/dct_svm.hpp"
#include "estimators/sonar/scorer_networks.hpp"

namespace sb::est {

namespace {

constexpr const char* kFormat = "statebench-sonar-frame-scorer-1";
constexpr int kChunk = 32;  // frames per forward pass when scoring many

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

bool is_network(ScorerKind kind) { return kind != ScorerKind::kDctSvm; }

void check_input(const ScorerInput& in) {
  const auto bad = [](int v) { return v < 16 || v > 1024 || v % 16 != 0; };
  if (bad(in.rows) || bad(in.cols)) {
    throw std::invalid_argument("frame scorer: input " + std::to_string(in.rows) + " x " +
                                std::to_string(in.cols) +
                                "; rows and cols must be multiples of 16 in [16, 1024]");
  }
}

void check_architecture(const ScorerArchitecture& a) {
  std::string problem;
  if (a.channels < 1 || a.channels > 256) {
    problem = "channels " + std::to_string(a.channels) + " not in [1, 256]";
  } else if (a.dense_units < 1 || a.dense_units > 4096) {
    problem = "dense units " + std::to_string(a.dense_units) + " not in [1, 4096]";
  } else if (!(a.dropout >= 0 && a.dropout < 1)) {
    problem = "dropout " + number_text(a.dropout) + " not in [0, 1)";
  } else if (a.dilation_rates.empty() || a.dilation_rates.size() > 8) {
    problem = "needs 1 to 8 dilation rates, got " + std::to_string(a.dilation_rates.size());
  }
  for (int r : a.dilation_rates) {
    if (r < 1 || r > 64) problem = "dilation rate " + std::to_string(r) + " not in [1, 64]";
  }
  if (!problem.empty()) throw std::invalid_argument("frame scorer architecture: " + problem);
}

void check_options(const ScorerTrainOptions& o) {
  check_input(o.input);
  check_architecture(o.architecture);
  std::string problem;
  if (o.epochs < 1 || o.patience < 1 || o.batch_size < 1) {
    problem = "epochs, patience and batch size must be >= 1";
  } else if (!(o.learning_rate > 0) || !(o.weight_decay >= 0)) {
    problem = "learning rate must be > 0 and weight decay >= 0";
  } else if (o.threads < 1) {
    problem = "threads " + std::to_string(o.threads) + " must be >= 1";
  } else if (o.dct_block < 2 || o.dct_block > std::min(o.input.rows, o.input.cols)) {
    problem = "DCT block " + std::to_string(o.dct_block) + " not in [2, " +
              std::to_string(std::min(o.input.rows, o.input.cols)) + "]";
  } else if (!(o.svm_c > 0) || !(o.svm_gamma >= 0) || o.svm_folds < 2) {
    problem = "SVM C must be > 0, gamma >= 0 and folds >= 2";
  } else if (o.data_hash.empty() || o.data_hash.find_first_of(",\n") != std::string::npos) {
    problem = "data hash must be non-empty without ',' or newline";
  }
  if (!problem.empty()) throw std::invalid_argument("frame scorer training: " + problem);
}

void resize_into(const SonarPing& ping, const ScorerInput& in, float* out) {
  const auto& src = ping.intensity;
  cv::Mat clean(static_cast<int>(src.rows()), static_cast<int>(src.cols()), CV_32F);
  for (int r = 0; r < clean.rows; ++r) {
    float* row = clean.ptr<float>(r);
    for (int c = 0; c < clean.cols; ++c) {
      const float v = src(r, c);
      row[c] = std::isfinite(v) ? std::clamp(v, 0.0f, 255.0f) * (1.0f / 255.0f) : 0.0f;
    }
  }
  cv::Mat dst(in.rows, in.cols, CV_32F, out);
  cv::resize(clean, dst, cv::Size(in.cols, in.rows), 0, 0, cv::INTER_AREA);
  if (dst.data != reinterpret_cast<uchar*>(out)) {
    throw std::logic_error("frame scorer: resize reallocated its output");
  }
}

// Resized [0, 1] images of frames, frame-major; errors name the set and the index.
std::vector<float> prepare(const std::vector<const SonarPing*>& pings, const ScorerInput& in,
                           const std::string& set) {
  const std::size_t per = static_cast<std::size_t>(in.rows) * in.cols;
  std::vector<float> images(per * pings.size());
  for (std::size_t i = 0; i < pings.size(); ++i) {
    if (pings[i] == nullptr || pings[i]->intensity.size() == 0) {
      throw InputError("sonar frame scorer: " + set + " frame " + std::to_string(i) +
                       (pings[i] == nullptr ? " is null" : " has an empty image"));
    }
    resize_into(*pings[i], in, images.data() + i * per);
  }
  return images;
}

void check_labels(const std::vector<const SonarPing*>& frames, const std::vector<int>& labels,
                  const std::string& set) {
  if (frames.empty()) throw InputError("sonar frame scorer: empty " + set + " set");
  if (frames.size() != labels.size()) {
    throw InputError("sonar frame scorer: " + set + " set has " + std::to_string(frames.size()) +
                     " frames and " + std::to_string(labels.size()) + " labels");
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 0 && labels[i] != 1) {
      throw InputError("sonar frame scorer: " + set + " label " + std::to_string(i) + " is " +
                       std::to_string(labels[i]) + "; expected 0 (not informative) or 1");
    }
  }
}

double sigmoid(double z) {
  return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
}

// Weighted mean binary cross-entropy of probabilities (the DCT-SVM's validation loss).
double weighted_bce(const std::vector<double>& p, const std::vector<int>& y, double w_pos) {
  double sum = 0, weights = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double q = std::clamp(p[i], 1e-12, 1 - 1e-12);
    const double w = y[i] == 1 ? w_pos : 1.0;
    sum += w * (y[i] == 1 ? -std::log(q) : -std::log(1 - q));
    weights += w;
  }
  return sum / weights;
}

std::string join_ints(const std::vector<int>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + std::to_string(v[i]);
  return out;
}

int meta_int(const learn::Checkpoint& ck, const std::string& key) {
  const double v = ck.number(key);
  if (v != std::floor(v) || std::abs(v) > 1e9) {
    throw InputError::in_file(ck.source,
                              "header entry " + key + "='" + ck.get(key) + "' is not an integer");
  }
  return static_cast<int>(v);
}

std::vector<int> meta_ints(const learn::Checkpoint& ck, const std::string& key) {
  const std::string& text = ck.get(key);
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    char* stop = nullptr;
    const long v = std::strtol(item.c_str(), &stop, 10);
    if (item.empty() || stop != item.c_str() + item.size() || v < -1000000 || v > 1000000) {
      throw InputError::in_file(
          ck.source, "header entry " + key + "='" + text + "' is not a list of integers");
    }
    out.push_back(static_cast<int>(v));
    start = end + 1;
  }
  return out;
}

// A train.* summary number; "nan" is allowed (no validation positives), a missing entry gives NaN.
double meta_summary(const learn::Checkpoint& ck, const std::string& key) {
  const auto it = ck.meta.find(key);
  if (it == ck.meta.end() || it->second == "nan") return std::numeric_limits<double>::quiet_NaN();
  return ck.number(key);
}

}  // namespace

std::string scorer_kind_name(ScorerKind kind) {
  switch (kind) {
    case ScorerKind::kAtrous:
      return "atrous";
    case ScorerKind::kCnn2:
      return "cnn2";
    case ScorerKind::kCnn3:
      return "cnn3";
    case ScorerKind::kDctSvm:
      return "dct-svm";
  }
  return "unknown";
}

ScorerKind parse_scorer_kind(const std::string& text, const std::string& where) {
  for (ScorerKind k :
       {ScorerKind::kAtrous, ScorerKind::kCnn2, ScorerKind::kCnn3, ScorerKind::kDctSvm}) {
    if (text == scorer_kind_name(k)) return k;
  }
  throw InputError(where + ": frame scorer kind '" + text +
                   "' is not one of atrous, cnn2, cnn3, dct-svm");
}

FrameScorer::FrameScorer() = default;
FrameScorer::FrameScorer(FrameScorer&&) noexcept = default;
FrameScorer& FrameScorer::operator=(FrameScorer&&) noexcept = default;
FrameScorer::~FrameScorer() = default;

std::int64_t FrameScorer::parameter_count() const {
  return net_ ? net_->parameter_count() : svm_->stored_numbers();
}

std::vector<float> FrameScorer::input_image(const SonarPing& ping) const {
  return prepare({&ping}, input_, "scored");
}

std::vector<double> FrameScorer::score_images(const std::vector<float>& images,
                                              std::size_t n) const {
  const std::size_t per = static_cast<std::size_t>(input_.rows) * input_.cols;
  std::vector<double> out(n);
  if (net_) {
    std::vector<float> z(n);
    for (std::size_t first = 0; first < n; first += kChunk) {
      const int count = static_cast<int>(std::min<std::size_t>(kChunk, n - first));
      net_->logits(images.data() + first * per, count, z.data() + first);
    }
    for (std::size_t i = 0; i < n; ++i) out[i] = sigmoid(z[i]);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const std::vector<float> f =
          DctSvm::features(images.data() + i * per, input_.rows, input_.cols, svm_->block());
      out[i] = svm_->probability(f.data());
    }
  }
  return out;
}

double FrameScorer::score(const SonarPing& ping) const {
  return score_images(prepare({&ping}, input_, "scored"), 1).front();
}

std::vector<double> FrameScorer::score(const std::vector<const SonarPing*>& pings) const {
  return score_images(prepare(pings, input_, "scored"), pings.size());
}

FrameScorer FrameScorer::train(ScorerKind kind, const std::vector<const SonarPing*>& train_frames,
                               const std::vector<int>& train_labels,
                               const std::vector<const SonarPing*>& validation_frames,
                               const std::vector<int>& validation_labels,
                               const ScorerTrainOptions& o,
                               const learn::FitProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  check_options(o);
  check_labels(train_frames, train_labels, "training");
  check_labels(validation_frames, validation_labels, "validation");
  const std::size_t positives =
      static_cast<std::size_t>(std::count(train_labels.begin(), train_labels.end(), 1));
  if (positives == 0 || positives == train_labels.size()) {
    throw InputError("sonar frame scorer: the training set holds " + std::to_string(positives) +
                     " informative frames of " + std::to_string(train_labels.size()) +
                     "; it needs both classes");
  }
  const std::vector<float> tr = prepare(train_frames, o.input, "training");
  const std::vector<float> va = prepare(validation_frames, o.input, "validation");
  const double w_pos = o.balance_classes ? static_cast<double>(train_labels.size() - positives) /
                                               static_cast<double>(positives)
                                         : 1.0;
  FrameScorer s;
  s.kind_ = kind;
  s.input_ = o.input;
  s.architecture_ = o.architecture;
  s.data_hash_ = o.data_hash;
  ScorerTrainSummary& sum = s.summary_;
  sum.positive_weight = w_pos;
  sum.train_frames = train_labels.size();
  sum.train_positives = positives;
  sum.validation_frames = validation_labels.size();
  const RandomStream root(o.seed);
  const std::size_t per = static_cast<std::size_t>(o.input.rows) * o.input.cols;

  if (!is_network(kind)) {
    s.svm_ = std::make_unique<DctSvm>();
    std::vector<float> ftr, fva;
    for (std::size_t i = 0; i < train_labels.size(); ++i) {
      const auto f = DctSvm::features(tr.data() + i * per, o.input.rows, o.input.cols, o.dct_block);
      ftr.insert(ftr.end(), f.begin(), f.end());
    }
    for (std::size_t i = 0; i < validation_labels.size(); ++i) {
      const auto f = DctSvm::features(va.data() + i * per, o.input.rows, o.input.cols, o.dct_block);
      fva.insert(fva.end(), f.begin(), f.end());
    }
    DctSvmOptions so;
    so.block = o.dct_block;
    so.c = o.svm_c;
    so.gamma = o.svm_gamma;
    so.autotune = o.svm_auto;
    so.folds = o.svm_folds;
    so.positive_weight = w_pos;
    s.svm_->train(ftr, train_labels, so);
    s.svm_->calibrate(fva, validation_labels);
    sum.epochs_run = 1;
    sum.best_epoch = 1;
  } else {
    learn::set_threads(o.threads, 1);
    learn::seed_torch(root.substream("sonar_scorer/torch").next_u64());
    s.net_ = std::make_unique<ScorerNetwork>(kind, o.architecture, o.input.rows, o.input.cols);
    s.net_->start_training(o.learning_rate, o.weight_decay);
    RandomStream mirror = root.substream("sonar_scorer/mirror");
    std::vector<float> xb, yb;
    std::string best;
    learn::FitCallbacks cb;
    cb.train_batch = [&](const std::vector<std::size_t>& batch) {
      xb.resize(batch.size() * per);
      yb.resize(batch.size());
      for (std::size_t b = 0; b < batch.size(); ++b) {
        const float* src = tr.data() + batch[b] * per;
        float* dst = xb.data() + b * per;
        if (o.mirror_augment && mirror.bernoulli(0.5)) {
          for (int r = 0; r < o.input.rows; ++r) {
            std::reverse_copy(src + r * o.input.cols, src + (r + 1) * o.input.cols,
                              dst + r * o.input.cols);
          }
        } else {
          std::copy(src, src + per, dst);
        }
        yb[b] = static_cast<float>(train_labels[batch[b]]);
      }
      return s.net_->train_batch(xb.data(), yb.data(), static_cast<int>(batch.size()), w_pos);
    };
    std::vector<float> yva(validation_labels.begin(), validation_labels.end());
    cb.validation_loss = [&] {
      // Chunks bound the activations' memory; the chunk losses recombine by their weights.
      double loss = 0, weights = 0;
      for (std::size_t first = 0; first < yva.size(); first += kChunk) {
        const int count = static_cast<int>(std::min<std::size_t>(kChunk, yva.size() - first));
        double w = 0;
        for (int i = 0; i < count; ++i) w += yva[first + i] > 0.5f ? w_pos : 1.0;
        loss += w * s.net_->loss(va.data() + first * per, yva.data() + first, count, w_pos);
        weights += w;
      }
      return loss / weights;
    };
    cb.keep_best = [&] { best = s.net_->save(); };
    cb.restore_best = [&] { s.net_->load(best); };
    learn::FitOptions fo;
    fo.epochs = o.epochs;
    fo.patience = o.patience;
    fo.batch_size = o.batch_size;
    fo.seed = root.substream("sonar_scorer/shuffle").next_u64();
    const learn::FitResult r = learn::fit(train_labels.size(), fo, cb, progress);
    sum.epochs_run = static_cast<int>(r.validation_loss.size());
    sum.best_epoch = r.best_epoch;
  }
  const std::vector<double> p = s.score_images(va, validation_labels.size());
  sum.best_validation_loss = weighted_bce(p, validation_labels, w_pos);
  sum.validation_average_precision = metrics::average_precision(p, validation_labels);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

void FrameScorer::save(const std::string& path) const {
  learn::Checkpoint ck;
  auto& m = ck.meta;
  m["format"] = kFormat;
  m["kind"] = scorer_kind_name(kind_);
  m["input.rows"] = std::to_string(input_.rows);
  m["input.cols"] = std::to_string(input_.cols);
  m["arch.channels"] = std::to_string(architecture_.channels);
  m["arch.dilation_rates"] = join_ints(architecture_.dilation_rates);
  m["arch.dense_units"] = std::to_string(architecture_.dense_units);
  m["arch.dropout"] = number_text(architecture_.dropout);
  m["arch.parameters"] = std::to_string(parameter_count());
  m["data.hash"] = data_hash_;
  m["train.epochs_run"] = std::to_string(summary_.epochs_run);
  m["train.best_epoch"] = std::to_string(summary_.best_epoch);
  m["train.best_validation_loss"] = number_text(summary_.best_validation_loss);
  m["train.validation_average_precision"] = number_text(summary_.validation_average_precision);
  m["train.positive_weight"] = number_text(summary_.positive_weight);
  // No train.seconds: the wall-clock time would make the same data and seed give other bytes.
  m["train.train_frames"] = std::to_string(summary_.train_frames);
  m["train.train_positives"] = std::to_string(summary_.train_positives);
  m["train.validation_frames"] = std::to_string(summary_.validation_frames);
  ck.tensors = net_ ? net_->save() : svm_->save(m);
  learn::write_checkpoint(path, ck);
}

FrameScorer FrameScorer::load(const std::string& path) {
  learn::keep_tensor_memory();
  const learn::Checkpoint ck = learn::read_checkpoint(path, kFormat, "sonar frame-scorer");
  FrameScorer s;
  s.source_ = path;
  s.kind_ = parse_scorer_kind(ck.get("kind"), path);
  s.input_.rows = meta_int(ck, "input.rows");
  s.input_.cols = meta_int(ck, "input.cols");
  s.architecture_.channels = meta_int(ck, "arch.channels");
  s.architecture_.dilation_rates = meta_ints(ck, "arch.dilation_rates");
  s.architecture_.dense_units = meta_int(ck, "arch.dense_units");
  s.architecture_.dropout = ck.number("arch.dropout");
  s.data_hash_ = ck.get("data.hash");
  try {
    check_input(s.input_);
    check_architecture(s.architecture_);
  } catch (const std::invalid_argument& e) {
    throw InputError::in_file(path, e.what());
  }
  ScorerTrainSummary& sum = s.summary_;
  sum.epochs_run = static_cast<int>(meta_summary(ck, "train.epochs_run"));
  sum.best_epoch = static_cast<int>(meta_summary(ck, "train.best_epoch"));
  sum.best_validation_loss = meta_summary(ck, "train.best_validation_loss");
  sum.validation_average_precision = meta_summary(ck, "train.validation_average_precision");
  sum.positive_weight = meta_summary(ck, "train.positive_weight");
  sum.seconds = meta_summary(ck, "train.seconds");  // older files only; NaN otherwise
  sum.train_frames = static_cast<std::size_t>(meta_int(ck, "train.train_frames"));
  sum.train_positives = static_cast<std::size_t>(meta_int(ck, "train.train_positives"));
  sum.validation_frames = static_cast<std::size_t>(meta_int(ck, "train.validation_frames"));
  if (is_network(s.kind_)) {
    s.net_ =
        std::make_unique<ScorerNetwork>(s.kind_, s.architecture_, s.input_.rows, s.input_.cols);
    try {
      s.net_->load(ck.tensors);
    } catch (const std::runtime_error& e) {
      throw InputError::in_file(path, "tensors do not fit the " + ck.get("kind") + " network of " +
                                          "input " + std::to_string(s.input_.rows) + " x " +
                                          std::to_string(s.input_.cols) +
                                          " that its header describes: " + e.what());
    }
  } else {
    s.svm_ = std::make_unique<DctSvm>();
    s.svm_->load(ck);
    if (s.svm_->block() > std::min(s.input_.rows, s.input_.cols)) {
      throw InputError::in_file(path, "dct.block=" + std::to_string(s.svm_->block()) +
                                          " exceeds the input " + std::to_string(s.input_.rows) +
                                          " x " + std::to_string(s.input_.cols));
    }
  }
  return s;
}

FrameScorer FrameScorer::load(const std::string& path, ScorerKind expected_kind,
                              const ScorerInput& expected_input) {
  FrameScorer s = load(path);
  if (s.kind_ != expected_kind) {
    throw InputError::in_file(path, "holds a '" + scorer_kind_name(s.kind_) +
                                        "' frame scorer; expected '" +
                                        scorer_kind_name(expected_kind) + "'");
  }
  if (s.input_.rows != expected_input.rows || s.input_.cols != expected_input.cols) {
    throw InputError::in_file(path, "scorer input is " + std::to_string(s.input_.rows) + " x " +
                                        std::to_string(s.input_.cols) +
                                        " (rows x cols); expected " +
                                        std::to_string(expected_input.rows) + " x " +
                                        std::to_string(expected_input.cols));
  }
  return s;
}

}  // namespace sb::est
