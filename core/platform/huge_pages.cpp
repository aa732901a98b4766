#include "core/platform/huge_pages.h"

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>

namespace flatcut {

void advise_huge_pages(void* block, std::size_t bytes) {
  constexpr std::uintptr_t huge_page = std::uintptr_t{2} << 20;
  const auto start = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t first = (start + huge_page - 1) & ~(huge_page - 1);
  const std::uintptr_t end = (start + bytes) & ~(huge_page - 1);
  if (first >= end) return;
  madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE);  // advice: a refusal changes nothing
}

void* malloc_in_huge_pages(std::size_t bytes) {
  void* block = std::malloc(bytes);
  if (block != nullptr) advise_huge_pages(block, bytes);
  return block;
}

}  // namespace flatcut
