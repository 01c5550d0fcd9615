#include "core/srgb.h"

#include <algorithm>
#include <bit>
#include <limits>

namespace glanz {

namespace {

// srgb8 as its definition computes it.
int code_of(float v) { return int(std::lround(255.f * srgb_encode(v))); }

constexpr int bucket_steps = 2;  // the rises a bucket may hold (srgb8)

// The thresholds by bisection over the patterns in [0, 1], then each
// bucket's first code, checking that no bucket rises more than twice.
Srgb8Table make_table() {
    constexpr int shift = Srgb8Table::bucket_shift;
    constexpr std::uint32_t one = Srgb8Table::one;
    Srgb8Table t;
    t.threshold[0] = 0.f;
    for (int k = 1; k <= 255; ++k) {
        std::uint32_t lo = 0, hi = one;  // code(lo) < k ≤ code(hi)
        while (hi - lo > 1) {
            const std::uint32_t mid = lo + (hi - lo) / 2;
            (code_of(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
        }
        t.threshold[k] = std::bit_cast<float>(hi);
    }
    t.threshold[256] = t.threshold[257] = std::numeric_limits<float>::infinity();
    int k = 0;
    for (std::uint32_t b = 0; b <= (one >> shift); ++b) {
        const float from = std::bit_cast<float>(b << shift);
        while (t.threshold[k + 1] <= from) ++k;
        t.first[b] = std::uint8_t(k);
        const float last = std::bit_cast<float>(std::min(one, (b << shift) | ((1u << shift) - 1)));
        int rises = 0;
        for (int j = k; t.threshold[j + 1] <= last; ++j) ++rises;
        t.usable = t.usable && rises <= bucket_steps;
    }
    return t;
}

}  // namespace

const Srgb8Table& srgb8_table() {
    static const Srgb8Table t = make_table();
    return t;
}

}  // namespace glanz
