#pragma once
// Memory that is written once in full, megabytes at a time (the film's
// layers, an image on its way to a file), and kept when freed for the next
// allocation of its size: a program that renders again (a sweep, the rounds
// of a target error, the benchmark, the Python module) finds the pages
// already faulted in, as it would on the C library's heap, instead of
// faulting in and zeroing new ones.
//
// Ordinary pages, not huge ones: the kernel zeroes a huge page in full at
// its first touch, however little of it is written, and on a virtual
// machine that hands free memory back to its host a huge page is often a
// fresh one from the host. A render that starts after a pause paid for that
// (docs/performance.md, "Huge pages dropped").
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace glanz {

// The size class that a block of `bytes` is kept under, or 0 for an
// ordinary allocation: from 256 KiB on, rounded up to whole MiB, so that the
// buffers of one image size (its 8-bit image, PNG scanlines and compressed
// stream) share a class. The rounding costs address space only: pages that
// are never written are never faulted in.
std::size_t reused_block_bytes(std::size_t bytes);

// reused_block_bytes(bytes) bytes; bytes must have reused_block_bytes(bytes)
// > 0. Throws std::bad_alloc. Freed by free_block with the same `bytes`,
// which keeps the last four blocks freed (of 64 MiB at most) for the next
// allocations of their class.
void* allocate_block(std::size_t bytes);
void free_block(void* p, std::size_t bytes) noexcept;
std::size_t blocks_kept();  // for tests

// An allocator for memory that is written in full before anything reads it:
// its default construction does nothing (a serial pass over megabytes that
// a parallel pass would overwrite), and large blocks are reused. Valid for
// implicit-lifetime types (trivial copy constructor and destructor):
// allocated storage holds such objects without a constructor call.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
    using value_type = T;
    template <class U>
    struct rebind {
        using other = UninitializedAllocator<U>;
    };
    UninitializedAllocator() = default;
    template <class U>
    UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        if (n <= std::size_t(-1) / sizeof(T) && reused_block_bytes(n * sizeof(T)) > 0)
            return static_cast<T*>(allocate_block(n * sizeof(T)));
        return std::allocator<T>::allocate(n);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (reused_block_bytes(n * sizeof(T)) > 0) free_block(p, n * sizeof(T));
        else std::allocator<T>::deallocate(p, n);
    }
    template <class U>
    void construct(U*) noexcept {}
    template <class U, class... A>
    void construct(U* p, A&&... a) {
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
};
template <class T, class U>
bool operator==(const UninitializedAllocator<T>&, const UninitializedAllocator<U>&) noexcept {
    return true;
}

// Bytes for a pass that fills them and drops them.
template <class T>
using TransientBuffer = std::vector<T, UninitializedAllocator<T>>;

}  // namespace glanz
