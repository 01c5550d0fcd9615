// Stratified wavelengths per pixel sample ("per": "sample"): G sets of N
// hero-offset wavelengths, sample s of pixel p taking set (hash(p) + s) mod G.
// Exact identities: every pixel sample is rendered once, in its set; the sets
// together are one frame of G·N stratified wavelengths; determinism.
#include "render/spectral.h"
#include "scene/spectral_scene.h"
#include "spectral_util.h"
#include "test_util.h"

#include <tbb/global_control.h>
#include <xmmintrin.h>

#include <set>
#include <tuple>

namespace glanz {
namespace {

using test::input_error_of;
using test::scene_from_json;

using test::render_spectral_scene;

// A white card facing an orthographic camera, lit head-on by F11 (a line
// spectrum, where the wavelengths matter most): every sample of every pixel
// would be the same at fixed wavelengths.
std::string card(const std::string& wavelengths, int spp, int size = 8, const std::string& aovs = "[]") {
    return R"({"color": {"mode": "spectral", "wavelengths": )" + wavelengths + R"(},
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 1},
      "image": {"width": )" + std::to_string(size) + R"(, "height": )" + std::to_string(size) +
           R"(, "spp": )" + std::to_string(spp) + R"(},
      "output": {"aovs": )" + aovs + R"(},
      "materials": {"m": {"diffuse": 0.8, "ambient": 0}},
      "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
      "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": {"illuminant": "F11"}}]})";
}

void expect_xyz_near(const glm::dvec3& a, const glm::dvec3& b, double rel, const std::string& what) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], rel * b.y) << what << ", component " << k;
}

TEST(SpectralSets, PassesAreJointlyStratified) {
    WavelengthSampling s;
    s.kind = WavelengthSampling::Kind::stratified;
    s.count = 6;
    s.sets = 4;
    const std::vector<SpectralPass> passes = make_spectral_passes(s);
    ASSERT_EQ(passes.size(), 8u);  // 2 passes per set
    std::vector<double> all;
    for (const SpectralPass& p : passes) {
        EXPECT_EQ(p.set, int(&p - passes.data()) / 2);
        for (double l : p.lambda) all.push_back(l);
    }
    std::sort(all.begin(), all.end());
    // 24 wavelengths, one per stratum of 470/24 nm, equidistant.
    for (std::size_t i = 1; i < all.size(); ++i) EXPECT_NEAR(all[i] - all[i - 1], 470.0 / 24, 1e-9);
    EXPECT_GE(all.front(), 360.0);
    EXPECT_LT(all.front(), 360.0 + 470.0 / 24);
    // The same as one frame of 24 at the same seed.
    WavelengthSampling frame = s;
    frame.count = 24;
    frame.sets = 1;
    std::vector<double> one;
    for (const SpectralPass& p : make_spectral_passes(frame))
        for (double l : p.lambda) one.push_back(l);
    std::sort(one.begin(), one.end());
    ASSERT_EQ(one.size(), all.size());
    for (std::size_t i = 0; i < all.size(); ++i) EXPECT_NEAR(all[i], one[i], 1e-9);
}

// With 4 samples per pixel and 4 sets every pixel sees each set once, so each
// pixel equals one frame of all 24 wavelengths (same seed): the identity that
// shows every sample is rendered exactly once, in its own set.
TEST(SpectralSets, EveryPixelSeesEverySetOnceWithSppEqualToSets) {
    const std::string seed = R"(, "seed": 7)";
    const SpectralFilm sets = render_spectral_scene(scene_from_json(card(R"({"stratified": 6, "sets": 4)" + seed + "}", 4)));
    const SpectralFilm frame =
        render_spectral_scene(scene_from_json(card(R"({"stratified": 24, "per": "frame")" + seed + "}", 4)));
    for (std::size_t i = 0; i < sets.xyz.size(); ++i)
        expect_xyz_near(sets.xyz[i], frame.xyz[i], 1e-5, "pixel " + std::to_string(i));
}

// With one sample per pixel each pixel takes one set: the image holds exactly
// the 4 colours of the 4 sets (one frame at fixed wavelengths holds one), and
// their mean is the frame of all 24 wavelengths.
TEST(SpectralSets, OneSamplePerPixelVariesFromPixelToPixel) {
    const SpectralFilm sets = render_spectral_scene(scene_from_json(card(R"({"stratified": 6, "seed": 3})", 1, 16)));
    const SpectralFilm frame = render_spectral_scene(scene_from_json(card(R"({"stratified": 6, "seed": 3, "per": "frame"})", 1, 16)));
    const SpectralFilm all = render_spectral_scene(scene_from_json(card(R"({"stratified": 24, "seed": 3, "per": "frame"})", 1, 16)));
    auto distinct = [](const std::vector<glm::dvec3>& xyz) {
        std::set<std::tuple<double, double, double>> d;
        for (const glm::dvec3& v : xyz) d.insert({v.x, v.y, v.z});
        return d;
    };
    const auto d = distinct(sets.xyz);
    EXPECT_EQ(distinct(frame.xyz).size(), 1u);
    ASSERT_EQ(d.size(), 4u);  // 256 pixels, every set used (the default is 4 sets)
    glm::dvec3 mean(0.0);
    for (const auto& [x, y, z] : d) mean += glm::dvec3(x, y, z) / 4.0;
    expect_xyz_near(mean, all.xyz[0], 1e-5, "mean of the sets");
    // Under F11 the sets differ visibly: the error of one set is not shared.
    double spread = 0;
    for (const auto& [x, y, z] : d) spread = std::max(spread, std::abs(y - mean.y) / mean.y);
    EXPECT_GT(spread, 1e-3);
}

TEST(SpectralSets, DeterministicAtAnyThreadCountAndGeometricAovsCoverEveryPixel) {
    const Scene scene = scene_from_json(card(R"({"stratified": 6, "sets": 3})", 1, 16, R"(["depth", "lights"])"));
    const SpectralFilm a = render_spectral_scene(scene);
    SpectralFilm one;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = render_spectral_scene(scene);
    }
    EXPECT_EQ(one.rgb.color, a.rgb.color);
    EXPECT_EQ(render_spectral_scene(scene).rgb.color, a.rgb.color);
    // The card fills the view at distance 5: depth 5 in every pixel, though
    // each set's passes saw only a third of them.
    ASSERT_EQ(a.rgb.depth.size(), a.rgb.color.size());
    for (float d : a.rgb.depth) EXPECT_NEAR(d, 5.f, 1e-5f);
    // The light layer (linear) adds up over the sets to the image.
    ASSERT_EQ(a.rgb.lights.size(), 1u);
    for (std::size_t i = 0; i < a.rgb.color.size(); ++i) {
        const Color d = a.rgb.color[i] - a.rgb.lights[0][i];
        EXPECT_LT(std::max({std::abs(d.r), std::abs(d.g), std::abs(d.b)}), 1e-5f) << i;
    }
}

// Stats: the sets split the samples, so the rays are those of N/3 passes.
TEST(SpectralSets, SetsCostNoExtraRaysWhenSppIsAMultiple) {
    RenderStats sets, frame;
    render_spectral_scene(scene_from_json(card(R"({"stratified": 6})", 4)), &sets);
    render_spectral_scene(scene_from_json(card(R"({"stratified": 6, "per": "frame"})", 4)), &frame);
    EXPECT_EQ(sets.primary_rays, frame.primary_rays);
    EXPECT_EQ(frame.primary_rays, 2u * 8 * 8 * 4);
}

TEST(SpectralSets, BadInputNamesTheKey) {
    EXPECT_NE(input_error_of([] { scene_from_json(card(R"({"stratified": 6, "per": "pixel"})", 1)); })
                  .find("color.wavelengths.per"),
              std::string::npos);
    EXPECT_NE(input_error_of([] { scene_from_json(card(R"({"stratified": 6, "per": "frame", "sets": 2})", 1)); })
                  .find("color.wavelengths.sets"),
              std::string::npos);
    EXPECT_NE(input_error_of([] { scene_from_json(card(R"({"stratified": 6, "sets": 0})", 1)); }).find("sets"),
              std::string::npos);
    // The albedo is a mean over hits per set: every pixel must see every set alike.
    const std::string e = input_error_of([] { scene_from_json(card(R"({"stratified": 6, "sets": 4})", 1, 8, R"(["albedo"])")); });
    EXPECT_NE(e.find("multiple of 4"), std::string::npos) << e;
    scene_from_json(card(R"({"stratified": 6, "sets": 4})", 4, 8, R"(["albedo"])"));  // spp 4: accepted
}

}  // namespace
}  // namespace glanz
