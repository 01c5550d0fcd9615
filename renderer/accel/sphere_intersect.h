#pragma once
// Ray–sphere intersection, accurate enough to be the ground truth.
#include "scene/scene.h"

namespace glanz {

// The nearest distance t along the unit direction u = d/|d| in (lo, hi),
// lo = tnear·|d|, hi = tfar·|d|, where o + t·u meets the sphere, or −1;
// f = o − centre. Shared by the hit and the occlusion test so that both
// decide with the same bits.
//
// In double, and with the discriminant formed from the distance of the
// centre to the ray's line (Haines et al., Ray Tracing Gems, ch. 7), which
// does not cancel catastrophically for small spheres far from the origin.
inline double sphere_distance(const Sphere& s, const dvec3& f, const dvec3& u, double lo, double hi) {
    const double r = s.radius;
    const double b = -glm::dot(f, u);
    const dvec3 l = f + b * u;  // centre to the closest point on the line
    const double disc = r * r - glm::dot(l, l);
    if (disc < 0) return -1;
    const double c = glm::dot(f, f) - r * r;
    const double q = b + std::copysign(std::sqrt(disc), b);
    double t0 = q != 0 ? c / q : 0, t1 = q;
    if (t0 > t1) std::swap(t0, t1);
    return t0 > lo && t0 < hi ? t0 : (t1 > lo && t1 < hi ? t1 : -1);
}

// Whether the line of o + t·d, f = o − centre, clearly misses the sphere,
// told without a square root or a division: the squared distance of the
// centre to the line, |f × d|² / |d|², more than r² by a margin of 1e-9 of
// |f|² + r² (a million times the rounding of either way of computing it)
// means sphere_distance's discriminant is negative too. False for NaN.
//
// Most rays that reach a sphere miss it: Embree hands a scene's few spheres
// every ray of a packet (their BVH is one leaf, without a box to test), and
// a shadow ray's box test is loose.
inline bool clearly_misses(const dvec3& f, const dvec3& d, double r2) {
    const dvec3 side = glm::cross(f, d);
    return glm::dot(side, side) > (r2 + 1e-9 * (glm::dot(f, f) + r2)) * glm::dot(d, d);
}

// The nearest t in (tnear, tfar) where o + t·d meets the sphere, or −1. The
// outward unit normal at that point goes to `normal` unless it is null (a
// shadow ray needs none). Without the quick rejection: what the hit and the
// shadow-ray test must agree with.
inline float sphere_hit(const Sphere& s, const vec3& o, const vec3& d, float tnear, float tfar, vec3* normal) {
    const dvec3 dd(d);
    const dvec3 f = dvec3(o) - dvec3(s.center);
    const double dlen = glm::length(dd);
    if (!(dlen > 0)) return -1;
    const dvec3 u = dd / dlen;
    const double t = sphere_distance(s, f, u, double(tnear) * dlen, double(tfar) * dlen);
    if (t < 0) return -1;
    if (normal) *normal = vec3(glm::normalize(f + t * u));
    const float tf = float(t / dlen);
    // Keep the float distance strictly inside the interval Embree gave us.
    if (!(tf > tnear) || !(tf < tfar)) return -1;
    return tf;
}

// sphere_hit, after the quick rejection of a ray that clearly misses.
inline float intersect_sphere(const Sphere& s, const vec3& o, const vec3& d, float tnear, float tfar, vec3& normal) {
    if (clearly_misses(dvec3(o) - dvec3(s.center), dvec3(d), double(s.radius) * double(s.radius))) return -1;
    return sphere_hit(s, o, d, tnear, tfar, &normal);
}

// Whether intersect_sphere would report a hit, without the normal.
inline bool occludes_sphere(const Sphere& s, const vec3& o, const vec3& d, float tnear, float tfar) {
    if (clearly_misses(dvec3(o) - dvec3(s.center), dvec3(d), double(s.radius) * double(s.radius))) return false;
    return sphere_hit(s, o, d, tnear, tfar, nullptr) >= 0;
}

}  // namespace glanz
