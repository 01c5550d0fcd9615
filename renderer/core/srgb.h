#pragma once
// The sRGB transfer function (IEC 61966-2-1) and its inverse, for values in
// [0, 1]: how 8- and 16-bit images encode linear colour.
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
// to the bit, by table instead of the pow: a few nanoseconds, where the pow
// is most of an 8-bit image's rounding. 0 below 0 and for NaN, 255 above 1.
std::uint8_t srgb8(float linear);

}  // namespace glanz
