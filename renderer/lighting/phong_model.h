#pragma once
// The lecture's local lighting model for one light:
//   (rd·max(0, n·l) + rs·spec) · I_j,
//   spec = max(0, r·e)^p (Phong) or max(0, n·h)^q (Blinn-Phong), h = (l+e)/|l+e|,
// with the specular term counted only where the light is in front (n·l > 0),
// as in OpenGL. n, l, e are unit vectors; e points to the viewer.
#include "core/color.h"
#include "core/math.h"
#include "scene/material.h"

namespace glanz {

// max(0, x)^p that is finite and in [0, 1] for every p ≥ 0 and every x,
// including x = ±0, x = 1 ± 1 ulp and NaN-free inputs at huge p.
inline float lobe_power(float x, float p) {
    if (!(x > 0.f)) return 0.f;  // outside the lobe (also catches −0)
    if (x >= 1.f) return 1.f;    // 1 + ulp from rounding is still the peak
    if (p == 0.f) return 1.f;
    return std::pow(x, p);
}

// The unit half vector of l and e, or false when l = −e (no half vector: the
// highlight is then taken as zero, which is also its limit from n·l > 0).
// On false, h is not meaningful; no branch, so that lane loops vectorise.
inline bool half_vector(const vec3& l, const vec3& e, vec3& h) {
    const vec3 s = l + e;
    const float len2 = glm::dot(s, s);
    h = s / std::sqrt(len2);
    return len2 > 1e-12f;
}

// The cosines the highlight raises to the shininess: r·e (Phong) and n·h
// (Blinn-Phong), the latter 0 where l = −e leaves no half vector.
inline float phong_cosine(const vec3& n, const vec3& l, const vec3& e) { return glm::dot(reflect_about(l, n), e); }
inline float blinn_cosine(const vec3& n, const vec3& l, const vec3& e) {
    vec3 h;
    const bool ok = half_vector(l, e, h);
    return ok ? glm::dot(n, h) : 0.f;
}

// `h` is the half vector when the caller knows it (it is the same for every
// point of a directional light seen from infinitely far), else null.
inline float specular_cosine(Highlight highlight, const vec3& n, const vec3& l, const vec3& e, const vec3* h = nullptr) {
    if (highlight == Highlight::phong) return phong_cosine(n, l, e);
    return h ? glm::dot(n, *h) : blinn_cosine(n, l, e);
}

inline float eval_specular(const Material& m, const vec3& n, const vec3& l, const vec3& e, const vec3* h = nullptr) {
    return lobe_power(specular_cosine(m.highlight, n, l, e, h), m.shininess);
}

// One light's term; `specular` false skips the highlight (the material, or
// every material of the scene, has rs = 0).
inline Color eval_light_term(const Material& m, const vec3& n, const vec3& l, const vec3& e,
                             const Color& intensity, bool specular = true, const vec3* h = nullptr) {
    const float ndotl = glm::dot(n, l);
    if (!(ndotl > 0.f)) return Color{0.f};
    Color c = m.diffuse * ndotl;
    if (specular) c += m.specular * eval_specular(m, n, l, e, h);
    return c * intensity;
}

}  // namespace glanz
