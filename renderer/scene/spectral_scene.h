#pragma once
// The spectral side of a scene: every colour the scene file gives, kept as a
// spectrum, and how a spectral render chooses its wavelengths.
//
// A spectral render is a set of ordinary RGB-pipeline passes in which the three
// channels of Color carry three wavelengths (render/spectral.h). The Scene
// keeps its geometry and its RGB colours; before each pass the colours are
// replaced by these spectra evaluated at the pass's wavelengths
// (set_pass_wavelengths). The lighting model is linear per channel, so it
// needs no change, and an RGB scene carries no spectra at all.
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
// Wavelength sets of "per": "sample" when the file gives no "sets": with
// 4·k samples per pixel each pixel sees every set k times.
constexpr int default_wavelength_sets = 4;

struct WavelengthSampling {
    enum class Kind { bins, stratified } kind = Kind::bins;
    double step = 5;         // bins: 5 or 10 nm (96 or 48 wavelengths, 32 or 16 passes)
    int count = 12;          // stratified: wavelengths per frame, a multiple of 3
    std::uint64_t seed = 0;  // stratified: picks the hero wavelengths
    // stratified: how many sets of `count` wavelengths, each at its own hero
    // offset (jointly stratified: set g at (g + u)/sets of a stratum). Pixel
    // sample s of pixel p uses set (hash(p) + s) mod sets, so neighbouring
    // pixels and samples see different wavelengths. 1: one set for the frame.
    int sets = 1;
};

struct SpectralMaterial {
    Spectrum ambient, diffuse, specular;
};

struct SpectralScene {
    WavelengthSampling wavelengths;
    // The illuminant whose white is mapped to sRGB white (Bradford), or none.
    std::optional<Spectrum> white_balance;
    std::string white_balance_name;  // "none" or the illuminant's name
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

// Replaces the scene's colours (materials, lights, background) by the spectra
// at the three wavelengths, one per channel. Geometry is untouched.
void set_pass_wavelengths(Scene& scene, const SpectralScene& spectra, const std::array<double, 3>& lambda);

}  // namespace glanz
