#pragma once
// The spectral side of a scene: every colour the scene file gives, kept as a
// spectrum, and how a spectral render chooses its wavelengths.
//
// A spectral render carries N wavelengths per pixel sample through the
// lanes of the ordinary render loop (lighting/spectral_colors.h, which
// tabulates these spectra per frame). The Scene keeps its geometry and its
// RGB colours, which an RGB render reads; an RGB scene carries no spectra.
#include "core/color.h"
#include "core/spectrum.h"
#include "scene/json_fields.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glanz {

struct Scene;

// What a colour of the scene file means: a reflectance (material
// coefficients, in [0, 1] for a physical surface) or an emission (light
// intensities, area-light radiance, background).
enum class SpectrumRole { reflectance, emission };

// `"wavelengths": {"bins": 5}` or `{"stratified": N, "seed": s}`.
struct WavelengthSampling {
    enum class Kind { bins, stratified } kind = Kind::bins;
    double step = 5;         // bins: 5 or 10 nm (96 or 48 wavelengths, 6 or 3 passes of 16)
    int count = 8;           // stratified: wavelengths per pixel sample, 4, 8 or 16
    std::uint64_t seed = 0;  // stratified: with the pixel and sample, picks each sample's hero wavelength
};

struct SpectralMaterial {
    Spectrum ambient, diffuse, specular;
};

struct SpectralScene {
    WavelengthSampling wavelengths;
    // The illuminant whose white is mapped to sRGB white (Bradford), or none.
    std::optional<Spectrum> white_balance;
    std::string white_balance_name = "none";  // or the illuminant's name
    std::vector<SpectralMaterial> materials;  // index = Scene::materials
    // index = Scene::lights: the spectrum of the light's one colour, i.e.
    // the intensity (ambient, point, directional, spot), the scale
    // (goniometric) or the radiance L (area lights, already divided by the
    // area when the file gave the intensity).
    std::vector<Spectrum> lights;
    Spectrum background = make_constant_spectrum(0.0);
};

// One colour of the scene file: its linear sRGB value (what an RGB render
// uses) and, when `spectral`, its spectrum.
struct SpectralColor {
    Color rgb{0.f};
    Spectrum spectrum;
};

// Reads a colour: a number or an RGB triple (upsampled after Jakob & Hanika
// when spectral), or one of {"illuminant": name}, {"blackbody": kelvin},
// {"file": path}, {"tcs": i}, each with an optional "scale". Throws
// InputError naming the file and JSON path. See docs/scene-format.md, "Spectra".
SpectralColor read_spectral_color(const Field& f, SpectrumRole role, bool spectral,
                                  const std::filesystem::path& base_dir);

// The spectra of colours that did not come from the scene file as spectra
// (materials of mesh files, defaults): the RGB value upsampled.
Spectrum make_rgb_spectrum(const Color& rgb, SpectrumRole role);
SpectralMaterial make_rgb_spectral_material(const Color& ambient, const Color& diffuse, const Color& specular);

// Reads the top-level "color" value: "rgb" (returns nothing) or
// {"mode": "spectral", "wavelengths": {...}, "white_balance": ...}.
std::optional<SpectralScene> read_color_mode(const Field& f);

}  // namespace glanz
