// A scene far from the world's origin renders as the same scene at the origin.
//
// The scene and its camera are moved by an offset, every coordinate of the
// file a multiple of 1/16 and every offset an integer: the moved coordinates
// are exact in float (below 2^20 the float spacing is at most 1/16), so both
// files describe exactly the same geometry, only elsewhere. Relative to the
// eye the two scenes are then the same numbers, and the renders can be
// compared pixel by pixel: the area light's samples are keyed by pixel and
// sample index, not by position, so its noise is the same pattern in both.
#include "test_util.h"

#include <cmath>
#include <string>

namespace glanz::test {
namespace {

using glm::dvec3;

const dvec3 offsets[] = {
    {0, 3e3, -2e3},         // 1e3: float spacing 2^-12
    {0, 3e5, -2e5},         // 1e5: 1/32 in y, 1/64 in z
    {1e6, -6e5, 8e5},       // 1e6: 1/16 in each axis
};

Json vec(const dvec3& v) { return Json::array({v.x, v.y, v.z}); }

// A floor, a tessellated sphere, an exact sphere and a rotated, scaled box,
// lit by one light (of `light_type`), every point of it moved by `off`.
// The exact sphere and the box are placed by transforms with a rotation
// (their world points are not floats), the rest by their coordinates.
Json far_scene(const dvec3& off, const std::string& light_type, const std::string& shading, bool aov = false) {
    Json j;
    j["camera"] = {{"eye", vec(dvec3(0, 1.5, 4) + off)}, {"target", vec(dvec3(0, 0.5, 0) + off)}, {"up", {0, 1, 0}},
                   {"fovy", 45}};
    j["image"] = {{"width", 64}, {"height", 48}};
    if (aov) j["output"] = {{"aovs", {"position"}}};
    j["shading"] = shading;
    j["materials"] = {{"floor", {{"diffuse", {0.7, 0.6, 0.5}}, {"ambient", 0.2}, {"specular", 0.3}, {"shininess", 8}}},
                      {"shiny", {{"diffuse", {0.3, 0.5, 0.8}}, {"specular", 0.6}, {"shininess", 40}}}};
    j["objects"] = Json::array({
        {{"shape", "quad"}, {"corner", vec(dvec3(-4, 0, 4) + off)}, {"edge1", {8, 0, 0}}, {"edge2", {0, 0, -8}},
         {"material", "floor"}},
        {{"shape", "sphere"}, {"center", vec(dvec3(-0.75, 0.5, 0) + off)}, {"radius", 0.5}, {"segments", {24, 12}},
         {"material", "shiny"}},
        {{"shape", "sphere"}, {"exact", true}, {"center", {0.75, 0.5, 0.25}}, {"radius", 0.5}, {"rotate", {0, 20, 0}},
         {"translate", vec(off)}, {"material", "shiny"}},
        {{"shape", "box"}, {"min", {-0.25, 0, -0.25}}, {"max", {0.25, 0.5, 0.25}}, {"rotate", {0, 30, 0}},
         {"scale", 1.5}, {"translate", vec(dvec3(0, 0, -1) + off)}, {"material", "floor"}},
    });
    Json lights = Json::array({{{"type", "ambient"}, {"intensity", 0.25}}});
    if (light_type == "point")
        lights.push_back({{"type", "point"}, {"position", vec(dvec3(1.5, 2.5, 1.5) + off)}, {"intensity", 6}});
    else if (light_type == "spot")
        lights.push_back({{"type", "spot"}, {"position", vec(dvec3(-1, 2.5, 1) + off)}, {"direction", {0.5, -1, -0.5}},
                          {"cutoff", 35}, {"exponent", 4}, {"intensity", 8}});
    else if (light_type == "goniometric")
        lights.push_back({{"type", "goniometric"}, {"position", vec(dvec3(0.5, 2.25, 0.5) + off)},
                          {"ies", std::string(GLANZ_SOURCE_DIR) + "/scenes/ies/batwing_wide.ies"}, {"scale", 0.01}});
    else
        lights.push_back({{"type", "quad"}, {"corner", vec(dvec3(-0.5, 2.25, -0.5) + off)}, {"edge1", {1, 0, 0}},
                          {"edge2", {0, 0, 1}}, {"intensity", 6}, {"samples", 16}, {"sampling", "stratified"}});
    j["lights"] = lights;
    return j;
}

Film render_far(const dvec3& off, const std::string& light, const std::string& shading, bool aov = false) {
    return render_scene(load_scene_json(far_scene(off, light, shading, aov), "far.json", fs::temp_directory_path()));
}

double max_difference(const Film& a, const Film& b) {
    double d = 0;
    for (std::size_t k = 0; k < a.color.size(); ++k)
        for (int c = 0; c < 3; ++c) d = std::max(d, double(std::abs((&a.color[k].r)[c] - (&b.color[k].r)[c])));
    return d;
}

// Every light kind and shading algorithm. The moved files give the renderer,
// once it works relative to the eye, the same float numbers as the file at
// the origin (the differences of exact floats are exact), except for the
// rotated box and exact sphere: their points are formed in double, and the
// move adds a rounding of at most 2^-53·2e6 ≈ 2e-10 before the one rounding
// to float, which can move a point by one float ulp (≤ 2^-21 here). Shading is
// smooth in the vertices with derivatives of order 1 in this scene, so that
// moves a pixel by ~1e-6 at most; the bound of 1e-4 is 100 times that.
// (Measured: 0 for every case.) Rendered in world coordinates, where the
// float spacing at 1e6 is 1/16, the same comparisons differed by up to
// 0.32 at 1e3 (all but one above the bound) and by 0.27 to 1.5 at 1e5 and 1e6.
TEST(FarOrigin, RendersAsAtTheOrigin) {
    for (const char* light : {"point", "spot", "goniometric", "quad"}) {
        for (const char* shading : {"phong", "gouraud", "flat"}) {
            SCOPED_TRACE(std::string(light) + ", " + shading);
            const Film at_origin = render_far(dvec3(0.0), light, shading);
            for (const dvec3& off : offsets) {
                SCOPED_TRACE("offset " + std::to_string(off.x) + ", " + std::to_string(off.y) + ", " + std::to_string(off.z));
                const Film far = render_far(off, light, shading);
                EXPECT_LE(max_difference(at_origin, far), 1e-4);
            }
        }
    }
}

// The `position` AOV is in world coordinates: where the camera's ray, traced
// here in double from the world's eye, meets the floor (y = off.y). The
// tolerance is half the float spacing of the world position (its rounding
// when reported) plus 1e-5 for the shading point's own error near the eye.
TEST(FarOrigin, PositionAovInWorldCoordinates) {
    for (const dvec3& off : {dvec3(0.0), offsets[0], offsets[1], offsets[2]}) {
        SCOPED_TRACE("offset " + std::to_string(off.x) + ", " + std::to_string(off.y) + ", " + std::to_string(off.z));
        const Film f = render_far(off, "point", "phong", true);
        Camera c;
        c.eye = vec3(dvec3(0, 1.5, 4) + off);
        c.target = vec3(dvec3(0, 0.5, 0) + off);
        c.fovy = 45;
        int floor_pixels = 0;
        for (int py = 40; py < 48; ++py) {  // the image's bottom rows see only the floor
            for (int px = 0; px < 64; ++px) {
                const GlRay r = gl_ray(c, 64, 48, px + 0.5, py + 0.5);
                const double t = (off.y - r.origin.y) / r.dir.y;
                const dvec3 want = r.origin + t * r.dir;
                const vec3 got = f.position[f.index(px, py)];
                for (int k = 0; k < 3; ++k) {
                    const double spacing = std::ldexp(1.0, std::ilogb(std::max(std::abs(want[k]), 1e-30)) - 23);
                    EXPECT_NEAR(got[k], want[k], 0.5 * spacing + 1e-5) << px << "," << py << " axis " << k;
                }
                ++floor_pixels;
            }
        }
        EXPECT_EQ(floor_pixels, 8 * 64);
    }
}

}  // namespace
}  // namespace glanz::test
