#include "core/huge_pages.h"

#include <cstdint>
#include <iterator>
#include <mutex>
#include <new>
#include <sys/mman.h>
#include <utility>
#include <vector>

namespace glanz {

namespace {

constexpr std::size_t huge = std::size_t(2) << 20;

// Freed blocks kept for the next allocation of their size: a program that
// renders again (a sweep, the rounds of a target error, the benchmark) gets
// pages that are already there, as the C library's heap would give it,
// instead of new huge pages to fault in and zero. Two films' colour and
// display layers at most, and none larger than 64 MiB.
struct Kept {
    std::mutex mutex;
    std::vector<std::pair<std::size_t, void*>> blocks;
    static constexpr std::size_t most = 4;
    // A larger block goes back at once: at most 4 × 64 MiB stay (a 1080p
    // colour layer is 25 MB, a 4K one 100 MB).
    static constexpr std::size_t largest = std::size_t(64) << 20;
    Kept() { blocks.reserve(most + 1); }  // free_huge never allocates
};

// Never destroyed: a film may be freed after static destructors ran (the
// Python module's, at exit); the blocks go with the process.
Kept& kept() {
    static Kept* k = new Kept;
    return *k;
}

}  // namespace

std::size_t huge_blocks_kept() {
    Kept& k = kept();
    const std::lock_guard lock(k.mutex);
    return k.blocks.size();
}

void advise_huge_pages(void* data, std::size_t bytes) {
    const auto begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~std::uintptr_t(huge - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~std::uintptr_t(huge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
}

std::size_t huge_page_bytes(std::size_t bytes, HugeUse use) {
    const std::size_t least = use == HugeUse::transient ? std::size_t(256) << 10 : huge / 2;
    if (bytes < least || bytes > std::size_t(-1) - huge) return 0;
    const std::size_t rounded = (bytes + huge - 1) / huge * huge;
    return use == HugeUse::transient || rounded - bytes <= bytes / 4 ? rounded : 0;
}

void* allocate_huge(std::size_t bytes, HugeUse use) {
    const std::size_t n = huge_page_bytes(bytes, use);
    if (n == 0) throw std::bad_alloc();
    {
        Kept& k = kept();
        const std::lock_guard lock(k.mutex);
        for (auto it = k.blocks.rbegin(); it != k.blocks.rend(); ++it)  // the latest first: the warmest
            if (it->first == n) {
                void* p = it->second;
                k.blocks.erase(std::next(it).base());
                return p;
            }
    }
    void* p = ::operator new(n, std::align_val_t(huge));
    advise_huge_pages(p, n);
    return p;
}

void free_huge(void* p, std::size_t bytes, HugeUse use) noexcept {
    const std::size_t n = huge_page_bytes(bytes, use);
    void* out = p;
    if (n <= Kept::largest) {
        Kept& k = kept();
        const std::lock_guard lock(k.mutex);
        k.blocks.emplace_back(n, p);
        out = nullptr;
        if (k.blocks.size() > Kept::most) {  // the oldest goes
            out = k.blocks.front().second;
            k.blocks.erase(k.blocks.begin());
        }
    }
    if (out) ::operator delete(out, std::align_val_t(huge));
}

}  // namespace glanz
