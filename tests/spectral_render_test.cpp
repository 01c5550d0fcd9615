// The spectral mode: the render loop with N wavelengths per pixel sample,
// its film in CIE XYZ. Exact colorimetric identities (white points,
// linearity), the RGB round trip, convergence of sampled wavelengths to the
// bins, and the errors of bad colour input.
#include "core/cie_data.h"
#include "core/color_space.h"
#include "core/rgb_to_spectrum.h"
#include "render/spectral.h"
#include "scene/spectral_scene.h"
#include "spectral_util.h"
#include "test_util.h"

#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>

namespace glanz {
namespace {

using test::TempDir;
using test::input_error_of;
using test::scene_from_json;
using test::write_text;
namespace fs = std::filesystem;

const SpectralBins& bins5() {
    static const SpectralBins b = make_spectral_bins(5.0);
    return b;
}

using test::render_spectral_scene;

// A unit quad facing an orthographic camera, lit head-on by a directional
// light: every pixel is rd · I (n·l = 1). `color`, `light` and `diffuse`
// are JSON values.
std::string white_card(const std::string& color, const std::string& light, const std::string& diffuse = "1",
                       const std::string& extra_lights = "") {
    return R"({
      "color": )" + color + R"(,
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 1},
      "image": {"width": 4, "height": 4},
      "materials": {"m": {"diffuse": )" + diffuse + R"(, "ambient": 0}},
      "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
      "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": )" + light + "}" + extra_lights + "]}";
}

const char* bins5_mode = R"({"mode": "spectral", "wavelengths": {"bins": 5}})";

// The equal-energy illuminant on the perfect white reflector: the film is the
// XYZ of E itself, Y = 1 and (nearly, by the CIE tables) x = y = 1/3.
TEST(SpectralRender, EqualEnergyOnWhiteGivesTheWhitePointOfE) {
    const Scene scene = scene_from_json(white_card(bins5_mode, R"({"illuminant": "E"})"));
    const SpectralFilm f = render_spectral_scene(scene);
    const glm::dvec3 expect = spectrum_to_xyz(make_constant_spectrum(1.0), bins5());
    for (const glm::dvec3& xyz : f.xyz) {
        EXPECT_NEAR(xyz.x, expect.x, 1e-6);
        EXPECT_NEAR(xyz.y, 1.0, 1e-6);
        EXPECT_NEAR(xyz.z, expect.z, 1e-6);
        const glm::dvec2 xy = xyz_to_xy(xyz);
        EXPECT_NEAR(xy.x, 1.0 / 3, 2e-4);
        EXPECT_NEAR(xy.y, 1.0 / 3, 2e-4);
    }
    // And the sRGB film is the sRGB of that white.
    const glm::dvec3 rgb = xyz_to_rgb(srgb_color_space(), expect);
    const Color c = f.rgb.color[0];
    EXPECT_NEAR(c.r, rgb.x, 1e-5);
    EXPECT_NEAR(c.g, rgb.y, 1e-5);
    EXPECT_NEAR(c.b, rgb.z, 1e-5);
}

// D65 (Y = 1, times scale) on white is sRGB white times the scale, and so is
// a plain number, whose spectrum is the upsampled RGB grey (D65 shaped).
// With 5 nm bins the D65 table's white is 9.3e-5 off the standard's (see
// Colorimetry.D65OnWhiteIsSrgbWhite), 6.5e-5 at Y = 0.7: bound 2e-4. With
// 10 nm bins the trapezoid error over the 5 nm table adds to it: 5.3e-4
// measured (in b), bound 8e-4.
TEST(SpectralRender, D65OnWhiteIsSrgbWhiteTimesY) {
    for (const char* light : {R"({"illuminant": "D65", "scale": 0.7})", "0.7"}) {
        for (const char* mode : {bins5_mode, R"({"mode": "spectral", "wavelengths": {"bins": 10}})"}) {
            const SpectralFilm f = render_spectral_scene(scene_from_json(white_card(mode, light)));
            const Color c = f.rgb.color[5];
            SCOPED_TRACE(std::string(light) + " " + mode);
            const double tol = mode == bins5_mode ? 2e-4 : 8e-4;
            EXPECT_NEAR(c.r, 0.7, tol);
            EXPECT_NEAR(c.g, 0.7, tol);
            EXPECT_NEAR(c.b, 0.7, tol);
            EXPECT_NEAR(f.xyz[5].y, 0.7, 1e-4);
        }
    }
}

// Bradford white balance to illuminant A: a white card under A becomes sRGB
// white; without it, it is the orange of A. The adaptation maps the white of
// the same bins exactly, so only float rounding remains (0 measured).
TEST(SpectralRender, WhiteBalanceMapsTheIlluminantsWhiteToWhite) {
    const std::string light = R"({"illuminant": "A", "scale": 0.5})";
    const Color balanced = render_spectral_scene(scene_from_json(white_card(
        R"({"mode": "spectral", "wavelengths": {"bins": 5}, "white_balance": "A"})", light))).rgb.color[0];
    EXPECT_NEAR(balanced.r, 0.5, 1e-6);
    EXPECT_NEAR(balanced.g, 0.5, 1e-6);
    EXPECT_NEAR(balanced.b, 0.5, 1e-6);
    const Color raw = render_spectral_scene(scene_from_json(white_card(bins5_mode, light))).rgb.color[0];
    EXPECT_GT(raw.r, 1.5 * raw.b);
}

// Flat spectra only: every channel of every pass carries the same numbers as
// the RGB render's grey channels, so the spectral image is the RGB image of
// the same scene (with the light's RGB being the sRGB of its XYZ), up to
// float rounding. Several shading algorithms, specular and ambient terms,
// exact spheres, point and spot lights. (Gouraud's vertex-colour clamp is
// off: it clamps each wavelength, not each RGB channel, so it differs
// wherever a vertex colour exceeds 1.)
TEST(SpectralRender, FlatSpectraEqualTheRgbRender) {
    TempDir dir;
    write_text(dir / "grey50.csv", "360 0.5\n830 0.5\n");
    write_text(dir / "grey25.csv", "360, 0.25\n830, 0.25\n");
    const std::string body = R"(
      "camera": {"eye": [0, 1.5, 5], "target": [0, 0.5, 0], "fovy": 40},
      "image": {"width": 48, "height": 36, "spp": 4, "background": {"illuminant": "E", "scale": 0.1}},
      "materials": {
        "a": {"diffuse": {"file": "grey50.csv"}, "specular": {"file": "grey25.csv"}, "shininess": 20},
        "b": {"diffuse": {"file": "grey25.csv"}, "ambient": {"file": "grey50.csv"}}},
      "objects": [
        {"shape": "sphere", "center": [-1, 1, 0], "radius": 0.8, "segments": [16, 8], "material": "a",
         "shading": {"algorithm": "gouraud", "clamp_vertex_colors": false}},
        {"shape": "sphere", "center": [1, 1, 0], "radius": 0.8, "exact": true, "material": "a"},
        {"shape": "box", "min": [-0.3, 0, 1], "max": [0.3, 0.6, 1.6], "material": "a", "shading": "flat"},
        {"shape": "quad", "corner": [-4, 0, 4], "edge1": [8, 0, 0], "edge2": [0, 0, -8], "material": "b"}],
      "lights": [
        {"type": "ambient", "intensity": {"illuminant": "E", "scale": 0.1}},
        {"type": "point", "position": [2, 4, 3], "intensity": {"illuminant": "E", "scale": 12}},
        {"type": "spot", "position": [-2, 4, 2], "direction": [0.5, -1, -0.4], "cutoff": 35, "exponent": 4,
         "intensity": {"illuminant": "E", "scale": 8}}]})";
    const Scene rgb = scene_from_json("{\"color\": \"rgb\"," + body, {}, dir.path());
    const Scene spec = scene_from_json(std::string("{\"color\": ") + bins5_mode + "," + body, {}, dir.path());
    const Film a = test::render_scene(rgb);
    const Film b = render_spectral_scene(spec).rgb;
    ASSERT_EQ(a.color.size(), b.color.size());
    double worst = 0, peak = 0;
    for (std::size_t i = 0; i < a.color.size(); ++i) {
        const Color d = a.color[i] - b.color[i];
        worst = std::max({worst, double(std::abs(d.r)), double(std::abs(d.g)), double(std::abs(d.b))});
        peak = std::max(peak, double(max_channel(a.color[i])));
    }
    EXPECT_GT(peak, 0.3);  // the scene is lit
    EXPECT_LT(worst, 2e-6 * std::max(1.0, peak)) << "peak " << peak;
}

// Every light kind is re-coloured per pass: with D65 lights (Y = 1 times a
// scale) on flat white materials, the spectral image is the RGB image of the
// same scene, whose lights are D65's sRGB, (1, 1, 1) to 1e-4. Covers
// ambient, point, directional, spot, goniometric (scale), and area lights
// given by intensity (radiance I/A, seen directly too) and by radiance.
TEST(SpectralRender, EveryLightKindUnderD65MatchesRgb) {
    const std::string body = R"(
      "camera": {"eye": [0, 2, 6], "target": [0, 0.5, 0], "fovy": 50},
      "image": {"width": 40, "height": 30, "background": {"illuminant": "D65", "scale": 0.2}},
      "materials": {"w": {"diffuse": 1, "specular": 1, "shininess": 30, "ambient": 1}},
      "objects": [
        {"shape": "sphere", "center": [0, 0.8, 0], "radius": 0.8, "exact": true, "material": "w"},
        {"shape": "quad", "corner": [-4, 0, 4], "edge1": [8, 0, 0], "edge2": [0, 0, -8], "material": "w"}],
      "lights": [
        {"type": "ambient", "intensity": {"illuminant": "D65", "scale": 0.02}},
        {"type": "point", "position": [2, 3, 2], "intensity": {"illuminant": "D65", "scale": 2}},
        {"type": "directional", "direction": [1, -2, -1], "intensity": {"illuminant": "D65", "scale": 0.1}},
        {"type": "spot", "position": [-2, 3, 1], "direction": [1, -1.5, -0.5], "cutoff": 30, "intensity": {"illuminant": "D65", "scale": 3}},
        {"type": "goniometric", "position": [0, 3, 0], "ies": ")" GLANZ_SOURCE_DIR R"(/scenes/ies/batwing_wide.ies",
         "scale": {"illuminant": "D65", "scale": 0.002}},
        {"type": "quad", "corner": [1, 1.5, -2], "edge1": [1, 0, 0], "edge2": [0, 0.5, 0], "intensity": {"illuminant": "D65", "scale": 2},
         "samples": 4, "sampling": "stratified"},
        {"type": "disk", "center": [-1.5, 2, -2], "normal": [0.3, -0.2, 1], "radius": 0.4,
         "radiance": {"illuminant": "D65", "scale": 1.5}, "samples": 4}]})";
    const Scene rgb = scene_from_json("{\"color\": \"rgb\"," + body);
    const Scene spec = scene_from_json(std::string("{\"color\": ") + bins5_mode + "," + body);
    const Film a = test::render_scene(rgb);
    const Film b = render_spectral_scene(spec).rgb;
    double worst = 0, peak = 0, emitter = 0;
    for (std::size_t i = 0; i < a.color.size(); ++i) {
        const Color d = a.color[i] - b.color[i];
        worst = std::max({worst, double(std::abs(d.r)), double(std::abs(d.g)), double(std::abs(d.b))});
        peak = std::max(peak, double(max_channel(a.color[i])));
        emitter = std::max(emitter, double(b.color[i].g));
    }
    EXPECT_NEAR(emitter, 4.0, 4e-3);  // the quad seen directly: L = I / A = 2 / 0.5
    EXPECT_LT(worst, 3e-4 * peak) << "peak " << peak;
}

// An in-gamut RGB colour, upsampled, under D65 of Y = 1 (the light's
// intensity 1 is RGB white), comes back as the same RGB within 1e-3; so does
// an emitter's RGB seen directly (the background).
TEST(SpectralRender, RgbRoundTripUnderD65) {
    const glm::dvec3 target(0.6, 0.3, 0.15);
    const Scene scene = scene_from_json(white_card(bins5_mode, "1", "[0.6, 0.3, 0.15]"));
    const Color c = render_spectral_scene(scene).rgb.color[0];
    EXPECT_NEAR(c.r, target.x, 1e-3);
    EXPECT_NEAR(c.g, target.y, 1e-3);
    EXPECT_NEAR(c.b, target.z, 1e-3);

    const Scene bg = scene_from_json(R"({"color": {"mode": "spectral", "wavelengths": {"bins": 5}},
        "image": {"width": 2, "height": 2, "background": [0.2, 0.5, 0.8]}})");
    const Color d = render_spectral_scene(bg).rgb.color[3];
    EXPECT_NEAR(d.r, 0.2, 1e-3);
    EXPECT_NEAR(d.g, 0.5, 1e-3);
    EXPECT_NEAR(d.b, 0.8, 1e-3);
}

// A spiky illuminant (F11) on a test colour sample: the XYZ of the card is
// the CIE object colour times the light's Y, i.e. reflectance_to_xyz.
TEST(SpectralRender, TestColourSampleUnderF11IsItsObjectColour) {
    const Scene scene = scene_from_json(white_card(bins5_mode, R"({"illuminant": "F11"})", R"({"tcs": 9})"));
    const glm::dvec3 xyz = render_spectral_scene(scene).xyz[0];
    const glm::dvec3 expect = reflectance_to_xyz(make_tcs_spectrum(9), make_cie_illuminant("F11"), bins5());
    EXPECT_NEAR(xyz.x, expect.x, 1e-5);
    EXPECT_NEAR(xyz.y, expect.y, 1e-5);
    EXPECT_NEAR(xyz.z, expect.z, 1e-5);
}

// Stratified wavelengths are an unbiased estimate of the integral: the mean
// over independent seeds approaches the 5 nm bins. With K = 24 seeds of 8
// wavelengths each, the sample mean must lie within 4 standard errors
// (computed from the same samples; the chance of a false failure is < 1e-4
// for a normal mean) plus the bins' own quadrature error, 2e-3 of Y. And one
// pixel of 256 samples of 16 wavelengths (4096, their hero offsets spread by
// the golden ratio) is within 2e-3 of the bins.
TEST(SpectralRender, StratifiedWavelengthsConvergeToTheBins) {
    const std::string light = R"({"illuminant": "D50"})", diffuse = R"({"tcs": 3})";
    const glm::dvec3 bins = render_spectral_scene(scene_from_json(white_card(bins5_mode, light, diffuse))).xyz[0];
    const int K = 24;
    glm::dvec3 sum(0), sum2(0);
    for (int seed = 0; seed < K; ++seed) {
        const std::string mode = R"({"mode": "spectral", "wavelengths": {"stratified": 8, "seed": )" +
                                 std::to_string(seed) + "}}";
        const glm::dvec3 x = render_spectral_scene(scene_from_json(white_card(mode, light, diffuse))).xyz[0];
        sum += x;
        sum2 += x * x;
    }
    const glm::dvec3 mean = sum / double(K);
    const glm::dvec3 var = (sum2 - double(K) * mean * mean) / double(K - 1);
    for (int k = 0; k < 3; ++k) {
        const double se = std::sqrt(std::max(0.0, var[k]) / K);
        EXPECT_GT(se, 0.0);  // the frames differ: the seed is used
        EXPECT_LT(std::abs(mean[k] - bins[k]), 4 * se + 2e-3 * bins.y) << "component " << k;
    }
    Scene dense = scene_from_json(white_card(R"({"mode": "spectral", "wavelengths": {"stratified": 16}})", light, diffuse));
    dense.image.spp = 256;
    const glm::dvec3 many = render_spectral_scene(dense).xyz[0];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(many[k], bins[k], 2e-3 * bins.y) << "component " << k;
}

// The bins shade each packet once per group of 16 wavelengths (3 for 10 nm
// bins) on the same camera rays: the camera rays of one frame, the shadow
// rays of three.
TEST(SpectralRender, StatsSumThePasses) {
    const std::string rgb_text = white_card("\"rgb\"", "1");
    RenderStats one, many;
    test::render_scene(scene_from_json(rgb_text), &one);
    render_spectral_scene(scene_from_json(white_card(R"({"mode": "spectral", "wavelengths": {"bins": 10}})", "1")), &many);
    EXPECT_EQ(many.primary_rays, one.primary_rays);
    EXPECT_EQ(many.shadow_rays, 3 * one.shadow_rays);
}

// The AOVs of a spectral render: albedo is the reflectance's colour under
// D65 (white = 1), the light layers add up to the image, and the result is
// the same bits at any thread count.
TEST(SpectralRender, AovsAndThreadCountInvariance) {
    const std::string text = R"({"color": {"mode": "spectral", "wavelengths": {"bins": 10}},
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2},
      "image": {"width": 24, "height": 16},
      "output": {"aovs": ["albedo", "lights", "depth"]},
      "materials": {"w": {"diffuse": 1}, "c": {"diffuse": {"tcs": 4}}},
      "objects": [
        {"shape": "quad", "corner": [-1, -1, 0], "edge1": [1, 0, 0], "edge2": [0, 2, 0], "material": "w"},
        {"shape": "quad", "corner": [0, -1, 0], "edge1": [1, 0, 0], "edge2": [0, 2, 0], "material": "c"}],
      "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": {"illuminant": "F2", "scale": 0.5}},
                 {"type": "point", "position": [0.3, 0.2, 1], "intensity": {"blackbody": 3000, "scale": 0.4}}]})";
    const Scene scene = scene_from_json(text);
    const SpectralFilm f = render_spectral_scene(scene);
    const Color white = f.rgb.albedo[f.rgb.index(6, 8)];
    EXPECT_NEAR(white.r, 1, 1e-3);
    EXPECT_NEAR(white.g, 1, 1e-3);
    EXPECT_NEAR(white.b, 1, 1e-3);
    ASSERT_EQ(f.rgb.lights.size(), 2u);
    EXPECT_FALSE(f.rgb.depth.empty());
    for (std::size_t i = 0; i < f.rgb.color.size(); ++i) {
        const Color d = f.rgb.color[i] - (f.rgb.lights[0][i] + f.rgb.lights[1][i]);
        EXPECT_LT(std::max({std::abs(d.r), std::abs(d.g), std::abs(d.b)}), 1e-5) << i;
    }
    SpectralFilm one;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = render_spectral_scene(scene);
    }
    EXPECT_EQ(one.rgb.color, f.rgb.color);
}

// The command line renders spectral scenes (the shipped ones, small) and
// maps bad spectral input to exit code 2.
TEST(SpectralCli, ShippedScenesRenderAndBadInputExitsWith2) {
    TempDir dir;
    for (const char* name : {"tcs_chart_f11.json", "cornell_blackbody.json"}) {
        const auto r = test::run_glanz("render " + test::quoted(fs::path(GLANZ_SOURCE_DIR) / "scenes/spectral" / name) +
                                       " -o " + test::quoted(dir / "out.exr") +
                                       " --set image.width=40 --set image.height=24 --quiet");
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    }
    const auto bad = test::run_glanz("render " +
                                     test::quoted(fs::path(GLANZ_SOURCE_DIR) / "scenes/spectral/tcs_chart_f11.json") +
                                     " -o " + test::quoted(dir / "bad.exr") +
                                     " --set 'lights.0.intensity={\"illuminant\":\"F13\"}' --quiet");
    EXPECT_EQ(bad.exit_code, 2) << bad.err;
    EXPECT_NE(bad.err.find("lights[0].intensity.illuminant"), std::string::npos) << bad.err;
}

// The spectral forms are accepted in RGB mode, converted to linear sRGB:
// emitters by their XYZ, reflectances by their XYZ under D65.
TEST(SpectralScene, RgbModeConvertsSpectralForms) {
    const Scene s = scene_from_json(white_card("\"rgb\"", R"({"illuminant": "D65", "scale": 2})", R"({"tcs": 5})"));
    const Color light = std::get<DirectionalLight>(s.lights[0]).intensity;
    EXPECT_NEAR(light.r, 2, 2e-3);
    EXPECT_NEAR(light.g, 2, 2e-3);
    EXPECT_NEAR(light.b, 2, 2e-3);
    const glm::dvec3 rgb = xyz_to_rgb(srgb_color_space(), reflectance_to_xyz(make_tcs_spectrum(5),
                                                                               make_cie_illuminant("D65"), bins5()));
    // ... divided by the white reflector's RGB, 1e-4 off (1, 1, 1) by the
    // 4-digit matrix, so that flat reflectances are exact greys.
    const glm::dvec3 white = xyz_to_rgb(srgb_color_space(), reflectance_to_xyz(make_constant_spectrum(1),
                                                                                 make_cie_illuminant("D65"), bins5()));
    EXPECT_NEAR(white.x, 1, 2e-4);
    EXPECT_NEAR(s.materials[0].diffuse.r, std::max(0.0, rgb.x / white.x), 1e-6);
    EXPECT_NEAR(s.materials[0].diffuse.g, std::max(0.0, rgb.y / white.y), 1e-6);
    EXPECT_NEAR(s.materials[0].diffuse.b, std::max(0.0, rgb.z / white.z), 1e-6);
    EXPECT_FALSE(s.spectral);
    // A black body of any temperature has Y = 1 before its scale.
    const Scene bb = scene_from_json(white_card("\"rgb\"", R"({"blackbody": 3000, "scale": 1})"));
    const Color c = std::get<DirectionalLight>(bb.lights[0]).intensity;
    EXPECT_NEAR(rgb_to_xyz(srgb_color_space(), glm::dvec3(c.r, c.g, c.b)).y, 1.0, 2e-3);
    EXPECT_GT(c.r, c.b);
}

TEST(SpectralScene, ColorModeDefaults) {
    const Scene shorthand = scene_from_json(white_card("\"spectral\"", "1"));
    ASSERT_TRUE(shorthand.spectral);
    EXPECT_EQ(shorthand.spectral->wavelengths.kind, WavelengthSampling::Kind::bins);
    EXPECT_EQ(shorthand.spectral->wavelengths.step, 5.0);
    EXPECT_FALSE(shorthand.spectral->white_balance);
    // One spectrum per material (the file's and the loader's own) and light.
    EXPECT_EQ(shorthand.spectral->materials.size(), shorthand.materials.size());
    EXPECT_EQ(shorthand.spectral->lights.size(), shorthand.lights.size());
    EXPECT_FALSE(scene_from_json(white_card(R"({"mode": "rgb"})", "1")).spectral);
    EXPECT_FALSE(scene_from_json(white_card("\"rgb\"", "1")).spectral);
    const Scene s = scene_from_json(white_card(
        R"({"mode": "spectral", "wavelengths": {"stratified": 16, "seed": 7}, "white_balance": "F11"})", "1"));
    EXPECT_EQ(s.spectral->wavelengths.count, 16);
    EXPECT_EQ(s.spectral->wavelengths.seed, 7u);
    EXPECT_TRUE(s.spectral->white_balance);
}

// The seed takes every integer a JSON number holds exactly, [0, 2^53], not
// only those of an int: seeds past 2^31 stay distinct.
TEST(SpectralScene, SeedsBeyondIntRange) {
    auto seed_of = [](const std::string& seed) {
        return scene_from_json(white_card(R"({"mode": "spectral", "wavelengths": {"stratified": 4, "seed": )" + seed + "}}",
                                          "1")).spectral->wavelengths.seed;
    };
    EXPECT_EQ(seed_of("2147483648"), 2147483648u);
    EXPECT_EQ(seed_of("1099511627776"), 1099511627776u);
    EXPECT_EQ(seed_of("9007199254740992"), 9007199254740992u);
    EXPECT_EQ(seed_of("1e6"), 1000000u);
    for (const char* bad : {"9007199254740994", "-1", "2.5"})
        EXPECT_NE(input_error_of([&] { seed_of(bad); }).find("color.wavelengths.seed"), std::string::npos) << bad;
}

TEST(SpectralScene, BadInputNamesTheJsonPath) {
    TempDir dir;
    auto error = [&](const std::string& text) {
        return input_error_of([&] { (void)scene_from_json(text, {}, dir.path()); });
    };
    EXPECT_NE(error(white_card(bins5_mode, R"({"illuminant": "D66"})")).find("test.json: lights[0].intensity.illuminant"),
              std::string::npos);
    EXPECT_NE(error(white_card(bins5_mode, "1", R"({"tcs": 0})")).find("test.json: materials.m.diffuse.tcs"),
              std::string::npos);
    const std::string missing = error(white_card("\"rgb\"", "1", R"({"file": "nope.csv"})"));
    EXPECT_NE(missing.find("test.json: materials.m.diffuse.file"), std::string::npos) << missing;
    EXPECT_NE(missing.find("nope.csv"), std::string::npos) << missing;
    EXPECT_NE(error(white_card(bins5_mode, "1", R"({"illuminant": "D65"})")).find("materials.m.diffuse.illuminant"),
              std::string::npos);
    EXPECT_NE(error(white_card(bins5_mode, R"({"tcs": 2, "file": "x"})")).find("lights[0].intensity: must be"),
              std::string::npos);
    EXPECT_NE(error(white_card(R"({"mode": "spectral", "wavelengths": {"bins": 7}})", "1")).find("color.wavelengths.bins"),
              std::string::npos);
    for (const char* count : {"3", "12", "0", "-8"})
        EXPECT_NE(error(white_card(R"({"mode": "spectral", "wavelengths": {"stratified": )" + std::string(count) + "}}", "1"))
                      .find("color.wavelengths.stratified: must be 4, 8 or 16 (wavelengths per pixel sample), got " +
                            std::string(count)),
                  std::string::npos)
            << count;
    EXPECT_NE(error(white_card(R"({"mode": "spectral", "white_balance": "D99"})", "1")).find("color.white_balance"),
              std::string::npos);
    EXPECT_NE(error(white_card(R"({"mode": "spectral", "wavelenghts": {"bins": 5}})", "1")).find("wavelenghts"),
              std::string::npos);
}

// Without Debian's colord-data the error names the JSON path and the package.
TEST(SpectralScene, MissingCieDataIsAClearError) {
    const char* old = std::getenv("GLANZ_CIE_DIR");
    const std::string saved = old ? old : "";
    TempDir empty;
    ::setenv("GLANZ_CIE_DIR", empty.path().c_str(), 1);
    const std::string e = input_error_of([&] {
        (void)scene_from_json(white_card("\"rgb\"", R"({"illuminant": "F7"})"));
    });
    if (old) ::setenv("GLANZ_CIE_DIR", saved.c_str(), 1);
    else ::unsetenv("GLANZ_CIE_DIR");
    EXPECT_NE(e.find("lights[0].intensity.illuminant"), std::string::npos) << e;
    EXPECT_NE(e.find("colord-data"), std::string::npos) << e;
}

}  // namespace
}  // namespace glanz
