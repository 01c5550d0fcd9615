// Area lights in whole scenes: how the loader rejects bad ones, what the
// camera sees of an emitter, the per-light AOV layers, determinism across
// renders and thread counts, and the point-light limit in a rendered image.
// The estimators themselves are tested in area_light_test.cpp.
#include "test_util.h"

#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <string>

using namespace glanz;
using namespace glanz::test;

namespace {

template <class Layer>
bool same_bits(const Layer& a, const Layer& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Color)) == 0;
}

float channel(const Color& c, int k) { return k == 0 ? c.r : (k == 1 ? c.g : c.b); }

// A 1 × 1 … 2 × 2 quad emitter at z = 0 in front of a camera on the +z axis;
// `light` is the light's JSON object without its braces. The emitter covers
// the middle of the 32 × 32 image; the corners see the background 0.25.
std::string emitter_scene(const std::string& light) {
    return R"({
      "camera": { "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 30 },
      "image": { "width": 32, "height": 32, "spp": 1, "background": 0.25 },
      "lights": [ { "type": "ambient", "intensity": 0.5 }, { )" + light + R"( } ]
    })";
}

// The pixels of a centred 8 × 8 block, all on the emitter.
template <class F>
void for_centre(const Film& f, F&& check) {
    for (int y = 12; y < 20; ++y)
        for (int x = 12; x < 20; ++x) check(f.color[f.index(x, y)], x, y);
}

void expect_color(const Color& got, const Color& want, int x, int y) {
    EXPECT_EQ(got.r, want.r) << "pixel " << x << ", " << y;
    EXPECT_EQ(got.g, want.g) << "pixel " << x << ", " << y;
    EXPECT_EQ(got.b, want.b) << "pixel " << x << ", " << y;
}

// A floor, an exact sphere and a box lit by an ambient, a point and a quad
// light above the frame (the camera does not see the emitter).
const char* three_lights_scene = R"({
  "camera": { "eye": [0, 2.5, 4], "target": [0, 0.3, 0], "up": [0, 1, 0], "fovy": 40 },
  "image": { "width": 48, "height": 32, "spp": 4 },
  "output": { "aovs": ["lights"] },
  "materials": {
    "floor": { "diffuse": 0.7 },
    "ball": { "diffuse": [0.7, 0.3, 0.2], "specular": 0.5, "shininess": 20 }
  },
  "objects": [
    { "shape": "quad", "corner": [-4, 0, 4], "edge1": [8, 0, 0], "edge2": [0, 0, -8], "material": "floor" },
    { "shape": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "exact": true, "material": "ball" },
    { "shape": "box", "min": [0.8, 0, -0.5], "max": [1.3, 0.5, 0], "material": "ball" }
  ],
  "lights": [
    { "type": "ambient", "intensity": 0.05 },
    { "type": "point", "position": [2, 3, 2], "intensity": 6 },
    { "type": "quad", "corner": [-1, 3, -1], "edge1": [1.5, 0, 0], "edge2": [0, 0, 1.5],
      "intensity": 8, "samples": 9, "sampling": "stratified" }
  ]
})";

Scene three_lights(const std::string& sampling) {
    Scene s = scene_from_json(three_lights_scene);
    std::get<AreaLight>(s.lights[2]).sampling =
        sampling == "uniform" ? AreaSampling::uniform
        : sampling == "stratified" ? AreaSampling::stratified
        : sampling == "solid-angle" ? AreaSampling::solid_angle
        : sampling == "sobol" ? AreaSampling::sobol
                              : AreaSampling::analytic;
    return s;
}

}  // namespace

TEST(AreaScene, ZeroAreaQuadIsRejectedWithItsJsonPath) {
    TempDir dir;
    const fs::path scene = dir / "flat.json";
    write_text(scene, R"({
      "objects": [ { "shape": "quad", "corner": [-1, 0, 1], "edge1": [2, 0, 0], "edge2": [0, 0, -2] } ],
      "lights": [ { "type": "ambient", "intensity": 0.1 },
                  { "type": "quad", "corner": [0, 2, 0], "edge1": [1, 0, 0], "edge2": [2, 0, 0], "intensity": 5 } ]
    })");
    const CliResult r = run_glanz("render " + quoted(scene) + " -o " + quoted(dir / "out.exr") + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("flat.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("lights[1]"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("area"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.exr"));
}

TEST(AreaScene, ExactlyOneOfIntensityAndRadiance) {
    const std::string both = input_error_of([] {
        scene_from_json(emitter_scene(
            R"("type": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "intensity": 8, "radiance": 2)"));
    });
    EXPECT_NE(both.find("test.json"), std::string::npos) << both;
    EXPECT_NE(both.find("lights[1]"), std::string::npos) << both;
    EXPECT_NE(both.find("intensity"), std::string::npos) << both;
    EXPECT_NE(both.find("radiance"), std::string::npos) << both;
    const std::string neither = input_error_of([] {
        scene_from_json(emitter_scene(R"("type": "disk", "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 1)"));
    });
    EXPECT_NE(neither.find("lights[1]"), std::string::npos) << neither;
}

TEST(AreaScene, CameraSeesTheFrontWithExactlyItsRadiance) {
    // Radiance given directly, and through the intensity: I = [8, 2, 1] on an
    // area of 4 is L = [2, 0.5, 0.25], exact in float.
    const Color L(2.f, 0.5f, 0.25f);
    for (const std::string emission : {R"("radiance": [2, 0.5, 0.25])", R"("intensity": [8, 2, 1])"}) {
        SCOPED_TRACE(emission);
        const Film f = render_scene(scene_from_json(emitter_scene(
            R"("type": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], )" + emission)));
        for_centre(f, [&](const Color& c, int x, int y) { expect_color(c, L, x, y); });
        expect_color(f.color[f.index(0, 0)], Color(0.25f), 0, 0);
    }
    // A disk and a triangle, seen head-on at their centres.
    const Film disk = render_scene(scene_from_json(emitter_scene(
        R"("type": "disk", "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 1.2, "radiance": [2, 0.5, 0.25])")));
    for_centre(disk, [&](const Color& c, int x, int y) { expect_color(c, L, x, y); });
    const Film tri = render_scene(scene_from_json(emitter_scene(
        R"("type": "triangle", "vertices": [[-2, -2, 0], [2, -2, 0], [0, 2.5, 0]], "radiance": [2, 0.5, 0.25])")));
    for_centre(tri, [&](const Color& c, int x, int y) { expect_color(c, L, x, y); });
}

TEST(AreaScene, BackOfAOneSidedEmitterIsBlack) {
    // edge1 × edge2 = −z: the camera on +z sees the back.
    const std::string back = R"("type": "quad", "corner": [-1, -1, 0], "edge1": [0, 2, 0], "edge2": [2, 0, 0], "radiance": 3)";
    const Film one = render_scene(scene_from_json(emitter_scene(back)));
    for_centre(one, [&](const Color& c, int x, int y) { expect_color(c, Color(0.f), x, y); });
    const Film two = render_scene(scene_from_json(emitter_scene(back + R"(, "two_sided": true)")));
    for_centre(two, [&](const Color& c, int x, int y) { expect_color(c, Color(3.f), x, y); });
}

TEST(AreaScene, HiddenEmitterShowsTheBackground) {
    const Film f = render_scene(scene_from_json(emitter_scene(
        R"("type": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "radiance": 3, "visible": false)")));
    for_centre(f, [&](const Color& c, int x, int y) { expect_color(c, Color(0.25f), x, y); });
}

TEST(AreaScene, PerLightLayersSumToTheImage) {
    for (const std::string sampling : {"stratified", "analytic"}) {
        SCOPED_TRACE(sampling);
        const Film f = render_scene(three_lights(sampling));
        ASSERT_EQ(f.lights.size(), 3u);
        int lit_by_all = 0;
        for (std::size_t k = 0; k < f.color.size(); ++k) {
            bool all = true;
            for (const auto& layer : f.lights) all = all && layer[k].r > 0.f;
            lit_by_all += all;
            for (int c = 0; c < 3; ++c) {
                const float img = channel(f.color[k], c);
                float sum = 0.f;
                for (const auto& layer : f.lights) sum += channel(layer[k], c);
                ASSERT_LE(std::abs(sum - img), 1e-5f * std::abs(img)) << "pixel " << k << " channel " << c;
            }
        }
        // The test means something only if all three lights reach many pixels.
        EXPECT_GT(lit_by_all, int(f.color.size() / 4));
    }
}

TEST(AreaScene, DeterministicAcrossRendersAndThreadCounts) {
    for (const std::string sampling : {"uniform", "stratified", "solid-angle", "sobol", "analytic"}) {
        SCOPED_TRACE(sampling);
        const Scene s = three_lights(sampling);
        const Film a = render_scene(s), b = render_scene(s);
        EXPECT_TRUE(same_bits(a.color, b.color));
        Film one, two;
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
            one = render_scene(s);
        }
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
            two = render_scene(s);
        }
        EXPECT_TRUE(same_bits(one.color, a.color));
        EXPECT_TRUE(same_bits(two.color, a.color));
        for (std::size_t j = 0; j < a.lights.size(); ++j) EXPECT_TRUE(same_bits(one.lights[j], two.lights[j]));
    }
}

TEST(AreaScene, TinyFarQuadRendersAsThePointLight) {
    // A 0.01 × 0.01 quad 100 above a plane that fills the view. Off its axis
    // an area light is Lambertian (I·cos θ_light), and the view reaches
    // θ_light ≤ 0.0077, so 1 − cos θ_light ≤ 3e-5; the size of the quad
    // changes the diffuse integral by about (0.01 / 100)² = 1e-8. The
    // highlight (p = 8, some 0.25 rad off the mirror direction) changes by
    // up to 1e-4 relative across the quad's 1e-4 rad, so the 16-sample
    // estimates scatter by a few 1e-5 about the point light's value.
    const std::string base = R"({
      "camera": { "eye": [0, 2, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fovy": 30 },
      "image": { "width": 24, "height": 24 },
      "materials": { "m": { "diffuse": [0.8, 0.5, 0.3], "specular": 0.4, "shininess": 8 } },
      "objects": [ { "shape": "quad", "corner": [-1, 0, 1], "edge1": [2, 0, 0], "edge2": [0, 0, -2], "material": "m" } ],
      "lights": [ LIGHT ]
    })";
    auto with = [&](const std::string& light) {
        std::string s = base;
        s.replace(s.find("LIGHT"), 5, light);
        return render_scene(scene_from_json(s));
    };
    const Film point = with(R"({ "type": "point", "position": [0, 100, 0], "intensity": 20000 })");
    for (const std::string sampling : {"uniform", "stratified", "solid-angle", "sobol", "analytic"}) {
        SCOPED_TRACE(sampling);
        const Film area = with(R"({ "type": "quad", "corner": [-0.005, 100, -0.005], "edge1": [0.01, 0, 0],
                                    "edge2": [0, 0, 0.01], "intensity": 20000, "samples": 16, "sampling": ")" +
                               sampling + "\" }");
        double worst = 0;
        for (std::size_t k = 0; k < point.color.size(); ++k)
            for (int c = 0; c < 3; ++c) {
                const double p = channel(point.color[k], c), a = channel(area.color[k], c);
                ASSERT_GT(p, 0.5) << "pixel " << k << " is not on the plane";
                worst = std::max(worst, std::abs(a - p) / p);
            }
        EXPECT_LT(worst, 1e-4);
        // Not identical: the Lambertian falloff off the axis is visible.
        EXPECT_GT(worst, 0.0);
    }
}
