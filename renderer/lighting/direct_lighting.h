#pragma once
// The lighting model at up to packet_width points at once, with shadow rays
// traced as one packet per light:
//   I = ra·Ia + Σ_j (rd·max(0, n·l_j) + rs·spec_j) · I_j(p) · V_j(p)
#include "accel/accel.h"
#include "scene/material.h"
#include "scene/scene.h"

#include <cstdint>
#include <vector>

namespace glanz {

// A point where the model is evaluated.
// No default member values: arrays of these sit on the hot path, and every
// maker (shading/surface.h, the vertex cache) sets every field.
struct ShadePoint {
    vec3 p;        // position
    vec3 p_error;  // bound on the rounding error of p (see core/ray_offset.h)
    vec3 ng;       // geometric normal, on the viewer's side for two-sided surfaces
    vec3 n;        // shading normal (unit)
    vec3 e;        // unit vector towards the viewer
    vec3 p_shadow; // where shadow rays start (p, or p lifted by the terminator offset)
    bool lifted;   // p_shadow is lifted: let the shadow ray, not ng, decide the light's side
    const Material* material;
    // Which pixel (or vertex) and sample this point is: the seed of area-light
    // sampling, so random numbers depend on these alone.
    std::uint32_t pixel, sample;
};

struct LightingContext {
    std::span<const Light> lights;
    const Accel* accel = nullptr;  // null: no shadows
    Color ambient{0.f};     // Σ Ia
    bool specular = true;   // plan: some material has rs > 0
    bool coherent = true;   // shadow packets from neighbouring pixels
    // Per light: the half vector h = (l + e)/|l + e| where it is the same at
    // every point — a directional light seen by an orthographic (infinitely
    // distant) viewer — computed once per frame, as the lecture suggests;
    // (0, 0, 0) where it varies. Empty: none precomputed.
    std::vector<vec3> constant_half;
};

// The half vectors that are constant over the frame for `lights` seen along
// the fixed view vector `e`, in the layout of LightingContext::constant_half.
std::vector<vec3> make_constant_half_vectors(const std::vector<Light>& lights, const vec3& e);

struct ShadeLanes;  // lighting/shade_lanes.h

// Evaluates the model at the points whose active[i] is true. out[i] receives
// the total; when per_light is not null, per_light[j·packet_width + i] gets
// light j's share (the ambient light's share is ra·Ia). `shadows` false
// skips visibility (as a rasterizer does). Adds the shadow rays it traced to
// shadow_rays.
void eval_lighting(const LightingContext& ctx, const ShadePoint* points, const bool* active, bool shadows,
                   Color* out, Color* per_light, std::uint64_t& shadow_rays);

struct ColorLanes;

// The same at the active lanes of a packet laid out as arrays, which is how
// the render loop hands over its hits; the inactive lanes of `out` get 0.
void eval_lighting(const LightingContext& ctx, const ShadeLanes& lanes, bool shadows, ColorLanes& out,
                   Color* per_light, std::uint64_t& shadow_rays);

}  // namespace glanz
