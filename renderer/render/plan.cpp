#include "render/plan.h"

#include "lighting/spectral_colors.h"
#include "scene/spectral_scene.h"
#include "shading/vertex_cache.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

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
            p.area_samples += al->samples;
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
        if (m.shading.algorithm == ShadingAlgorithm::gouraud && m.shading.vertex_shadows) vertex_shadows = true;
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
    // arrays (positions and normals, indices; Embree reads them in place),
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
    p.memory_bytes = (std::size_t(16) << 20) + p.vertices * 24 + p.triangles * 12 + p.triangles * bvh +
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

namespace {

std::string vector_text(const dvec3& v) {
    std::ostringstream os;
    os << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return os.str();
}

// The camera in world coordinates (the scene's are relative to its eye).
std::string camera_text(const Scene& s) {
    const Camera& c = s.camera;
    std::ostringstream os;
    os << (c.type == CameraType::perspective ? "perspective" : "orthographic") << ", eye "
       << vector_text(s.origin + dvec3(c.eye)) << ", target " << vector_text(s.origin + dvec3(c.target)) << ", up "
       << vector_text(dvec3(c.up));
    const double aspect = double(s.image.width) / s.image.height;
    if (c.type == CameraType::perspective) {
        constexpr double pi_d = std::numbers::pi;
        const double h = 2 * std::atan(std::tan(double(c.fovy) * pi_d / 360) * aspect) * 180 / pi_d;
        os << ", fovy " << c.fovy << " deg (horizontal " << h << ")";
    } else {
        os << ", view " << double(c.height) * aspect << " x " << c.height;
    }
    os << ", " << s.image.width << "x" << s.image.height << " pixels";
    return os.str();
}

std::string bounds_text(const Scene& s) {
    const std::optional<Bounds> b = world_bounds(s);
    if (!b) return "empty (no geometry)";
    return vector_text(b->min) + " to " + vector_text(b->max) + ", size " + vector_text(b->max - b->min);
}

std::string color_text(const Scene& s) {
    if (!s.spectral) return "RGB";
    const WavelengthSampling& w = s.spectral->wavelengths;
    const int passes = spectral_pass_count(w);
    std::ostringstream os;
    if (w.kind == WavelengthSampling::Kind::bins)
        os << "spectral, " << make_spectral_bins(w.step).wavelengths.size() << " wavelengths per sample (" << w.step
           << " nm bins)";
    else
        os << "spectral, " << w.count << " stratified wavelengths per sample (seed " << w.seed << ")";
    os << ", " << passes << (passes == 1 ? " pass" : " passes") << " per camera ray, white balance "
       << s.spectral->white_balance_name;
    return os.str();
}

// One line per area light: what its cost per shading point is.
std::string area_lights_text(const Scene& s) {
    static const char* shapes[] = {"quad", "disk", "triangle", "mesh"};
    static const char* names[] = {"uniform", "stratified", "solid-angle", "sobol", "analytic"};
    std::ostringstream os;
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
        const auto* a = std::get_if<AreaLight>(&s.lights[i]);
        if (!a) continue;
        os << "  lights[" << i << "]: " << shapes[a->shape.index()] << ", " << names[int(a->sampling)] << ", ";
        if (a->sampling == AreaSampling::stratified) {
            const int m = int(std::ceil(std::sqrt(double(a->samples)) - 1e-9));
            os << a->samples << " samples (taken as " << m << "x" << m << " = " << m * m << ")";
        } else if (a->sampling == AreaSampling::analytic) {
            os << "the exact unshadowed integral; " << a->samples << " Sobol samples for "
               << (a->shadows ? "the shadow ratio and " : "") << "Blinn-Phong highlights";
        } else {
            os << a->samples << " samples";
        }
        os << (a->shadows ? "" : ", no shadows") << "\n";
    }
    return os.str();
}

}  // namespace

std::string describe(const Scene& s, const Plan& p) {
    std::ostringstream os;
    auto yes = [](bool b) { return b ? "yes" : "no"; };
    os << "scene:      " << s.path << "\n"
       << "image:      " << s.image.width << "x" << s.image.height << ", " << s.image.spp << " spp"
       << (p.supersampling ? (s.image.jitter ? " (jittered strata)" : " (strata centres)") : " (pixel centres)") << "\n"
       << (p.adaptive ? "adaptive:   rounds of batches until the estimated relative RMSE is below " +
                            std::to_string(s.image.target_error) + " (spp and area samples are upper bounds)\n"
                      : std::string())
       << "camera:     " << camera_text(s) << "\n"
       << "bounds:     " << bounds_text(s) << "\n"
       << "color:      " << color_text(s) << "\n"
       << "tonemap:    "
       << tonemap_names[int(s.output.tonemap)] << " (PNG, JPEG, TIFF; EXR is linear)\n"
       << "geometry:   " << p.triangles << " triangles, " << p.vertices << " vertices in " << p.meshes << " meshes, "
       << p.exact_spheres << " exact spheres\n"
       << "lights:     " << p.ambient_lights << " ambient, " << p.point_lights << " point, " << p.directional_lights
       << " directional, " << p.spot_lights << " spot, " << p.goniometric_lights << " goniometric, " << p.area_lights << " area"
       << (p.area_lights ? " (" + std::to_string(p.area_samples) + " samples per shading point)" : std::string()) << "\n"
       << area_lights_text(s)
       << "triangles:  "
       << (s.triangles == TriangleTest::robust       ? "robust (Embree's robust test: watertight along edges)"
           : s.triangles == TriangleTest::watertight ? "watertight (glanz's test: watertight at edges and vertices)"
                                                     : "fast (Embree's fast test: not watertight)")
       << "\n"
       << "conventions: " << s.conventions << "\n"
       << "shadows:    " << yes(p.shadows) << "\n"
       << "specular:   " << yes(p.specular) << "\n"
       << "lighting:   " << (p.per_pixel_lighting ? "per pixel (Phong, exact)" : "")
       << (p.per_pixel_lighting && p.vertex_lighting ? " and " : "") << (p.vertex_lighting ? "per vertex (flat, Gouraud)" : "")
       << (!p.per_pixel_lighting && !p.vertex_lighting ? "nothing to light" : "") << "\n"
       << "AOVs:       ";
    std::string aovs;
    for (Aov a : s.output.aovs) aovs += (aovs.empty() ? "" : ", ") + std::string(aov_names[int(a)]);
    os << (aovs.empty() ? "none" : aovs) << "\n"
       << "memory:     about " << (p.memory_bytes + (1 << 20) - 1) / (1 << 20) << " MiB";
    // With textures OpenImageIO is loaded, and counted, already.
    if (!p.textures)
        os << " (a JPEG or TIFF output loads " << (image_plugin_bytes >> 20) << " MiB of OpenImageIO after the BVH is freed)";
    os << "\n";
    for (const std::string& w : s.warnings) os << "warning:    " << w << "\n";
    return os.str();
}

std::optional<Bounds> world_bounds(const Scene& s) {
    std::optional<Bounds> b;
    auto add = [&](const dvec3& lo, const dvec3& hi) {
        if (!b) b = Bounds{lo, hi};
        b->min = glm::min(b->min, lo);
        b->max = glm::max(b->max, hi);
    };
    for (const Mesh& m : s.meshes)
        for (const vec3& p : m.positions) add(s.origin + dvec3(p), s.origin + dvec3(p));
    for (const Sphere& sp : s.spheres) {
        const dvec3 c = s.origin + dvec3(sp.center);
        add(c - double(sp.radius), c + double(sp.radius));
    }
    return b;
}

}  // namespace glanz
