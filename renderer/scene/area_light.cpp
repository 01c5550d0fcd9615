#include "scene/area_light.h"

#include "core/error.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

namespace glanz {
namespace {

using glm::dvec3;

std::string show(const dvec3& v) {
    std::ostringstream s;
    s << '[' << v.x << ", " << v.y << ", " << v.z << ']';
    return s.str();
}

std::string show(double x) {
    std::ostringstream s;
    s << x;  // 1e-12, not 0.000000
    return s.str();
}

bool finite(const dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_point(const dvec3& v, const char* key) {
    if (!finite(v)) throw InputError(std::string(key) + ": must be finite, got " + show(v));
}

// Twice the triangle's area, or 0 when its edges are parallel to rounding:
// a sliver whose normal is noise would give meaningless solid angles.
double parallelogram_area(const dvec3& a, const dvec3& b) {
    const double area = glm::length(glm::cross(a, b));
    if (!std::isfinite(area) || !(area > 1e-12 * glm::length(a) * glm::length(b))) return 0.0;
    return area;
}

// The common part: emission, sample count, radiance from intensity.
void apply_params(AreaLight& light, const AreaLightParams& params) {
    const Color& e = params.emission;
    if (!is_finite(e) || min_channel(e) < 0.f)
        throw InputError(std::string(params.by_intensity ? "intensity" : "radiance") +
                         ": must be finite and non-negative");
    if (params.samples < 1 || params.samples > max_area_samples)
        throw InputError("samples: must be in [1, " + std::to_string(max_area_samples) + "], got " +
                         std::to_string(params.samples));
    light.radiance = params.by_intensity ? e * float(1.0 / light.area) : e;
    if (!is_finite(light.radiance) || (params.by_intensity && 1.0 / light.area > std::numeric_limits<float>::max()))
        throw InputError("intensity: the radiance I / A overflows (area " + show(light.area) + ")");
    light.two_sided = params.two_sided;
    light.samples = params.samples;
    light.sampling = params.sampling;
    light.adaptive = params.sampling == AreaSampling::analytic ? params.adaptive : AreaAdaptive::off;
    if (params.pilot < 1 || params.pilot > max_area_samples)
        throw InputError("pilot: must be in [1, " + std::to_string(max_area_samples) + "], got " +
                         std::to_string(params.pilot));
    light.pilot = params.pilot;
    light.shadows = params.shadows;
}

// An orthonormal frame (t1, t2) with t1 × t2 = n (Duff et al. 2017).
void disk_frame(const dvec3& n, dvec3& t1, dvec3& t2) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z);
    const double b = n.x * n.y * a;
    t1 = dvec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    t2 = glm::cross(n, t1);
}

// The disk as a fan of `segments` triangles whose polygon has its area.
std::vector<AreaTriangle> disk_fan(const DiskEmitter& disk, int segments) {
    dvec3 t1, t2;
    disk_frame(disk.normal, t1, t2);
    const double r = disk.radius * disk_polygon_scale(segments);
    auto rim = [&](int k) {
        const double phi = 2.0 * std::numbers::pi * (k % segments) / segments;
        return disk.center + r * (std::cos(phi) * t1 + std::sin(phi) * t2);
    };
    std::vector<AreaTriangle> out;
    for (int k = 0; k < segments; ++k) out.push_back({disk.center, rim(k), rim(k + 1)});
    return out;
}

std::vector<AreaTriangle> emitter_triangles(const QuadEmitter& q, int) {
    const dvec3 c = q.corner, a = c + q.edge1, b = a + q.edge2, d = c + q.edge2;
    return {AreaTriangle{c, a, b}, AreaTriangle{c, b, d}};
}
std::vector<AreaTriangle> emitter_triangles(const DiskEmitter& d, int segments) { return disk_fan(d, segments); }
std::vector<AreaTriangle> emitter_triangles(const TriangleEmitter& t, int) { return {t.triangle}; }
std::vector<AreaTriangle> emitter_triangles(const MeshEmitter& m, int) { return m.triangles; }

}  // namespace

AreaLight make_quad_light(const dvec3& corner, const dvec3& edge1, const dvec3& edge2, const AreaLightParams& params) {
    check_point(corner, "corner");
    check_point(edge1, "edge1");
    check_point(edge2, "edge2");
    AreaLight light;
    light.shape = QuadEmitter{corner, edge1, edge2};
    light.area = parallelogram_area(edge1, edge2);
    if (light.area == 0.0)
        throw InputError("edge1 " + show(edge1) + " and edge2 " + show(edge2) +
                         " are parallel or zero: the light has no area");
    apply_params(light, params);
    return light;
}

AreaLight make_disk_light(const dvec3& center, const dvec3& normal, double radius, const AreaLightParams& params) {
    check_point(center, "center");
    check_point(normal, "normal");
    const double len = glm::length(normal);
    if (!(len > 0.0) || !std::isfinite(len)) throw InputError("normal: must not be zero, got " + show(normal));
    if (!std::isfinite(radius) || !(radius > 0.0))
        throw InputError("radius: must be > 0 (a disk of radius " + std::to_string(radius) + " has no area)");
    DiskEmitter disk{center, normal / len, radius, {}};
    disk.fan = disk_fan(disk, disk_polygon_segments);
    AreaLight light;
    light.area = std::numbers::pi * radius * radius;
    if (!(light.area > 0.0) || !std::isfinite(light.area))
        throw InputError("radius: " + std::to_string(radius) + " gives no usable area");
    light.shape = std::move(disk);
    apply_params(light, params);
    return light;
}

AreaLight make_triangle_light(const dvec3& v0, const dvec3& v1, const dvec3& v2, const AreaLightParams& params) {
    check_point(v0, "vertices[0]");
    check_point(v1, "vertices[1]");
    check_point(v2, "vertices[2]");
    AreaLight light;
    light.area = 0.5 * parallelogram_area(v1 - v0, v2 - v0);
    // The edges, not the vertices: the vertices are relative to the scene's
    // origin here, the edges the same as in the file.
    if (light.area == 0.0)
        throw InputError("the vertices are collinear (edges vertices[1] - vertices[0] = " + show(v1 - v0) +
                         " and vertices[2] - vertices[0] = " + show(v2 - v0) + "): the light has no area");
    light.shape = TriangleEmitter{{v0, v1, v2}};
    apply_params(light, params);
    return light;
}

AreaLight make_mesh_light(std::span<const AreaTriangle> triangles, const AreaLightParams& params) {
    MeshEmitter mesh;
    double total = 0.0;
    for (const AreaTriangle& t : triangles) {
        if (!finite(t.v0) || !finite(t.v1) || !finite(t.v2)) throw InputError("mesh: a vertex is not finite");
        const double a = 0.5 * parallelogram_area(t.v1 - t.v0, t.v2 - t.v0);
        if (a == 0.0) continue;
        mesh.triangles.push_back(t);
        total += a;
        mesh.cdf.push_back(total);
    }
    if (mesh.triangles.empty())
        throw InputError("mesh: none of its " + std::to_string(triangles.size()) +
                         " triangles has an area: the light has no area");
    for (double& c : mesh.cdf) c /= total;
    mesh.cdf.back() = 1.0;
    AreaLight light;
    light.shape = std::move(mesh);
    light.area = total;
    apply_params(light, params);
    return light;
}

double disk_polygon_scale(int segments) {
    const double step = 2.0 * std::numbers::pi / segments;
    return std::sqrt(step / std::sin(step));
}

std::vector<AreaTriangle> make_emitter_triangles(const AreaLight& light, int disk_segments) {
    return std::visit([&](const auto& shape) { return emitter_triangles(shape, disk_segments); }, light.shape);
}

bool needs_emitter_in_accel(const AreaLight& light) {
    const auto* mesh = std::get_if<MeshEmitter>(&light.shape);
    if (!mesh) return false;
    const AreaTriangle& t0 = mesh->triangles.front();
    const dvec3 n = glm::normalize(glm::cross(t0.v1 - t0.v0, t0.v2 - t0.v0));
    const double size = std::sqrt(light.area);
    for (const AreaTriangle& t : mesh->triangles)
        for (const dvec3& v : {t.v0, t.v1, t.v2})
            if (std::abs(glm::dot(n, v - t0.v0)) > 1e-9 * size) return true;
    return false;
}

}  // namespace glanz
