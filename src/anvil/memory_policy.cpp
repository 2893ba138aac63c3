#include "anvil/memory_policy.hpp"

#include <climits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace anvil {

void keep_freed_memory() {
#if defined(__GLIBC__)
  // A fixed threshold also turns off glibc's raising of it; the trim threshold keeps freed
  // memory at the heap's top from being handed back after every free.
  mallopt(M_MMAP_THRESHOLD, INT_MAX);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
#endif
}

}  // namespace anvil
