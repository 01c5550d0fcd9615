// The renderer computes only what a scene needs: without shadows it traces
// no shadow ray, without a specular material it evaluates no highlight, and
// it allocates only the AOV layers asked for. The stats count each.
#include "test_util.h"

using namespace glanz;
using namespace glanz::test;

namespace {

// A sphere over a floor, a point light and an area light; `extra` is spliced
// into the top-level object, `mat` into the material.
Scene shortcut_scene(const std::string& mat, const std::string& light_extra, const std::string& extra = "") {
    return scene_from_json(R"({"camera": {"eye": [0, 2, 6], "target": [0, 0.5, 0]},
        "image": {"width": 48, "height": 32}, )" + extra + R"(
        "materials": {"m": {"diffuse": 0.7)" + mat + R"(}},
        "objects": [{"shape": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "m"},
                    {"shape": "quad", "corner": [-3, 0, 3], "edge1": [6, 0, 0], "edge2": [0, 0, -6], "material": "m"}],
        "lights": [{"type": "ambient", "intensity": 0.1},
                   {"type": "point", "position": [2, 4, 2], "intensity": 20)" + light_extra + R"(},
                   {"type": "quad", "corner": [-1, 3, -1], "edge1": [2, 0, 0], "edge2": [0, 0, 2],
                    "intensity": 5, "samples": 4)" + light_extra + R"(}]})");
}

}  // namespace

TEST(PlanShortcuts, NoShadowsTraceNoShadowRays) {
    RenderStats on, off;
    render_scene(shortcut_scene("", ""), &on);
    const Scene s = shortcut_scene("", R"(, "shadows": false)");
    EXPECT_FALSE(make_plan(s).shadows);
    render_scene(s, &off);
    EXPECT_GT(on.shadow_rays, 48u * 32u);  // the control: the lit scene traces them
    EXPECT_EQ(off.shadow_rays, 0u);
    // Gouraud too: the vertex cache traces none either.
    RenderStats gouraud;
    render_scene(shortcut_scene("", R"(, "shadows": false)", R"("shading": {"algorithm": "gouraud", "vertex_shadows": true},)"),
                 &gouraud);
    EXPECT_GT(gouraud.vertex_evaluations, 0u);
    EXPECT_EQ(gouraud.shadow_rays, 0u);
}

TEST(PlanShortcuts, NoSpecularEvaluatesNoHighlight) {
    RenderStats shiny, matte, gouraud_shiny, gouraud_matte;
    render_scene(shortcut_scene(R"(, "specular": 0.5, "shininess": 20)", ""), &shiny);
    const Scene m = shortcut_scene("", "");
    EXPECT_FALSE(make_plan(m).specular);
    render_scene(m, &matte);
    EXPECT_GT(shiny.highlights, 48u * 32u / 4);  // the control
    EXPECT_EQ(matte.highlights, 0u);
    const std::string gouraud = R"("shading": "gouraud",)";
    render_scene(shortcut_scene(R"(, "specular": 0.5, "shininess": 20)", "", gouraud), &gouraud_shiny);
    render_scene(shortcut_scene("", "", gouraud), &gouraud_matte);
    EXPECT_GT(gouraud_shiny.highlights, 0u);
    EXPECT_EQ(gouraud_matte.highlights, 0u);
}

TEST(PlanShortcuts, OnlyTheAovsAskedForAreAllocated) {
    const std::size_t pixels = 48 * 32;
    RenderStats plain, depth, lights;
    const Film f = render_scene(shortcut_scene("", ""), &plain);
    EXPECT_TRUE(f.depth.empty() && f.normal.empty() && f.position.empty() && f.albedo.empty() && f.object.empty() &&
                f.lights.empty());
    EXPECT_EQ(plain.film_bytes, pixels * sizeof(Color));
    const Film d = render_scene(shortcut_scene("", "", R"("output": {"aovs": ["depth"]},)"), &depth);
    EXPECT_EQ(d.depth.size(), pixels);
    EXPECT_TRUE(d.normal.empty() && d.lights.empty());
    EXPECT_EQ(depth.film_bytes, pixels * (sizeof(Color) + sizeof(float)));
    const Film l = render_scene(shortcut_scene("", "", R"("output": {"aovs": ["lights"]},)"), &lights);
    ASSERT_EQ(l.lights.size(), 3u);
    EXPECT_TRUE(l.depth.empty());
    EXPECT_EQ(lights.film_bytes, pixels * 4 * sizeof(Color));
}
