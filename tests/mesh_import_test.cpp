// Mesh import: the isolated (helper process) path against the in-process
// one, crashes and hangs of the importer, and glanz's own glTF checks.
#include "fake_importer.h"
#include "scene/gltf_check.h"
#include "scene/isolated_import.h"
#include "scene/mesh_import.h"
#include "ci_skip.h"
#include "test_util.h"

#include <signal.h>

#include <chrono>
#include <cstring>

namespace glanz::test {
namespace {

const fs::path models = "/usr/share/assimp/models";
const std::string where = "s.json: objects[0].file";

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_identical(const ImportedFile& a, const ImportedFile& b) {
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (std::size_t i = 0; i < a.meshes.size(); ++i) {
        const Mesh &ma = a.meshes[i].mesh, &mb = b.meshes[i].mesh;
        EXPECT_EQ(a.meshes[i].material_slot, b.meshes[i].material_slot);
        EXPECT_TRUE(same_bits(ma.positions, mb.positions)) << "mesh " << i;
        EXPECT_TRUE(same_bits(ma.normals, mb.normals)) << "mesh " << i;
        EXPECT_TRUE(same_bits(ma.triangles, mb.triangles)) << "mesh " << i;
    }
    ASSERT_EQ(a.materials.size(), b.materials.size());
    for (std::size_t i = 0; i < a.materials.size(); ++i) {
        const Material &x = a.materials[i], &y = b.materials[i];
        EXPECT_EQ(x.name, y.name);
        EXPECT_TRUE(std::memcmp(&x.ambient, &y.ambient, sizeof(Color)) == 0 &&
                    std::memcmp(&x.diffuse, &y.diffuse, sizeof(Color)) == 0 &&
                    std::memcmp(&x.specular, &y.specular, sizeof(Color)) == 0 &&
                    std::memcmp(&x.shininess, &y.shininess, sizeof(float)) == 0 && x.highlight == y.highlight)
            << x.name;
    }
    EXPECT_EQ(a.skipped_nonfinite, b.skipped_nonfinite);
    EXPECT_EQ(a.skipped_non_triangles, b.skipped_non_triangles);
}

TEST(IsolatedImport, RealFilesImportBitForBitAsInProcess) {
    if (!fs::exists(models)) SKIP_WITHOUT("assimp-testmodels", models);
    const fs::path files[] = {models / "PLY/cube.ply", models / "PLY/Wuson.ply", models / "OBJ/spider.obj",
                              models / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"};
    std::size_t triangles = 0;
    for (const fs::path& f : files) {
        SCOPED_TRACE(f.string());
        const ImportedFile in = import_mesh_file(f, where, {.isolated = false});
        const ImportedFile iso = import_mesh_file(f, where, {.isolated = true});
        expect_identical(in, iso);
        for (const ImportedMesh& m : iso.meshes) triangles += m.mesh.triangles.size();
    }
    EXPECT_GE(triangles, 3732u);  // Wuson alone has 3732 faces
}

// The fake helper's reply for `mode`, as the scene loader would get it.
ImportedFile fake(const std::string& mode, const std::string& file, double timeout = 60) {
    std::optional<ImportedFile> f = run_isolated({FAKE_IMPORTER_EXE, mode}, where, file, timeout);
    if (!f) throw std::runtime_error("cannot start " FAKE_IMPORTER_EXE);
    return std::move(*f);
}

TEST(IsolatedImport, LargeResultArrivesBitForBit) {
    expect_identical(fake_big_file(), fake("big", "big.obj"));
}

TEST(IsolatedImport, InputErrorsComeBackUnchangedOtherErrorsStayInternal) {
    EXPECT_EQ(input_error_of([] { fake("input-error", "m.obj"); }), "a.json: b: exactly this");
    try {
        fake("internal-error", "m.obj");
        ADD_FAILURE() << "nothing thrown";
    } catch (const InputError& e) {
        ADD_FAILURE() << "an internal error became an input error: " << e.what();
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "internal");
    }
}

TEST(IsolatedImport, ACrashingImporterIsAnInputErrorNamingTheFile) {
    const std::string e = input_error_of([] { fake("segv", "broken.gltf"); });
    // SIGSEGV itself, or SIGABRT where AddressSanitizer catches the fault and
    // aborts (its abort_on_error=1, as the sanitizer build runs).
    const bool segv = e.rfind(where + ": broken.gltf: the mesh importer crashed (signal " + std::to_string(SIGSEGV), 0) == 0;
    const bool abrt = e.rfind(where + ": broken.gltf: the mesh importer crashed (signal " + std::to_string(SIGABRT), 0) == 0;
    EXPECT_TRUE(segv || abrt) << e;
    EXPECT_NE(e.find("reading this file"), std::string::npos) << e;
    // An importer that gives up with a non-zero exit status (AddressSanitizer
    // does after its report unless it aborts).
    const std::string e2 = input_error_of([] { fake("exit23", "broken.gltf"); });
    EXPECT_NE(e2.find("broken.gltf: the mesh importer failed (exit status 23)"), std::string::npos) << e2;
}

TEST(IsolatedImport, AHangingImporterIsStoppedAtTheTimeLimit) {
    const auto start = std::chrono::steady_clock::now();
    const std::string e = input_error_of([] { fake("hang", "slow.ply", 0.3); });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(e.find("slow.ply: the mesh importer did not finish within 0.3 s"), std::string::npos) << e;
    EXPECT_GE(seconds, 0.3);
    EXPECT_LT(seconds, 5.0);
}

// A reply that contradicts itself (a mesh naming a material that was not
// sent), or is no reply at all, is rejected, not trusted.
TEST(IsolatedImport, AnInconsistentReplyIsAnInputError) {
    const std::string e = input_error_of([] { fake("inconsistent", "odd.obj"); });
    EXPECT_NE(e.find("odd.obj: the mesh importer sent a malformed reply (a material slot out of range)"), std::string::npos) << e;
    const std::string g = input_error_of([] { fake("garbage", "odd.obj"); });
    EXPECT_NE(g.find("odd.obj: the mesh importer sent a malformed reply (it does not start with the reply header)"),
              std::string::npos) << g;
}

// The helper is a program of its own: an import after a multithreaded
// render starts no copy of this process (whose other threads may hold locks
// the copy would wait on), and gives what the in-process import gives.
TEST(IsolatedImport, TheHelperIsFoundAndRunsAfterARender) {
    ASSERT_FALSE(import_helper_path().empty());
    EXPECT_EQ(fs::path(import_helper_path()).filename(), "glanz-import");
    TempDir dir;
    // OFF, which Assimp reads in the helper (OBJ and PLY are glanz's own).
    write_text(dir / "tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const std::string scene = R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fovy": 40},
        "image": {"width": 64, "height": 64},
        "objects": [{"shape": "mesh", "file": "tri.off"}],
        "lights": [{"type": "point", "position": [0, 0, 2], "intensity": 1}]})";
    for (int round = 0; round < 20; ++round) {
        const Scene s = scene_from_json(scene, {}, dir.path());
        ASSERT_EQ(s.meshes.size(), 1u);
        ASSERT_EQ(s.meshes[0].triangles.size(), 1u);
        render_scene(s);
    }
    expect_identical(import_mesh_file(dir / "tri.off", where, {.isolated = false}),
                     import_mesh_file(dir / "tri.off", where, {.isolated = true}));
}

// Inputs on which Assimp itself overruns its heap. Each is a fuzz input:
// the first byte picks the extension, the rest is the file.
TEST(IsolatedImport, AssimpCrashReproducersAreInputErrors) {
    const fs::path dir = fs::path(GLANZ_SOURCE_DIR) / "tests/fuzz/assimp_crashes";
    static const char* const exts[] = {"obj", "ply", "gltf", "off", "stl", "glb"};
    TempDir tmp;
    int n = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() == ".md") continue;
        SCOPED_TRACE(entry.path().string());
        const std::string bytes = read_bytes(entry.path());
        ASSERT_FALSE(bytes.empty());
        const fs::path file = tmp / (entry.path().filename().string() + "." + exts[std::uint8_t(bytes[0]) % 6]);
        write_text(file, bytes.substr(1));
        const std::string e = input_error_of([&] { import_mesh_file(file, where); });
        EXPECT_EQ(e.rfind(where, 0), 0u) << e;
        EXPECT_NE(e.find(file.string()), std::string::npos) << e;
        ++n;
    }
    EXPECT_GE(n, 1);
}

// ---- glTF checks -------------------------------------------------------------------

// A unit quad as glTF 2.0: 4 positions (float VEC3) and 6 unsigned short
// indices in one buffer, the indices first.
struct QuadGltf {
    std::string buffer;
    std::string json(const std::string& uri, std::size_t position_stride = 0) const {
        const std::string stride = position_stride ? R"(, "byteStride": )" + std::to_string(position_stride) : "";
        return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0, "mode": 4}]}],
            "accessors": [
              {"bufferView": 0, "componentType": 5123, "count": 6, "type": "SCALAR"},
              {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3",
               "min": [0, 0, 0], "max": [1, 1, 0]}],
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 12},
                            {"buffer": 0, "byteOffset": 12, "byteLength": 48)" + stride + R"(}],
            "buffers": [{"byteLength": 60)" + (uri.empty() ? "" : R"(, "uri": ")" + uri + "\"") + "}]}";
    }
    explicit QuadGltf(std::uint16_t last_index) {
        const std::uint16_t idx[6] = {0, 1, 2, 0, 2, last_index};
        const float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
        buffer.append(reinterpret_cast<const char*>(idx), sizeof idx);
        buffer.append(reinterpret_cast<const char*>(pos), sizeof pos);
    }
};

std::string base64(const std::string& s) {
    static const char* const digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < s.size(); i += 3) {
        std::uint32_t v = std::uint32_t(std::uint8_t(s[i])) << 16;
        if (i + 1 < s.size()) v |= std::uint32_t(std::uint8_t(s[i + 1])) << 8;
        if (i + 2 < s.size()) v |= std::uint8_t(s[i + 2]);
        out += digits[v >> 18 & 63];
        out += digits[v >> 12 & 63];
        out += i + 1 < s.size() ? digits[v >> 6 & 63] : '=';
        out += i + 2 < s.size() ? digits[v & 63] : '=';
    }
    return out;
}

std::string glb(const std::string& json, const std::string& bin) {
    std::string j = json, b = bin;
    while (j.size() % 4) j += ' ';
    while (b.size() % 4) b += '\0';
    auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    return "glTF" + u32(2) + u32(std::uint32_t(12 + 8 + j.size() + 8 + b.size())) + u32(std::uint32_t(j.size())) +
           "JSON" + j + u32(std::uint32_t(b.size())) + std::string("BIN\0", 4) + b;
}

// The three places a glTF keeps its buffer: a data: URI, a .bin beside it,
// the BIN chunk of a .glb. Index 3 (in range) loads, index 4 (one past the
// last vertex) is an input error naming the file and the index.
TEST(GltfCheck, AnIndexPastTheVertexCountIsAnInputErrorAndTheLastVertexIsNot) {
    TempDir dir;
    for (const std::uint16_t last : {std::uint16_t(3), std::uint16_t(4)}) {
        const QuadGltf q(last);
        const std::string tag = std::to_string(last);
        write_text(dir / ("quad" + tag + ".bin"), q.buffer);
        const fs::path files[] = {dir / ("embedded" + tag + ".gltf"), dir / ("external" + tag + ".gltf"),
                                  dir / ("binary" + tag + ".glb")};
        write_text(files[0], q.json("data:application/octet-stream;base64," + base64(q.buffer)));
        write_text(files[1], q.json("quad" + tag + ".bin"));
        write_text(files[2], glb(q.json(""), q.buffer));
        for (const fs::path& f : files) {
            SCOPED_TRACE(f.string());
            if (last == 3) {
                const ImportedFile imp = import_mesh_file(f, where);
                ASSERT_EQ(imp.meshes.size(), 1u);
                EXPECT_EQ(imp.meshes[0].mesh.triangles.size(), 2u);
                EXPECT_EQ(imp.meshes[0].mesh.positions.size(), 4u);
            } else {
                const std::string e = input_error_of([&] { import_mesh_file(f, where); });
                EXPECT_EQ(e.rfind(where + ": glTF " + f.string() + ": meshes[0].primitives[0].indices", 0), 0u) << e;
                EXPECT_NE(e.find("index 4 in accessors[0] is out of range: the primitive has 4 vertices"), std::string::npos) << e;
            }
        }
    }
}

// The shape of tests/fuzz/assimp_crashes/gltf_heap_overflow: a byte
// stride that makes the positions run past their buffer view. 4 positions
// 24 bytes apart need 3·24 + 12 = 84 bytes; the view has 48.
TEST(GltfCheck, AnAccessorRunningPastItsBufferViewIsAnInputError) {
    TempDir dir;
    const QuadGltf q(3);
    write_text(dir / "strided.glb", glb(q.json("", 24), q.buffer));
    const std::string e = input_error_of([&] { check_gltf(dir / "strided.glb", where); });
    EXPECT_NE(e.find("accessors[1]: 4 elements of 12 bytes, 24 apart, from byte 0 need 84 bytes, but bufferViews[1] has 48"),
              std::string::npos) << e;
    // A buffer that states more bytes than its data holds.
    std::string json = q.json("data:application/octet-stream;base64," + base64(q.buffer.substr(0, 59)));
    write_text(dir / "short.gltf", json);
    const std::string e2 = input_error_of([&] { check_gltf(dir / "short.gltf", where); });
    EXPECT_NE(e2.find("buffers[0]: byteLength is 60, but its data has 59 bytes"), std::string::npos) << e2;
}

// Files that are not glTF 2.0 are left to Assimp; valid glTF passes.
TEST(GltfCheck, LeavesOtherFormatsAndValidFilesAlone) {
    TempDir dir;
    // OFF, which Assimp reads in the helper (OBJ and PLY are glanz's own).
    write_text(dir / "tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    check_gltf(dir / "tri.obj", where);
    write_text(dir / "v1.gltf", R"({"asset": {"version": "1.0"}, "accessors": {"a": {"count": 99}}})");
    check_gltf(dir / "v1.gltf", where);
    if (!fs::exists(models)) SKIP_WITHOUT("assimp-testmodels", models);
    for (const char* f : {"glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
                          "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf",
                          "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"})
        check_gltf(models / f, where);
}


// ---- indices that Assimp mends in its log -----------------------------------

std::string import_error(const fs::path& f, bool isolated);

// Assimp's OFF reader puts the last vertex in place of an index past the end
// and says so only in its log: the file is refused, in-process and through
// the helper, and a valid OFF file still imports.
TEST(AssimpIndexLog, AnIndexPastTheVerticesIsAnInputError) {
    TempDir dir;
    write_text(dir / "bad.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 99\n");
    write_text(dir / "tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    for (bool isolated : {false, true}) {
        EXPECT_EQ(import_error(dir / "bad.off", isolated),
                  where + ": mesh " + (dir / "bad.off").string() + ": Assimp: OFF: Vertex index is out of range")
            << isolated;
        const ImportedFile ok = import_mesh_file(dir / "tri.off", where, {.isolated = isolated});
        ASSERT_EQ(ok.meshes.size(), 1u);
        EXPECT_EQ(ok.meshes[0].mesh.triangles.size(), 1u);
    }
    // The errors about other indices: bones, materials, clips, channels.
    EXPECT_TRUE(is_assimp_index_error("Error, T0: DXF: invalid vertex index, indices are one-based."));
    EXPECT_TRUE(is_assimp_index_error("LWOB: face index is out of range"));
    EXPECT_FALSE(is_assimp_index_error("[SMD/VTA] Bone index overflow. The bone index will be ignored"));
    EXPECT_FALSE(is_assimp_index_error("AC3D: material index is out of range"));
    EXPECT_FALSE(is_assimp_index_error("Mapping channel has an invalid index. Skipping UV channel"));
    EXPECT_FALSE(is_assimp_index_error("3DS: Skipping FOV animation track. This is not supported"));
}

// ---- formats that make geometry from a parameter --------------------------------

// The message of the import's InputError, in-process and through the helper
// alike (the checks run before Assimp, wherever the import runs).
std::string import_error(const fs::path& f, bool isolated) {
    return input_error_of([&] { import_mesh_file(f, where, {.isolated = isolated}); });
}

// NFF's `tess t` makes every sphere an icosphere of 20·4^t triangles: tess
// 10 from an 18-byte file made Assimp allocate 3.7 GB. Above the bound of 8
// the file is refused before Assimp reads it; tess 8 itself is read, and
// the sphere has 20·4^8 triangles (every subdivision splits each of the 20
// faces of the icosahedron in four).
TEST(ImportExpansion, NffTessellationIsBounded) {
    TempDir dir;
    write_text(dir / "t10.nff", "tess 10\ns 0 0 0 1\n");
    write_text(dir / "t8.nff", "tess 8\ns 0 0 0 1\n");
    write_text(dir / "huge.nff", "tess 4294967295\ns 0 0 0 1\n");
    for (bool isolated : {false, true}) {
        EXPECT_EQ(import_error(dir / "t10.nff", isolated),
                  where + ": NFF file " + (dir / "t10.nff").string() +
                      ":1: tess 10 exceeds the limit of 8 (a sphere of tess t has 20·4^t triangles)");
        EXPECT_NE(import_error(dir / "huge.nff", isolated).find("tess 4294967295 exceeds the limit of 8"), std::string::npos);
    }
    const ImportedFile f = import_mesh_file(dir / "t8.nff", where);
    std::size_t triangles = 0;
    for (const ImportedMesh& m : f.meshes) triangles += m.mesh.triangles.size();
    EXPECT_EQ(triangles, 20u << 16);
}

// Counts that size Assimp's arrays before the lines they count are read: an
// NFF polygon of 4e9 vertices (48 GB of positions) and AC3D's numvert,
// numsurf and refs; AC3D's subdivision levels above 4.
TEST(ImportExpansion, CountsBeyondTheFileAndDeepSubdivisionAreRefused) {
    TempDir dir;
    write_text(dir / "p.nff", "p 4000000000\n0 0 0\n1 0 0\n0 1 0\n");
    EXPECT_EQ(import_error(dir / "p.nff", false),
              where + ": NFF file " + (dir / "p.nff").string() + ":1: the polygon has 4000000000 vertices, but only 3 lines follow");
    write_text(dir / "pp.nff", "pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n");
    EXPECT_NE(import_error(dir / "pp.nff", false).find(":1: the polygon has 3 vertices, but only 2 lines follow"), std::string::npos);
    const std::string ac = "AC3D\nMATERIAL \"m\" rgb 1 1 1  amb 0.2 0.2 0.2  emis 0 0 0  spec 0 0 0  shi 10  trans 0\n"
                           "OBJECT world\nkids 1\nOBJECT poly\nSUBDIV\nnumvert 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                           "numsurf 1\nSURF 0x10\nmat 0\nrefs 4\n0 0 0\n1 1 0\n2 1 1\n3 0 1\nkids 0\n";
    auto ac_with = [&](const std::string& from, const std::string& to) {
        std::string t = ac;
        t.replace(t.find(from), from.size(), to);
        return t;
    };
    write_text(dir / "ok.ac", ac_with("SUBDIV\n", "subdiv 4\n"));
    EXPECT_FALSE(import_mesh_file(dir / "ok.ac", where).meshes.empty());
    write_text(dir / "s5.ac", ac_with("SUBDIV\n", "subdiv 5\n"));
    EXPECT_EQ(import_error(dir / "s5.ac", false),
              where + ": AC3D file " + (dir / "s5.ac").string() +
                  ":6: subdiv 5 exceeds the limit of 4 (each level of subdivision makes four times the faces)");
    write_text(dir / "v.ac", ac_with("numvert 4", "numvert 4000000000"));
    EXPECT_NE(import_error(dir / "v.ac", false).find(":7: numvert 4000000000 counts more than the 13 lines that follow"),
              std::string::npos);
    write_text(dir / "s.ac", ac_with("numsurf 1", "numsurf 4000000000"));
    EXPECT_NE(import_error(dir / "s.ac", false).find(":12: numsurf 4000000000 counts more than the"), std::string::npos);
    write_text(dir / "r.ac", ac_with("refs 4", "refs 4000000000"));
    EXPECT_NE(import_error(dir / "r.ac", true).find(":15: refs 4000000000 counts more than the 5 lines that follow"),
              std::string::npos);
}

// What no check catches meets the helper's memory limit (1 GiB + 64 times
// the file): an NFF2 object that announces 3e7 vertices makes Assimp
// reserve 1.6 GB for them before it reads one (and fill 1.6 GB without the
// limit). The limit turns that into an input error naming the limit.
// Not under AddressSanitizer, where the helper has no memory limit.
TEST(ImportExpansion, TheHelperStopsAtItsMemoryLimit) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "the helper has no memory limit under AddressSanitizer";
#endif
    TempDir dir;
    write_text(dir / "v.nff", "nff\nversion 2.0\nobj\n30000000\n0 0 0\n1 0 0\n0 1 0\n1\n3 0 1 2\n");
    const std::string e = import_error(dir / "v.nff", true);
    EXPECT_EQ(e, where + ": " + (dir / "v.nff").string() + ": the mesh importer needs more memory than its limit of " +
                     std::to_string((import_memory_limit(fs::file_size(dir / "v.nff"))) >> 20) +
                     " MiB for this file (1 GiB + 64 times its size)");
    EXPECT_EQ(import_memory_limit(fs::file_size(dir / "v.nff")) >> 20, 1024u);
}
}  // namespace
}  // namespace glanz::test
