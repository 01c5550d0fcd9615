// glanz's own PLY reader (scene/ply_reader.h): generated files in every
// format against an implementation of the expected mesh written here, the
// same files and Debian's assimp-testmodels against Assimp's reader, and
// the errors: truncated files, counts beyond the file, indices out of range.
#include "scene/mesh_import.h"
#include "scene/mesh_weld.h"
#include "scene/ply_reader.h"
#include "ci_skip.h"
#include "test_util.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>

namespace glanz::test {
namespace {

const std::string where = "s.json: objects[0].file";
const fs::path models = "/usr/share/assimp/models";

enum class Fmt { ascii, little, big };
const char* const fmt_names[] = {"ascii", "binary_little_endian", "binary_big_endian"};

// Values in the file's format: ASCII words or binary scalars in its byte order.
struct Out {
    Fmt fmt;
    std::string text;
    template <class T>
    void put(T v) {
        if (fmt == Fmt::ascii) {
            if constexpr (std::is_floating_point_v<T>) {
                char buf[64];
                std::snprintf(buf, sizeof buf, "%.17g ", double(v));
                text += std::isnan(v) ? std::string("nan ") : std::string(buf);
            } else {
                text += std::to_string(+v) + " ";
            }
            return;
        }
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof v);
        if (fmt == Fmt::big) std::reverse(b, b + sizeof b);
        text.append(b, sizeof b);
    }
    void end() {
        if (fmt == Fmt::ascii) text += "\n";
    }
};

struct Vertex {
    vec3 p, n;
    vec2 uv;
};

// A random mesh: vertices on a grid of eighths (exact in every type and
// in ASCII), some repeated (to be welded), the last unused, one NaN; and
// polygons of 1 to 6 vertices (1 and 2: points and lines).
struct Generated {
    std::vector<Vertex> vertices;
    std::vector<std::vector<unsigned>> polygons;
    explicit Generated(unsigned seed) {
        std::mt19937 rng(seed);
        auto eighth = [&] { return float(int(rng() % 33) - 16) / 8.f; };
        for (int i = 0; i < 40; ++i) vertices.push_back({{eighth(), eighth(), eighth()}, {eighth(), eighth(), eighth()}, {eighth(), eighth()}});
        for (int i = 0; i < 10; ++i) vertices.push_back(vertices[rng() % 40]);
        vertices[7].p.y = std::numeric_limits<float>::quiet_NaN();
        vertices.push_back({{100, 100, 100}, {0, 0, 1}, {0, 0}});  // unused
        for (int f = 0; f < 60; ++f) {
            std::vector<unsigned> poly(1 + rng() % 6);
            for (unsigned& v : poly) v = rng() % 50;
            polygons.push_back(poly);
        }
    }

    // Variant 0: float xyz, normals, a colour and a vertex list property to
    // skip, an element between vertex and face; faces as uchar/int lists.
    // Variant 1: double xyz, texture coordinates s t; faces as int/uint
    // lists named vertex_index, followed by a float property.
    std::string file(Fmt fmt, int variant, const char* magic = "ply") const {
        std::string h = std::string(magic) + "\nformat " + fmt_names[int(fmt)] + " 1.0\ncomment generated\n";
        h += "element vertex " + std::to_string(vertices.size()) + "\n";
        if (variant == 0)
            h += "property float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty float nx\n"
                 "property float ny\nproperty float nz\nproperty list uchar float junk\nelement edge 2\n"
                 "property int a\nproperty short b\n";
        else
            h += "property double x\nproperty double y\nproperty double z\nproperty float s\nproperty float t\n";
        h += "element face " + std::to_string(polygons.size()) + "\n";
        h += variant == 0 ? "property list uchar int vertex_indices\n" : "property list int uint vertex_index\nproperty float quality\n";
        h += "end_header\n";
        Out o{fmt, h};
        for (std::size_t i = 0; i < vertices.size(); ++i) {
            const Vertex& v = vertices[i];
            if (variant == 0) {
                o.put(v.p.x), o.put(v.p.y), o.put(v.p.z), o.put(std::uint8_t(i)), o.put(v.n.x), o.put(v.n.y), o.put(v.n.z);
                o.put(std::uint8_t(i % 3));
                for (std::size_t k = 0; k < i % 3; ++k) o.put(float(k));
            } else {
                o.put(double(v.p.x)), o.put(double(v.p.y)), o.put(double(v.p.z)), o.put(v.uv.x), o.put(v.uv.y);
            }
            o.end();
        }
        if (variant == 0)
            for (int e = 0; e < 2; ++e) o.put(std::int32_t(e)), o.put(std::int16_t(-e)), o.end();
        for (const auto& poly : polygons) {
            if (variant == 0) o.put(std::uint8_t(poly.size()));
            else o.put(std::int32_t(poly.size()));
            for (unsigned v : poly) variant == 0 ? o.put(std::int32_t(v)) : o.put(std::uint32_t(v));
            if (variant == 1) o.put(0.5f);
            o.end();
        }
        return o.text;
    }

    // What the file must give: fans, the NaN's triangles dropped, vertices
    // merged by their bits in the order the triangles first use them.
    Mesh expected(int variant, std::size_t& nonfinite, std::size_t& non_triangles) const {
        Mesh m;
        std::map<std::string, unsigned> seen;
        nonfinite = non_triangles = 0;
        for (const auto& poly : polygons) {
            if (poly.size() < 3) ++non_triangles;
            for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
                const unsigned c[3] = {poly[0], poly[k], poly[k + 1]};
                bool finite = true;
                for (unsigned v : c) finite = finite && std::isfinite(vertices[v].p.x) && std::isfinite(vertices[v].p.y);
                if (!finite) {
                    ++nonfinite;
                    continue;
                }
                uvec3 t;
                for (int j = 0; j < 3; ++j) {
                    const Vertex& v = vertices[c[j]];
                    std::string key(reinterpret_cast<const char*>(&v.p), sizeof v.p);
                    key += variant == 0 ? std::string(reinterpret_cast<const char*>(&v.n), sizeof v.n)
                                        : std::string(reinterpret_cast<const char*>(&v.uv), sizeof v.uv);
                    const auto [it, fresh] = seen.emplace(key, unsigned(m.positions.size()));
                    if (fresh) {
                        m.positions.push_back(v.p);
                        if (variant == 0) m.normals.push_back(v.n);
                        else m.uvs.push_back(v.uv);
                    }
                    t[j] = it->second;
                }
                m.triangles.push_back(t);
            }
        }
        return m;
    }
};

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// How many floats lie between a and b (0: the same bits).
std::int64_t ulps(float a, float b) {
    auto ordered = [](float f) {
        std::int32_t i;
        std::memcpy(&i, &f, sizeof i);
        return i < 0 ? std::int64_t(std::numeric_limits<std::int32_t>::min()) - i : std::int64_t(i);
    };
    return std::abs(ordered(a) - ordered(b));
}

// position_ulps > 0: the positions may differ by that many floats (ASCII
// numbers that Assimp reads an ulp off), the rest must be the same bits.
void expect_same_mesh(const Mesh& a, const Mesh& b, std::int64_t position_ulps = 0) {
    ASSERT_EQ(a.positions.size(), b.positions.size());
    if (position_ulps == 0) {
        EXPECT_TRUE(same_bits(a.positions, b.positions));
    }
    std::int64_t worst = 0;
    for (std::size_t i = 0; i < a.positions.size(); ++i)
        for (int k = 0; k < 3; ++k) worst = std::max(worst, ulps(a.positions[i][k], b.positions[i][k]));
    EXPECT_LE(worst, position_ulps);
    EXPECT_TRUE(same_bits(a.normals, b.normals));
    EXPECT_TRUE(same_bits(a.uvs, b.uvs));
    EXPECT_EQ(a.triangles.size(), b.triangles.size());
    EXPECT_TRUE(same_bits(a.triangles, b.triangles));
}

// Assimp's reading of the same bytes: the magic word "PLY", which Assimp
// takes and glanz's reader leaves to it.
ImportedFile assimp_ply(const fs::path& dir, const std::string& bytes, const std::string& name) {
    EXPECT_EQ(bytes.rfind("ply", 0), 0u);
    fs::create_directories(dir);
    write_text(dir / name, "PLY" + bytes.substr(3));
    return import_mesh_file(dir / name, where, {.isolated = false});
}


TEST(PlyReader, GeneratedFilesInEveryFormatGiveTheExpectedMesh) {
    TempDir dir;
    for (unsigned seed : {1u, 2u, 3u})
        for (Fmt fmt : {Fmt::ascii, Fmt::little, Fmt::big})
            for (int variant : {0, 1}) {
                SCOPED_TRACE(std::string(fmt_names[int(fmt)]) + " variant " + std::to_string(variant) + " seed " + std::to_string(seed));
                const Generated g(seed);
                write_text(dir / "g.ply", g.file(fmt, variant));
                const std::optional<ImportedFile> f = read_ply(dir / "g.ply", where);
                ASSERT_TRUE(f.has_value());
                ASSERT_EQ(f->meshes.size(), 1u);
                std::size_t nonfinite = 0, non_triangles = 0;
                const Mesh want = g.expected(variant, nonfinite, non_triangles);
                ASSERT_GT(nonfinite, 0u);
                ASSERT_GT(non_triangles, 0u);
                expect_same_mesh(f->meshes[0].mesh, want);
                EXPECT_EQ(f->skipped_nonfinite, nonfinite);
                EXPECT_EQ(f->skipped_non_triangles, non_triangles);
                // The importer takes this reader for the file.
                expect_same_mesh(import_mesh_file(dir / "g.ply", where).meshes[0].mesh, want);
            }
}

// Everything of the result that the scene reads (positions, normals,
// triangles, the material, the counts), the same as from Assimp: exactly
// for binary files and ASCII numbers that are exact in float.
void expect_as_assimp(const ImportedFile& ours, const ImportedFile& theirs, std::int64_t position_ulps = 0) {
    ASSERT_EQ(ours.meshes.size(), 1u);
    ASSERT_EQ(theirs.meshes.size(), 1u);
    expect_same_mesh(ours.meshes[0].mesh, theirs.meshes[0].mesh, position_ulps);
    EXPECT_EQ(ours.meshes[0].material_slot, theirs.meshes[0].material_slot);
    ASSERT_EQ(ours.materials.size(), theirs.materials.size());
    for (std::size_t i = 0; i < ours.materials.size(); ++i) {
        const Material &a = ours.materials[i], &b = theirs.materials[i];
        EXPECT_EQ(a.name, b.name);
        EXPECT_TRUE(std::memcmp(&a.ambient, &b.ambient, sizeof(Color)) == 0 && std::memcmp(&a.diffuse, &b.diffuse, sizeof(Color)) == 0 &&
                    std::memcmp(&a.specular, &b.specular, sizeof(Color)) == 0 && a.shininess == b.shininess && a.highlight == b.highlight &&
                    a.diffuse_texture == b.diffuse_texture);
    }
    EXPECT_EQ(ours.textures, theirs.textures);
    EXPECT_EQ(ours.skipped_nonfinite, theirs.skipped_nonfinite);
    EXPECT_EQ(ours.skipped_non_triangles, theirs.skipped_non_triangles);
}

TEST(PlyReader, GeneratedFilesGiveWhatAssimpGives) {
    TempDir dir;
    for (Fmt fmt : {Fmt::ascii, Fmt::little, Fmt::big})
        for (int variant : {0, 1}) {
            SCOPED_TRACE(std::string(fmt_names[int(fmt)]) + " variant " + std::to_string(variant));
            const std::string bytes = Generated(7).file(fmt, variant);
            write_text(dir / "g.ply", bytes);
            expect_as_assimp(*read_ply(dir / "g.ply", where), assimp_ply(dir / "assimp", bytes, "g.ply"));
        }
}

TEST(PlyReader, AssimpTestModelsGiveWhatAssimpGives) {
    if (!fs::exists(models / "PLY")) SKIP_WITHOUT("assimp-testmodels", models / "PLY");
    TempDir dir;
    fs::create_directories(dir / "assimp");
    int compared = 0;
    for (const char* name : {"cube.ply", "cube_binary.ply", "cube_uv.ply", "float-color.ply", "Wuson.ply"}) {
        SCOPED_TRACE(name);
        const std::optional<ImportedFile> ours = read_ply(models / "PLY" / name, where);
        ASSERT_TRUE(ours.has_value());
        const ImportedFile theirs = assimp_ply(dir / "assimp", read_bytes(models / "PLY" / name), name);
        // Assimp's ASCII numbers: the integer part plus the fraction rounded
        // to float, rounded again, so within 1 ulp of the nearest float that
        // glanz reads. Wuson.ply's numbers have 6 decimals; its normals
        // (all below 1 in magnitude: no integer part) come out the same.
        expect_as_assimp(*ours, theirs, std::string(name) == "Wuson.ply" ? 1 : 0);
        ++compared;
    }
    EXPECT_EQ(compared, 5);
    // Files that neither reader takes: without faces, shorter than their
    // header says (by 69 bytes), a vertex list property with floats in it.
    const std::pair<const char*, std::string> rejected[] = {
        {"points.ply", " contains no usable triangles"},
        {"pond.0.ply", ": its header promises more vertices and faces than its 2171788 bytes can hold"},
        {"issue623.ply", "\"7.941797\" is not a number of the property's type"}};
    for (const auto& [name, part] : rejected) {
        SCOPED_TRACE(name);
        const std::string e = input_error_of([&] { read_ply(models / "PLY" / name, where); });
        EXPECT_NE(e.find(part), std::string::npos) << e;
        EXPECT_NE(e.find((models / "PLY" / name).string()), std::string::npos) << e;
        EXPECT_NE(input_error_of([&] { assimp_ply(dir / "assimp", read_bytes(models / "PLY" / name), name); }), "");
    }
}

// A truncated file names the file and what is missing, in each format.
TEST(PlyReader, TruncatedFilesNameWhatIsMissing) {
    TempDir dir;
    for (Fmt fmt : {Fmt::ascii, Fmt::little, Fmt::big}) {
        SCOPED_TRACE(fmt_names[int(fmt)]);
        const std::string bytes = Generated(1).file(fmt, 0);
        const std::size_t body = bytes.find("end_header\n") + 11;
        // Cut in the last face (its last 5 bytes), and in ASCII in the last
        // vertex line (in binary, a cut there leaves fewer bytes than the
        // vertices need, which the count check reports).
        std::size_t last_vertex = body;
        for (int line = 0; line < 50; ++line) last_vertex = bytes.find('\n', last_vertex) + 1;
        const std::string at = where + ": PLY file " + (dir / "t.ply").string() + ": the file ends in element ";
        std::vector<std::pair<std::size_t, std::string>> cuts = {{bytes.size() - 5, at + "face 59 of 60 (it is truncated)"}};
        if (fmt == Fmt::ascii) cuts.push_back({last_vertex + 3, at + "vertex 50 of 51 (it is truncated)"});
        else
            cuts.push_back({body + 20, where + ": mesh " + (dir / "t.ply").string() +
                                           ": its header promises more vertices and faces than its " +
                                           std::to_string(body + 20) + " bytes can hold"});
        for (const auto& [cut, message] : cuts) {
            write_text(dir / "t.ply", bytes.substr(0, cut));
            EXPECT_EQ(input_error_of([&] { read_ply(dir / "t.ply", where); }), message);
        }
    }
}

// Counts are checked against the file's size before anything is allocated
// for them: 10^12 vertices in a file of 200 bytes fail at once. A hang guard,
// not a timing: allocating and reading them would take hours.
TEST(PlyReader, CountsBeyondTheFileFailBeforeAllocating) {
    TempDir dir;
    for (const char* fmt : {"ascii", "binary_little_endian"}) {
        write_text(dir / "big.ply", std::string("ply\nformat ") + fmt +
                                        " 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
                                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n");
        const auto start = std::chrono::steady_clock::now();
        const std::string e = input_error_of([&] { read_ply(dir / "big.ply", where); });
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
        EXPECT_EQ(e, where + ": mesh " + (dir / "big.ply").string() + ": its header promises more vertices and faces than its " +
                         std::to_string(fs::file_size(dir / "big.ply")) + " bytes can hold");
    }
    // An element without properties still counts a byte each.
    write_text(dir / "empty_elements.ply", "ply\nformat binary_little_endian 1.0\nelement nothing 1000000000000\nend_header\n");
    EXPECT_NE(input_error_of([&] { read_ply(dir / "empty_elements.ply", where); }).find("its header promises more"), std::string::npos);
    // Exactly what the file holds is accepted: 3 vertices of 12 bytes, one face of 13.
    Out o{Fmt::little, "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n"};
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) o.put(v);
    o.put(std::uint8_t(3)), o.put(0), o.put(1), o.put(2);
    write_text(dir / "exact.ply", o.text);
    EXPECT_EQ(read_ply(dir / "exact.ply", where)->meshes[0].mesh.triangles.size(), 1u);
}

TEST(PlyReader, MalformedFilesAreInputErrorsNamingTheProblem) {
    TempDir dir;
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
    const std::pair<std::string, std::string> cases[] = {
        {head + "3 0 1 3\n", "face 0 uses vertex index 3, but the file has 3 vertices"},
        {head + "3 0 -1 2\n", "face 0 uses vertex index -1, but the file has 3 vertices"},
        {head + "3 0 1 x\n", "\"x\" is not a number of the property's type"},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "has no end_header line"},
        {"ply\nformat ebcdic 1.0\nend_header\n", "header line 2: unknown format \"ebcdic\""},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
         "its element vertex has no property z"},
    };
    for (const auto& [text, part] : cases) {
        write_text(dir / "bad.ply", text);
        const std::string e = input_error_of([&] { import_mesh_file(dir / "bad.ply", where); });
        EXPECT_EQ(e.rfind(where + ": ", 0), 0u) << e;
        EXPECT_NE(e.find((dir / "bad.ply").string()), std::string::npos) << e;
        EXPECT_NE(e.find(part), std::string::npos) << e;
    }
}

// Files this reader leaves to Assimp: other spellings of the magic word, materials, strips.
TEST(PlyReader, LeavesMaterialsStripsAndOtherSpellingsToAssimp) {
    TempDir dir;
    const std::string body = "format ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
    const std::string faces = "element face 1\nproperty list uchar int vertex_indices\n";
    write_text(dir / "a.ply", "PLY\n" + body + faces + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    write_text(dir / "b.ply", "ply\n" + body + faces + "element material 1\nproperty uchar ambient_red\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n1\n");
    write_text(dir / "c.ply", "ply\n" + body + "element tristrips 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    write_text(dir / "d.ply", "ply\n" + body + faces + "property int material_index\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 0\n");
    for (const char* name : {"a.ply", "b.ply", "c.ply", "d.ply"}) EXPECT_FALSE(read_ply(dir / name, where).has_value()) << name;
    EXPECT_EQ(import_mesh_file(dir / "a.ply", where, {.isolated = false}).meshes.at(0).mesh.triangles.size(), 1u);
}

}  // namespace
}  // namespace glanz::test
