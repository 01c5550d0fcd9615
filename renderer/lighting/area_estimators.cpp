#include "lighting/area_estimators.h"

#include "core/sequence.h"
#include "lighting/emitter_shapes.h"
#include "lighting/lighting_model.h"
#include "lighting/quad_cosine_lanes.h"
#include "lighting/quad_sample_lanes.h"
#include "lighting/shade_lanes.h"
#include "lighting/visibility.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace glanz {
namespace {

using glm::dvec3;

constexpr int W = packet_width;

// The unshadowed integrand at one shading point: the lighting model's
// weights of rd and rs (lighting_model.h) for light from direction ω, in
// double. r, the reflection of e about n, is the axis of Arvo's moment.
struct Integrand {
    dvec3 n, e, r;
    double exponent;
    Highlight highlight;
    bool specular;

    double cosine(const dvec3& w) const { return glm::dot(n, w); }
    // The highlight's lobe towards unit w; called only where `specular`
    // (the caller skips the half vector's root otherwise).
    double spec(const dvec3& w) const {
        const double ndotw = cosine(w);
        return eval_lobe(ndotw, highlight_cosine(highlight == Highlight::blinn, n, w, e), exponent, specular);
    }
};

// Sums of one estimate. `all` is over every sample, `lit` over the visible ones.
struct Sums {
    double diffuse_all = 0, spec_all = 0, diffuse_lit = 0, spec_lit = 0;
    int weighted = 0, visible = 0;  // samples with weight, and of those the visible ones
};

// The pilot's samples agree: every weighted one visible, or every one blocked.
bool agree(const Sums& s) { return s.weighted > 0 && (s.visible == 0 || s.visible == s.weighted); }

// Heitz et al.'s ratios of one lane's sums; a term none of whose samples
// carries weight borrows the diffuse ratio, and without any weighted sample
// the exact value stays (no evidence of a shadow).
struct Ratios {
    double diffuse, spec;
};
Ratios ratios(const Sums& s) {
    const double d = s.diffuse_all > 0.0 ? s.diffuse_lit / s.diffuse_all : 1.0;
    return {d, s.spec_all > 0.0 ? s.spec_lit / s.spec_all : d};
}

// Where the ratio's samples may be taken by area (nearly_uniform_by_area).
// The ratio is a weighted share of visible samples, bounded by 0 and 1
// whatever the weights, so their spread costs it only variance, and only
// where the samples disagree: in a penumbra. A penumbra next to the light
// (scenes/area/near_shadow.json) had 3–6 % more error at equal N with a
// spread of 30 than of 3, 9–26 % more with 100, and 1.5–2 times as much
// with no bound; a spherical rectangle costs several times an area sample,
// so 30 was the faster to every error measured (docs/experiments/area.md).
constexpr double ratio_map_spread = 30.0;

// The chance that an agreeing pilot goes on anyway (AreaAdaptive::unbiased).
constexpr double roulette = 1.0 / 8.0;

// Shadow rays of the samples of the lanes, `lanes` rays to a packet. A
// lane's entries are accumulated in its sample order whatever the packet
// size and whichever other lanes share the packets, so its sums have the
// same bits for every `lanes` and every set of lanes.
class ShadowBatch {
public:
    ShadowBatch(const Accel* accel, const AreaEvalOptions& o, Sums* sums, std::uint64_t& rays)
        : accel_(accel), lanes_(std::clamp(o.lanes, 1, packet_width)), coherent_(o.coherent), sums_(sums),
          rays_(rays) {}

    // The ray from o to `point` on the light (AreaSegments, visibility.h), its
    // segments made for the whole packet at once. A sample whose visibility
    // is known without a ray (tfar ≤ 0) takes a lane without a ray, so that
    // its place in the order is kept. A probe (probe true) counts towards
    // the lane's visible samples only.
    void add(int lane, double wd, double ws, const vec3& o, const dvec3& point, const dvec3& light_normal,
             bool probe = false) {
        const int i = count_++;
        lane_[i] = lane;
        wd_[i] = wd;
        ws_[i] = ws;
        probe_[i] = probe;
        segments_.set(i, point, light_normal, o);
        if (count_ == lanes_) flush();
    }

    void flush() {
        if (count_ == 0) return;
        segments_.make(count_);
        for (int i = 0; i < count_; ++i) {
            const ShadowSegment segment = segments_.segment(i);
            packet_.set(i, segment.tfar > 0.f, segments_.origin(i), segment);
        }
        packet_.clear(count_);
        packet_.trace(*accel_, coherent_, rays_);
        for (int i = 0; i < count_; ++i) {
            if (packet_.blocked(i)) continue;
            ++sums_[lane_[i]].visible;
            if (probe_[i]) continue;
            sums_[lane_[i]].diffuse_lit += wd_[i];
            sums_[lane_[i]].spec_lit += ws_[i];
        }
        count_ = 0;
    }

private:
    const Accel* accel_;
    int lanes_;
    bool coherent_;
    Sums* sums_;
    std::uint64_t& rays_;
    AreaSegments segments_;
    ShadowPacket packet_;
    int lane_[packet_width];
    double wd_[packet_width], ws_[packet_width];
    bool probe_[packet_width];
    int count_ = 0;
};

// exact_cosine at the lanes with `want` (0 elsewhere): a quad's as lane loops.
template <class Shape>
void exact_cosines(const Shape& shape, bool two_sided, const dvec3 (&p)[W], const dvec3 (&n)[W], const bool (&want)[W],
                   double (&out)[W]) {
    if constexpr (std::is_same_v<Shape, QuadEmitter>) {
        exact_cosine_lanes(shape, two_sided, p, n, want, out);
    } else {
        for (int i = 0; i < W; ++i) out[i] = want[i] ? exact_cosine(shape, two_sided, p[i], n[i]) : 0.0;
    }
}

// The estimate at every active lane for one shape (see eval_area_light):
// per lane the same steps as for a single point, with sample k of all lanes
// taken before sample k + 1, so that their shadow rays share packets.
template <class Shape, int N>
void eval_shape(const AreaLight& light, const Shape& shape, const ShadeLanesN<N>& s, const std::uint32_t* seeds,
                const Accel* accel, const AreaEvalOptions& options, ChannelLanes<N>& out, LightingCounts& counts) {
    const bool shadows = accel && light.shadows;
    const bool analytic = light.sampling == AreaSampling::analytic;
    // The sample points in [0, 1)².
    const AreaSampling kind = analytic ? AreaSampling::sobol : light.sampling;
    const bool by_solid_angle = kind == AreaSampling::solid_angle || kind == AreaSampling::sobol;
    const int grid = stratified_grid(light.samples);
    const int count = samples_taken(light);
    // Sample i of every lane at once (lane loops, vector code): Sobol point
    // i of each lane's scramble, or a uniform point, jittered within cell i
    // of the grid when stratified.
    SobolScramble scramble[W] = {};
    auto points = [&](int i, double (&u1)[W], double (&u2)[W]) {
        if (kind == AreaSampling::sobol) {
            float x[W], y[W];
            sample_sobol_lanes(std::uint32_t(i), scramble, W, x, y);
            for (int l = 0; l < W; ++l) u1[l] = x[l], u2[l] = y[l];
        } else {
            sample_jitter_lanes(std::uint32_t(i), kind == AreaSampling::stratified ? grid : 1, seeds, W, u1, u2);
        }
    };

    using Sampler = decltype(make_sampler(shape, dvec3(0.0), false));
    Integrand f[W];
    Sampler sampler[W];
    dvec3 p_d[W], n_d[W] = {};  // n_d of every lane: the probes' loops read them all
    double exact_d[W], exact_s[W];
    bool phong_exact[W], sampled[W], exact[W], unshadowed[W];
    vec3 origin_front[W], origin_back[W];
    Sums sums[W];
    for (int i = 0; i < W; ++i) {
        out.set(i, Channels<N>(0.f));
        sampled[i] = exact[i] = unshadowed[i] = false;
        if (!s.active[i]) continue;
        const Material& m = *s.material[i];
        const dvec3 p(s.p[i]);
        p_d[i] = p;
        f[i].n = n_d[i] = glm::normalize(dvec3(s.n[i]));
        f[i].e = glm::normalize(dvec3(s.e[i]));
        f[i].r = reflect_about(f[i].e, f[i].n);
        f[i].exponent = m.shininess;
        f[i].highlight = m.highlight;
        f[i].specular = has_highlight(m, options.specular);

        // A one-sided planar emitter seen from behind delivers nothing.
        if (!light.two_sided && !faces(shape, p)) continue;

        phong_exact[i] = analytic && f[i].highlight == Highlight::phong;
        exact_d[i] = exact_s[i] = 0.0;
        if (analytic) {
            exact[i] = true;  // exact_d below, for all lanes at once
            if (f[i].specular && phong_exact[i])
                exact_s[i] = exact_moment(shape, light.two_sided, p, f[i].r, f[i].exponent, f[i].n);
            // Unshadowed Phong needs no samples at all.
            unshadowed[i] = !shadows && (phong_exact[i] || !f[i].specular);
            if (unshadowed[i]) continue;
        }
        // The ratio needs no solid-angle map where area sampling is nearly
        // one: the same Sobol points on the area are several times cheaper.
        const bool flat = analytic && nearly_uniform_by_area(shape, p, ratio_map_spread);
        sampler[i] = make_sampler(shape, p, by_solid_angle && !flat);
        if (kind == AreaSampling::sobol) scramble[i] = make_sobol_scramble(seeds[i]);
        sampled[i] = true;
        // shadow_origin depends on the direction only by its side of ng:
        // the lane's two origins, made once for all its samples.
        const vec3 ng = s.ng[i];
        origin_front[i] = shadow_origin(s.p_shadow[i], s.p_error[i], ng, ng);
        origin_back[i] = shadow_origin(s.p_shadow[i], s.p_error[i], ng, -ng);
    }
    // A quad's samples for all lanes at once (quad_sample_lanes.h).
    QuadSamplerLanes quad_lanes;
    if constexpr (std::is_same_v<Shape, QuadEmitter>) quad_lanes = make_sampler_lanes(shape, sampler, sampled);
    auto origin = [&](int i, const vec3& w) { return glm::dot(w, s.ng[i]) < 0 ? origin_back[i] : origin_front[i]; };
    if (analytic) exact_cosines(shape, light.two_sided, p_d, n_d, exact, exact_d);
    for (int i = 0; i < W; ++i)
        if (unshadowed[i])
            out.set(i, eval_term(s.diffuse[i], s.specular[i], float(exact_d[i]), float(exact_s[i]),
                                 light_channels(light.radiance, options.source, 1.f, s, i)));

    ShadowBatch batch(accel, options, sums, counts.shadow_rays);
    auto take = [&](int i, const Direction& d) {
        if (!(d.weight > 0.0)) return;
        // Emission from the front side only, unless two-sided.
        if (!light.two_sided && !(glm::dot(d.light_normal, d.direction) < 0.0)) return;
        // d.direction need not be unit: c is cos θ · |d.direction|, and
        // d.weight carries 1 / |d.direction| (emitter_shapes.h).
        const double c = f[i].cosine(d.direction);
        if (!(c > 0.0)) return;
        const double wd = c * d.weight;
        double ws = 0.0;
        if (f[i].specular) {
            const double len = glm::length(d.direction);
            ws = f[i].spec(d.direction / len) * (d.weight * len);
        }
        counts.highlights += f[i].specular;
        sums[i].diffuse_all += wd;
        sums[i].spec_all += ws;
        ++sums[i].weighted;
        if (!shadows) {
            sums[i].diffuse_lit += wd;
            sums[i].spec_lit += ws;
            return;
        }
        const vec3 w(d.direction), ng = s.ng[i];
        if (blocked_by_surface(ng, w, s.lifted[i] != 0)) return;
        const vec3 o = origin(i, w);
        batch.add(i, wd, ws, o, d.point, d.light_normal);
    };
    auto take_all = [&](int from, int to, const bool* lanes) {
        if (std::none_of(lanes, lanes + W, [](bool on) { return on; })) return;  // every pilot agreed
        for (int k = from; k < to; ++k) {
            double u1[W], u2[W];
            points(k, u1, u2);
            if constexpr (std::is_same_v<Shape, QuadEmitter>) {
                Direction d[W];
                sample_lanes(quad_lanes, u1, u2, lanes, d);
                for (int i = 0; i < W; ++i)
                    if (lanes[i]) take(i, d[i]);
            } else {
                for (int i = 0; i < W; ++i)
                    if (lanes[i]) take(i, sample(sampler[i], u1[i], u2[i]));
            }
        }
    };

    // Adaptive (analytic with shadows): after the pilot's samples a lane
    // whose samples agree has its ratio, 1 or 0, and the exact terms are
    // final; a lane whose highlight is sampled (Blinn-Phong) is not, and
    // takes all N. A shadow that begins to cover the light, or begins to
    // uncover it, does so at its outline, where the pilot's points, spread
    // over the area, are sparse: area_probes rays to points evenly spaced
    // along the outline (from a random start) must agree too. They decide
    // only.
    // It can save rays only where N is more than the pilot and the probes
    // together; at smaller N it takes the fixed path (the same bits).
    const bool adaptive = analytic && shadows && light.adaptive != AreaAdaptive::off &&
                          light.pilot + (has_outline(shape) ? area_probes : 0) < count;
    const int pilot = adaptive ? light.pilot : count;
    bool decides[W];
    for (int i = 0; i < W; ++i) decides[i] = adaptive && sampled[i] && !(f[i].specular && !phong_exact[i]);
    take_all(0, pilot, sampled);
    const Outline outline = adaptive ? make_outline(shape) : Outline{};
    // Probe j of every deciding lane before probe j + 1, as the samples: the
    // points and whether they can carry light as loops over all lanes, then
    // their rays. A probe only decides, so its tests are the signs of dot
    // products with the direction as it is, without the root and the three
    // divisions of a unit vector.
    if (outline.size > 0) {
        double start[W];
        for (int i = 0; i < W; ++i) start[i] = to_unit_float(hash_combine(seeds[i], 0x6f75746cu));
        for (int j = 0; j < area_probes; ++j) {
            double t[W];
            for (int i = 0; i < W; ++i) t[i] = (j + start[i]) / area_probes;
            dvec3 point[W];
            outline.points(t, point);
            vec3 w[W];
            bool facing[W];
            for (int i = 0; i < W; ++i) {
                const dvec3 v = point[i] - dvec3(s.p[i]);
                facing[i] = decides[i] & (glm::dot(v, v) > 0.0) & (light.two_sided | (glm::dot(outline.normal, v) < 0.0)) &
                            (glm::dot(n_d[i], v) > 0.0);
                w[i] = vec3(v);
            }
            for (int i = 0; i < W; ++i) {
                if (!facing[i]) continue;
                ++sums[i].weighted;
                if (blocked_by_surface(s.ng[i], w[i], s.lifted[i] != 0)) continue;
                batch.add(i, 0.0, 0.0, origin(i, w[i]), point[i], outline.normal, true);
            }
        }
    }
    bool going[W], reweighted[W] = {};
    Sums at_pilot[W];
    if (adaptive) {
        batch.flush();
        for (int i = 0; i < W; ++i) {
            going[i] = sampled[i];
            if (!decides[i] || !agree(sums[i])) continue;
            const bool on = light.adaptive == AreaAdaptive::unbiased &&
                            to_unit_float(hash_combine(seeds[i], 0x726f756cu)) < roulette;
            going[i] = on;
            reweighted[i] = on;
            at_pilot[i] = sums[i];
        }
        take_all(pilot, count, going);
    }
    batch.flush();

    for (int i = 0; i < W; ++i) {
        if (!sampled[i]) continue;
        const Sums& sum = sums[i];
        double diffuse = 0.0, spec = 0.0;
        if (!analytic) {
            diffuse = sum.diffuse_lit / count;
            spec = sum.spec_lit / count;
        } else {
            Ratios r = ratios(sum);
            if (reweighted[i]) {
                // The pilot's ratios plus what the other samples changed,
                // divided by the chance of taking them.
                const Ratios p = ratios(at_pilot[i]);
                r = {p.diffuse + (r.diffuse - p.diffuse) / roulette, p.spec + (r.spec - p.spec) / roulette};
            }
            diffuse = shadows ? exact_d[i] * r.diffuse : exact_d[i];
            spec = phong_exact[i] ? (shadows ? exact_s[i] * r.spec : exact_s[i]) : sum.spec_lit / count;
        }
        // The lane's rd and rs: its material's, rd times its texel where it
        // has a texture (shading/texture.h), as for the point-like lights.
        out.set(i, eval_term(s.diffuse[i], s.specular[i], float(diffuse), float(spec),
                             light_channels(light.radiance, options.source, 1.f, s, i)));
    }
}

}  // namespace

std::uint32_t make_area_seed(std::uint32_t pixel, std::uint32_t sample, std::uint32_t light) {
    return hash_combine(make_sequence_seed(pixel, light), sample);
}

template <int N>
void eval_area_light(const AreaLight& light, const ShadeLanesN<N>& lanes, const std::uint32_t* seeds,
                     const Accel* accel, const AreaEvalOptions& options, ChannelLanes<N>& out,
                     LightingCounts& counts) {
    std::visit([&](const auto& shape) { eval_shape(light, shape, lanes, seeds, accel, options, out, counts); },
               light.shape);
}
#define GLANZ_INSTANTIATE(N)                                                                                       \
    template void eval_area_light<N>(const AreaLight&, const ShadeLanesN<N>&, const std::uint32_t*, const Accel*,   \
                                     const AreaEvalOptions&, ChannelLanes<N>&, LightingCounts&);
GLANZ_FOR_CHANNEL_COUNTS(GLANZ_INSTANTIATE)
#undef GLANZ_INSTANTIATE

AreaResult eval_area_light(const AreaLight& light, const ShadePoint& sp, std::uint32_t seed, const Accel* accel,
                           const AreaEvalOptions& options) {
    ShadeLanes lanes;
    clear_lanes(lanes);
    set_lane(lanes, 0, sp, options.specular);
    std::uint32_t seeds[W] = {seed};
    ColorLanes out;
    AreaResult r;
    LightingCounts counts;
    eval_area_light(light, lanes, seeds, accel, options, out, counts);
    r.color = to_color(out[0]);
    r.shadow_rays = counts.shadow_rays;
    return r;
}

}  // namespace glanz
