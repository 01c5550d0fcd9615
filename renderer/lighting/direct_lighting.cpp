#include "lighting/direct_lighting.h"

#include "core/sequence.h"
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
template <int N>
struct LightLanes {
    Vec3Lanes l;
    float distance[W];
    float factor[W];  // the falloff and spot factor the intensity carries
    ChannelLanes<N> intensity;
    ChannelLanes<N> specular;  // the highlight's colour with the same factor, where the light has its own (RGB)
    int ok[W];
};

// A light with a specular colour of its own (GL_SPECULAR ≠ GL_DIFFUSE):
// that colour times each lane's factor. RGB only (the loader's rule).
template <class L, int N>
bool specular_lanes(const L& light, LightLanes<N>& out) {
    if constexpr (N == 3 && requires { light.specular; }) {
        if (!light.specular) return false;
        for (int i = 0; i < W; ++i) out.specular.set(i, to_channels(saturate_finite(*light.specular * out.factor[i])));
        return true;
    }
    return false;
}

// The intensities of a spectral frame: the light's spectrum at every lane's
// wavelengths times the lane's factor, in one loop over the lanes.
template <int N>
void spectral_intensity(int source, const ShadeLanesN<N>& s, const float* factor, LightLanes<N>& out) {
    if constexpr (N != 3) {
        spectral_lanes(s, s.colors->light0 + source, factor, out.intensity.c);
        for (int k = 0; k < N; ++k)
            for (int i = 0; i < W; ++i) out.intensity.c[k][i] = saturate_finite(out.intensity.c[k][i]);
    }
}

template <class L, int N>
void sample_lanes(const L& light, int source, const ShadeLanesN<N>& s, LightLanes<N>& out) {
    float factor[W];
    for (int i = 0; i < W; ++i) {
        LightSample ls;
        const bool ok = sample_light(light, s.p[i], ls);
        out.ok[i] = s.active[i] & ok;
        out.l.set(i, ls.l);
        out.distance[i] = ls.distance;
        factor[i] = out.factor[i] = ls.factor;
        if constexpr (N == 3) out.intensity.set(i, to_channels(ls.intensity));
    }
    spectral_intensity(source, s, factor, out);
}

// Point lights, the common case, with the falloff's coefficients taken
// once: the lane loop then has no branch.
template <int N>
void sample_lanes(const PointLight& light, int source, const ShadeLanesN<N>& s, LightLanes<N>& out) {
    const vec3 k = falloff_coefficients(light.falloff);
    const float inv_range = inverse_range(light.range);
    float factor[W];
    for (int i = 0; i < W; ++i) {
        LightSample ls;
        const bool ok = sample_point_light(light.position, light.intensity, k, inv_range, s.p[i], ls);
        out.ok[i] = s.active[i] & ok;
        out.l.set(i, ls.l);
        out.distance[i] = ls.distance;
        factor[i] = out.factor[i] = ls.factor;
        if constexpr (N == 3) out.intensity.set(i, to_channels(ls.intensity));
    }
    spectral_intensity(source, s, factor, out);
}

// n·l and the highlight's cosine (r·e, or n·h with h from `half` when the
// half vector is the same at every point, else per lane).
template <bool fixed_half, int N>
void lane_cosines(const ShadeLanesN<N>& s, const LightLanes<N>& ll, const vec3& half, float* ndotl, float* cosine) {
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
// With `secondary`, the highlight goes there and the rest to `out`
// (GL_SEPARATE_SPECULAR_COLOR); else both to `out`.
template <class L, int N>
void add_light(const LightingContext& ctx, const L& light, int source, const vec3* half, const ShadeLanesN<N>& s,
               bool shadows, ChannelLanes<N>& out, Channels<N>* share, LightingCounts& counts,
               ChannelLanes<N>* secondary) {
    LightLanes<N> ll;
    sample_lanes(light, source, s, ll);
    const bool own_specular = specular_lanes(light, ll);

    float ndotl[W], cosine[W];
    if (half) lane_cosines<true>(s, ll, *half, ndotl, cosine);
    else lane_cosines<false>(s, ll, vec3(0.f), ndotl, cosine);
    // The lobe as eval_lobe gives it: first every lane but those that need
    // the power, in one loop over all lanes, then the power one lane at a
    // time where a highlight shows (a packet on a matte surface has none).
    float spec[W];
    int power[W];
    for (int i = 0; i < W; ++i) {
        const float x = cosine[i];
        const bool lobe = (s.has_specular[i] != 0) & (ndotl[i] > 0.f);
        const bool peak = (s.raw_normal[i] == 0) & (x >= 1.f);
        const bool one = lobe & ((s.shininess[i] == 0.f) | ((x > 0.f) & peak));
        power[i] = lobe & (s.shininess[i] != 0.f) & (x > 0.f) & !peak;
        spec[i] = one ? 1.f : 0.f;
    }
    for (int i = 0; i < W; ++i)
        if (power[i]) spec[i] = lobe_power(cosine[i], s.shininess[i], s.raw_normal[i] == 0);
    for (int i = 0; i < W; ++i) counts.highlights += std::uint64_t((s.has_specular[i] != 0) & (ndotl[i] > 0.f));

    // The term per channel (without a highlight rs is 0 and adds an exact 0).
    // The highlight's part apart where it is summed apart, or lit by its own
    // colour; `hi` then holds it and `term` the rest.
    ChannelLanes<N> term, hi;
    const ChannelLanes<N>& is = own_specular ? ll.specular : ll.intensity;
    if (secondary) {
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i) {
                term.c[c][i] = eval_diffuse_term(s.diffuse.c[c][i], ndotl[i], ll.intensity.c[c][i]);
                hi.c[c][i] = eval_specular_term(s.specular.c[c][i], ndotl[i], spec[i], is.c[c][i]);
            }
    } else if (own_specular) {
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i)
                term.c[c][i] = eval_term(s.diffuse.c[c][i], s.specular.c[c][i], ndotl[i], spec[i],
                                         ll.intensity.c[c][i], is.c[c][i]);
    } else {
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i)
                term.c[c][i] = eval_term(s.diffuse.c[c][i], s.specular.c[c][i], ndotl[i], spec[i], ll.intensity.c[c][i]);
    }

    if (shadows && light.shadows) {
        // Loops without branches, each one step for all lanes, so that they
        // become SIMD code (a test of `secondary` inside one keeps it scalar).
        int nonzero[W], behind[W];
        for (int i = 0; i < W; ++i) {
            int nz = 0;
            for (int c = 0; c < N; ++c) nz |= int(term.c[c][i] != 0.f);
            nonzero[i] = nz;
            behind[i] = blocked_by_surface(s.ng[i], ll.l[i], s.lifted[i] != 0);
        }
        if (secondary)
            for (int c = 0; c < N; ++c)
                for (int i = 0; i < W; ++i) nonzero[i] |= int(hi.c[c][i] != 0.f);
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i) term.c[c][i] = behind[i] ? 0.f : term.c[c][i];
        if (secondary)
            for (int c = 0; c < N; ++c)
                for (int i = 0; i < W; ++i) hi.c[c][i] = behind[i] ? 0.f : hi.c[c][i];
        ShadowPacket packet;
        for (int i = 0; i < W; ++i) {
            const vec3 l = ll.l[i];
            const vec3 o = shadow_origin(s.p_shadow[i], s.p_error[i], s.ng[i], l);
            packet.set(i, nonzero[i] & !behind[i], o, segment_to_light(s.p[i], l, ll.distance[i], o));
        }
        if (packet.trace(*ctx.accel, ctx.coherent, counts.shadow_rays)) {
            // The mask first: a per-lane test inside the channel loop keeps it scalar.
            int blocked[W];
            for (int i = 0; i < W; ++i) blocked[i] = packet.blocked(i);
            for (int c = 0; c < N; ++c)
                for (int i = 0; i < W; ++i) term.c[c][i] = blocked[i] ? 0.f : term.c[c][i];
            if (secondary)
                for (int c = 0; c < N; ++c)
                    for (int i = 0; i < W; ++i) hi.c[c][i] = blocked[i] ? 0.f : hi.c[c][i];
        }
    }
    // The light's own ambient term (GL_AMBIENT of a light): ra·Ia_j, with the
    // falloff and the spot factor but neither n·l nor a shadow ray. RGB only
    // (the loader keeps it black in spectral mode).
    if constexpr (N == 3 && requires { light.ambient; })
        if (!is_black(light.ambient)) {
            const float ia[3] = {light.ambient.r, light.ambient.g, light.ambient.b};
            for (int c = 0; c < N; ++c)
                for (int i = 0; i < W; ++i)
                    term.c[c][i] += ll.ok[i] ? s.ambient.c[c][i] * (ia[c] * ll.factor[i]) : 0.f;
        }
    // The terms of inactive lanes are 0 (ll.ok is 0 there). A finite
    // intensity times coefficients ≤ 3e38 can overflow to +inf but never
    // become NaN here; eval_lighting saturates the sums once.
    for (int c = 0; c < N; ++c)
        for (int i = 0; i < W; ++i) out.c[c][i] += term.c[c][i];
    if (secondary)
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i) secondary->c[c][i] += hi.c[c][i];
    if (share)
        for (int i = 0; i < W; ++i) share[i] = saturate_finite(secondary ? term[i] + hi[i] : term[i]);
}

}  // namespace

std::vector<vec3> make_constant_half_vectors(const std::vector<Light>& lights, const vec3& e) {
    std::vector<vec3> out(lights.size(), vec3(0.f));
    for (std::size_t j = 0; j < lights.size(); ++j)
        if (const auto* d = std::get_if<DirectionalLight>(&lights[j]))
            if (vec3 h; half_vector(-d->direction, e, h)) out[j] = h;
    return out;
}

template <int N>
void eval_lighting_own_view(const LightingContext& ctx, const ShadeLanesN<N>& s, bool shadows, ChannelLanes<N>& out,
                            Channels<N>* per_light, LightingCounts& counts, ChannelLanes<N>* secondary);

template <int N>
void eval_lighting(const LightingContext& ctx, const ShadeLanesN<N>& s, bool shadows, ChannelLanes<N>& out,
                   std::type_identity_t<Channels<N>>* per_light, LightingCounts& counts,
                   std::type_identity_t<ChannelLanes<N>>* secondary) {
    if (ctx.view == LightingContext::View::own)
        return eval_lighting_own_view(ctx, s, shadows, out, per_light, counts, secondary);
    // Another viewer than the points': a copy of the lanes with its e, so that
    // every term below (point, spot and area lights alike) sees the same one.
    ShadeLanesN<N> v = s;
    for (int i = 0; i < W; ++i)
        v.e.set(i, ctx.view == LightingContext::View::infinite ? ctx.view_axis
                                                                : normalize_or(ctx.view_eye - s.p[i], ctx.view_axis));
    eval_lighting_own_view(ctx, v, shadows, out, per_light, counts, secondary);
}

template <int N>
void eval_lighting_own_view(const LightingContext& ctx, const ShadeLanesN<N>& s, bool shadows, ChannelLanes<N>& out,
                            Channels<N>* per_light, LightingCounts& counts, ChannelLanes<N>* secondary) {
    if (secondary)
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i) secondary->c[c][i] = 0.f;
    if constexpr (N == 3) {
        // Lane by lane, the channels inside: each lane's Ia is taken once.
        // The material's emission (GL_EMISSION) starts the sum: no light
        // scales or shadows it.
        for (int i = 0; i < W; ++i) {
            const Channels<N> ia = light_channels(ctx.ambient, ambient_source, 1.f, s, i);
            for (int c = 0; c < N; ++c)
                out.c[c][i] = s.active[i] ? s.emission.c[c][i] + s.ambient.c[c][i] * ia.c[c] : 0.f;
        }
    } else {
        // Ia at every lane's wavelengths, then ra · Ia.
        float one[W];
        for (int i = 0; i < W; ++i) one[i] = 1.f;
        spectral_lanes(s, s.colors->ambient, one, out.c);
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i) out.c[c][i] = s.active[i] ? s.ambient.c[c][i] * out.c[c][i] : 0.f;
    }

    const std::span<const Light> lights = ctx.lights;
    for (std::size_t j = 0; j < lights.size(); ++j) {
        Channels<N>* share = per_light ? per_light + j * W : nullptr;
        std::visit(
            [&](const auto& light) {
                using L = std::decay_t<decltype(light)>;
                if constexpr (std::is_same_v<L, AreaLight>) {
                    // The integral over the emitter at all lanes at once.
                    const AreaEvalOptions opt{packet_width, false, ctx.specular, int(j)};
                    std::uint32_t seeds[W];
                    for (int i = 0; i < W; ++i) seeds[i] = make_area_seed(keyed(s.pixel[i], ctx.seed_key), s.sample[i], std::uint32_t(j));
                    ChannelLanes<N> c;
                    eval_area_light(light, s, seeds, shadows ? ctx.accel : nullptr, opt, c, counts);
                    for (int i = 0; i < W; ++i) {
                        if (!s.active[i]) {
                            if (share) share[i] = Channels<N>(0.f);
                            continue;
                        }
                        const Channels<N> ci = saturate_finite(c[i]);
                        out.set(i, out[i] + ci);
                        if (share) share[i] = ci;
                    }
                } else if constexpr (std::is_same_v<L, AmbientLight>) {
                    if (share)
                        for (int i = 0; i < W; ++i)
                            share[i] = s.active[i] ? saturate_finite(s.ambient[i] * light_channels(light.intensity, int(j), 1.f, s, i))
                                                   : Channels<N>(0.f);
                } else {
                    const vec3* half = nullptr;
                    if (j < ctx.constant_half.size() && ctx.constant_half[j] != vec3(0.f)) half = &ctx.constant_half[j];
                    add_light(ctx, light, int(j), half, s, shadows, out, share, counts, secondary);
                }
            },
            lights[j]);
    }
    // Sums of extreme but accepted values overflow to +inf; the image must
    // stay finite (and a later 0·inf must not make a NaN).
    for (int c = 0; c < N; ++c)
        for (int i = 0; i < W; ++i) out.c[c][i] = saturate_finite(out.c[c][i]);
    if (secondary)
        for (int c = 0; c < N; ++c)
            for (int i = 0; i < W; ++i) secondary->c[c][i] = saturate_finite(secondary->c[c][i]);
}

template <int N>
void eval_lighting(const LightingContext& ctx, const ShadePoint* pts, const bool* active, bool shadows,
                   Channels<N>* out, std::type_identity_t<Channels<N>>* per_light, LightingCounts& counts,
                   std::type_identity_t<Channels<N>>* secondary) {
    ShadeLanesN<N> s;
    clear_lanes(s);
    for (int i = 0; i < W; ++i)
        if (active[i]) set_lane(s, i, pts[i], ctx.specular);
    ChannelLanes<N> c, sec;
    eval_lighting(ctx, s, shadows, c, per_light, counts, secondary ? &sec : nullptr);
    for (int i = 0; i < W; ++i)
        if (active[i]) {
            out[i] = c[i];
            if (secondary) secondary[i] = sec[i];
        }
}

#define GLANZ_INSTANTIATE(N)                                                                                 \
    template void eval_lighting<N>(const LightingContext&, const ShadeLanesN<N>&, bool, ChannelLanes<N>&,     \
                                   Channels<N>*, LightingCounts&, ChannelLanes<N>*);
GLANZ_FOR_CHANNEL_COUNTS(GLANZ_INSTANTIATE)
#undef GLANZ_INSTANTIATE
template void eval_lighting<3>(const LightingContext&, const ShadePoint*, const bool*, bool, Channels<3>*,
                               Channels<3>*, LightingCounts&, Channels<3>*);

}  // namespace glanz
