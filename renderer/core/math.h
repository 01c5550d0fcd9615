#pragma once
// Vector maths: glm, plus the few helpers the renderer needs everywhere.
#include <glm/glm.hpp>

#include <cmath>
#include <limits>

namespace glanz {

using glm::vec2;
using glm::vec3;
using glm::dvec3;
using glm::uvec3;
using glm::mat3;
using glm::mat4;

constexpr float pi = 3.14159265358979323846f;

inline float radians(float deg) { return deg * (pi / 180.f); }

// `&`, not `&&`: no branch, so that lane loops vectorise.
// (As ints: clang warns of `&` between bools.)
inline bool is_finite(const vec3& v) {
    return (int(std::isfinite(v.x)) & int(std::isfinite(v.y)) & int(std::isfinite(v.z))) != 0;
}

// c ? a : b per component: a select, not a branch, so that lane loops vectorise.
inline vec3 select(bool c, const vec3& a, const vec3& b) { return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z}; }

// v scaled by a power of two (exactly, the same direction) where its
// squared length would pass the float range: a cross product of edges
// longer than about 4e9 does. The result's squared length is finite for
// every finite v.
inline vec3 squarable(const vec3& v) {
    const bool big = !(glm::dot(v, v) <= std::numeric_limits<float>::max());
    return select(big, v * 0x1p-64f, v);
}

// Normalises v, or returns `fallback` when v has no usable direction (zero,
// denormal under FTZ, or non-finite). Callers decide what a missing direction
// means; nothing downstream ever sees a NaN.
inline vec3 normalize_or(const vec3& v, const vec3& fallback) {
    const vec3 w = squarable(v);
    const float len2 = glm::dot(w, w);
    const bool usable = len2 > std::numeric_limits<float>::min() && len2 <= std::numeric_limits<float>::max();
    return select(usable, w / std::sqrt(len2), fallback);
}

// |v| where it is a float (glm::length overflows from about 1.8e19 on).
inline float length_of(const vec3& v) {
    const vec3 w = squarable(v);
    const bool scaled = w != v;
    return std::sqrt(glm::dot(w, w)) * (scaled ? 0x1p64f : 1.f);
}

// Mirror direction of l about n (both unit, l pointing away from the surface):
// r = 2(n·l)n − l, the lecture's reflection vector.
template <class V>
V reflect_about(const V& l, const V& n) {
    return typename V::value_type(2) * glm::dot(n, l) * n - l;
}

// An orthonormal basis around a unit vector n (Duff et al. 2017, branchless).
inline void make_basis(const vec3& n, vec3& t, vec3& b) {
    const float s = std::copysign(1.f, n.z);
    const float a = -1.f / (s + n.z);
    const float c = n.x * n.y * a;
    t = vec3(1.f + s * n.x * n.x * a, s * c, -s * n.x);
    b = vec3(c, s + n.y * n.y * a, -n.y);
}

}  // namespace glanz
