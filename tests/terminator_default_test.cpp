// The shadow terminator of shipped scenes at their defaults: smooth-shaded
// meshes start their shadow rays from Hanika's lifted point unless the
// object says "terminator": "none".
#include "test_util.h"

namespace glanz::test {
namespace {

Scene bench_scene(const std::vector<std::string>& overrides) {
    LoadOptions opt;
    opt.overrides = overrides;
    opt.overrides.push_back(R"(output.aovs=["lights","object"])");
    return load_scene(fs::path(GLANZ_SOURCE_DIR) / "scenes/bench_sphere_plane.json", opt);
}

// Pixels of the tessellated sphere (object 0) of scenes/bench_sphere_plane.json
// that the point light (light 1) reaches by the smooth normals, visibly in an
// 8-bit image (its unshadowed share ≥ 1/255), but whose shadow ray is
// blocked. Nothing but the sphere lies between it and the light (the floor
// is below both, spp is 1), so each is the sphere shadowing itself through
// its own facets: the stair-step terminator.
int stair_step_pixels(const std::vector<std::string>& overrides) {
    Scene lit = bench_scene(overrides);
    std::vector<std::string> off = overrides;
    off.push_back("lights.1.shadows=false");
    Scene unshadowed = bench_scene(off);
    EXPECT_EQ(lit.image.spp, 1);
    const Film a = render_scene(lit), b = render_scene(unshadowed);
    int n = 0, sphere = 0;
    for (std::size_t k = 0; k < a.color.size(); ++k) {
        if (a.object[k] != 0) continue;
        ++sphere;
        n += max_channel(b.lights[1][k]) >= 1.f / 255 && max_channel(a.lights[1][k]) == 0.f;
    }
    EXPECT_GT(sphere, 20000);  // the sphere covers about a tenth of the 640×480 image
    return n;
}

TEST(TerminatorDefault, BenchSphereHasNoStairStepAtItsDefault) {
    const int with_default = stair_step_pixels({});
    const int with_offset = stair_step_pixels({"objects.0.terminator=offset"});
    const int with_none = stair_step_pixels({"objects.0.terminator=none"});
    RecordProperty("stair_step_none", with_none);
    EXPECT_EQ(with_default, 0);
    EXPECT_EQ(with_offset, 0);
    // Measured: 241 pixels along the facet edges that the terminator crosses.
    EXPECT_GT(with_none, 100);
}

TEST(TerminatorDefault, OffsetOnlyWhereNormalsAreInterpolated) {
    const std::string text = R"({
      "objects": [
        {"shape": "sphere", "segments": [8, 6]},
        {"shape": "sphere", "segments": [8, 6], "normals": "face"},
        {"shape": "sphere", "segments": [8, 6], "terminator": "none"},
        {"shape": "sphere", "exact": true},
        {"shape": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0]},
        {"shape": "box", "min": [0, 0, 0], "max": [1, 1, 1]},
        {"shape": "box", "min": [0, 0, 0], "max": [1, 1, 1], "terminator": "offset"}
      ]})";
    const Scene s = scene_from_json(text);
    ASSERT_EQ(s.meshes.size(), 6u);  // the exact sphere is not a mesh
    EXPECT_TRUE(s.meshes[0].terminator_offset);
    EXPECT_FALSE(s.meshes[1].terminator_offset);
    EXPECT_FALSE(s.meshes[2].terminator_offset);
    EXPECT_FALSE(s.meshes[3].terminator_offset);
    EXPECT_FALSE(s.meshes[4].terminator_offset);
    EXPECT_TRUE(s.meshes[5].terminator_offset);
}

}  // namespace
}  // namespace glanz::test
