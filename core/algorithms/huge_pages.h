// Large arrays in transparent huge pages. A page fault on this VM costs microseconds, and each
// factorisation of a large piece writes hundreds of megabytes of fresh memory: on the 230k-triangle
// hemisphere the job took 363,000 faults in 4 KiB pages, most of them in the factorisations, and
// about a fifth of its time. The kernel gives 2 MiB pages only where asked (Debian's default is
// `madvise`), hence the advice, which CHOLMOD's allocations take.
#pragma once

#include <cstddef>

namespace flatcut {

// Asks for huge pages across the whole 2 MiB pages inside [block, block + bytes), if the block is
// large enough to hold some; before the block is first written, so that its faults come 2 MiB at a
// time. Harmless where the kernel has no huge pages to give.
void advise_huge_pages(void* block, std::size_t bytes);

}  // namespace flatcut
