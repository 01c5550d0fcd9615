// The 8-bit sRGB code by table (core/srgb.h) against its definition,
// lround(255 · srgb_encode(v)), to the bit.
#include "core/srgb.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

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

// The run's codes against the one-value code, for bit patterns spread over
// all 2^32 (every sign, NaN payloads, denormals, past 1) and for the
// patterns at the clamp's edges. The runs have lengths from 1 to 998 in
// turn, so that no run boundary is always at the same place.
TEST(Srgb8, ARunHasTheOneValueCodes) {
    std::vector<float> v;
    for (std::uint64_t b = 0; b < (std::uint64_t(1) << 32); b += 251) v.push_back(std::bit_cast<float>(std::uint32_t(b)));
    for (const std::uint32_t b : {0u, 1u, one - 1, one, one + 1, 0x7f7fffffu, 0x7f800000u, 0x7f800001u, 0x7fc00000u,
                                  0x7fffffffu, 0x80000000u, 0x80000001u, 0xbf800000u, 0xff800000u, 0xffc00000u,
                                  0xffffffffu})
        v.push_back(std::bit_cast<float>(b));
    std::vector<std::uint8_t> run(v.size());
    const Srgb8Table& t = srgb8_table();
    for (std::size_t i = 0, n = 1; i < v.size(); i += n, n = n % 997 + 2)
        srgb8(t, v.data() + i, std::min(n, v.size() - i), run.data() + i);
    for (std::size_t i = 0; i < v.size(); ++i)
        ASSERT_EQ(int(run[i]), int(srgb8(v[i]))) << "bits " << std::hex << std::bit_cast<std::uint32_t>(v[i]);
}

}  // namespace
}  // namespace glanz
