// The scene file reader: every class of bad input is an InputError naming the
// file and the JSON path; --set overrides; the documented defaults; the
// normals of the procedural shapes.
#include "scene/overrides.h"
#include "scene/mesh_import.h"
#include "scene/shapes.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <variant>

using namespace glanz;
using namespace glanz::test;

namespace {

// Writes `text` as scene.json into a fresh directory (with any extra files),
// loads it and returns the InputError's message ("" and a failure if none).
struct BadScene {
    TempDir dir;
    fs::path file;

    explicit BadScene(const std::string& text) : file(dir / "scene.json") { write_text(file, text); }
    std::string error(const LoadOptions& options = {}) const {
        return input_error_of([&] { (void)load_scene(file, options); });
    }
};

// The message names the file and contains every one of `parts`.
void expect_error(const std::string& scene_text, std::initializer_list<std::string> parts, const LoadOptions& options = {}) {
    const BadScene s(scene_text);
    const std::string msg = s.error(options);
    EXPECT_NE(msg.find(s.file.string()), std::string::npos) << "no file name in: " << msg;
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "no \"" << p << "\" in: " << msg;
}

const char* good_scene = R"({
  "camera": {"eye": [0, 1, 5], "target": [0, 0, 0]},
  "image": {"width": 64, "height": 48},
  "materials": {"white": {"diffuse": 0.8}},
  "objects": [{"shape": "sphere", "radius": 1, "segments": [8, 4], "material": "white"}],
  "lights": [
    {"type": "ambient", "intensity": 0.1},
    {"type": "point", "position": [2, 4, 3], "intensity": 20}
  ]
})";

}  // namespace

// ---- bad input -------------------------------------------------------------------

TEST(SceneLoaderErrors, MalformedJsonNamesTheLine) {
    expect_error("{\n  \"image\": {\n    \"width\": 64,,\n  }\n}", {"invalid JSON", "line 3"});
    expect_error("{\n  \"image\": {\"width\": 64}\n", {"invalid JSON", "line 3"});  // unterminated: at the end
}

TEST(SceneLoaderErrors, UnknownKeysTopLevelAndNested) {
    expect_error(R"({"camra": {}})", {"camra", "unknown key"});
    expect_error(R"({"lights": [{"type": "ambient", "intensity": 0.1},
                                {"type": "point", "position": [0, 1, 0], "intensty": 5}]})",
                 {"lights[1].intensty", "unknown key"});
    expect_error(R"({"materials": {"white": {"difuse": 0.5}}})", {"materials.white.difuse", "unknown key"});
    expect_error(R"({"objects": [{"shape": "box", "min": [0, 0, 0], "max": [1, 1, 1], "radius": 2}]})",
                 {"objects[0].radius", "unknown key"});
    expect_error(R"({"image": {"width": 64, "sp": 4}})", {"image.sp", "unknown key"});
}

TEST(SceneLoaderErrors, WrongTypes) {
    expect_error(R"({"image": {"width": "64"}})", {"image.width", "integer"});
    expect_error(R"({"image": {"width": 64.5}})", {"image.width", "integer"});
    expect_error(R"({"camera": {"eye": [0, "1", 5]}})", {"camera.eye[1]", "number"});
    expect_error(R"({"camera": {"eye": [0, 1]}})", {"camera.eye", "3 numbers"});
    expect_error(R"({"objects": [{"shape": "sphere", "exact": "yes"}]})", {"objects[0].exact", "true or false"});
    expect_error(R"({"materials": {"m": {"diffuse": [1, 2]}}})", {"materials.m.diffuse"});
    expect_error(R"({"materials": {"m": {"diffuse": -0.5}}})", {"materials.m.diffuse"});
    expect_error(R"({"lights": {"type": "ambient"}})", {"lights", "array"});
    expect_error(R"({"objects": [{"shape": "cone"}]})", {"objects[0].shape", "cone"});
    expect_error(R"({"lights": [{"type": "sun"}]})", {"lights[0].type", "sun"});
    expect_error(R"({"objects": [{"radius": 1}]})", {"objects[0]", "shape"});  // missing required key
}

TEST(SceneLoaderErrors, NegativeRadius) {
    expect_error(R"({"objects": [{"shape": "sphere", "radius": -1}]})", {"objects[0].radius", "-1"});
    expect_error(R"({"objects": [{"shape": "sphere", "radius": 0, "exact": true}]})", {"objects[0].radius"});
}

TEST(SceneLoaderErrors, SpotCutoffOutOfRange) {
    const std::string spot = R"({"lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": )";
    expect_error(spot + "120}]}", {"lights[0].cutoff", "120"});
    expect_error(spot + "0}]}", {"lights[0].cutoff", "0"});
    expect_error(spot + "-10}]}", {"lights[0].cutoff"});
    // 90 is the largest allowed cone: the whole hemisphere.
    const Scene s = scene_from_json(spot + "90}]}");
    EXPECT_EQ(std::get<SpotLight>(s.lights[0]).cutoff_versine, 1.f);
}

TEST(SceneLoaderErrors, ZeroLengthDirection) {
    expect_error(R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})", {"lights[0].direction", "non-zero"});
    expect_error(R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, 0, 0], "cutoff": 30}]})",
                 {"lights[0].direction"});
    expect_error(R"({"camera": {"up": [0, 0, 0]}})", {"camera.up"});
}

TEST(SceneLoaderErrors, UpParallelToTheView) {
    expect_error(R"({"camera": {"eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 1, 0]}})", {"camera", "parallel"});
    expect_error(R"({"camera": {"eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, -3, 0]}})", {"camera", "parallel"});
    expect_error(R"({"camera": {"eye": [1, 1, 1], "target": [1, 1, 1]}})", {"camera", "differ"});
}

TEST(SceneLoaderErrors, NonFiniteNumbers) {
    // 1e999 overflows a double: the parser's number overflow must become an
    // InputError that names the file and where (the JSON path or the line).
    const BadScene s("{\n  \"camera\": {\n    \"eye\": [0, 1e999, 5]\n  }\n}");
    std::string msg;
    try {
        (void)load_scene(s.file);
        ADD_FAILURE() << "1e999 was accepted";
    } catch (const InputError& e) {
        msg = e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "1e999 gave an internal error, not an InputError: " << e.what();
    }
    if (!msg.empty()) {
        EXPECT_NE(msg.find(s.file.string()), std::string::npos) << msg;
        EXPECT_TRUE(msg.find("camera.eye[1]") != std::string::npos || msg.find("line 3") != std::string::npos) << msg;
    }
    // Finite in double, but not as a float coordinate or colour.
    expect_error(R"({"camera": {"eye": [0, 1e300, 5]}})", {"camera.eye"});
    expect_error(R"({"lights": [{"type": "ambient", "intensity": 1e300}]})", {"lights[0].intensity"});
    // NaN and Inf through --set are not JSON numbers: they stay strings.
    LoadOptions nan;
    nan.overrides = {"camera.fovy=NaN"};
    expect_error(good_scene, {"camera.fovy", "number"}, nan);
    LoadOptions inf;
    inf.overrides = {"camera.fovy=1e999"};
    expect_error(good_scene, {"camera.fovy", "number"}, inf);
}

TEST(SceneLoaderErrors, ImageSize) {
    expect_error(R"({"image": {"width": 0}})", {"image.width", "0"});
    expect_error(R"({"image": {"height": -5}})", {"image.height"});
    expect_error(R"({"image": {"width": 100000, "height": 100000}})", {"image.width", "100000"});
    // Each side within its limit, but the product is not.
    expect_error(R"({"image": {"width": 30000, "height": 30000}})", {"image", "exceeds"});
}

TEST(SceneLoaderErrors, SppMustBeASquare) {
    expect_error(R"({"image": {"spp": 3}})", {"image.spp", "square", "3"});
    expect_error(R"({"image": {"spp": 0}})", {"image.spp"});
    for (int spp : {1, 4, 9, 16, 64}) EXPECT_EQ(scene_from_json(R"({"image": {"spp": )" + std::to_string(spp) + "}}").image.spp, spp);
}

TEST(SceneLoaderErrors, MissingMeshFile) {
    expect_error(R"({"objects": [{"shape": "mesh", "file": "meshes/nothere.obj"}]})",
                 {"objects[0].file", "nothere.obj", "not found"});
}

TEST(SceneLoaderErrors, MeshWithOutOfRangeIndices) {
    {
        BadScene s(R"({"objects": [{"shape": "mesh", "file": "bad.obj"}]})");
        write_text(s.dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
        const std::string msg = s.error();
        EXPECT_NE(msg.find(s.file.string()), std::string::npos) << msg;
        EXPECT_NE(msg.find("objects[0].file"), std::string::npos) << msg;
        EXPECT_NE(msg.find("bad.obj"), std::string::npos) << msg;
    }
    {
        BadScene s(R"({"objects": [{"shape": "mesh", "file": "bad.ply"}]})");
        write_text(s.dir / "bad.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
        const std::string msg = s.error();
        EXPECT_NE(msg.find(s.file.string()), std::string::npos) << msg;
        EXPECT_NE(msg.find("objects[0].file"), std::string::npos) << msg;
        EXPECT_NE(msg.find("bad.ply"), std::string::npos) << msg;
    }
}

TEST(SceneLoaderErrors, UnknownMaterial) {
    expect_error(R"({"materials": {"white": {}}, "objects": [{"shape": "sphere", "material": "whte"}]})",
                 {"objects[0].material", "whte", "white"});
}

TEST(SceneLoaderErrors, FileNotFound) {
    const TempDir dir;
    const std::string msg = input_error_of([&] { (void)load_scene(dir / "absent.json"); });
    EXPECT_NE(msg.find("absent.json"), std::string::npos) << msg;
}

// ---- --set overrides ---------------------------------------------------------------

TEST(SceneOverrides, NestedValuesArrayIndicesAndStrings) {
    LoadOptions o;
    o.overrides = {"lights.1.intensity=5", "materials.white.diffuse=[1,0,0]", "shading=flat",
                   "camera.type=orthographic", "camera.height=3", "image.spp=4"};
    const Scene s = scene_from_json(good_scene, o);
    EXPECT_EQ(s.camera.type, CameraType::orthographic);
    EXPECT_EQ(s.camera.height, 3.f);
    EXPECT_EQ(std::get<PointLight>(s.lights[1]).intensity, Color(5.f));
    EXPECT_EQ(s.materials[0].diffuse, Color(1, 0, 0));
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].shading.algorithm, ShadingAlgorithm::flat);
    EXPECT_EQ(s.image.spp, 4);
    LoadOptions p;
    p.overrides = {"camera.fovy=30"};
    EXPECT_EQ(scene_from_json(good_scene, p).camera.fovy, 30.f);
}

TEST(SceneOverrides, CreatesMissingObjectsAndAppliesInOrder) {
    LoadOptions o;
    o.overrides = {"image.background=0.25", "output.tonemap=preserve-hue", "lights.1.intensity=5", "lights.1.intensity=7"};
    const Scene s = scene_from_json(R"({"lights": [{"type": "ambient", "intensity": 0.1},
                                                   {"type": "point", "position": [0, 1, 0]}]})", o);
    EXPECT_EQ(s.image.background, Color(0.25f));
    EXPECT_EQ(s.output.tonemap, Tonemap::preserve_hue);
    EXPECT_EQ(std::get<PointLight>(s.lights[1]).intensity, Color(7.f));
    // The effective scene is recorded with the overrides applied.
    EXPECT_EQ(Json::parse(s.settings_json)["lights"][1]["intensity"], 7);
}

TEST(SceneOverrides, ApplyOverrideOnJson) {
    Json j = Json::parse(R"({"a": {"b": [1, {"c": 2}]}})");
    apply_override(j, "a.b.1.c=[1,2,3]");
    EXPECT_EQ(j["a"]["b"][1]["c"], Json::parse("[1,2,3]"));
    apply_override(j, "a.b.0=hello world");
    EXPECT_EQ(j["a"]["b"][0], "hello world");
    apply_override(j, "a.d.e=true");
    EXPECT_EQ(j["a"]["d"]["e"], true);
    apply_override(j, "a.s=\"quoted\"");
    EXPECT_EQ(j["a"]["s"], "quoted");
}

TEST(SceneOverrides, Errors) {
    auto msg = [](const std::string& set) {
        LoadOptions o;
        o.overrides = {set};
        return input_error_of([&] { (void)scene_from_json(good_scene, o); });
    };
    std::string m = msg("lights.5.intensity=1");
    EXPECT_NE(m.find("--set lights.5.intensity=1"), std::string::npos) << m;
    EXPECT_NE(m.find("no index 5"), std::string::npos) << m;
    m = msg("lights.x.intensity=1");
    EXPECT_NE(m.find("not an index"), std::string::npos) << m;
    m = msg("image.width.x=1");
    EXPECT_NE(m.find("--set image.width.x=1"), std::string::npos) << m;
    m = msg("noequals");
    EXPECT_NE(m.find("KEY=VALUE"), std::string::npos) << m;
    m = msg("camera..eye=1");
    EXPECT_NE(m.find("empty"), std::string::npos) << m;
    // A typo in an override is caught like a typo in the file.
    m = msg("lights.1.intensty=3");
    EXPECT_NE(m.find("lights[1].intensty"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
    m = msg("imge.width=3");
    EXPECT_NE(m.find("imge"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}

// ---- defaults -----------------------------------------------------------------------

TEST(SceneDefaults, MaterialDefaults) {
    const Scene s = scene_from_json(R"({
      "materials": {"plain": {}, "red": {"diffuse": [0.9, 0.1, 0.2]}, "own": {"diffuse": 0.5, "ambient": 0.1},
                    "blinn": {"highlight": "blinn", "shininess": 100, "specular": 0.3}},
      "objects": [{"shape": "sphere", "material": "plain"}, {"shape": "sphere", "material": "red"},
                  {"shape": "sphere", "material": "own"}, {"shape": "sphere", "material": "blinn"}]})");
    ASSERT_EQ(s.materials.size(), 4u);
    auto mat = [&](const std::string& n) {
        for (const Material& m : s.materials)
            if (m.name == n) return m;
        ADD_FAILURE() << "no material " << n;
        return Material{};
    };
    const Material plain = mat("plain");
    EXPECT_EQ(plain.diffuse, Color(0.8f));
    EXPECT_EQ(plain.ambient, Color(0.8f));  // ambient defaults to diffuse
    EXPECT_EQ(plain.specular, Color(0.f));
    EXPECT_EQ(plain.shininess, 32.f);
    EXPECT_EQ(plain.highlight, Highlight::phong);
    EXPECT_EQ(mat("red").ambient, Color(0.9f, 0.1f, 0.2f));
    EXPECT_EQ(mat("own").ambient, Color(0.1f));
    EXPECT_EQ(mat("own").diffuse, Color(0.5f));
    EXPECT_EQ(mat("blinn").highlight, Highlight::blinn);
    EXPECT_EQ(mat("blinn").shininess, 100.f);
    EXPECT_EQ(mat("blinn").specular, Color(0.3f));
}

TEST(SceneDefaults, SceneWideDefaults) {
    const Scene s = scene_from_json(R"({
      "objects": [{"shape": "sphere"}, {"shape": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0],
                   "shading": "gouraud", "two_sided": false}],
      "lights": [{"type": "point", "position": [0, 3, 0]},
                 {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "cutoff": 20},
                 {"type": "directional", "direction": [0, -1, 0], "shadows": false}]})");
    EXPECT_EQ(s.image.spp, 1);
    EXPECT_TRUE(s.image.jitter);
    EXPECT_EQ(s.image.background, Color(0.f));
    EXPECT_EQ(s.output.tonemap, Tonemap::clamp);
    EXPECT_TRUE(s.output.aovs.empty());
    EXPECT_EQ(s.camera.type, CameraType::perspective);
    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_EQ(s.meshes[0].shading.algorithm, ShadingAlgorithm::phong);
    EXPECT_TRUE(s.meshes[0].two_sided);
    EXPECT_EQ(s.meshes[1].shading.algorithm, ShadingAlgorithm::gouraud);
    EXPECT_FALSE(s.meshes[1].two_sided);
    // A default sphere is a 64×32 UV sphere of radius 1 at the origin.
    EXPECT_EQ(s.meshes[0].triangles.size(), 2u * 64 * 31);
    float rmax = 0;
    for (const vec3& p : s.meshes[0].positions) rmax = std::max(rmax, glm::length(to_world(s, p)));
    EXPECT_NEAR(rmax, 1.0, 1e-6);
    const PointLight& pl = std::get<PointLight>(s.lights[0]);
    EXPECT_EQ(pl.falloff.kind, Falloff::Kind::inverse_square);
    EXPECT_TRUE(pl.shadows);
    const SpotLight& sl = std::get<SpotLight>(s.lights[1]);
    EXPECT_EQ(sl.falloff.kind, Falloff::Kind::inverse_square);
    EXPECT_TRUE(sl.shadows);
    EXPECT_NEAR(sl.cutoff_versine, 1 - std::cos(20 * M_PI / 180), 1e-8);
    EXPECT_FALSE(std::get<DirectionalLight>(s.lights[2]).shadows);
}

TEST(SceneDefaults, FalloffForms) {
    const Scene s = scene_from_json(R"({"lights": [
      {"type": "point", "position": [0, 3, 0], "falloff": "none"},
      {"type": "point", "position": [0, 3, 0], "falloff": [1, 0.5, 0.25]},
      {"type": "point", "position": [0, 3, 0], "falloff": "inverse-square"}]})");
    EXPECT_EQ(std::get<PointLight>(s.lights[0]).falloff.kind, Falloff::Kind::none);
    const Falloff f = std::get<PointLight>(s.lights[1]).falloff;
    EXPECT_EQ(f.kind, Falloff::Kind::polynomial);
    EXPECT_EQ(f.kc, 1.f);
    EXPECT_EQ(f.kl, 0.5f);
    EXPECT_EQ(f.kq, 0.25f);
    EXPECT_EQ(std::get<PointLight>(s.lights[2]).falloff.kind, Falloff::Kind::inverse_square);
    expect_error(R"({"lights": [{"type": "point", "position": [0, 3, 0], "falloff": [0, 0, 0]}]})", {"lights[0].falloff"});
    expect_error(R"({"lights": [{"type": "point", "position": [0, 3, 0], "falloff": [1, -1, 0]}]})", {"lights[0].falloff[1]"});
    expect_error(R"({"lights": [{"type": "point", "position": [0, 3, 0], "falloff": "linear"}]})", {"lights[0].falloff"});
}

TEST(SceneDefaults, MeshMaterialsFromMtlUnlessNamed) {
    const TempDir dir;
    write_text(dir / "tri.mtl", "newmtl paint\nKd 0.2 0.4 0.6\nKs 0.5 0.5 0.5\nNs 20\n");
    write_text(dir / "tri.obj", "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl paint\nf 1 2 3\n");
    const Scene s = load_scene_json(Json::parse(R"({"materials": {"mine": {"diffuse": 0.3}},
        "objects": [{"shape": "mesh", "file": "tri.obj"}, {"shape": "mesh", "file": "tri.obj", "material": "mine"}]})"),
                                    "test.json", dir.path());
    ASSERT_EQ(s.meshes.size(), 2u);
    const Material& from_file = s.materials[s.meshes[0].material];
    EXPECT_NEAR(from_file.diffuse.r, 0.2, 1e-6);
    EXPECT_NEAR(from_file.diffuse.b, 0.6, 1e-6);
    EXPECT_EQ(from_file.ambient, from_file.diffuse);  // no Ka: ambient = diffuse
    EXPECT_NEAR(from_file.specular.g, 0.5, 1e-6);
    EXPECT_EQ(from_file.shininess, 20.f);
    EXPECT_EQ(s.materials[s.meshes[1].material].name, "mine");
    // An explicit Ka is used as it is.
    write_text(dir / "ka.mtl", "newmtl paint\nKa 0.1 0.15 0.2\nKd 0.2 0.4 0.6\n");
    write_text(dir / "ka.obj", "mtllib ka.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl paint\nf 1 2 3\n");
    const Scene k = load_scene_json(Json::parse(R"({"objects": [{"shape": "mesh", "file": "ka.obj"}]})"), "test.json",
                                    dir.path());
    EXPECT_NEAR(k.materials[k.meshes[0].material].ambient.g, 0.15, 1e-6);
}

// ---- normals -----------------------------------------------------------------------

TEST(SceneNormals, UvSphereFileNormalsAreExactRadialDirections) {
    // Unit sphere at the origin: the position is the rounded normal itself,
    // both from the shape and after the loader has prepared the mesh.
    const Mesh shape = make_uv_sphere(vec3(0.f), 1.f, 16, 8);
    for (std::size_t i = 0; i < shape.positions.size(); ++i) EXPECT_EQ(shape.normals[i], shape.positions[i]) << i;
    // The eye at the world origin: the scene's coordinates are the file's.
    const Scene s = scene_from_json(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, -1]},
        "objects": [{"shape": "sphere", "segments": [16, 8]}]})");
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& m = s.meshes[0];
    EXPECT_EQ(m.triangles.size(), 2u * 16 * 7);
    EXPECT_EQ(m.positions.size(), 16u * 7 + 2);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) differ += m.normals[i] == m.positions[i] ? 0 : 1;
    EXPECT_EQ(differ, 0u) << "of " << m.positions.size() << " file normals, " << differ
                          << " were changed by the loader (renormalised in float)";
    // Elsewhere: (p − c)/r to float rounding, and unit.
    const vec3 c(1, -2, 3);
    const float r = 2.5f;
    const Mesh g = make_uv_sphere(c, r, 24, 12);
    for (std::size_t i = 0; i < g.positions.size(); ++i) {
        const glm::dvec3 radial = (glm::dvec3(g.positions[i]) - glm::dvec3(c)) / double(r);
        EXPECT_LT(glm::length(glm::dvec3(g.normals[i]) - radial), 1e-6) << i;
        EXPECT_NEAR(glm::length(glm::dvec3(g.normals[i])), 1.0, 2e-7) << i;
    }
    // Triangles wind counter-clockwise seen from outside.
    for (const uvec3& t : g.triangles) {
        const vec3 fn = glm::cross(g.positions[t.y] - g.positions[t.x], g.positions[t.z] - g.positions[t.x]);
        const vec3 centroid = (g.positions[t.x] + g.positions[t.y] + g.positions[t.z]) / 3.f;
        EXPECT_GT(glm::dot(fn, centroid - c), 0);
    }
}

TEST(SceneNormals, AveragedNormalsOfAClosedUvSphere) {
    // The averaged normal of a ring vertex is tilted towards one pole because
    // the faces above and below it differ (in size, and in how many triangles
    // a quad or a pole fan contributes). For 32×16 segments (11.25° per ring)
    // the worst vertex stays within 0.5° for angle weighting (measured 0.34°),
    // 1.5° for uniform (1.17°) and 2.5° for area weighting (1.93°).
    for (const auto& [w, bound] : {std::pair{"uniform", 1.5}, std::pair{"area", 2.5}, std::pair{"angle", 0.5}}) {
        const Scene s = scene_from_json(std::string(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, -1]},
            "objects": [{"shape": "sphere", "center": [0.5, 0, -1],
            "radius": 2, "segments": [32, 16], "normals": "average", "weighting": ")") + w + "\"}]}");
        const Mesh& m = s.meshes[0];
        double worst = 0;
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            const glm::dvec3 exact = glm::normalize(glm::dvec3(m.positions[i]) - glm::dvec3(0.5, 0, -1));
            const double c = std::clamp(glm::dot(glm::normalize(glm::dvec3(m.normals[i])), exact), -1.0, 1.0);
            worst = std::max(worst, std::acos(c) * 180 / M_PI);
        }
        EXPECT_LT(worst, bound) << w;
        // The poles are exact by symmetry (to float rounding).
        EXPECT_NEAR(m.normals.front().y, 1.0, 1e-6) << w;
        EXPECT_NEAR(m.normals.back().y, -1.0, 1e-6) << w;
    }
}

TEST(SceneNormals, BoxFaceNormalsAreExactAndOutward) {
    for (const char* normals : {"file", "average", "face"}) {
        const Scene s = scene_from_json(std::string(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, -1]},
            "objects": [{"shape": "box", "min": [-1, 0.5, 2],
            "max": [0.5, 3, 2.25], "normals": ")") + normals + "\"}]}");
        const Mesh& m = s.meshes[0];
        ASSERT_EQ(m.triangles.size(), 12u);
        const vec3 centre(-0.25f, 1.75f, 2.125f);
        for (const uvec3& t : m.triangles) {
            const vec3 centroid = (m.positions[t.x] + m.positions[t.y] + m.positions[t.z]) / 3.f;
            const vec3 off = centroid - centre;
            // The axis the face is perpendicular to: the one where all three corners agree.
            int axis = -1;
            for (int a = 0; a < 3; ++a)
                if (m.positions[t.x][a] == m.positions[t.y][a] && m.positions[t.y][a] == m.positions[t.z][a]) axis = a;
            ASSERT_GE(axis, 0);
            vec3 want(0.f);
            want[axis] = off[axis] > 0 ? 1.f : -1.f;
            for (int k = 0; k < 3; ++k) EXPECT_EQ(m.normals[t[k]], want) << normals;
            // The winding agrees with the normal.
            const vec3 fn = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
            EXPECT_GT(glm::dot(fn, want), 0) << normals;
        }
    }
}

TEST(SceneNormals, FaceNormalsOfASphere) {
    const Scene s = scene_from_json(R"({"objects": [{"shape": "sphere", "segments": [12, 6], "normals": "face"}]})");
    const Mesh& m = s.meshes[0];
    EXPECT_EQ(m.positions.size(), 3 * m.triangles.size());
    for (const uvec3& t : m.triangles) {
        const vec3 fn = glm::normalize(glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
        for (int k = 0; k < 3; ++k) EXPECT_LT(glm::length(m.normals[t[k]] - fn), 1e-6f);
    }
}

namespace glanz::test {
namespace {

TEST(SceneLoaderErrors, DuplicateKeysAreRejected) {
    const TempDir dir;
    write_text(dir / "dup.json", R"({"image": {"width": 8, "height": 6, "width": 9}})");
    const std::string msg = input_error_of([&] { load_scene(dir / "dup.json"); });
    EXPECT_NE(msg.find("dup.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("\"width\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
    // The same key in two different objects is fine.
    write_text(dir / "ok.json", R"({"image": {"width": 8, "height": 6}, "camera": {"eye": [0, 0, 5], "target": [0, 0, 0]},
        "materials": {"a": {"diffuse": 0.5}, "b": {"diffuse": 0.25}}, "objects": [{"shape": "sphere", "material": "a"}, {"shape": "sphere", "material": "b"}]})");
    EXPECT_EQ(load_scene(dir / "ok.json").image.width, 8);
}

}  // namespace
}  // namespace glanz::test

namespace glanz::test {
namespace {

TEST(SceneJsonText, NestingDeeperThanTheLimitIsAnInputErrorNamingThePath) {
    const TempDir dir;
    // 65 000 levels crashed the loader (recursive destruction and dump).
    write_text(dir / "deep.json", R"({"description": "x", "materials": {"m": {"diffuse": )" + std::string(65000, '[') +
                                      std::string(65000, ']') + "}}}");
    const std::string msg = input_error_of([&] { load_scene(dir / "deep.json"); });
    EXPECT_NE(msg.find("deep.json: materials.m.diffuse[0][0]"), std::string::npos) << msg.substr(0, 200);
    EXPECT_NE(msg.find("nested deeper than 256 levels"), std::string::npos) << msg.substr(0, 200);
    EXPECT_LT(msg.size(), 200u);  // the path is shortened
    // 256 levels parse (and are then the wrong type for a colour).
    write_text(dir / "ok.json", R"({"materials": {"m": {"diffuse": )" + std::string(253, '[') + std::string(253, ']') + "}}}");
    const std::string wrong = input_error_of([&] { load_scene(dir / "ok.json"); });
    EXPECT_EQ(wrong.find("nested"), std::string::npos) << wrong.substr(0, 200);
    EXPECT_NE(wrong.find("materials.m.diffuse"), std::string::npos) << wrong.substr(0, 200);
    // A --set value is checked alike.
    write_text(dir / "s.json", "{}");
    LoadOptions o;
    o.overrides = {"image=" + std::string(300, '[') + std::string(300, ']')};
    EXPECT_NE(input_error_of([&] { load_scene(dir / "s.json", o); }).find("--set image: [0]"), std::string::npos);
}

TEST(SceneJsonText, DuplicateKeysNameTheirJsonPath) {
    const TempDir dir;
    write_text(dir / "dup.json", R"({"objects": [{"shape": "sphere"}, {"shape": "sphere", "radius": 1, "radius": 2}]})");
    EXPECT_EQ(input_error_of([&] { load_scene(dir / "dup.json"); }),
              (dir / "dup.json").string() + ": objects[1].radius: the key \"radius\" is given twice");
    write_text(dir / "s.json", "{}");
    LoadOptions o;
    o.overrides = {R"(image={"width": 3, "width": 4})"};
    EXPECT_EQ(input_error_of([&] { load_scene(dir / "s.json", o); }),
              "--set image: width: the key \"width\" is given twice");
}

TEST(SceneJsonText, LoadingIsLinearInTheMembersOfOneObject) {
    // 100 000 materials took about 60 s when parsing was quadratic (the parse
    // callback's bookkeeping per member); linear, it is well under a second.
    // A hang guard, not a timing.
    const TempDir dir;
    std::string text = R"({"materials": {)";
    for (int i = 0; i < 100000; ++i) {
        text += i ? ",\"m" : "\"m";
        text += std::to_string(i);
        text += R"(": {"diffuse": 0.5})";
    }
    text += "}}";
    write_text(dir / "many.json", text);
    const auto start = std::chrono::steady_clock::now();
    const Scene s = load_scene(dir / "many.json");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(s.materials.size(), 100000u);
    EXPECT_LT(seconds, 10.0);
}


// Objects that use one mesh file import it once, whatever the path's
// spelling (./, .., a symbolic link) and whether an object or an area light
// uses it; each object still gets its own copy, placed by its transform.
// A second file is a second import. 2 600 objects of one OBJ took 32 s when
// each started its own import helper.
TEST(SceneLoaderMeshes, EachDistinctFileIsImportedOnce) {
    const TempDir dir;
    fs::create_directory(dir / "sub");
    write_text(dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write_text(dir / "other.obj", "v 0 0 0\nv 2 0 0\nv 0 2 0\nf 1 2 3\n");
    fs::create_symlink(dir / "tri.obj", dir / "link.obj");
    const char* spellings[] = {"tri.obj", "./tri.obj", "sub/../tri.obj", "link.obj"};
    Json j = Json::parse(R"({"lights": [{"type": "mesh", "file": "tri.obj", "intensity": 1}]})");
    const int n = 300;
    for (int i = 0; i < n; ++i)
        j["objects"].push_back({{"shape", "mesh"}, {"file", spellings[i % 4]}, {"translate", {i, 0, 0}}});
    std::size_t before = mesh_imports_started();
    const Scene s = load_scene_json(j, "test.json", dir.path());
    EXPECT_EQ(mesh_imports_started() - before, 1u);
    ASSERT_EQ(s.meshes.size(), std::size_t(n) + 1);  // and the emitter
    for (int i = 0; i < n; ++i) {
        const Mesh& m = s.meshes[i];
        ASSERT_EQ(m.triangles.size(), 1u);
        // The file's vertices moved by (i, 0, 0): small integers, exact in
        // float, also relative to the default eye.
        std::vector<vec3> p;
        for (const vec3& q : m.positions) p.push_back(to_world(s, q));
        std::sort(p.begin(), p.end(), [](const vec3& a, const vec3& b) { return std::tie(a.x, a.y) < std::tie(b.x, b.y); });
        EXPECT_EQ(p, (std::vector<vec3>{{float(i), 0, 0}, {float(i), 1, 0}, {float(i + 1), 0, 0}})) << i;
    }
    j["objects"][1]["file"] = "other.obj";
    before = mesh_imports_started();
    const Scene two = load_scene_json(j, "test.json", dir.path());
    EXPECT_EQ(mesh_imports_started() - before, 2u);
    EXPECT_EQ(two.meshes[1].positions.size(), 3u);
}
}  // namespace
}  // namespace glanz::test

// ---- messages that state what is wrong --------------------------------------------

// The JSON parser takes a NUL byte for the end of the text; a scene file
// with one (a truncated write, a binary file) is rejected, not read up to it.
TEST(SceneLoaderErrors, NulByteInTheSceneFileIsRejected) {
    expect_error(std::string("{\"objects\": []}\n\0{\"garbage\"", 27), {"invalid JSON", "line 2", "NUL byte", "at byte 16"});
    expect_error(std::string("{\"image\": {\"width\": 8\0}}", 24), {"invalid JSON", "line 1", "NUL byte"});
}

// A \u0000 in a string or a key would cut a file's path short at the
// operating system (tri.obj\u0000junk would read tri.obj) and a message at
// the C string: it is refused where it stands.
TEST(SceneLoaderErrors, TheCharacterU0000IsRefusedWhereItStands) {
    expect_error(R"({"objects": [{"shape": "mesh", "file": "tri.obj\u0000junk"}]})",
                 {"objects[0].file: a string holds the character U+0000"});
    expect_error(R"({"materials": {"m": {"diffuse_texture": "t.png\u0000"}}})",
                 {"materials.m.diffuse_texture: a string holds the character U+0000"});
    expect_error(R"({"camera": {"ey\u0000e": [0, 0, 1]}})", {"camera: a key holds the character U+0000"});
    expect_error(R"({"\u0000": 1})", {"(top level): a key holds the character U+0000"});
    expect_error(R"({"a": ["x", {"b": "\u0000"}]})", {"a[1].b: a string holds"});
}

// A value in range as a double but not as the float the scene holds says
// so, rather than contradicting its own bound; a direction whose float
// squared length underflows is still a direction.
TEST(SceneLoaderErrors, ValuesThatSinglePrecisionCannotHoldSaySo) {
    expect_error(R"({"camera": {"fovy": 1e-300}})",
                 {"camera.fovy: must be in (0, 180) degrees, got 1e-300, which is 0 in single precision"});
    expect_error(R"({"camera": {"near": 1, "far": 1.0000000000000002}})",
                 {"camera.far: must be greater than camera.near (1), got 1.0000000000000002, which is 1 in single precision"});
    expect_error(R"({"camera": {"near": 1e-300}})", {"camera.near: must be in (0, 1e+15], got 1e-300, which is 0 in single precision"});
    expect_error(R"({"objects": [{"shape": "sphere", "radius": 1e-50}]})", {"radius: must be in (0, 1e+15], got 1e-50, which is 0"});
    expect_error(R"({"lights": [{"type": "point", "position": [0, 1, 0], "falloff": [1e-320, 0, 0]}]})",
                 {"lights[0].falloff: at least one of kc, kl, kq must be positive (in single precision"});
    const Scene s = scene_from_json(R"({"lights": [{"type": "directional", "direction": [1e-30, -1e-30, 0]},
                                                   {"type": "directional", "direction": [0, 3, 4]}]})");
    const vec3 d = std::get<DirectionalLight>(s.lights[0]).direction;
    EXPECT_NEAR(d.x, std::sqrt(0.5), 1e-7);
    EXPECT_NEAR(d.y, -std::sqrt(0.5), 1e-7);
    EXPECT_EQ(d.z, 0.f);
    EXPECT_EQ(std::get<DirectionalLight>(s.lights[1]).direction, vec3(0.f, 0.6f, 0.8f));
    expect_error(R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})", {"must be a non-zero direction"});
}

// A triangle light without area names its edges, which are the same in the
// file and in the scene (whose coordinates are relative to its origin).
TEST(SceneLoaderErrors, ACollinearTriangleLightNamesItsEdges) {
    expect_error(R"({"camera": {"eye": [100, 50, 5], "target": [0, 0, 0]},
                    "lights": [{"type": "triangle", "vertices": [[0, 2, 0], [1, 2, 0], [2, 2, 0]], "intensity": 1}]})",
                 {"lights[0]: the vertices are collinear (edges vertices[1] - vertices[0] = [1, 0, 0] and "
                  "vertices[2] - vertices[0] = [2, 0, 0]): the light has no area"});
}

// A colour beyond the float range is refused with the bound it passed.
TEST(SceneLoaderErrors, ColourAboveTheLimitStatesTheBound) {
    expect_error(R"({"lights": [{"type": "point", "position": [0, 1, 0], "intensity": 4e38}]})",
                 {"lights[0].intensity", "must be a colour in [0, 3e38], got 4e+38"});
    expect_error(R"({"lights": [{"type": "point", "position": [0, 1, 0], "intensity": [1, 4e38, 1]}]})",
                 {"lights[0].intensity", "must be a colour with channels in [0, 3e38]"});
    expect_error(R"({"materials": {"m": {"diffuse": -1}}})", {"materials.m.diffuse", "must be a colour in [0, 3e38], got -1"});
    const Scene s = scene_from_json(R"({"lights": [{"type": "ambient", "intensity": 3e38}]})");
    EXPECT_EQ(std::get<AmbientLight>(s.lights[0]).intensity.r, 3e38f);
}

// Edges of 1e10 (in the range of coordinates, 1e15) span an area of 1e20,
// whose float cross product's squared length (1e40) overflows; the quad is
// accepted and its normal is the exact axis. Parallel edges are refused.
TEST(SceneLoaderErrors, LongQuadEdgesSpanAnArea) {
    for (const char* e : {"1e10", "1e15", "1e-15"}) {
        const Scene s = scene_from_json(std::string(R"({"objects": [{"shape": "quad", "corner": [0, 0, 0], "edge1": [)") +
                                        e + R"(, 0, 0], "edge2": [0, 0, -)" + e + "]}]}");
        ASSERT_EQ(s.meshes.size(), 1u) << e;
        for (const vec3& n : s.meshes[0].normals) EXPECT_EQ(n, vec3(0, 1, 0)) << e;
    }
    const Scene box = scene_from_json(R"({"objects": [{"shape": "box", "min": [-1e10, -1e10, -1e10], "max": [1e10, 1e10, 1e10]}]})");
    for (const vec3& n : box.meshes[0].normals) EXPECT_EQ(glm::dot(n, n), 1.f);
    expect_error(R"({"objects": [{"shape": "quad", "corner": [0, 0, 0], "edge1": [1e10, 0, 0], "edge2": [3e10, 0, 0]}]})",
                 {"objects[0].edge2", "span no area"});
}

// A directory where a file belongs is named as such, not "not found".
TEST(SceneLoaderErrors, DirectoryGivenAsAFileSaysSo) {
    {
        BadScene s(R"({"objects": [{"shape": "mesh", "file": "meshes"}],
                       "lights": [{"type": "mesh", "file": "meshes", "intensity": 1}]})");
        fs::create_directory(s.dir / "meshes");
        const std::string msg = s.error();
        EXPECT_NE(msg.find("objects[0].file: the mesh file is a directory: " + (s.dir / "meshes").string()), std::string::npos) << msg;
        BadScene l(R"({"lights": [{"type": "mesh", "file": "meshes", "intensity": 1}]})");
        fs::create_directory(l.dir / "meshes");
        EXPECT_NE(l.error().find("lights[0].file: the mesh file is a directory"), std::string::npos) << l.error();
    }
    BadScene s(R"({"lights": [{"type": "goniometric", "position": [0, 1, 0], "ies": "lamp.ies"}]})");
    fs::create_directory(s.dir / "lamp.ies");
    EXPECT_NE(s.error().find("lights[0].ies: " + (s.dir / "lamp.ies").string() + ": the IES file is a directory"), std::string::npos)
        << s.error();
    BadScene t(R"({"materials": {"t": {"diffuse_texture": "tex.png"}},
                   "objects": [{"shape": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0], "material": "t"}]})");
    fs::create_directory(t.dir / "tex.png");
    EXPECT_NE(t.error().find("material t: the diffuse texture is a directory: " + (t.dir / "tex.png").string()), std::string::npos)
        << t.error();
    const TempDir dir;
    fs::create_directory(dir / "scene.json");
    const std::string msg = input_error_of([&] { (void)load_scene(dir / "scene.json"); });
    EXPECT_EQ(msg, (dir / "scene.json").string() + ": the scene file is a directory");
}

// An emitter's own checks are at the member they refuse, with the value as
// the light has it; an unknown light type lists every type.
TEST(SceneLoaderErrors, AreaLightErrorsNameTheirMember) {
    BadScene normal(R"({"lights": [{"type": "disk", "center": [0, 1, 0], "normal": [0, 0, 0], "radius": 1, "intensity": 1}]})");
    EXPECT_NE(normal.error().find("scene.json: lights[0].normal: must not be zero, got [0, 0, 0]"), std::string::npos)
        << normal.error();
    BadScene tiny(R"({"lights": [{"type": "disk", "center": [0, 1, 0], "normal": [0, 1, 0], "radius": 1e-6, "intensity": 3e38}]})");
    EXPECT_NE(tiny.error().find("lights[0].intensity: the radiance I / A overflows (area 3.14159e-12)"), std::string::npos)
        << tiny.error();
    BadScene laser(R"({"lights": [{"type": "laser"}]})");
    EXPECT_NE(laser.error().find("lights[0].type: must be one of ambient, point, directional, spot, goniometric, quad, disk, "
                                 "triangle, mesh, gltf, got \"laser\""),
              std::string::npos)
        << laser.error();
}

// fovy: one range, (0, 180) degrees as the docs give it, in every message,
// checked on the float the camera uses.
TEST(SceneLoaderErrors, FovyRangeIsStatedAsChecked) {
    for (const char* v : {"0", "-1", "180", "200", "179.99999999999"})
        expect_error(std::string(R"({"camera": {"fovy": )") + v + "}}", {"camera.fovy", "must be in (0, 180) degrees, got "});
    EXPECT_EQ(scene_from_json(R"({"camera": {"fovy": 179.99}})").camera.fovy, 179.99f);
    EXPECT_EQ(scene_from_json(R"({"camera": {"fovy": 1e-3}})").camera.fovy, 1e-3f);
}

// A scale factor is refused below the magnitude that the check uses (1e-30),
// not only at 0, and the message says so.
TEST(SceneLoaderErrors, ScaleStatesItsLowerBound) {
    for (const char* v : {"0", "1e-31", "[1, -1e-31, 1]"})
        expect_error(std::string(R"({"objects": [{"shape": "sphere", "scale": )") + v + "}]}",
                     {"objects[0].scale", "must have every factor of magnitude above 1e-30"});
    EXPECT_EQ(scene_from_json(R"({"objects": [{"shape": "sphere", "scale": 2e-30}]})").meshes.size(), 1u);
    // A number has the range of a vector's components, and a mesh light's
    // scale the same rules.
    expect_error(R"({"objects": [{"shape": "sphere", "scale": 1e300}]})", {"objects[0].scale", "must be in [-1e+15, 1e+15]"});
    expect_error(R"({"lights": [{"type": "mesh", "file": "x.obj", "intensity": 1, "scale": 0}]})",
                 {"lights[0].scale", "must have every factor of magnitude above 1e-30"});
}
