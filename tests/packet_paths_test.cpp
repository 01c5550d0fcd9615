// A packet of hits on one mesh and side is shaded at once: Phong by
// phong_packet, flat and Gouraud by shade_vertex_packet (shade.cpp), with
// each distinct triangle's numbers read once (packet_triangles.h); a tile of
// colours alone goes to the film row by row (render.cpp, resolve). Any AOV
// sends every packet through the dispatch lane by lane and every tile
// through the general resolve instead. Both must give the same colours to
// the bit, and trace the same shadow rays and highlights.
#include "test_util.h"

#include <cstring>

using namespace glanz;
using namespace glanz::test;

namespace {

// A tessellated sphere with Blinn highlights, a one-sided floor, a
// two-sided quad seen from behind (its back material), an exact sphere (a
// tessellated one under flat and Gouraud shading), a
// mesh whose normals are not renormalised and the background between them;
// point, spot and area lights.
std::string packet_scene(const std::string& shading, const std::string& output) {
    // An exact sphere is lit per pixel in every frame: without it, a frame of
    // flat or Gouraud shading takes their packet path.
    const std::string exact = shading.find("phong") != std::string::npos ? "" : R"(, "segments": [20, 10])";
    return R"({"camera": {"eye": [0.3, 1.5, 5], "target": [0, 0.6, 0], "fovy": 50},
        "image": {"width": 67, "height": 45, "background": [0.1, 0.2, 0.3]}, )" + output + R"(
        "shading": )" + shading + R"(,
        "materials": {
            "shiny": {"diffuse": [0.8, 0.6, 0.4], "specular": 0.6, "shininess": 30, "highlight": "blinn"},
            "phong": {"diffuse": 0.5, "specular": [0.3, 0.4, 0.5], "shininess": 12, "ambient": [0.2, 0.1, 0.0]},
            "back": {"diffuse": [0.1, 0.7, 0.2], "emission": [0.05, 0.0, 0.02]},
            "matte": {"diffuse": 0.6}},
        "objects": [
            {"shape": "sphere", "center": [-1.4, 0.8, 0], "radius": 0.8, "segments": [24, 12], "material": "shiny"},
            {"shape": "sphere", "center": [1.3, 0.7, 0.3], "radius": 0.6, "material": "phong")" + exact + R"(},
            {"shape": "quad", "corner": [-4, 0, 4], "edge1": [8, 0, 0], "edge2": [0, 0, -8], "material": "matte",
             "two_sided": false},
            {"shape": "quad", "corner": [-0.5, 0.2, -0.5], "edge1": [0, 0.3, -1], "edge2": [1, 0.9, 0],
             "material": "phong", "back_material": "back"},
            {"shape": "sphere", "center": [0.2, 1.9, -1], "radius": 0.4, "segments": [16, 8], "material": "phong",
             "normalize": false}],
        "lights": [{"type": "ambient", "intensity": 0.05},
                   {"type": "point", "position": [2, 4, 3], "intensity": 25},
                   {"type": "spot", "position": [-2, 3, 2], "direction": [0.5, -1, -0.4], "cutoff": 35,
                    "exponent": 8, "intensity": 20},
                   {"type": "quad", "corner": [-0.5, 3, -0.5], "edge1": [1, 0, 0], "edge2": [0, 0, 1],
                    "intensity": 4, "samples": 4, "visible": false}]})";
}

// Renders the scene with `shading` without AOVs and with a depth AOV, and
// compares the colours and the counts; at least `least_shadow_rays` are traced.
void expect_packets_equal_lanes(const std::string& shading, std::uint64_t least_shadow_rays) {
    RenderStats at_once, by_lane;
    const Film a = render_scene(scene_from_json(packet_scene(shading, "")), &at_once);
    const Film b = render_scene(scene_from_json(packet_scene(shading, R"("output": {"aovs": ["depth"]},)")), &by_lane);
    ASSERT_EQ(a.color.size(), b.color.size());
    int different = 0;
    for (std::size_t k = 0; k < a.color.size(); ++k) different += std::memcmp(&a.color[k], &b.color[k], sizeof(Color)) != 0;
    EXPECT_EQ(different, 0) << shading;
    EXPECT_EQ(at_once.shadow_rays, by_lane.shadow_rays) << shading;
    EXPECT_EQ(at_once.highlights, by_lane.highlights) << shading;
    EXPECT_EQ(at_once.vertex_evaluations, by_lane.vertex_evaluations) << shading;
    // The control: the scene is lit, shadowed and has highlights.
    EXPECT_GE(at_once.shadow_rays, least_shadow_rays) << shading;
    EXPECT_GT(at_once.highlights, 100u) << shading;
}

}  // namespace

TEST(PacketPaths, PhongAtOnceEqualsLaneByLane) { expect_packets_equal_lanes(R"("phong")", 67 * 45); }

TEST(PacketPaths, GouraudAndFlatAtOnceEqualLaneByLane) {
    expect_packets_equal_lanes(R"({"algorithm": "gouraud", "vertex_shadows": true})", 100);
    expect_packets_equal_lanes(R"({"algorithm": "gouraud", "interpolation": "screen"})", 0);
    expect_packets_equal_lanes(R"("flat")", 0);
}
