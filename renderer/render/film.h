#pragma once
// The rendered image and its AOV layers, linear float, row 0 at the top.
// Layers that the plan does not ask for stay empty (no memory).
#include "core/color.h"
#include "core/reused_blocks.h"
#include "core/math.h"

#include <initializer_list>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace glanz {

// The colour layer: every pixel is written by the render (or by the spectral
// conversion) before it is read; large layers are reused blocks.
static_assert(std::is_trivially_copyable_v<Color> && std::is_trivially_destructible_v<Color>,
              "ColorLayer needs an implicit-lifetime Color");
using ColorLayer = std::vector<Color, UninitializedAllocator<Color>>;

// A window of pixels of the full image: [x0, x1) × [y0, y1).
struct PixelWindow {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    // Pixel (x, y) of the full image, in the window's row-major order.
    std::size_t index(int x, int y) const {
        return std::size_t(y - y0) * std::size_t(width()) + std::size_t(x - x0);
    }
};

struct Film {
    int width = 0, height = 0;  // the pixels held
    // Where they sit in the full image, for a render of a region (an EXR's
    // data window within its display window); full sides of 0 mean width
    // and height: the film is the whole image.
    int x0 = 0, y0 = 0;
    int full_width = 0, full_height = 0;
    ColorLayer color;
    // For 8-bit outputs only (RenderOptions::display), else empty: each
    // pixel the average of its samples' display_map (render/image_output.h),
    // in [0, 1], before the sRGB encoding. Empty too with one RGB sample a
    // pixel, where it would be display_map of the colour layer.
    ColorLayer display;
    std::vector<float> depth;      // eye-space distance along the view axis, 0 for background
    std::vector<vec3> normal;      // shading normal, world space
    std::vector<vec3> position;    // world space
    std::vector<Color> albedo;     // rd of the surface
    std::vector<float> object;     // object index, −1 for background
    std::vector<std::vector<Color>> lights;  // one layer per scene light
    // For comparisons with a rasterizer (docs/scene-format.md, "output"):
    std::vector<float> window_depth;  // the GL depth buffer's value for camera.near/far, 1 for background
    std::vector<vec3> eye_normal;     // the normal in eye space (x right, y up, z towards the eye)
    std::vector<float> coverage;      // the share of the pixel's samples that hit something (alpha)
    std::vector<Color> error;      // the estimated standard error of each pixel's colour (render/error.h)

    std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width) + std::size_t(x); }
    int display_width() const { return full_width > 0 ? full_width : width; }
    int display_height() const { return full_height > 0 ? full_height : height; }
};

// Every layer of a film, in the order files hold them: `visit(aov, prefix,
// channels, layer)` with the layer's name in the scene format ("" for the
// image and its displayed copy), the prefix and names of its channels, and
// the layer itself (empty where the render did not make it). Files, merges
// and the Python module all name and order the layers by this one list.
template <class FilmT, class Visit>
void for_each_layer(FilmT& f, Visit&& visit) {
    using Names = std::initializer_list<const char*>;
    visit(std::string(), std::string(), Names{"R", "G", "B"}, f.color);
    visit(std::string("alpha"), std::string(), Names{"A"}, f.coverage);  // RGBA, as image files hold it
    visit(std::string("albedo"), std::string("albedo."), Names{"R", "G", "B"}, f.albedo);
    visit(std::string("depth"), std::string("depth."), Names{"Z"}, f.depth);
    visit(std::string("normal"), std::string("normal."), Names{"X", "Y", "Z"}, f.normal);
    visit(std::string("position"), std::string("position."), Names{"X", "Y", "Z"}, f.position);
    visit(std::string("object"), std::string("object."), Names{"id"}, f.object);
    visit(std::string("error"), std::string("error."), Names{"R", "G", "B"}, f.error);
    visit(std::string("window_depth"), std::string("window_depth."), Names{"Z"}, f.window_depth);
    visit(std::string("eye_normal"), std::string("eye_normal."), Names{"X", "Y", "Z"}, f.eye_normal);
    for (std::size_t j = 0; j < f.lights.size(); ++j) {
        const std::string name = "light" + std::to_string(j);
        visit(name, name + ".", Names{"R", "G", "B"}, f.lights[j]);
    }
    visit(std::string(), std::string("display."), Names{"R", "G", "B"}, f.display);
}

// The bytes the film's layers hold.
inline std::size_t film_bytes(const Film& f) {
    std::size_t n = 0;
    for_each_layer(f, [&](const std::string&, const std::string&, auto, const auto& layer) {
        n += layer.size() * sizeof(layer[0]);
    });
    return n;
}

// Sizes a film layer to n values.
template <class T, class A>
void allocate_layer(std::vector<T, A>& layer, std::size_t n, const T& value) {
    layer.assign(n, value);
}

// The same without a value: the render writes every pixel itself.
inline void allocate_layer(ColorLayer& layer, std::size_t n) {
    layer.clear();
    layer.resize(n);
}

}  // namespace glanz
