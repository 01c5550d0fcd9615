#include "scene/textures.h"

#include "core/error.h"
#include "core/image_plugin.h"

#include <filesystem>

namespace glanz {

void check_textures(Scene& scene) {
    const std::string at = (scene.path.empty() ? std::string("scene") : scene.path) + ": ";
    std::vector<char> textured(scene.materials.size(), 0);
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        if (m.diffuse_texture.empty()) continue;
        textured[i] = 1;
        const std::string where = at + "material " + m.name;
        const std::string& file = m.diffuse_texture;
        if (!m.diffuse_texture_bytes) {  // an embedded image is no file of its own
            scene.inputs.push_back({"texture file", where, file});
            std::error_code ec;
            if (std::filesystem::is_directory(file, ec)) throw InputError(where + ": the diffuse texture is a directory: " + file);
            if (!std::filesystem::is_regular_file(file, ec)) throw InputError(where + ": diffuse texture file not found: " + file);
        }
        ImagePlugin::TextureHeader spec;
        std::string why;
        if (!image_plugin().texture_header(m, spec, why))
            throw InputError(where + ": cannot read diffuse texture " + file + ": " + why);
        if (spec.width < 1 || spec.height < 1 || spec.channels < 1)
            throw InputError(where + ": diffuse texture " + file + " has no pixels");
        if (std::size_t(spec.width) * std::size_t(spec.height) > max_texture_texels)
            throw InputError(where + ": diffuse texture " + file + " has " + std::to_string(spec.width) + "×" +
                             std::to_string(spec.height) + " texels, more than the limit of " +
                             std::to_string(max_texture_texels));
        if (scene.spectral) throw InputError(where + ": diffuse textures are RGB: not available in spectral mode");
    }
    auto uses = [&](int material, int back, bool two_sided) -> const Material* {
        if (material >= 0 && textured[std::size_t(material)]) return &scene.materials[std::size_t(material)];
        if (two_sided && back >= 0 && textured[std::size_t(back)]) return &scene.materials[std::size_t(back)];
        return nullptr;
    };
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const Mesh& m = scene.meshes[i];
        const Material* t = uses(m.material, m.back_material, m.two_sided);
        if (!t) continue;
        const std::string label = m.label.empty() ? at + "meshes[" + std::to_string(i) + "]" : m.label;
        if (m.uvs.size() != m.positions.size())
            throw InputError(label + ": material " + t->name + " has a diffuse texture, but the mesh has no texture coordinates");
    }
    for (const Sphere& s : scene.spheres)
        if (const Material* t = uses(s.material, s.back_material, s.two_sided))
            throw InputError(at + "objects[" + std::to_string(s.object) + "]: material " + t->name +
                             " has a diffuse texture, but an exact sphere has no texture coordinates");
}

}  // namespace glanz
