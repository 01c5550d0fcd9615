// The lecture's precomputation: for a directional light and a viewer at
// infinity the half vector is the same everywhere, so it is computed once.
#include "lighting/direct_lighting.h"
#include "test_util.h"

namespace glanz::test {
namespace {

constexpr const char* blinn_scene = R"({
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 3},
  "image": {"width": 64, "height": 64},
  "materials": {"shiny": {"diffuse": 0.3, "specular": 0.7, "shininess": 50, "highlight": "blinn"}},
  "objects": [{"shape": "sphere", "radius": 1, "exact": true, "material": "shiny"},
              {"shape": "sphere", "radius": 0.4, "center": [1, 1, 0.5], "segments": [24, 12], "material": "shiny",
               "shading": "gouraud"}],
  "lights": [{"type": "directional", "direction": [-1, -1, -2], "intensity": 1},
             {"type": "point", "position": [2, 2, 3], "intensity": 4}]
})";

TEST(ConstantHalfVector, OnlyDirectionalLightsGetOne) {
    const Scene s = scene_from_json(blinn_scene);
    const vec3 e(0, 0, 1);
    const std::vector<vec3> h = make_constant_half_vectors(s.lights, e);
    ASSERT_EQ(h.size(), 2u);
    const vec3 expected = glm::normalize(glm::normalize(vec3(1, 1, 2)) + e);
    EXPECT_NEAR(h[0].x, expected.x, 1e-7f);
    EXPECT_NEAR(h[0].y, expected.y, 1e-7f);
    EXPECT_NEAR(h[0].z, expected.z, 1e-7f);
    EXPECT_EQ(h[1], vec3(0.f));  // a point light's h varies from point to point
    // l = −e: no half vector exists, none is precomputed.
    DirectionalLight against;
    against.direction = vec3(0, 0, 1);
    const std::vector<Light> opposite = {against};
    EXPECT_EQ(make_constant_half_vectors(opposite, e)[0], vec3(0.f));
}

TEST(ConstantHalfVector, SameImageWithAndWithout) {
    const Scene s = scene_from_json(blinn_scene);
    const Plan plan = make_plan(s);
    const Accel accel(s);
    RenderOptions on, off;
    off.constant_half_vectors = false;
    RenderStats st;
    const Film a = render(s, accel, plan, on, st);
    const Film b = render(s, accel, plan, off, st);
    double max_diff = 0, max_value = 0;
    for (std::size_t k = 0; k < a.color.size(); ++k) {
        max_diff = std::max<double>(max_diff, std::abs(a.color[k].g - b.color[k].g));
        max_value = std::max<double>(max_value, a.color[k].g);
    }
    // The per-point h differs from the precomputed one only by the rounding
    // of e = −d/|d|: a few ulps, amplified by the exponent 50.
    EXPECT_LT(max_diff, 1e-5);
    EXPECT_GT(max_value, 0.5);  // the highlight is there to compare
}

}  // namespace
}  // namespace glanz::test
