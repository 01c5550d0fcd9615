#include "render/plan.h"

#include "lighting/spectral_colors.h"
#include "scene/spectral_scene.h"
#include "shading/vertex_cache.h"

#include <algorithm>
#include <cmath>

namespace glanz {

Plan make_plan(const Scene& s) {
    Plan p;
    p.meshes = s.meshes.size();
    p.exact_spheres = s.spheres.size();
    p.triangles = triangle_count(s);
    p.vertices = vertex_count(s);
    bool any_shadow_light = false;
    int direct_lights = 0;
    for (const Light& l : s.lights) {
        if (const auto* a = std::get_if<AmbientLight>(&l)) {
            ++p.ambient_lights;
            p.ambient += a->intensity;
        } else {
            ++direct_lights;
        }
        if (std::holds_alternative<PointLight>(l)) ++p.point_lights;
        if (std::holds_alternative<DirectionalLight>(l)) ++p.directional_lights;
        if (std::holds_alternative<SpotLight>(l)) ++p.spot_lights;
        if (std::holds_alternative<GoniometricLight>(l)) ++p.goniometric_lights;
        if (const auto* al = std::get_if<AreaLight>(&l)) {
            ++p.area_lights;
            p.area_samples += samples_taken(*al);
        }
        any_shadow_light = any_shadow_light || casts_shadows(l);
    }
    bool vertex_shadows = false;
    auto uses = [&](int material) {
        if (direct_lights > 0 && !is_black(s.materials[material].specular)) p.specular = true;
    };
    for (const Mesh& m : s.meshes) {
        uses(m.material);
        if (m.shading.algorithm == ShadingAlgorithm::phong) p.per_pixel_lighting = true;
        else p.vertex_lighting = true;
        // Flat shading at the centroid is lit per pixel, without shadows.
        if (traces_vertex_shadows(m.shading)) vertex_shadows = true;
    }
    for (const Sphere& sp : s.spheres) {
        uses(sp.material);
        p.per_pixel_lighting = true;
    }
    p.shadows = any_shadow_light && (p.per_pixel_lighting || vertex_shadows);
    p.supersampling = s.image.spp > 1;
    p.adaptive = s.image.target_error > 0;
    for (Aov a : s.output.aovs) {
        switch (a) {
            case Aov::depth: p.aov_depth = true; break;
            case Aov::normal: p.aov_normal = true; break;
            case Aov::position: p.aov_position = true; break;
            case Aov::albedo: p.aov_albedo = true; break;
            case Aov::object: p.aov_object = true; break;
            case Aov::lights: p.aov_lights = true; break;
            case Aov::window_depth: p.aov_window_depth = true; break;
            case Aov::eye_normal: p.aov_eye_normal = true; break;
            case Aov::alpha: p.aov_alpha = true; break;
            case Aov::error: p.aov_error = true; break;
        }
    }
    // Memory, as the peak resident size of a render measured by
    // /usr/bin/time (docs/performance.md): the process itself (libraries,
    // threads, a trivial scene: 14 MiB, and 2 MiB for the EXR plugin, counted
    // always, as the scene does not know its output), the meshes in our
    // arrays (positions and normals, indices, Gouraud's vertex shadow
    // starts; Embree reads them in place),
    // the BVH at the peak of its build (94 bytes per triangle for Embree's
    // triangles, 32 in a compact BVH from compact_bvh_triangles on, 136 for
    // the watertight test's user geometry with its padded boxes), the image
    // plugin (OpenImageIO's libraries, 125 MiB) beside the BVH when textures
    // are read with it, the film and every AOV layer with the image's copy and
    // encoding in memory (2.25 times the layers, as measured for EXR with
    // every AOV), the vertex cache. A JPEG or TIFF output loads the image
    // plugin after the BVH is freed: info says so (image_plugin_bytes).
    const std::size_t pixels = std::size_t(s.image.width) * s.image.height;
    std::size_t layers = 3 + (p.aov_depth ? 1 : 0) + (p.aov_normal ? 3 : 0) + (p.aov_position ? 3 : 0) +
                         (p.aov_albedo ? 3 : 0) + (p.aov_object ? 1 : 0) + (p.aov_lights ? 3 * s.lights.size() : 0) +
                         (p.aov_window_depth ? 1 : 0) + (p.aov_eye_normal ? 3 : 0) + (p.aov_alpha ? 1 : 0) + (p.aov_error ? 3 : 0) +
                         (p.aov_error || p.adaptive ? 14 : 0);  // the batches' moments: 56 bytes
    const bool watertight = s.triangles == TriangleTest::watertight;
    const std::size_t bvh = watertight ? 136 : p.triangles >= compact_bvh_triangles ? 32 : 94;
    p.textures = std::any_of(s.materials.begin(), s.materials.end(),
                             [](const Material& m) { return !m.diffuse_texture.empty(); });
    std::size_t shadow_starts = 0;  // Gouraud vertex_shadows: a start per vertex
    for (const Mesh& m : s.meshes) shadow_starts += m.shadow_starts.size();
    p.memory_bytes = (std::size_t(16) << 20) + p.vertices * 24 + shadow_starts * 12 + p.triangles * 12 + p.triangles * bvh +
                     (p.textures ? image_plugin_bytes : 0) + pixels * layers * 4 * 9 / 4;
    // A spectral frame lights its vertices per sample, without the cache (render.cpp).
    if (p.vertex_lighting && !s.spectral) p.memory_bytes += vertex_cache_bytes(s, p.aov_lights);
    if (s.spectral) p.memory_bytes += spectral_colors_bytes(s);
    return p;
}

Accel::Options accel_options(const Scene& s) {
    switch (s.triangles) {
        case TriangleTest::robust: return {true, false};
        // With the robust flag, as measured (docs/robustness.md, Watertightness); for glanz's
        // test the padded boxes keep the traversal conservative (accel.cpp).
        case TriangleTest::watertight: return {true, true};
        case TriangleTest::fast: return {false, false};
    }
    return {};
}

std::optional<Bounds> mesh_bounds(const Mesh& m) {
    if (m.positions.empty()) return std::nullopt;
    vec3 lo = m.positions[0], hi = lo;
    for (const vec3& p : m.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return Bounds{dvec3(lo), dvec3(hi)};
}

std::optional<Bounds> world_bounds(const Scene& s) {
    std::optional<Bounds> b;
    auto add = [&](const dvec3& lo, const dvec3& hi) {
        if (!b) b = Bounds{lo, hi};
        b->min = glm::min(b->min, lo);
        b->max = glm::max(b->max, hi);
    };
    for (const Mesh& m : s.meshes)
        if (const std::optional<Bounds> mb = mesh_bounds(m)) add(s.origin + mb->min, s.origin + mb->max);
    for (const Sphere& sp : s.spheres) {
        const dvec3 c = s.origin + dvec3(sp.center);
        add(c - double(sp.radius), c + double(sp.radius));
    }
    return b;
}

}  // namespace glanz
