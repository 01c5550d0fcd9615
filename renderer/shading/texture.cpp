#include "shading/texture.h"

#include "core/image_plugin.h"

#include <cmath>
#include <map>

namespace glanz {

// OpenImageIO's TextureSystem, through the image code (core/image_plugin.h).
struct DiffuseTextures::State {
    std::unique_ptr<TextureSampler> sampler;
};

DiffuseTextures::~DiffuseTextures() = default;

std::unique_ptr<DiffuseTextures> DiffuseTextures::make(const Scene& scene, const CameraFrame& camera) {
    bool any = false;
    for (const Material& m : scene.materials) any |= !m.diffuse_texture.empty();
    if (!any) return nullptr;
    std::unique_ptr<DiffuseTextures> t(new DiffuseTextures);
    t->camera_ = camera;
    t->stratum_ = 1.f / float(std::max(1L, std::lround(std::sqrt(double(scene.image.spp)))));
    t->state_ = std::make_unique<State>();
    State& s = *t->state_;
    s.sampler = image_plugin().texture_sampler();
    std::map<std::string, void*> by_path;  // one image for the materials that share a file
    t->entries_.resize(scene.materials.size());
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        if (m.diffuse_texture.empty()) continue;
        void*& handle = by_path[m.diffuse_texture];
        if (!handle) handle = s.sampler->add(m);
        t->entries_[i] = {handle, m.ambient == m.diffuse};
    }
    return t;
}

Color DiffuseTextures::lookup(int material, const Mesh& mesh, unsigned prim, float u, float v, const vec3& p,
                              const vec3& o, const vec3& d) const {
    const uvec3 tri = mesh.triangles[prim];
    const vec3 p0 = mesh.positions[tri.x], e1 = mesh.positions[tri.y] - p0, e2 = mesh.positions[tri.z] - p0;
    const vec2 t0 = mesh.uvs[tri.x], f1 = mesh.uvs[tri.y] - t0, f2 = mesh.uvs[tri.z] - t0;
    const vec2 uv = t0 + u * f1 + v * f2;
    // The ray differentials of one stratum in x and y (perspective rays
    // turn, orthographic ones move), met with the triangle's plane, then
    // written in the edges: dp = a·e1 + b·e2 gives duv = a·f1 + b·f2.
    const vec3 ng = glm::cross(e1, e2);
    const float g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const float det = g11 * g22 - g12 * g12;
    const CameraFrame& c = camera_;
    const vec3 step[2] = {(c.ndc_x * c.half_w * stratum_) * c.right, -(c.ndc_y * c.half_h * stratum_) * c.up};
    const bool perspective = c.type == CameraType::perspective;
    vec2 duv[2];
    for (int k = 0; k < 2; ++k) {
        const vec3 o2 = perspective ? o : o + step[k], d2 = perspective ? d + step[k] : d;
        const float t = glm::dot(ng, p - o2) / glm::dot(ng, d2);
        const vec3 dp = o2 + t * d2 - p;
        const float a = (g22 * glm::dot(e1, dp) - g12 * glm::dot(e2, dp)) / det;
        const float b = (g11 * glm::dot(e2, dp) - g12 * glm::dot(e1, dp)) / det;
        duv[k] = a * f1 + b * f2;
        // A ray along the plane or a sliver: no usable footprint, the
        // finest level then.
        if (!(std::isfinite(duv[k].x) && std::isfinite(duv[k].y))) duv[k] = vec2(0.f);
    }
    float rgb[3] = {0, 0, 0};
    // The image's row 0 is its top, t = 0; texture coordinates have v = 0
    // at the bottom (docs/conventions.md), hence t = 1 − v.
    state_->sampler->sample(entries_[std::size_t(material)].handle, uv.x, 1.f - uv.y, duv[0].x, -duv[0].y, duv[1].x,
                            -duv[1].y, rgb);
    return {rgb[0], rgb[1], rgb[2]};
}

}  // namespace glanz
