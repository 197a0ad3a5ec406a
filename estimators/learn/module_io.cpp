#include "estimators/learn/module_io.hpp"

#include <torch/nn/module.h>
#include <torch/serialize/archive.h>

#include <sstream>
#include <stdexcept>
#include <vector>

namespace sb::learn {

std::string save_module(const torch::nn::Module& module) {
  torch::serialize::OutputArchive archive;
  module.save(archive);
  std::ostringstream out;
  archive.save_to(out);
  return out.str();
}

void load_module(torch::nn::Module& module, const std::string& bytes) {
  std::vector<std::vector<int64_t>> shapes;
  for (const auto& p : module.parameters()) shapes.push_back(p.sizes().vec());
  try {
    torch::serialize::InputArchive archive;
    std::istringstream in(bytes);
    archive.load_from(in);
    module.load(archive);
  } catch (const c10::Error& e) {
    throw std::runtime_error(e.what_without_backtrace());
  }
  const auto params = module.parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (params[i].sizes().vec() != shapes[i]) {
      throw std::runtime_error("parameter " + std::to_string(i) + " has shape " +
                               c10::str(params[i].sizes()) + ", the architecture needs " +
                               c10::str(c10::IntArrayRef(shapes[i])));
    }
  }
}

}  // namespace sb::learn
