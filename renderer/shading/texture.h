#pragma once
// Diffuse colour textures (Material::diffuse_texture), looked up through
// OpenImageIO's TextureSystem: MIP-mapped, filtered over the footprint of
// the camera sample, wrapped periodically (GL_REPEAT).
//
// Each image is read once per frame and decoded to linear RGB in float
// (8- and 16-bit images are sRGB-encoded, float images are linear) before
// the TextureSystem sees it, so its MIP levels average linear values. The
// TextureSystem reads it from memory (an ImageInput of glanz's own), never
// from a converted file. See docs/scene-format.md, "diffuse_texture".
#include "core/color.h"
#include "scene/camera.h"
#include "scene/scene.h"

#include <memory>
#include <vector>

namespace glanz {

class DiffuseTextures {
public:
    // Null when no material of the scene has a texture. Throws InputError
    // naming the material and the file when an image cannot be read.
    static std::unique_ptr<DiffuseTextures> make(const Scene& scene, const CameraFrame& camera);
    ~DiffuseTextures();

    // Whether material `m` (an index into Scene::materials) is textured,
    // and whether the texture scales its ambient coefficient too (when ra
    // = rd, as where the scene gives no ambient of its own).
    bool textured(int m) const { return entries_[std::size_t(m)].handle != nullptr; }
    bool scales_ambient(int m) const { return entries_[std::size_t(m)].ambient; }

    // The texture's linear colour for a camera ray (o, d) that meets
    // triangle `prim` of `mesh` at Embree's (u, v), point p. The footprint
    // is the camera sample's: the ray moved by one stratum of a pixel in x
    // and in y, met with the triangle's plane, mapped to texture space by
    // the triangle's uv gradient.
    Color lookup(int material, const Mesh& mesh, unsigned prim, float u, float v, const vec3& p, const vec3& o,
                 const vec3& d) const;

    struct Entry {
        void* handle = nullptr;  // OIIO::TextureSystem::TextureHandle
        bool ambient = false;
    };

private:
    DiffuseTextures() = default;
    struct State;
    std::unique_ptr<State> state_;
    std::vector<Entry> entries_;  // per material
    CameraFrame camera_;
    float stratum_ = 1;  // a sample's share of a pixel's side: 1/√spp
};

}  // namespace glanz
