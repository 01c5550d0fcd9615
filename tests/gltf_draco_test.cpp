// KHR_draco_mesh_compression (scene/gltf_draco.h): files made here with
// libdraco's own encoder, in a .glb whose accessors have no buffer views,
// against the same geometry stored uncompressed; the input errors of broken
// Draco primitives, through the command line (and so the import helper).
#include "test_util.h"

#include "scene/gltf_import.h"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace glanz;
using namespace glanz::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Geometry {
    std::vector<float> pos, nrm, uv;  // 3, 3 and 2 per vertex; nrm, uv may be empty
    std::vector<std::uint32_t> idx;
    std::size_t vertices() const { return pos.size() / 3; }
};

struct Encoded {
    std::string bytes;
    int pos_id = -1, nrm_id = -1, uv_id = -1;  // Draco unique ids
};

int add_attribute(draco::PointCloud& pc, draco::GeometryAttribute::Type type, int comps, const std::vector<float>& v) {
    draco::GeometryAttribute ga;
    ga.Init(type, nullptr, std::uint8_t(comps), draco::DT_FLOAT32, false, sizeof(float) * std::size_t(comps), 0);
    const std::size_t n = v.size() / std::size_t(comps);
    const int id = pc.AddAttribute(ga, true, std::uint32_t(n));
    for (std::size_t i = 0; i < n; ++i)
        pc.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(std::uint32_t(i)), &v[i * std::size_t(comps)]);
    return int(pc.attribute(id)->unique_id());
}

// `g` through draco::Encoder: sequential connectivity keeps the point and
// face order (edgebreaker reorders them); `pos_bits` 0 leaves the positions
// unquantized, which Draco stores as they are. Normals and texture
// coordinates are never quantized here.
Encoded encode(const Geometry& g, int pos_bits, bool sequential) {
    draco::Mesh m;
    m.set_num_points(std::uint32_t(g.vertices()));
    Encoded e;
    e.pos_id = add_attribute(m, draco::GeometryAttribute::POSITION, 3, g.pos);
    if (!g.nrm.empty()) e.nrm_id = add_attribute(m, draco::GeometryAttribute::NORMAL, 3, g.nrm);
    if (!g.uv.empty()) e.uv_id = add_attribute(m, draco::GeometryAttribute::TEX_COORD, 2, g.uv);
    for (std::size_t t = 0; t < g.idx.size(); t += 3)
        m.AddFace({draco::PointIndex(g.idx[t]), draco::PointIndex(g.idx[t + 1]), draco::PointIndex(g.idx[t + 2])});
    draco::Encoder enc;
    if (pos_bits) enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, pos_bits);
    enc.SetEncodingMethod(sequential ? draco::MESH_SEQUENTIAL_ENCODING : draco::MESH_EDGEBREAKER_ENCODING);
    draco::EncoderBuffer buf;
    const draco::Status s = enc.EncodeMeshToBuffer(m, &buf);
    EXPECT_TRUE(s.ok()) << s.error_msg_string();
    e.bytes.assign(buf.data(), buf.size());
    return e;
}

// A .glb of one node with one primitive: with `draco`, the Draco bytes as
// buffer view 0 and accessors without buffer views; without, the geometry's
// own float and index accessors.
struct Glb {
    Json j = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", {0}}}}}, {"nodes", {{{"mesh", 0}}}},
              {"accessors", Json::array()}, {"bufferViews", Json::array()}};
    std::string bin;

    int view(const void* data, std::size_t bytes) {
        while (bin.size() % 4) bin += '\0';
        j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}});
        bin.append(static_cast<const char*>(data), bytes);
        return int(j["bufferViews"].size()) - 1;
    }
    int accessor(int view, std::size_t count, int component, const char* type) {
        Json a = {{"componentType", component}, {"count", count}, {"type", type}};
        if (view >= 0) a["bufferView"] = view;
        j["accessors"].push_back(a);
        return int(j["accessors"].size()) - 1;
    }

    Glb(const Geometry& g, const Encoded* draco, int material = -1) {
        const std::size_t n = g.vertices();
        auto floats = [&](const std::vector<float>& v, const char* type, int comps) {
            return accessor(draco ? -1 : view(v.data(), v.size() * 4), v.size() / std::size_t(comps), 5126, type);
        };
        Json attrs = {{"POSITION", floats(g.pos, "VEC3", 3)}};
        // POSITION needs min and max (the spec's rule, which tinygltf does not check).
        Json& pa = j["accessors"][0];
        pa["min"] = pa["max"] = Json::array();
        for (int c = 0; c < 3; ++c) {
            float lo = g.pos[std::size_t(c)], hi = lo;
            for (std::size_t i = 0; i < n; ++i) lo = std::min(lo, g.pos[3 * i + std::size_t(c)]), hi = std::max(hi, g.pos[3 * i + std::size_t(c)]);
            pa["min"].push_back(lo);
            pa["max"].push_back(hi);
        }
        if (!g.nrm.empty()) attrs["NORMAL"] = floats(g.nrm, "VEC3", 3);
        if (!g.uv.empty()) attrs["TEXCOORD_0"] = floats(g.uv, "VEC2", 2);
        Json prim = {{"attributes", attrs},
                     {"indices", accessor(draco ? -1 : view(g.idx.data(), g.idx.size() * 4), g.idx.size(), 5125, "SCALAR")}};
        if (material >= 0) prim["material"] = material;
        if (draco) {
            Json ids = {{"POSITION", draco->pos_id}};
            if (draco->nrm_id >= 0) ids["NORMAL"] = draco->nrm_id;
            if (draco->uv_id >= 0) ids["TEXCOORD_0"] = draco->uv_id;
            prim["extensions"]["KHR_draco_mesh_compression"] = {{"bufferView", view(draco->bytes.data(), draco->bytes.size())},
                                                                 {"attributes", ids}};
            j["extensionsUsed"] = j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
        }
        j["meshes"] = {{{"primitives", {prim}}}};
    }

    Json& draco_ext() { return j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]; }

    fs::path write(const fs::path& file) {
        while (bin.size() % 4) bin += '\0';
        if (!j.contains("buffers")) j["buffers"] = {{{"byteLength", bin.size()}}};
        std::string json = j.dump();
        while (json.size() % 4) json += ' ';
        std::string out = "glTF";
        auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
        u32(2);
        u32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
        u32(std::uint32_t(json.size()));
        out += "JSON" + json;
        u32(std::uint32_t(bin.size()));
        out += std::string("BIN\0", 4) + bin;
        write_text(file, out);
        return file;
    }
};

// A 2 × 2 square in y = 0 over [-1, 1]², `cells` to a side, two triangles a
// cell, facing +y; normals tilted by position (so that they show in Phong
// shading) and texture coordinates (x, z) mapped to [0, 1]².
Geometry square(int cells) {
    Geometry g;
    for (int i = 0; i <= cells; ++i)
        for (int k = 0; k <= cells; ++k) {
            const float x = -1 + 2.f * float(k) / float(cells), z = -1 + 2.f * float(i) / float(cells);
            g.pos.insert(g.pos.end(), {x, 0.f, z});
            const glm::vec3 n = glm::normalize(glm::vec3(0.4f * x, 1.f, 0.3f * z * z));
            g.nrm.insert(g.nrm.end(), {n.x, n.y, n.z});
            g.uv.insert(g.uv.end(), {(x + 1) / 2, (z + 1) / 2});
        }
    for (int i = 0; i < cells; ++i)
        for (int k = 0; k < cells; ++k) {
            const std::uint32_t a = std::uint32_t(i * (cells + 1) + k), b = a + 1, c = a + std::uint32_t(cells) + 1, d = c + 1;
            g.idx.insert(g.idx.end(), {a, c, b, b, c, d});  // counter-clockwise seen from +y
        }
    return g;
}

// The scene around a .glb: a camera above, looking down, one directional
// light from above and to the side, the file's normals (or faces').
Scene scene_of(const fs::path& glb, const std::string& extra_object = "", const LoadOptions& o = {}) {
    return scene_from_json(R"({
      "camera": {"eye": [0, 5, 0.001], "target": [0, 0, 0], "up": [0, 0, -1], "fovy": 20},
      "image": {"width": 48, "height": 48},
      "objects": [{"shape": "gltf", "file": ")" + glb.filename().string() + "\"" + extra_object + R"(}],
      "lights": [{"type": "directional", "direction": [0.5, -1, -0.4], "intensity": 1, "shadows": false}]
    })", o, glb.parent_path());
}

bool same(const Film& a, const Film& b) {
    return a.color.size() == b.color.size() && std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(Color)) == 0;
}

}  // namespace

// Unquantized, sequentially encoded: Draco hands back the very floats, so
// the scene renders bit for bit as the uncompressed file, through the import
// helper (whose reply carries the decoded meshes). The normals matter (the
// faces' normals give another image) and come through exactly (normalized
// as glanz normalizes file normals), and so do the texture coordinates with
// glTF's v flipped as for uncompressed data.
TEST(GltfDraco, LosslessEncodingRendersAsTheUncompressedFile) {
    TempDir dir;
    const Geometry g = square(6);
    const Encoded e = encode(g, 0, true);
    const fs::path plain = Glb(g, nullptr).write(dir / "plain.glb");
    const fs::path draco = Glb(g, &e).write(dir / "draco.glb");
    const Scene sp = scene_of(plain), sd = scene_of(draco);
    for (const std::string& w : sd.warnings) EXPECT_EQ(w.find("Draco"), std::string::npos) << w;
    const Film a = render_scene(sp), b = render_scene(sd);
    EXPECT_TRUE(same(a, b));
    EXPECT_FALSE(same(b, render_scene(scene_of(draco, R"(, "normals": "face")"))));

    // Draco's sequential coding puts the points in the order the faces
    // first use them: each decoded vertex is matched to the original at its
    // (unique) position, which must be a one-to-one map.
    const ImportedFile f = import_gltf_in_process(draco, "test");
    ASSERT_EQ(f.meshes.size(), 1u);
    const Mesh& m = f.meshes[0].mesh;
    ASSERT_EQ(m.positions.size(), g.vertices());
    ASSERT_EQ(m.normals.size(), g.vertices());
    ASSERT_EQ(m.uvs.size(), g.vertices());
    ASSERT_EQ(m.triangles.size(), g.idx.size() / 3);
    std::vector<std::size_t> orig(g.vertices());
    std::vector<int> used(g.vertices(), 0);
    for (std::size_t v = 0; v < g.vertices(); ++v) {
        std::size_t k = 0;
        while (k < g.vertices() && !(m.positions[v] == vec3(g.pos[3 * k], g.pos[3 * k + 1], g.pos[3 * k + 2]))) ++k;
        ASSERT_LT(k, g.vertices()) << "decoded vertex " << v << " is at no original position";
        ASSERT_EQ(used[k]++, 0) << k;
        orig[v] = k;
        const glm::dvec3 f3(g.nrm[3 * k], g.nrm[3 * k + 1], g.nrm[3 * k + 2]);
        const glm::dvec3 n = f3 / std::sqrt(glm::dot(f3, f3));
        for (int c = 0; c < 3; ++c) EXPECT_EQ(m.normals[v][c], float(n[c])) << v;
        EXPECT_EQ(m.uvs[v].x, g.uv[2 * k]) << v;
        EXPECT_EQ(m.uvs[v].y, float(1.0 - double(g.uv[2 * k + 1]))) << v;
    }
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(orig[m.triangles[t][c]], g.idx[3 * t + std::size_t(c)]) << t;
}

// 14-bit positions (edgebreaker) on a tilted plane, whose inner vertices are
// moved in the plane off Draco's grid. Draco's step is the largest extent
// over 2^14 − 1; each coordinate comes back within half a step (plus float
// rounding: e below). A triangle's unit normal then moves by at most
// 2(d(|u| + |v|) + d²)/|u × v|, d = 2√3·e its edges' change, and a
// diffuse pixel lit by a directional light (no shadows; the plane fills the
// image, so no silhouette moves, and all triangles were coplanar, so a pixel
// that now sees a neighbour sees the same plane) by at most c times that,
// c = L/(n·l) of the uncompressed image's one value (an ambient term would
// only make c larger).
TEST(GltfDraco, QuantizedPositionsStayWithinTheirStep) {
    TempDir dir;
    Geometry g = square(8);
    g.nrm.clear();
    g.uv.clear();
    std::uint32_t seed = 12345;
    auto jitter = [&] {
        seed = seed * 1664525u + 1013904223u;
        return (float(seed >> 8) / float(1 << 24) - 0.5f) * 0.08f;
    };
    for (std::size_t v = 0; v < g.vertices(); ++v) {
        float& x = g.pos[3 * v];
        float& z = g.pos[3 * v + 2];
        if (std::abs(x) < 1 && std::abs(z) < 1) x += jitter(), z += jitter();
        g.pos[3 * v + 1] = 0.3f * x + 0.2f * z;
    }
    const Encoded e = encode(g, 14, false);
    const fs::path plain = Glb(g, nullptr).write(dir / "plain.glb");
    const fs::path draco = Glb(g, &e).write(dir / "draco.glb");

    float range = 0;
    for (int c = 0; c < 3; ++c) {
        float lo = 1e9f, hi = -1e9f;
        for (std::size_t v = 0; v < g.vertices(); ++v) lo = std::min(lo, g.pos[3 * v + std::size_t(c)]), hi = std::max(hi, g.pos[3 * v + std::size_t(c)]);
        range = std::max(range, hi - lo);
    }
    const double step = double(range) / ((1 << 14) - 1);
    // Float rounding in Draco's quantize and dequantize: a few ulps of
    // coordinates below 2 (2^-22 each) and a relative 1e-5 of the step.
    const double err = 0.5 * step * (1 + 1e-5) + 4 * std::ldexp(1.0, -22);

    // Each decoded vertex lies within `err` of one of the originals (edgebreaker reorders them).
    const ImportedFile f = import_gltf_in_process(draco, "test");
    ASSERT_EQ(f.meshes.size(), 1u);
    const Mesh& m = f.meshes[0].mesh;
    ASSERT_EQ(m.positions.size(), g.vertices());
    ASSERT_EQ(m.triangles.size(), g.idx.size() / 3);
    double worst = 0;
    for (const vec3& p : m.positions) {
        double best = 1e9;
        for (std::size_t v = 0; v < g.vertices(); ++v) {
            double d = 0;
            for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(double(p[c]) - g.pos[3 * v + std::size_t(c)]));
            best = std::min(best, d);
        }
        worst = std::max(worst, best);
    }
    EXPECT_LE(worst, err);
    EXPECT_GT(worst, 0.05 * step);  // the quantization did happen
    std::printf("step %.3g, largest coordinate error %.3g (bound %.3g)\n", step, worst, err);

    double dn = 0;
    const double d = 2 * std::sqrt(3.0) * err;
    for (std::size_t t = 0; t < g.idx.size(); t += 3) {
        auto p = [&](std::size_t k) { return glm::dvec3(g.pos[3 * k], g.pos[3 * k + 1], g.pos[3 * k + 2]); };
        const glm::dvec3 a = p(g.idx[t]), u = p(g.idx[t + 1]) - a, v = p(g.idx[t + 2]) - a;
        dn = std::max(dn, 2 * (d * (glm::length(u) + glm::length(v)) + d * d) / glm::length(glm::cross(u, v)));
    }
    const Film a = render_scene(scene_of(plain, R"(, "normals": "face")"));
    const Film b = render_scene(scene_of(draco, R"(, "normals": "face")"));
    ASSERT_EQ(a.color.size(), b.color.size());
    const glm::dvec3 n = glm::normalize(glm::dvec3(-0.3, 1, -0.2)), l = -glm::normalize(glm::dvec3(0.5, -1, -0.4));
    const double c = double(a.color[0].r) / glm::dot(n, l) + 1e-6;
    const double bound = c * dn + 1e-6;
    double largest = 0;
    for (std::size_t k = 0; k < a.color.size(); ++k) {
        // The reference is flat but for the float rounding of its vertices
        // (the triangles are coplanar to 1e-7).
        EXPECT_NEAR(a.color[k].r, a.color[0].r, 1e-6) << k;
        largest = std::max(largest, std::abs(double(b.color[k].r) - a.color[k].r));
    }
    EXPECT_LE(largest, bound);
    std::printf("pixel value %.6g, largest difference %.3g (bound %.3g)\n", double(a.color[0].r), largest, bound);
}

// Broken Draco primitives exit with status 2 and a message naming the file
// and where in it (read by the import helper, as the command line does).
TEST(GltfDraco, BrokenInputIsAnInputErrorNamingIt) {
    TempDir dir;
    auto expect_error = [&](const fs::path& file, const std::vector<std::string>& parts) {
        const CliResult r = run_glanz("render " + quoted(file) + " -o " + quoted(dir / "out.exr") + " --quiet");
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
        for (const std::string& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << p << "\n" << r.err;
    };
    const std::string ext = "meshes[0].primitives[0].extensions.KHR_draco_mesh_compression";
    const Geometry g = square(4);
    const Encoded e = encode(g, 0, false);
    {
        Glb w(g, &e);
        w.j["bufferViews"][0]["byteLength"] = e.bytes.size() / 2;
        expect_error(w.write(dir / "truncated.glb"), {ext + ".bufferView: Draco cannot decode it"});
    }
    {
        Glb w(g, &e);
        w.draco_ext()["bufferView"] = 7;
        expect_error(w.write(dir / "view_index.glb"), {ext + ".bufferView: refers to bufferViews[7], which does not exist"});
    }
    {
        Glb w(g, &e);
        w.j["bufferViews"][0]["byteLength"] = e.bytes.size() + 64;
        expect_error(w.write(dir / "view_range.glb"), {ext + ".bufferView: bufferViews[0]", "lies outside buffers[0]"});
    }
    {
        Glb w(g, &e);
        w.draco_ext()["attributes"]["NORMAL"] = 9;
        expect_error(w.write(dir / "no_id.glb"), {ext + ".attributes.NORMAL: Draco attribute 9 is not in the Draco data"});
    }
    {
        Glb w(g, &e);
        w.draco_ext()["attributes"]["POSITION"] = e.uv_id;
        expect_error(w.write(dir / "components.glb"),
                     {ext + ".attributes.POSITION: the Draco attribute has 2 components; glTF's POSITION has 3"});
    }
    {
        Glb w(g, &e);
        w.j["accessors"][0]["count"] = g.vertices() + 1;
        expect_error(w.write(dir / "count.glb"), {"accessors[0]: count " + std::to_string(g.vertices() + 1) + " disagrees with the " +
                                                  std::to_string(g.vertices()) + " points of the Draco data in " + ext});
    }
    {
        Glb w(g, &e);
        w.draco_ext()["attributes"]["POSITION"] = -1;
        expect_error(w.write(dir / "negative.glb"), {ext + ".attributes.POSITION: must be a Draco attribute id"});
    }
    {
        draco::PointCloud pc;
        pc.set_num_points(std::uint32_t(g.vertices()));
        Encoded cloud = e;
        cloud.pos_id = add_attribute(pc, draco::GeometryAttribute::POSITION, 3, g.pos);
        cloud.nrm_id = cloud.uv_id = -1;
        draco::Encoder enc;
        draco::EncoderBuffer buf;
        ASSERT_TRUE(enc.EncodePointCloudToBuffer(pc, &buf).ok());
        cloud.bytes.assign(buf.data(), buf.size());
        Geometry points = g;
        points.nrm.clear();
        points.uv.clear();
        expect_error(Glb(points, &cloud).write(dir / "cloud.glb"), {ext + ".bufferView: holds a Draco point cloud, not a triangle mesh"});
    }
}
