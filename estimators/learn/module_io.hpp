// A LibTorch module's weights as bytes (LibTorch's archive format), for the weights files of
// estimators/learn/checkpoint.hpp. Only files that already include torch call these; the header
// itself does not include torch.
#pragma once

#include <string>

namespace torch::nn {
class Module;
}

namespace sb::learn {

// The module's parameters and buffers as archive bytes.
std::string save_module(const torch::nn::Module& module);

// Loads archive bytes written by save_module into `module`, which must have the architecture
// they were saved from. Throws std::runtime_error naming the first parameter whose shape differs
// (Module::load alone would take tensors of any shape) or LibTorch's message for unreadable bytes.
void load_module(torch::nn::Module& module, const std::string& bytes);

}  // namespace sb::learn
