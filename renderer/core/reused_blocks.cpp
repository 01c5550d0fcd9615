#include "core/reused_blocks.h"

#include <iterator>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

namespace glanz {

namespace {

constexpr std::size_t mib = std::size_t(1) << 20;

// Freed blocks kept for the next allocation of their class: two films'
// colour and display layers at most, and none larger than 64 MiB.
struct Kept {
    std::mutex mutex;
    std::vector<std::pair<std::size_t, void*>> blocks;
    static constexpr std::size_t most = 4;
    // A larger block goes back at once: at most 4 × 64 MiB stay (a 1080p
    // colour layer is 25 MB, a 4K one 100 MB).
    static constexpr std::size_t largest = 64 * mib;
    Kept() { blocks.reserve(most + 1); }  // free_block never allocates
};

// Never destroyed: a film may be freed after static destructors ran (the
// Python module's, at exit); the blocks go with the process.
Kept& kept() {
    static Kept* k = new Kept;
    return *k;
}

}  // namespace

std::size_t blocks_kept() {
    Kept& k = kept();
    const std::lock_guard lock(k.mutex);
    return k.blocks.size();
}

std::size_t reused_block_bytes(std::size_t bytes) {
    if (bytes < mib / 4 || bytes > std::size_t(-1) - mib) return 0;
    return (bytes + mib - 1) / mib * mib;
}

void* allocate_block(std::size_t bytes) {
    const std::size_t n = reused_block_bytes(bytes);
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
    return ::operator new(n);
}

void free_block(void* p, std::size_t bytes) noexcept {
    const std::size_t n = reused_block_bytes(bytes);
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
    ::operator delete(out);
}

}  // namespace glanz
