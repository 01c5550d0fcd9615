#include "scene/spectral_scene.h"

#include "core/color_space.h"
#include "core/rgb_to_spectrum.h"
#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <variant>

namespace glanz {

namespace {

const SpectralBins& bins5() {
    static const SpectralBins b = make_spectral_bins(5.0);
    return b;
}

// Linear sRGB of a spectrum; components below 0 (outside the sRGB gamut)
// become 0, since an RGB render takes no negative coefficients.
// Reflectances are divided by the RGB of the perfect white reflector, which
// the standard's 4-digit matrix puts 1e-4 off (1, 1, 1): a flat reflectance
// rho is then exactly (rho, rho, rho), as it is in the spectral mode.
Color to_rgb(const Spectrum& s, SpectrumRole role) {
    const ColorSpace& cs = srgb_color_space();
    glm::dvec3 rgb;
    if (role == SpectrumRole::reflectance) {
        static const glm::dvec3 white =
            xyz_to_rgb(cs, reflectance_to_xyz(make_constant_spectrum(1.0), cs.illuminant, bins5()));
        rgb = xyz_to_rgb(cs, reflectance_to_xyz(s, cs.illuminant, bins5())) / white;
    } else {
        rgb = xyz_to_rgb(cs, spectrum_to_xyz(s, bins5()));
    }
    rgb = glm::max(rgb, glm::dvec3(0.0));
    return Color(float(rgb.x), float(rgb.y), float(rgb.z));
}

// Runs f; an InputError from the colour science below (which knows no JSON
// path) is re-thrown naming the field.
template <class F>
auto at_field(const Field& f, F&& fn) {
    try {
        return fn();
    } catch (const FieldError&) {
        throw;
    } catch (const InputError& e) {
        const std::string what = e.what();
        if (what.rfind(f.file + ":", 0) == 0) throw;  // already names the place
        f.fail(what);
    }
}

}  // namespace

Spectrum make_rgb_spectrum(const Color& c, SpectrumRole role) {
    const glm::dvec3 rgb(c.r, c.g, c.b);
    const ColorSpace& cs = srgb_color_space();
    if (role == SpectrumRole::emission) return make_rgb_illuminant_spectrum(rgb, cs);
    // The fit covers [0, 1]; a coefficient above 1 (allowed in RGB, not
    // physical) is the fit of rgb / max scaled back.
    const double m = std::max({rgb.x, rgb.y, rgb.z});
    if (m <= 0) return make_constant_spectrum(0.0);
    if (m <= 1) return make_rgb_reflectance_spectrum(rgb, cs);
    return scale_spectrum(make_rgb_reflectance_spectrum(rgb / m, cs), m);
}

SpectralMaterial make_rgb_spectral_material(const Color& ambient, const Color& diffuse, const Color& specular) {
    return {make_rgb_spectrum(ambient, SpectrumRole::reflectance), make_rgb_spectrum(diffuse, SpectrumRole::reflectance),
            make_rgb_spectrum(specular, SpectrumRole::reflectance)};
}

SpectralColor read_spectral_color(const Field& f, SpectrumRole role, bool spectral,
                                  const std::filesystem::path& base_dir) {
    SpectralColor out;
    if (!f.value.is_object()) {
        out.rgb = f.color();
        if (spectral) out.spectrum = at_field(f, [&] { return make_rgb_spectrum(out.rgb, role); });
        return out;
    }
    Object o(f);
    const bool emitter = role == SpectrumRole::emission;
    int forms = 0;
    for (const char* k : {"illuminant", "blackbody", "file", "tcs"}) forms += o.has(k) ? 1 : 0;
    if (forms != 1)
        f.fail("must be a number, [r, g, b], or an object with exactly one of \"illuminant\", \"blackbody\", "
               "\"file\", \"tcs\"");
    const double scale = o.has("scale") ? o["scale"].number(0, 1e30) : 1.0;
    Spectrum s;
    if (o.has("illuminant")) {
        Field g = o["illuminant"];
        if (!emitter) g.fail("an illuminant is an emission, not a reflectance (use \"tcs\", \"file\" or RGB)");
        const std::string name = g.string();
        s = at_field(g, [&] { return normalize_luminance(make_cie_illuminant(name), bins5()); });
    } else if (o.has("blackbody")) {
        Field g = o["blackbody"];
        if (!emitter) g.fail("a black body is an emission, not a reflectance (use \"tcs\", \"file\" or RGB)");
        const double kelvin = g.number(0, 1e6, true);
        s = at_field(g, [&] { return normalize_luminance(make_blackbody_spectrum(kelvin), bins5()); });
    } else if (o.has("file")) {
        Field g = o["file"];
        const std::string path = (base_dir / g.string()).string();
        s = at_field(g, [&] { return load_spectrum_file(path); });
    } else {
        Field g = o["tcs"];
        if (emitter) g.fail("a test colour sample is a reflectance, not an emission");
        const int index = g.integer(1, 15);
        s = at_field(g, [&] { return make_tcs_spectrum(index); });
    }
    o.finish();
    if (scale != 1) s = scale_spectrum(s, scale);
    // Values in range can still make a channel beyond the float range (3e38
    // spectrum values, a scale of 1e30): it saturates as a light's sum does.
    out.rgb = saturate_finite(at_field(f, [&] { return to_rgb(s, role); }));
    if (spectral) out.spectrum = std::move(s);
    return out;
}

std::optional<SpectralScene> read_color_mode(const Field& f) {
    if (f.value.is_string()) {
        if (f.choice({"rgb", "spectral"}) == 0) return std::nullopt;
        return SpectralScene{};
    }
    Object o(f);
    if (o["mode"].choice({"rgb", "spectral"}) == 0) {
        o.finish();
        return std::nullopt;
    }
    SpectralScene ss;
    if (o.has("wavelengths")) {
        Object w(o["wavelengths"]);
        const bool bins = w.has("bins"), strat = w.has("stratified");
        if (bins == strat)
            w.fail_on({"bins", "stratified"}, "give exactly one of \"bins\" (5 or 10 nm) and \"stratified\" (a count)");
        if (bins) {
            Field b = w["bins"];
            const double step = b.number();
            if (step != 5 && step != 10) b.fail("must be 5 or 10 (nm), got " + b.shown());
            ss.wavelengths.step = step;
        } else {
            Field n = w["stratified"];
            ss.wavelengths.kind = WavelengthSampling::Kind::stratified;
            ss.wavelengths.count = n.integer(-(1 << 30), 1 << 30);
            if (ss.wavelengths.count != 4 && ss.wavelengths.count != 8 && ss.wavelengths.count != 16)
                n.fail("must be 4, 8 or 16 (wavelengths per pixel sample), got " + n.shown());
            if (w.has("seed")) ss.wavelengths.seed = w["seed"].whole_number();
        }
        w.finish();
    }
    if (o.has("white_balance")) {
        Field g = o["white_balance"];
        ss.white_balance_name = g.string();
        if (ss.white_balance_name != "none")
            ss.white_balance = at_field(g, [&] { return make_cie_illuminant(ss.white_balance_name); });
    }
    o.finish();
    return ss;
}

}  // namespace glanz
