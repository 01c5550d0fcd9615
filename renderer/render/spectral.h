#pragma once
// The spectral render: RGB-pipeline passes of three wavelengths each,
// accumulated into CIE XYZ and converted to linear sRGB.
//
// Each pass sets the scene's colours to their spectra at the pass's three
// wavelengths (set_pass_wavelengths) and runs the ordinary render on the same
// Accel; channel c of the film is then the radiance at lambda[c]. The film is
// integrated against the CIE 1931 colour matching functions:
//
//     XYZ = sum over passes and channels of weight[c] * cmf(lambda[c]) * value[c]
//
// with the weights of the wavelength sampling (below), so that an emitter
// spectrum seen directly gives spectrum_to_xyz (Y = 1 for the flat spectrum
// of 1). XYZ -> linear sRGB (D65 white), optionally Bradford-adapted from the
// white of a chosen illuminant to D65.
#include "render/render.h"
#include "scene/spectral_scene.h"

#include <glm/glm.hpp>

#include <array>
#include <vector>

namespace glanz {

struct SpectralPass {
    std::array<double, 3> lambda{};  // nm
    std::array<double, 3> weight{};  // integration weight / normaliser, 0 for padding
    int set = 0;                     // the wavelength set (WavelengthSampling::sets) it belongs to
};

// bins: the wavelengths of make_spectral_bins(step), three per pass, with the
// trapezoid weights divided by sum(weight * ybar), as spectrum_to_xyz does.
// stratified: `count` wavelengths, one per stratum of [360, 830] nm at a
// common offset u (the hero wavelength and its equidistant companions), u
// drawn from `seed`; weight = (470 nm / count) / integral of ybar, the Monte
// Carlo estimate of sampled_to_xyz. With sets = G > 1 there are G such sets,
// set g at offset (g + u)/G, its passes rendering only the pixel samples of
// set g (RenderOptions::sample_sets): together the G·count wavelengths are
// those of one frame of G·count stratified wavelengths at offset u.
std::vector<SpectralPass> make_spectral_passes(const WavelengthSampling& sampling);

struct SpectralFilm {
    Film rgb;                      // linear sRGB (white balanced if asked); AOVs of the first pass
    std::vector<glm::dvec3> xyz;   // CIE XYZ of each pixel, before white balance
};

// Renders a scene whose `spectral` is set. The plan is only consulted for
// its AOVs; each pass makes its own (the colours, e.g. the ambient sum,
// change per pass). Stats are summed over the passes.
SpectralFilm render_spectral_film(const Scene& scene, const Accel& accel, const Plan& plan,
                                  const RenderOptions& options, RenderStats& stats);

// The same, returning the sRGB film only.
Film render_spectral(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options,
                     RenderStats& stats);

}  // namespace glanz
