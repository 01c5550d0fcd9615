#pragma once
// The load-time checks of the materials' diffuse textures
// (Material::diffuse_texture), so that a render never starts with a
// texture it cannot apply.
#include "scene/scene.h"

#include <cstddef>

namespace glanz {

// Beyond this an image is refused: the renderer holds a texture as linear
// float RGB (12 bytes a texel, 768 MiB at the limit) besides its MIP levels.
constexpr std::size_t max_texture_texels = std::size_t(1) << 26;

// Every material with a diffuse texture: the file must exist and open as an
// image of at most max_texture_texels, and is added to Scene::inputs
// ("texture file"). Every surface that shows such a material must carry
// texture coordinates, and the scene must be in RGB mode. Throws InputError
// naming the material and the file, or the object.
void check_textures(Scene& scene);

}  // namespace glanz
