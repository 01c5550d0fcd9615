#pragma once
// Each emitter shape's part of the area-light estimators (area_estimators.h),
// one overload per shape of scene/area_light.h, so that the estimators
// dispatch on the shape once (std::visit) and then run shape-specific code:
//   make_sampler, sample   a direction towards the light, by solid angle or
//                          by area (spherical_sampling.h);
//   faces                  the one-sided emitter's front faces a point;
//   exact_cosine,          the exact unshadowed integrals over the polygons
//   exact_moment           whose emitting side faces the point.
// All in double precision (see area_light.h).
#include "core/packet.h"
#include "lighting/spherical_sampling.h"
#include "scene/area_light.h"

#include <array>
#include <type_traits>

namespace glanz {

// One direction towards the light, with what the shadow ray needs.
// `direction` points from the shading point to `point` but need not be unit,
// and `weight` is 1 / (pdf · |direction|), pdf w.r.t. solid angle, so that
// dot(n, direction) · weight is the cosine weight cos θ / pdf whatever the
// length. The spherical maps give unit directions and weight 1 / pdf (Ω for
// a rectangle); the area map gives v = point − origin, of length d, and
// A · |cos θ_light| / d³ = A · |n_light · v| / d⁴, which takes no square
// root and one division where a unit direction and its pdf take a root
// and five divisions. The shadow ray needs only the direction's sign
// against the surface (visibility.h) and the point.
struct Direction {
    glm::dvec3 point{0.0}, direction{0.0}, light_normal{0.0};
    double weight = 0.0;  // 1 / (pdf · |direction|); 0: no sample
};

// A shape's sampler at one shading point: the spherical maps are set up once
// and reused for every sample. By solid angle where the map is stable
// (is_stable), else by area: a disk always by area, a sheared
// parallelogram too.
// What does not vary from sample to sample is worked out once per point
// with the same operations as per sample, so that the samples keep their bits.
struct QuadSampler {
    const QuadEmitter* quad = nullptr;
    glm::dvec3 origin{0.0};
    SphericalRectangle rect;
    bool rect_ok = false;
    glm::dvec3 front{0.0};  // normalize(edge1 × edge2), the light normal of every sample
    double area = 0.0;      // |edge1 × edge2|, for the area map's weight
};
struct DiskSampler {
    const DiskEmitter* disk = nullptr;
    glm::dvec3 origin{0.0};
};
struct TriangleSampler {
    const TriangleEmitter* triangle = nullptr;
    glm::dvec3 origin{0.0};
    SphericalTriangle tri;
    bool tri_ok = false;
};
// A mesh picks a triangle in proportion to its area; its spherical triangle
// is set up per sample.
struct MeshSampler {
    const MeshEmitter* mesh = nullptr;
    glm::dvec3 origin{0.0};
    bool by_solid_angle = false;
};

QuadSampler make_sampler(const QuadEmitter& q, const glm::dvec3& origin, bool by_solid_angle);
DiskSampler make_sampler(const DiskEmitter& d, const glm::dvec3& origin, bool by_solid_angle);
TriangleSampler make_sampler(const TriangleEmitter& t, const glm::dvec3& origin, bool by_solid_angle);
MeshSampler make_sampler(const MeshEmitter& m, const glm::dvec3& origin, bool by_solid_angle);

// The direction for (u1, u2) in [0, 1)²; pdf 0 where there is none.
Direction sample(const QuadSampler& s, double u1, double u2);
Direction sample(const DiskSampler& s, double u1, double u2);
Direction sample(const TriangleSampler& s, double u1, double u2);
Direction sample(const MeshSampler& s, double u1, double u2);

// Whether, seen from p, sampling by area is nearly sampling by solid angle:
// the factor cos θ_light / d² between the two varies over the emitter by at
// most `spread` (max/min). A planar emitter's is h/d³ with h the distance
// to its plane, so the bound is (d_far / d_near)³. Only a rectangle says
// yes (its nearest point is the clamped foot of p); the other shapes keep
// their maps.
bool nearly_uniform_by_area(const QuadEmitter& q, const glm::dvec3& p, double spread);
template <class Shape>
bool nearly_uniform_by_area(const Shape&, const glm::dvec3&, double) {
    return false;
}

// The emitter's outline (a disk's: its polygon), for the adaptive
// estimator's probes (area_estimators.h): made once per call, then the
// points at t[k] in [0, 1), by length along it, for a packet's lanes at
// once (a lane loop per step), with the emitter's front normal. A mesh has
// none (size 0).
struct Outline {
    std::array<glm::dvec3, disk_polygon_segments> v{};
    std::array<double, disk_polygon_segments + 1> at{};  // length up to v[i]
    int size = 0;
    glm::dvec3 normal{0.0};
    void points(const double (&t)[packet_width], glm::dvec3 (&out)[packet_width]) const;
};
Outline make_outline(const QuadEmitter& q);
Outline make_outline(const DiskEmitter& d);
Outline make_outline(const TriangleEmitter& t);
Outline make_outline(const MeshEmitter& m);
// Whether make_outline gives the shape an outline (size > 0).
template <class Shape>
constexpr bool has_outline(const Shape&) {
    return !std::is_same_v<Shape, MeshEmitter>;
}

// The front of the planar emitter faces p (p strictly on its front side).
// A mesh, which need not be planar, faces every point: its triangles are
// tested one by one where it matters.
bool faces(const QuadEmitter& q, const glm::dvec3& p);
bool faces(const DiskEmitter& d, const glm::dvec3& p);
bool faces(const TriangleEmitter& t, const glm::dvec3& p);
bool faces(const MeshEmitter& m, const glm::dvec3& p);

// ∫ max(0, n·ω) dω over the directions in which p sees an emitting side (the
// front, or both when two_sided). n unit.
// One per shape (QuadEmitter, DiskEmitter, TriangleEmitter, MeshEmitter),
// instantiated in emitter_shapes.cpp.
template <class Shape>
double exact_cosine(const Shape& shape, bool two_sided, const glm::dvec3& p, const glm::dvec3& n);

// Arvo's moment ∫ max(0, axis·ω)^exponent dω over the same directions with
// n·ω > 0: the closed form for integer exponents up to 1024, else the edge
// quadrature (polygon_integral.h). Exponent 0 is the lighting model's lobe
// of 1 on all of n·ω > 0, whatever axis·ω. axis, n unit.
template <class Shape>
double exact_moment(const Shape& shape, bool two_sided, const glm::dvec3& p, const glm::dvec3& axis, double exponent,
                    const glm::dvec3& n);

}  // namespace glanz
