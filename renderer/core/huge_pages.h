#pragma once
// Memory that is written once in full, megabytes at a time (the film's
// layers), backed by huge pages where the kernel gives them on request
// (Linux's transparent huge pages in "madvise" mode): a handful of page
// faults instead of thousands. Advice only: where the kernel has none, the
// memory is ordinary.
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace glanz {

// How long a block lives. A lasting one (a film layer) is rounded up to huge
// pages only where that wastes little; a transient one (an 8-bit image and
// its PNG scanlines on the way to a file) is from 256 KiB on, whatever the
// unused tail, since it is gone a moment later. On the 4 KiB pages in
// between, each page costs a fault of its own: 2–2.5 ms per MB on a virtual
// machine, against 0.1 ms on huge pages (docs/performance.md).
enum class HugeUse { lasting, transient };

// Asks for huge pages over the whole 2 MB pages inside [data, data + bytes).
void advise_huge_pages(void* data, std::size_t bytes);

// The size to allocate for `bytes` on huge pages, or 0 for an ordinary
// allocation: from a megabyte on, rounded up to whole 2 MB when that adds at
// most a quarter (a smaller block would leave no whole huge page in it).
// A transient block: from 256 KiB on, rounded up to whole 2 MB.
std::size_t huge_page_bytes(std::size_t bytes, HugeUse use = HugeUse::lasting);

// huge_page_bytes(bytes) bytes on a 2 MB boundary, advised; bytes must have
// huge_page_bytes(bytes) > 0. Throws std::bad_alloc. Freed by free_huge
// with the same `bytes`, which keeps the last four blocks freed (of 64 MiB
// at most) for the next allocations of their sizes: a second render finds its pages in place, as
// it would on the C library's heap, instead of faulting in and zeroing new
// ones.
void* allocate_huge(std::size_t bytes, HugeUse use = HugeUse::lasting);
void free_huge(void* p, std::size_t bytes, HugeUse use = HugeUse::lasting) noexcept;
std::size_t huge_blocks_kept();  // for tests

// An allocator for memory that is written in full before anything reads it:
// its default construction does nothing (a serial pass over megabytes that
// a parallel pass would overwrite), and large blocks go on huge pages.
// Valid for implicit-lifetime types (trivial copy constructor and
// destructor): allocated storage holds such objects without a constructor
// call.
template <class T, HugeUse Use = HugeUse::lasting>
struct UninitializedAllocator : std::allocator<T> {
    using value_type = T;
    template <class U>
    struct rebind {
        using other = UninitializedAllocator<U, Use>;
    };
    UninitializedAllocator() = default;
    template <class U>
    UninitializedAllocator(const UninitializedAllocator<U, Use>&) noexcept {}
    T* allocate(std::size_t n) {
        if (n <= std::size_t(-1) / sizeof(T) && huge_page_bytes(n * sizeof(T), Use) > 0)
            return static_cast<T*>(allocate_huge(n * sizeof(T), Use));
        return std::allocator<T>::allocate(n);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (huge_page_bytes(n * sizeof(T), Use) > 0) free_huge(p, n * sizeof(T), Use);
        else std::allocator<T>::deallocate(p, n);
    }
    template <class U>
    void construct(U*) noexcept {}
    template <class U, class... A>
    void construct(U* p, A&&... a) {
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
};
template <class T, class U, HugeUse Use>
bool operator==(const UninitializedAllocator<T, Use>&, const UninitializedAllocator<U, Use>&) noexcept {
    return true;
}

// Bytes for a pass that fills them and drops them.
template <class T>
using TransientBuffer = std::vector<T, UninitializedAllocator<T, HugeUse::transient>>;

}  // namespace glanz
