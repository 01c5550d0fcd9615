#pragma once
// Linear RGB colour, a type of its own so that colours and vectors never mix:
// the colour of scenes, films and the vertex cache. The lighting model's
// lanes carry Channels<N> (core/channels.h), of which RGB is N = 3.
#include <algorithm>
#include <cmath>

namespace glanz {

struct Color {
    float r = 0, g = 0, b = 0;

    constexpr Color() = default;
    constexpr Color(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    constexpr explicit Color(float v) : r(v), g(v), b(v) {}

    constexpr Color& operator+=(const Color& o) { r += o.r; g += o.g; b += o.b; return *this; }
    constexpr Color& operator*=(const Color& o) { r *= o.r; g *= o.g; b *= o.b; return *this; }
    constexpr Color& operator*=(float s) { r *= s; g *= s; b *= s; return *this; }
    friend constexpr bool operator==(const Color&, const Color&) = default;
};

constexpr Color operator+(Color a, const Color& b) { return a += b; }
constexpr Color operator-(const Color& a, const Color& b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
constexpr Color operator*(Color a, const Color& b) { return a *= b; }
constexpr Color operator*(Color a, float s) { return a *= s; }
constexpr Color operator*(float s, Color a) { return a *= s; }
constexpr Color operator/(const Color& a, float s) { return {a.r / s, a.g / s, a.b / s}; }

constexpr float max_channel(const Color& c) { return std::max(c.r, std::max(c.g, c.b)); }
constexpr float min_channel(const Color& c) { return std::min(c.r, std::min(c.g, c.b)); }
constexpr bool is_black(const Color& c) { return c.r == 0 && c.g == 0 && c.b == 0; }
// `&`, not `&&`: no branch, so that lane loops vectorise.
// (As ints: clang warns of `&` between bools.)
inline bool is_finite(const Color& c) {
    return (int(std::isfinite(c.r)) & int(std::isfinite(c.g)) & int(std::isfinite(c.b))) != 0;
}
// The largest colour channel, intensity, candela value or spectrum value an
// input may give: below the float limit (3.4e38), so that each is a float.
constexpr double max_color_channel = 3e38;

// Finite, whatever came in: NaN becomes 0 and ±Inf the largest float. The
// lighting model's sums of accepted but extreme values (intensities up to
// 3e38 over distances near zero) can overflow; an image must never hold
// Inf or NaN.
// Selects, not branches (std::clamp is two), so that lane loops vectorise.
inline float saturate_finite(float x) {
    constexpr float big = 3.4028234e38f;
    const float c = x < -big ? -big : x > big ? big : x;
    return x == x ? c : 0.f;
}
inline Color saturate_finite(const Color& c) {
    return {saturate_finite(c.r), saturate_finite(c.g), saturate_finite(c.b)};
}
inline Color clamp01(const Color& c) {
    return {std::clamp(c.r, 0.f, 1.f), std::clamp(c.g, 0.f, 1.f), std::clamp(c.b, 0.f, 1.f)};
}

}  // namespace glanz
