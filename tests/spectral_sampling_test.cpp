// Stratified wavelengths per pixel sample: each sample carries N = 4, 8 or 16
// wavelengths at its own hero offset through one pass. Exact identities (the
// wavelengths' spacing and weights, one frame's rays, determinism, the AOVs
// of the same pass), and the image's convergence to the 5 nm bins within a
// stated statistical bound.
#include "core/cie_data.h"
#include "core/color_space.h"
#include "lighting/spectral_colors.h"
#include "render/spectral.h"
#include "scene/spectral_scene.h"
#include "spectral_util.h"
#include "test_util.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <functional>
#include <set>

namespace glanz {
namespace {

using test::input_error_of;
using test::render_spectral_scene;
using test::scene_from_json;

// A card facing an orthographic camera, lit head-on by F11 (a line
// spectrum, where the wavelengths matter most): at fixed wavelengths every
// sample of every pixel would be the same.
std::string card(const std::string& wavelengths, int spp, int size = 8, const std::string& aovs = "[]") {
    return R"({"color": {"mode": "spectral", "wavelengths": )" + wavelengths + R"(},
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 1},
      "image": {"width": )" + std::to_string(size) + R"(, "height": )" + std::to_string(size) +
           R"(, "spp": )" + std::to_string(spp) + R"(},
      "output": {"aovs": )" + aovs + R"(},
      "materials": {"m": {"diffuse": {"tcs": 9}, "ambient": 0}},
      "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
      "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": {"illuminant": "F11"}}]})";
}

// Lane i's wavelength k: row r of stratum k, plus the fraction, in row steps.
double lambda_of(const SpectralColors& c, const LaneWavelengths<8>& w, int k, int i) {
    return lambda_min + (double(k) * c.rows + w.row[i] / 8 + double(w.frac[i])) / SpectralColors::row_steps_per_nm;
}

TEST(SpectralSampling, EachSampleHasEquidistantWavelengthsOfItsOwn) {
    const Scene scene = scene_from_json(card(R"({"stratified": 8, "seed": 5})", 1));
    const SpectralColors colors = make_spectral_colors(scene);
    ASSERT_EQ(colors.count, 8);
    ASSERT_EQ(colors.passes.size(), 1u);
    const SpectralPass& pass = colors.passes[0];
    EXPECT_FALSE(pass.fixed);
    LaneWavelengths<8> w;
    // Lanes: pixels 0, 1 at sample 0, pixel 0 at samples 1 and 2 (the rest repeat lane 0).
    std::uint32_t pixel[packet_width] = {0, 1, 0, 0}, sample[packet_width] = {0, 0, 1, 2};
    set_lane_wavelengths(w, colors, pass, pixel, sample);
    const double spacing = 470.0 / 8;
    std::set<double> heroes;
    for (int i = 0; i < 4; ++i) {
        const double hero = lambda_of(colors, w, 0, i);
        EXPECT_GE(hero, 360.0);
        EXPECT_LT(hero, 360.0 + spacing);
        // float positions over a 470 nm range: 3e-5 nm of rounding.
        for (int k = 1; k < 8; ++k) EXPECT_NEAR(lambda_of(colors, w, k, i) - lambda_of(colors, w, k - 1, i), spacing, 1e-4);
        heroes.insert(hero);
    }
    EXPECT_EQ(heroes.size(), 4u);  // no two lanes share their wavelengths
    // The samples of one pixel step by the golden ratio: by the three-gap
    // theorem 16 of them leave no gap on the circle wider than 2.62 / 16.
    std::vector<double> u;
    for (std::uint32_t s = 0; s < 16; ++s) u.push_back(hero_offset(colors.seed, 7, s));
    std::sort(u.begin(), u.end());
    double gap = 1 - u.back() + u.front();
    for (std::size_t k = 1; k < u.size(); ++k) gap = std::max(gap, u[k] - u[k - 1]);
    EXPECT_LT(gap, 2.62 / 16);
    // The weights are the Monte Carlo estimator's: (470 nm / N) / ∫ȳ each.
    for (int k = 0; k < 8; ++k)
        EXPECT_FLOAT_EQ(pass.weight[k], float(470.0 / 8 / cie_1931_observer().y_integral));
    // Another seed moves every hero.
    const SpectralColors other = make_spectral_colors(scene_from_json(card(R"({"stratified": 8, "seed": 6})", 1)));
    EXPECT_NE(hero_offset(other.seed, 0, 0), hero_offset(colors.seed, 0, 0));
}

// The row tables that stratified samples read give each spectrum's value at
// the sample's wavelengths as the spectral mode defines it: eval_spectrum at
// the whole nanometres, linear in between (computed here in double), to
// float rounding and the wavelength's own rounding. (Where a spectrum's data
// ends, as F11's at 780 nm, that is a ramp over a nanometre, not a step.)
TEST(SpectralSampling, RowTablesGiveTheSpectraAtTheSamplesWavelengths) {
    const Scene scene = scene_from_json(card(R"({"stratified": 8, "seed": 3})", 1));
    const SpectralColors colors = make_spectral_colors(scene);
    ASSERT_EQ(colors.rows, 470);
    ASSERT_EQ(scene.materials[0].name, "m");
    const SpectralScene& ss = *scene.spectral;
    std::uint32_t pixel[packet_width], sample[packet_width];
    for (int i = 0; i < packet_width; ++i) pixel[i] = sample[i] = std::uint32_t(i);
    struct Case {
        const char* what;
        const float* table;
        std::function<double(double)> truth;
    };
    const std::vector<Case> cases = {
        {"F11", colors.row_table(colors.row_tables, std::size_t(colors.light0)),
         [&](double l) { return eval_spectrum(ss.lights[0], l); }},
        {"TCS 9", colors.row_table(colors.row_materials, 0 * 3 + std::size_t(MaterialTerm::diffuse)),
         [&](double l) { return eval_spectrum(ss.materials[0].diffuse, l); }},
        {"ybar", colors.row_table(colors.row_cmf, 1), [](double l) { return eval_cmf(l).y; }}};
    for (std::uint32_t s = 0; s < 64; ++s) {
        for (int i = 0; i < packet_width; ++i) sample[i] = s;
        LaneWavelengths<8> w;
        set_lane_wavelengths(w, colors, colors.passes[0], pixel, sample);
        for (const Case& c : cases) {
            // The bound: the wavelength is good to 1e-4 nm (float over the
            // range), times the steepest slope between whole nanometres,
            // plus 4 float roundings of the value.
            double slope = 0, top = 0;
            for (int nm = 360; nm < 830; ++nm) {
                slope = std::max(slope, std::abs(c.truth(nm + 1) - c.truth(nm)));
                top = std::max(top, std::abs(c.truth(nm)));
            }
            const double bound = 1e-4 * slope + 4 * 0x1p-24 * top;
            const auto linear = [&](double l) {
                const double nm = std::min(std::floor(l), lambda_max - 1), t = l - nm;
                return c.truth(nm) + t * (c.truth(nm + 1) - c.truth(nm));
            };
            for (int i = 0; i < packet_width; ++i) {
                float v[8];
                row_values(w, c.table, i, v);
                for (int k = 0; k < 8; ++k)
                    ASSERT_NEAR(v[k], linear(lambda_of(colors, w, k, i)), bound) << c.what << " sample " << s << " lane " << i << " k " << k;
            }
        }
    }
}

// The memory estimate's share of the spectral tables is what they hold.
TEST(SpectralSampling, TableBytesAreWhatTheTablesHold) {
    for (const char* mode : {R"({"stratified": 4})", R"({"stratified": 16})", R"({"bins": 5})"}) {
        const Scene scene = scene_from_json(card(mode, 1));
        const SpectralColors c = make_spectral_colors(scene);
        std::size_t bytes = (c.material_quads.size() + c.cmf.size()) * sizeof(SpectralColors::Quad) +
                            (c.tables.size() + c.row_materials.size() + c.row_tables.size() + c.row_cmf.size()) * sizeof(float);
        for (const SpectralPass& p : c.passes) bytes += (p.values.size() + p.materials.size()) * sizeof(float);
        EXPECT_EQ(spectral_colors_bytes(scene), bytes) << mode;
    }
}

// The bins in groups of 16 wavelengths, each group with every table at its
// wavelengths: the values the interpolating path gives there, exactly.
TEST(SpectralSampling, BinsTakePassesOfSixteenWithTrapezoidWeights) {
    for (int step : {5, 10}) {
        const SpectralColors c = make_spectral_colors(scene_from_json(card(R"({"bins": )" + std::to_string(step) + "}", 1)));
        WavelengthSampling s;
        s.step = step;
        const int passes = spectral_pass_count(s);
        EXPECT_EQ(passes, step == 5 ? 6 : 3);  // 95 and 48 wavelengths
        ASSERT_EQ(int(c.passes.size()), passes);
        double y = 0;
        std::vector<double> lambda;
        for (const SpectralPass& p : c.passes) {
            EXPECT_TRUE(p.fixed);
            for (int k = 0; k < 16; ++k) {
                y += double(p.weight[k]) * eval_cmf(p.lambda[k]).y;
                if (p.weight[k] > 0) lambda.push_back(p.lambda[k]);
                // The light's table (table 0) at the bin, as a stratified
                // lane at the same wavelength would interpolate it.
                const int cell = int(p.lambda[k] - lambda_min);
                EXPECT_EQ(p.values[std::size_t(k)], c.table(c.light0)[cell]);
            }
        }
        EXPECT_NEAR(y, 1.0, 1e-6);  // the flat spectrum of 1 has Y = 1 (float weights)
        ASSERT_FALSE(lambda.empty());
        EXPECT_EQ(lambda.front(), 360.0);
        EXPECT_EQ(lambda.back(), 830.0);
        for (std::size_t k = 1; k < lambda.size(); ++k) EXPECT_EQ(lambda[k] - lambda[k - 1], step);
    }
}

// One pass: the rays of one frame, whatever the wavelength count, and the
// geometric AOVs and the light layers from that pass.
TEST(SpectralSampling, OnePassWithItsAovsAndTheSameBitsAtAnyThreadCount) {
    for (int count : {4, 8, 16}) {
        SCOPED_TRACE(count);
        const Scene scene =
            scene_from_json(card(R"({"stratified": )" + std::to_string(count) + "}", 4, 16, R"(["depth", "lights"])"));
        RenderStats stats;
        const SpectralFilm a = render_spectral_scene(scene, &stats);
        EXPECT_EQ(stats.primary_rays, 16u * 16 * 4);
        SpectralFilm one;
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
            one = render_spectral_scene(scene);
        }
        EXPECT_EQ(one.rgb.color, a.rgb.color);
        // The card fills the view at distance 5.
        ASSERT_EQ(a.rgb.depth.size(), a.rgb.color.size());
        for (float d : a.rgb.depth) EXPECT_NEAR(d, 5.f, 1e-5f);
        // The only light's layer is the image (both converted from XYZ alike).
        ASSERT_EQ(a.rgb.lights.size(), 1u);
        for (std::size_t i = 0; i < a.rgb.color.size(); ++i) {
            const Color d = a.rgb.color[i] - a.rgb.lights[0][i];
            EXPECT_LT(std::max({std::abs(d.r), std::abs(d.g), std::abs(d.b)}), 1e-5f) << i;
        }
    }
}

// Unbiased: the pixels are independent estimates (each pixel's heroes are a
// hash of the pixel), so the image mean lies within 4 standard errors of the
// bins (computed from the pixels; a false failure has probability < 1e-4
// for a normal mean) plus the bins' own quadrature error, 1e-3 of Y. The
// pixels must differ (F11's lines make each hero's estimate its own).
TEST(SpectralSampling, ImageMeanConvergesToTheBins) {
    const glm::dvec3 bins = render_spectral_scene(scene_from_json(card(R"({"bins": 5})", 1, 4))).xyz[0];
    for (int count : {4, 8, 16}) {
        SCOPED_TRACE(count);
        const SpectralFilm f = render_spectral_scene(scene_from_json(card(R"({"stratified": )" + std::to_string(count) + "}", 1, 32)));
        glm::dvec3 sum(0), sum2(0);
        for (const glm::dvec3& x : f.xyz) {
            sum += x;
            sum2 += x * x;
        }
        const double n = double(f.xyz.size());
        const glm::dvec3 mean = sum / n, var = (sum2 - n * mean * mean) / (n - 1);
        for (int k = 0; k < 3; ++k) {
            const double se = std::sqrt(std::max(0.0, var[k]) / n);
            EXPECT_GT(se, 1e-6 * bins.y) << "component " << k << ": the pixels do not differ";
            EXPECT_LT(std::abs(mean[k] - bins[k]), 4 * se + 1e-3 * bins.y) << "component " << k;
        }
    }
}

TEST(SpectralSampling, BadInputNamesTheKeyAndTheCounts) {
    const std::string e = input_error_of([] { scene_from_json(card(R"({"stratified": 12})", 1)); });
    EXPECT_NE(e.find("color.wavelengths.stratified"), std::string::npos) << e;
    EXPECT_NE(e.find("4, 8 or 16"), std::string::npos) << e;
    EXPECT_NE(input_error_of([] { scene_from_json(card(R"({"stratified": 8, "per": "frame"})", 1)); })
                  .find("color.wavelengths.per"),
              std::string::npos);
    EXPECT_NE(input_error_of([] { scene_from_json(card(R"({"stratified": 8, "sets": 2})", 1)); })
                  .find("color.wavelengths.sets"),
              std::string::npos);
}

}  // namespace
}  // namespace glanz
