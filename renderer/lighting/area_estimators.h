#pragma once
// What an area light delivers at one shading point: the lecture's model
// integrated over the emitter,
//   rd·L·∫ max(0, n·ω) V(ω) dω  +  rs·L·∫ spec(ω) V(ω) dω,
//   spec(ω) = max(0, ω·r)^p with r = reflect(e, n)     (Phong, = max(0, reflect(ω, n)·e)^p)
//           = max(0, n·h)^q with h = (ω + e)/|ω + e|   (Blinn-Phong),
// the specular term counted only where n·ω > 0, as for point lights.
//
// The strategies (AreaLight::sampling), with N = AreaLight::samples:
//   uniform      N independent uniform points on the area, pdf converted to
//                solid angle. Unbiased.
//   stratified   the same on a jittered m×m grid over the area, m = ⌈√N⌉, so
//                m² ≥ N samples are taken. Unbiased.
//   solid_angle  N independent directions uniform in the solid angle: Ureña's
//                spherical rectangles for rectangular quads, Arvo's spherical
//                triangles for triangles and mesh triangles; area sampling
//                where is_stable() says the map is inaccurate, for sheared
//                parallelograms and for disks. Unbiased.
//   sobol        as solid_angle, driven by N Owen-scrambled Sobol points
//                (best for N a power of two). Unbiased: each scrambled point
//                is uniform.
//   analytic     the exact unshadowed integral: Lambert's formula on the
//                polygon clipped to the horizon, Arvo's moment for Phong
//                (integer p ≤ 1024 in closed form, else the edge quadrature
//                of eval_polygon_moment_fractional). A disk is integrated as
//                its area-preserving polygon of disk_polygon_segments sides
//                (relative error < 3e-7 above the horizon, < 3e-6 across
//                it; see area_light.h). Blinn-Phong has no closed form:
//                its specular term is estimated from the N sobol samples
//                (unbiased). With shadows each exact term T is multiplied by
//                Heitz et al.'s (2018) ratio Σ f·V/pdf / Σ f/pdf over the N
//                sobol samples (f the unshadowed integrand of that term):
//                exact where the samples are all visible (the ratio is 1) or
//                all blocked (0). It is biased, O(1/N), and consistent: both
//                sums converge, so the ratio tends to ∫fV / ∫f. A term none
//                of whose samples has f > 0 (a narrow highlight) takes the
//                diffuse ratio; with no weighted sample at all it stays
//                unshadowed (no evidence of a shadow).
//   adaptive     (AreaLight::adaptive, analytic only; on by default) N is a
//                budget: a point stops after its first `pilot` Sobol samples
//                (default 4, a net spread over the light) when they and 8
//                probe rays to points evenly spaced along the light's
//                outline (from a random start; a disk's polygon, none for
//                a mesh) all agree: every one with weight visible, or every
//                one blocked. Its ratio is then 1 or 0, which all N samples
//                agreeing would give too, and the probes only decide.
//                Biased where a partial shadow is missed by all of them
//                (a small shadow inside the light, a sliver at its edge
//                between two probes): such a point is counted fully lit or
//                fully dark, an error of at most its missed share. With
//                `unbiased` an agreeing point goes on with probability 1/8
//                and adds 8 × what the other samples change, so that its
//                expectation is that of all N samples. A point whose
//                highlight is sampled (Blinn-Phong) takes all N. Where
//                sampling by area is within a factor 30 of sampling by
//                solid angle over the whole light, seen from the point
//                (nearly_uniform_by_area with spread 30), the samples of
//                the ratio are the same Sobol points mapped by area,
//                which is several times cheaper; the ratio, a weighted
//                share of visible samples, pays for the weights' spread
//                only in variance, and only in a penumbra.
// Every strategy shares the 24-bit quantisation of its random numbers, a
// bias of order 2^-24 that is ignored above.
//
// Mesh emitters pick a triangle with probability proportional to its area.
// Each shape's sampling and exact integrals are in emitter_shapes.h.
// Visibility is the point-like lights' (visibility.h): with shadows, a
// sample behind the geometric normal ng is blocked by the surface itself
// (V = 0, no ray) unless the shadow origin is lifted (ShadePoint::lifted):
// then the ray decides. Shadow rays start at shadow_origin and end short of
// the sampled point by the gap of its segment (AreaSegments, visibility.h).
#include "accel/accel.h"
#include "scene/area_light.h"
#include "lighting/direct_lighting.h"

#include <cstdint>

namespace glanz {

// The seed of one light's samples at one pixel sample: a hash of the three
// indices, so neighbouring pixels, samples and lights get independent sets.
std::uint32_t make_area_seed(std::uint32_t pixel, std::uint32_t sample, std::uint32_t light);

// Probe rays along a light's outline, for the adaptive estimator: spaced an
// eighth of the outline apart, they see the edge of a round shadow entering
// a unit square light over about 1 % of its area (a circular segment whose
// chord is at least half a side), where a pilot of 4 points sees about 25 %.
inline constexpr int area_probes = 8;

struct AreaEvalOptions {
    // Shadow rays per Accel::occluded call, 1 … packet_width; the result does
    // not depend on it (the same bits), only the speed does.
    int lanes = packet_width;
    // Embree's coherent traversal was measured slower (by a third, on the
    // ray part) for packets of one point's samples, whose lanes share an
    // origin but fan out over the light, and no faster for the render's
    // packets of neighbouring points' samples, so it is off by default.
    bool coherent = false;
    bool specular = true;  // plan: false when no material has rs > 0
    int source = 0;        // the light's index, for the spectral tables (shade_lanes.h)
};

struct AreaResult {
    Color color{0.f};          // diffuse + specular, no ambient
    std::uint64_t shadow_rays = 0;
};

// The light's contribution at `sp` (every field set). `accel` null (or
// light.shadows false) means unshadowed. A planar emitter that is in the
// Accel (to be seen) never shadows itself (see AreaSegments).
AreaResult eval_area_light(const AreaLight& light, const ShadePoint& sp, std::uint32_t seed, const Accel* accel,
                           const AreaEvalOptions& options = {});

// The same at every active lane of `lanes` at once, lane i with seeds[i],
// into out[i] (0 at the inactive lanes), adding the shadow rays traced to
// shadow_rays. The lanes take their samples in step, so that the shadow rays
// of sample k of all lanes share packets; each lane's sums are accumulated
// in its own sample order, so out[i] has the bits eval_area_light gives at
// that lane's point alone. Only the material of lanes.material is read, not
// the lanes' copies of its coefficients.
// In N channels (GLANZ_FOR_CHANNEL_COUNTS).
template <int N>
void eval_area_light(const AreaLight& light, const ShadeLanesN<N>& lanes, const std::uint32_t* seeds,
                     const Accel* accel, const AreaEvalOptions& options, ChannelLanes<N>& out,
                     LightingCounts& counts);

}  // namespace glanz
