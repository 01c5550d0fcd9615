#pragma once
// Area lights: emitters of constant radiance L over a quad, disk, triangle or
// triangle mesh, as plain data. How their light is estimated at a point is in
// lighting/area_estimators.h.
//
// Units follow the lecture (no 1/π): a point with normal n receives
//   rd·L·∫ max(0, n·ω) V(ω) dω  +  rs·L·∫ spec(ω) V(ω) dω
// over the directions ω in which it sees the emitter's emitting side. A light
// given by its intensity I has L = I / A (A the area of one side), so seen
// head-on from afar it is the point light of intensity I; off its axis it is
// a Lambertian emitter, I·cos θ_light.
//
// The geometry is kept in double precision: the integrals and the solid-angle
// maps cancel heavily for small or distant emitters, and the positions come
// from the scene file in float, which double holds exactly.
#include "core/color.h"
#include "core/math.h"

#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <variant>
#include <vector>

namespace glanz {

// How the integral over the emitter is estimated (see area_estimators.h).
enum class AreaSampling { uniform, stratified, solid_angle, sobol, analytic };
inline constexpr std::string_view area_sampling_names[] = {"uniform", "stratified", "solid-angle", "sobol", "analytic"};

// Whether an analytic light's samples are a budget (area_estimators.h): a
// shading point whose first `pilot` samples all agree (all visible or all
// blocked) stops there (`pilot`), or goes on with probability 1/8 and
// reweights what the rest change (`unbiased`: the expectation of all N).
enum class AreaAdaptive { off, pilot, unbiased };
inline constexpr int default_area_pilot = 4;

struct AreaTriangle {
    glm::dvec3 v0{0.0}, v1{0.0}, v2{0.0};  // counter-clockwise seen from the front
};

// The shapes, a closed set: each one's sampling and exact integrals are
// overloads in lighting/emitter_shapes.h.

// corner + s·edge1 + t·edge2, s, t in [0, 1]; front = edge1 × edge2.
struct QuadEmitter {
    glm::dvec3 corner{0.0}, edge1{1, 0, 0}, edge2{0, 1, 0};
};

// front = normal (unit). `fan` is its area-preserving polygon of
// disk_polygon_segments sides as triangles around the centre, which
// `analytic` integrates (set once here, not per point).
struct DiskEmitter {
    glm::dvec3 center{0.0}, normal{0, 0, 1};
    double radius = 1.0;
    std::vector<AreaTriangle> fan;
};

struct TriangleEmitter {
    AreaTriangle triangle;  // with non-zero area
};

// Triangles with non-zero area only; cdf[i] = (area of triangles 0 … i) /
// area, cdf.back() == 1.
struct MeshEmitter {
    std::vector<AreaTriangle> triangles;
    std::vector<double> cdf;
};

using EmitterShape = std::variant<QuadEmitter, DiskEmitter, TriangleEmitter, MeshEmitter>;

struct AreaLight {
    EmitterShape shape;
    double area = 1.0;  // of one side
    Color radiance{1.f};  // L
    bool two_sided = false;  // emit from the back side too (each side with L)
    int samples = 16;        // per shading point (stratified: rounded up to a square)
    AreaSampling sampling = AreaSampling::analytic;  // the most efficient in docs/experiments/area.md
    AreaAdaptive adaptive = AreaAdaptive::pilot;     // analytic only; off for the other strategies
    int pilot = default_area_pilot;                  // in [1, samples]
    bool shadows = true;
};

// The side m of the m × m grid that stratified sampling takes for `samples`
// (rounded up to a square), and the samples a shading point takes.
inline int stratified_grid(int samples) { return int(std::ceil(std::sqrt(double(samples)))); }
inline int samples_taken(const AreaLight& l) {
    return l.sampling == AreaSampling::stratified ? stratified_grid(l.samples) * stratified_grid(l.samples) : l.samples;
}

// What the scene file gives besides the geometry. Exactly one of intensity
// and radiance is meant; `by_intensity` says which `emission` is.
struct AreaLightParams {
    Color emission{1.f};
    bool by_intensity = true;  // emission is I (L = I / A), else L
    bool two_sided = false;
    int samples = 16;
    AreaSampling sampling = AreaSampling::analytic;  // the most efficient in docs/experiments/area.md
    AreaAdaptive adaptive = AreaAdaptive::pilot;     // applies to analytic only
    int pilot = default_area_pilot;
    bool shadows = true;
};

inline constexpr int max_area_samples = 4096;
// 84 = 6 fans of 14 edges, each within the polygon integrals' vertex limit.
// The integrals of this polygon differ from the disk's by < 3e-7 relative
// when the disk is above the horizon, and < 3e-6 where it crosses it.
inline constexpr int disk_polygon_segments = 84;

// Each make_ function checks its input and throws InputError with a message
// that names the key at fault ("edge1 and edge2 span no area: …"), to which
// the caller prefixes the file and JSON path of the light.
AreaLight make_quad_light(const glm::dvec3& corner, const glm::dvec3& edge1, const glm::dvec3& edge2,
                          const AreaLightParams& params);
AreaLight make_disk_light(const glm::dvec3& center, const glm::dvec3& normal, double radius,
                          const AreaLightParams& params);
AreaLight make_triangle_light(const glm::dvec3& v0, const glm::dvec3& v1, const glm::dvec3& v2,
                              const AreaLightParams& params);
// Triangles without area are dropped (they emit nothing); a mesh with none
// left is an error.
AreaLight make_mesh_light(std::span<const AreaTriangle> triangles, const AreaLightParams& params);

// The emitter as triangles (counter-clockwise seen from the front), for the
// camera to see it and for the Accel. A disk becomes a fan of `disk_segments`
// whose polygon has the disk's area (the radius is scaled by
// disk_polygon_scale); with the default count it is the polygon `analytic`
// integrates.
std::vector<AreaTriangle> make_emitter_triangles(const AreaLight& light, int disk_segments = disk_polygon_segments);
double disk_polygon_scale(int segments);

// True when the emitter's own triangles must be in the Accel for its shadows
// to be right: a non-planar mesh can hide part of itself from a point. A
// planar emitter never blocks its own light, and shadow rays stop short of
// the sampled point (see lighting/visibility.h), so putting it in the Accel
// (to make it visible) changes nothing.
bool needs_emitter_in_accel(const AreaLight& light);

}  // namespace glanz
