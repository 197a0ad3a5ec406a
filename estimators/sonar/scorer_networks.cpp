// LibTorch side of the sonar frame scorers: the atrous, two-layer and three-layer networks, their
// weighted binary cross-entropy, Adam and serialisation.
#include "estimators/sonar/scorer_networks.hpp"

#include <torch/nn/functional/activation.h>
#include <torch/nn/functional/dropout.h>
#include <torch/nn/functional/loss.h>
#include <torch/nn/functional/pooling.h>
#include <torch/nn/init.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/modules/linear.h>
#include <torch/optim/adam.h>
#include <torch/serialize/archive.h>

#include <sstream>
#include <stdexcept>
#include <vector>

#include "estimators/learn/module_io.hpp"

namespace sb::est {

namespace {

namespace F = torch::nn::functional;

// He-uniform kernel (variance 2 / fan_in), zero bias; padding dilation * (kernel / 2) keeps the
// image size. Torch's default kernel variance, 1 / (3 fan_in), shrinks the signal by about 2.4 per
// ReLU layer: after four layers the dense head saw almost no difference between frames and the
// atrous net sat at chance for many epochs (on the synthetic task of sonar_scorer_test).
torch::nn::Conv2d conv(int in, int out, int kernel, int dilation = 1) {
  torch::nn::Conv2d layer(torch::nn::Conv2dOptions(in, out, kernel)
                              .padding(dilation * (kernel / 2))
                              .dilation(dilation));
  torch::NoGradGuard no_grad;
  torch::nn::init::kaiming_uniform_(layer->weight, 0.0, torch::kFanIn, torch::kReLU);
  layer->bias.zero_();
  return layer;
}

// Glorot-uniform kernel, zero bias (Keras' Dense defaults, as the seed's networks used).
torch::nn::Linear dense(int in, int out) {
  torch::nn::Linear layer(torch::nn::LinearOptions(in, out));
  torch::NoGradGuard no_grad;
  torch::nn::init::xavier_uniform_(layer->weight);
  layer->bias.zero_();
  return layer;
}

// One module for the three networks (frame_scorer.hpp has the layer lists).
struct ScorerModule : torch::nn::Module {
  ScorerModule(ScorerKind k, const ScorerArchitecture& a, int rows, int cols) : kind(k), arch(a) {
    const int c = a.channels, c2 = 2 * a.channels;
    convs = register_module("convs", torch::nn::ModuleList());
    int features = 0;
    if (kind == ScorerKind::kAtrous) {
      convs->push_back(conv(1, c, 3));
      for (int rate : a.dilation_rates) convs->push_back(conv(c, c, 3, rate));
      pools = {2};
      features = 2 * c;
    } else if (kind == ScorerKind::kCnn2) {
      convs->push_back(conv(1, c, 5));
      convs->push_back(conv(c, c2, 5));
      pools = {4, 4};
      features = c2 * (rows / 16) * (cols / 16);
    } else if (kind == ScorerKind::kCnn3) {
      convs->push_back(conv(1, c, 5));
      convs->push_back(conv(c, c2, 5));
      convs->push_back(conv(c2, c2, 3));
      pools = {2, 2, 4};
      features = c2 * (rows / 16) * (cols / 16);
    } else {
      throw std::invalid_argument("ScorerNetwork: dct-svm is not a network");
    }
    hidden = register_module("hidden", dense(features, a.dense_units));
    head = register_module("head", dense(a.dense_units, 1));
  }

  // Logits [n] of x [n, 1, rows, cols].
  torch::Tensor forward(torch::Tensor x) {
    for (std::size_t i = 0; i < convs->size(); ++i) {
      x = torch::relu(convs[i]->as<torch::nn::Conv2d>()->forward(x));
      // A one-channel input is NCHW and NHWC at once and the first convolution answers in NCHW:
      // later layers on NCHW took about twice as long (fast oneDNN path needs NHWC throughout).
      if (i == 0) x = x.contiguous(torch::MemoryFormat::ChannelsLast);
      if (i < pools.size()) x = torch::max_pool2d(x, pools[i]);
    }
    if (kind == ScorerKind::kAtrous) {
      x = x.contiguous();  // NCHW: reductions over H and W of an NHWC tensor were far slower
      x = torch::cat({x.mean({2, 3}), x.amax({2, 3})}, 1);
    } else {
      // Flatten in NCHW order whatever the memory format, so the weights do not depend on it.
      x = x.contiguous().reshape({x.size(0), -1});
    }
    x = torch::relu(hidden->forward(x));
    if (arch.dropout > 0) {
      x = F::dropout(x, F::DropoutFuncOptions().p(arch.dropout).training(is_training()));
    }
    return head->forward(x).reshape({x.size(0)});
  }

  // ChannelsLast (NHWC) kernels take oneDNN's fast convolution path (DESIGN.md section 3).
  void to_channels_last() {
    for (auto& p : parameters()) {
      if (p.dim() == 4) p.set_data(p.data().contiguous(torch::MemoryFormat::ChannelsLast));
    }
  }

  ScorerKind kind;
  ScorerArchitecture arch;
  std::vector<int64_t> pools;
  torch::nn::ModuleList convs{nullptr};
  torch::nn::Linear hidden{nullptr};
  torch::nn::Linear head{nullptr};
};

}  // namespace

struct ScorerNetwork::Impl {
  std::shared_ptr<ScorerModule> module;
  std::unique_ptr<torch::optim::Adam> adam;
  int rows = 0, cols = 0;

  torch::Tensor frames(const float* data, int n) const {
    // from_blob does not own the memory; with one channel NCHW and NHWC hold the same bytes.
    return torch::from_blob(const_cast<float*>(data), {n, 1, rows, cols}, torch::kFloat)
        .contiguous(torch::MemoryFormat::ChannelsLast);
  }

  torch::Tensor weighted_bce(const float* input, const float* target, int n,
                             double positive_weight) const {
    const torch::Tensor z = module->forward(frames(input, n));
    const torch::Tensor t = torch::from_blob(const_cast<float*>(target), {n}, torch::kFloat);
    const torch::Tensor per_frame = F::binary_cross_entropy_with_logits(
        z, t, F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
    // Weight 1 for negatives, positive_weight for positives; normalised by the total weight.
    const torch::Tensor w = 1.0 + (positive_weight - 1.0) * t;
    return (per_frame * w).sum() / w.sum();
  }
};

ScorerNetwork::ScorerNetwork(ScorerKind kind, const ScorerArchitecture& architecture, int rows,
                             int cols)
    : impl_(std::make_unique<Impl>()) {
  impl_->rows = rows;
  impl_->cols = cols;
  impl_->module = std::make_shared<ScorerModule>(kind, architecture, rows, cols);
  impl_->module->to_channels_last();
  impl_->module->eval();
}

ScorerNetwork::~ScorerNetwork() = default;

void ScorerNetwork::logits(const float* input, int n, float* out) const {
  torch::NoGradGuard no_grad;
  impl_->module->eval();
  const torch::Tensor z = impl_->module->forward(impl_->frames(input, n)).contiguous();
  std::copy(z.data_ptr<float>(), z.data_ptr<float>() + n, out);
}

void ScorerNetwork::start_training(double learning_rate, double weight_decay) {
  std::vector<torch::Tensor> kernels, biases;
  for (const auto& p : impl_->module->parameters()) (p.dim() > 1 ? kernels : biases).push_back(p);
  std::vector<torch::optim::OptimizerParamGroup> groups;
  groups.emplace_back(kernels,
                      std::make_unique<torch::optim::AdamOptions>(
                          torch::optim::AdamOptions(learning_rate).weight_decay(weight_decay)));
  groups.emplace_back(biases, std::make_unique<torch::optim::AdamOptions>(learning_rate));
  impl_->adam = std::make_unique<torch::optim::Adam>(std::move(groups),
                                                     torch::optim::AdamOptions(learning_rate));
}

double ScorerNetwork::train_batch(const float* input, const float* target, int n,
                                  double positive_weight) {
  if (!impl_->adam) throw std::logic_error("ScorerNetwork: start_training() first");
  impl_->module->train();
  impl_->adam->zero_grad();
  torch::Tensor loss = impl_->weighted_bce(input, target, n, positive_weight);
  loss.backward();
  impl_->adam->step();
  impl_->module->eval();
  return loss.item<double>();
}

double ScorerNetwork::loss(const float* input, const float* target, int n,
                           double positive_weight) const {
  torch::NoGradGuard no_grad;
  impl_->module->eval();
  return impl_->weighted_bce(input, target, n, positive_weight).item<double>();
}

std::int64_t ScorerNetwork::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->module->parameters()) {
    if (p.requires_grad()) n += p.numel();
  }
  return n;
}

std::string ScorerNetwork::save() const { return learn::save_module(*impl_->module); }

void ScorerNetwork::load(const std::string& bytes) {
  learn::load_module(*impl_->module, bytes);
  impl_->module->to_channels_last();
  impl_->module->eval();
}

}  // namespace sb::est
