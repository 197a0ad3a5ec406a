// LibTorch side of the soft-arm networks: the ReLU LSTM and dense classifiers, the load-model
// regressor, their losses, Adam and serialisation.
#include "estimators/softarm/arm_networks.hpp"

#include <torch/csrc/autograd/autograd.h>
#include <torch/csrc/autograd/custom_function.h>
#include <torch/nn/functional/activation.h>
#include <torch/nn/functional/dropout.h>
#include <torch/nn/functional/loss.h>
#include <torch/nn/init.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/linear.h>
#include <torch/optim/adam.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "estimators/learn/module_io.hpp"

namespace sb::est {

namespace {

namespace F = torch::nn::functional;

// Keras' Dense defaults: Glorot-uniform kernel, zero bias.
torch::nn::Linear dense(int in, int out, bool bias = true) {
  torch::nn::Linear layer(torch::nn::LinearOptions(in, out).bias(bias));
  torch::NoGradGuard no_grad;
  torch::nn::init::xavier_uniform_(layer->weight);
  if (bias) layer->bias.zero_();
  return layer;
}

torch::Tensor maybe_dropout(const torch::Tensor& x, double p, bool training) {
  if (p <= 0) return x;
  return F::dropout(x, F::DropoutFuncOptions().p(p).training(training));
}

// Keras' LSTM(activation='relu', recurrent_activation='sigmoid') with one bias per gate. The gate
// blocks of the 4 * units rows are ordered i, f, o (sigmoid) and g (ReLU cell input):
//   z = W x_t + b + U h_{t-1},  c_t = min(f c_{t-1} + i relu(z_g), clip),  h_t = o relu(c_t).
// (c >= 0 always: f, i and relu(z_g) are.) The recursion runs in ReluLstmFunction below: a loop of
// small matrix products with hand-written backpropagation through time. The same step as about 12
// autograd operators per time step took 200 ms per forward and backward pass of 12 sweeps through
// one layer, the loop 17 ms (2 threads). ReluLstmLayer::reference keeps the operator version as
// the check of the loop's gradients (relu_lstm_gradient_difference).

using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Strided = Eigen::Map<RowMajor, 0, Eigen::OuterStride<>>;
using ConstStrided = Eigen::Map<const RowMajor, 0, Eigen::OuterStride<>>;

inline float sigmoid(float z) { return 1.0f / (1.0f + std::exp(-z)); }

struct ReluLstmFunction : torch::autograd::Function<ReluLstmFunction> {
  // xw: [n, steps, 4 units] input part W x_t + b of every step; u: [4 units, units]. Returns the
  // hidden states [n, steps, units].
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& xw_in,
                               const torch::Tensor& u_in, double clip) {
    const torch::Tensor xw = xw_in.contiguous(), u = u_in.contiguous();
    const int64_t n = xw.size(0), steps = xw.size(1), units = u.size(1), g4 = 4 * units;
    torch::Tensor gates = torch::empty({n, steps, g4}, xw.options());  // i, f, o, relu(z_g)
    torch::Tensor cell = torch::empty({n, steps, units}, xw.options());
    torch::Tensor clipped = torch::zeros({n, steps, units}, xw.options());  // 1: c was clipped
    torch::Tensor hs = torch::empty({n, steps, units}, xw.options());
    const Eigen::Map<const RowMajor> U(u.data_ptr<float>(), g4, units);
    RowMajor h_prev = RowMajor::Zero(n, units), c_prev = RowMajor::Zero(n, units), z(n, g4);
    const float cmax = clip > 0 ? static_cast<float>(clip) : std::numeric_limits<float>::max();
    for (int64_t t = 0; t < steps; ++t) {
      const ConstStrided x(xw.data_ptr<float>() + t * g4, n, g4, Eigen::OuterStride<>(steps * g4));
      z.noalias() = h_prev * U.transpose();
      z += x;
      Strided gt(gates.data_ptr<float>() + t * g4, n, g4, Eigen::OuterStride<>(steps * g4));
      Strided ct(cell.data_ptr<float>() + t * units, n, units, Eigen::OuterStride<>(steps * units));
      Strided kt(clipped.data_ptr<float>() + t * units, n, units,
                 Eigen::OuterStride<>(steps * units));
      Strided ht(hs.data_ptr<float>() + t * units, n, units, Eigen::OuterStride<>(steps * units));
      for (int64_t b = 0; b < n; ++b) {
        for (int64_t j = 0; j < units; ++j) {
          const float i = sigmoid(z(b, j)), f = sigmoid(z(b, units + j));
          const float o = sigmoid(z(b, 2 * units + j)), g = std::max(z(b, 3 * units + j), 0.0f);
          gt(b, j) = i;
          gt(b, units + j) = f;
          gt(b, 2 * units + j) = o;
          gt(b, 3 * units + j) = g;
          float c = f * c_prev(b, j) + i * g;
          if (c > cmax) {
            c = cmax;
            kt(b, j) = 1.0f;
          }
          ct(b, j) = c;
          ht(b, j) = o * std::max(c, 0.0f);
        }
      }
      h_prev = ht;
      c_prev = ct;
    }
    ctx->save_for_backward({u, gates, cell, clipped});
    return hs;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &u = saved[0], &gates = saved[1], &cell = saved[2], &clipped = saved[3];
    const torch::Tensor dhs = grads[0].contiguous();
    const int64_t n = gates.size(0), steps = gates.size(1), units = u.size(1), g4 = 4 * units;
    torch::Tensor dxw = torch::empty({n, steps, g4}, gates.options());
    torch::Tensor du = torch::zeros({g4, units}, gates.options());
    const Eigen::Map<const RowMajor> U(u.data_ptr<float>(), g4, units);
    Eigen::Map<RowMajor> dU(du.data_ptr<float>(), g4, units);
    RowMajor dh_next = RowMajor::Zero(n, units), dc_next = RowMajor::Zero(n, units);
    RowMajor h_prev(n, units);
    const float* G = gates.data_ptr<float>();
    const float* C = cell.data_ptr<float>();
    const float* K = clipped.data_ptr<float>();
    const float* DH = dhs.data_ptr<float>();
    for (int64_t t = steps - 1; t >= 0; --t) {
      Strided dz(dxw.data_ptr<float>() + t * g4, n, g4, Eigen::OuterStride<>(steps * g4));
      for (int64_t b = 0; b < n; ++b) {
        const float* gt = G + (b * steps + t) * g4;
        const float* ct = C + (b * steps + t) * units;
        const float* kt = K + (b * steps + t) * units;
        const float* cp = t > 0 ? C + (b * steps + t - 1) * units : nullptr;
        const float* gp = t > 0 ? G + (b * steps + t - 1) * g4 : nullptr;
        for (int64_t j = 0; j < units; ++j) {
          const float i = gt[j], f = gt[units + j], o = gt[2 * units + j], g = gt[3 * units + j];
          const float c = ct[j], c_prev = cp ? cp[j] : 0.0f;
          const float dh = DH[(b * steps + t) * units + j] + dh_next(b, j);
          const float r = std::max(c, 0.0f);
          float dc = (c > 0 ? dh * o : 0.0f) + dc_next(b, j);
          if (kt[j] != 0.0f) dc = 0.0f;  // clamp: no gradient through a clipped cell
          dz(b, j) = dc * g * i * (1 - i);
          dz(b, units + j) = dc * c_prev * f * (1 - f);
          dz(b, 2 * units + j) = dh * r * o * (1 - o);
          dz(b, 3 * units + j) = g > 0 ? dc * i : 0.0f;
          dc_next(b, j) = dc * f;
          h_prev(b, j) = gp ? gp[2 * units + j] * std::max(c_prev, 0.0f) : 0.0f;
        }
      }
      dU.noalias() += dz.transpose() * h_prev;
      dh_next.noalias() = dz * U;
    }
    return {dxw, du, torch::Tensor()};
  }
};

struct ReluLstmLayer : torch::nn::Module {
  ReluLstmLayer(int in, int units_, double clip_, double forget_bias) : units(units_), clip(clip_) {
    kernel = register_module("kernel", dense(in, 4 * units));
    recurrent = register_module("recurrent", dense(units, 4 * units, false));
    torch::NoGradGuard no_grad;
    torch::nn::init::orthogonal_(recurrent->weight);
    kernel->bias.narrow(0, units, units).fill_(forget_bias);
  }

  // x: [n, steps, in] -> hidden states [n, steps, units].
  torch::Tensor forward(const torch::Tensor& x) {
    return ReluLstmFunction::apply(kernel->forward(x), recurrent->weight, clip);
  }

  // The same recursion as autograd operators (the reference for ReluLstmFunction's gradients).
  torch::Tensor reference(const torch::Tensor& x) {
    const int64_t n = x.size(0), steps = x.size(1);
    const torch::Tensor xw = kernel->forward(x);
    const torch::Tensor rt = recurrent->weight.t();
    torch::Tensor h = torch::zeros({n, units}, x.options());
    torch::Tensor c = torch::zeros({n, units}, x.options());
    std::vector<torch::Tensor> hs;
    for (int64_t t = 0; t < steps; ++t) {
      const torch::Tensor z = torch::addmm(xw.select(1, t), h, rt);
      const torch::Tensor s = torch::sigmoid(z.narrow(1, 0, 3 * units));
      const torch::Tensor g = torch::relu(z.narrow(1, 3 * units, units));
      c = torch::addcmul(s.narrow(1, units, units) * c, s.narrow(1, 0, units), g);
      if (clip > 0) c = torch::clamp_max(c, clip);
      h = s.narrow(1, 2 * units, units) * torch::relu(c);
      hs.push_back(h);
    }
    return torch::stack(hs, 1);
  }

  int units;
  double clip;
  torch::nn::Linear kernel{nullptr};
  torch::nn::Linear recurrent{nullptr};
};

struct ClassifierModule : torch::nn::Module {
  ClassifierModule(const ConfigClassifierArchitecture& a, int steps_, int features_, int classes)
      : arch(a), steps(steps_), features(features_) {
    hidden = register_module("hidden", torch::nn::ModuleList());
    int in = 0;
    if (a.kind == ClassifierKind::lstm) {
      in = features;
      for (int i = 0; i < a.lstm_layers; ++i) {
        lstm.push_back(std::make_shared<ReluLstmLayer>(in, a.lstm_units, a.lstm_cell_clip,
                                                       a.lstm_forget_bias));
        hidden->push_back(lstm.back());
        in = a.lstm_units;
      }
    } else {
      in = steps * features;
      for (int units : a.fc_units) {
        hidden->push_back(dense(in, units));
        in = units;
      }
    }
    head = register_module("head", dense(in, classes));
  }

  // Logits [n, classes] of x [n, steps, features].
  torch::Tensor forward(torch::Tensor x) {
    if (arch.kind == ClassifierKind::lstm) {
      for (const auto& layer : lstm) x = layer->forward(x);
      x = x.select(1, x.size(1) - 1);  // the last step's hidden state
    } else {
      x = x.reshape({x.size(0), steps * features});
      for (const auto& m : *hidden) {
        x = maybe_dropout(torch::relu(m->as<torch::nn::Linear>()->forward(x)), arch.fc_dropout,
                          is_training());
      }
    }
    return head->forward(x);
  }

  ConfigClassifierArchitecture arch;
  int steps;
  int features;
  std::vector<std::shared_ptr<ReluLstmLayer>> lstm;
  torch::nn::ModuleList hidden{nullptr};
  torch::nn::Linear head{nullptr};
};

struct RegressorModule : torch::nn::Module {
  RegressorModule(const LoadModelArchitecture& a, int inputs) : arch(a) {
    hidden = register_module("hidden", torch::nn::ModuleList());
    int in = inputs;
    for (int units : a.hidden) {
      hidden->push_back(dense(in, units));
      in = units;
    }
    head = register_module("head", dense(in, 1));
  }

  // Outputs [n] of x [n, inputs].
  torch::Tensor forward(torch::Tensor x) {
    for (const auto& m : *hidden) {
      x = maybe_dropout(torch::relu(m->as<torch::nn::Linear>()->forward(x)), arch.dropout,
                        is_training());
    }
    return head->forward(x).reshape({x.size(0)});
  }

  LoadModelArchitecture arch;
  torch::nn::ModuleList hidden{nullptr};
  torch::nn::Linear head{nullptr};
};

// from_blob does not own (or copy) the memory; the tensors live only within one call.
torch::Tensor floats(const float* data, std::vector<int64_t> shape) {
  return torch::from_blob(const_cast<float*>(data), shape, torch::kFloat);
}

std::size_t count_parameters(const torch::nn::Module& m) {
  std::size_t n = 0;
  for (const auto& p : m.parameters()) {
    if (p.requires_grad()) n += static_cast<std::size_t>(p.numel());
  }
  return n;
}

}  // namespace

// --- classifier ----------------------------------------------------------------------------------

struct SweepClassifierNet::Impl {
  std::shared_ptr<ClassifierModule> module;
  std::unique_ptr<torch::optim::Adam> adam;
  int steps = 0, features = 0, classes = 0;

  torch::Tensor cross_entropy(const float* input, const std::int64_t* labels, int n) {
    const torch::Tensor logits = module->forward(floats(input, {n, steps, features}));
    const torch::Tensor y = torch::from_blob(const_cast<std::int64_t*>(labels), {n}, torch::kLong);
    return F::cross_entropy(logits, y);
  }
};

namespace {

// The modules stay in evaluation mode but inside train_batch(), so the const members only check
// it: they may run on several threads at once, and eval() would write every submodule's flag.
void check_evaluating(const torch::nn::Module& m) {
  if (m.is_training()) throw std::logic_error("arm network: used while in training mode");
}

}  // namespace

SweepClassifierNet::SweepClassifierNet(const ConfigClassifierArchitecture& a, int steps,
                                       int features, int classes)
    : impl_(std::make_unique<Impl>()) {
  impl_->module = std::make_shared<ClassifierModule>(a, steps, features, classes);
  impl_->module->eval();
  impl_->steps = steps;
  impl_->features = features;
  impl_->classes = classes;
}

SweepClassifierNet::~SweepClassifierNet() = default;

void SweepClassifierNet::probabilities(const float* input, int n, float* out) const {
  torch::NoGradGuard no_grad;
  check_evaluating(*impl_->module);
  const torch::Tensor p =
      torch::softmax(impl_->module->forward(floats(input, {n, impl_->steps, impl_->features})), 1)
          .contiguous();
  std::copy(p.data_ptr<float>(), p.data_ptr<float>() + static_cast<std::size_t>(n) * impl_->classes,
            out);
}

void SweepClassifierNet::start_training(double learning_rate) {
  impl_->adam = std::make_unique<torch::optim::Adam>(impl_->module->parameters(),
                                                     torch::optim::AdamOptions(learning_rate));
}

double SweepClassifierNet::train_batch(const float* input, const std::int64_t* labels, int n) {
  if (!impl_->adam) throw std::logic_error("SweepClassifierNet: start_training() first");
  impl_->module->train();
  impl_->adam->zero_grad();
  torch::Tensor loss = impl_->cross_entropy(input, labels, n);
  loss.backward();
  impl_->adam->step();
  impl_->module->eval();
  return loss.item<double>();
}

double SweepClassifierNet::loss(const float* input, const std::int64_t* labels, int n) const {
  torch::NoGradGuard no_grad;
  check_evaluating(*impl_->module);
  return impl_->cross_entropy(input, labels, n).item<double>();
}

std::size_t SweepClassifierNet::parameter_count() const { return count_parameters(*impl_->module); }
std::string SweepClassifierNet::save() const { return learn::save_module(*impl_->module); }
void SweepClassifierNet::load(const std::string& bytes) {
  learn::load_module(*impl_->module, bytes);
  impl_->module->eval();
}

// --- load-model regressor ------------------------------------------------------------------------

struct LoadRegressorNet::Impl {
  std::shared_ptr<RegressorModule> module;
  std::unique_ptr<torch::optim::Adam> adam;
  int inputs = 0;

  torch::Tensor mse(const float* input, const float* target, int n) {
    return F::mse_loss(module->forward(floats(input, {n, inputs})), floats(target, {n}));
  }
};

LoadRegressorNet::LoadRegressorNet(const LoadModelArchitecture& a, int inputs)
    : impl_(std::make_unique<Impl>()) {
  impl_->module = std::make_shared<RegressorModule>(a, inputs);
  impl_->module->eval();
  impl_->inputs = inputs;
}

LoadRegressorNet::~LoadRegressorNet() = default;

void LoadRegressorNet::predict(const float* input, int n, float* out) const {
  torch::NoGradGuard no_grad;
  check_evaluating(*impl_->module);
  const torch::Tensor y = impl_->module->forward(floats(input, {n, impl_->inputs})).contiguous();
  std::copy(y.data_ptr<float>(), y.data_ptr<float>() + n, out);
}

void LoadRegressorNet::start_training(double learning_rate) {
  impl_->adam = std::make_unique<torch::optim::Adam>(impl_->module->parameters(),
                                                     torch::optim::AdamOptions(learning_rate));
}

double LoadRegressorNet::train_batch(const float* input, const float* target, int n) {
  if (!impl_->adam) throw std::logic_error("LoadRegressorNet: start_training() first");
  impl_->module->train();
  impl_->adam->zero_grad();
  torch::Tensor loss = impl_->mse(input, target, n);
  loss.backward();
  impl_->adam->step();
  impl_->module->eval();
  return loss.item<double>();
}

double LoadRegressorNet::loss(const float* input, const float* target, int n) const {
  torch::NoGradGuard no_grad;
  check_evaluating(*impl_->module);
  return impl_->mse(input, target, n).item<double>();
}

// --- check of the fused LSTM ---------------------------------------------------------------------

double relu_lstm_gradient_difference(int batch, int steps, int inputs, int units, double cell_clip,
                                     std::uint64_t seed) {
  torch::manual_seed(seed);
  ReluLstmLayer layer(inputs, units, cell_clip, 1.0);
  const torch::Tensor x = torch::rand({batch, steps, inputs}).set_requires_grad(true);
  const torch::Tensor weight = torch::randn({batch, steps, units});
  std::vector<torch::Tensor> leaves = {x, layer.kernel->weight, layer.kernel->bias,
                                       layer.recurrent->weight};
  const auto gradients = [&](const torch::Tensor& out) {
    std::vector<torch::Tensor> g = torch::autograd::grad({(out * weight).sum()}, leaves);
    g.push_back(out.detach());
    return g;
  };
  const std::vector<torch::Tensor> fused = gradients(layer.forward(x));
  const std::vector<torch::Tensor> reference = gradients(layer.reference(x));
  double worst = 0.0;
  for (std::size_t i = 0; i < fused.size(); ++i) {
    const double scale = std::max(1e-3, reference[i].abs().max().item<double>());
    worst = std::max(worst, (fused[i] - reference[i]).abs().max().item<double>() / scale);
  }
  return worst;
}

std::size_t LoadRegressorNet::parameter_count() const { return count_parameters(*impl_->module); }
std::string LoadRegressorNet::save() const { return learn::save_module(*impl_->module); }
void LoadRegressorNet::load(const std::string& bytes) {
  learn::load_module(*impl_->module, bytes);
  impl_->module->eval();
}

}  // namespace sb::est
