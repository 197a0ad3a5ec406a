// LibTorch side of the DAE: the module, its loss, Adam and serialisation.
#include "estimators/lidar/dae_network.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/nn/functional/activation.h>
#include <torch/nn/functional/dropout.h>
#include <torch/nn/functional/loss.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/conv.h>
#include <torch/optim/adam.h>
#include <torch/serialize/archive.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/learn/module_io.hpp"
#include "estimators/lidar/dae_onednn.hpp"

namespace sb::est {

namespace {

namespace F = torch::nn::functional;

torch::nn::Conv2d conv3(int in, int out, int stride = 1) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).stride(stride).padding(1));
}

// Encoder stages (conv3-w, conv3-w | pool, conv3-2w, conv3-2w | pool, conv3-2w, conv3-2w) and the
// decoder mirrored (conv3-2w, conv3-2w | up, conv3-2w, conv3-2w | up, conv3-w, conv3-w).
struct DaeModule : torch::nn::Module {
  explicit DaeModule(const DaeArchitecture& a) : arch(a) {
    const int w = a.width, w2 = 2 * a.width;
    const int in_channels = 2 * a.block * a.block;
    const int spec[12][3] = {{in_channels, w, a.stem_stride},
                             {w, w, 1},
                             {w, w2, 1},
                             {w2, w2, 1},
                             {w2, w2, 1},
                             {w2, w2, 1},
                             {w2, w2, 1},
                             {w2, w2, 1},
                             {w2, w2, 1},
                             {w2, w2, 1},
                             {w2, w, 1},
                             {w, w, 1}};
    convs = register_module("convs", torch::nn::ModuleList());
    for (const auto& s : spec) convs->push_back(conv3(s[0], s[1], s[2]));
    if (a.block > 1) {
      head = register_module("head", conv3(w + in_channels, a.block * a.block));
    } else if (a.stem_stride == 1) {
      head = register_module("head", torch::nn::Conv2d(torch::nn::Conv2dOptions(w, 1, 1)));
    } else {
      head = register_module("head", conv3(w + in_channels, 1));
    }
  }

  torch::Tensor layer(torch::Tensor x, std::size_t i) {
    x = convs[i]->as<torch::nn::Conv2d>()->forward(x);
    // In place when nothing records the graph: one feature map less to allocate and fill.
    x = is_training() ? F::relu(x) : x.relu_();
    if (arch.dropout > 0)
      x = F::dropout(x, F::DropoutFuncOptions().p(arch.dropout).training(is_training()));
    return x;
  }

  // The encoder-decoder and the head on `input` (for block > 1, the folded projection: 2 b^2
  // channels at size / b). For block > 1 the result is the head's b^2 logits a block, still
  // folded; otherwise one logit a pixel.
  torch::Tensor forward_folded(const torch::Tensor& input) {
    torch::Tensor x = layer(input, 0);
    x = layer(x, 1);
    const std::vector<int64_t> s1 = x.sizes().vec();
    x = torch::max_pool2d(x, 2);
    x = layer(layer(x, 2), 3);
    const std::vector<int64_t> s2 = x.sizes().vec();
    x = torch::max_pool2d(x, 2);
    x = layer(layer(x, 4), 5);
    x = layer(layer(x, 6), 7);
    x = torch::upsample_nearest2d(x, {s2[2], s2[3]});
    x = layer(layer(x, 8), 9);
    x = torch::upsample_nearest2d(x, {s1[2], s1[3]});
    x = layer(layer(x, 10), 11);
    if (arch.block > 1) return head->forward(torch::cat({x, input}, 1));
    if (arch.stem_stride != 1) {
      x = torch::upsample_nearest2d(x, {input.size(2), input.size(3)});
      x = torch::cat({x, input}, 1);
    }
    return head->forward(x);
  }

  // Logits, one channel, same size as the input.
  torch::Tensor forward(const torch::Tensor& image) {
    if (arch.block == 1) return forward_folded(image);
    const torch::Tensor input =
        torch::pixel_unshuffle(image, arch.block).contiguous(torch::MemoryFormat::ChannelsLast);
    return torch::pixel_shuffle(forward_folded(input), arch.block);
  }

  // ChannelsLast (NHWC) kernels take oneDNN's fast convolution path (DESIGN.md section 3).
  void to_channels_last() {
    for (auto& p : parameters()) {
      if (p.dim() == 4) p.set_data(p.data().contiguous(torch::MemoryFormat::ChannelsLast));
    }
  }

  DaeArchitecture arch;
  torch::nn::ModuleList convs{nullptr};
  torch::nn::Conv2d head{nullptr};
};

torch::Tensor images(const float* data, int n, int channels, int size,
                     const torch::Device& device) {
  // from_blob does not own the memory: clone into a tensor laid out as ChannelsLast.
  return torch::from_blob(const_cast<float*>(data), {n, channels, size, size}, torch::kFloat)
      .to(device)
      .contiguous(torch::MemoryFormat::ChannelsLast);
}

}  // namespace

struct DaeNetwork::Impl {
  std::shared_ptr<DaeModule> module;
  // A bfloat16 copy of the module for inference (set_inference_bfloat16), or null.
  std::shared_ptr<DaeModule> half;
  std::unique_ptr<torch::optim::Adam> adam;
  torch::Device device{torch::kCPU};
  // The oneDNN pass of the folded module for sparse_logits on the CPU, made on first use from
  // the current weights; dropped whenever they or the precision change. Where oneDNN cannot
  // make it (no kernel for the precision on this CPU, say), LibTorch runs the pass instead.
  std::unique_ptr<DaeOnednnPass> pass;
  bool pass_failed = false;
  bool onednn = true;  // use_onednn
  std::mutex pass_mutex;

  void drop_pass() {
    pass.reset();
    pass_failed = false;
  }

  DaeOnednnPass* onednn_pass(int folded_size) {
    const bool bf16 = half != nullptr;
    if (!onednn) return nullptr;
    if (pass && pass->size() == folded_size && pass->bfloat16() == bf16) return pass.get();
    if (pass_failed) return nullptr;
    pass.reset();
    torch::NoGradGuard no_grad;
    const auto weights = [](const torch::nn::Conv2dImpl& c) {
      DaeConv out;
      out.out = static_cast<int>(c.weight.size(0));
      out.in = static_cast<int>(c.weight.size(1));
      const torch::Tensor w = c.weight.detach().to(torch::kCPU, torch::kFloat).contiguous();
      const torch::Tensor b = c.bias.detach().to(torch::kCPU, torch::kFloat).contiguous();
      out.weight.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
      out.bias.assign(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
      return out;
    };
    std::vector<DaeConv> convs;
    for (const auto& c : *module->convs) convs.push_back(weights(*c->as<torch::nn::Conv2d>()));
    try {
      pass = std::make_unique<DaeOnednnPass>(convs, weights(*module->head), folded_size, bf16);
    } catch (const std::runtime_error&) {
      pass_failed = true;
    }
    return pass.get();
  }

  // The same pass through LibTorch, on the same lists of input entries and output places.
  void torch_pass(int folded_size, const std::size_t* in, const float* values, std::size_t n,
                  const std::size_t* out, std::size_t m, float* logits) {
    torch::NoGradGuard no_grad;
    module->eval();
    const int channels = 2 * module->arch.block * module->arch.block;
    // (torch::zeros would ignore the memory format: empty, then zero.)
    torch::Tensor folded = torch::empty({1, channels, folded_size, folded_size},
                                        torch::TensorOptions()
                                            .dtype(torch::kFloat)
                                            .memory_format(torch::MemoryFormat::ChannelsLast));
    folded.zero_();
    float* f = folded.data_ptr<float>();
    for (std::size_t k = 0; k < n; ++k) f[in[k]] = values[k];
    const torch::Tensor o = infer(folded, true).contiguous(torch::MemoryFormat::ChannelsLast);
    const float* l = o.data_ptr<float>();
    for (std::size_t k = 0; k < m; ++k) logits[k] = l[out[k]];
  }

  // Evaluation-mode forward pass of the full module (folded: of an already folded input, up to
  // the head) in the inference precision; float32 logits.
  torch::Tensor infer(const torch::Tensor& x, bool folded) {
    if (!half) return folded ? module->forward_folded(x) : module->forward(x);
    const torch::Tensor in = x.to(torch::kBFloat16);
    return (folded ? half->forward_folded(in) : half->forward(in)).to(torch::kFloat);
  }

  torch::Tensor masked_bce(const float* input, const float* target, const float* weight, int n,
                           int size) {
    const torch::Tensor logits = module->forward(images(input, n, 2, size, device));
    const torch::Tensor t = images(target, n, 1, size, device);
    const torch::Tensor w = images(weight, n, 1, size, device);
    const torch::Tensor per_pixel = F::binary_cross_entropy_with_logits(
        logits, t, F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
    return (per_pixel * w).sum() / w.sum().clamp_min(1.0);
  }
};

DaeNetwork::DaeNetwork(const DaeArchitecture& architecture) : impl_(std::make_unique<Impl>()) {
  impl_->module = std::make_shared<DaeModule>(architecture);
  impl_->module->to_channels_last();
  impl_->module->eval();
}

DaeNetwork::~DaeNetwork() = default;

void DaeNetwork::to_device(learn::Device device) {
  learn::require_device(device);
  if (impl_->adam) throw std::logic_error("DaeNetwork: to_device() before start_training()");
  impl_->device = device == learn::Device::kCuda ? torch::Device(torch::kCUDA) : torch::kCPU;
  impl_->drop_pass();
  impl_->module->to(impl_->device);
  impl_->module->to_channels_last();
  if (impl_->half) set_inference_bfloat16(true);
}

void DaeNetwork::logits(const float* input, int size, float* logits) const {
  torch::NoGradGuard no_grad;
  DaeModule& m = *impl_->module;
  m.eval();
  const int b = m.arch.block;
  const std::size_t pixels = static_cast<std::size_t>(size) * size;
  if (b == 1 || !impl_->device.is_cpu()) {
    const torch::Tensor image = images(input, 1, 2, size, impl_->device);
    const torch::Tensor l = impl_->infer(image, false).to(torch::kCPU);
    const torch::Tensor c = l.contiguous();
    std::copy(c.data_ptr<float>(), c.data_ptr<float>() + pixels, logits);
    return;
  }
  // On the CPU the blocks are folded and unfolded here, straight into and out of the NHWC
  // layout the convolutions use, instead of by pixel_unshuffle, pixel_shuffle and their layout
  // copies: the same numbers (pixel_unshuffle's channel order: plane, block row, block column).
  const int s = size / b, bb = b * b, channels = 2 * bb;
  torch::Tensor folded = torch::empty(
      {1, channels, s, s},
      torch::TensorOptions().dtype(torch::kFloat).memory_format(torch::MemoryFormat::ChannelsLast));
  float* f = folded.data_ptr<float>();
  for (int plane = 0; plane < 2; ++plane) {
    const float* in = input + plane * pixels;
    for (int y = 0; y < size; ++y) {
      float* row = f + static_cast<std::size_t>(y / b) * s * channels + plane * bb + (y % b) * b;
      const float* src = in + static_cast<std::size_t>(y) * size;
      for (int w = 0; w < s; ++w) {
        for (int j = 0; j < b; ++j)
          row[static_cast<std::size_t>(w) * channels + j] = src[w * b + j];
      }
    }
  }
  const torch::Tensor out =
      impl_->infer(folded, true).contiguous(torch::MemoryFormat::ChannelsLast);
  const float* o = out.data_ptr<float>();
  for (int y = 0; y < size; ++y) {
    const float* row = o + static_cast<std::size_t>(y / b) * s * bb + (y % b) * b;
    float* dst = logits + static_cast<std::size_t>(y) * size;
    for (int w = 0; w < s; ++w) {
      for (int j = 0; j < b; ++j) dst[w * b + j] = row[static_cast<std::size_t>(w) * bb + j];
    }
  }
}

void DaeNetwork::sparse_logits(const std::int32_t* pixels, const float* heights, std::size_t n,
                               int size, float* logits) const {
  const int b = impl_->module->arch.block;
  const std::size_t image = static_cast<std::size_t>(size) * size;
  if (b == 1 || !impl_->device.is_cpu()) {
    std::vector<float> input(2 * image, 0.0f), dense(image);
    for (std::size_t k = 0; k < n; ++k) {
      input[static_cast<std::size_t>(pixels[k])] = heights[k];
      input[image + static_cast<std::size_t>(pixels[k])] = 1.0f;
    }
    this->logits(input.data(), size, dense.data());
    for (std::size_t k = 0; k < n; ++k) logits[k] = dense[static_cast<std::size_t>(pixels[k])];
    return;
  }
  // Pixel (y, x) is block (y / b, x / b), channel plane * b^2 + (y % b) * b + x % b of the
  // NHWC input (as in logits()); the zeros are the empty pixels of both planes.
  const int s = size / b, bb = b * b, channels = 2 * bb;
  std::vector<std::size_t> in(2 * n), out(n);
  std::vector<float> values(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const int y = pixels[k] / size, x = pixels[k] % size;
    const std::size_t block = static_cast<std::size_t>(y / b) * s + x / b;
    const int within = (y % b) * b + x % b;
    in[2 * k] = block * channels + within;
    values[2 * k] = heights[k];
    in[2 * k + 1] = block * channels + bb + within;
    values[2 * k + 1] = 1.0f;
    out[k] = block * bb + within;
  }
  // One pass at a time, and the pass made or dropped by one caller only.
  std::lock_guard<std::mutex> lock(impl_->pass_mutex);
  if (DaeOnednnPass* pass = impl_->onednn_pass(s)) {
    pass->run(in.data(), values.data(), 2 * n, out.data(), n, logits);
  } else {
    impl_->torch_pass(s, in.data(), values.data(), 2 * n, out.data(), n, logits);
  }
}

void DaeNetwork::use_onednn(bool on) { impl_->onednn = on; }

void DaeNetwork::predict(const float* input, int size, float* probability) const {
  const std::size_t pixels = static_cast<std::size_t>(size) * size;
  logits(input, size, probability);
  for (std::size_t i = 0; i < pixels; ++i)
    probability[i] = 1.0f / (1.0f + std::exp(-probability[i]));
}

void DaeNetwork::set_inference_bfloat16(bool on) {
  impl_->half.reset();
  impl_->drop_pass();
  if (!on) return;
  // Building a module draws initial weights from torch's default generator; they are replaced
  // at once, so the generator is put back where it was (training stays reproducible).
  // (Not under the generator's mutex: the initialisers take it themselves.)
  at::Generator generator = at::detail::getDefaultCPUGenerator();
  const at::Tensor state = generator.get_state();
  auto half = std::make_shared<DaeModule>(impl_->module->arch);
  generator.set_state(state);
  const auto from = impl_->module->parameters();
  const auto to = half->parameters();
  if (from.size() != to.size()) throw std::logic_error("DaeNetwork: bfloat16 copy differs");
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < from.size(); ++i) {
    to[i].set_data(from[i].detach().to(impl_->device, torch::kBFloat16));
  }
  half->to_channels_last();
  half->eval();
  impl_->half = std::move(half);
}

void DaeNetwork::start_training(double learning_rate) {
  // Keras' L2 adds l2 * sum(w^2) to the loss, so its gradient is 2 * l2 * w: Adam's weight decay.
  std::vector<torch::Tensor> kernels, biases;
  for (const auto& item : impl_->module->named_parameters()) {
    (item.value().dim() == 4 ? kernels : biases).push_back(item.value());
  }
  std::vector<torch::optim::OptimizerParamGroup> groups;
  groups.emplace_back(
      kernels,
      std::make_unique<torch::optim::AdamOptions>(
          torch::optim::AdamOptions(learning_rate).weight_decay(2.0 * impl_->module->arch.l2)));
  groups.emplace_back(biases, std::make_unique<torch::optim::AdamOptions>(learning_rate));
  impl_->adam = std::make_unique<torch::optim::Adam>(std::move(groups),
                                                     torch::optim::AdamOptions(learning_rate));
}

double DaeNetwork::train_batch(const float* input, const float* target, const float* weight, int n,
                               int size) {
  if (!impl_->adam) throw std::logic_error("DaeNetwork: start_training() first");
  impl_->module->train();
  impl_->adam->zero_grad();
  torch::Tensor loss = impl_->masked_bce(input, target, weight, n, size);
  loss.backward();
  impl_->adam->step();
  impl_->drop_pass();
  impl_->module->eval();
  return loss.item<double>();
}

double DaeNetwork::loss(const float* input, const float* target, const float* weight, int n,
                        int size) const {
  torch::NoGradGuard no_grad;
  impl_->module->eval();
  return impl_->masked_bce(input, target, weight, n, size).item<double>();
}

std::string DaeNetwork::save() const {
  if (impl_->device.is_cpu()) return learn::save_module(*impl_->module);
  // Weights files are always CPU tensors, so a file written on a GPU loads anywhere.
  impl_->module->to(torch::kCPU);
  std::string bytes = learn::save_module(*impl_->module);
  impl_->module->to(impl_->device);
  impl_->module->to_channels_last();
  return bytes;
}

void DaeNetwork::load(const std::string& bytes) {
  impl_->drop_pass();
  impl_->module->to(torch::kCPU);
  learn::load_module(*impl_->module, bytes);
  impl_->module->to(impl_->device);
  impl_->module->to_channels_last();
  impl_->module->eval();
  if (impl_->half) set_inference_bfloat16(true);
}

}  // namespace sb::est
