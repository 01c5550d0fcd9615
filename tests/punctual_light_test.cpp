// KHR_lights_punctual's smooth spot cone and range window against their
// closed forms: the recommended formulas of the extension, written here in
// double, directly (sample_light) and through a render (the lane loops).
#include "test_util.h"

#include "lighting/light_sample.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace glanz;
using namespace glanz::test;
using glm::dvec3;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The extension's spot cone: t = clamp((cos α − cos θo) / max(0.001, cos θi − cos θo), 0, 1), squared.
double cone(double cos_alpha, double inner, double outer) {
    const double t = std::clamp((cos_alpha - std::cos(outer)) / std::max(0.001, std::cos(inner) - std::cos(outer)), 0.0, 1.0);
    return t * t;
}

// The extension's range window: max(min(1 − (d/r)⁴, 1), 0).
double window(double d, double r) { return std::max(std::min(1 - std::pow(d / r, 4), 1.0), 0.0); }

}  // namespace

TEST(PunctualLight, SpotConeMatchesTheClosedForm) {
    const double inner = 20 * kPi / 180, outer = 40 * kPi / 180;
    SpotLight sl;
    sl.position = vec3(0.f);
    sl.direction = vec3(0, -1, 0);
    sl.cutoff_versine = float(1 - std::cos(outer));
    sl.smooth_cone = true;
    sl.cos_inner = float(std::cos(inner));
    sl.intensity = Color(7.f);
    int inside = 0, ramp = 0, outside = 0;
    for (double deg = 0; deg <= 60; deg += 0.25) {
        const double a = deg * kPi / 180, d = 2.5;
        const vec3 p(float(d * std::sin(a)), float(-d * std::cos(a)), 0.f);
        LightSample ls;
        const bool lit = sample_light(sl, p, ls);
        const double dd = glm::length(dvec3(p)), cos_alpha = -p.y / dd;  // the angle the float point really has
        const double want = 7 * cone(cos_alpha, inner, outer) / (dd * dd);
        if (deg <= 19.75) {
            // Inside the inner cone the factor is exactly 1: only the 1/d² rounding.
            EXPECT_NEAR(ls.intensity.r, 7 / (dd * dd), 1e-6 * want) << deg;  // 1/d²: a few roundings
            ++inside;
        } else if (deg >= 40.25) {
            EXPECT_FALSE(lit) << deg;
            ++outside;
        } else {
            // t's numerator cos α − cos θo loses to cancellation: each cosine
            // is within 1 ulp (6e-8) of its value, so t is off by at most
            // about 4·6e-8 / (cos θi − cos θo) = 1.3e-6 and t² by 2.6e-6; with
            // the 1/d² factor (d = 2.5) that is 3e-6 of I/d² = 3.4e-6.
            EXPECT_NEAR(lit ? ls.intensity.r : 0.0, want, 3.4e-6) << deg;
            ++ramp;
        }
    }
    EXPECT_GT(inside, 70);
    EXPECT_GT(ramp, 70);
    EXPECT_GT(outside, 70);
}

TEST(PunctualLight, RangeWindowMatchesTheClosedFormAndEndsAtTheRange) {
    const float range = 6.f;
    PointLight pl;
    pl.range = range;
    pl.intensity = Color(5.f);
    SpotLight sl;  // the same window on a spot, inside its cone
    sl.direction = vec3(1, 0, 0);
    sl.range = range;
    sl.intensity = Color(5.f);
    for (double d = 0.05; d < 8; d += 0.05) {
        const vec3 p(float(d), 0.f, 0.f);
        const double want = 5 * window(double(p.x), range) / (double(p.x) * p.x);
        for (int k = 0; k < 2; ++k) {
            LightSample ls;
            const bool lit = k == 0 ? sample_light(pl, p, ls) : sample_light(sl, p, ls);
            if (p.x >= range) {
                EXPECT_EQ(ls.intensity.r, 0.f) << d;
                if (k == 1) {
                    EXPECT_FALSE(lit);
                }
                continue;
            }
            // (d/r)⁴ in float: 4 roundings of a value ≤ 1 and the product d·(1/r),
            // so 1 − x⁴ is off by at most about 6·6e-8 absolutely; near the range
            // that is relative to a small window, hence the absolute part.
            EXPECT_NEAR(ls.intensity.r, want, 1e-6 * want + 6 * 6e-8 * 5 / (d * d)) << d << " " << k;
        }
    }
}

namespace {

// A floor in y = 0 seen straight down by an orthographic camera, so that
// pixel (x, y) sees the floor point (x + 0.5 − 32, 0, y + 0.5 − 32)/8.
const char* floor_scene = R"({
  "camera": {"type": "orthographic", "eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "height": 8},
  "image": {"width": 64, "height": 64},
  "materials": {"floor": {"diffuse": 0.5}},
  "objects": [{"shape": "quad", "corner": [-10, 0, 10], "edge1": [20, 0, 0], "edge2": [0, 0, -20], "material": "floor"}],
  "lights": [LIGHT]
})";

Film render_floor(const std::string& light, Scene& scene) {
    std::string text = floor_scene;
    text.replace(text.find("LIGHT"), 5, light);
    scene = scene_from_json(text);
    return render_scene(scene);
}

dvec3 floor_point(int x, int y) { return {(x + 0.5 - 32) / 8, 0, (y + 0.5 - 32) / 8}; }

}  // namespace

// The same through the render loop, whose point lights run a lane loop of their own.
TEST(PunctualLight, RenderedRangeAndConeMatchTheClosedForms) {
    const dvec3 L(0.3, 1.5, -0.2);
    Scene scene;
    const Film point = render_floor(R"({"type": "point", "position": [0.3, 1.5, -0.2], "intensity": 4, "range": 3})", scene);
    int zero = 0, lit = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const dvec3 v = L - floor_point(x, y);
            const double d = glm::length(v);
            const double want = 0.5 * 4 * (v.y / d) * window(d, 3) / (d * d);
            const float got = point.color[point.index(x, y)].r;
            if (d >= 3 * (1 + 1e-6)) {
                EXPECT_EQ(got, 0.f) << x << "," << y;
                ++zero;
            } else {
                // As above (6 roundings in 1 − x⁴, 3.6e-7), and the float hit point:
                // within an ulp of 4 (4.8e-7) of the pixel's floor point, so d is
                // off by 1.6e-7 relatively near d = 3 and x⁴ by 4 times that,
                // 6.4e-7: 1.5e-6 of rd·I/d² bounds both with room (measured 9.4e-7).
                EXPECT_NEAR(got, want, 1e-5 * want + 1.5e-6 * 0.5 * 4 / (d * d)) << x << "," << y;
                ++lit;
            }
        }
    EXPECT_GT(zero, 100);
    EXPECT_GT(lit, 1000);

    const Film spot = render_floor(R"({"type": "spot", "position": [0.3, 1.5, -0.2], "direction": [0, -1, 0],
        "cutoff": 50, "inner": 25, "intensity": 4})", scene);
    const double inner = 25 * kPi / 180, outer = 50 * kPi / 180;
    int ramp = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const dvec3 v = L - floor_point(x, y);
            const double d = glm::length(v), c = v.y / d;
            const double want = 0.5 * 4 * c * cone(c, inner, outer) / (d * d);
            // The cone's cancellation bound of the first test, scaled: 4 ulps
            // of the cosines over cos θi − cos θo = 0.26, times 2t ≤ 2.
            EXPECT_NEAR(spot.color[spot.index(x, y)].r, want, 1e-5 * want + 2 * 4 * 6e-8 / 0.26 * 0.5 * 4 / (d * d))
                << x << "," << y;
            ramp += c < std::cos(inner) && c > std::cos(outer);
        }
    EXPECT_GT(ramp, 500);
}

TEST(PunctualLight, SceneKeysAreChecked) {
    auto err = [](const std::string& light) {
        return input_error_of([&] { (void)scene_from_json(R"({"lights": [)" + light + "]}"); });
    };
    EXPECT_NE(err(R"({"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "cutoff": 30, "inner": 30})")
                  .find("lights[0].inner: must be below the cutoff"),
              std::string::npos);
    EXPECT_NE(err(R"({"type": "point", "position": [0, 1, 0], "range": 0})").find("lights[0].range"), std::string::npos);
    EXPECT_NE(err(R"({"type": "directional", "direction": [0, -1, 0], "range": 2})").find("lights[0].range: unknown key"),
              std::string::npos);
}
