#pragma once
// Where a secondary ray may start so that it cannot hit the surface it leaves.
//
// A hit point computed in float is off the true surface by a rounding error
// that grows with the magnitude of the coordinates. A fixed epsilon is too big
// for a scene of size 1e-5 and too small for one at 1e7. Instead every hit
// carries a conservative per-axis bound on its error (as in pbrt-v4), and the
// ray origin is pushed along the geometric normal just past that bound, then
// rounded away from the surface. This holds at any scale and offset.
#include "core/math.h"

#include <bit>
#include <cmath>
#include <cstdint>

namespace glanz {

// γ(n) = n·u / (1 − n·u), the classic bound on n successive roundings, u = 2⁻²⁴.
constexpr float gamma_bound(int n) {
    constexpr float u = std::numeric_limits<float>::epsilon() * 0.5f;
    return (n * u) / (1 - n * u);
}

// The next float above x (finite x), but never below 2^-100 in magnitude:
// render threads run with flush-to-zero and denormals-are-zero, and a ray
// test multiplies the origin's offset by edge lengths and normal components
// well below 1. A step from 0 to the smallest normal float (2^-126) then
// underflows to no step at all, and a shadow ray leaving a vertex at the
// origin hits the triangles around it; 2^-100 leaves 26 binary orders of
// headroom. Selects, not branches, so that lane loops vectorise.
inline float step_up(float x) {
    constexpr float tiny = 0x1p-100f;
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
    float r = std::bit_cast<float>(x > 0 ? bits + 1 : bits - 1);
    r = x >= 0 && x < tiny ? tiny : r;
    r = x < 0 && x > -tiny ? 0.f : r;
    return r;
}

// Origin for a ray leaving p (with error bound p_error) on the side of the
// geometric normal n that direction w points to.
inline vec3 offset_ray_origin(const vec3& p, const vec3& p_error, const vec3& n, const vec3& w) {
    // dot(|n|, p_error) bounds the error of p along n. The ray–triangle test
    // rounds too, by amounts of the order of the largest coordinate involved:
    // a plane through y = 0 has no error in y, yet its hits are computed from
    // x and z. So add the largest component of the error box, which is of
    // that order (γ₇ times the vertices' magnitude) — tighter than the box's
    // whole extent, which would leak contact shadows a few ulps thick.
    const float d = glm::dot(glm::abs(n), p_error) + std::max(p_error.x, std::max(p_error.y, p_error.z));
    const float sign = glm::dot(w, n) < 0 ? -1.f : 1.f;
    const vec3 side = sign * n;
    vec3 po = p + d * side;
    // The addition itself rounds: step one more ulp along every axis the
    // normal has, so that po is strictly on the far side.
    for (int i = 0; i < 3; ++i) po[i] = side[i] > 0 ? step_up(po[i]) : side[i] < 0 ? -step_up(-po[i]) : po[i];
    return po;
}

}  // namespace glanz
