#include "lighting/emitter_shapes.h"

#include "lighting/polygon_integral.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

namespace glanz {
namespace {

using glm::dvec3;

// Integer Phong exponents up to this use Arvo's closed form, whose cost grows
// with p; larger or fractional ones use the edge quadrature.
constexpr double max_closed_form_exponent = 1024;

Direction from_light_sample(const DirectionSample& s, const dvec3& light_normal, double pdf_factor) {
    Direction d;
    if (!(s.pdf > 0.0)) return d;
    d.point = s.point;
    d.direction = s.direction;
    d.light_normal = light_normal;
    d.weight = 1.0 / (s.pdf * pdf_factor);
    return d;
}

// A point sampled by area, area = 1 / (its pdf by area, times the chance of
// its shape): the direction v = point − origin, not normalised, and the
// weight 1 / (pdf_ω · |v|) = area · |n_light · v| / |v|⁴ (see Direction).
// Weight 0 where to_solid_angle's pdf is 0 (the point at the origin, the
// light edge-on).
Direction by_area(const dvec3& point, const dvec3& normal, double area, const dvec3& origin) {
    Direction d;
    const dvec3 v = point - origin;
    const double dist2 = glm::dot(v, v);
    if (!(dist2 > 0.0)) return d;
    d.point = point;
    d.direction = v;
    d.light_normal = normal;
    d.weight = area * std::abs(glm::dot(normal, v)) / (dist2 * dist2);
    return d;
}

Direction from_area_sample(const AreaSample& a, const dvec3& origin, double pdf_factor) {
    if (!(a.pdf_area > 0.0)) return Direction{};
    return by_area(a.point, a.normal, 1.0 / (a.pdf_area * pdf_factor), origin);
}

dvec3 triangle_normal(const AreaTriangle& t) { return glm::normalize(glm::cross(t.v1 - t.v0, t.v2 - t.v0)); }

Direction sample_triangle_of(const AreaTriangle& t, const SphericalTriangle* st, const dvec3& origin, double u1,
                             double u2, double factor) {
    if (st) return from_light_sample(sample_spherical_triangle(*st, u1, u2), triangle_normal(t), factor);
    return from_area_sample(sample_triangle(t.v0, t.v1, t.v2, u1, u2), origin, factor);
}

bool front_faces(const dvec3& normal, const dvec3& on_plane, const dvec3& p) {
    return glm::dot(normal, p - on_plane) > 0.0;
}
bool triangle_faces(const AreaTriangle& t, const dvec3& p) { return front_faces(glm::cross(t.v1 - t.v0, t.v2 - t.v0), t.v0, p); }

// Calls f(span of vertices relative to the origin) for every polygon of the
// emitter whose emitting side faces the origin.
template <class F>
void for_each_polygon(const QuadEmitter& q, bool two_sided, const dvec3& origin, F&& f) {
    if (!two_sided && !faces(q, origin)) return;
    const dvec3 c = q.corner - origin;
    const std::array<dvec3, 4> v = {c, c + q.edge1, c + q.edge1 + q.edge2, c + q.edge2};
    f(std::span<const dvec3>(v));
}

template <class F>
void for_each_polygon(const DiskEmitter& d, bool two_sided, const dvec3& origin, F&& f) {
    if (!two_sided && !faces(d, origin)) return;
    // The polygon's fan, as polygons of `piece` edges that fit the
    // integrals' vertex limit (the inner edges cancel).
    constexpr int piece = 14;
    static_assert(disk_polygon_segments % piece == 0 && piece + 2 <= int(max_polygon_vertices));
    const std::vector<AreaTriangle>& fan = d.fan;
    for (std::size_t k = 0; k + piece <= fan.size(); k += piece) {
        std::array<dvec3, piece + 2> v;
        v[0] = d.center - origin;
        for (int j = 0; j < piece; ++j) v[j + 1] = fan[k + j].v1 - origin;
        v[piece + 1] = fan[k + piece - 1].v2 - origin;
        f(std::span<const dvec3>(v));
    }
}

template <class F>
void for_each_triangle_polygon(std::span<const AreaTriangle> triangles, bool two_sided, const dvec3& origin, F&& f) {
    for (const AreaTriangle& t : triangles) {
        if (!two_sided && !triangle_faces(t, origin)) continue;
        const std::array<dvec3, 3> v = {t.v0 - origin, t.v1 - origin, t.v2 - origin};
        f(std::span<const dvec3>(v));
    }
}

template <class F>
void for_each_polygon(const TriangleEmitter& t, bool two_sided, const dvec3& origin, F&& f) {
    for_each_triangle_polygon(std::span<const AreaTriangle>(&t.triangle, 1), two_sided, origin, f);
}

template <class F>
void for_each_polygon(const MeshEmitter& m, bool two_sided, const dvec3& origin, F&& f) {
    for_each_triangle_polygon(m.triangles, two_sided, origin, f);
}


}  // namespace

QuadSampler make_sampler(const QuadEmitter& q, const dvec3& origin, bool by_solid_angle) {
    QuadSampler s;
    s.quad = &q;
    s.origin = origin;
    if (by_solid_angle) {
        s.rect = make_spherical_rectangle(origin, q.corner, q.edge1, q.edge2);
        s.rect_ok = is_stable(s.rect);
    }
    const dvec3 n = glm::cross(q.edge1, q.edge2);
    s.area = glm::length(n);
    if (s.area > 0.0) s.front = n / s.area;
    return s;
}

DiskSampler make_sampler(const DiskEmitter& d, const dvec3& origin, bool) { return {&d, origin}; }

TriangleSampler make_sampler(const TriangleEmitter& t, const dvec3& origin, bool by_solid_angle) {
    TriangleSampler s{&t, origin, {}, false};
    if (!by_solid_angle) return s;
    const AreaTriangle& v = t.triangle;
    s.tri = make_spherical_triangle(origin, v.v0, v.v1, v.v2);
    s.tri_ok = is_stable(s.tri);
    return s;
}

MeshSampler make_sampler(const MeshEmitter& m, const dvec3& origin, bool by_solid_angle) {
    return {&m, origin, by_solid_angle};
}

Direction sample(const QuadSampler& s, double u1, double u2) {
    const QuadEmitter& q = *s.quad;
    Direction d;
    if (s.rect_ok) {
        const DirectionSample r = sample_spherical_rectangle(s.rect, u1, u2);
        if (!(r.pdf > 0.0)) return d;
        d.point = r.point;
        d.direction = r.direction;
        d.light_normal = s.front;
        d.weight = s.rect.solid_angle;  // 1 / pdf
        return d;
    }
    // sample_parallelogram's point, with its normal and area from make_sampler.
    return by_area(q.corner + u1 * q.edge1 + u2 * q.edge2, s.front, s.area, s.origin);
}

namespace {

Outline closed_polygon(std::span<const dvec3> v, const dvec3& normal) {
    Outline o;
    o.size = int(v.size());
    o.normal = normal;
    for (int i = 0; i < o.size; ++i) {
        o.v[i] = v[i];
        o.at[i + 1] = o.at[i] + glm::length(v[(i + 1) % v.size()] - v[i]);
    }
    return o;
}

// A quad's corners in order around it (counter-clockwise seen from the front).
std::array<dvec3, 4> corners(const QuadEmitter& q) {
    return {q.corner, q.corner + q.edge1, q.corner + q.edge1 + q.edge2, q.corner + q.edge2};
}

}  // namespace

void Outline::points(const double (&t)[packet_width], dvec3 (&out)[packet_width]) const {
    constexpr int W = packet_width;
    double s[W];
    for (int k = 0; k < W; ++k) s[k] = t[k] * at[size];
    // Each lane's edge: the number of vertices after the first whose
    // length is not beyond s, which is std::upper_bound's place for s in
    // at[1 .. size) (the lengths ascend), NaN included.
    std::int64_t edge[W] = {};
    for (int j = 1; j < size; ++j)
        for (int k = 0; k < W; ++k) edge[k] += !(s[k] < at[j]);
    for (int k = 0; k < W; ++k) {
        const std::int64_t i = edge[k], n = i + 1 == size ? 0 : i + 1;
        const double len = at[i + 1] - at[i];
        const double f = std::clamp(len > 0.0 ? (s[k] - at[i]) / len : 0.0, 0.0, 1.0);
        out[k] = v[i] + (v[n] - v[i]) * f;
    }
}

bool nearly_uniform_by_area(const QuadEmitter& q, const dvec3& p, double spread) {
    const double l1 = glm::dot(q.edge1, q.edge1), l2 = glm::dot(q.edge2, q.edge2);
    if (!(std::abs(glm::dot(q.edge1, q.edge2)) <= 1e-9 * std::sqrt(l1 * l2))) return false;
    const dvec3 v = p - q.corner;
    const dvec3 nearest = q.corner + std::clamp(glm::dot(v, q.edge1) / l1, 0.0, 1.0) * q.edge1 +
                          std::clamp(glm::dot(v, q.edge2) / l2, 0.0, 1.0) * q.edge2;
    const double d_near = glm::length(p - nearest);
    // The root of the largest square, which is the largest root (a rounded
    // root is monotone): one root instead of four.
    double far2 = 0.0;
    for (const dvec3& c : corners(q)) far2 = std::max(far2, glm::dot(p - c, p - c));
    const double d_far = std::sqrt(far2);
    const double r = d_far / d_near;
    return d_near > 0.0 && r * r * r <= spread;
}

Outline make_outline(const QuadEmitter& q) {
    return closed_polygon(corners(q), glm::normalize(glm::cross(q.edge1, q.edge2)));
}

Outline make_outline(const DiskEmitter& d) {
    // The fan's outer vertices, in order around the centre.
    std::array<dvec3, disk_polygon_segments> v;
    if (d.fan.size() != v.size()) return {};
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = d.fan[i].v1;
    return closed_polygon(v, d.normal);
}

Outline make_outline(const TriangleEmitter& t) {
    const AreaTriangle& v = t.triangle;
    const std::array<dvec3, 3> p = {v.v0, v.v1, v.v2};
    return closed_polygon(p, triangle_normal(v));
}

Outline make_outline(const MeshEmitter&) { return {}; }

Direction sample(const DiskSampler& s, double u1, double u2) {
    const DiskEmitter& d = *s.disk;
    return from_area_sample(sample_disk(d.center, d.normal, d.radius, u1, u2), s.origin, 1.0);
}

Direction sample(const TriangleSampler& s, double u1, double u2) {
    return sample_triangle_of(s.triangle->triangle, s.tri_ok ? &s.tri : nullptr, s.origin, u1, u2, 1.0);
}

Direction sample(const MeshSampler& s, double u1, double u2) {
    const MeshEmitter& m = *s.mesh;
    // u1 picks a triangle in proportion to its area and is then stretched
    // back to [0, 1), which keeps its strata.
    const auto it = std::upper_bound(m.cdf.begin(), m.cdf.end(), u1);
    const std::size_t i = std::min<std::size_t>(it - m.cdf.begin(), m.cdf.size() - 1);
    const double lo = i == 0 ? 0.0 : m.cdf[i - 1], hi = m.cdf[i];
    const double chosen = hi - lo;
    const double v = std::clamp((u1 - lo) / chosen, 0.0, 1.0 - 0x1p-53);
    const AreaTriangle& t = m.triangles[i];
    if (s.by_solid_angle) {
        const SphericalTriangle st = make_spherical_triangle(s.origin, t.v0, t.v1, t.v2);
        if (is_stable(st)) return sample_triangle_of(t, &st, s.origin, v, u2, chosen);
    }
    return sample_triangle_of(t, nullptr, s.origin, v, u2, chosen);
}

bool faces(const QuadEmitter& q, const dvec3& p) { return front_faces(glm::cross(q.edge1, q.edge2), q.corner, p); }
bool faces(const DiskEmitter& d, const dvec3& p) { return front_faces(d.normal, d.center, p); }
bool faces(const TriangleEmitter& t, const dvec3& p) { return triangle_faces(t.triangle, p); }
bool faces(const MeshEmitter&, const dvec3&) { return true; }

template <class Shape>
double exact_cosine(const Shape& shape, bool two_sided, const dvec3& p, const dvec3& n) {
    double sum = 0.0;
    for_each_polygon(shape, two_sided, p, [&](std::span<const dvec3> v) { sum += eval_polygon_cosine(v, n); });
    return sum;
}

template <class Shape>
double exact_moment(const Shape& shape, bool two_sided, const dvec3& p, const dvec3& axis, double m, const dvec3& n) {
    const bool closed = m == std::floor(m) && m <= max_closed_form_exponent;
    // The lobe of exponent 0 is 1 wherever n·ω > 0 (eval_lobe), also where
    // axis·ω ≤ 0: the solid angle clipped by n alone, as the moment about n.
    const dvec3& a = m == 0.0 ? n : axis;
    double sum = 0.0;
    for_each_polygon(shape, two_sided, p, [&](std::span<const dvec3> v) {
        sum += closed ? eval_polygon_moment(v, a, int(m), n) : eval_polygon_moment_fractional(v, a, m, n);
    });
    return sum;
}

// The shapes' instances; the templates need the polygon walks above.
#define GLANZ_EXACT_INTEGRALS(Shape)                                                                     \
    template double exact_cosine(const Shape&, bool, const dvec3&, const dvec3&);                        \
    template double exact_moment(const Shape&, bool, const dvec3&, const dvec3&, double, const dvec3&);
GLANZ_EXACT_INTEGRALS(QuadEmitter)
GLANZ_EXACT_INTEGRALS(DiskEmitter)
GLANZ_EXACT_INTEGRALS(TriangleEmitter)
GLANZ_EXACT_INTEGRALS(MeshEmitter)
#undef GLANZ_EXACT_INTEGRALS

}  // namespace glanz
