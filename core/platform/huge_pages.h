// Large arrays in transparent huge pages. A page fault on a virtual machine costs microseconds, and
// each factorisation of a large piece writes hundreds of megabytes of fresh memory, so faults in 4 KiB
// pages were a fifth of a large job (docs/decisions.md, "huge pages"). The kernel gives 2 MiB pages only where asked (Debian's default is
// `madvise`), hence the advice, which CHOLMOD's allocations and the flattening's large arrays take.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace flatcut {

// Asks for huge pages across the whole 2 MiB pages inside [block, block + bytes), if the block is
// large enough to hold some; before the block is first written, so that its faults come 2 MiB at a
// time. Harmless where the kernel has no huge pages to give.
void advise_huge_pages(void* block, std::size_t bytes);

// std::malloc's block with advise_huge_pages() on it; nullptr as std::malloc gives it.
void* malloc_in_huge_pages(std::size_t bytes);

// An allocator whose blocks take advise_huge_pages(), for the large working arrays the flattening
// writes right after allocating them (a sparse system's springs, entries and assembled columns),
// which otherwise took most of a large job's page faults.
template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    void* block = malloc_in_huge_pages(n * sizeof(T));
    if (block == nullptr) throw std::bad_alloc();
    return static_cast<T*>(block);
  }
  void deallocate(T* block, std::size_t) noexcept { std::free(block); }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

template <typename T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace flatcut
