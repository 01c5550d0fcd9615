#include "render/spectral.h"

#include "core/color_space.h"
#include "scene/scene.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace glanz {

namespace {

const SpectralBins& bins5() {
    static const SpectralBins b = make_spectral_bins(5.0);
    return b;
}

// Runs f(i) for i in [0, n), in parallel blocks.
template <class F>
void for_each_pixel(std::size_t n, F&& f) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
    });
}

// An XYZ layer -> linear sRGB with `to_rgb` (XYZ -> sRGB, white balance).
template <class Layer>
void convert(Layer& layer, const glm::dmat3& to_rgb) {
    for_each_pixel(layer.size(), [&](std::size_t i) {
        const Color& c = layer[i];
        const glm::dvec3 rgb = to_rgb * glm::dvec3(c.r, c.g, c.b);
        // The film must never hold Inf: a saturated XYZ can map beyond float.
        layer[i] = saturate_finite(Color(float(rgb.x), float(rgb.y), float(rgb.z)));
    });
}

}  // namespace

SpectralFilm render_spectral_film(const Scene& scene, const Accel& accel, const Plan& plan,
                                  const RenderOptions& options, RenderStats& stats) {
    const SpectralColors colors = make_spectral_colors(scene);
    const ColorSpace& cs = srgb_color_space();
    glm::dmat3 to_rgb = cs.xyz_to_rgb;
    if (scene.spectral->white_balance) to_rgb = make_white_balance(cs, *scene.spectral->white_balance, bins5()) * to_rgb;
    RenderOptions ro = options;
    ro.spectral = &colors;
    if (ro.display) ro.display->to_rgb = to_rgb;  // the display layer is made in sRGB
    SpectralFilm out;
    Film& film = out.rgb;
    film = render(scene, accel, plan, ro, stats);

    out.xyz.resize(film.color.size());
    for_each_pixel(film.color.size(), [&](std::size_t i) {
        out.xyz[i] = glm::dvec3(film.color[i].r, film.color[i].g, film.color[i].b);
    });
    convert(film.color, to_rgb);
    for (std::vector<Color>& l : film.lights) convert(l, to_rgb);
    return out;
}

Film render_spectral(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options,
                     RenderStats& stats) {
    return std::move(render_spectral_film(scene, accel, plan, options, stats).rgb);
}

}  // namespace glanz
