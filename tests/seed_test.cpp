// The frame's seed (image.seed, --seed): every random choice depends on it,
// a seed reproduces its image at any thread count, and different seeds give
// independent noise whose mean converges to the converged image.
#include "spectral_util.h"
#include "test_util.h"

#include <tbb/global_control.h>

#include <cmath>

namespace glanz {
namespace {

using namespace test;

// A soft shadow: a 1×1 quad light over a floor, with a ball between them.
// `extra` is spliced into the image object, `light` into the light.
std::string penumbra_scene(const std::string& extra, const std::string& light, const std::string& shading = "phong") {
    return R"({
      "camera": {"eye": [0, 3, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 40},
      "image": {"width": 40, "height": 30)" + extra + R"(},
      "materials": {"m": {"diffuse": 0.8}},
      "shading": ")" + shading + R"(",
      "objects": [
        {"shape": "quad", "corner": [-3, 0, -3], "edge1": [0, 0, 6], "edge2": [6, 0, 0], "material": "m"},
        {"shape": "sphere", "center": [0, 0.6, 0], "radius": 0.5, "segments": [24, 12], "material": "m"}
      ],
      "lights": [{"type": "quad", "corner": [-0.5, 2.5, -0.5], "edge1": [1, 0, 0], "edge2": [0, 0, 1],
                  "radiance": 3)" + light + R"(}]
    })";
}

double channel_sum(const Color& c) { return double(c.r) + double(c.g) + double(c.b); }

bool same_image(const Film& a, const Film& b) {
    if (a.color.size() != b.color.size()) return false;
    for (std::size_t i = 0; i < a.color.size(); ++i)
        if (!(a.color[i] == b.color[i])) return false;
    return true;
}

std::size_t differing_pixels(const Film& a, const Film& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.color.size(); ++i) n += !(a.color[i] == b.color[i]);
    return n;
}

Film render_seeded(const std::string& text, std::uint64_t seed) {
    Scene s = scene_from_json(text);
    s.image.seed = seed;
    return s.spectral ? render_spectral_scene(s).rgb : render_scene(s);
}

TEST(Seed, ZeroIsTheDefaultAndTheLoaderReadsIt) {
    const Scene plain = scene_from_json(penumbra_scene("", R"(, "samples": 4)"));
    EXPECT_EQ(plain.image.seed, 0u);
    const Scene seeded = scene_from_json(penumbra_scene(R"(, "seed": 9007199254740992)", R"(, "samples": 4)"));
    EXPECT_EQ(seeded.image.seed, 9007199254740992u);
    EXPECT_TRUE(same_image(render_scene(plain), render_seeded(penumbra_scene("", R"(, "samples": 4)"), 0)));
    for (const char* bad : {"-1", "1.5", "9007199254740993", "\"7\""}) {
        const std::string msg =
            input_error_of([&] { scene_from_json(penumbra_scene(std::string(R"(, "seed": )") + bad, "")); });
        EXPECT_NE(msg.find("image.seed"), std::string::npos) << msg;
    }
}

TEST(Seed, AreaSamplesDependOnItAndReproduce) {
    for (const char* sampling : {"uniform", "stratified", "solid-angle", "sobol", "analytic"}) {
        const std::string text = penumbra_scene("", std::string(R"(, "samples": 4, "sampling": ")") + sampling + "\"");
        const Film a = render_seeded(text, 1), again = render_seeded(text, 1), b = render_seeded(text, 2),
                   zero = render_seeded(text, 0);
        EXPECT_TRUE(same_image(a, again)) << sampling;
        // The penumbra holds about 60 of the 1200 pixels (51 change with
        // `analytic`, whose unshadowed part is exact); most of them change.
        EXPECT_GT(differing_pixels(a, b), 30u) << sampling;
        EXPECT_GT(differing_pixels(a, zero), 30u) << sampling;
    }
}

TEST(Seed, TheSameAtEveryThreadCount) {
    const std::string text = penumbra_scene(R"(, "spp": 4)", R"(, "samples": 4)", "gouraud");
    Film one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = render_seeded(text, 5);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = render_seeded(text, 5);
    }
    EXPECT_TRUE(same_image(one, two));
}

TEST(Seed, JitterAndVertexSamplesDependOnIt) {
    // Pixel jitter alone: a point light, so only the sample positions move
    // (the ball's silhouette and the shadow edge change).
    const std::string jittered = R"({
      "camera": {"eye": [0, 3, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 40},
      "image": {"width": 40, "height": 30, "spp": 4},
      "materials": {"m": {"diffuse": 0.8}},
      "objects": [{"shape": "quad", "corner": [-3, 0, -3], "edge1": [0, 0, 6], "edge2": [6, 0, 0], "material": "m"},
                  {"shape": "sphere", "center": [0, 0.6, 0], "radius": 0.5, "exact": true, "material": "m"}],
      "lights": [{"type": "point", "position": [0.3, 2.5, 0.2], "intensity": 3}]
    })";
    EXPECT_GT(differing_pixels(render_seeded(jittered, 1), render_seeded(jittered, 2)), 20u);
    EXPECT_TRUE(same_image(render_seeded(jittered, 3), render_seeded(jittered, 3)));
    // Gouraud lights vertices, whose area samples take the seed too.
    // (Without vertex shadows the unshadowed integral is exact under the
    // default `analytic`: a sampled strategy.)
    const std::string gouraud = penumbra_scene("", R"(, "samples": 4, "sampling": "sobol")", "gouraud");
    EXPECT_GT(differing_pixels(render_seeded(gouraud, 1), render_seeded(gouraud, 2)), 20u);
}

TEST(Seed, IndependentNoiseWhoseMeanConverges) {
    // K seeds of 4 samples each against a 1024-sample reference. For
    // independent seeds the mean's squared error is the single image's over
    // K, plus the reference's own variance (4/1024 of a single image's):
    // expected ratio (1/K + 4/1024) / (1 + 4/1024) = 0.066 for K = 16.
    // Correlated seeds would give up to 1. The penumbra holds a few hundred
    // pixels, so the ratio of the two sums is known to about ±15 % (1σ of a
    // sum of ~300 squared errors, with heavy tails); 0.13 is 4σ above the
    // expectation and 0.033 4σ below.
    constexpr int K = 16;
    const std::string sampling = R"(, "sampling": "solid-angle")";
    const Film ref = render_seeded(penumbra_scene("", R"(, "samples": 1024)" + sampling), 0);
    std::vector<double> mean(ref.color.size(), 0.0);
    double single = 0;
    for (int k = 1; k <= K; ++k) {
        const Film f = render_seeded(penumbra_scene("", R"(, "samples": 4)" + sampling), std::uint64_t(k));
        for (std::size_t i = 0; i < f.color.size(); ++i) {
            const double v = channel_sum(f.color[i]), e = v - channel_sum(ref.color[i]);
            single += e * e / K;
            mean[i] += v / K;
        }
    }
    double of_mean = 0;
    for (std::size_t i = 0; i < mean.size(); ++i) of_mean += std::pow(mean[i] - channel_sum(ref.color[i]), 2);
    ASSERT_GT(single, 0.0);
    const double ratio = of_mean / single;
    EXPECT_LT(ratio, 0.13);
    EXPECT_GT(ratio, 0.033);
}

TEST(Seed, SpectralWavelengthsDependOnIt) {
    const std::string text = R"({
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 40},
      "image": {"width": 24, "height": 16},
      "color": {"mode": "spectral", "wavelengths": {"stratified": 4}},
      "materials": {"m": {"diffuse": [0.8, 0.3, 0.1]}},
      "objects": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1, "exact": true, "material": "m"}],
      "lights": [{"type": "point", "position": [2, 2, 3], "intensity": 10}]
    })";
    EXPECT_GT(differing_pixels(render_seeded(text, 1), render_seeded(text, 2)), 100u);
    EXPECT_TRUE(same_image(render_seeded(text, 4), render_seeded(text, 4)));
}

TEST(Seed, TheOptionIsTheSceneKey) {
    TempDir dir;
    const fs::path scene = dir / "s.json", a = dir / "a.exr", b = dir / "b.exr";
    write_text(scene, penumbra_scene("", R"(, "samples": 4)"));
    ASSERT_EQ(run_glanz("render " + quoted(scene) + " -o " + quoted(a) + " --quiet --seed 7").exit_code, 0);
    ASSERT_EQ(run_glanz("render " + quoted(scene) + " -o " + quoted(b) + " --quiet --set image.seed=7").exit_code, 0);
    const std::vector<float> pa = read_float_pixels(a);
    EXPECT_FALSE(pa.empty());
    EXPECT_EQ(pa, read_float_pixels(b));
    for (const char* bad : {"-3", "x", "9007199254740993", "99999999999999999999"}) {
        const CliResult r = run_glanz("render " + quoted(scene) + " -o " + quoted(a) + " --seed " + bad);
        EXPECT_EQ(r.exit_code, 2) << bad;
        EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
    }
}

}  // namespace
}  // namespace glanz
