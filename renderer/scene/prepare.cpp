#include "scene/prepare.h"

#include "core/error.h"
#include "scene/json_fields.h"
#include "scene/normals.h"
#include "scene/vertex_shadow_starts.h"

#include <cmath>
#include <string>

namespace glanz {

namespace {

std::string where(const Scene& scene, const std::string& part) {
    return (scene.path.empty() ? std::string("scene") : scene.path) + ": " + part;
}

std::string mesh_label(const Scene& scene, const Mesh& m, std::size_t i) {
    return m.label.empty() ? where(scene, "meshes[" + std::to_string(i) + "]") : m.label;
}

// Drops the triangles with a vertex outside the representable range (a
// transform can push them there) and makes the normals as the recipe says.
void finish_mesh(Mesh& m, const std::string& label, std::vector<std::string>& warnings) {
    const double limit = max_coordinate * 1e2;
    std::size_t dropped = 0;
    std::vector<uvec3> kept;
    kept.reserve(m.triangles.size());
    for (const uvec3& t : m.triangles) {
        bool ok = true;
        for (int k = 0; k < 3; ++k) {
            const vec3& p = m.positions[t[k]];
            ok = ok && is_finite(p) && std::abs(p.x) < limit && std::abs(p.y) < limit && std::abs(p.z) < limit;
        }
        if (ok) kept.push_back(t);
        else ++dropped;
    }
    m.triangles = std::move(kept);
    if (dropped) warnings.push_back(label + ": skipped " + std::to_string(dropped) + " triangles outside the representable range");

    const NormalRecipe& r = m.normal_recipe;
    const bool has_normals = m.normals.size() == m.positions.size();
    if (r.source == NormalSource::face) make_face_normals(m);
    else if (r.source == NormalSource::average || !has_normals) average_normals(m, r.weighting, r.crease);
    else if (const std::size_t bad = repair_normals(m))
        warnings.push_back(label + ": replaced " + std::to_string(bad) + " zero or non-finite normals from the file");
    m.prepared = true;
}

void check_image(const Scene& scene) {
    const ImageSettings& im = scene.image;
    if (im.width < 1 || im.height < 1 || im.width > max_image_side || im.height > max_image_side)
        throw InputError(where(scene, "image: width and height must be in [1, " + std::to_string(max_image_side) +
                                          "], got " + std::to_string(im.width) + "×" + std::to_string(im.height)));
    if (long(im.width) * im.height > max_image_pixels)
        throw InputError(where(scene, "image: width·height = " + std::to_string(long(im.width) * im.height) +
                                          " pixels exceeds the limit of " + std::to_string(max_image_pixels)));
    const int n = int(std::lround(std::sqrt(double(im.spp))));
    if (im.spp < 1 || im.spp > max_spp || n * n != im.spp)
        throw InputError(where(scene, "image.spp: must be a square number in [1, " + std::to_string(max_spp) +
                                          "], got " + std::to_string(im.spp)));
}

}  // namespace

void prepare(Scene& scene, const PrepareLimits& limits) {
    check_image(scene);
    const auto materials = scene.materials.size();
    std::size_t triangles = 0;
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        Mesh& m = scene.meshes[i];
        const std::string label = mesh_label(scene, m, i);
        if (m.material < 0 || std::size_t(m.material) >= materials)
            throw InputError(label + ": material index " + std::to_string(m.material) + " is not one of the scene's " +
                             std::to_string(materials) + " materials");
        for (const uvec3& t : m.triangles)
            if (t.x >= m.positions.size() || t.y >= m.positions.size() || t.z >= m.positions.size())
                throw InputError(label + ": a triangle's vertex index is past its " +
                                 std::to_string(m.positions.size()) + " positions");
        if (m.emitter >= 0 &&
            (std::size_t(m.emitter) >= scene.lights.size() || !std::holds_alternative<AreaLight>(scene.lights[m.emitter])))
            throw InputError(label + ": emitter " + std::to_string(m.emitter) + " is not an area light of the scene");
        if (!m.uvs.empty() && m.uvs.size() != m.positions.size())
            throw InputError(label + ": " + std::to_string(m.uvs.size()) + " texture coordinates for " +
                             std::to_string(m.positions.size()) + " positions (one per position, or none)");
        std::size_t bad_uvs = 0;
        for (vec2& t : m.uvs)
            if (!(std::isfinite(t.x) && std::isfinite(t.y))) {
                t = vec2(0.f);
                ++bad_uvs;
            }
        if (bad_uvs) scene.warnings.push_back(label + ": replaced " + std::to_string(bad_uvs) + " non-finite texture coordinates by (0, 0)");
        triangles += m.triangles.size();
        if (triangles > limits.max_triangles)
            throw InputError(label + ": the scene would have " + std::to_string(triangles) +
                             " triangles, more than the limit of " + std::to_string(limits.max_triangles));
        if (!m.prepared) finish_mesh(m, label, scene.warnings);
        if (traces_vertex_shadows(m.shading))
            m.shadow_starts = vertex_shadow_starts(m);
        else
            m.shadow_starts.clear();
        // Embree reads a vertex 16 bytes at a time: room after the last one
        // lets the BVH use the positions in place instead of a copy (accel.cpp).
        if (m.positions.capacity() == m.positions.size()) m.positions.reserve(m.positions.size() + 1);
    }
    std::erase_if(scene.meshes, [](const Mesh& m) { return m.triangles.empty(); });
    for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& s = scene.spheres[i];
        const std::string label = where(scene, "spheres[" + std::to_string(i) + "]");
        if (s.material < 0 || std::size_t(s.material) >= materials)
            throw InputError(label + ": material index " + std::to_string(s.material) + " is not one of the scene's " +
                             std::to_string(materials) + " materials");
        if (!(s.radius > 0.f) || !std::isfinite(s.radius) || !is_finite(s.center))
            throw InputError(label + ": needs a finite centre and a radius > 0");
    }
}

}  // namespace glanz
