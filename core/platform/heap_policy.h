// How a program running flatten jobs should set up glibc's allocator, once, at the start of main.
//
// By default glibc hands freed memory at the top of a heap back to the kernel as soon as more than
// 128 KiB is free there, and it serves each block of 128 KiB to 32 MiB from mmap until a free raises
// that threshold. The flattening frees and allocates its working arrays (factorisations, layouts,
// right-hand sides) at every relaxation, so each relaxation faulted its pages in again, a quarter of a
// job's time. Keeping up to 256 MiB free per heap and a fixed 32 MiB mmap threshold removes that;
// blocks above 32 MiB (the factorisations of large pieces) still go back to the kernel when freed
// (docs/decisions.md, "glibc's heap").
#pragma once

#include <malloc.h>

namespace flatcut {

inline void keep_freed_memory_for_reuse() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
}

// Gives what keep_freed_memory_for_reuse() kept back to the kernel, from every heap: for a program that
// runs for long, between bursts of work (the service calls it when its workers run out of jobs), so
// that its memory follows what it holds rather than its busiest moment.
inline void release_freed_memory() { malloc_trim(0); }

}  // namespace flatcut
