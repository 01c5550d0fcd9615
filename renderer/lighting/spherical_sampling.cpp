#include "lighting/spherical_sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/atan2_lanes.h"
#include "lighting/polygon_integral.h"

namespace glanz {
namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

// Angle between two unit vectors; atan2 keeps it accurate near 0 and π.
double angle_between(const dvec3& a, const dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

double safe_sqrt(double x) { return std::sqrt(std::max(0.0, x)); }

// Unit component of v orthogonal to unit vector n.
dvec3 orthogonal_unit(const dvec3& v, const dvec3& n) {
    dvec3 w = v - glm::dot(v, n) * n;
    double len = glm::length(w);
    return len > 0.0 ? w / len : dvec3(0.0);
}

DirectionSample towards(const dvec3& origin, const dvec3& point, double pdf) {
    DirectionSample s;
    s.point = point;
    dvec3 d = point - origin;
    s.distance = glm::length(d);
    if (!(s.distance > 0.0)) return DirectionSample{};
    s.direction = d / s.distance;
    s.pdf = pdf;
    return s;
}

}  // namespace

// ---------------------------------------------------------------------------
// Spherical rectangle

SphericalRectangle make_spherical_rectangle(const dvec3& origin, const dvec3& corner,
                                            const dvec3& edge1, const dvec3& edge2) {
    SphericalRectangle r;
    r.origin = origin;
    double len1 = glm::length(edge1), len2 = glm::length(edge2);
    if (!(len1 > 0.0 && len2 > 0.0)) return r;
    r.rectangular = std::abs(glm::dot(edge1, edge2)) <= 1e-9 * len1 * len2;
    std::array<dvec3, 4> quad = {corner - origin, corner + edge1 - origin,
                                 corner + edge1 + edge2 - origin, corner + edge2 - origin};
    r.solid_angle = eval_polygon_solid_angle(quad);
    if (!r.rectangular) return r;

    // Local frame with the light in the plane z = z0 < 0.
    r.x = edge1 / len1;
    r.y = edge2 / len2;
    r.z = glm::cross(r.x, r.y);
    dvec3 d = corner - origin;
    r.z0 = glm::dot(d, r.z);
    if (r.z0 > 0.0) {
        r.z = -r.z;
        r.z0 = -r.z0;
    }
    r.x0 = glm::dot(d, r.x);
    r.y0 = glm::dot(d, r.y);
    r.x1 = r.x0 + len1;
    r.y1 = r.y0 + len2;
    if (r.z0 == 0.0) return r;

    // The spherical rectangle's angles at its corners, between the planes
    // through the origin and each pair of adjacent edges. In this frame the
    // edge planes' normals are (0, z0, −y0), (−z0, 0, x1), (0, −z0, y1) and
    // (z0, 0, −x0) up to length, so the angle at corner v is the atan2 of
    // |z0|·|v| and a product of two of its coordinates: no normals need to
    // be formed, and atan2 needs no unit vectors.
    const double z = std::abs(r.z0), zz = r.z0 * r.z0;
    auto norm = [&](double a, double b) { return std::sqrt(a * a + b * b + zz); };
    // The four at once (core/atan2_lanes.h).
    const double sines[4] = {z * norm(r.x1, r.y0), z * norm(r.x1, r.y1), z * norm(r.x0, r.y1), z * norm(r.x0, r.y0)};
    const double cosines[4] = {r.x1 * r.y0, -r.x1 * r.y1, r.x0 * r.y1, -r.x0 * r.y0};
    double g[4];
    atan2_lanes(sines, cosines, g, 4);
    const double g0 = g[0], g1 = g[1], g2 = g[2], g3 = g[3];
    // b0, b1: the z of the unit normals of the edges y = y0 and y = y1.
    r.b0 = -r.y0 / std::sqrt(r.y0 * r.y0 + zz);
    r.b1 = r.y1 / std::sqrt(r.y1 * r.y1 + zz);
    r.c0_sq = zz / (r.y0 * r.y0 + zz);
    r.k = 2.0 * pi - g2 - g3;
    r.angle_sum = g0 + g1 + g2 + g3 - 2.0 * pi;
    return r;
}

bool is_stable(const SphericalRectangle& rect) {
    double size = std::max(rect.x1 - rect.x0, rect.y1 - rect.y0);
    return rect.rectangular && std::abs(rect.z0) > 1e-9 * size &&
           rect.solid_angle >= min_stable_solid_angle;
}

DirectionSample sample_spherical_rectangle(const SphericalRectangle& r, double u1, double u2) {
    if (!(r.solid_angle > 0.0) || r.z0 == 0.0) return DirectionSample{};
    // 1. u1 picks the x at which the sub-rectangle [x0, x] has area u1·Ω.
    // Ureña et al. form fu = g / sin(au), g = cos(au)·b0 − b1, then
    // cu = sign(fu) / √(fu² + b0²) and xu = −cu·z0 / √(1 − cu²). Since
    // 1 − b0² = c0², that is xu = −z0·sin(au)·sign(g) / √(g² − c0²·sin²(au)):
    // the same value with one square root and one division instead of three
    // of each. Where rounding makes the root's argument ≤ 0 (cu = ±1 above)
    // xu is ±∞ and clamps to the end, as cu's clamp did.
    const double au = u1 * r.angle_sum + r.k;
    const double sin_au = std::sin(au), cos_au = std::cos(au);
    const double g = cos_au * r.b0 - r.b1;
    const double root = std::copysign(safe_sqrt(g * g - r.c0_sq * sin_au * sin_au), g);
    const double xu = std::clamp(-r.z0 * sin_au / root, r.x0, r.x1);
    // 2. u2 is uniform in the sine of the elevation along that line, whose
    // squared distance from the origin is d2.
    const double d2 = xu * xu + r.z0 * r.z0;
    const double h0 = r.y0 / std::sqrt(d2 + r.y0 * r.y0);
    const double h1 = r.y1 / std::sqrt(d2 + r.y1 * r.y1);
    const double hv = h0 + u2 * (h1 - h0);
    const double hv2 = hv * hv;
    const double yv = std::clamp(hv2 < 1.0 - 1e-14 ? hv * std::sqrt(d2 / (1.0 - hv2)) : r.y1, r.y0, r.y1);
    // The direction from the offset in the frame: no subtraction of the
    // origin from the point, and one division for the three components.
    DirectionSample s;
    const dvec3 v = xu * r.x + yv * r.y + r.z0 * r.z;
    const double len = glm::length(v);
    if (!(len > 0.0)) return DirectionSample{};
    s.point = r.origin + v;
    s.distance = len;
    s.direction = v * (1.0 / len);
    s.pdf = 1.0 / r.solid_angle;
    return s;
}

// ---------------------------------------------------------------------------
// Spherical triangle

SphericalTriangle make_spherical_triangle(const dvec3& origin, const dvec3& v0, const dvec3& v1,
                                          const dvec3& v2) {
    SphericalTriangle t;
    t.origin = origin;
    std::array<dvec3, 3> rel = {v0 - origin, v1 - origin, v2 - origin};
    t.solid_angle = eval_polygon_solid_angle(rel);
    dvec3 n = glm::cross(v1 - v0, v2 - v0);
    double len = glm::length(n);
    if (!(t.solid_angle > 0.0) || !(len > 0.0)) {
        t.solid_angle = 0.0;
        return t;
    }
    t.plane_point = v0;
    t.plane_normal = n / len;
    t.a = glm::normalize(rel[0]);
    t.b = glm::normalize(rel[1]);
    t.c = glm::normalize(rel[2]);
    t.alpha = angle_between(orthogonal_unit(t.b, t.a), orthogonal_unit(t.c, t.a));
    return t;
}

bool is_stable(const SphericalTriangle& tri) {
    return tri.solid_angle >= min_stable_solid_angle &&
           tri.solid_angle <= max_stable_triangle_solid_angle && std::sin(tri.alpha) > 1e-6;
}

DirectionSample sample_spherical_triangle(const SphericalTriangle& t, double u1, double u2) {
    if (!(t.solid_angle > 0.0)) return DirectionSample{};
    // 1. u1 picks the sub-triangle (a, b, c') of area u1·Ω, with c' on arc ac.
    double area = u1 * t.solid_angle;
    double s = std::sin(area - t.alpha), c = std::cos(area - t.alpha);
    double cos_alpha = std::cos(t.alpha), sin_alpha = std::sin(t.alpha);
    double u = c - cos_alpha;
    double v = s + sin_alpha * glm::dot(t.a, t.b);
    double q = ((v * c - u * s) * cos_alpha - v) / ((v * s + u * c) * sin_alpha);
    q = std::clamp(q, -1.0, 1.0);
    dvec3 c_prime = q * t.a + safe_sqrt(1.0 - q * q) * orthogonal_unit(t.c, t.a);
    // 2. u2 is uniform in cos of the angle from b along the arc b c'.
    double z = 1.0 - u2 * (1.0 - glm::dot(c_prime, t.b));
    dvec3 dir = glm::normalize(z * t.b + safe_sqrt(1.0 - z * z) * orthogonal_unit(c_prime, t.b));
    // The point on the light along that direction.
    double denom = glm::dot(t.plane_normal, dir);
    if (denom == 0.0) return DirectionSample{};
    double dist = glm::dot(t.plane_normal, t.plane_point - t.origin) / denom;
    if (!(dist > 0.0)) return DirectionSample{};
    DirectionSample out;
    out.direction = dir;
    out.distance = dist;
    out.point = t.origin + dist * dir;
    out.pdf = 1.0 / t.solid_angle;
    return out;
}

// ---------------------------------------------------------------------------
// Area sampling

AreaSample sample_parallelogram(const dvec3& corner, const dvec3& edge1, const dvec3& edge2,
                                double u1, double u2) {
    dvec3 n = glm::cross(edge1, edge2);
    double area = glm::length(n);
    AreaSample s;
    s.point = corner + u1 * edge1 + u2 * edge2;
    if (area > 0.0) {
        s.normal = n / area;
        s.pdf_area = 1.0 / area;
    }
    return s;
}

AreaSample sample_triangle(const dvec3& v0, const dvec3& v1, const dvec3& v2, double u1,
                           double u2) {
    dvec3 n = glm::cross(v1 - v0, v2 - v0);
    double area = 0.5 * glm::length(n);
    // Folding the unit square keeps both uniformity and low distortion of
    // stratified inputs better than the square-root map's pinch at v0.
    if (u1 + u2 > 1.0) {
        u1 = 1.0 - u1;
        u2 = 1.0 - u2;
    }
    AreaSample s;
    s.point = v0 + u1 * (v1 - v0) + u2 * (v2 - v0);
    if (area > 0.0) {
        s.normal = n / (2.0 * area);
        s.pdf_area = 1.0 / area;
    }
    return s;
}

AreaSample sample_disk(const dvec3& center, const dvec3& normal, double radius, double u1,
                       double u2) {
    // Orthonormal frame around the normal (Duff et al. 2017).
    dvec3 n = glm::normalize(normal);
    double sign = std::copysign(1.0, n.z);
    double a = -1.0 / (sign + n.z);
    double b = n.x * n.y * a;
    dvec3 t1(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    dvec3 t2(b, sign + n.y * n.y * a, -n.y);
    // Concentric map of [-1, 1]² onto the unit disk.
    double sx = 2.0 * u1 - 1.0, sy = 2.0 * u2 - 1.0;
    double r = 0.0, phi = 0.0;
    if (sx != 0.0 || sy != 0.0) {
        if (std::abs(sx) > std::abs(sy)) {
            r = sx;
            phi = (pi / 4.0) * (sy / sx);
        } else {
            r = sy;
            phi = pi / 2.0 - (pi / 4.0) * (sx / sy);
        }
    }
    AreaSample s;
    s.point = center + radius * r * (std::cos(phi) * t1 + std::sin(phi) * t2);
    s.normal = n;
    s.pdf_area = radius > 0.0 ? 1.0 / (pi * radius * radius) : 0.0;
    return s;
}

DirectionSample to_solid_angle(const AreaSample& sample, const dvec3& origin) {
    DirectionSample s = towards(origin, sample.point, 0.0);
    double cos_light = std::abs(glm::dot(sample.normal, s.direction));
    if (!(s.distance > 0.0) || !(cos_light > 0.0) || !(sample.pdf_area > 0.0)) {
        s.pdf = 0.0;
        return s;
    }
    s.pdf = sample.pdf_area * s.distance * s.distance / cos_light;
    return s;
}

}  // namespace glanz
