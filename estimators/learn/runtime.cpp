#include "estimators/learn/runtime.hpp"

#include <ATen/Context.h>
#include <ATen/Parallel.h>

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

}  // namespace sb::learn
