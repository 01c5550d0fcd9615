#include "lighting/polygon_integral.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace glanz {
namespace {

using glm::dvec3;

// Each clip against a plane through the origin can at most double the count
// (a non-convex polygon may cross the plane at every edge).
constexpr std::size_t clip_capacity = 4 * max_polygon_vertices;

struct ClippedPolygon {
    std::array<dvec3, clip_capacity> v;
    std::size_t count = 0;
};

void check_size(std::span<const dvec3> vertices) {
    if (vertices.size() > max_polygon_vertices)
        throw std::invalid_argument("polygon_integral: " + std::to_string(vertices.size()) +
                                    " vertices, at most " +
                                    std::to_string(max_polygon_vertices) + " supported");
}

dvec3 unit_or_zero(const dvec3& v) {
    double len = glm::length(v);
    return len > 0.0 ? v / len : dvec3(0.0);
}

// True when the polygon's plane passes through the origin (or the polygon has
// no area): it then covers a set of directions of measure zero.
bool degenerate_from_origin(std::span<const dvec3> v) {
    if (v.size() < 3) return true;
    dvec3 newell(0.0);
    double size2 = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        newell += glm::cross(v[i], v[(i + 1) % v.size()] - v[i]);
        size2 = std::max(size2, glm::dot(v[i], v[i]));
    }
    double len = glm::length(newell);
    if (len == 0.0) return true;
    // The largest |v_i| is the root of the largest |v_i|² (the square root
    // is monotonic and correctly rounded): one root instead of one per vertex.
    const double size = std::sqrt(size2);
    double height = std::abs(glm::dot(newell / len, v[0]));
    return height <= 1e-12 * size;
}

// Sutherland-Hodgman against the half-space dot(plane, x) ≥ 0. Vertices on the
// plane are kept as they are, so no near-duplicate points are made for them.
void clip(const ClippedPolygon& in, const dvec3& plane, ClippedPolygon& out) {
    out.count = 0;
    for (std::size_t i = 0; i < in.count; ++i) {
        const dvec3& a = in.v[i];
        const dvec3& b = in.v[(i + 1) % in.count];
        double da = glm::dot(plane, a);
        double db = glm::dot(plane, b);
        if (da >= 0.0) out.v[out.count++] = a;
        if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) {
            double t = da / (da - db);
            out.v[out.count++] = a + t * (b - a);
        }
    }
    if (out.count < 3) out.count = 0;
}

ClippedPolygon clip_twice(std::span<const dvec3> vertices, const dvec3& p1, const dvec3& p2) {
    ClippedPolygon in, mid, out;
    for (const dvec3& v : vertices) in.v[in.count++] = v;
    clip(in, p1, mid);
    clip(mid, p2, out);
    return out;
}

// Signed solid angle: positive when the vertices run so that v_i × v_{i+1}
// points into the polygon (the orientation in which the edge normals Γ_i
// below are inward). A fan is exact for a planar polygon not through the
// origin, which a clipped planar polygon still is.
double signed_solid_angle(const dvec3* v, std::size_t count) {
    if (count < 3) return 0.0;
    dvec3 a = unit_or_zero(v[0]);
    dvec3 c = unit_or_zero(v[1]);
    double sum = 0.0;
    for (std::size_t i = 1; i + 1 < count; ++i) {
        // Each vertex normalised once: this triangle's b is the last one's c.
        const dvec3 b = c;
        c = unit_or_zero(v[i + 1]);
        // Van Oosterom-Strackee; the differences keep the triple product
        // accurate for tiny triangles.
        double triple = glm::dot(a, glm::cross(b - a, c - a));
        double denom = 1.0 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a);
        sum += 2.0 * std::atan2(triple, denom);
    }
    return sum;
}

// One great-circle edge from unit vector s to unit vector e.
struct Edge {
    dvec3 gamma;   // unit normal of the edge plane, s × e normalised
    double theta;  // arc length
    dvec3 s, e;
};

// Returns false for an edge with no arc (zero length, or endpoints antipodal,
// which only happens when the polygon's plane contains the origin).
// s and e unit (or zero): unit_or_zero of the polygon's vertices, which
// units() forms once per vertex rather than once per edge end.
bool make_edge(const dvec3& s, const dvec3& e, Edge& edge) {
    edge.s = s;
    edge.e = e;
    dvec3 c = glm::cross(edge.s, edge.e - edge.s);
    double sin_theta = glm::length(c);
    if (!(sin_theta > 0.0)) return false;
    edge.gamma = c / sin_theta;
    edge.theta = std::atan2(sin_theta, glm::dot(edge.s, edge.e));
    return true;
}

// unit_or_zero of each vertex of the polygon.
std::array<dvec3, clip_capacity> units(const ClippedPolygon& poly) {
    std::array<dvec3, clip_capacity> u;
    for (std::size_t i = 0; i < poly.count; ++i) u[i] = unit_or_zero(poly.v[i]);
    return u;
}

// Lambert's sum Σ Θ_i (a·Γ_i), signed by orientation. Θ and Γ come from
// s × (e - s), which stays accurate as the edge shrinks.
double lambert_sum(const ClippedPolygon& poly, const dvec3& axis) {
    const std::array<dvec3, clip_capacity> u = units(poly);
    double sum = 0.0;
    for (std::size_t i = 0; i < poly.count; ++i) {
        Edge edge;
        if (!make_edge(u[i], u[(i + 1) % poly.count], edge)) continue;
        sum += edge.theta * glm::dot(axis, edge.gamma);
    }
    return sum;
}

// (1 - f^s) / (1 - f²) for f in [0, 1], without cancellation near f = 1.
double edge_kernel(double f, double s) {
    f = std::clamp(f, 0.0, 1.0);
    double e = 1.0 - f;
    if (e == 0.0) return 0.5 * s;
    if (f == 0.0) return 1.0;
    return -std::expm1(s * std::log1p(-e)) / (e * (1.0 + f));
}

// Gauss-Legendre nodes and weights on [-1, 1], 8 points.
constexpr std::array<double, 4> gl_x = {0.1834346424956498, 0.5255324099163290,
                                        0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> gl_w = {0.3626837833783620, 0.3137066458778873,
                                        0.2223810344533745, 0.1012285362903763};

}  // namespace

double eval_polygon_solid_angle(std::span<const dvec3> vertices) {
    check_size(vertices);
    if (degenerate_from_origin(vertices)) return 0.0;
    return std::abs(signed_solid_angle(vertices.data(), vertices.size()));
}

double eval_polygon_cosine(std::span<const dvec3> vertices, const dvec3& normal) {
    check_size(vertices);
    if (degenerate_from_origin(vertices)) return 0.0;
    ClippedPolygon in, out;
    for (const dvec3& v : vertices) in.v[in.count++] = v;
    clip(in, normal, out);
    return 0.5 * std::abs(lambert_sum(out, normal));
}

double eval_polygon_moment(std::span<const dvec3> vertices, const dvec3& axis, int m,
                           const dvec3& normal) {
    check_size(vertices);
    if (m < 0) throw std::invalid_argument("eval_polygon_moment: negative exponent");
    if (degenerate_from_origin(vertices)) return 0.0;
    ClippedPolygon poly = clip_twice(vertices, axis, normal);
    if (poly.count == 0) return 0.0;

    // Divergence theorem on the sphere with the field f^k ∇f, f = a·ω, gives
    //   I_{k+1} = (k I_{k-1} + Σ_i (a·Γ_i) E_i^k) / (k + 2),
    //   E_i^k   = ∫_edge i f^k dθ.
    // Along an edge f(θ) = α cosθ + β sinθ, and integrating (f^{k-1} f')'
    // gives E^k = ((k-1)(α²+β²) E^{k-2} + α^{k-1} β - f_e^{k-1} f'_e) / k.
    if (m == 0) return std::abs(signed_solid_angle(poly.v.data(), poly.count));

    struct EdgeState {
        double weight;     // a·Γ
        double alpha, beta, c2;
        double f_end, df_end;
        double alpha_pow, f_end_pow;  // α^{k-1}, f_e^{k-1} for the current k
        double moment;                // E^k for the current k
    };
    std::array<EdgeState, clip_capacity> edges;
    std::size_t edge_count = 0;
    const std::array<dvec3, clip_capacity> u = units(poly);
    for (std::size_t i = 0; i < poly.count; ++i) {
        Edge edge;
        if (!make_edge(u[i], u[(i + 1) % poly.count], edge)) continue;
        EdgeState& st = edges[edge_count++];
        dvec3 t = glm::cross(edge.gamma, edge.s);
        st.weight = glm::dot(axis, edge.gamma);
        st.alpha = glm::dot(axis, edge.s);
        st.beta = glm::dot(axis, t);
        st.c2 = st.alpha * st.alpha + st.beta * st.beta;
        st.f_end = glm::dot(axis, edge.e);
        st.df_end = glm::dot(axis, glm::cross(edge.gamma, edge.e));
        double half_sin = std::sin(0.5 * edge.theta);
        if (m % 2 == 1) {  // start from E^0 = Θ
            st.moment = edge.theta;
            st.alpha_pow = 0.0;  // set when advancing to E^2
            st.f_end_pow = 0.0;
        } else {  // start from E^1, with 1 - cosΘ = 2 sin²(Θ/2); powers α^0, f_e^0
            st.moment = st.alpha * std::sin(edge.theta) + st.beta * 2.0 * half_sin * half_sin;
            st.alpha_pow = 1.0;
            st.f_end_pow = 1.0;
        }
    }

    // k is the order of the edge moments held in `edges`; I holds I_{k+1}.
    int k = (m % 2 == 1) ? 0 : 1;
    double previous = 0.0;  // I_{k-1}
    if (k == 1) previous = signed_solid_angle(poly.v.data(), poly.count);
    double current = 0.0;
    for (;;) {
        double sum = 0.0;
        for (std::size_t i = 0; i < edge_count; ++i) sum += edges[i].weight * edges[i].moment;
        current = (k * previous + sum) / (k + 2);
        if (k + 1 >= m) break;
        // Advance the edge moments from order k to k + 2.
        int next = k + 2;
        for (std::size_t i = 0; i < edge_count; ++i) {
            EdgeState& st = edges[i];
            if (k == 0) {
                // E^2 needs α^1 β - f_e^1 f'_e: set the powers directly so a
                // zero α or f_e (vertex on the lobe's horizon) is harmless.
                st.alpha_pow = st.alpha;
                st.f_end_pow = st.f_end;
            } else {
                st.alpha_pow *= st.alpha * st.alpha;
                st.f_end_pow *= st.f_end * st.f_end;
            }
            st.moment = ((next - 1) * st.c2 * st.moment + st.alpha_pow * st.beta -
                         st.f_end_pow * st.df_end) /
                        next;
        }
        previous = current;
        k = next;
    }
    return std::abs(current);
}

double eval_polygon_moment_fractional(std::span<const dvec3> vertices, const dvec3& axis,
                                      double p, const dvec3& normal) {
    check_size(vertices);
    if (!(p >= 0.0)) throw std::invalid_argument("eval_polygon_moment_fractional: p < 0");
    if (degenerate_from_origin(vertices)) return 0.0;
    ClippedPolygon poly = clip_twice(vertices, axis, normal);
    if (poly.count == 0) return 0.0;

    double s = p + 1.0;
    // The integrand's peak near f = 1 is about 1/sqrt(s) wide in θ.
    double panel_width = std::min(std::numbers::pi / 4.0, 1.5 / std::sqrt(s));
    double sum = 0.0;
    const std::array<dvec3, clip_capacity> u = units(poly);
    for (std::size_t i = 0; i < poly.count; ++i) {
        Edge edge;
        if (!make_edge(u[i], u[(i + 1) % poly.count], edge)) continue;
        dvec3 t = glm::cross(edge.gamma, edge.s);
        double alpha = glm::dot(axis, edge.s);
        double beta = glm::dot(axis, t);
        int panels = std::max(1, static_cast<int>(std::ceil(edge.theta / panel_width)));
        double h = edge.theta / panels;
        double integral = 0.0;  // ∫ kernel dθ / Θ, i.e. the mean of the kernel
        for (int j = 0; j < panels; ++j) {
            double mid = (j + 0.5) * h;
            for (std::size_t q = 0; q < gl_x.size(); ++q) {
                for (double sign : {-1.0, 1.0}) {
                    double theta = mid + sign * 0.5 * h * gl_x[q];
                    double f = alpha * std::cos(theta) + beta * std::sin(theta);
                    integral += gl_w[q] * edge_kernel(f, s);
                }
            }
        }
        integral *= 0.5 / panels;
        // Θ·(a·Γ) as in lambert_sum, times the mean kernel.
        sum += edge.theta * glm::dot(axis, edge.gamma) * integral;
    }
    return std::abs(sum) / s;
}

}  // namespace glanz
