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

#include <algorithm>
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

// 1 − cos α between the unit vectors a and b, as |a − b|²/2: good to a
// rounding of itself however small α is, where 1 − a·b is 0 for every α
// below 3e-4 (0.02°).
inline float versine_between(const vec3& a, const vec3& b) {
    const vec3 d = a - b;
    return 0.5f * glm::dot(d, d);
}

// The lecture's spot factor for x = 1 − cos α: 0 outside the cone
// (x > 1 − cos Θ), cosⁿα inside, as (1 − x)ⁿ = exp(n·log1p(−x)). cos α
// rounded to float before a power of 1e5 would give steps (a plateau of 1
// where the truth falls to 0.92).
inline float spot_factor(float x, float cutoff_versine, float exponent) {
    if (x > cutoff_versine) return 0.f;
    // Inside the cone x ≤ 1 − cos Θ ≤ 1 (Θ ≤ 90°). At x = 1 (only with
    // Θ = 90°) the edge gets 0ⁿ, and 1 for n = 0, the limit from inside.
    if (exponent == 0.f) return 1.f;
    return std::exp(exponent * std::log1p(-x));
}

// KHR_lights_punctual's recommended angular attenuation between the inner
// angle θi and the outer angle θo, interpolated in the cosine and squared:
//     t = clamp((cos α − cos θo) / max(0.001, cos θi − cos θo), 0, 1),   factor t²
// (the 0.001 keeps a cone with θi = θo a steep step instead of a division by 0).
inline float spot_cone(float cos_alpha, float cos_inner, float cos_outer) {
    const float t = std::clamp((cos_alpha - cos_outer) / std::max(0.001f, cos_inner - cos_outer), 0.f, 1.f);
    return t * t;
}

// KHR_lights_punctual's recommended window on top of the falloff for a
// light of `range` r, at distance d:
//     w = clamp(1 − (d/r)⁴, 0, 1)
// 1 at the light, 0 from d = r on. Taken with inv_range = 1/r, or 0 for no
// range, where it is exactly 1: the lane loops keep no branch.
inline float range_window(float d, float inv_range) {
    const float x = d * inv_range, x2 = x * x;
    return std::clamp(1.f - x2 * x2, 0.f, 1.f);
}

inline float inverse_range(float range) { return range > 0.f ? 1.f / range : 0.f; }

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

// A point light at q with falloff coefficients k (falloff_coefficients) and
// the range window's inv_range (inverse_range).
inline bool sample_point_light(const vec3& q, const Color& intensity, const vec3& k, float inv_range, const vec3& p,
                               LightSample& out) {
    const bool ok = direction_towards(q, p, out.l, out.distance);
    // Accepted values can overflow (3e38 near the light, kc flushed to 0):
    // the light saturates as sums do, rather than going dark.
    out.factor = eval_falloff(k, out.distance) * range_window(out.distance, inv_range);
    out.intensity = saturate_finite(intensity * out.factor);
    return ok;
}

inline bool sample_light(const PointLight& pl, const vec3& p, LightSample& out) {
    out.shadows = pl.shadows;
    return sample_point_light(pl.position, pl.intensity, falloff_coefficients(pl.falloff), inverse_range(pl.range), p, out);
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
    const float x = versine_between(-out.l, sl.direction);
    float s = spot_factor(x, sl.cutoff_versine, sl.exponent);
    if (sl.smooth_cone) s *= spot_cone(1.f - x, sl.cos_inner, 1.f - sl.cutoff_versine);
    if (s == 0.f) return false;
    out.factor = s * eval_falloff(sl.falloff, out.distance) * range_window(out.distance, inverse_range(sl.range));
    if (out.factor == 0.f) return false;
    out.intensity = saturate_finite(sl.intensity * out.factor);
    out.shadows = sl.shadows;
    return true;
}

bool sample_light(const GoniometricLight& gl, const vec3& p, LightSample& out);

inline bool sample_light(const Light& light, const vec3& p, LightSample& out) {
    return std::visit([&](const auto& l) { return sample_light(l, p, out); }, light);
}

}  // namespace glanz
