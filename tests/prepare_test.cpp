// prepare(): a Scene built in code gets the same normals, checks and limits
// as one read from a file.
#include "test_util.h"

#include "scene/prepare.h"

#include <cmath>

using namespace glanz;
using namespace glanz::test;

namespace {

// A unit square in z = 0 as two triangles, without normals: the normals
// prepare() averages are exactly +z.
Scene square_scene() {
    Scene s;
    s.path = "code";
    s.image.width = 8;
    s.image.height = 8;
    s.camera.eye = {0, 0, 2};
    s.materials.push_back(Material{});
    Mesh m;
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    m.material = 0;
    s.meshes.push_back(m);
    DirectionalLight d;
    d.direction = {0, 0, -1};
    s.lights.push_back(d);
    return s;
}

}  // namespace

TEST(Prepare, AveragesTheNormalsOfACodeBuiltMesh) {
    Scene s = square_scene();
    prepare(s);
    ASSERT_EQ(s.meshes[0].normals.size(), 4u);
    for (const vec3& n : s.meshes[0].normals) EXPECT_EQ(n, vec3(0, 0, 1));
    EXPECT_TRUE(s.meshes[0].prepared);
    // rd = 0.8 under a unit directional light straight on, no ambient light.
    const Film f = render_scene(s);
    EXPECT_FLOAT_EQ(f.color[f.index(4, 4)].g, 0.8f);
}

TEST(Prepare, FaceRecipeGivesEachTriangleItsOwnVertices) {
    Scene s = square_scene();
    s.meshes[0].normal_recipe.source = NormalSource::face;
    prepare(s);
    EXPECT_EQ(s.meshes[0].positions.size(), 6u);
    EXPECT_EQ(s.meshes[0].normals.size(), 6u);
}

TEST(Prepare, IsIdempotent) {
    Scene s = square_scene();
    prepare(s);
    s.meshes[0].normals[0] = vec3(1, 0, 0);  // prepared meshes keep their normals
    prepare(s);
    EXPECT_EQ(s.meshes[0].normals[0], vec3(1, 0, 0));
}

TEST(Prepare, FileNormalsAreRepairedNotReplaced) {
    Scene s = square_scene();
    Mesh& m = s.meshes[0];
    m.normal_recipe.source = NormalSource::file;
    const vec3 tilted = glm::normalize(vec3(0.1f, 0, 1));
    m.normals = {tilted, tilted, vec3(0.f), vec3(NAN)};
    prepare(s);
    EXPECT_EQ(s.meshes[0].normals[0], tilted);
    EXPECT_EQ(s.meshes[0].normals[2], vec3(0, 0, 1));
    EXPECT_EQ(s.meshes[0].normals[3], vec3(0, 0, 1));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0], "code: meshes[0]: replaced 2 zero or non-finite normals from the file");
}

TEST(Prepare, TrianglesOutOfTheRepresentableRangeAreDroppedAndEmptyMeshesRemoved) {
    Scene s = square_scene();
    s.meshes[0].positions[3] = vec3(1e30f, 0, 0);
    prepare(s);
    EXPECT_EQ(s.meshes[0].triangles.size(), 1u);
    Scene t = square_scene();
    t.meshes[0].positions[0] = vec3(INFINITY, 0, 0);
    prepare(t);
    EXPECT_TRUE(t.meshes.empty());
    EXPECT_EQ(t.warnings.at(0), "code: meshes[0]: skipped 2 triangles outside the representable range");
}

TEST(Prepare, BadIndicesAndLimitsAreInputErrors) {
    Scene s = square_scene();
    s.meshes[0].triangles.push_back({0, 1, 4});
    EXPECT_EQ(input_error_of([&] { prepare(s); }), "code: meshes[0]: a triangle's vertex index is past its 4 positions");
    s = square_scene();
    s.meshes[0].material = 1;
    EXPECT_EQ(input_error_of([&] { prepare(s); }), "code: meshes[0]: material index 1 is not one of the scene's 1 materials");
    s = square_scene();
    EXPECT_EQ(input_error_of([&] { prepare(s, {1}); }), "code: meshes[0]: the scene would have 2 triangles, more than the limit of 1");
    s = square_scene();
    s.meshes[0].emitter = 0;  // light 0 is directional
    EXPECT_EQ(input_error_of([&] { prepare(s); }), "code: meshes[0]: emitter 0 is not an area light of the scene");
    s = square_scene();
    s.image.spp = 2;
    EXPECT_EQ(input_error_of([&] { prepare(s); }), "code: image.spp: must be a square number in [1, 4096], got 2");
    s = square_scene();
    s.image.width = 0;
    EXPECT_EQ(input_error_of([&] { prepare(s); }), "code: image: width and height must be in [1, 32768], got 0×8");
    s = square_scene();
    Sphere sp;
    sp.radius = -1;
    s.spheres.push_back(sp);
    EXPECT_EQ(input_error_of([&] { prepare(s); }), "code: spheres[0]: needs a finite centre and a radius > 0");
}

TEST(Prepare, TheLoaderPreparesWhatItReads) {
    // The same square from JSON: prepared, with the same normals.
    const Scene s = scene_from_json(R"({"objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0],
        "edge2": [0, 2, 0], "normals": "average"}]})");
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_TRUE(s.meshes[0].prepared);
    for (const vec3& n : s.meshes[0].normals) EXPECT_EQ(n, vec3(0, 0, 1));
}
