// glanz's own OBJ reader (scene/obj_reader.h): Debian's assimp-testmodels
// and hand-written files against Assimp's reading of the same files (the
// same meshes, bits, materials), the files it leaves to Assimp, and the
// errors, through the command line: exit 2, naming the file and the line.
#include "scene/mesh_import.h"
#include "scene/obj_reader.h"
#include "ci_skip.h"
#include "test_util.h"

#include <cstring>
#include <random>

namespace glanz::test {
namespace {

const std::string where = "s.json: objects[0].file";
const fs::path models = "/usr/share/assimp/models/OBJ";

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_color(const Color& a, const Color& b) { return std::memcmp(&a, &b, sizeof(Color)) == 0; }

// Everything of the result that the scene reads, to the bit.
void expect_same(const ImportedFile& ours, const ImportedFile& theirs) {
    ASSERT_EQ(ours.meshes.size(), theirs.meshes.size());
    for (std::size_t i = 0; i < ours.meshes.size(); ++i) {
        SCOPED_TRACE("mesh " + std::to_string(i));
        const Mesh &a = ours.meshes[i].mesh, &b = theirs.meshes[i].mesh;
        EXPECT_EQ(ours.meshes[i].material_slot, theirs.meshes[i].material_slot);
        EXPECT_EQ(a.positions.size(), b.positions.size());
        EXPECT_TRUE(same_bits(a.positions, b.positions));
        EXPECT_TRUE(same_bits(a.normals, b.normals));
        EXPECT_TRUE(same_bits(a.uvs, b.uvs));
        EXPECT_EQ(a.triangles.size(), b.triangles.size());
        EXPECT_TRUE(same_bits(a.triangles, b.triangles));
    }
    ASSERT_EQ(ours.materials.size(), theirs.materials.size());
    for (std::size_t i = 0; i < ours.materials.size(); ++i) {
        const Material &a = ours.materials[i], &b = theirs.materials[i];
        SCOPED_TRACE("material " + b.name);
        EXPECT_EQ(a.name, b.name);
        EXPECT_TRUE(same_color(a.ambient, b.ambient));
        EXPECT_TRUE(same_color(a.diffuse, b.diffuse));
        EXPECT_TRUE(same_color(a.specular, b.specular));
        EXPECT_EQ(a.shininess, b.shininess);
        EXPECT_EQ(a.diffuse_texture, b.diffuse_texture);
    }
    EXPECT_EQ(ours.textures, theirs.textures);
    EXPECT_EQ(ours.skipped_nonfinite, theirs.skipped_nonfinite);
    EXPECT_EQ(ours.skipped_non_triangles, theirs.skipped_non_triangles);
}

// The file is read by glanz's reader, and as Assimp reads it.
void expect_as_assimp(const fs::path& file) {
    SCOPED_TRACE(file.string());
    const std::optional<ImportedFile> ours = read_obj(file, where);
    ASSERT_TRUE(ours.has_value()) << "left to Assimp";
    expect_same(*ours, import_with_assimp(file, where));
    // The importer takes this reader for the file.
    expect_same(import_mesh_file(file, where), *ours);
}

TEST(ObjReader, NumbersAreAssimpsBits) {
    EXPECT_EQ(obj_number("1.5"), 1.5f);
    EXPECT_EQ(obj_number("-0.25"), -0.25f);
    EXPECT_EQ(obj_number("+2"), 2.f);
    EXPECT_EQ(obj_number("1e3"), 1000.f);
    EXPECT_EQ(obj_number("1.25E-2"), 1.25f * std::pow(10.f, -2.f));  // not the float nearest to 0.0125
    EXPECT_NE(obj_number("1.25E-2"), 0.0125f);
    EXPECT_EQ(obj_number("1e"), 1.f);
    EXPECT_EQ(obj_number(".5"), 0.5f);
    EXPECT_EQ(obj_number("3."), 3.f);
    EXPECT_EQ(obj_number("0,5"), 0.5f);  // Assimp takes a comma for the point
    EXPECT_TRUE(std::signbit(*obj_number("-0")));
    for (const char* bad : {"", "-", "nan", "inf", "-Inf", "1e39", "1.5x", "x", "--1", "12345678901234567890"})
        EXPECT_FALSE(obj_number(bad).has_value()) << bad;
}

TEST(ObjReader, RandomCoordinatesGiveAssimpsBits) {
    TempDir dir;
    std::mt19937 rng(7);
    std::string text;
    char buf[128];
    std::uniform_real_distribution<double> d(-100, 100);
    const char* const formats[] = {"%.6f", "%.9g", "%.3e", "%.17g", "%.2f"};
    for (int i = 0; i < 3000; ++i) {
        const char* f = formats[i % 5];
        std::string line = "v";
        for (int k = 0; k < 3; ++k) {
            std::snprintf(buf, sizeof buf, f, d(rng) * (k == 2 ? 1e-3 : 1));
            line += std::string(" ") + buf;
        }
        text += line + "\n";
    }
    for (int i = 0; i < 1000; ++i) text += "f " + std::to_string(3 * i + 1) + " " + std::to_string(3 * i + 2) + " " + std::to_string(3 * i + 3) + "\n";
    write_text(dir / "r.obj", text);
    expect_as_assimp(dir / "r.obj");
}

TEST(ObjReader, AssimpTestModelsGiveWhatAssimpGives) {
    if (!fs::exists(models)) SKIP_WITHOUT("assimp-testmodels", models);
    std::set<std::string> read;
    for (const auto& e : fs::directory_iterator(models)) {
        if (e.path().extension() != ".obj") continue;
        const std::string name = e.path().filename().string();
        SCOPED_TRACE(name);
        std::optional<ImportedFile> ours;
        try {
            ours = read_obj(e.path(), where);
        } catch (const InputError& err) {
            // Both readers refuse it.
            EXPECT_NE(input_error_of([&] { import_with_assimp(e.path(), where); }), "") << err.what();
            continue;
        }
        if (!ours) continue;  // left to Assimp
        read.insert(name);
        expect_same(*ours, import_with_assimp(e.path(), where));
    }
    // The files this reader must take itself: groups, materials with
    // textures, polygons, every corner form.
    for (const char* name : {"spider.obj", "WusonOBJ.obj", "box.obj", "cube_usemtl.obj", "concave_polygon.obj",
                             "multiple_spaces.obj", "regr_3429812.obj",
                             "box_without_lineending.obj", "box_longline.obj"})
        EXPECT_TRUE(read.count(name)) << name << " was left to Assimp";
}

struct Case {
    const char* name;
    const char* obj;
    const char* mtl;  // nullptr: no MTL file
};

const Case hand_written[] = {
    {"triangle", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", nullptr},
    {"quads and polygons",
     "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 3 0.5 0\n"
     "f 1 2 3 4\nf 2 5 6 3\nf 5 7 6 3 2\n",
     nullptr},
    {"negative indices",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nvn 0 0 1\nf -3//-1 -2//1 -1//-1\n"
     "vt 0 0\nvt 1 0\nvt 1 1\nf -4/-3 -3/-2 -2/-1\n",
     nullptr},
    {"missing normals beside normals",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nvn 0 0 -1\n"
     "g with\nf 1//1 2//1 3//2\ng without\nf 2 4 3\n",
     nullptr},
    {"every corner form",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1 0.5\nvn 0 0 1\n"
     "f 1/1/1 2/2/1 3/3/1\nf 2/2 4/1 3/3\nf 2//1 4//1 3//1\nf 1 2 4\n",
     nullptr},
    {"forward references and shared corners",
     "vn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n", nullptr},
    {"welding: repeated coordinates, minus zero",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv -0 0 0\nf 1 2 3\nf 4 3 5\nf 5 2 3\n", nullptr},
    {"materials",
     "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
     "usemtl red\nf 1/1 2/2 3/3\nusemtl wood\nf 2/2 4/1 3/3\nusemtl red\nf 1/1 4/2 3/3\n"
     "usemtl undefined\nf 1/1 2/2 4/3\n",
     "# two materials\nnewmtl red\nKa 0.1 0.2 0.3\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 20\nd 1\nillum 2\n\n"
     "newmtl wood\nKd 0.8 0.6 -0.4\nNs -3\nmap_Kd tex\\wood.png\nNi 1.5\nKe 0 0 0\nTr 0\n"},
    {"faces before any usemtl take the last material of the library",
     "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\ng a\nf 1 2 3\ng b\nusemtl first\nf 1 3 2\n",
     "newmtl first\nKd 0.1 0.1 0.1\nnewmtl second\nKd 0.2 0.2 0.2\n"},
    {"objects and groups, revisited",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\n"
     "o first\nusemtl a\nf 1 2 3\no second\nusemtl b\nf 2 4 3\no first\nf 1 2 4\n"
     "g g1\nusemtl a\nf 1//1 2//1 3//1\ng g2\nf 3 2 1\ng g1\nusemtl b\nf 4 3 2\ns 1\nf 1 3 4\ns off\n",
     nullptr},
    {"layouts of one material: Assimp's order (normals before uvs), not the file's",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
     "g uvs\nf 1/1 2/2 3/3\ng normals\nf 1//1 2//1 3//1\ng both\nf 3/3/1 2/2/1 1/1/1\ng none\nf 3 2 1\n",
     nullptr},
    {"a library after the object: its new materials go to the mesh being built",
     "o a\nmtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "newmtl first\nKd 0.1 0.1 0.1\nnewmtl second\nKd 0.2 0.2 0.2\n"},
    {"a revisited object takes its new meshes before later objects",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\no A\nusemtl m\nf 1 2 3\no C\nf 2 4 3\nusemtl n\nf 1 2 4\no A\nusemtl m\nf 1 3 4\n",
     nullptr},
    {"usemtl before any object", "usemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl b\nf 3 2 1\n", nullptr},
    {"spaces, tabs, CRLF and no final line end", "v\t0 0  0\r\nv 1 0 0\r\n\r\nv 0 1 0\r\n# c\r\nf 1  2\t3", nullptr},
    {"texture coordinates and normals defined after their faces",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\ng uvs\nf 1/1 2/2 3/3\ng normals\nf 1//1 3//1 2//1\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n", nullptr},
};

TEST(ObjReader, HandWrittenFilesGiveWhatAssimpGives) {
    for (const Case& c : hand_written) {
        SCOPED_TRACE(c.name);
        TempDir dir;
        write_text(dir / "h.obj", c.obj);
        if (c.mtl) write_text(dir / "m.mtl", c.mtl);
        expect_as_assimp(dir / "h.obj");
    }
}

// What the hand-written files hold, checked by value (not only as Assimp
// gives it): fans, welding, negative indices, the materials.
TEST(ObjReader, HandWrittenFilesHoldTheExpectedValues) {
    TempDir dir;
    write_text(dir / "h.obj", hand_written[1].obj);
    std::optional<ImportedFile> f = read_obj(dir / "h.obj", where);
    ASSERT_TRUE(f.has_value());
    ASSERT_EQ(f->meshes.size(), 1u);
    const Mesh& q = f->meshes[0].mesh;
    // 2 + 2 + 3 triangles, fans around each polygon's first vertex.
    ASSERT_EQ(q.triangles.size(), 7u);
    EXPECT_EQ(q.triangles[0], uvec3(0, 1, 2));
    EXPECT_EQ(q.triangles[1], uvec3(0, 2, 3));
    EXPECT_EQ(q.triangles[4], uvec3(4, 6, 5));  // 5 7 6: fan around the file's vertex 5
    EXPECT_EQ(q.positions.size(), 7u);
    EXPECT_TRUE(q.normals.empty());

    write_text(dir / "h.obj", hand_written[2].obj);
    f = read_obj(dir / "h.obj", where);
    ASSERT_TRUE(f.has_value());
    // One mesh: the faces without normals or uvs get zeros, as from Assimp.
    ASSERT_EQ(f->meshes.size(), 1u);
    const Mesh& n = f->meshes[0].mesh;
    ASSERT_EQ(n.positions.size(), 8u);  // v 1 of the first face and v 1/vt 1 (0, 0) of the last weld
    EXPECT_EQ(n.positions[5], vec3(1, 1, 0));  // -1 after the fourth v
    EXPECT_EQ(n.normals[5], vec3(0, 0, 1));
    EXPECT_EQ(n.normals[0], vec3(0, 0, 0));
    EXPECT_EQ(n.uvs[7], vec2(1, 1));
    EXPECT_EQ(n.uvs[5], vec2(0, 0));

    write_text(dir / "h.obj", hand_written[6].obj);
    f = read_obj(dir / "h.obj", where);
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(f->meshes[0].mesh.positions.size(), 4u);  // v 4 welds into v 2; -0 stays apart from 0

    write_text(dir / "h.obj", hand_written[7].obj);
    write_text(dir / "m.mtl", hand_written[7].mtl);
    f = read_obj(dir / "h.obj", where);
    ASSERT_TRUE(f.has_value());
    ASSERT_EQ(f->materials.size(), 4u);  // DefaultMaterial, red, wood, undefined
    EXPECT_EQ(f->materials[1].name, "h.obj:red");
    EXPECT_EQ(f->materials[1].ambient, Color(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(f->materials[1].shininess, 20.f);
    EXPECT_EQ(f->materials[2].ambient, Color(0.f));  // no Ka: the diffuse, which has a negative channel
    EXPECT_EQ(f->materials[2].diffuse_texture, (dir / "tex/wood.png").string());
    EXPECT_EQ(f->materials[3].diffuse, Color(0.6f));
    ASSERT_EQ(f->meshes.size(), 3u);
    EXPECT_EQ(f->meshes[0].material_slot, 1);
    EXPECT_EQ(f->meshes[0].mesh.triangles.size(), 2u);  // both red faces in one mesh
}

// Files glanz leaves to Assimp, which reads them its own way.
TEST(ObjReader, LeavesWhatItDoesNotReadToAssimp) {
    const char* const cases[] = {
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\nf 1 2 3\n",                 // lines
        "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1\nf 1 2 3\n",                     // points
        "v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nf 1 2 3\n",                    // homogeneous
        "v 0 0 0 1 0 0\nv 1 0 0 1 0 0\nv 0 1 0 1 0 0\nf 1 2 3\n",        // vertex colours
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3\n",             // one face, mixed
        "v 0 0 0\nv 1 0 0\nv 0 1 0.5+e2\nf 1 2 3\n",                 // a number and more ("3.1+e2")
        "v 0 0 0\nv 1 0 0\nv 0 1 0\ncstype bezier\nf 1 2 3\n",           // curves
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 # a comment\n",              // a comment after a statement
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \\\n3\n",                      // a continued line
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nmtllib missing.mtl\nf 1 2 3\n",      // no MTL file
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1/1 2/1 3/1\nvt 0 0\n",  // v/vt read as v//vn
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n",                                   // no faces
        "\xef\xbb\xbfv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",              // a byte order mark
        "v 0 0 0\nv nan 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 1 3 4\n",     // NaN: Assimp's path drops the triangle
        "v 0 0 0\nv 1 -Inf 0\nv 0 1 0\nf 1 2 3\n",                     // Inf
        "v 0 0 0\nv 1 0 1e39\nv 0 1 0\nf 1 2 3\n",                     // past the float range
        "v 0 0 0\nv 1 0 0\n v 0 1 0\nv 0 1 0\nf 1 2 3\n",              // Assimp skips an indented line
    };
    TempDir dir;
    for (const char* text : cases) {
        SCOPED_TRACE(text);
        write_text(dir / "a.obj", text);
        EXPECT_FALSE(read_obj(dir / "a.obj", where).has_value());
    }
}

// Faces of one or two corners are points and lines: ignored and counted,
// the triangles read as without them; a file of nothing else has no triangles.
TEST(ObjReader, FacesOfFewerThanThreeCornersAreIgnoredAndCounted) {
    TempDir dir;
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    write_text(dir / "plain.obj", tri);
    write_text(dir / "lines.obj", tri + "f 1 2\nf 3\nf 2/1 3/1\nvt 0 0\n");
    const std::optional<ImportedFile> plain = read_obj(dir / "plain.obj", where);
    const std::optional<ImportedFile> lines = read_obj(dir / "lines.obj", where);
    ASSERT_TRUE(plain.has_value());
    ASSERT_TRUE(lines.has_value()) << "left to Assimp";
    EXPECT_EQ(lines->skipped_non_triangles, 3u);
    EXPECT_EQ(plain->skipped_non_triangles, 0u);
    ASSERT_EQ(lines->meshes.size(), 1u);
    const Mesh& m = lines->meshes[0].mesh;
    EXPECT_TRUE(same_bits(m.positions, plain->meshes[0].mesh.positions));
    EXPECT_TRUE(same_bits(m.triangles, plain->meshes[0].mesh.triangles));
    EXPECT_TRUE(m.uvs.empty());  // the line's texture coordinates make no layout
    EXPECT_TRUE(m.normals.empty());

    const fs::path scene = dir / "s.json";
    write_text(scene, R"({"objects": [{"shape": "mesh", "file": "lines.obj"}]})");
    CliResult r = run_glanz("info " + quoted(scene));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("warning:    " + scene.string() + ": objects[0]: ignored 3 points and lines"), std::string::npos) << r.out;
    write_text(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
    r = run_glanz("info " + quoted(scene));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("objects[0].file: mesh " + (dir / "lines.obj").string() + " contains no usable triangles"), std::string::npos)
        << r.err;
}

// Bad files: exit 2 through the command line, naming the file and the line.
TEST(ObjReader, BadFilesExit2NamingFileAndLine) {
    struct Bad {
        std::string text;
        std::string line;  // ", line N"
        std::string part;
    };
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    std::string garbage = tri;
    for (int i = 0; i < 300; ++i) garbage += char(i * 37 % 256);
    const Bad cases[] = {
        {tri + "f 1 2 4\n", "line 4", "vertex index 4 is beyond the 3"},
        {tri + "f 1 2 9\nf 1 2 7\nv 1 1 1\n", "line 4", "vertex index 9 is beyond the 4"},
        {tri + "f -1 -2 -4\n", "line 4", "vertex index -4 reaches before the first of the 3"},
        {tri + "f 1 2 0\n", "line 4", "vertex index 0"},
        {tri + "vn 0 0 1\nf 1//1 2//1 3//2\n", "line 5", "normal index 2 is beyond the 1"},
        {tri + "vt 0 0\nf 1/1 2/1 3/-2\n", "line 5", "texture coordinate index -2"},
        // Indices of what the file has none of (Assimp skips them silently).
        {tri + "f 1/5 2/5 3/5\n", "line 4", "texture coordinate index 5 is beyond the 0 the file defines"},
        {tri + "f 1//9 2//9 3//9\n", "line 4", "normal index 9 is beyond the 0 the file defines"},
        {tri + "vn 0 0 1\nf 1/1 2/1 3/1\n", "line 5", "texture coordinate index 1 is beyond the 0 the file defines"},
        {tri + "f 1 2 3\nf 1 9\n", "line 5", "vertex index 9 is beyond the 3"},  // in a line
        {tri + "f 1 2 99999999999\n", "line 4", "\"99999999999\" is not a vertex index"},
        {tri + "f 1 2 3x\n", "line 4", "\"3x\" is not a vertex index"},
        {tri + "f 1 2 3/\n", "line 4", "ends in a slash"},
        {tri + "f 1 2 3/1/1/1\n", "line 4", "more than three indices"},
        {"v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", "line 2", "\"x\" is not a finite number"},
        {"v 0 0 0\nv 1 0 -.e5\nv 0 1 0\nf 1 2 3\n", "line 2", "\"-.e5\" is not a finite number"},
        {"v 0 0 0\nv 1 0 0\nv 0 1", "line 3", "3 coordinates"},  // truncated
        {tri + "vn 0 0\nf 1 2 3\n", "line 4", "3 coordinates"},
        {tri + "vt 0.5 0 0 1\nf 1 2 3\n", "line 4", "2 or 3 coordinates"},
        {garbage + "\nf 1 2 3\n", "line 4", "control character"},
        {tri + std::string(70000, '1') + "\nf 1 2 3\n", "line 4", "longer than 65536 bytes"},
    };
    TempDir dir;
    const fs::path scene = dir / "s.json";
    write_text(scene, R"({"objects": [{"shape": "mesh", "file": "bad.obj"}]})");
    for (const Bad& c : cases) {
        SCOPED_TRACE(c.part);
        write_text(dir / "bad.obj", c.text);
        const CliResult r = run_glanz("info " + quoted(scene));
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find("objects[0].file: OBJ file " + (dir / "bad.obj").string() + ", " + c.line + ": "), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(c.part), std::string::npos) << r.err;
    }
    // A bad number in the MTL file names the MTL file and its line.
    write_text(dir / "bad.obj", "mtllib bad.mtl\n" + tri + "f 1 2 3\n");
    write_text(dir / "bad.mtl", "newmtl a\nKd 1 0 0\nKs 1 x 0\n");
    const CliResult r = run_glanz("info " + quoted(scene));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("MTL file " + (dir / "bad.mtl").string() + ", line 3: \"x\" is not a finite number"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace glanz::test
