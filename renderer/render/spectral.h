#pragma once
// The spectral render: the ordinary render loop with N wavelengths per pixel
// sample in the lanes (lighting/spectral_colors.h), its film in CIE XYZ,
// converted here to linear sRGB (D65 white), optionally Bradford-adapted
// from the white of a chosen illuminant to D65.
//
// One frame: every pixel sample carries its own N stratified wavelengths, or
// the bins reference's, 16 at a time, each packet shaded once per group of 16
// (6 for 5 nm, 3 for 10 nm) on the same camera rays and its XYZ summed, which
// reproduces spectrum_to_xyz. Every AOV comes from that frame.
#include "render/render.h"

#include <glm/glm.hpp>

#include <vector>

namespace glanz {

struct SpectralFilm {
    Film rgb;                      // linear sRGB (white balanced if asked), and the AOVs
    std::vector<glm::dvec3> xyz;   // CIE XYZ of each pixel, before white balance
};

// Renders a scene whose `spectral` is set, as `plan` says. The albedo AOV is the diffuse reflectance's sRGB under
// D65 (Material::diffuse), which needs no wavelengths.
SpectralFilm render_spectral_film(const Scene& scene, const Accel& accel, const Plan& plan,
                                  const RenderOptions& options, RenderStats& stats);

// The same, returning the sRGB film only.
Film render_spectral(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options,
                     RenderStats& stats);

}  // namespace glanz
