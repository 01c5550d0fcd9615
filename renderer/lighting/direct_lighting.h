#pragma once
// The lighting model at up to packet_width points at once, with shadow rays
// traced as one packet per light:
//   I = ra·Ia + Σ_j (rd·max(0, n·l_j) + rs·spec_j) · I_j(p) · V_j(p)
#include "accel/accel.h"
#include "core/channels.h"
#include "lighting/shade_point.h"
#include "scene/material.h"
#include "scene/scene.h"

#include <cstdint>
#include <type_traits>
#include <vector>

namespace glanz {

// What the lighting model did, for the stats: the shadow rays it traced, and
// the highlight lobes it evaluated (only for surfaces with rs > 0 lit from in
// front: a scene without specular evaluates none).
struct LightingCounts {
    std::uint64_t shadow_rays = 0;
    std::uint64_t highlights = 0;
    std::uint64_t vertex_evaluations = 0;  // vertices lit outside the vertex cache (spectral frames)

    LightingCounts& operator+=(const LightingCounts& o) {
        shadow_rays += o.shadow_rays;
        highlights += o.highlights;
        vertex_evaluations += o.vertex_evaluations;
        return *this;
    }
};

struct LightingContext {
    std::span<const Light> lights;
    const Accel* accel = nullptr;  // null: no shadows
    Color ambient{0.f};     // Σ Ia
    bool specular = true;   // plan: some material has rs > 0
    bool coherent = true;   // shadow packets from neighbouring pixels
    std::uint32_t seed_key = 0;  // core/sequence.h: the frame's seed, for area-light samples
    // Per light: the half vector h = (l + e)/|l + e| where it is the same at
    // every point — a directional light seen by an orthographic (infinitely
    // distant) viewer — computed once per frame, as the lecture suggests;
    // (0, 0, 0) where it varies. Empty: none precomputed.
    std::vector<vec3> constant_half;
    // The highlight's view vector where it is not the points' own e (their
    // direction to the camera: the eye for perspective rays and vertices,
    // −forward for orthographic ones): OpenGL's infinite viewer with a
    // perspective camera (e = view_axis everywhere) or its local viewer with
    // an orthographic one (e towards view_eye). Facing is decided before,
    // by the points' own e, as a rasterizer decides it by winding.
    enum class View { own, infinite, local } view = View::own;
    vec3 view_axis{0, 0, 1};  // unit, towards the viewer at infinity
    vec3 view_eye{0.f};       // the local viewer
};

// The half vectors that are constant over the frame for `lights` seen along
// the fixed view vector `e`, in the layout of LightingContext::constant_half.
std::vector<vec3> make_constant_half_vectors(const std::vector<Light>& lights, const vec3& e);

// lighting/shade_lanes.h: a packet's points with their materials in N
// colour channels, and N channels per lane; RGB is N = 3.
template <int N>
struct ShadeLanesN;
template <int N>
struct ChannelLanes;
using ShadeLanes = ShadeLanesN<3>;
using ColorLanes = ChannelLanes<3>;

// Evaluates the model in N channels at the points whose active[i] is true.
// out[i] receives the total; when per_light is not null,
// per_light[j·packet_width + i] gets light j's share (the ambient light's
// share is ra·Ia). `shadows` false skips visibility (as a rasterizer does).
// Adds what it did to `counts`. With `secondary`, the point-like lights'
// highlights go there and the rest (emission, ambient, diffuse, area
// lights) to `out`: OpenGL's GL_SEPARATE_SPECULAR_COLOR, for vertex colours
// that are clamped apart. Instantiated for N = 3 (RGB); N is taken from
// `out` (per_light may be a plain nullptr). The lanes version is
// instantiated for every GLANZ_FOR_CHANNEL_COUNTS.
template <int N>
void eval_lighting(const LightingContext& ctx, const ShadePoint* points, const bool* active, bool shadows,
                   Channels<N>* out, std::type_identity_t<Channels<N>>* per_light, LightingCounts& counts,
                   std::type_identity_t<Channels<N>>* secondary = nullptr);

// The same at the active lanes of a packet laid out as arrays, which is how
// the render loop hands over its hits; the inactive lanes of `out` get 0.
template <int N>
void eval_lighting(const LightingContext& ctx, const ShadeLanesN<N>& lanes, bool shadows, ChannelLanes<N>& out,
                   std::type_identity_t<Channels<N>>* per_light, LightingCounts& counts,
                   std::type_identity_t<ChannelLanes<N>>* secondary = nullptr);

}  // namespace glanz
