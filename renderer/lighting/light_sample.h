#pragma once
// What one light delivers at a surface point, before visibility: the
// direction l towards the light, the distance (infinite for directional
// lights) and I_j(p) = intensity · spot factor · falloff.
//
// One overload per light type, inline, so that a caller can dispatch on the
// type once per light (std::visit) and sample many points without a branch
// on the type per point.
#include "lighting/falloff.h"
#include "scene/light.h"

#include <cmath>

namespace glanz {

struct LightSample {
    vec3 l{0.f};          // unit, from the point towards the light
    float distance = 0;   // to the light; +inf for directional lights
    Color intensity{0.f}; // I_j(p)
    // What the light's colour was multiplied by (spot factor, falloff,
    // candela): a spectral frame applies it to the light's spectrum.
    float factor = 1;
    bool shadows = false;
};

// The lecture's spot factor for cos α: 0 outside the cone, cosⁿα inside.
inline float spot_factor(float cos_alpha, float cos_cutoff, float exponent) {
    if (cos_alpha < cos_cutoff) return 0.f;
    // Inside the cone cos α ≥ cos Θ ≥ 0 (Θ ≤ 90°). At cos α = 0 (only with
    // Θ = 90°) the edge gets 0ⁿ, and 1 for n = 0, the limit from inside.
    if (exponent == 0.f) return 1.f;
    return std::pow(cos_alpha, exponent);
}

// Direction and distance to a light at q; false when p is at q (or so close
// that the direction is lost, e.g. a squared distance flushed to zero). On
// false, l and d are not meaningful. No branches: see eval_falloff.
inline bool direction_towards(const vec3& q, const vec3& p, vec3& l, float& d) {
    const vec3 v = q - p;
    const float d2 = glm::dot(v, v);
    d = std::sqrt(d2);
    l = v * (1.f / d);
    return d2 > std::numeric_limits<float>::min() && d2 <= std::numeric_limits<float>::max();
}

// Each returns false when the light delivers nothing at p (outside the spot
// cone or the table, at distance zero, or an ambient light, which has no
// direction and is the model's ra·Ia term).
inline bool sample_light(const AmbientLight&, const vec3&, LightSample&) { return false; }

// A point light at q with falloff coefficients k (falloff_coefficients).
inline bool sample_point_light(const vec3& q, const Color& intensity, const vec3& k, const vec3& p, LightSample& out) {
    const bool ok = direction_towards(q, p, out.l, out.distance);
    // Accepted values can overflow (3e38 near the light, kc flushed to 0):
    // the light saturates as sums do, rather than going dark.
    out.factor = eval_falloff(k, out.distance);
    out.intensity = saturate_finite(intensity * out.factor);
    return ok;
}

inline bool sample_light(const PointLight& pl, const vec3& p, LightSample& out) {
    out.shadows = pl.shadows;
    return sample_point_light(pl.position, pl.intensity, falloff_coefficients(pl.falloff), p, out);
}

inline bool sample_light(const DirectionalLight& dl, const vec3&, LightSample& out) {
    out.l = -dl.direction;
    out.distance = std::numeric_limits<float>::infinity();
    out.intensity = dl.intensity;
    out.factor = 1;
    out.shadows = dl.shadows;
    return true;
}

inline bool sample_light(const SpotLight& sl, const vec3& p, LightSample& out) {
    if (!direction_towards(sl.position, p, out.l, out.distance)) return false;
    const float s = spot_factor(glm::dot(-out.l, sl.direction), sl.cos_cutoff, sl.exponent);
    if (s == 0.f) return false;
    out.factor = s * eval_falloff(sl.falloff, out.distance);
    out.intensity = saturate_finite(sl.intensity * out.factor);
    out.shadows = sl.shadows;
    return true;
}

bool sample_light(const GoniometricLight& gl, const vec3& p, LightSample& out);

inline bool sample_light(const Light& light, const vec3& p, LightSample& out) {
    return std::visit([&](const auto& l) { return sample_light(l, p, out); }, light);
}

}  // namespace glanz
