#include "core/huge_pages.h"

#include <cstdint>
#include <new>
#include <sys/mman.h>

namespace glanz {

namespace {
constexpr std::size_t huge = std::size_t(2) << 20;
}

void advise_huge_pages(void* data, std::size_t bytes) {
    const auto begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~std::uintptr_t(huge - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~std::uintptr_t(huge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
}

std::size_t huge_page_bytes(std::size_t bytes) {
    if (bytes < huge / 2 || bytes > std::size_t(-1) - huge) return 0;
    const std::size_t rounded = (bytes + huge - 1) / huge * huge;
    return rounded - bytes <= bytes / 4 ? rounded : 0;
}

void* allocate_huge(std::size_t bytes) {
    const std::size_t n = huge_page_bytes(bytes);
    if (n == 0) throw std::bad_alloc();
    void* p = ::operator new(n, std::align_val_t(huge));
    advise_huge_pages(p, n);
    return p;
}

void free_huge(void* p) noexcept { ::operator delete(p, std::align_val_t(huge)); }

}  // namespace glanz
