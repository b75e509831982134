#include "malloc_tuning.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace motionsim::cli {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  // 32 MiB is the largest mmap threshold glibc accepts (half its per-thread
  // heap size); blocks below it come from the heaps. Setting the thresholds
  // explicitly also turns off glibc's dynamic adjustment of them. Freed
  // memory at the top of a heap is kept up to 512 MiB before it is trimmed.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
#endif
}

}  // namespace motionsim::cli
