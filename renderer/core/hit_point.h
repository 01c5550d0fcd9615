#pragma once
// Where a ray meets a triangle, as a point and a bound on its error.
//
// A barycentric point b0·v0 + b1·v1 + b2·v2 lies on the triangle's plane up
// to a rounding of the vertices' magnitude, which is what a shadow ray's
// offset needs. Within the plane it is only as good as its barycentrics, and
// Embree's (u, v) and t are computed in float from v − o: the point moves by
// about ε·(|p − o| + |e|), e the triangle's edges. For a triangle of the size
// of its distance from the eye or smaller, which is nearly every one, that is
// a few roundings of the distance. On a triangle much larger it is visible:
// 2e-7 of the light per unit of the floor's half-width seen from 5 away, 10 %
// at ±1e6. So on such a wide triangle the point is the ray's intersection
// with the triangle's plane. The plane is found in double and kept as n·x = c
// (n scaled): rounded to float, it is off by a rounding of |x| at x, near
// the scene's origin (the eye) as well as near its vertices, however large
// the triangle. The ray's point o + t·d is then off the plane by a few
// roundings of |o|, |c| and |t·d|.
#include "core/ray_offset.h"

#include <algorithm>
#include <bit>
#include <cstdint>

namespace glanz {

// Error of p = b0·v0 + b1·v1 + b2·v2 computed in float (barycentric interpolation).
inline vec3 barycentric_error(const vec3& v0, const vec3& v1, const vec3& v2, float b0, float b1, float b2) {
    return gamma_bound(7) * (glm::abs(b0 * v0) + glm::abs(b1 * v1) + glm::abs(b2 * v2));
}

struct HitPoint {
    vec3 p, p_error;
};

// The barycentric point of Embree's (u, v) on the triangle (v0, v1, v2).
[[gnu::always_inline]] inline HitPoint barycentric_hit_point(const vec3& v0, const vec3& v1, const vec3& v2, float u,
                                                             float v) {
    const float b0 = 1.f - u - v;
    return {b0 * v0 + u * v1 + v * v2, barycentric_error(v0, v1, v2, b0, u, v)};
}

// The largest |component| of v.
[[gnu::always_inline]] inline float max_abs(const vec3& v) {
    const vec3 a = glm::abs(v);
    return std::max(a.x, std::max(a.y, a.z));
}

// Where shadow rays from the hit p (error bound p_error) on the triangle
// (v0, v1, v2) start: p moved towards the triangle's centroid, along the
// surface, by 4 times its largest error. A hit on an edge may lie
// past the edge by its error; where another surface meets the triangle
// there (a wall under a ceiling: a concave corner), a shadow ray from p
// meets that surface at t ≈ 0 and the point counts as shadowed, along the
// whole edge where pixel centres fall on it (a camera centred on a box).
// From inside the triangle the ray meets the other surface only where the
// light lies behind it, as it does for the triangle's points near the edge.
// Never past the centroid. Selects, no branches.
[[gnu::always_inline]] inline vec3 into_triangle(const vec3& p, const vec3& p_error, const vec3& v0, const vec3& v1,
                                                 const vec3& v2) {
    const vec3 to_centre = (v0 + v1 + v2) * (1.f / 3.f) - p;
    const float len = std::sqrt(glm::dot(to_centre, to_centre));
    const float step = 4.f * max_abs(p_error);
    const float s = std::min(step, len) / len;  // 1: to the centroid; NaN where len is 0
    return p + (s >= 0.f ? s : 0.f) * to_centre;
}

// Whether the triangle (v0, v1, v2) is wide for its hit p seen from o: its
// edges together longer than 8 times the distance (in the largest
// coordinate), where the barycentric point may be off by more than about
// 10 roundings of the distance. Tested a lane at a time, on the meshes
// that may_be_wide lets through.
[[gnu::always_inline]] inline bool is_wide(const vec3& v0, const vec3& v1, const vec3& v2, const vec3& p,
                                           const vec3& o) {
    return max_abs(v1 - v0) + max_abs(v2 - v0) > 8.f * max_abs(p - o);
}

// The plane n·x = c of the triangle (v0, v1, v2), found in double and
// rounded, with n scaled by a power of two to a largest component in
// [1, 2) (exact, and no square root or division on a lane loop's path);
// `has` false where double cannot give it to a float's precision: no
// normal, or a sliver whose cross product cancels by more than 2^26.
struct TrianglePlane {
    vec3 n;
    float c;
    bool has;
};
[[gnu::always_inline]] inline TrianglePlane triangle_plane(const vec3& v0, const vec3& v1, const vec3& v2) {
    const dvec3 a(v0), e1 = dvec3(v1) - a, e2 = dvec3(v2) - a;
    const dvec3 n = glm::cross(e1, e2);
    const dvec3 terms = glm::abs(dvec3(e1.y * e2.z, e1.z * e2.x, e1.x * e2.y)) +
                        glm::abs(dvec3(e1.z * e2.y, e1.x * e2.z, e1.y * e2.x));
    const dvec3 an = glm::abs(n);
    const double big = std::max(an.x, std::max(an.y, an.z));
    // 2^-E for big in [2^E, 2^(E+1)): the exponent field subtracted from that of 2^0's double.
    constexpr std::uint64_t exponent = 0x7ff0000000000000ull, two = 2046ull << 52;
    const double scale = std::bit_cast<double>(two - (std::bit_cast<std::uint64_t>(big) & exponent));
    const dvec3 ns = n * scale;
    return {vec3(ns), float(glm::dot(ns, a)), big > 0 && terms.x + terms.y + terms.z <= 0x1p26 * big};
}

// Whether a triangle within the box [lo, hi] may be wide for a hit seen
// from o, so that a mesh without any skips is_wide: its edges are at most
// twice the box's extent, and a hit is at least the box's distance from o
// (7, not 8: a margin for the rounding of the hit, which may leave the box).
inline bool may_be_wide(const vec3& lo, const vec3& hi, const vec3& o) {
    const vec3 gap = glm::max(glm::max(lo - o, o - hi), vec3(0.f));
    return 2.f * max_abs(hi - lo) > 7.f * max_abs(gap);
}

// The hit of the ray o + t·d on the plane `pl` of the triangle whose
// barycentric hit is `b`; b where the ray is (nearly) in the plane.
// Selects, no branches: it runs in a lane loop.
[[gnu::always_inline]] inline HitPoint plane_hit_point(const TrianglePlane& pl, const HitPoint& b, const vec3& o,
                                                       const vec3& d) {
    const float t = (pl.c - glm::dot(pl.n, o)) / glm::dot(pl.n, d);
    const vec3 td = t * d, p = o + td;
    const bool ok = pl.has & std::isfinite(t) & is_finite(p);
    // Off the plane, with n of length ≥ 1 and components < 2: the plane's
    // rounding (|c|, and |p| for n), t's (|c|, |o| and |t·d| along n) and
    // p's own (|o| + |t·d| per axis), each a few roundings times at most 6.
    // b's bound stays for the ray–triangle test of a shadow ray near p.
    const float s = gamma_bound(64) * (std::abs(pl.c) + max_abs(o) + max_abs(td) + max_abs(p));
    HitPoint h;
    h.p = select(ok, p, b.p);
    h.p_error = select(ok, b.p_error + vec3(s), b.p_error);
    return h;
}

}  // namespace glanz
