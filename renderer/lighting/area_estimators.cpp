#include "lighting/area_estimators.h"

#include "core/ray_offset.h"
#include "core/sequence.h"
#include "lighting/lighting_model.h"
#include "lighting/polygon_integral.h"
#include "lighting/spherical_sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>

namespace glanz {
namespace {

using glm::dvec3;

// Integer Phong exponents up to this use Arvo's closed form, whose cost grows
// with p; larger or fractional ones use the edge quadrature.
constexpr double max_closed_form_exponent = 1024;

// One direction towards the light, with what the shadow ray needs.
struct Direction {
    dvec3 point{0.0}, direction{0.0}, light_normal{0.0};
    double pdf = 0.0;  // solid angle; 0: no sample
};

Direction from_light_sample(const DirectionSample& s, const dvec3& light_normal, double pdf_factor) {
    Direction d;
    if (!(s.pdf > 0.0)) return d;
    d.point = s.point;
    d.direction = s.direction;
    d.light_normal = light_normal;
    d.pdf = s.pdf * pdf_factor;
    return d;
}

Direction from_area_sample(const AreaSample& a, const dvec3& origin, double pdf_factor) {
    return from_light_sample(to_solid_angle(a, origin), a.normal, pdf_factor);
}

dvec3 triangle_normal(const AreaTriangle& t) { return glm::normalize(glm::cross(t.v1 - t.v0, t.v2 - t.v0)); }

// The light's sampler at one shading point: the spherical maps are set up
// once here and reused for every sample.
struct Sampler {
    const AreaLight& light;
    dvec3 origin;
    bool by_solid_angle;  // else by area
    SphericalRectangle rect;
    bool rect_ok = false;
    SphericalTriangle tri;
    bool tri_ok = false;

    Sampler(const AreaLight& l, const dvec3& o, bool solid) : light(l), origin(o), by_solid_angle(solid) {
        if (!solid) return;
        if (l.shape == AreaShape::quad) {
            rect = make_spherical_rectangle(o, l.corner, l.edge1, l.edge2);
            rect_ok = is_stable(rect);
        } else if (l.shape == AreaShape::triangle) {
            const AreaTriangle& t = l.triangles[0];
            tri = make_spherical_triangle(o, t.v0, t.v1, t.v2);
            tri_ok = is_stable(tri);
        }
    }

    Direction sample_triangle_of(const AreaTriangle& t, const SphericalTriangle* st, double u1, double u2,
                                 double factor) const {
        if (st) return from_light_sample(sample_spherical_triangle(*st, u1, u2), triangle_normal(t), factor);
        return from_area_sample(sample_triangle(t.v0, t.v1, t.v2, u1, u2), origin, factor);
    }

    Direction sample(double u1, double u2) const {
        switch (light.shape) {
            case AreaShape::quad:
                if (rect_ok)
                    return from_light_sample(sample_spherical_rectangle(rect, u1, u2),
                                             glm::normalize(glm::cross(light.edge1, light.edge2)), 1.0);
                return from_area_sample(sample_parallelogram(light.corner, light.edge1, light.edge2, u1, u2), origin,
                                        1.0);
            case AreaShape::disk:
                return from_area_sample(sample_disk(light.center, light.normal, light.radius, u1, u2), origin, 1.0);
            case AreaShape::triangle:
                return sample_triangle_of(light.triangles[0], tri_ok ? &tri : nullptr, u1, u2, 1.0);
            case AreaShape::mesh: {
                // u1 picks a triangle in proportion to its area and is then
                // stretched back to [0, 1), which keeps its strata.
                const auto it = std::upper_bound(light.cdf.begin(), light.cdf.end(), u1);
                const std::size_t i = std::min<std::size_t>(it - light.cdf.begin(), light.cdf.size() - 1);
                const double lo = i == 0 ? 0.0 : light.cdf[i - 1], hi = light.cdf[i];
                const double chosen = hi - lo;
                const double v = std::clamp((u1 - lo) / chosen, 0.0, 1.0 - 0x1p-53);
                const AreaTriangle& t = light.triangles[i];
                if (by_solid_angle) {
                    const SphericalTriangle st = make_spherical_triangle(origin, t.v0, t.v1, t.v2);
                    if (is_stable(st)) return sample_triangle_of(t, &st, v, u2, chosen);
                }
                return sample_triangle_of(t, nullptr, v, u2, chosen);
            }
        }
        return {};
    }
};

// The unshadowed integrand at one shading point: the lighting model's
// weights of rd and rs (lighting_model.h) for light from direction ω, in
// double. r, the reflection of e about n, is the axis of Arvo's moment.
struct Integrand {
    dvec3 n, e, r;
    double exponent;
    Highlight highlight;
    bool specular;

    double cosine(const dvec3& w) const { return glm::dot(n, w); }
    double spec(const dvec3& w) const {
        const double ndotw = cosine(w);
        return eval_lobe(ndotw, highlight_cosine(highlight == Highlight::blinn, n, w, e), exponent, specular);
    }
};

// Calls f(span of vertices relative to the origin) for every polygon of the
// emitter whose emitting side faces the origin.
template <class F>
void for_each_polygon(const AreaLight& light, const dvec3& origin, F&& f) {
    auto faces = [&](const dvec3& normal, const dvec3& on_plane) {
        return light.two_sided || glm::dot(normal, origin - on_plane) > 0.0;
    };
    switch (light.shape) {
        case AreaShape::quad: {
            if (!faces(glm::cross(light.edge1, light.edge2), light.corner)) return;
            const dvec3 c = light.corner - origin;
            const std::array<dvec3, 4> v = {c, c + light.edge1, c + light.edge1 + light.edge2, c + light.edge2};
            f(std::span<const dvec3>(v));
            return;
        }
        case AreaShape::disk: {
            if (!faces(light.normal, light.center)) return;
            // The polygon's fan, as polygons of `piece` edges that fit the
            // integrals' vertex limit (the inner edges cancel).
            constexpr int piece = 14;
            static_assert(disk_polygon_segments % piece == 0 && piece + 2 <= int(max_polygon_vertices));
            const std::vector<AreaTriangle>& fan = light.triangles;
            for (std::size_t k = 0; k + piece <= fan.size(); k += piece) {
                std::array<dvec3, piece + 2> v;
                v[0] = light.center - origin;
                for (int j = 0; j < piece; ++j) v[j + 1] = fan[k + j].v1 - origin;
                v[piece + 1] = fan[k + piece - 1].v2 - origin;
                f(std::span<const dvec3>(v));
            }
            return;
        }
        case AreaShape::triangle:
        case AreaShape::mesh:
            for (const AreaTriangle& t : light.triangles) {
                if (!faces(glm::cross(t.v1 - t.v0, t.v2 - t.v0), t.v0)) continue;
                const std::array<dvec3, 3> v = {t.v0 - origin, t.v1 - origin, t.v2 - origin};
                f(std::span<const dvec3>(v));
            }
            return;
    }
}

double exact_diffuse(const AreaLight& light, const dvec3& p, const dvec3& n) {
    double sum = 0.0;
    for_each_polygon(light, p, [&](std::span<const dvec3> v) { sum += eval_polygon_cosine(v, n); });
    return sum;
}

double exact_phong(const AreaLight& light, const dvec3& p, const Integrand& f) {
    const double m = f.exponent;
    const bool closed = m == std::floor(m) && m <= max_closed_form_exponent;
    double sum = 0.0;
    for_each_polygon(light, p, [&](std::span<const dvec3> v) {
        sum += closed ? eval_polygon_moment(v, f.r, int(m), f.n) : eval_polygon_moment_fractional(v, f.r, m, f.n);
    });
    return sum;
}

// Sums of one estimate. `all` is over every sample, `lit` over the visible ones.
struct Sums {
    double diffuse_all = 0, spec_all = 0, diffuse_lit = 0, spec_lit = 0;
};

// Shadow rays of one shading point, batched `lanes` at a time. Entries are
// accumulated in sample order whatever the batch size, so the result has
// the same bits for every `lanes`.
class ShadowBatch {
public:
    ShadowBatch(const Accel* accel, const AreaEvalOptions& o, Sums& sums, std::uint64_t& rays)
        : accel_(accel), lanes_(std::clamp(o.lanes, 1, packet_width)), coherent_(o.coherent), sums_(sums),
          rays_(rays) {}

    // A sample whose visibility is known without a ray (tfar ≤ 0) takes an
    // inactive lane, so that its place in the order is kept.
    void add(double wd, double ws, const vec3& o, const vec3& d, float tfar) {
        const int i = count_++;
        wd_[i] = wd;
        ws_[i] = ws;
        if (tfar > 0.f) {
            ray_.set(i, o, d, 0.f, tfar);
            valid_[i] = -1;
        } else {
            ray_.set(i, vec3(0.f), vec3(0, 0, 1), 0.f, 0.f);
            valid_[i] = 0;
        }
        if (count_ == lanes_) flush();
    }

    void flush() {
        if (count_ == 0) return;
        bool any = false;
        for (int i = 0; i < count_; ++i) any |= valid_[i] != 0;
        for (int i = count_; i < packet_width; ++i) {
            ray_.set(i, vec3(0.f), vec3(0, 0, 1), 0.f, 0.f);
            valid_[i] = 0;
        }
        if (any) accel_->occluded(valid_, ray_, coherent_);
        for (int i = 0; i < count_; ++i) {
            if (valid_[i]) {
                ++rays_;
                if (ray_.tfar[i] < 0.f) continue;
            }
            sums_.diffuse_lit += wd_[i];
            sums_.spec_lit += ws_[i];
        }
        count_ = 0;
    }

private:
    const Accel* accel_;
    int lanes_;
    bool coherent_;
    Sums& sums_;
    std::uint64_t& rays_;
    RayPacket ray_;
    alignas(64) int valid_[packet_width];  // Embree wants the mask aligned to the packet
    double wd_[packet_width], ws_[packet_width];
    int count_ = 0;
};

// Where the shadow ray towards `d` starts and ends (see eval_area_light).
float shadow_tfar(const Direction& d, const vec3& o, vec3& dir) {
    const dvec3 v = d.point - dvec3(o);
    const double dist = glm::length(v);
    if (!(dist > 0.0)) return 0.f;
    dir = vec3(v / dist);
    const double cos_light = std::abs(glm::dot(d.light_normal, v / dist));
    const double extent = std::max({std::abs(d.point.x), std::abs(d.point.y), std::abs(d.point.z)});
    const double gap = 1e-4 * dist + (cos_light > 0.0 ? 0x1p-18 * extent / cos_light : dist);
    return float(dist - gap);
}

}  // namespace

std::uint32_t make_area_seed(std::uint32_t pixel, std::uint32_t sample, std::uint32_t light) {
    return hash_combine(make_sequence_seed(pixel, light), sample);
}

AreaResult eval_area_light(const AreaLight& light, const ShadePoint& sp, std::uint32_t seed, const Accel* accel,
                           const AreaEvalOptions& options) {
    AreaResult out;
    const Material& m = *sp.material;
    const dvec3 p(sp.p);
    Integrand f;
    f.n = glm::normalize(dvec3(sp.n));
    f.e = glm::normalize(dvec3(sp.e));
    f.r = reflect_about(f.e, f.n);
    f.exponent = m.shininess;
    f.highlight = m.highlight;
    f.specular = options.specular && !is_black(m.specular);
    const bool shadows = accel && light.shadows;

    // A one-sided planar emitter seen from behind delivers nothing.
    if (!light.two_sided) {
        const bool behind = (light.shape == AreaShape::quad &&
                             !(glm::dot(glm::cross(light.edge1, light.edge2), p - light.corner) > 0.0)) ||
                            (light.shape == AreaShape::disk && !(glm::dot(light.normal, p - light.center) > 0.0)) ||
                            (light.shape == AreaShape::triangle &&
                             !(glm::dot(glm::cross(light.triangles[0].v1 - light.triangles[0].v0,
                                                   light.triangles[0].v2 - light.triangles[0].v0),
                                        p - light.triangles[0].v0) > 0.0));
        if (behind) return out;
    }

    const bool analytic = light.sampling == AreaSampling::analytic;
    const bool phong_exact = analytic && f.highlight == Highlight::phong;
    double exact_d = 0.0, exact_s = 0.0;
    if (analytic) {
        exact_d = exact_diffuse(light, p, f.n);
        if (f.specular && phong_exact) exact_s = exact_phong(light, p, f);
        // Unshadowed Phong needs no samples at all.
        if (!shadows && (phong_exact || !f.specular)) {
            out.color = eval_term(m.diffuse, m.specular, float(exact_d), float(exact_s), light.radiance);
            return out;
        }
    }

    // The sample points in [0, 1)².
    const AreaSampling kind = analytic ? AreaSampling::sobol : light.sampling;
    const bool by_solid_angle = kind == AreaSampling::solid_angle || kind == AreaSampling::sobol;
    const int grid = int(std::ceil(std::sqrt(double(light.samples))));
    const int count = kind == AreaSampling::stratified ? grid * grid : light.samples;
    auto point = [&](int i) -> std::array<double, 2> {
        if (kind == AreaSampling::sobol) {
            const glm::vec2 u = sample_sobol(std::uint32_t(i), seed);
            return {u.x, u.y};
        }
        const double j1 = rng_uniform(seed, std::uint32_t(i), 0u), j2 = rng_uniform(seed, std::uint32_t(i), 1u);
        if (kind != AreaSampling::stratified) return {j1, j2};
        return {((i % grid) + j1) / grid, ((i / grid) + j2) / grid};
    };

    const Sampler sampler(light, p, by_solid_angle);
    Sums sums;
    ShadowBatch batch(accel, options, sums, out.shadow_rays);
    const vec3 ng = sp.ng;
    for (int i = 0; i < count; ++i) {
        const std::array<double, 2> u = point(i);
        const Direction d = sampler.sample(u[0], u[1]);
        if (!(d.pdf > 0.0)) continue;
        // Emission from the front side only, unless two-sided.
        if (!light.two_sided && !(glm::dot(d.light_normal, d.direction) < 0.0)) continue;
        const double c = f.cosine(d.direction);
        if (!(c > 0.0)) continue;
        const double wd = c / d.pdf, ws = f.spec(d.direction) / d.pdf;
        sums.diffuse_all += wd;
        sums.spec_all += ws;
        if (!shadows) {
            sums.diffuse_lit += wd;
            sums.spec_lit += ws;
            continue;
        }
        // Behind the geometric surface: blocked by the surface itself,
        // unless the ray starts from the lifted point (terminator offset),
        // which sees past the facet.
        const vec3 w(d.direction);
        if (!(glm::dot(ng, w) > 0.f) && !sp.lifted) continue;
        const vec3 o = offset_ray_origin(sp.p_shadow, sp.p_error, ng, w);
        vec3 dir;
        const float tfar = shadow_tfar(d, o, dir);
        batch.add(wd, ws, o, dir, tfar);
    }
    batch.flush();

    double diffuse = 0.0, spec = 0.0;
    if (!analytic) {
        diffuse = sums.diffuse_lit / count;
        spec = sums.spec_lit / count;
    } else {
        // Heitz et al.'s ratio; a term none of whose samples carries weight
        // borrows the diffuse ratio, and without any weighted sample the
        // exact value stays (no evidence of a shadow).
        const double ratio_d = sums.diffuse_all > 0.0 ? sums.diffuse_lit / sums.diffuse_all : 1.0;
        const double ratio_s = sums.spec_all > 0.0 ? sums.spec_lit / sums.spec_all : ratio_d;
        diffuse = shadows ? exact_d * ratio_d : exact_d;
        spec = phong_exact ? (shadows ? exact_s * ratio_s : exact_s) : sums.spec_lit / count;
    }
    out.color = eval_term(m.diffuse, m.specular, float(diffuse), float(spec), light.radiance);
    return out;
}

}  // namespace glanz
