// The 8-bit sRGB code by table (core/srgb.h) against its definition,
// lround(255 · srgb_encode(v)), to the bit.
#include "core/srgb.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace glanz {
namespace {

int defined(float v) { return int(std::lround(255.f * srgb_encode(v))); }

constexpr std::uint32_t one = 0x3f800000u;  // 1.0f

// Where the code changes, every float within 2^14 patterns on either side;
// a wrong threshold, or a pow that is not monotone there, shows here.
TEST(Srgb8, IsTheDefinitionAroundEveryStep) {
    int steps = 0;
    std::uint32_t last = 0;
    for (std::uint32_t bits = 0; bits < one; bits += 1u << 12) {  // the steps, found on a coarse grid…
        if (defined(std::bit_cast<float>(bits)) == defined(std::bit_cast<float>(last))) {
            last = bits;
            continue;
        }
        ++steps;
        const std::uint32_t from = last > (1u << 14) ? last - (1u << 14) : 0;
        for (std::uint32_t b = from; b <= bits + (1u << 14) && b <= one; ++b) {  // …and checked finely
            const float v = std::bit_cast<float>(b);
            ASSERT_EQ(int(srgb8(v)), defined(v)) << "v = " << v << " (bits " << std::hex << b << ")";
        }
        last = bits;
    }
    EXPECT_EQ(steps, 255);  // every code from 1 to 255 begins once
}

// A sweep over the whole of [0, 1] by its bit patterns.
TEST(Srgb8, IsTheDefinitionOverTheUnitInterval) {
    for (std::uint32_t b = 0; b <= one; b += 997) {
        const float v = std::bit_cast<float>(b);
        ASSERT_EQ(int(srgb8(v)), defined(v)) << "v = " << v;
    }
    for (const float v : {0.f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(), 0.0031308f,
                          std::nextafter(0.0031308f, 1.f), 0.5f, std::nextafter(1.f, 0.f), 1.f})
        EXPECT_EQ(int(srgb8(v)), defined(v)) << v;
}

TEST(Srgb8, OutsideTheUnitIntervalItSaturates) {
    EXPECT_EQ(srgb8(-0.f), 0);
    EXPECT_EQ(srgb8(-1e-30f), 0);
    EXPECT_EQ(srgb8(-std::numeric_limits<float>::infinity()), 0);
    EXPECT_EQ(srgb8(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(srgb8(std::nextafter(1.f, 2.f)), 255);
    EXPECT_EQ(srgb8(1e30f), 255);
    EXPECT_EQ(srgb8(std::numeric_limits<float>::infinity()), 255);
}

}  // namespace
}  // namespace glanz
