// glTF 2.0 scenes read through tinygltf (scene/gltf_import.h): the sample
// models of Debian's assimp-testmodels against counts taken from their JSON
// here, small files of the test's own for cameras, node chains and
// KHR_lights_punctual, a glTF scene against the same scene written by hand,
// and the input errors.
#include "test_util.h"

#include "scene/gltf_import.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

using namespace glanz;
using namespace glanz::test;
using glm::dmat4;
using glm::dvec3;

namespace {

constexpr double kPi = 3.14159265358979323846;
const fs::path samples = "/usr/share/assimp/models/glTF2";

// A glTF file's JSON: the text of a .gltf, the JSON chunk of a .glb.
Json gltf_json(const fs::path& file) {
    const std::string bytes = read_bytes(file);
    if (bytes.rfind("glTF", 0) == 0) {
        std::uint32_t length = 0;
        std::memcpy(&length, bytes.data() + 12, 4);
        return Json::parse(bytes.substr(20, length));
    }
    return Json::parse(bytes);
}

// What the file's default scene holds, counted from its JSON: triangles of
// TRIANGLES primitives (index or POSITION count / 3) per node instance,
// camera nodes and their world matrices, light nodes.
struct Counts {
    std::size_t triangles = 0;
    std::vector<std::pair<int, dmat4>> cameras;  // camera index, node's world matrix
    int lights = 0;
};

dmat4 node_matrix(const Json& n) {
    if (n.contains("matrix")) {
        double m[16];
        for (int i = 0; i < 16; ++i) m[i] = n["matrix"][i];
        return glm::make_mat4(m);
    }
    dmat4 t(1.0), r(1.0), s(1.0);
    if (n.contains("translation")) t = glm::translate(dmat4(1.0), dvec3(n["translation"][0], n["translation"][1], n["translation"][2]));
    if (n.contains("rotation"))
        r = glm::mat4_cast(glm::normalize(glm::dquat(n["rotation"][3], n["rotation"][0], n["rotation"][1], n["rotation"][2])));
    if (n.contains("scale")) s = glm::scale(dmat4(1.0), dvec3(n["scale"][0], n["scale"][1], n["scale"][2]));
    return t * r * s;
}

void count_node(const Json& j, int index, const dmat4& parent, Counts& c) {
    const Json& n = j["nodes"][index];
    const dmat4 world = parent * node_matrix(n);
    if (n.contains("mesh"))
        for (const Json& p : j["meshes"][n["mesh"].get<int>()]["primitives"]) {
            if (p.value("mode", 4) != 4) continue;
            const int acc = p.contains("indices") ? p["indices"].get<int>() : p["attributes"]["POSITION"].get<int>();
            c.triangles += j["accessors"][acc]["count"].get<std::size_t>() / 3;
        }
    if (n.contains("camera")) c.cameras.push_back({n["camera"], world});
    if (n.contains("extensions") && n["extensions"].contains("KHR_lights_punctual")) ++c.lights;
    if (n.contains("children"))
        for (const Json& ch : n["children"]) count_node(j, ch, world, c);
}

Counts count(const fs::path& file) {
    const Json j = gltf_json(file);
    Counts c;
    const Json& scene = j["scenes"][j.value("scene", 0)];
    for (const Json& n : scene["nodes"]) count_node(j, n, dmat4(1.0), c);
    return c;
}

LoadOptions in_process() {
    LoadOptions o;
    o.mesh_import.isolated = false;
    return o;
}

bool has_warning(const Scene& s, const std::string& part) {
    for (const std::string& w : s.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

std::string all_warnings(const Scene& s) {
    std::string out;
    for (const std::string& w : s.warnings) out += w + "\n";
    return out;
}

// A glTF file of the test's own: accessors over one external buffer.
struct GltfWriter {
    Json j = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", Json::array()}}}},
              {"nodes", Json::array()}, {"meshes", Json::array()}, {"accessors", Json::array()},
              {"bufferViews", Json::array()}};
    std::string bin;

    int accessor(const void* data, std::size_t bytes, std::size_t count, int component, const char* type) {
        while (bin.size() % 4) bin += '\0';
        j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}});
        bin.append(static_cast<const char*>(data), bytes);
        j["accessors"].push_back({{"bufferView", j["bufferViews"].size() - 1}, {"componentType", component},
                                  {"count", count}, {"type", type}});
        return int(j["accessors"].size()) - 1;
    }
    int floats3(const std::vector<float>& v) { return accessor(v.data(), v.size() * 4, v.size() / 3, 5126, "VEC3"); }
    int indices(const std::vector<std::uint32_t>& v) { return accessor(v.data(), v.size() * 4, v.size(), 5125, "SCALAR"); }
    int node(Json n, bool root = true) {
        j["nodes"].push_back(std::move(n));
        const int i = int(j["nodes"].size()) - 1;
        if (root) j["scenes"][0]["nodes"].push_back(i);
        return i;
    }
    void light(Json l) {
        j["extensionsUsed"] = {"KHR_lights_punctual"};
        j["extensions"]["KHR_lights_punctual"]["lights"].push_back(std::move(l));
    }
    fs::path write(const fs::path& dir, const std::string& name) {
        j["buffers"] = {{{"uri", name + ".bin"}, {"byteLength", bin.size()}}};
        write_text(dir / (name + ".bin"), bin);
        write_text(dir / (name + ".gltf"), j.dump(1));
        return dir / (name + ".gltf");
    }
};

// The square of corner (-1, 0, 1), edges (2, 0, 0) and (0, 0, -2) facing +y
// as a quad shape's vertices and triangles (scene/shapes.cpp order), so that
// a scene file can state the same geometry with "shape": "quad".
int add_floor_mesh(GltfWriter& w, int material) {
    const int pos = w.floats3({-1, 0, 1, 1, 0, 1, 1, 0, -1, -1, 0, -1});
    const int nrm = w.floats3({0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0});
    const int ind = w.indices({0, 1, 2, 0, 2, 3});
    Json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", ind}};
    if (material >= 0) prim["material"] = material;
    w.j["meshes"].push_back({{"primitives", {prim}}});
    return int(w.j["meshes"].size()) - 1;
}

float channel(const Color& c, int k) { return k == 0 ? c.r : k == 1 ? c.g : c.b; }

std::string num(double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", x);
    return b;
}

}  // namespace

// Every glTF 2.0 sample that is a valid file loads with the triangles, the
// cameras and the lights its JSON states.
TEST(GltfScene, SampleModelsLoadWithTheirCountsAndCameras) {
    if (!fs::exists(samples)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const char* files[] = {
        "cameras/Cameras.gltf",
        "2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
        "BoxTextured-glTF/BoxTextured.gltf",
        "BoxTextured-glTF-Binary/BoxTextured.glb",
        "BoxTextured-glTF-Embedded/BoxTextured.gltf",
        "BoxTexcoords-glTF/boxTexcoords.gltf",
        "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf",
        "simple_skin/simple_skin.gltf",
        "textureTransform/TextureTransformTest.gltf",
        "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf",
        "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_07.gltf",
        "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf",
    };
    int with_cameras = 0;
    for (const char* name : files) {
        SCOPED_TRACE(name);
        const fs::path file = samples / name;
        const Counts want = count(file);
        const Scene s = load_scene(file, in_process());
        EXPECT_EQ(triangle_count(s), want.triangles);
        // Without KHR lights the documented headlight: one directional light.
        EXPECT_EQ(s.lights.size(), want.lights ? std::size_t(want.lights) : 1u);
        if (!want.lights) {
            ASSERT_TRUE(std::holds_alternative<DirectionalLight>(s.lights[0]));
            EXPECT_TRUE(has_warning(s, "no KHR_lights_punctual lights"));
        }
        if (want.cameras.empty()) {
            EXPECT_TRUE(has_warning(s, "the file has no camera")) << all_warnings(s);
            continue;
        }
        ++with_cameras;
        // The first camera in node order, where its node's world matrix puts it.
        const Camera c = world_camera(s);
        const dmat4& m = want.cameras[0].second;
        const dvec3 eye(m * glm::dvec4(0, 0, 0, 1)), fwd = glm::normalize(dvec3(m * glm::dvec4(0, 0, -1, 0)));
        const double scale = std::max(1.0, glm::length(eye));
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(c.eye[k], eye[k], 1e-6 * scale);
            EXPECT_NEAR(glm::normalize(c.target - c.eye)[k], fwd[k], 1e-5);
        }
        const Json cam = gltf_json(file)["cameras"][want.cameras[0].first];
        if (cam["type"] == "perspective") {
            EXPECT_EQ(c.type, CameraType::perspective);
            EXPECT_NEAR(c.fovy, cam["perspective"]["yfov"].get<double>() * 180 / kPi, 1e-5);
            if (cam["perspective"].contains("aspectRatio")) {
                EXPECT_EQ(s.image.height, std::lround(640 / cam["perspective"]["aspectRatio"].get<double>()));
            }
        }
    }
    EXPECT_EQ(with_cameras, 2);
    // Cameras.gltf's second camera, orthographic with xmag = ymag = 1.
    LoadOptions o = in_process();
    o.camera = "1";
    const Scene ortho = load_scene(samples / "cameras/Cameras.gltf", o);
    EXPECT_EQ(ortho.camera.type, CameraType::orthographic);
    EXPECT_EQ(ortho.camera.height, 2.f);
    EXPECT_EQ(ortho.image.width, 640);
    EXPECT_EQ(ortho.image.height, 640);
}

// The Draco-compressed engine decodes (through the import helper) to the
// triangles its indices accessors count (decode_draco's face count must
// agree with them) and renders. It is another export than the .glb (110336
// triangles here, 121496 there), but its camera sits where the .glb's does.
TEST(GltfScene, DracoSampleDecodesToItsAccessorCounts) {
    if (!fs::exists(samples)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const fs::path draco = samples / "draco/2CylinderEngine.gltf", glb = samples / "2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    const Counts want = count(draco);
    ASSERT_GT(want.triangles, 0u);
    LoadOptions lo;
    lo.overrides = {"image.width=64", "image.height=48"};
    const Scene s = load_scene(draco, lo);
    EXPECT_EQ(triangle_count(s), want.triangles);
    const Scene u = load_scene(glb, lo);
    EXPECT_FALSE(has_warning(s, "Draco")) << all_warnings(s);
    const Camera cd = world_camera(s), cu = world_camera(u);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(cd.eye[k], cu.eye[k], 1e-3 * std::max(1.0f, glm::length(cu.eye)));
    const Film f = render_scene(s);
    std::size_t lit = 0;
    for (const Color& c : f.color) lit += c.r > 0;
    EXPECT_GT(lit, f.color.size() / 10);
}

// What glanz drops is named: primitive modes, morph targets, skins,
// animations, textures, the metallic-roughness part.
TEST(GltfScene, DroppedPartsAreWarnedAbout) {
    if (!fs::exists(samples)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const Scene lines = load_scene(samples / "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_02.gltf", in_process());
    EXPECT_TRUE(has_warning(lines, "meshes[0].primitives[0]: mode LINE_LOOP (2) is skipped")) << all_warnings(lines);
    const Scene morph = load_scene(samples / "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", in_process());
    EXPECT_TRUE(has_warning(morph, "morph targets are ignored")) << all_warnings(morph);
    EXPECT_TRUE(has_warning(morph, "animations are ignored")) << all_warnings(morph);
    const Scene skin = load_scene(samples / "simple_skin/simple_skin.gltf", in_process());
    EXPECT_TRUE(has_warning(skin, "skins are ignored")) << all_warnings(skin);
    const Scene box = load_scene(samples / "BoxTextured-glTF/BoxTextured.gltf", in_process());
    // The base colour texture is applied, with REPEAT for its sampler's
    // MIRRORED_REPEAT and CLAMP_TO_EDGE; a texture transform is not applied.
    EXPECT_FALSE(has_warning(box, "texture maps are not applied")) << all_warnings(box);
    EXPECT_TRUE(has_warning(box, "material BoxTextured.gltf:Texture: its baseColorTexture (textures[0]) asks for a wrap mode "
                                 "other than REPEAT")) << all_warnings(box);
    const Scene tt = load_scene(samples / "textureTransform/TextureTransformTest.gltf", in_process());
    EXPECT_TRUE(has_warning(tt, "extensionsUsed: not read: KHR_texture_transform")) << all_warnings(tt);
    EXPECT_TRUE(has_warning(tt, "has a KHR_texture_transform, which is ignored")) << all_warnings(tt);
}

// The material parts glanz drops, each named with its material.
TEST(GltfScene, DroppedMaterialPartsAreWarnedAbout) {
    TempDir dir;
    GltfWriter w;
    w.j["extensionsUsed"] = {"KHR_materials_clearcoat"};
    w.j["materials"] = {{{"name", "shiny"}, {"emissiveFactor", {1.0, 0.0, 0.0}}, {"alphaMode", "BLEND"},
                         {"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1.0}}}}},
                         {"pbrMetallicRoughness", {{"metallicFactor", 1.0}, {"roughnessFactor", 0.25}}}}};
    w.node({{"mesh", add_floor_mesh(w, 0)}});
    const Scene s = load_scene(w.write(dir.path(), "mat"), in_process());
    EXPECT_FALSE(has_warning(s, "emissiveTexture")) << all_warnings(s);
    EXPECT_TRUE(has_warning(s, "alphaMode is treated as OPAQUE: mat.gltf:shiny (BLEND)")) << all_warnings(s);
    EXPECT_TRUE(has_warning(s, "metallic-roughness is not modelled (diffuse baseColor/π, no highlight): mat.gltf:shiny (metallic 1.0, roughness 0.25)"))
        << all_warnings(s);
    EXPECT_TRUE(has_warning(s, "material extensions are not read: mat.gltf:shiny (KHR_materials_clearcoat)")) << all_warnings(s);
    EXPECT_TRUE(has_warning(s, "extensionsUsed: not read: KHR_materials_clearcoat")) << all_warnings(s);
}

// emissiveFactor times KHR_materials_emissive_strength is the material's
// emission: lit by nothing, the floor shows it exactly (an emission of
// (1, 0.5, 0.25) and a black base colour; through the import helper, so its
// reply carries the emission too). An emissiveTexture is named as not applied.
TEST(GltfScene, EmissionIsEmissiveFactorTimesItsStrength) {
    TempDir dir;
    GltfWriter w;
    w.j["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    w.j["materials"] = {{{"name", "glow"}, {"emissiveFactor", {0.5, 0.25, 0.125}},
                         {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 2.0}}}}},
                         {"pbrMetallicRoughness", {{"baseColorFactor", {0.0, 0.0, 0.0, 1.0}}, {"metallicFactor", 0.0}}}},
                        {{"name", "glow_tex"}, {"emissiveFactor", {1.0, 1.0, 1.0}}, {"emissiveTexture", {{"index", 0}}},
                         {"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}}};
    w.j["textures"] = {{{"source", 0}}};
    w.j["images"] = {{{"uri", "none.png"}}};
    w.node({{"mesh", add_floor_mesh(w, 0)}});
    w.j["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"aspectRatio", 1.0}, {"znear", 0.01}}}}};
    const double h = std::sqrt(0.5);
    w.node({{"camera", 0}, {"translation", {0, 3, 0}}, {"rotation", {-h, 0, 0, h}}});
    const fs::path file = w.write(dir.path(), "glow");
    LoadOptions lo;
    lo.overrides = {"image.width=16", "image.height=16", "lights=[]"};
    const Scene s = load_scene(file, lo);
    EXPECT_FALSE(has_warning(s, "KHR_materials_emissive_strength")) << all_warnings(s);
    const Film f = render_scene(s);
    for (int k : {0, 7 * 16 + 8, 255}) {
        EXPECT_EQ(f.color[std::size_t(k)].r, 1.f) << k;
        EXPECT_EQ(f.color[std::size_t(k)].g, 0.5f) << k;
        EXPECT_EQ(f.color[std::size_t(k)].b, 0.25f) << k;
    }
    GltfWriter t = w;
    t.j["meshes"][0]["primitives"][0]["material"] = 1;
    const Scene st = load_scene(t.write(dir.path(), "glow_tex"), in_process());
    EXPECT_TRUE(has_warning(st, "emissiveTexture is not applied (the emission is emissiveFactor alone): glow_tex.gltf:glow_tex"))
        << all_warnings(st);
}

// BoxTextured three ways: its image as a file, in the .glb's binary chunk
// and as a data: URI. The same texels, so the same image, bit for bit, and
// through the import helper (its reply carries the embedded bytes). The
// texture shows: the image differs from the untextured box's.
TEST(GltfScene, EmbeddedImagesRenderAsTheirFiles) {
    if (!fs::exists(samples)) GTEST_SKIP() << "assimp-testmodels is not installed";
    LoadOptions lo;
    lo.overrides = {"image.width=64", "image.height=48"};
    const Film file = render_scene(load_scene(samples / "BoxTextured-glTF/BoxTextured.gltf", lo));
    for (const char* other : {"BoxTextured-glTF-Binary/BoxTextured.glb", "BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
        const Film f = render_scene(load_scene(samples / other, lo));
        ASSERT_EQ(f.color.size(), file.color.size()) << other;
        EXPECT_EQ(std::memcmp(f.color.data(), file.color.data(), f.color.size() * sizeof(Color)), 0) << other;
    }
    Scene untextured = load_scene(samples / "BoxTextured-glTF/BoxTextured.gltf", lo);
    for (Material& m : untextured.materials) m.diffuse_texture.clear();
    const Film u = render_scene(untextured);
    EXPECT_NE(std::memcmp(u.color.data(), file.color.data(), u.color.size() * sizeof(Color)), 0);
}

// A perspective camera under a chain of nodes (matrix, then TRS), an
// orthographic one, and the aspect that sets the image's height.
TEST(GltfScene, CamerasFollowTheirNodeChain) {
    TempDir dir;
    GltfWriter w;
    const int mesh = add_floor_mesh(w, -1);
    w.node({{"mesh", mesh}});
    w.j["cameras"] = {{{"type", "perspective"}, {"name", "persp"}, {"perspective", {{"yfov", 0.5}, {"aspectRatio", 2.0}, {"znear", 0.1}}}},
                      {{"type", "orthographic"}, {"name", "ortho"}, {"orthographic", {{"xmag", 3.0}, {"ymag", 1.5}, {"znear", 0.1}, {"zfar", 9.0}}}}};
    // Child: a camera at (0, 0, 2), turned 90° about y (looks along −x after the turn).
    const double h = std::sqrt(0.5);
    const int child = w.node({{"name", "camnode"}, {"camera", 0}, {"translation", {0, 0, 2}}, {"rotation", {0, h, 0, h}}}, false);
    // Parent: a matrix that moves by (1, 2, 3) and doubles the scale.
    w.node({{"children", {child}}, {"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1}}});
    w.node({{"name", "orthonode"}, {"camera", 1}, {"translation", {0, 5, 0}}, {"rotation", {-h, 0, 0, h}}});
    const fs::path file = w.write(dir.path(), "cams");

    const Scene s = load_scene(file, in_process());
    const Camera c = world_camera(s);
    // eye = (1, 2, 3) + 2·(0, 0, 2); forward: −z turned 90° about y is −x; up stays +y.
    EXPECT_NEAR(c.eye.x, 1, 1e-6);
    EXPECT_NEAR(c.eye.y, 2, 1e-6);
    EXPECT_NEAR(c.eye.z, 7, 1e-6);
    const vec3 f = glm::normalize(c.target - c.eye);
    EXPECT_NEAR(f.x, -1, 1e-6);
    EXPECT_NEAR(f.z, 0, 1e-6);
    EXPECT_NEAR(c.up.y, 1, 1e-6);
    EXPECT_EQ(c.type, CameraType::perspective);
    EXPECT_FLOAT_EQ(c.fovy, float(0.5 * 180 / kPi));
    EXPECT_EQ(s.image.width, 640);
    EXPECT_EQ(s.image.height, 320);  // 640 / aspectRatio 2
    // The clip planes go to the window_depth AOV's; no zfar: the infinite projection.
    EXPECT_FLOAT_EQ(c.near, 0.1f);
    EXPECT_TRUE(std::isinf(c.far));

    // By the node's name: the orthographic camera, 90° about −x: looking down.
    LoadOptions o = in_process();
    o.camera = "orthonode";
    const Scene so = load_scene(file, o);
    const Camera co = world_camera(so);
    EXPECT_EQ(co.type, CameraType::orthographic);
    EXPECT_EQ(co.height, 3.f);  // 2·ymag
    EXPECT_EQ(so.image.height, 320);  // 640 · ymag/xmag
    EXPECT_NEAR(co.eye.y, 5, 1e-6);
    EXPECT_NEAR(glm::normalize(co.target - co.eye).y, -1, 1e-6);
    EXPECT_NEAR(co.up.z, -1, 1e-6);
    EXPECT_FLOAT_EQ(co.near, 0.1f);
    EXPECT_FLOAT_EQ(co.far, 9.f);

    // The image's own height wins, with a warning.
    o.camera = "persp";
    o.overrides = {"image.height=480"};
    const Scene sw = load_scene(file, o);
    EXPECT_EQ(sw.image.height, 480);
    EXPECT_TRUE(has_warning(sw, "differs from the image's 640x480")) << all_warnings(sw);
}

// KHR lights: colour × intensity, positions and directions from their
// nodes, the spot's cone angles and the range.
TEST(GltfScene, KhrLightsBecomeGlanzLights) {
    TempDir dir;
    GltfWriter w;
    w.node({{"mesh", add_floor_mesh(w, -1)}});
    w.light({{"type", "point"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 8.0}, {"range", 4.0}});
    w.light({{"type", "spot"}, {"intensity", 3.0}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.6}}}});
    w.light({{"type", "directional"}, {"intensity", 2.0}});
    const double h = std::sqrt(0.5);
    w.node({{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    const int spot = w.node({{"translation", {0, 0, 1}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}}, false);
    w.node({{"translation", {0, 3, 0}}, {"rotation", {-h, 0, 0, h}}, {"children", {spot}}});  // −z → −y
    w.node({{"rotation", {0, h, 0, h}}, {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}});  // −z → −x
    const Scene s = load_scene(w.write(dir.path(), "lights"), in_process());
    ASSERT_EQ(s.lights.size(), 3u);
    const auto& p = std::get<PointLight>(s.lights[0]);
    EXPECT_EQ(p.intensity, Color(8.f, 4.f, 2.f));
    EXPECT_EQ(p.range, 4.f);
    EXPECT_EQ(to_world(s, p.position), vec3(1, 2, 3));
    const auto& sp = std::get<SpotLight>(s.lights[1]);
    EXPECT_TRUE(sp.smooth_cone);
    EXPECT_FLOAT_EQ(sp.cos_inner, float(std::cos(0.2)));
    EXPECT_FLOAT_EQ(sp.cutoff_versine, float(1 - std::cos(0.6)));
    EXPECT_EQ(sp.exponent, 0.f);
    EXPECT_EQ(sp.range, 0.f);
    // −90° about x takes the child's (0, 0, 1) to (0, 1, 0) and −z to −y.
    const vec3 sw = to_world(s, sp.position);
    EXPECT_NEAR(sw.x, 0, 1e-6);
    EXPECT_NEAR(sw.y, 4, 1e-6);
    EXPECT_NEAR(sw.z, 0, 1e-6);
    EXPECT_NEAR(sp.direction.y, -1, 1e-6);
    const auto& d = std::get<DirectionalLight>(s.lights[2]);
    EXPECT_EQ(d.intensity, Color(2.f));
    EXPECT_NEAR(d.direction.x, -1, 1e-6);
}

// A glTF scene with a camera and KHR lights renders bit for bit as the same
// scene written by hand: the quad shape, diffuse = baseColor/π, the lights
// in glanz's keys (angles in degrees through the same cosines).
TEST(GltfScene, RendersAsTheSameSceneWrittenByHand) {
    TempDir dir;
    GltfWriter w;
    w.j["materials"] = {{{"name", "floor"}, {"doubleSided", true},
                         {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.6, 0.4, 1.0}}, {"metallicFactor", 0.0}}}}};
    w.node({{"mesh", add_floor_mesh(w, 0)}});
    w.j["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"aspectRatio", 1.5}, {"znear", 0.01}}}}};
    w.node({{"camera", 0}, {"translation", {0, 1, 3}}});
    w.light({{"type", "point"}, {"color", {1.0, 0.9, 0.8}}, {"intensity", 3.0}, {"range", 2.5}});
    w.light({{"type", "spot"}, {"intensity", 5.0}, {"spot", {{"innerConeAngle", 0.3}, {"outerConeAngle", 0.7}}}});
    w.light({{"type", "directional"}, {"color", {0.2, 0.3, 0.4}}, {"intensity", 1.5}});
    const double h = std::sqrt(0.5);
    w.node({{"translation", {0.5, 0.75, 0.25}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    w.node({{"translation", {-0.5, 1.5, 0}}, {"rotation", {-h, 0, 0, h}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    w.node({{"rotation", {-h, 0, 0, h}}, {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}});
    const fs::path file = w.write(dir.path(), "scene");

    const float bc[3] = {0.8f, 0.6f, 0.4f};
    const std::string diffuse = "[" + num(bc[0] / kPi) + ", " + num(bc[1] / kPi) + ", " + num(bc[2] / kPi) + "]";
    const std::string json = R"({
      "camera": {"eye": [0, 1, 3], "target": [0, 1, 2], "up": [0, 1, 0], "fovy": )" + num(0.9 * 180 / kPi) + R"(},
      "image": {"width": 640, "height": 427},
      "materials": {"floor": {"diffuse": )" + diffuse + R"(, "specular": 0}},
      "objects": [{"shape": "quad", "corner": [-1, 0, 1], "edge1": [2, 0, 0], "edge2": [0, 0, -2], "material": "floor",
                   "terminator": "offset"}],
      "lights": [
        {"type": "point", "position": [0.5, 0.75, 0.25], "intensity": [3, )" + num(0.9 * 3.0) + ", " + num(0.8 * 3.0) + R"(], "range": 2.5},
        {"type": "spot", "position": [-0.5, 1.5, 0], "direction": [0, -1, 0], "cutoff": )" + num(0.7 * 180 / kPi) +
                             R"(, "inner": )" + num(0.3 * 180 / kPi) + R"(, "intensity": 5},
        {"type": "directional", "direction": [0, -1, 0], "intensity": [)" + num(0.2 * 1.5) + ", " + num(0.3 * 1.5) + ", " +
                             num(0.4 * 1.5) + R"(]}
      ]
    })";
    const Scene from_gltf = load_scene(file, in_process());
    const Scene by_hand = scene_from_json(json, in_process(), dir.path());
    ASSERT_EQ(from_gltf.image.height, 427);  // 640 / 1.5, rounded
    const Film a = render_scene(from_gltf), b = render_scene(by_hand);
    ASSERT_EQ(a.color.size(), b.color.size());
    EXPECT_EQ(std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(Color)), 0);
    // Lit at all: the three lights reach the floor.
    double sum = 0;
    for (const Color& c : a.color) sum += c.r;
    EXPECT_GT(sum, 1000);
}

// Bad files and a bad --camera through the command line: exit status 2 and
// a message naming the file and the thing that is wrong.
TEST(GltfScene, BadInputIsAnInputErrorNamingIt) {
    TempDir dir;
    auto render = [&](const fs::path& file, const std::string& more = "") {
        return run_glanz("render " + quoted(file) + " -o " + quoted(dir / "out.exr") + " --quiet " + more);
    };
    auto expect_error = [&](const CliResult& r, const std::vector<std::string>& parts) {
        EXPECT_EQ(r.exit_code, 2) << r.err;
        for (const std::string& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << p << "\n" << r.err;
    };
    auto good = [&] {
        GltfWriter w;
        w.node({{"mesh", add_floor_mesh(w, -1)}});
        return w;
    };
    {  // a missing buffer
        GltfWriter w = good();
        const fs::path f = w.write(dir.path(), "missing");
        fs::remove(dir / "missing.bin");
        expect_error(render(f), {f.string(), "buffers[0]", "missing.bin"});
    }
    {  // an index past the vertices, and a node's mesh that does not exist
        GltfWriter w = good();
        const std::uint32_t bad[3] = {0, 1, 9};
        w.j["meshes"][0]["primitives"][0]["indices"] = w.accessor(bad, 12, 3, 5125, "SCALAR");
        const fs::path f = w.write(dir.path(), "index");
        expect_error(render(f), {f.string(), "meshes[0].primitives[0].indices", "index 9 in", "out of range"});
        GltfWriter v = good();
        v.node({{"mesh", 5}});
        const fs::path g = v.write(dir.path(), "nomesh");
        expect_error(render(g), {g.string(), "nodes[1].mesh: refers to meshes[5], which does not exist"});
    }
    {  // required extensions glanz lacks
        GltfWriter w = good();
        w.j["extensionsUsed"] = w.j["extensionsRequired"] = {"KHR_unknown_thing"};
        const fs::path f = w.write(dir.path(), "ext");
        expect_error(render(f), {f.string(), "extensionsRequired: KHR_unknown_thing is required, but glanz does not support it"});
        // Draco is decoded: requiring it is no error, even where no primitive uses it.
        w.j["extensionsUsed"] = w.j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
        const fs::path g = w.write(dir.path(), "draco");
        const CliResult r = render(g);
        EXPECT_EQ(r.exit_code, 0) << r.err;
    }
    {  // a node cycle
        GltfWriter w = good();
        w.j["nodes"][0]["children"] = {1};
        w.node({{"children", {0}}}, false);
        const fs::path f = w.write(dir.path(), "cycle");
        expect_error(render(f), {f.string(), "nodes[0]: is its own ancestor"});
    }
    {  // --camera: an unknown name and index list the cameras there are
        GltfWriter w = good();
        w.j["cameras"] = {{{"type", "perspective"}, {"name", "Main"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.01}}}}};
        w.node({{"camera", 0}, {"translation", {0, 1, 4}}});
        const fs::path f = w.write(dir.path(), "cam");
        expect_error(render(f, "--camera Side"),
                     {"--camera Side on " + f.string(), "camera.name: no camera or camera node named \"Side\"", "0 \"Main\""});
        expect_error(render(f, "--camera 3"), {"--camera 3 on " + f.string(), "camera.index: no camera with index 3", "0 \"Main\""});
        const fs::path json = dir / "plain.json";
        write_text(json, R"({"camera": {"eye": [0, 0, 5]}})");
        expect_error(render(json, "--camera 0"), {"--camera 0 on " + json.string(), "does not come from a glTF file"});
        EXPECT_EQ(render(f, "--camera Main").exit_code, 0);
    }
    if (fs::exists(samples)) {
        expect_error(render(samples / "MissingBin/BoxTextured.gltf"), {"MissingBin/BoxTextured.gltf", "buffers[0]", "BoxTextured0.bin"});
        expect_error(render(samples / "IndexOutOfRange/IndexOutOfRange.gltf"), {"IndexOutOfRange.gltf", "out of range"});
        expect_error(render(samples / "RecursiveNodes/RecursiveNodes.gltf"), {"RecursiveNodes.gltf", "its own ancestor"});
    }
}

// A glTF file given as the scene is the place of its own problems: the
// scene made of it (gltf_scene_json) has no fields the user wrote, so a
// message names the file and the place in it, as a scene file's does. The
// same file named by a scene file's field keeps that field in front.
TEST(GltfScene, AFileGivenAsTheSceneIsThePlaceOfItsProblems) {
    TempDir dir;
    GltfWriter w;
    w.node({{"mesh", add_floor_mesh(w, -1)}});
    w.node({{"mesh", 5}});
    const fs::path f = w.write(dir.path(), "nomesh");
    const std::string what = "nodes[1].mesh: refers to meshes[5], which does not exist";
    const CliResult r = run_glanz("render " + quoted(f) + " -o " + quoted(dir / "out.exr") + " --quiet");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "glanz: error: " + f.string() + ": " + what + "\n");
    for (const char* field : {"camera", "objects", "lights"}) {
        SCOPED_TRACE(field);
        const fs::path json = dir / "scene.json";
        const std::string name = f.filename().string();
        const std::string scene = std::string(field) == "camera" ? R"({"camera": {"gltf": ")" + name + R"("}})"
                                  : std::string(field) == "objects"
                                      ? R"({"objects": [{"shape": "gltf", "file": ")" + name + R"("}]})"
                                      : R"({"lights": [{"type": "gltf", "file": ")" + name + R"("}]})";
        write_text(json, scene);
        const std::string at = std::string(field) == "camera" ? "camera.gltf" : std::string(field) + "[0].file";
        const CliResult j = run_glanz("render " + quoted(json) + " -o " + quoted(dir / "out.exr") + " --quiet");
        EXPECT_EQ(j.exit_code, 2);
        EXPECT_EQ(j.err, "glanz: error: " + json.string() + ": " + at + ": glTF " + f.string() + ": " + what + "\n");
    }
    // The file's own warnings, and one that a missing scene file gets.
    const std::string e = (dir / "empty.gltf").string();
    write_text(e, R"({"asset": {"version": "2.0"}})");
    const Scene s = load_scene(e, in_process());
    EXPECT_TRUE(has_warning(s, e + ": the file has no camera and no triangles: glanz's default camera is used")) << all_warnings(s);
    EXPECT_TRUE(has_warning(s, e + ": the file has no KHR_lights_punctual lights: a directional light of intensity π "
                               "along the view direction is used"))
        << all_warnings(s);
    const CliResult m = run_glanz("render " + quoted(dir / "none.gltf") + " -o " + quoted(dir / "out.exr") + " --quiet");
    EXPECT_EQ(m.exit_code, 2);
    EXPECT_EQ(m.err, "glanz: error: " + (dir / "none.gltf").string() + ": scene file not found\n");
}

// A texture, image or sampler reference past its array is an input error
// naming the file and the JSON path, as a material's is, whether glanz
// applies the map or not; the same file with the references in range loads.
TEST(GltfScene, TextureReferencesPastTheirArraysAreInputErrors) {
    TempDir dir;
    auto expect_error = [&](GltfWriter w, const std::string& name, const std::string& part) {
        SCOPED_TRACE(name);
        const fs::path f = w.write(dir.path(), name);
        const CliResult r = run_glanz("render " + quoted(f) + " -o " + quoted(dir / "out.exr") + " --quiet --set image.width=8");
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_EQ(r.err, "glanz: error: " + f.string() + ": " + part + "\n");
    };
    GltfWriter w;
    w.node({{"mesh", add_floor_mesh(w, 0)}});
    w.j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 4}}}}}}};
    expect_error(w, "base", "materials[0].pbrMetallicRoughness.baseColorTexture.index: refers to textures[4], which does not exist");
    w.j["images"] = {{{"uri", "t.png"}}};
    w.j["samplers"] = {{{"wrapS", 10497}}};
    w.j["textures"] = {{{"source", 0}, {"sampler", 0}}};
    w.j["materials"] = {{{"normalTexture", {{"index", 1}}}}};
    expect_error(w, "normal", "materials[0].normalTexture.index: refers to textures[1], which does not exist");
    w.j["materials"] = {{{"pbrMetallicRoughness", {{"metallicRoughnessTexture", {{"index", 0}}}}}}};
    GltfWriter v = w;
    v.j["textures"][0]["source"] = 3;
    expect_error(v, "source", "textures[0].source: refers to images[3], which does not exist");
    v = w;
    v.j["textures"][0]["sampler"] = 2;
    expect_error(v, "sampler", "textures[0].sampler: refers to samplers[2], which does not exist");
    // An image in a buffer view that does not exist: the message names the file too.
    v = w;
    v.j["images"] = {{{"bufferView", 7}, {"mimeType", "image/png"}}};
    expect_error(v, "view", "images[0].bufferView: refers to bufferViews[7], which does not exist");

    const Scene s = load_scene(w.write(dir.path(), "good"), in_process());
    EXPECT_EQ(triangle_count(s), 2u);
    EXPECT_TRUE(has_warning(s, "texture maps are not applied (glanz applies diffuse colour maps only): material "
                               "good.gltf:materials[0] (metallicRoughnessTexture textures[0] (t.png))"))
        << all_warnings(s);
}

// A camera's numbers outside the spec's bounds are input errors naming the
// camera, given or not as tinygltf reads them (a 0 for an absent
// aspectRatio or zfar); an aspect far from 1 is refused with its real
// numbers, not an overflowed height; the aspects in range set the height.
TEST(GltfScene, CameraNumbersOutsideTheSpecAreInputErrors) {
    TempDir dir;
    auto file = [&](const std::string& name, const Json& camera) {
        GltfWriter w;
        w.node({{"mesh", add_floor_mesh(w, -1)}});
        w.j["cameras"] = {camera};
        w.node({{"camera", 0}, {"translation", {0, 1, 4}}});
        return w.write(dir.path(), name);
    };
    auto persp = [](Json more) {
        Json p = {{"yfov", 0.8}, {"znear", 0.01}};
        p.update(more);
        return Json{{"type", "perspective"}, {"perspective", p}};
    };
    auto ortho = [](double xmag, double ymag, double znear, double zfar) {
        return Json{{"type", "orthographic"}, {"orthographic", {{"xmag", xmag}, {"ymag", ymag}, {"znear", znear}, {"zfar", zfar}}}};
    };
    const struct {
        const char* name;
        Json camera;
        std::string part;
    } cases[] = {
        {"aspect0", persp({{"aspectRatio", 0}}), "cameras[0].perspective.aspectRatio: must be a positive number, got 0"},
        {"aspectneg", persp({{"aspectRatio", -1.5}}), "cameras[0].perspective.aspectRatio: must be a positive number, got -1.5"},
        {"aspecttext", persp({{"aspectRatio", "wide"}}), "cameras[0].perspective.aspectRatio: must be a positive number, got \"wide\""},
        {"znear0", persp({{"znear", 0}}), "cameras[0].perspective.znear: must be positive"},
        {"zfar0", persp({{"zfar", 0}}), "cameras[0].perspective.zfar: must be greater than znear (0.01), got 0"},
        {"zfarnear", persp({{"zfar", 0.001}}), "cameras[0].perspective.zfar: must be greater than znear (0.01), got 0.001"},
        {"orthozfar", ortho(1, 1, 2, 2), "cameras[0].orthographic.zfar: must be greater than znear"},
        {"orthoznear", ortho(1, 1, -1, 2), "cameras[0].orthographic.znear: must not be negative"},
        {"aspecttiny", persp({{"aspectRatio", 1e-30}}), "camera: the glTF camera's aspect 1e-30 makes an image of 32 by 3.2e+31 pixels: set image.height"},
        {"aspecthuge", ortho(1e15, 1e-15, 0, 1), "camera: the glTF camera's aspect 1e+30 makes an image of 32 by 3.2e-29 pixels: set image.height"},
        {"aspecttall", persp({{"aspectRatio", 1e-4}}), "camera: the glTF camera's aspect 0.0001 makes an image of 32 by 320000 pixels: set image.height"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const fs::path f = file(c.name, c.camera);
        const CliResult r = run_glanz("info " + quoted(f) + " --set image.width=32");
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find(c.part), std::string::npos) << r.err;
    }
    // In range: the height is width / aspect, rounded; 1e-3 at 32 wide is 32000 high.
    for (const auto& [aspect, height] : {std::pair{0.5, 64}, {1.5, 21}, {1e-3, 32000}}) {
        LoadOptions o = in_process();
        o.overrides = {"image.width=32"};
        const Scene s = load_scene(file("fine", persp({{"aspectRatio", aspect}, {"zfar", 50}})), o);
        EXPECT_EQ(s.image.height, height) << aspect;
        EXPECT_FLOAT_EQ(world_camera(s).far, 50.f);
    }
}

// A glTF inside a scene file: the object, the camera and the lights forms.
TEST(GltfScene, SceneFileFormsBringMeshesCameraAndLights) {
    TempDir dir;
    GltfWriter w;
    w.j["materials"] = {{{"name", "m"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}, {"metallicFactor", 0.0}}}}};
    w.node({{"mesh", add_floor_mesh(w, 0)}});
    w.j["cameras"] = {{{"type", "perspective"}, {"name", "A"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.01}}}}};
    w.node({{"camera", 0}, {"translation", {0, 2, 2}}});
    w.light({{"type", "point"}, {"intensity", 2.0}});
    w.node({{"translation", {0, 1, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    w.write(dir.path(), "part");
    const Scene s = scene_from_json(R"({
      "camera": {"gltf": "part.gltf", "name": "A"},
      "objects": [{"shape": "gltf", "file": "part.gltf", "translate": [0, 0, -1]},
                  {"shape": "gltf", "file": "part.gltf", "two_sided": true}],
      "lights": [{"type": "ambient", "intensity": 0.1}, {"type": "gltf", "file": "part.gltf", "shadows": false}]
    })", in_process(), dir.path());
    EXPECT_EQ(triangle_count(s), 4u);
    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_FALSE(s.meshes[0].two_sided);  // the material is not doubleSided
    EXPECT_TRUE(s.meshes[1].two_sided);
    EXPECT_NEAR(to_world(s, s.meshes[0].positions[0]).z, 0, 1e-6);  // (−1, 0, 1) moved by −1 in z
    EXPECT_FLOAT_EQ(s.materials[s.meshes[0].material].diffuse.r, float(0.5 / kPi));
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_FALSE(std::get<PointLight>(s.lights[1]).shadows);
    EXPECT_NEAR(world_camera(s).eye.y, 2, 1e-6);
    EXPECT_EQ(s.image.height, 480);  // no aspectRatio in the file: the image's default
}

// tinygltf on the fuzz corpus' glTF files and the samples that are broken:
// each loads or is an input error, in this process (no crash).
TEST(GltfScene, FuzzCorpusAndBrokenSamplesAreReadOrRejected) {
    std::vector<fs::path> files;
    for (const char* d : {"tests/fuzz/corpus_mesh", "tests/fuzz/assimp_crashes", "tests/fuzz/inputs"}) {
        const fs::path dir = fs::path(GLANZ_SOURCE_DIR) / d;
        if (!fs::exists(dir)) continue;
        for (const auto& e : fs::recursive_directory_iterator(dir))
            if (e.is_regular_file()) files.push_back(e.path());
    }
    if (fs::exists(samples))
        for (const auto& e : fs::recursive_directory_iterator(samples))
            if (e.is_regular_file() && is_gltf_path(e.path())) files.push_back(e.path());
    int read = 0, rejected = 0;
    for (const fs::path& f : files) {
        try {
            (void)import_gltf_in_process(f, "fuzz");
            ++read;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("fuzz: "), std::string::npos) << f;
            ++rejected;
        }
    }
    EXPECT_GT(read, 10);
    EXPECT_GT(rejected, 5);
}

// A scene file with "conventions": "gltf" written in glTF's terms (the
// baseColor as `diffuse`, candela as `intensity`, no cone angles, no
// sidedness) lights as the glTF file does: one-sided surfaces, the 1/π of
// the diffuse BRDF, inverse-square lights, the spot's default cone. The
// camera sees the back of a panel that the lights face, which only a
// one-sided surface leaves black, and the floor in both lights' cones.
TEST(GltfScene, GltfConventionsSceneRendersAsTheGltfFile) {
    TempDir dir;
    GltfWriter w;
    w.j["materials"] = {{{"name", "floor"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.6, 0.4, 1.0}}}}}};
    w.node({{"mesh", add_floor_mesh(w, 0)}});
    // The panel: corner (-0.8, 0.3, -0.6), edges (0, 0.8, 0) and (1, 0, 0), facing −z; no material (white).
    const int pos = w.floats3({-0.8f, 0.3f, -0.6f, -0.8f, 1.1f, -0.6f, 0.2f, 1.1f, -0.6f, 0.2f, 0.3f, -0.6f});
    const int nrm = w.floats3({0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1});
    const int ind = w.indices({0, 1, 2, 0, 2, 3});
    const Json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", ind}};
    w.j["meshes"].push_back({{"primitives", {prim}}});
    w.node({{"mesh", int(w.j["meshes"].size()) - 1}});
    w.j["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"aspectRatio", 4.0 / 3.0}, {"znear", 0.01}}}}};
    w.node({{"camera", 0}, {"translation", {0, 1.5, 3}}});
    w.light({{"type", "point"}, {"color", {1.0, 0.9, 0.8}}, {"intensity", 3.0}});
    w.light({{"type", "spot"}, {"intensity", 5.0}, {"spot", Json::object()}});
    const double h = std::sqrt(0.5);
    w.node({{"translation", {0.5, 0.75, 0.25}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    w.node({{"translation", {-0.3, 2.0, 0.2}}, {"rotation", {-h, 0, 0, h}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    LoadOptions o = in_process();
    o.overrides = {"image.width=64"};
    const Scene from_gltf = load_scene(w.write(dir.path(), "conv"), o);

    const std::string json = R"({
      "conventions": "gltf",
      "camera": {"eye": [0, 1.5, 3], "target": [0, 1.5, 2], "up": [0, 1, 0], "fovy": )" + num(0.9 * 180 / kPi) + R"(},
      "image": {"width": 64, "height": 48},
      "materials": {"floor": {"diffuse": [0.8, 0.6, 0.4]}},
      "objects": [{"shape": "quad", "corner": [-1, 0, 1], "edge1": [2, 0, 0], "edge2": [0, 0, -2], "material": "floor"},
                  {"shape": "quad", "corner": [-0.8, 0.3, -0.6], "edge1": [0, 0.8, 0], "edge2": [1, 0, 0]}],
      "lights": [
        {"type": "point", "position": [0.5, 0.75, 0.25], "intensity": [3, )" + num(0.9 * 3.0) + ", " + num(0.8 * 3.0) + R"(]},
        {"type": "spot", "position": [-0.3, 2, 0.2], "direction": [0, -1, 0], "intensity": 5}
      ]
    })";
    const Scene by_hand = scene_from_json(json, in_process(), dir.path());
    ASSERT_EQ(from_gltf.image.height, 48);
    const Film a = render_scene(from_gltf), b = render_scene(by_hand);
    ASSERT_EQ(a.color.size(), b.color.size());
    // The colours differ only by the rounding of baseColor/π (from the
    // file's double or from the float colour: 1 ulp, 6e-8 relative).
    double worst = 0, sum = 0;
    for (std::size_t i = 0; i < a.color.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            const double x = channel(a.color[i], k), y = channel(b.color[i], k);
            worst = std::max(worst, std::abs(x - y) / std::max({std::abs(x), std::abs(y), 1e-30}));
            sum += x;
        }
    std::printf("[ gltf ] conventions scene against the file: max relative difference %.3g\n", worst);
    EXPECT_LE(worst, 1e-6);
    EXPECT_GT(sum, 100);  // lit at all

    // The panel's back (row 34, x 22..32 sees it) is black; the floor point
    // under pixel (44, 46) against the closed form: baseColor/π times each
    // light's I·cos θ/d², the spot's times its smooth cone t² with
    // t = (cos α − cos 45°)/(1 − cos 45°). Both lights are in front of the
    // panel (z > −0.6), as is the point, so nothing shadows it.
    Camera cam;
    cam.eye = vec3(0, 1.5f, 3);
    cam.target = vec3(0, 1.5f, 2);
    cam.fovy = float(0.9 * 180 / kPi);
    auto floor_point = [&](int x, int y) {
        const GlRay r = gl_ray(cam, 64, 48, x + 0.5, y + 0.5);
        return r.origin + r.dir * (-r.origin.y / r.dir.y);
    };
    for (int x = 22; x <= 32; ++x) {
        const GlRay r = gl_ray(cam, 64, 48, x + 0.5, 34.5);
        const double t = (-0.6 - r.origin.z) / r.dir.z;
        const dvec3 p = r.origin + t * r.dir;
        ASSERT_TRUE(p.x > -0.8 && p.x < 0.2 && p.y > 0.3 && p.y < 1.1) << x;
        EXPECT_EQ(b.color[std::size_t(34 * 64 + x)].r, 0.f) << x;
    }
    const dvec3 p = floor_point(44, 46);
    ASSERT_TRUE(p.z > -0.6 && p.z < 1 && std::abs(p.x) < 1);
    auto lambert = [&](dvec3 light, double intensity, double cone) {
        const dvec3 d = light - p;
        return intensity * cone * (d.y / glm::length(d)) / glm::dot(d, d);
    };
    const dvec3 spot(-0.3, 2, 0.2);
    const double cos_alpha = (spot - p).y / glm::length(spot - p);
    const double t = std::clamp((cos_alpha - std::cos(kPi / 4)) / (1 - std::cos(kPi / 4)), 0.0, 1.0);
    const double bc[3] = {0.8, 0.6, 0.4}, ip[3] = {3, 2.7, 2.4};
    for (int k = 0; k < 3; ++k) {
        const double want = bc[k] / kPi * (lambert({0.5, 0.75, 0.25}, ip[k], 1) + lambert(spot, 5, t * t));
        // Float hit points and lighting, a few ulps each: measured 4.9e-7.
        std::printf("[ gltf ] closed form, channel %d: %.9g, relative error %.3g\n", k, want,
                    channel(b.color[std::size_t(46 * 64 + 44)], k) / want - 1);
        EXPECT_NEAR(channel(b.color[std::size_t(46 * 64 + 44)], k), want, 2e-6 * want) << k;
    }
}
