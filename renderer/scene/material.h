#pragma once
// A Phong material: the reflection coefficients of the lecture's model.
#include "core/color.h"

#include <memory>
#include <string>
#include <vector>

namespace glanz {

enum class Highlight { phong, blinn };  // max(0, r·e)^p  or  max(0, n·h)^q

struct Material {
    std::string name;
    Color ambient{0.8f};   // ra
    Color diffuse{0.8f};   // rd
    Color specular{0.f};   // rs
    Color emission{0.f};   // OpenGL's GL_EMISSION: added to the lit colour, lit by nothing
    // An image whose colour multiplies the diffuse coefficient, looked up at
    // the mesh's texture coordinates; empty: none. A path as opened.
    std::string diffuse_texture;
    // The image file's bytes where a mesh file embeds it (glTF's data: URIs
    // and buffer views); diffuse_texture then only names it, with the
    // extension of its type. Null: the image is the file diffuse_texture.
    std::shared_ptr<const std::vector<unsigned char>> diffuse_texture_bytes;
    float shininess = 32;  // p (Phong) or q (Blinn-Phong)
    Highlight highlight = Highlight::phong;
};

// Whether a point of material m is given a highlight: the frame has
// highlights at all (`specular`, the plan's: a direct light and a material
// with rs > 0, render/plan.h) and m's rs is not black. Without one, rs
// counts as 0.
inline bool has_highlight(const Material& m, bool specular) { return specular && !is_black(m.specular); }

}  // namespace glanz
