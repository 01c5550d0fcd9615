// The error estimate (render/error.h): the `error` AOV against the spread of
// independent renders, exact scenes, the target error's rounds, determinism
// and bad input.
#include "render/run.h"
#include "test_util.h"

#include <cmath>
#include <cstring>

namespace glanz {
namespace {

using namespace test;

// A soft shadow: a quad light over a floor with a ball between them, small
// enough to render many times. `image` and `light` are spliced in.
std::string shadow_scene(const std::string& image, const std::string& light) {
    return R"({
      "camera": {"eye": [0, 3, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 40},
      "image": {"width": 24, "height": 18)" + image + R"(},
      "output": {"aovs": ["error"]},
      "materials": {"m": {"diffuse": 0.8, "specular": 0.3, "shininess": 16}},
      "objects": [
        {"shape": "quad", "corner": [-3, 0, -3], "edge1": [0, 0, 6], "edge2": [6, 0, 0], "material": "m"},
        {"shape": "sphere", "center": [0, 0.6, 0], "radius": 0.5, "exact": true, "material": "m"}
      ],
      "lights": [{"type": "quad", "corner": [-0.5, 2.5, -0.5], "edge1": [1, 0, 0], "edge2": [0, 0, 1],
                  "radiance": 3)" + light + R"(}]
    })";
}

Rendered render_threads(const Scene& s, int threads) {
    return render_loaded(s, make_plan(s), threads, RenderOptions{});
}

Rendered render_seed(const std::string& text, std::uint64_t seed) {
    Scene s = scene_from_json(text);
    s.image.seed = seed;
    return render_threads(s, 0);
}

// The AOV's variance against the variance between renders of other seeds,
// summed over the image: A_s = Σ_pixels,channels error² of the render of
// seed s is an unbiased estimate of Σ σ² (each pixel's squared standard
// error), and so is B_t = Σ (x − x')² / 2 over a pair of renders of two more
// seeds. The 32 A_s and the 16 B_t are independent (no seed is shared), each
// a sum over ~1300 values, so their means are close to normal; the test
// fails when the means differ by more than 4 standard errors of their
// difference, estimated from the samples themselves (a false alarm with
// probability ~6e-5).
void expect_error_matches_spread(const std::string& text) {
    constexpr int na = 32, nb = 16;
    std::vector<double> a, b;
    for (int s = 0; s < na; ++s) {
        const Rendered r = render_seed(text, 1 + s);
        double sum = 0;
        for (const Color& e : r.film.error) sum += double(e.r) * e.r + double(e.g) * e.g + double(e.b) * e.b;
        a.push_back(sum);
    }
    for (int t = 0; t < nb; ++t) {
        const Film x = render_seed(text, 1000 + 2 * t).film, y = render_seed(text, 1001 + 2 * t).film;
        double sum = 0;
        for (std::size_t k = 0; k < x.color.size(); ++k)
            for (int c = 0; c < 3; ++c) {
                const double d = double((&x.color[k].r)[c]) - double((&y.color[k].r)[c]);
                sum += d * d / 2;
            }
        b.push_back(sum);
    }
    const auto mean = [](const std::vector<double>& v) {
        double m = 0;
        for (double x : v) m += x;
        return m / double(v.size());
    };
    const auto var = [&](const std::vector<double>& v) {
        const double m = mean(v);
        double s = 0;
        for (double x : v) s += (x - m) * (x - m);
        return s / double(v.size() - 1);
    };
    const double ma = mean(a), mb = mean(b);
    const double se = std::sqrt(var(a) / na + var(b) / nb);
    ASSERT_GT(mb, 0);
    EXPECT_LT(std::abs(ma - mb), 4 * se) << "estimated Σσ² " << ma << ", between seeds " << mb << ", se " << se;
}

TEST(ErrorAov, MatchesTheSpreadOverSeedsSobol) {
    // Sobol points are stratified within a pixel sample: the batches are
    // independent scrambles.
    expect_error_matches_spread(shadow_scene("", R"(, "samples": 8, "sampling": "sobol")"));
}

TEST(ErrorAov, MatchesTheSpreadOverSeedsJitteredUniform) {
    // spp 4 with jitter: each batch jitters its own strata.
    expect_error_matches_spread(shadow_scene(R"(, "spp": 4)", R"(, "samples": 4, "sampling": "uniform")"));
}

TEST(ErrorAov, MarksExactlyTheNoisyPixels) {
    // A pixel whose value differs between two seeds is noisy, and its error
    // is then positive in the other renders too with high probability; one
    // whose value never changes has no error. Per pixel over 8 seeds: no
    // pixel may show error where the seeds agree bit for bit, or none where
    // they differ in every pair.
    const std::string text = shadow_scene("", R"(, "samples": 8, "sampling": "analytic")");
    std::vector<Film> films;
    for (int s = 0; s < 8; ++s) films.push_back(render_seed(text, 50 + s).film);
    std::size_t noisy = 0, exact = 0;
    for (std::size_t k = 0; k < films[0].color.size(); ++k) {
        bool all_same = true;
        for (const Film& f : films) all_same = all_same && f.color[k] == films[0].color[k];
        bool zero_error = true;
        for (const Film& f : films) zero_error = zero_error && f.error[k] == Color(0.f);
        if (all_same) {
            EXPECT_TRUE(zero_error) << "pixel " << k << " is exact but has an error";
            ++exact;
        } else {
            ++noisy;
        }
    }
    // The analytic estimator is exact where the light is wholly visible or
    // wholly hidden: most of the image; the penumbra is noisy.
    EXPECT_GT(exact, films[0].color.size() / 2);
    EXPECT_GT(noisy, 20u);
}

TEST(ErrorAov, IsZeroForExactScenes) {
    // Point lights at pixel centres, an analytic area light without shadows,
    // and strata centres (spp 4 without jitter): nothing is random.
    for (const char* image : {"", R"(, "spp": 4, "jitter": false)"}) {
        std::string text = shadow_scene(image, R"(, "samples": 8, "sampling": "analytic", "shadows": false)");
        const std::string point = R"({"type": "point", "position": [1, 3, 1], "intensity": 5}, )";
        text.insert(text.find("{\"type\": \"quad\", \"corner\": [-0.5"), point);
        const Rendered r = render_seed(text, 3);
        ASSERT_EQ(r.film.error.size(), r.film.color.size());
        for (const Color& e : r.film.error) ASSERT_EQ(e, Color(0.f));
        ASSERT_TRUE(r.error);
        EXPECT_EQ(r.error->estimate.rmse, 0.0);
        EXPECT_EQ(r.error->estimate.relative_rmse, 0.0);
        EXPECT_EQ(r.error->estimate.max_pixel, 0.0);
    }
}

TEST(ErrorAov, CostsNothingUnlessAsked) {
    // Without the AOV the render is the plain one: the same bits, no layer.
    std::string text = shadow_scene("", R"(, "samples": 8, "sampling": "sobol")");
    text.replace(text.find(R"("aovs": ["error"])"), 17, R"("aovs": [])");
    const Rendered r = render_seed(text, 0);
    EXPECT_FALSE(r.error);
    EXPECT_TRUE(r.film.error.empty());
    const Film plain = render_scene(scene_from_json(text));
    ASSERT_EQ(plain.color.size(), r.film.color.size());
    EXPECT_EQ(std::memcmp(plain.color.data(), r.film.color.data(), plain.color.size() * sizeof(Color)), 0);
}

// The image-level estimate as the stats define it, computed here from the
// AOV and the image: sqrt(mean error²) / mean value over pixels and channels.
double relative_rmse_of(const Film& f) {
    double var = 0, sum = 0;
    for (std::size_t k = 0; k < f.color.size(); ++k)
        for (int c = 0; c < 3; ++c) {
            var += double((&f.error[k].r)[c]) * (&f.error[k].r)[c];
            sum += (&f.color[k].r)[c];
        }
    return std::sqrt(var / double(3 * f.color.size())) / (sum / double(3 * f.color.size()));
}

TEST(TargetError, StopsByTheRule) {
    // Rounds go on while the estimate is at or above the target and stop at
    // the first below it; the final estimate is the image's.
    const double target = 0.02;
    const std::string text =
        shadow_scene(R"(, "target_error": 0.02)", R"(, "samples": 256, "sampling": "sobol")");
    const Rendered r = render_seed(text, 0);
    ASSERT_TRUE(r.error);
    const std::vector<ErrorRound>& rounds = r.error->rounds;
    ASSERT_GE(rounds.size(), 2u) << "the first round should not reach the target";
    for (std::size_t i = 0; i + 1 < rounds.size(); ++i)
        EXPECT_GE(rounds[i].estimate.relative_rmse, target) << "round " << i << " is below the target but did not stop";
    EXPECT_LT(rounds.back().estimate.relative_rmse, target);
    EXPECT_EQ(r.error->estimate.relative_rmse, rounds.back().estimate.relative_rmse);
    // The stats' estimate is the AOV's (float layers: to 1e-6).
    EXPECT_NEAR(relative_rmse_of(r.film), r.error->estimate.relative_rmse, 1e-6 * target);
    // The first round is two batches of every pixel; no pixel gets more than its most.
    EXPECT_EQ(rounds[0].batches, 2u * r.film.color.size());
    std::uint64_t total = 0;
    for (const ErrorRound& x : rounds) total += x.batches;
    EXPECT_EQ(total, r.error->batches);
    EXPECT_LE(total, std::uint64_t(r.error->max_batches) * r.film.color.size());
    EXPECT_EQ(r.error->light_samples[0], 256 / r.error->max_batches);
}

TEST(TargetError, AnExactSceneStopsAfterOneRound) {
    const std::string text = shadow_scene(R"(, "target_error": 0.001)", R"(, "sampling": "analytic", "shadows": false)");
    const Rendered r = render_seed(text, 0);
    ASSERT_TRUE(r.error);
    EXPECT_EQ(r.error->rounds.size(), 1u);
    EXPECT_EQ(r.error->estimate.relative_rmse, 0.0);
}

// The progress of a target error covers every round: one call per tile of
// each round and one at the end, never going backwards, at each round's end
// at least the share of the most batches done by then, and 1 only at the end.
TEST(TargetError, ProgressCoversEveryRound) {
    const Scene s = scene_from_json(shadow_scene(R"(, "target_error": 0.02)", R"(, "samples": 256, "sampling": "sobol")"));
    std::vector<double> seen;  // one render thread: the calls come in order
    RenderOptions o;
    o.progress = [&seen](double f) { seen.push_back(f); };
    const Rendered r = render_loaded(s, make_plan(s), 1, o);
    ASSERT_TRUE(r.error);
    const std::vector<ErrorRound>& rounds = r.error->rounds;
    ASSERT_GE(rounds.size(), 2u);
    const std::size_t tiles = 4;  // 24 × 18 pixels in tiles of 16
    ASSERT_EQ(seen.size(), tiles * rounds.size() + 1);
    EXPECT_EQ(seen.back(), 1.0);
    for (std::size_t i = 0; i + 1 < seen.size(); ++i) {
        EXPECT_LT(seen[i], 1.0) << i;
        EXPECT_LE(seen[i], seen[i + 1]) << i;
    }
    // The first round is 2 of the most 32 batches of every pixel.
    EXPECT_DOUBLE_EQ(seen[tiles - 1], 2.0 / r.error->max_batches);
    const double most = double(r.error->max_batches) * double(r.film.color.size());
    std::uint64_t done = 0;
    for (std::size_t k = 0; k < rounds.size(); ++k) {
        done += rounds[k].batches;
        EXPECT_GE(seen[tiles * (k + 1) - 1], double(done) / most) << "round " << k;
    }
}

// A target the batches cannot reach (the occluder's penumbra keeps the
// error above it with every pixel at its most batches): the plan falls
// short and rounds of doubling follow, which the progress counts as work
// still to do rather than sitting near the end through them. Where half of
// the batches are done, the bar shows less than three quarters.
TEST(TargetError, ProgressOfATargetOutOfReach) {
    LoadOptions load;
    load.overrides = {"image.width=120", "image.height=80", "image.target_error=0.005"};
    const Scene s = load_scene(fs::path(GLANZ_SOURCE_DIR) / "scenes/area/occluder.json", load);
    std::vector<double> seen;
    RenderOptions o;
    o.progress = [&seen](double f) { seen.push_back(f); };
    const Rendered r = render_loaded(s, make_plan(s), 1, o);
    ASSERT_TRUE(r.error);
    const std::vector<ErrorRound>& rounds = r.error->rounds;
    const std::size_t tiles = ((120 + tile_size - 1) / tile_size) * ((80 + tile_size - 1) / tile_size);
    ASSERT_EQ(seen.size(), tiles * rounds.size() + 1);
    EXPECT_GT(rounds.back().estimate.relative_rmse, 0.005);
    std::uint64_t done = 0;
    std::size_t k = 0;
    while (2 * (done + rounds[k].batches) <= r.error->batches) done += rounds[k++].batches;
    ASSERT_GT(k, 0u);
    EXPECT_LT(seen[tiles * k - 1], 0.75) << "round " << k - 1 << ": " << done << " of " << r.error->batches << " batches";
}

TEST(TargetError, IsDeterministicAtAnyThreadCount) {
    Scene s = scene_from_json(shadow_scene(R"(, "target_error": 0.03, "spp": 4)", R"(, "samples": 64, "sampling": "sobol")"));
    s.image.width = 70;  // tiles of different sizes and more of them than threads
    s.image.height = 40;
    const Rendered one = render_threads(s, 1);
    ASSERT_GE(one.error->rounds.size(), 2u);
    for (int t : {2, 3}) {
        const Rendered r = render_threads(s, t);
        ASSERT_EQ(r.film.color.size(), one.film.color.size());
        EXPECT_EQ(std::memcmp(r.film.color.data(), one.film.color.data(), one.film.color.size() * sizeof(Color)), 0) << t;
        EXPECT_EQ(std::memcmp(r.film.error.data(), one.film.error.data(), one.film.error.size() * sizeof(Color)), 0) << t;
        EXPECT_EQ(r.error->rounds.size(), one.error->rounds.size()) << t;
        EXPECT_EQ(r.error->batches, one.error->batches) << t;
    }
}

TEST(TargetError, BadValuesAreInputErrors) {
    TempDir dir;
    const fs::path scene = dir / "s.json";
    write_text(scene, shadow_scene("", R"(, "samples": 4)"));
    const std::string base = "render " + quoted(scene) + " -o " + quoted(dir / "out.exr") + " --quiet ";
    for (const char* bad : {"-1", "0", "nan", "NaN", "inf", "2", "x", "0.01x"}) {
        const CliResult r = run_glanz(base + "--target-error " + bad);
        EXPECT_EQ(r.exit_code, 2) << bad;
        EXPECT_NE(r.err.find("--target-error"), std::string::npos) << bad << ": " << r.err;
    }
    CliResult r = run_glanz(base + "--target-error 0.05 --region 0,0,8,8");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--region"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("target_error"), std::string::npos) << r.err;
    for (const char* bad : {"-1", "0", "1.5", "\"a\""}) {
        r = run_glanz(base + "--set image.target_error=" + bad);
        EXPECT_EQ(r.exit_code, 2) << bad;
        EXPECT_NE(r.err.find("image.target_error"), std::string::npos) << bad << ": " << r.err;
    }
    // Spectral frames are not supported: said, not rendered.
    r = run_glanz(base + "--set color=spectral");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("output.aovs: error"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("spectral"), std::string::npos) << r.err;
    // A good value renders and says so in --stats and in info.
    r = run_glanz(base + "--target-error 0.2 --stats -");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json stats = Json::parse(r.out);
    EXPECT_LT(stats["error"]["relative_rmse"].get<double>(), 0.2);
    EXPECT_EQ(stats["batches"]["target_error"].get<double>(), 0.2);
    r = run_glanz("info " + quoted(scene) + " --target-error 0.2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("adaptive:"), std::string::npos) << r.out;
}

// A target no budget reaches (1e-300: each pixel "wants" more batches than
// an int holds, or infinitely many) gives every pixel the most batches a
// pixel takes, doubling them each round: here all 120 × 80 pixels see noise
// around them, 2, 4, 8, 16 and then 32 batches in 5 rounds.
TEST(TargetError, ATargetBeyondAnyCountTakesEveryBatch) {
    LoadOptions load;
    load.overrides = {"image.width=120", "image.height=80", "image.target_error=1e-300"};
    const Scene s = load_scene(fs::path(GLANZ_SOURCE_DIR) / "scenes/area/occluder.json", load);
    const Rendered r = render_loaded(s, make_plan(s), 1, RenderOptions{});
    ASSERT_TRUE(r.error);
    EXPECT_EQ(r.error->max_batches, 32);
    EXPECT_EQ(r.error->batches, std::uint64_t(120 * 80 * 32));
    ASSERT_EQ(r.error->rounds.size(), 5u);
    for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(r.error->rounds[k].batches, std::uint64_t(120 * 80) << std::max<std::size_t>(k, 1)) << k;
    EXPECT_GT(r.error->rounds.back().estimate.relative_rmse, 0.0);
    for (const Color& c : r.film.color) ASSERT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b));
}

}  // namespace
}  // namespace glanz

