#pragma once
// The sRGB transfer function (IEC 61966-2-1) and its inverse, for values in
// [0, 1]: how 8- and 16-bit images encode linear colour.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cmath>
#include <cstdint>

namespace glanz {

inline float srgb_encode(float linear) {
    return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.f / 2.4f) - 0.055f;
}

inline float srgb_decode(float encoded) {
    return encoded <= 0.04045f ? encoded / 12.92f : std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

// The 8-bit code of a linear value in [0, 1], lround(255 · srgb_encode(v))
// to the bit, by table instead of the pow, where the pow is most of an
// 8-bit image's rounding. 0 below 0 and for NaN, 255 above 1.
//
// Codes by the value's bit pattern: a non-negative float orders as its
// bits, so the code, which grows with the value, changes at 255 thresholds.
// A bucket of 2^16 patterns (the top bits of the pattern) holds its first
// code; within one, the code rises at most twice, so a value needs the
// bucket and two comparisons. The table is made once, on first use
// (srgb.cpp); where it cannot have that property (a C library whose pow
// were far off) it is not `usable` and every value takes the definition.
struct Srgb8Table {
    static constexpr int bucket_shift = 16;
    static constexpr std::uint32_t one = 0x3f800000u;  // 1.0f
    float threshold[258];  // [k]: the least value whose code is k or more; +∞ from [256] on
    std::uint8_t first[(one >> bucket_shift) + 1];
    bool usable = true;
};
const Srgb8Table& srgb8_table();

// srgb8 of in[0 … n) into out[0 … n), with the table at hand: a loop over
// an image fetches it once and has the lookup inlined, without a branch per
// value. A value's bit pattern is first clamped to [0, 1]'s: a negative
// value, −0 and NaN (the sign bit, or past +∞'s pattern) to 0, a value past
// 1 to 1, where the table's buckets give 0 and 255.
inline void srgb8(const Srgb8Table& t, const float* in, std::size_t n, std::uint8_t* out) {
    const bool usable = t.usable;  // a copy: the byte stores could alias it
    const std::uint8_t* first = t.first;
    const float* threshold = t.threshold;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t b = std::bit_cast<std::uint32_t>(in[i]);
        const std::uint32_t u = std::min(b, Srgb8Table::one) & (0u - std::uint32_t(b <= 0x7f800000u));
        const float v = std::bit_cast<float>(u);
        if (!usable) {
            out[i] = std::uint8_t(std::lround(255.f * srgb_encode(v)));
            continue;
        }
        const int k = first[u >> Srgb8Table::bucket_shift];
        // Thresholds rise, so a value past the second is past the first: both
        // compared at once, not one after the other.
        out[i] = std::uint8_t(k + (v >= threshold[k + 1]) + (v >= threshold[k + 2]));
    }
}

inline std::uint8_t srgb8(const Srgb8Table& t, float linear) {
    std::uint8_t code;
    srgb8(t, &linear, 1, &code);
    return code;
}

inline std::uint8_t srgb8(float linear) { return srgb8(srgb8_table(), linear); }

}  // namespace glanz
