#pragma once
// Sampling points on area lights, by solid angle or by area.
//
// Solid-angle sampling draws directions uniformly in the solid angle Ω the
// light subtends, so pdf = 1/Ω and an unshadowed constant-radiance light is
// integrated with no variance from the light's shape or distance:
//   rectangles: Ureña, Fajardo, King 2013, "An area-preserving
//               parametrization for spherical rectangles";
//   triangles:  Arvo 1995, "Stratified sampling of spherical triangles".
// Both maps lose precision for lights that are tiny or seen almost edge-on,
// and the rectangle map needs a right angle between the edges:
// is_stable() says when, and the caller then samples by area instead (below),
// which is close to ideal exactly when the light is tiny.
//
// Conventions: all positions in world space, double precision; u1, u2 in
// [0, 1); every pdf returned by a sample_ function is with respect to solid
// angle at the shading point, except AreaSample::pdf_area.
#include <numbers>

#include <glm/glm.hpp>

namespace glanz {

// A point on a light, reached from the shading point `origin`.
struct DirectionSample {
    glm::dvec3 point{0.0};
    glm::dvec3 direction{0.0};  // unit, origin → point
    double distance = 0.0;
    double pdf = 0.0;  // w.r.t. solid angle; 0 means: no sample (skip it)
};

// Limits of the solid-angle maps, from measuring how far the area of the
// sub-region picked by u1 is from u1·Ω (below 1e-8 inside the limits).
// Below min_stable_solid_angle the light spans < 1e-3 rad, so the area pdf is
// within ~0.1% of uniform in solid angle anyway. Arvo's map degrades as Ω
// approaches 2π (1e-6 at 2π - 1e-5); Ureña's does not, and needs only the
// point to be off the light's plane (by 1e-9 of the light's size).
inline constexpr double min_stable_solid_angle = 1e-6;
inline constexpr double max_stable_triangle_solid_angle = 2.0 * std::numbers::pi - 1e-3;

// --- Ureña et al.: the parallelogram corner + s·edge1 + t·edge2, s, t in [0, 1].
struct SphericalRectangle {
    glm::dvec3 origin{0.0};
    glm::dvec3 x{0.0}, y{0.0}, z{0.0};  // frame: edge1, edge2, away from the light
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0, z0 = 0;  // the light in that frame
    double b0 = 0, b1 = 0, k = 0, angle_sum = 0;    // the map's constants
    double c0_sq = 0;  // 1 − b0², formed without cancellation: z0² / (y0² + z0²)
    double solid_angle = 0.0;  // Ω, accurate also when tiny
    bool rectangular = false;  // edge1 ⊥ edge2 to 1e-9 relative
};

SphericalRectangle make_spherical_rectangle(const glm::dvec3& origin, const glm::dvec3& corner,
                                            const glm::dvec3& edge1, const glm::dvec3& edge2);
// False for a non-rectangular parallelogram: Ureña's map assumes right
// angles, and the caller samples by area instead.
bool is_stable(const SphericalRectangle& rect);
DirectionSample sample_spherical_rectangle(const SphericalRectangle& rect, double u1, double u2);

// --- Arvo: the triangle v0 v1 v2.
struct SphericalTriangle {
    glm::dvec3 origin{0.0};
    glm::dvec3 a{0.0}, b{0.0}, c{0.0};  // unit directions to v0, v1, v2
    glm::dvec3 plane_point{0.0}, plane_normal{0.0};
    double alpha = 0.0;  // the spherical triangle's angle at a
    double solid_angle = 0.0;
};

SphericalTriangle make_spherical_triangle(const glm::dvec3& origin, const glm::dvec3& v0,
                                          const glm::dvec3& v1, const glm::dvec3& v2);
bool is_stable(const SphericalTriangle& tri);
DirectionSample sample_spherical_triangle(const SphericalTriangle& tri, double u1, double u2);

// --- Uniform area sampling.
struct AreaSample {
    glm::dvec3 point{0.0};
    glm::dvec3 normal{0.0};  // unit, the light's front side
    double pdf_area = 0.0;   // 1 / area
};

AreaSample sample_parallelogram(const glm::dvec3& corner, const glm::dvec3& edge1,
                                const glm::dvec3& edge2, double u1, double u2);
AreaSample sample_triangle(const glm::dvec3& v0, const glm::dvec3& v1, const glm::dvec3& v2,
                           double u1, double u2);
// Concentric map (Shirley-Chiu), so stratified (u1, u2) stay stratified.
AreaSample sample_disk(const glm::dvec3& center, const glm::dvec3& normal, double radius,
                       double u1, double u2);

// pdf_ω = pdf_A · d² / |cos θ_light|. Returns a DirectionSample from origin;
// pdf 0 when the light is seen exactly edge-on or the point is the origin.
DirectionSample to_solid_angle(const AreaSample& sample, const glm::dvec3& origin);

}  // namespace glanz
