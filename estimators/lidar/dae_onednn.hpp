// The folded DAE's forward pass at inference on the CPU, run straight on oneDNN primitives
// (internal to estimators/lidar; oneDNN stays in dae_onednn.cpp). LibTorch runs the same
// convolutions through oneDNN, but a call at a time: each convolution then a separate ReLU, the
// weights reordered on every call, a new tensor for every layer, the joins and the precision
// changes as passes of their own. Here the primitives and their reordered weights are made once,
// ReLU runs inside each convolution, the activations live in buffers kept between passes, and
// the input is written and cleared at its occupied entries only. The numbers are those of
// DaeModule::forward_folded in evaluation mode (tests/estimators/dae_filter_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace sb::est {

// One 3x3 convolution (padding 1, stride 1): weights out x in x 3 x 3 (OIHW), one bias an
// output channel.
struct DaeConv {
  int in = 0, out = 0;
  std::vector<float> weight, bias;
};

class DaeOnednnPass {
 public:
  // convs: the encoder-decoder's 12 convolutions (each followed by ReLU), head: the last one
  // over the decoder output joined with the input (no ReLU); `size` the folded image's side.
  // In bfloat16 the weights, biases and activations are rounded to bfloat16 as LibTorch's
  // bfloat16 copy of the module does. Throws std::invalid_argument for shapes that do not chain.
  DaeOnednnPass(const std::vector<DaeConv>& convs, const DaeConv& head, int size, bool bfloat16);
  ~DaeOnednnPass();
  DaeOnednnPass(const DaeOnednnPass&) = delete;
  DaeOnednnPass& operator=(const DaeOnednnPass&) = delete;

  int size() const;
  bool bfloat16() const;

  // One pass on the NHWC input that holds values[k] at offsets[k] (pixel * channels + channel)
  // and 0 everywhere else; out[k] = the head's output at out_offsets[k] (pixel * head channels
  // + channel), as float. Not concurrent: the pass keeps its buffers between calls, so the
  // caller serialises them (DaeNetwork does).
  void run(const std::size_t* offsets, const float* values, std::size_t n,
           const std::size_t* out_offsets, std::size_t m, float* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sb::est
