// The adaptive analytic estimator (AreaLight::adaptive, area_estimators.h):
// where its pilot agrees it is exact and cheap, elsewhere it is the fixed
// budget's estimate to the bit; its bias is confined to points whose pilot
// misses a partial shadow, and the unbiased variant has the fixed budget's
// expectation.
//
// Statistical checks are paired: the adaptive and the fixed estimate of one
// seed are computed together and the mean of their difference is judged
// against 4 standard errors of that difference (two-sided, a correct
// estimator fails with probability about 6e-5; the seeds are fixed, so the
// outcome is deterministic).
#include "lighting/area_estimators.h"

#include "lighting/emitter_shapes.h"
#include "lighting/shade_lanes.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace glanz;
using namespace glanz::test;
using glm::dvec3;

namespace {

// A 2 × 2 light at z = 2 facing down, the same as area_light_test's.
AreaLight light_with(AreaAdaptive adaptive, int samples) {
    AreaLightParams p;
    p.emission = Color(2.f, 1.5f, 1.f);
    p.by_intensity = false;
    p.samples = samples;
    p.sampling = AreaSampling::analytic;
    p.adaptive = adaptive;
    return make_quad_light({-1, -1, 2}, {0, 2, 0}, {2, 0, 0}, p);
}

Material both_material() {
    Material m;
    m.diffuse = Color(0.5f, 0.4f, 0.3f);
    m.specular = Color(0.5f, 0.6f, 0.7f);
    m.shininess = 12.f;
    return m;
}

ShadePoint point_at(const Material& m, vec3 p) {
    ShadePoint sp;
    sp.p = sp.p_shadow = p;
    sp.p_error = vec3(0.f);
    sp.ng = sp.n = vec3(0, 0, 1);
    sp.e = glm::normalize(vec3(-0.4f, 0.1f, 1.f));
    sp.lifted = false;
    sp.material = &m;
    return sp;
}

// Occluders only, the eye at the origin so that coordinates are the file's.
Scene occluders(const std::string& objects) {
    return scene_from_json(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, -1]}, "objects": [)" + objects + "]}");
}

double sum(const Color& c) { return double(c.r) + c.g + c.b; }

}  // namespace

TEST(AreaAdaptive, AgreeingPilotIsFinalAndEverythingElseIsTheFixedBudget) {
    // The box of area_light_test's ShadowedEstimatorsWithARealAccel: a lit,
    // a penumbra and an umbra point.
    const Scene scene = occluders(R"({"shape": "box", "min": [0.2, -0.4, 0.8], "max": [1.4, 0.9, 1.2]})");
    const Accel accel(scene);
    const Material m = both_material();
    const AreaLight fixed = light_with(AreaAdaptive::off, 64), adaptive = light_with(AreaAdaptive::pilot, 64);
    ASSERT_EQ(adaptive.pilot, default_area_pilot);
    struct Place {
        const char* name;
        vec3 p;
    };
    for (const Place& place : {Place{"lit", {-1.5f, 0.f, 0.f}}, Place{"penumbra", {0.f, 0.f, 0.f}},
                               Place{"umbra", {0.8f, 0.25f, 0.6f}}}) {
        const ShadePoint sp = point_at(m, place.p);
        const AreaResult unshadowed = eval_area_light(fixed, sp, 1, nullptr);
        int stopped = 0;
        for (std::uint32_t seed = 0; seed < 300; ++seed) {
            const AreaResult f = eval_area_light(fixed, sp, make_area_seed(seed, 0, 0), &accel);
            const AreaResult a = eval_area_light(adaptive, sp, make_area_seed(seed, 0, 0), &accel);
            ASSERT_EQ(f.shadow_rays, 64u) << place.name;
            if (a.shadow_rays == 64u + area_probes) {
                // Went on: the fixed budget's estimate, bit for bit.
                EXPECT_EQ(a.color, f.color) << place.name << " seed " << seed;
                continue;
            }
            // Stopped after the pilot and the probes, fully lit (the exact
            // integral) or dark.
            ASSERT_EQ(a.shadow_rays, std::uint64_t(default_area_pilot + area_probes)) << place.name;
            ++stopped;
            EXPECT_TRUE(a.color == unshadowed.color || a.color == Color(0.f)) << place.name << " seed " << seed;
        }
        // The lit and the umbra point always stop (and then equal the fixed
        // estimate, which is exact there too); the penumbra (20–80 % lit,
        // checked in area_light_test) never: its shadow covers whole
        // elementary intervals of the pilot's net.
        if (std::string(place.name) == "penumbra")
            EXPECT_EQ(stopped, 0);
        else
            EXPECT_EQ(stopped, 300) << place.name;
    }
}

TEST(AreaAdaptive, ProbesSeeAShadowAlongTheLightsEdge) {
    // A slab's shadow over a strip along one whole edge of the light, 9 %
    // of its width: the 4 pilot points miss it for many seeds, but it covers
    // a quarter of the outline, where 2 of the 8 probes always fall.
    const Scene scene = occluders(R"({"shape": "box", "min": [-2, 0.42, 1.0], "max": [2, 2, 1.02]})");
    const Accel accel(scene);
    const Material m = both_material();
    const ShadePoint sp = point_at(m, vec3(0.f));
    const AreaLight fixed = light_with(AreaAdaptive::off, 64), adaptive = light_with(AreaAdaptive::pilot, 64);
    const double lit = sum(eval_area_light(fixed, sp, 1, nullptr).color);
    double mean_fixed = 0;
    for (std::uint32_t seed = 0; seed < 500; ++seed) {
        const AreaResult f = eval_area_light(fixed, sp, make_area_seed(seed, 1, 0), &accel);
        const AreaResult a = eval_area_light(adaptive, sp, make_area_seed(seed, 1, 0), &accel);
        ASSERT_EQ(a.shadow_rays, 64u + area_probes) << "seed " << seed;
        EXPECT_EQ(a.color, f.color) << "seed " << seed;
        mean_fixed += sum(f.color) / 500;
    }
    // The shadow is a sliver: 3–15 % of the light's value.
    EXPECT_GT(mean_fixed, 0.85 * lit);
    EXPECT_LT(mean_fixed, 0.97 * lit);
}

TEST(AreaAdaptive, BiasOnlyWhereThePilotMissesAShadowAndTheUnbiasedVariantHasNone) {
    // A thin bar under the light shades a strip of it: about 6 % of the
    // light's solid angle as seen from the origin, so that the 8 pilot
    // samples often all see the light.
    const Scene scene = occluders(R"({"shape": "box", "min": [-2, 0.3, 1.0], "max": [2, 0.36, 1.02]})");
    const Accel accel(scene);
    const Material m = both_material();
    const ShadePoint sp = point_at(m, vec3(0.f));
    const AreaLight fixed = light_with(AreaAdaptive::off, 64), biased = light_with(AreaAdaptive::pilot, 64),
                    unbiased = light_with(AreaAdaptive::unbiased, 64);
    const double lit = sum(eval_area_light(fixed, sp, 1, nullptr).color);
    const int seeds = 40000;
    double d_biased = 0, d2_biased = 0, d_unbiased = 0, d2_unbiased = 0, mean_fixed = 0;
    int stopped = 0;
    std::uint64_t rays_fixed = 0, rays_unbiased = 0;
    for (int s = 0; s < seeds; ++s) {
        const std::uint32_t seed = make_area_seed(std::uint32_t(s), 7, 0);
        const AreaResult f = eval_area_light(fixed, sp, seed, &accel);
        const AreaResult b = eval_area_light(biased, sp, seed, &accel);
        const AreaResult u = eval_area_light(unbiased, sp, seed, &accel);
        const double db = sum(b.color) - sum(f.color), du = sum(u.color) - sum(f.color);
        d_biased += db;
        d2_biased += db * db;
        d_unbiased += du;
        d2_unbiased += du * du;
        mean_fixed += sum(f.color);
        stopped += b.shadow_rays < f.shadow_rays;
        rays_fixed += f.shadow_rays;
        rays_unbiased += u.shadow_rays;
    }
    mean_fixed /= seeds;
    const double stop_rate = double(stopped) / seeds;
    auto standard_error = [&](double d, double d2) {
        const double mean = d / seeds;
        return std::sqrt(std::max(0.0, d2 / seeds - mean * mean) / (seeds - 1));
    };
    // The shadow is partial and the pilot misses it often.
    ASSERT_GT(mean_fixed, 0.85 * lit);
    ASSERT_LT(mean_fixed, 0.97 * lit);
    ASSERT_GT(stop_rate, 0.2);
    // The stated bound: a stopped point is off by at most the whole term, so
    // |bias| ≤ P(stop) · T, here with T the unshadowed value and the lit
    // fraction: it is (1 − ratio) · T at each stop.
    const double bias = d_biased / seeds;
    EXPECT_LE(std::abs(bias), stop_rate * (lit - mean_fixed) * 1.5 + 4 * standard_error(d_biased, d2_biased));
    // This point has a real bias (so the paired check below can see one) ...
    EXPECT_GT(bias, 4 * standard_error(d_biased, d2_biased));
    // ... which the unbiased variant removes, at a fraction of the rays.
    EXPECT_NEAR(d_unbiased / seeds, 0.0, 4 * standard_error(d_unbiased, d2_unbiased))
        << "biased variant's difference " << bias;
    EXPECT_LT(double(rays_unbiased), 0.9 * double(rays_fixed));
}

TEST(AreaAdaptive, ScenesChooseItForAnalyticLightsOnly) {
    auto light = [](const std::string& fields) {
        return R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, "objects": [],
                   "lights": [{"type": "quad", "corner": [0, 0, 2], "edge1": [1, 0, 0], "edge2": [0, 1, 0],
                               "intensity": 1)" + fields + "}]}";
    };
    auto area = [](const Scene& s) { return std::get<AreaLight>(s.lights.at(0)); };
    auto error_of = [&](const std::string& fields) { return input_error_of([&] { scene_from_json(light(fields)); }); };
    EXPECT_EQ(area(scene_from_json(light(""))).adaptive, AreaAdaptive::pilot);
    EXPECT_EQ(area(scene_from_json(light(R"(, "adaptive": "unbiased", "pilot": 4)"))).adaptive, AreaAdaptive::unbiased);
    EXPECT_EQ(area(scene_from_json(light(R"(, "adaptive": "unbiased", "pilot": 4)"))).pilot, 4);
    EXPECT_EQ(area(scene_from_json(light(R"(, "adaptive": false)"))).adaptive, AreaAdaptive::off);
    EXPECT_EQ(area(scene_from_json(light(R"(, "sampling": "sobol")"))).adaptive, AreaAdaptive::off);
    const std::string not_analytic = error_of(R"(, "sampling": "sobol", "adaptive": true)");
    EXPECT_NE(not_analytic.find("test.json"), std::string::npos) << not_analytic;
    EXPECT_NE(not_analytic.find("lights[0].adaptive"), std::string::npos) << not_analytic;
    EXPECT_NE(not_analytic.find("needs \"sampling\": \"analytic\""), std::string::npos) << not_analytic;
    const std::string bad_value = error_of(R"(, "adaptive": "yes")");
    EXPECT_NE(bad_value.find("lights[0].adaptive"), std::string::npos) << bad_value;
    EXPECT_NE(bad_value.find("must be true, false or \"unbiased\""), std::string::npos) << bad_value;
    EXPECT_NE(error_of(R"(, "pilot": 0)").find("lights[0].pilot"), std::string::npos);
}

TEST(AreaAdaptive, AreaMapIsChosenByTheSpreadOfCosOverDistanceSquared) {
    // Under the centre of a unit square at height h: d_near = h, d_far =
    // sqrt(h² + 1/2), so the spread (d_far/d_near)³ is 3 at
    // h² = 1 / (2 (3^(2/3) − 1)).
    const QuadEmitter square{{-0.5, -0.5, 0.0}, {1, 0, 0}, {0, 1, 0}};
    const double h = std::sqrt(1.0 / (2.0 * (std::cbrt(9.0) - 1.0)));
    EXPECT_TRUE(nearly_uniform_by_area(square, {0, 0, -h * 1.001}, 3.0));
    EXPECT_FALSE(nearly_uniform_by_area(square, {0, 0, -h * 0.999}, 3.0));
    // Off to the side, the nearest point is on the edge: p = (2, 0, −1)
    // has d_near = sqrt(1.5² + 1), d_far = sqrt(2.5² + 0.5² + 1).
    const double spread = std::pow((2.5 * 2.5 + 0.25 + 1) / (1.5 * 1.5 + 1), 1.5);
    EXPECT_TRUE(nearly_uniform_by_area(square, {2, 0, -1}, spread * 1.001));
    EXPECT_FALSE(nearly_uniform_by_area(square, {2, 0, -1}, spread * 0.999));
    // A sheared parallelogram keeps its map, and so does a point on the light.
    EXPECT_FALSE(nearly_uniform_by_area(QuadEmitter{{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}}, {0, 0, -10}, 3.0));
    EXPECT_FALSE(nearly_uniform_by_area(square, {0.1, 0.2, 0.0}, 3.0));
}

TEST(AreaAdaptive, BudgetNoLargerThanPilotAndProbesIsTheFixedPath) {
    // At N ≤ pilot + probes stopping early cannot save a ray: the adaptive
    // light is the fixed one, rays and bits, at every kind of point; one
    // sample more and the lit point stops after the pilot and the probes.
    const Scene scene = occluders(R"({"shape": "box", "min": [0.2, -0.4, 0.8], "max": [1.4, 0.9, 1.2]})");
    const Accel accel(scene);
    const Material m = both_material();
    const int most = default_area_pilot + area_probes;
    for (int n : {1, 4, 5, 8, most}) {
        const AreaLight fixed = light_with(AreaAdaptive::off, n);
        for (AreaAdaptive kind : {AreaAdaptive::pilot, AreaAdaptive::unbiased}) {
            const AreaLight adaptive = light_with(kind, n);
            for (vec3 p : {vec3(-1.5f, 0.f, 0.f), vec3(0.f), vec3(0.8f, 0.25f, 0.6f)}) {
                const ShadePoint sp = point_at(m, p);
                for (std::uint32_t seed = 0; seed < 20; ++seed) {
                    const AreaResult f = eval_area_light(fixed, sp, make_area_seed(seed, 2, 0), &accel);
                    const AreaResult a = eval_area_light(adaptive, sp, make_area_seed(seed, 2, 0), &accel);
                    ASSERT_EQ(a.shadow_rays, std::uint64_t(n)) << "N " << n;
                    ASSERT_EQ(f.shadow_rays, std::uint64_t(n)) << "N " << n;
                    EXPECT_EQ(a.color, f.color) << "N " << n << " seed " << seed;
                }
            }
        }
    }
    const AreaResult lit = eval_area_light(light_with(AreaAdaptive::pilot, most + 1), point_at(m, {-1.5f, 0.f, 0.f}),
                                           make_area_seed(0, 2, 0), &accel);
    EXPECT_EQ(lit.shadow_rays, std::uint64_t(most));
}

TEST(AreaAdaptive, RatioByAreaConvergesWhereItsWeightsSpreadWidely) {
    // Under the centre of the 2 × 2 light, at heights where the weights of
    // samples by area spread by 10 and by 100 over it: the first point takes
    // its ratio's samples by area, the second by solid angle. A slab just
    // under the light hides from each the part of the light beyond
    // x = 0.3, so the truth is the unshadowed integral of the rest, itself
    // a quad light of the same radiance.
    const QuadEmitter square{{-1, -1, 2}, {0, 2, 0}, {2, 0, 0}};
    Material m;
    m.diffuse = Color(0.6f, 0.5f, 0.4f);
    for (double spread : {10.0, 100.0}) {
        // (d_far / d_near)³ with d_near = h, d_far = sqrt(h² + 2).
        const double h = std::sqrt(2.0 / (std::cbrt(spread * spread) - 1.0));
        const float z = float(2.0 - h);
        ASSERT_TRUE(nearly_uniform_by_area(square, {0, 0, z}, spread * 1.01)) << spread;
        ASSERT_FALSE(nearly_uniform_by_area(square, {0, 0, z}, spread * 0.99)) << spread;
        // A ray to the light's x = 0.3 leaves the slab's top at x_top.
        const double top = 1.95, x_top = 0.3 * (top - z) / (2.0 - z);
        const Scene scene = occluders(R"({"shape": "box", "min": [)" + std::to_string(x_top) + R"(, -3, 1.94], "max": [3, 3, )" +
                                      std::to_string(top) + "]}");
        const Accel accel(scene);
        AreaLightParams p;
        p.emission = Color(2.f, 1.5f, 1.f);
        p.by_intensity = false;
        const double truth = sum(eval_area_light(make_quad_light({-1, -1, 2}, {0, 2, 0}, {1.3, 0, 0}, p),
                                                 point_at(m, vec3(0.f, 0.f, z)), 1, nullptr).color);
        const AreaLight light = light_with(AreaAdaptive::off, 256);
        const double lit = sum(eval_area_light(light, point_at(m, vec3(0.f, 0.f, z)), 1, nullptr).color);
        ASSERT_GT(truth, 0.5 * lit);
        ASSERT_LT(truth, 0.9 * lit);
        double mean = 0, worst = 0;
        const int seeds = 64;
        for (int s = 0; s < seeds; ++s) {
            const double e = sum(eval_area_light(light, point_at(m, vec3(0.f, 0.f, z)),
                                                 make_area_seed(std::uint32_t(s), 3, 0), &accel).color);
            mean += e / seeds;
            worst = std::max(worst, std::abs(e / truth - 1.0));
        }
        // Measured: the mean within 0.12 % of the truth (the ratio's
        // O(1/N) bias and the seeds' noise), every seed within 1.8 %.
        EXPECT_NEAR(mean / truth, 1.0, 0.005) << spread;
        EXPECT_LT(worst, 0.04) << spread;
    }
}
