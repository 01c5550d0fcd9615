// The scene's choice of triangle test ("triangles": robust, watertight, fast):
// how it is read and overridden, that it reaches the BVH and the output's
// metadata, and that the watertight test renders what Embree's robust test
// renders while closing the vertices that Embree's test leaves open.
#include "test_util.h"

#include "core/fp_mode.h"
#include "render/plan.h"
#include "render/run.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <limits>
#include <vector>

namespace glanz {
namespace {

using namespace test;

constexpr int W = packet_width;
const float inf = std::numeric_limits<float>::infinity();

// A lit, specular UV sphere standing over a floor, seen from outside: the
// floor catches its shadow, so shadow rays graze the sphere's terminator.
std::string lit_sphere(const std::string& extra = "") {
    return R"({
  "camera": { "eye": [0.4, 0.9, 4], "target": [0, 0, 0], "fovy": 40 },
  "image": { "width": 96, "height": 96 },
  "materials": { "m": { "diffuse": 0.7, "specular": 0.4, "shininess": 24 } },
  "objects": [
    { "shape": "sphere", "radius": 1, "segments": [48, 24], "material": "m" },
    { "shape": "box", "min": [-3, -1.6, -3], "max": [3, -1.2, 3], "material": "m" }
  ],
  "lights": [
    { "type": "ambient", "intensity": 0.05 },
    { "type": "point", "position": [2, 4, 3], "intensity": 25 }
  ])" + extra + "\n}";
}

// Renders as the CLI does, with the BVH the scene asks for; restores the
// caller's floating-point mode, which render() changes on this thread.
Film render_with_choice(const Scene& scene) {
    const unsigned int mxcsr = _mm_getcsr();
    const Accel accel(scene, accel_options(scene));
    RenderStats stats;
    Film film = render(scene, accel, make_plan(scene), RenderOptions{}, stats);
    _mm_setcsr(mxcsr);
    return film;
}

// ---- reading the key ------------------------------------------------------------

TEST(TriangleTestOption, DefaultIsRobust) {
    const Scene s = scene_from_json(lit_sphere());
    EXPECT_EQ(s.triangles, TriangleTest::robust);
    const Accel::Options o = accel_options(s);
    EXPECT_TRUE(o.robust);
    EXPECT_FALSE(o.watertight);
}

TEST(TriangleTestOption, EachValueMapsToItsAccelOptions) {
    struct Case {
        const char* name;
        TriangleTest test;
        bool robust, watertight;
    };
    for (const Case& c : {Case{"robust", TriangleTest::robust, true, false},
                          Case{"watertight", TriangleTest::watertight, true, true},
                          Case{"fast", TriangleTest::fast, false, false}}) {
        const Scene s = scene_from_json(lit_sphere(std::string(",\n  \"triangles\": \"") + c.name + "\""));
        EXPECT_EQ(s.triangles, c.test) << c.name;
        const Accel::Options o = accel_options(s);
        EXPECT_EQ(o.robust, c.robust) << c.name;
        EXPECT_EQ(o.watertight, c.watertight) << c.name;
    }
}

TEST(TriangleTestOption, BadValueNamesTheKey) {
    EXPECT_EQ(input_error_of([] { scene_from_json(lit_sphere(R"(, "triangles": "exact")")); }),
              "test.json: triangles: must be one of robust, watertight, fast, got \"exact\"");
    EXPECT_EQ(input_error_of([] { scene_from_json(lit_sphere(R"(, "triangles": true)")); }),
              "test.json: triangles: must be one of robust, watertight, fast, got true");
    // The names are lower case, like every other choice in the format.
    EXPECT_EQ(input_error_of([] { scene_from_json(lit_sphere(R"(, "triangles": "Robust")")); }),
              "test.json: triangles: must be one of robust, watertight, fast, got \"Robust\"");
}

TEST(TriangleTestOption, SetOverridesAnAbsentAndAPresentKey) {
    LoadOptions lo;
    lo.overrides = {"triangles=watertight"};
    const Scene a = scene_from_json(lit_sphere(), lo);
    EXPECT_EQ(a.triangles, TriangleTest::watertight);
    EXPECT_EQ(Json::parse(a.settings_json)["triangles"], "watertight");

    lo.overrides = {"triangles=fast"};
    const Scene b = scene_from_json(lit_sphere(R"(, "triangles": "watertight")"), lo);
    EXPECT_EQ(b.triangles, TriangleTest::fast);
    EXPECT_EQ(Json::parse(b.settings_json)["triangles"], "fast");

    // The bad value came from the override, so the message names it.
    lo.overrides = {"triangles=exact"};
    EXPECT_EQ(input_error_of([&] { scene_from_json(lit_sphere(), lo); }),
              "--set triangles=exact on test.json: triangles: must be one of robust, watertight, fast, got \"exact\"");
}

// ---- the command line -------------------------------------------------------------

TEST(TriangleTestOption, InfoPrintsTheChoice) {
    const TempDir dir;
    const fs::path scene = dir / "s.json";
    write_text(scene, lit_sphere());
    const CliResult robust = run_glanz("info " + quoted(scene));
    ASSERT_EQ(robust.exit_code, 0) << robust.err;
    EXPECT_NE(robust.out.find("\ntriangles:  robust ("), std::string::npos) << robust.out;
    for (const std::string name : {"watertight", "fast"}) {
        const CliResult r = run_glanz("info " + quoted(scene) + " --set triangles=" + name);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.out.find("\ntriangles:  " + name + " ("), std::string::npos) << r.out;
        EXPECT_EQ(r.out.find("triangles:  robust"), std::string::npos) << r.out;
    }
    const CliResult bad = run_glanz("info " + quoted(scene) + " --set triangles=exact");
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("triangles: must be one of robust, watertight, fast, got \"exact\""), std::string::npos)
        << bad.err;
}

// The pixels of an EXR file's RGB channels, and its settings metadata.
struct Exr {
    std::vector<float> rgb;
    std::string settings;
};

Exr read_exr(const fs::path& file) {
    Exr e;
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) {
        ADD_FAILURE() << "cannot open " << file;
        return e;
    }
    const OIIO::ImageSpec& spec = in->spec();
    e.rgb.resize(std::size_t(spec.width) * spec.height * 3);
    EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, e.rgb.data()));
    e.settings = spec.get_string_attribute("glanz:settings");
    return e;
}

// `glanz render` builds the BVH the scene asks for, and the EXR header's
// settings record the choice made with --set.
TEST(TriangleTestOption, RenderUsesAndRecordsTheOverride) {
    const TempDir dir;
    const fs::path scene = dir / "s.json", robust_exr = dir / "robust.exr", watertight_exr = dir / "watertight.exr";
    write_text(scene, lit_sphere());
    const std::string common = " --quiet --threads 1 --set image.width=32 --set image.height=32";
    const CliResult r0 = run_glanz("render " + quoted(scene) + " -o " + quoted(robust_exr) + common);
    ASSERT_EQ(r0.exit_code, 0) << r0.err;
    const CliResult r1 =
        run_glanz("render " + quoted(scene) + " -o " + quoted(watertight_exr) + common + " --set triangles=watertight");
    ASSERT_EQ(r1.exit_code, 0) << r1.err;
    const Exr a = read_exr(robust_exr), b = read_exr(watertight_exr);
    ASSERT_EQ(a.rgb.size(), 32u * 32u * 3u);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());

    EXPECT_FALSE(Json::parse(a.settings).contains("triangles"));
    const Json j = Json::parse(b.settings);
    EXPECT_EQ(j["triangles"], "watertight");
    EXPECT_EQ(j["image"]["width"], 32);

    // The same image to rounding, but not the same bits: the two tests round
    // their barycentrics differently, so the second render did use glanz's
    // test. 3e-6 relative, as WatertightRendersWhatRobustRenders measures
    // (2.2e-6 at most).
    std::size_t identical = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) {
        EXPECT_NEAR(a.rgb[i], b.rgb[i], 3e-6f * std::max(1.f, a.rgb[i])) << "value " << i;
        identical += a.rgb[i] == b.rgb[i];
    }
    EXPECT_LT(identical, a.rgb.size());
}

// ---- what the choice renders ----------------------------------------------------------

// Both tests are watertight along edges and find the same triangle, distance
// and barycentrics up to rounding elsewhere, so the two images agree to
// rounding everywhere but where a ray meets a vertex or an edge exactly (Embree
// may let it through, or either neighbour is hit) or a shadow ray grazes the
// terminator, where rounding decides occlusion. No such pixel turns up here:
// none of the 9216 differs by more than 2.2·10⁻⁶ (relative, measured), 6922
// are bit-identical. The bound 3·10⁻⁶ is that figure with a little room: a
// pixel is a handful of float operations on values up to 1, each rounding
// by 6·10⁻⁸, and the two tests' barycentrics differ by a few such steps;
// a ray that slipped through or hit another surface changes a pixel by far
// more, so no outlier is allowed.
TEST(TriangleTestOption, WatertightRendersWhatRobustRenders) {
    const Scene robust = scene_from_json(lit_sphere(R"(, "triangles": "robust")"));
    const Scene watertight = scene_from_json(lit_sphere(R"(, "triangles": "watertight")"));
    const Film a = render_with_choice(robust), b = render_with_choice(watertight);
    ASSERT_EQ(a.color.size(), b.color.size());
    int differ = 0, lit = 0, identical = 0;
    float worst = 0, largest = 0;
    for (std::size_t i = 0; i < a.color.size(); ++i) {
        const Color d = a.color[i] - b.color[i];
        const float diff = std::max(max_channel(d), -min_channel(d));
        const float scale = std::max(1.f, max_channel(a.color[i]));
        lit += max_channel(a.color[i]) > 0.1f;
        identical += a.color[i] == b.color[i];
        largest = std::max(largest, diff / scale);
        if (diff > 3e-6f * scale) {
            ++differ;
            worst = std::max(worst, diff);
        }
    }
    // The scene must show something worth comparing: sphere and floor cover
    // most of the frame.
    EXPECT_GT(lit, int(a.color.size()) / 3);
    RecordProperty("pixels_differing", differ);
    RecordProperty("worst_difference_x1e6", int(std::lround(worst * 1e6f)));
    RecordProperty("bit_identical_pixels", identical);
    RecordProperty("largest_relative_difference_x1e9", int(std::lround(largest * 1e9f)));
    EXPECT_EQ(differ, 0) << "worst difference " << worst;
    // Not the same bits everywhere: the second render did run glanz's test.
    EXPECT_LT(identical, int(a.color.size()));
}

// A ray from inside a closed mesh aimed exactly at one of its vertices must
// hit it. 12 origins × 1106 vertices of a 48×24 sphere: with the watertight
// choice none escapes; with the fast one many do (1878), which shows that the
// choice, not luck, closes them. Embree 3.13's robust test lets 20 through,
// recorded, not judged (docs/robustness.md, Watertightness).
TEST(TriangleTestOption, WatertightChoiceClosesTheVertices) {
    auto holes = [](const char* name, std::size_t& rays) {
        const Scene s = scene_from_json(lit_sphere(std::string(", \"triangles\": \"") + name + "\""));
        const Accel accel(s, accel_options(s));
        const std::vector<vec3>& targets = s.meshes[0].positions;
        const vec3 origins[] = {{0, 0, 0},         {0.3f, 0.2f, -0.1f}, {-0.5f, 0.1f, 0.4f}, {0.1f, -0.7f, 0.2f},
                                {0.6f, 0.6f, 0.1f}, {-0.2f, -0.3f, -0.6f}, {0.05f, 0.85f, 0}, {0.7f, -0.1f, -0.5f},
                                {-0.8f, 0.3f, 0.1f}, {0.2f, 0.1f, 0.9f},  {-0.4f, -0.6f, 0.5f}, {0.33f, -0.25f, 0.61f}};
        const RenderFpMode fp;
        std::size_t escaped = 0;
        rays = 0;
        for (const vec3& world_o : origins)
            for (std::size_t b = 0; b < targets.size(); b += W) {
                const vec3 o = to_scene(s, world_o);  // the mesh is relative to the eye
                RayHitPacket rh;
                alignas(64) int valid[W];
                for (int i = 0; i < W; ++i) {
                    valid[i] = b + i < targets.size() ? -1 : 0;
                    rh.ray.set(i, o, valid[i] ? targets[b + i] - o : vec3(0, 0, 1), 0.f, valid[i] ? inf : 0.f);
                }
                accel.intersect(valid, rh, false);
                for (int i = 0; i < W; ++i)
                    if (valid[i]) {
                        ++rays;
                        escaped += rh.hit.geomID[i] == invalid_id;
                    }
            }
        return escaped;
    };
    std::size_t rays = 0;
    const std::size_t watertight = holes("watertight", rays);
    EXPECT_EQ(rays, 12u * (48u * 23u + 2u));
    EXPECT_EQ(watertight, 0u) << "of " << rays << " rays aimed at vertices";
    const std::size_t fast = holes("fast", rays);
    EXPECT_GT(fast, 0u);
    const std::size_t robust = holes("robust", rays);
    RecordProperty("vertex_holes_fast", int(fast));
    RecordProperty("vertex_holes_robust", int(robust));
}

}  // namespace
}  // namespace glanz
