#pragma once
// Process-wide allocator settings for the CLI.

namespace motionsim::cli {

// Keeps freed memory in glibc's heaps for reuse instead of returning it to
// the kernel after every large free. `evaluate` and `search` allocate and
// free per-pair buffers of a few hundred kilobytes on every worker thread;
// with glibc's defaults each of them is a fresh mmap whose pages fault in
// again (a third of a million page faults, about a tenth of evaluate's CPU
// on the 48 BCU takes). Does nothing where the C library is not glibc.
void keep_freed_memory_for_reuse();

}  // namespace motionsim::cli
