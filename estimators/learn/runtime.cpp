#include "estimators/learn/runtime.hpp"

#include <ATen/Context.h>
#include <ATen/Parallel.h>
#include <torch/cuda.h>

#include <mutex>
#include <stdexcept>
#include <string>

#include "core/runtime/allocator.hpp"

namespace sb::learn {

namespace {
std::mutex g_interop_mutex;
int g_interop_threads = 0;  // 0 until the first set_threads call
}  // namespace

void keep_tensor_memory() { keep_large_allocations(); }

bool set_threads(int intra_op_threads, int inter_op_threads) {
  keep_tensor_memory();
  if (intra_op_threads < 1 || inter_op_threads < 1) {
    throw std::invalid_argument("torch threads: intra-op " + std::to_string(intra_op_threads) +
                                " and inter-op " + std::to_string(inter_op_threads) +
                                " must be >= 1");
  }
  at::set_num_threads(intra_op_threads);
  std::lock_guard<std::mutex> lock(g_interop_mutex);
  if (g_interop_threads == 0) {
    try {
      at::set_num_interop_threads(inter_op_threads);
      g_interop_threads = inter_op_threads;
    } catch (const std::exception&) {
      // Torch already started its inter-op pool (some other code ran parallel work first).
      g_interop_threads = at::get_num_interop_threads();
    }
  }
  return g_interop_threads == inter_op_threads && at::get_num_threads() == intra_op_threads;
}

int intra_op_threads() { return at::get_num_threads(); }

void seed_torch(std::uint64_t seed) { at::manual_seed(seed); }

Device parse_device(const std::string& name) {
  if (name == "cpu") return Device::kCpu;
  if (name == "cuda") return Device::kCuda;
  throw std::invalid_argument("unknown device '" + name + "': expected cpu or cuda");
}

const char* device_name(Device device) { return device == Device::kCuda ? "cuda" : "cpu"; }

bool cuda_available() { return torch::cuda::is_available(); }

void require_device(Device device) {
  if (device == Device::kCpu) return;
  if (!at::hasCUDA()) {
    throw std::runtime_error(
        "device cuda: this LibTorch build has no CUDA support (use cpu, or build against a CUDA "
        "build of LibTorch)");
  }
  if (!torch::cuda::is_available()) {
    throw std::runtime_error("device cuda: LibTorch has CUDA but sees no GPU");
  }
}

}  // namespace sb::learn
