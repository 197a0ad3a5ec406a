#include "core/runtime/allocator.hpp"

#include <malloc.h>

#include <mutex>

namespace sb {

void keep_large_allocations() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
  });
}

}  // namespace sb
