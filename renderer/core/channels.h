#pragma once
// A colour with a compile-time number of channels: N = 3 is RGB, and a
// spectral pass can carry N wavelengths through the same code. Color stays
// the RGB type of scenes and films; to_channels and to_color convert.
// The operations are loops over the channels, so that code written once for
// every N costs nothing at N = 3 against writing r, g, b out.
#include "core/color.h"

namespace glanz {

// The channel counts that are compiled: RGB, and a spectral frame's 4, 8
// or 16 wavelengths per pixel sample. X(N) for each, for the explicit
// instantiations of the templates that are defined in .cpp files.
#define GLANZ_FOR_CHANNEL_COUNTS(X) X(3) X(4) X(8) X(16)

template <int N>
struct Channels {
    static_assert(N > 0);
    float c[N] = {};

    constexpr Channels() = default;
    constexpr explicit Channels(float v) {
        for (int k = 0; k < N; ++k) c[k] = v;
    }

    constexpr float& operator[](int k) { return c[k]; }
    constexpr const float& operator[](int k) const { return c[k]; }
    constexpr Channels& operator+=(const Channels& o) {
        for (int k = 0; k < N; ++k) c[k] += o.c[k];
        return *this;
    }
    constexpr Channels& operator*=(const Channels& o) {
        for (int k = 0; k < N; ++k) c[k] *= o.c[k];
        return *this;
    }
    constexpr Channels& operator*=(float s) {
        for (int k = 0; k < N; ++k) c[k] *= s;
        return *this;
    }
    friend constexpr bool operator==(const Channels&, const Channels&) = default;
};

template <int N>
constexpr Channels<N> operator+(Channels<N> a, const Channels<N>& b) { return a += b; }
template <int N>
constexpr Channels<N> operator*(Channels<N> a, const Channels<N>& b) { return a *= b; }
template <int N>
constexpr Channels<N> operator*(Channels<N> a, float s) { return a *= s; }
template <int N>
constexpr Channels<N> operator*(float s, Channels<N> a) { return a *= s; }

template <int N>
inline Channels<N> saturate_finite(const Channels<N>& x) {
    Channels<N> out;
    for (int k = 0; k < N; ++k) out.c[k] = saturate_finite(x.c[k]);
    return out;
}

constexpr Channels<3> to_channels(const Color& c) {
    Channels<3> out;
    out.c[0] = c.r;
    out.c[1] = c.g;
    out.c[2] = c.b;
    return out;
}
constexpr Color to_color(const Channels<3>& c) { return {c.c[0], c.c[1], c.c[2]}; }

}  // namespace glanz
