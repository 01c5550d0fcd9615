#pragma once
// The lecture's local lighting model for one light, defined once:
//   (rd·max(0, n·l) + rs·spec) · I_j,
//   spec = max(0, r·e)^p (Phong) or max(0, n·h)^q (Blinn-Phong), h = (l+e)/|l+e|,
// with the specular term counted only where the light is in front (n·l > 0),
// as in OpenGL. n, l, e are unit vectors; e points to the viewer.
//
// Every path evaluates the model through these functions: the packet lanes
// (lighting/direct_lighting.cpp, one lane at a time in loops that compile to
// SIMD code, hence no branches), the vertex cache (through the same lanes),
// and the area-light integrands in double (lighting/area_estimators.cpp).
// They are templates on the scalar (float or double) for that last reason.
#include "core/channels.h"
#include "core/color.h"
#include "core/math.h"
#include "scene/material.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace glanz {

// max(0, x)^p that is finite and in [0, 1] for every p ≥ 0 and every x,
// including x = ±0, x = 1 ± 1 ulp and NaN-free inputs at huge p. `unit`
// false: the cosine comes from a normal of any length (a mesh with
// "normalize": false, as OpenGL with GL_NORMALIZE off), so x > 1 is real
// and gives x^p, saturated at the largest float.
template <class T>
T lobe_power(T x, T p, bool unit = true) {
    if (!(x > T(0))) return T(0);        // outside the lobe (also catches −0)
    if (unit && x >= T(1)) return T(1);  // 1 + ulp from rounding is still the peak
    if (p == T(0)) return T(1);
    return std::min(std::pow(x, p), std::numeric_limits<T>::max());
}

// The unit half vector of l and e, or false when l = −e (no half vector: the
// highlight is then taken as zero, which is also its limit from n·l > 0).
// On false, h is not meaningful; no branch, so that lane loops vectorise.
template <class V>
bool half_vector(const V& l, const V& e, V& h) {
    using T = typename V::value_type;
    const V s = l + e;
    const T len2 = glm::dot(s, s);
    h = s / std::sqrt(len2);
    return len2 > T(1e-12);
}

// The cosines the highlight raises to the shininess: r·e (Phong, r the
// reflection of l about n) and n·h (Blinn-Phong), the latter 0 where l = −e
// leaves no half vector.
template <class V>
auto phong_cosine(const V& n, const V& l, const V& e) {
    return glm::dot(reflect_about(l, n), e);
}
template <class V>
auto blinn_cosine(const V& n, const V& l, const V& e) {
    using T = typename V::value_type;
    V h;
    const bool ok = half_vector(l, e, h);
    return ok ? glm::dot(n, h) : T(0);
}
template <class V>
auto highlight_cosine(bool blinn, const V& n, const V& l, const V& e) {
    return blinn ? blinn_cosine(n, l, e) : phong_cosine(n, l, e);
}

// The weight of rs: the lobe, where the light is in front (n·l > 0) and
// the surface has a highlight at all. A shininess of 0 is OpenGL's
// max(0, n·h)^0 with 0^0 = 1: 1 wherever n·l > 0, whatever the cosine.
// (Mesa's fixed function deviates for attenuated lights, docs/conventions.md.)
template <class T>
T eval_lobe(T ndotl, T cosine, T shininess, bool specular, bool unit = true) {
    if (!(specular && ndotl > T(0))) return T(0);
    if (shininess == T(0)) return T(1);
    return lobe_power(cosine, shininess, unit);
}

// The weight of rd: max(0, n·l).
template <class T>
T eval_diffuse_weight(T ndotl) {
    return ndotl > T(0) ? ndotl : T(0);
}

// One channel of the term from the weights: (rd·n·l + rs·spec)·I, exactly 0
// where the light is behind the shading normal (whatever I is there, so
// that an unused non-finite intensity cannot make a NaN).
template <class T>
T eval_term(T rd, T rs, T ndotl, T spec, T intensity) {
    return ndotl > T(0) ? (rd * ndotl + rs * spec) * intensity : T(0);
}

// The two parts of the term where the light's diffuse and specular colours
// differ (OpenGL's GL_DIFFUSE and GL_SPECULAR of a light): rd·n·l·Id and
// rs·spec·Is, each exactly 0 where the light is behind. Kept apart where the
// specular sum is clamped on its own (GL_SEPARATE_SPECULAR_COLOR).
template <class T>
T eval_diffuse_term(T rd, T ndotl, T diffuse) {
    return ndotl > T(0) ? rd * ndotl * diffuse : T(0);
}
template <class T>
T eval_specular_term(T rs, T ndotl, T spec, T specular) {
    return ndotl > T(0) ? rs * spec * specular : T(0);
}
template <class T>
T eval_term(T rd, T rs, T ndotl, T spec, T diffuse, T specular) {
    return eval_diffuse_term(rd, ndotl, diffuse) + eval_specular_term(rs, ndotl, spec, specular);
}

inline Color eval_term(const Color& rd, const Color& rs, float ndotl, float spec, const Color& intensity) {
    return {eval_term(rd.r, rs.r, ndotl, spec, intensity.r), eval_term(rd.g, rs.g, ndotl, spec, intensity.g),
            eval_term(rd.b, rs.b, ndotl, spec, intensity.b)};
}

template <int N>
Channels<N> eval_term(const Channels<N>& rd, const Channels<N>& rs, float ndotl, float spec,
                      const Channels<N>& intensity) {
    Channels<N> out;
    for (int k = 0; k < N; ++k) out.c[k] = eval_term(rd.c[k], rs.c[k], ndotl, spec, intensity.c[k]);
    return out;
}

// One light's term at one point. `specular` false skips the highlight (the
// material, or every material of the scene, has rs = 0); `h` is the half
// vector when the caller knows it (the same at every point for a
// directional light seen from infinitely far), else null.
inline Color eval_light_term(const Material& m, const vec3& n, const vec3& l, const vec3& e, const Color& intensity,
                             bool specular = true, const vec3* h = nullptr) {
    const bool blinn = m.highlight == Highlight::blinn;
    const float ndotl = glm::dot(n, l);
    const float cosine = blinn && h ? glm::dot(n, *h) : highlight_cosine(blinn, n, l, e);
    const float lobe = eval_lobe(ndotl, cosine, m.shininess, has_highlight(m, specular));
    return eval_term(m.diffuse, m.specular, ndotl, lobe, intensity);
}

}  // namespace glanz
