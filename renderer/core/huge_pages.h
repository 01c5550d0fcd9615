#pragma once
// Memory that is written once in full, megabytes at a time (the film's
// layers), backed by huge pages where the kernel gives them on request
// (Linux's transparent huge pages in "madvise" mode): a handful of page
// faults instead of thousands. Advice only: where the kernel has none, the
// memory is ordinary.
#include <cstddef>

namespace glanz {

// Asks for huge pages over the whole 2 MB pages inside [data, data + bytes).
void advise_huge_pages(void* data, std::size_t bytes);

// The size to allocate for `bytes` on huge pages, or 0 for an ordinary
// allocation: from a megabyte on, rounded up to whole 2 MB when that adds at
// most a quarter (a smaller block would leave no whole huge page in it).
std::size_t huge_page_bytes(std::size_t bytes);

// huge_page_bytes(bytes) bytes on a 2 MB boundary, advised; bytes must have
// huge_page_bytes(bytes) > 0. Throws std::bad_alloc. Freed by free_huge
// with the same `bytes`, which keeps the last four blocks freed (of 64 MiB
// at most) for the next allocations of their sizes: a second render finds its pages in place, as
// it would on the C library's heap, instead of faulting in and zeroing new
// ones.
void* allocate_huge(std::size_t bytes);
void free_huge(void* p, std::size_t bytes) noexcept;
std::size_t huge_blocks_kept();  // for tests

}  // namespace glanz
