#pragma once
#include "scene/light.h"

namespace glanz {

// f(d) for a light at distance d > 0. The loader guarantees kc, kl, kq ≥ 0
// with kc + kl + kq > 0, but the polynomial can still vanish at d = 0 (kc = 0):
// the result is then +inf, which the caller's d > 0 guard never lets through.
//
// Every kind is the polynomial 1/(kc + d·(kl + d·kq)), inverse-square with
// (0, 0, 1) and none with (1, 0, 0): for finite d that is exactly 1/d² and 1
// (each added 0 and each factor 1 is exact). With the coefficients taken
// once per light, a loop over a packet's lanes has no branch and compiles to
// SIMD code.
inline vec3 falloff_coefficients(const Falloff& f) {
    switch (f.kind) {
        case Falloff::Kind::inverse_square: return {0.f, 0.f, 1.f};
        case Falloff::Kind::none: return {1.f, 0.f, 0.f};
        case Falloff::Kind::polynomial: return {f.kc, f.kl, f.kq};
    }
    return {0.f, 0.f, 1.f};
}

inline float eval_falloff(const vec3& k, float d) { return 1.f / (k.x + d * (k.y + d * k.z)); }

inline float eval_falloff(const Falloff& f, float d) { return eval_falloff(falloff_coefficients(f), d); }

}  // namespace glanz
