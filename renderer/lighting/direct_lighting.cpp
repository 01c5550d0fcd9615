#include "lighting/direct_lighting.h"

#include "lighting/area_estimators.h"

#include "lighting/light_sample.h"
#include "lighting/lighting_model.h"
#include "lighting/shade_lanes.h"
#include "lighting/visibility.h"

namespace glanz {

namespace {

constexpr int W = packet_width;

// Where light j reaches the packet: direction, distance and intensity per
// lane, ok[i] = 0 where it delivers nothing.
struct LightLanes {
    Vec3Lanes l;
    float distance[W];
    ColorLanes intensity;
    int ok[W];
};

template <class L>
void sample_lanes(const L& light, const ShadeLanes& s, LightLanes& out) {
    for (int i = 0; i < W; ++i) {
        LightSample ls;
        const bool ok = sample_light(light, s.p[i], ls);
        out.ok[i] = s.active[i] & ok;
        out.l.set(i, ls.l);
        out.distance[i] = ls.distance;
        out.intensity.set(i, ls.intensity);
    }
}

// Point lights, the common case, with the falloff's coefficients taken
// once: the lane loop then has no branch.
void sample_lanes(const PointLight& light, const ShadeLanes& s, LightLanes& out) {
    const vec3 k = falloff_coefficients(light.falloff);
    for (int i = 0; i < W; ++i) {
        LightSample ls;
        const bool ok = sample_point_light(light.position, light.intensity, k, s.p[i], ls);
        out.ok[i] = s.active[i] & ok;
        out.l.set(i, ls.l);
        out.distance[i] = ls.distance;
        out.intensity.set(i, ls.intensity);
    }
}

// n·l and the highlight's cosine (r·e, or n·h with h from `half` when the
// half vector is the same at every point, else per lane).
template <bool fixed_half>
void lane_cosines(const ShadeLanes& s, const LightLanes& ll, const vec3& half, float* ndotl, float* cosine) {
    for (int i = 0; i < W; ++i) {
        const vec3 n = s.n[i], l = ll.l[i], e = s.e[i];
        ndotl[i] = ll.ok[i] ? glm::dot(n, l) : 0.f;
        const float blinn = fixed_half ? glm::dot(n, half) : blinn_cosine(n, l, e);
        cosine[i] = s.blinn[i] ? blinn : phong_cosine(n, l, e);
    }
}

// One light's terms at the active points, with its shadow rays as one
// packet. Templated on the light type so that the lane loops have no type
// dispatch in them; each loop does one step for all lanes, with selects
// instead of branches where it can, so that it becomes SIMD code.
template <class L>
void add_light(const LightingContext& ctx, const L& light, const vec3* half, const ShadeLanes& s, bool shadows,
               ColorLanes& out, Color* share, LightingCounts& counts) {
    LightLanes ll;
    sample_lanes(light, s, ll);

    float ndotl[W], cosine[W];
    if (half) lane_cosines<true>(s, ll, *half, ndotl, cosine);
    else lane_cosines<false>(s, ll, vec3(0.f), ndotl, cosine);
    // The power, one lane at a time: only where a highlight can show.
    float spec[W];
    for (int i = 0; i < W; ++i) spec[i] = eval_lobe(ndotl[i], cosine[i], s.shininess[i], s.has_specular[i] != 0);
    for (int i = 0; i < W; ++i) counts.highlights += std::uint64_t((s.has_specular[i] != 0) & (ndotl[i] > 0.f));

    // The term per channel (without a highlight rs is 0 and adds an exact 0).
    ColorLanes term;
    for (int i = 0; i < W; ++i) {
        term.r[i] = eval_term(s.diffuse.r[i], s.specular.r[i], ndotl[i], spec[i], ll.intensity.r[i]);
        term.g[i] = eval_term(s.diffuse.g[i], s.specular.g[i], ndotl[i], spec[i], ll.intensity.g[i]);
        term.b[i] = eval_term(s.diffuse.b[i], s.specular.b[i], ndotl[i], spec[i], ll.intensity.b[i]);
    }

    if (shadows && light.shadows) {
        ShadowPacket packet;
        for (int i = 0; i < W; ++i) {
            const vec3 l = ll.l[i], ng = s.ng[i];
            const bool nonzero = (term.r[i] != 0.f) | (term.g[i] != 0.f) | (term.b[i] != 0.f);
            const bool behind = blocked_by_surface(ng, l, s.lifted[i] != 0);
            term.r[i] = behind ? 0.f : term.r[i];
            term.g[i] = behind ? 0.f : term.g[i];
            term.b[i] = behind ? 0.f : term.b[i];
            const vec3 o = shadow_origin(s.p_shadow[i], s.p_error[i], ng, l);
            packet.set(i, nonzero & !behind, o, segment_to_light(s.p[i], l, ll.distance[i], o));
        }
        if (packet.trace(*ctx.accel, ctx.coherent, counts.shadow_rays))
            for (int i = 0; i < W; ++i) {
                const bool blocked = packet.blocked(i);
                term.r[i] = blocked ? 0.f : term.r[i];
                term.g[i] = blocked ? 0.f : term.g[i];
                term.b[i] = blocked ? 0.f : term.b[i];
            }
    }
    // The terms of inactive lanes are 0 (ll.ok is 0 there). A finite
    // intensity times coefficients ≤ 3e38 can overflow to +inf but never
    // become NaN here; eval_lighting saturates the sums once.
    for (int i = 0; i < W; ++i) {
        out.r[i] += term.r[i];
        out.g[i] += term.g[i];
        out.b[i] += term.b[i];
    }
    if (share)
        for (int i = 0; i < W; ++i) share[i] = saturate_finite(term[i]);
}

}  // namespace

std::vector<vec3> make_constant_half_vectors(const std::vector<Light>& lights, const vec3& e) {
    std::vector<vec3> out(lights.size(), vec3(0.f));
    for (std::size_t j = 0; j < lights.size(); ++j)
        if (const auto* d = std::get_if<DirectionalLight>(&lights[j]))
            if (vec3 h; half_vector(-d->direction, e, h)) out[j] = h;
    return out;
}

void eval_lighting(const LightingContext& ctx, const ShadeLanes& s, bool shadows, ColorLanes& out, Color* per_light,
                   LightingCounts& counts) {
    const Color ia = ctx.ambient;
    for (int i = 0; i < W; ++i) {
        out.r[i] = s.active[i] ? s.ambient.r[i] * ia.r : 0.f;
        out.g[i] = s.active[i] ? s.ambient.g[i] * ia.g : 0.f;
        out.b[i] = s.active[i] ? s.ambient.b[i] * ia.b : 0.f;
    }

    const std::span<const Light> lights = ctx.lights;
    for (std::size_t j = 0; j < lights.size(); ++j) {
        Color* share = per_light ? per_light + j * W : nullptr;
        std::visit(
            [&](const auto& light) {
                using L = std::decay_t<decltype(light)>;
                if constexpr (std::is_same_v<L, AreaLight>) {
                    // The integral over the emitter at all lanes at once.
                    const AreaEvalOptions opt{packet_width, false, ctx.specular};
                    std::uint32_t seeds[W];
                    for (int i = 0; i < W; ++i) seeds[i] = make_area_seed(s.pixel[i], s.sample[i], std::uint32_t(j));
                    ColorLanes c;
                    eval_area_light(light, s, seeds, shadows ? ctx.accel : nullptr, opt, c, counts);
                    for (int i = 0; i < W; ++i) {
                        if (!s.active[i]) {
                            if (share) share[i] = Color(0.f);
                            continue;
                        }
                        const Color ci = saturate_finite(c[i]);
                        out.set(i, out[i] + ci);
                        if (share) share[i] = ci;
                    }
                } else if constexpr (std::is_same_v<L, AmbientLight>) {
                    if (share)
                        for (int i = 0; i < W; ++i)
                            share[i] = s.active[i] ? saturate_finite(s.ambient[i] * light.intensity) : Color(0.f);
                } else {
                    const vec3* half = nullptr;
                    if (j < ctx.constant_half.size() && ctx.constant_half[j] != vec3(0.f)) half = &ctx.constant_half[j];
                    add_light(ctx, light, half, s, shadows, out, share, counts);
                }
            },
            lights[j]);
    }
    // Sums of extreme but accepted values overflow to +inf; the image must
    // stay finite (and a later 0·inf must not make a NaN).
    for (int i = 0; i < W; ++i) {
        out.r[i] = saturate_finite(out.r[i]);
        out.g[i] = saturate_finite(out.g[i]);
        out.b[i] = saturate_finite(out.b[i]);
    }
}

void eval_lighting(const LightingContext& ctx, const ShadePoint* pts, const bool* active, bool shadows,
                   Color* out, Color* per_light, LightingCounts& counts) {
    ShadeLanes s;
    clear_lanes(s);
    for (int i = 0; i < W; ++i)
        if (active[i]) set_lane(s, i, pts[i], ctx.specular);
    ColorLanes c;
    eval_lighting(ctx, s, shadows, c, per_light, counts);
    for (int i = 0; i < W; ++i)
        if (active[i]) out[i] = c[i];
}

}  // namespace glanz
