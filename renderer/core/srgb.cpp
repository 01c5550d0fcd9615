#include "core/srgb.h"

#include <algorithm>
#include <bit>
#include <limits>

namespace glanz {

namespace {

// srgb8 as its definition computes it.
int code_of(float v) { return int(std::lround(255.f * srgb_encode(v))); }

// Codes by the value's bit pattern: a non-negative float orders as its
// bits, so the code, which grows with the value, changes at 255 thresholds
// found by bisection over the patterns in [0, 1]. A bucket of 2^16
// patterns (the top bits of the pattern) holds its first code; within one,
// the code rises at most twice (bucket_steps), so a value needs the bucket
// and two comparisons. The construction checks that; a table without it
// (a C library whose pow were far off) would leave every value to the
// definition.
constexpr int bucket_shift = 16;
constexpr std::uint32_t one = 0x3f800000u;  // 1.0f
constexpr int bucket_steps = 2;

struct Table {
    float threshold[258];  // [k]: the least value whose code is k or more; +∞ from [256] on
    std::uint8_t first[(one >> bucket_shift) + 1];
    bool usable = true;

    Table() {
        threshold[0] = 0.f;
        for (int k = 1; k <= 255; ++k) {
            std::uint32_t lo = 0, hi = one;  // code(lo) < k ≤ code(hi)
            while (hi - lo > 1) {
                const std::uint32_t mid = lo + (hi - lo) / 2;
                (code_of(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
            }
            threshold[k] = std::bit_cast<float>(hi);
        }
        threshold[256] = threshold[257] = std::numeric_limits<float>::infinity();
        int k = 0;
        for (std::uint32_t b = 0; b <= (one >> bucket_shift); ++b) {
            const float from = std::bit_cast<float>(b << bucket_shift);
            while (threshold[k + 1] <= from) ++k;
            first[b] = std::uint8_t(k);
            const float last = std::bit_cast<float>(std::min(one, (b << bucket_shift) | ((1u << bucket_shift) - 1)));
            int rises = 0;
            for (int j = k; threshold[j + 1] <= last; ++j) ++rises;
            usable = usable && rises <= bucket_steps;
        }
    }
};

const Table& table() {
    static const Table t;
    return t;
}

}  // namespace

std::uint8_t srgb8(float linear) {
    const Table& t = table();
    if (!(linear > 0.f)) return 0;  // and NaN
    if (linear >= 1.f) return 255;
    if (!t.usable) return std::uint8_t(code_of(linear));
    int k = t.first[std::bit_cast<std::uint32_t>(linear) >> bucket_shift];
    // Thresholds rise, so a value past the second is past the first: both
    // compared at once, not one after the other.
    return std::uint8_t(k + (linear >= t.threshold[k + 1]) + (linear >= t.threshold[k + 2]));
}

}  // namespace glanz
