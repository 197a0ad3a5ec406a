// Process-wide LibTorch settings: thread counts and the seed of torch's own generator.
//
// LibTorch keeps both as global state; these are the only places statebench touches it, so a run
// that sets them once (the CLI, a test, a benchmark) is reproducible.
#pragma once

#include <cstdint>
#include <string>

namespace sb::learn {

// Where a network trains and infers. CPU is the default everywhere; CUDA needs a CUDA build of
// LibTorch and a GPU it can see (the Debian package is CPU-only).
enum class Device { kCpu, kCuda };

// "cpu" or "cuda"; throws std::invalid_argument naming both for anything else.
Device parse_device(const std::string& name);
const char* device_name(Device device);

// Whether this LibTorch build has CUDA and sees at least one GPU.
bool cuda_available();

// Throws std::runtime_error saying why when `device` cannot be used here (cuda without a CUDA
// build of LibTorch or without a GPU).
void require_device(Device device);

// Sets the intra-op thread count (threads one operator such as a convolution uses; >= 1) and, on
// the first call of the process only, the inter-op count (parallel operators; >= 1). LibTorch
// allows the inter-op count to be set once and before any parallel work: later calls keep the first
// value and return false when they asked for another one. Returns true when both counts are as
// asked.
bool set_threads(int intra_op_threads, int inter_op_threads = 1);

// Intra-op thread count in effect.
int intra_op_threads();

// Seeds torch's default CPU generator (weight initialisation, dropout).
void seed_torch(std::uint64_t seed);

// Keeps freed tensor buffers in the heap for reuse (sb::keep_large_allocations): without it a
// 600 x 600 forward pass of the light DAE took 70 ms instead of 14 ms. Called by set_threads and
// by every DaeFilter.
void keep_tensor_memory();

}  // namespace sb::learn
