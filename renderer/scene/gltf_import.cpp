#include "scene/gltf_import.h"

#include "core/error.h"
#include "scene/file_place.h"
#include "scene/gltf_check.h"
#include "scene/gltf_draco.h"
#include "scene/json_fields.h"
#include "scene/prepare.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

// Base colour textures are read by the renderer from their files, so
// tinygltf decodes no images (no stb_image) and reads no image files; its
// JSON parser is the system's nlohmann-json.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

namespace glanz {

namespace {

using Json = nlohmann::json;
using glm::dmat3;
using glm::dmat4;
using glm::dvec4;

constexpr double pi = 3.14159265358979323846;

// Beyond these the file is a denial of service, not a scene: every node
// instance is visited (a DAG of nodes can multiply them), and the triangles
// are bounded as the scene's are.
constexpr std::size_t max_node_visits = std::size_t(1) << 20;
constexpr int max_node_depth = 1024;

const char* mode_name(int mode) {
    static const char* names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP", "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
    return mode >= 0 && mode <= 6 ? names[mode] : "unknown";
}

std::string list(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
    return out;
}

struct Reader {
    const tinygltf::Model& model;
    std::string where, name;

    [[noreturn]] void fail(const std::string& path, const std::string& what) const {
        throw InputError(file_place(where, "glTF", name) + ": " + path + ": " + what);
    }

    template <class T>
    const T& at(const std::vector<T>& v, int index, const char* array, const std::string& from) const {
        if (index < 0 || std::size_t(index) >= v.size())
            fail(from, "refers to " + std::string(array) + "[" + std::to_string(index) + "], which does not exist");
        return v[std::size_t(index)];
    }

    // The bytes of `count` elements of `element` bytes, `stride` apart, from
    // `offset` in buffer view `view`, checked against what tinygltf holds.
    const unsigned char* span(int view, std::size_t offset, std::size_t count, std::size_t element, std::size_t stride,
                              const std::string& path) const {
        const tinygltf::BufferView& bv = at(model.bufferViews, view, "bufferViews", path);
        const std::string bv_path = "bufferViews[" + std::to_string(view) + "]";
        const tinygltf::Buffer& b = at(model.buffers, bv.buffer, "buffers", bv_path + ".buffer");
        if (stride == 0) stride = bv.byteStride ? bv.byteStride : element;
        const long double need = count == 0 ? 0.0L : (long double)offset + (long double)stride * (count - 1) + element;
        if (need > (long double)bv.byteLength)
            fail(path, std::to_string(count) + " elements need " + std::to_string((unsigned long long)need) + " bytes of " +
                           bv_path + ", which has " + std::to_string(bv.byteLength));
        if ((long double)bv.byteOffset + bv.byteLength > (long double)b.data.size())
            fail(bv_path, "lies outside buffers[" + std::to_string(bv.buffer) + "], which holds " +
                              std::to_string(b.data.size()) + " bytes");
        return b.data.data() + bv.byteOffset + offset;
    }

    // Accessor `index` as doubles, `comps` per element: float components, or
    // with `integers` unsigned bytes, shorts or ints (indices). Sparse
    // substitutions are applied.
    std::vector<double> read(int index, int comps, bool integers, const std::string& from) const {
        const tinygltf::Accessor& a = at(model.accessors, index, "accessors", from);
        const std::string path = "accessors[" + std::to_string(index) + "]";
        const int ct = a.componentType;
        const bool ok_type = integers ? (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                                         ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                                      : ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
        if (!ok_type || a.normalized)
            fail(path, integers ? "indices must be unsigned byte, short or int" : "must hold floats (KHR_mesh_quantization is not read)");
        if (tinygltf::GetNumComponentsInType(std::uint32_t(a.type)) != comps)
            fail(path, "must have " + std::to_string(comps) + " components per element");
        if (a.count > max_scene_triangles * 3)
            fail(path, "count " + std::to_string(a.count) + " exceeds the limit of " + std::to_string(max_scene_triangles * 3));
        const std::size_t csize = std::size_t(tinygltf::GetComponentSizeInBytes(std::uint32_t(ct)));
        auto value = [&](const unsigned char* p, int type) -> double {
            if (type == TINYGLTF_COMPONENT_TYPE_FLOAT) { float f; std::memcpy(&f, p, 4); return f; }
            if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return *p;
            if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        };
        std::vector<double> out;
        if (a.bufferView >= 0) {
            const tinygltf::BufferView& bv = at(model.bufferViews, a.bufferView, "bufferViews", path + ".bufferView");
            const std::size_t stride = bv.byteStride ? bv.byteStride : csize * std::size_t(comps);
            const unsigned char* p = span(a.bufferView, a.byteOffset, a.count, csize * std::size_t(comps), stride, path);
            out.resize(a.count * std::size_t(comps));
            for (std::size_t i = 0; i < a.count; ++i)
                for (int c = 0; c < comps; ++c) out[i * std::size_t(comps) + std::size_t(c)] = value(p + i * stride + std::size_t(c) * csize, ct);
        } else {
            out.assign(a.count * std::size_t(comps), 0.0);  // the spec's zeros under a sparse accessor
        }
        if (a.sparse.isSparse) {
            const std::string sp = path + ".sparse";
            if (a.sparse.count < 0 || std::size_t(a.sparse.count) > a.count) fail(sp, "count must be in [0, the accessor's count]");
            const std::size_t n = std::size_t(a.sparse.count);
            const int it = a.sparse.indices.componentType;
            if (it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail(sp + ".indices.componentType", "must be an unsigned integer type");
            const std::size_t isize = std::size_t(tinygltf::GetComponentSizeInBytes(std::uint32_t(it)));
            const unsigned char* ip = span(a.sparse.indices.bufferView, std::size_t(std::max(0, a.sparse.indices.byteOffset)), n,
                                           isize, isize, sp + ".indices");
            const unsigned char* vp = span(a.sparse.values.bufferView, std::size_t(std::max(0, a.sparse.values.byteOffset)), n,
                                           csize * std::size_t(comps), csize * std::size_t(comps), sp + ".values");
            for (std::size_t k = 0; k < n; ++k) {
                const double e = value(ip + k * isize, it);
                if (!(e < double(a.count))) fail(sp + ".indices", "an element index is not below the accessor's count");
                for (int c = 0; c < comps; ++c)
                    out[std::size_t(e) * std::size_t(comps) + std::size_t(c)] =
                        value(vp + (k * std::size_t(comps) + std::size_t(c)) * csize, ct);
            }
        }
        return out;
    }
};

// A node's own matrix: `matrix` (column-major) or T·R·S.
dmat4 local_matrix(const Reader& r, const tinygltf::Node& n, const std::string& path) {
    auto finite = [&](const std::vector<double>& v, const char* key) {
        for (double x : v)
            if (!std::isfinite(x)) r.fail(path + "." + key, "must be finite");
    };
    finite(n.matrix, "matrix");
    finite(n.translation, "translation");
    finite(n.rotation, "rotation");
    finite(n.scale, "scale");
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) r.fail(path + ".matrix", "must have 16 numbers");
        return glm::make_mat4(n.matrix.data());
    }
    dmat4 m(1.0);
    if (!n.translation.empty()) {
        if (n.translation.size() != 3) r.fail(path + ".translation", "must have 3 numbers");
        m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4) r.fail(path + ".rotation", "must have 4 numbers");
        const glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // stored x, y, z, w
        if (!(glm::length(q) > 0)) r.fail(path + ".rotation", "must not be zero");
        m = m * glm::mat4_cast(glm::normalize(q));
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3) r.fail(path + ".scale", "must have 3 numbers");
        m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    }
    return m;
}

glm::dvec3 color3(const Reader& r, const std::vector<double>& c, const std::string& path, glm::dvec3 def) {
    if (c.empty()) return def;
    if (c.size() < 3) r.fail(path, "must have 3 components");
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(c[i]) || c[i] < 0) r.fail(path, "must be finite and non-negative");
    return {c[0], c[1], c[2]};
}

struct Import {
    Reader r;
    ImportedFile out;
    GltfContent content;
    std::set<int> used_materials, warned_modes_meshes, warned_morph, warned_colors;
    std::size_t visits = 0, triangles = 0;
    int default_material = -1;
    // The "indices" of Draco primitives, which tinygltf does not see (see
    // strip_draco_indices), and the decoded primitives.
    std::map<std::pair<int, int>, int> draco_indices{};
    std::map<std::pair<int, int>, DracoPrimitive> draco{};

    void warn(const std::string& w) { content.warnings.push_back(w); }

    int material_slot(int m, const std::string& from) {
        if (m < 0) {
            // The spec's default material: white, one-sided.
            if (default_material < 0) {
                Material d;
                d.name = r.name.substr(r.name.find_last_of('/') + 1) + ":(glTF default)";
                d.diffuse = d.ambient = Color(float(1 / pi));
                d.specular = Color(0.f);
                default_material = int(out.materials.size());
                out.materials.push_back(d);
                out.textures.emplace_back();
            }
            return default_material;
        }
        (void)r.at(r.model.materials, m, "materials", from);
        used_materials.insert(m);
        return m;
    }

    // The geometry of a KHR_draco_mesh_compression primitive, decoded once
    // per primitive however many nodes instance it. The accessors the
    // primitive names must agree with the Draco data in their counts.
    void read_draco(int mesh_index, int p, const tinygltf::Value& ext, const std::string& texcoord, const std::string& path,
                    std::vector<double>& P, std::vector<double>& N, std::vector<double>& T, std::vector<double>& I) {
        const tinygltf::Primitive& prim = r.model.meshes[std::size_t(mesh_index)].primitives[std::size_t(p)];
        const std::string dpath = path + ".extensions.KHR_draco_mesh_compression";
        auto it = draco.find({mesh_index, p});
        if (it == draco.end()) {
            // check_gltf made sure of the extension's form and its buffer view's range.
            const tinygltf::Value& view = ext.Get("bufferView");
            const tinygltf::Value& attrs = ext.Get("attributes");
            if (!view.IsNumber() || !attrs.IsObject()) r.fail(dpath, "needs a bufferView and attributes");
            if (!decode_draco)
                r.fail(dpath, "Draco-compressed geometry is decoded only in glanz's import helper glanz-import, "
                              "which did not run");
            const int v = int(view.GetNumberAsDouble());
            const tinygltf::BufferView& bv = r.at(r.model.bufferViews, v, "bufferViews", dpath + ".bufferView");
            const unsigned char* bytes = r.span(v, 0, bv.byteLength, 1, 1, dpath + ".bufferView");
            std::map<std::string, std::uint32_t> ids;
            for (const std::string& name : attrs.Keys()) {
                const tinygltf::Value& id = attrs.Get(name);
                if (!id.IsNumber() || !(id.GetNumberAsDouble() >= 0 && id.GetNumberAsDouble() <= 0xffffffffu))
                    r.fail(dpath + ".attributes." + name, "must be a Draco attribute id (a non-negative integer)");
                ids[name] = std::uint32_t(id.GetNumberAsDouble());
            }
            it = draco.emplace(std::make_pair(mesh_index, p),
                               decode_draco(bytes, bv.byteLength, ids, ids.count(texcoord) ? texcoord : "", max_scene_triangles * 3,
                                            max_scene_triangles, file_place(r.where, "glTF", r.name) + ": " + dpath))
                     .first;
            const DracoPrimitive& d = it->second;
            auto agree = [&](int accessor, const std::string& from, std::size_t want, const char* what) {
                const tinygltf::Accessor& a = r.at(r.model.accessors, accessor, "accessors", from);
                if (a.count != want)
                    r.fail("accessors[" + std::to_string(accessor) + "]", "count " + std::to_string(a.count) + " disagrees with the " +
                                                                               std::to_string(want) + " " + what + " of the Draco data in " + dpath);
            };
            for (const auto& [name, accessor] : prim.attributes)
                if (ids.count(name)) agree(accessor, path + ".attributes." + name, d.points, "points");
            if (const auto ind = draco_indices.find({mesh_index, p}); ind != draco_indices.end())
                agree(ind->second, path + ".indices", d.indices.size(), "indices");
        }
        const DracoPrimitive& d = it->second;
        P.assign(d.positions.begin(), d.positions.end());
        N.assign(d.normals.begin(), d.normals.end());
        T.assign(d.texcoords.begin(), d.texcoords.end());
        I.assign(d.indices.begin(), d.indices.end());
    }

    void add_primitive(int mesh_index, int p, const dmat4& world) {
        const tinygltf::Mesh& mesh = r.model.meshes[std::size_t(mesh_index)];
        const tinygltf::Primitive& prim = mesh.primitives[std::size_t(p)];
        const std::string path = "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(p) + "]";
        const bool first = warned_modes_meshes.insert(mesh_index * 65536 + p).second;
        if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
            if (first)
                warn(path + ": mode " + mode_name(prim.mode) + " (" + std::to_string(prim.mode) +
                     ") is skipped: only TRIANGLES are read");
            return;
        }
        if (!prim.targets.empty() && warned_morph.insert(mesh_index).second)
            warn("meshes[" + std::to_string(mesh_index) + "]: morph targets are ignored (the base shape is used)");
        for (const auto& [attr, acc] : prim.attributes)
            if (attr.rfind("COLOR_", 0) == 0 && warned_colors.insert(mesh_index).second)
                warn("meshes[" + std::to_string(mesh_index) + "]: vertex colours (" + attr + ") are not applied");
        const auto pos = prim.attributes.find("POSITION");
        if (pos == prim.attributes.end()) {
            if (first) warn(path + ": has no POSITION and is skipped");
            return;
        }
        // The texture coordinates of the base colour's set (glTF's v runs
        // down from the image's top, glanz's up from its bottom), read
        // where the set has floats.
        const int set = prim.material >= 0 && std::size_t(prim.material) < r.model.materials.size()
                            ? std::max(0, r.model.materials[std::size_t(prim.material)].pbrMetallicRoughness.baseColorTexture.texCoord)
                            : 0;
        const std::string texcoord = "TEXCOORD_" + std::to_string(set);
        std::vector<double> P, N, T, I;
        if (const auto dx = prim.extensions.find("KHR_draco_mesh_compression"); dx != prim.extensions.end()) {
            read_draco(mesh_index, p, dx->second, texcoord, path, P, N, T, I);
        } else {
            P = r.read(pos->second, 3, false, path + ".attributes.POSITION");
            if (const auto nit = prim.attributes.find("NORMAL"); nit != prim.attributes.end()) {
                N = r.read(nit->second, 3, false, path + ".attributes.NORMAL");
                if (N.size() != P.size()) r.fail(path + ".attributes.NORMAL", "must have as many elements as POSITION");
            }
            if (const auto tit = prim.attributes.find(texcoord); tit != prim.attributes.end()) {
                const tinygltf::Accessor& ta = r.at(r.model.accessors, tit->second, "accessors", path + ".attributes." + tit->first);
                if (ta.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT && !ta.normalized) {
                    T = r.read(tit->second, 2, false, path + ".attributes." + tit->first);
                    if (T.size() / 2 != P.size() / 3) r.fail(path + ".attributes." + tit->first, "must have as many elements as POSITION");
                } else if (first) {
                    warn(path + ": " + tit->first + " is not read: only float texture coordinates are (KHR_mesh_quantization is not)");
                }
            }
            if (prim.indices >= 0) I = r.read(prim.indices, 1, true, path + ".indices");
            else
                for (std::size_t i = 0; i < P.size() / 3; ++i) I.push_back(double(i));
        }
        const std::size_t nv = P.size() / 3;
        if (I.size() % 3 && first)
            warn(path + ": " + std::to_string(I.size()) + " indices are not a multiple of 3: the last " +
                 std::to_string(I.size() % 3) + " are ignored");
        for (double i : I)
            if (!(i < double(nv)))
                r.fail(path + ".indices", "index " + std::to_string((unsigned long long)i) + " is out of range: the primitive has " +
                                              std::to_string(nv) + " vertices");
        const std::size_t nt = I.size() / 3;
        if (nt > max_scene_triangles - triangles)
            r.fail(path, "the file's nodes instance more than " + std::to_string(max_scene_triangles) + " triangles");
        triangles += nt;

        ImportedMesh im;
        im.material_slot = material_slot(prim.material, path + ".material");
        Mesh& m = im.mesh;
        const dmat3 normal_matrix = glm::transpose(glm::inverse(dmat3(world)));
        const bool flip = glm::determinant(dmat3(world)) < 0;  // a mirroring node keeps its front side
        m.positions.resize(nv);
        for (std::size_t v = 0; v < nv; ++v)
            m.positions[v] = vec3(world * dvec4(P[3 * v], P[3 * v + 1], P[3 * v + 2], 1.0));
        if (!N.empty()) {
            m.normals.resize(nv);
            // Zero or broken normals stay so: prepare() repairs them with a warning.
            for (std::size_t v = 0; v < nv; ++v) {
                const glm::dvec3 n = normal_matrix * glm::dvec3(N[3 * v], N[3 * v + 1], N[3 * v + 2]);
                const double len = glm::length(n);
                m.normals[v] = len > 0 && std::isfinite(len) ? vec3(n / len) : vec3(n);
            }
        }
        if (!T.empty()) {
            m.uvs.resize(nv);
            for (std::size_t v = 0; v < nv; ++v) m.uvs[v] = vec2(float(T[2 * v]), float(1.0 - T[2 * v + 1]));
        }
        for (std::size_t t = 0; t < nt; ++t) {
            const uvec3 tri(static_cast<unsigned>(I[3 * t]), static_cast<unsigned>(I[3 * t + (flip ? 2 : 1)]),
                            static_cast<unsigned>(I[3 * t + (flip ? 1 : 2)]));
            if (!(is_finite(m.positions[tri.x]) && is_finite(m.positions[tri.y]) && is_finite(m.positions[tri.z]))) {
                ++out.skipped_nonfinite;
                continue;
            }
            m.triangles.push_back(tri);
        }
        weld_vertices(m);
        if (m.triangles.empty()) return;
        const bool two_sided = prim.material >= 0 && r.model.materials[std::size_t(prim.material)].doubleSided;
        out.meshes.push_back(std::move(im));
        content.two_sided.push_back(two_sided);
    }

    void visit(int index, const dmat4& parent, std::vector<char>& on_path, int depth, const std::string& from) {
        const tinygltf::Node& node = r.at(r.model.nodes, index, "nodes", from);
        const std::string path = "nodes[" + std::to_string(index) + "]";
        if (on_path[std::size_t(index)]) r.fail(path, "is its own ancestor (the node hierarchy has a cycle)");
        if (depth > max_node_depth) r.fail(path, "lies deeper than " + std::to_string(max_node_depth) + " nodes");
        if (++visits > max_node_visits) r.fail(path, "the hierarchy has more than " + std::to_string(max_node_visits) + " node instances");
        on_path[std::size_t(index)] = 1;
        const dmat4 world = parent * local_matrix(r, node, path);
        if (node.mesh >= 0) {
            const tinygltf::Mesh& mesh = r.at(r.model.meshes, node.mesh, "meshes", path + ".mesh");
            for (std::size_t p = 0; p < mesh.primitives.size(); ++p) add_primitive(node.mesh, int(p), world);
        }
        const glm::dvec3 origin(world * dvec4(0, 0, 0, 1));
        const bool placed = node.camera >= 0 || node.extensions.count("KHR_lights_punctual");
        if (placed && !(std::max({std::abs(origin.x), std::abs(origin.y), std::abs(origin.z)}) <= max_coordinate))
            r.fail(path, "places its camera or light beyond 1e15");
        auto axis = [&](double x, double y, double z) {
            const glm::dvec3 a(world * dvec4(x, y, z, 0));
            const double len = glm::length(a);
            if (!(len > 0) || !std::isfinite(len)) r.fail(path, "its transform collapses the camera's or light's axes");
            return a / len;
        };
        if (node.camera >= 0) {
            const tinygltf::Camera& c = r.at(r.model.cameras, node.camera, "cameras", path + ".camera");
            GltfCamera gc;
            gc.index = node.camera;
            gc.name = c.name;
            gc.node = node.name;
            const std::string cp = "cameras[" + std::to_string(node.camera) + "]";
            if (c.type == "perspective") {
                gc.yfov = c.perspective.yfov;
                gc.aspect = c.perspective.aspectRatio;
                gc.znear = c.perspective.znear;
                gc.zfar = c.perspective.zfar;
                // aspectRatio and zfar are 0 where the file has none (check_gltf checked those it has).
                if (!(gc.yfov > 0 && gc.yfov < pi)) r.fail(cp + ".perspective.yfov", "must be in (0, π) radians");
                if (!(gc.znear > 0)) r.fail(cp + ".perspective.znear", "must be positive");
            } else if (c.type == "orthographic") {
                gc.orthographic = true;
                gc.xmag = c.orthographic.xmag;
                gc.ymag = c.orthographic.ymag;
                gc.znear = c.orthographic.znear;
                gc.zfar = c.orthographic.zfar;
                if (!(gc.xmag != 0 && std::isfinite(gc.xmag) && std::abs(gc.xmag) <= max_coordinate))
                    r.fail(cp + ".orthographic.xmag", "must be finite and not zero");
                if (!(gc.ymag != 0 && std::isfinite(gc.ymag) && std::abs(gc.ymag) <= max_coordinate))
                    r.fail(cp + ".orthographic.ymag", "must be finite and not zero");
                if (!(gc.znear >= 0)) r.fail(cp + ".orthographic.znear", "must not be negative");
                if (!(gc.zfar > gc.znear)) r.fail(cp + ".orthographic.zfar", "must be greater than znear");
            } else {
                r.fail(cp + ".type", "must be perspective or orthographic, got \"" + c.type + "\"");
            }
            gc.eye = origin;
            gc.forward = axis(0, 0, -1);
            gc.up = axis(0, 1, 0);
            content.cameras.push_back(gc);
        }
        if (const auto ext = node.extensions.find("KHR_lights_punctual"); ext != node.extensions.end()) {
            const tinygltf::Value& v = ext->second;
            if (!v.IsObject() || !v.Has("light") || !v.Get("light").IsInt())
                r.fail(path + ".extensions.KHR_lights_punctual", "needs an integer \"light\"");
            const int li = v.Get("light").GetNumberAsInt();
            const tinygltf::Light& l = r.at(r.model.lights, li, "KHR_lights_punctual.lights", path + ".extensions.KHR_lights_punctual.light");
            const std::string lp = "extensions.KHR_lights_punctual.lights[" + std::to_string(li) + "]";
            GltfLight gl;
            gl.index = li;
            gl.name = l.name;
            gl.node = node.name;
            gl.type = l.type;
            if (l.type != "point" && l.type != "spot" && l.type != "directional")
                r.fail(lp + ".type", "must be point, spot or directional, got \"" + l.type + "\"");
            if (!(l.intensity >= 0 && std::isfinite(l.intensity))) r.fail(lp + ".intensity", "must be finite and non-negative");
            gl.intensity = color3(r, l.color, lp + ".color", glm::dvec3(1.0)) * l.intensity;
            if (std::max({gl.intensity.x, gl.intensity.y, gl.intensity.z}) > 3e38)
                r.fail(lp, "color × intensity exceeds 3e38");
            if (!(l.range >= 0 && l.range <= max_coordinate)) r.fail(lp + ".range", "must be positive, at most 1e15");
            gl.range = l.type == "directional" ? 0.0 : l.range;
            if (l.type == "spot") {
                gl.inner = l.spot.innerConeAngle;
                gl.outer = l.spot.outerConeAngle;
                if (!(gl.outer > 0 && gl.outer <= pi / 2)) r.fail(lp + ".spot.outerConeAngle", "must be in (0, π/2]");
                if (!(gl.inner >= 0 && gl.inner < gl.outer)) r.fail(lp + ".spot.innerConeAngle", "must be in [0, outerConeAngle)");
            }
            gl.position = origin;
            gl.direction = axis(0, 0, -1);
            content.lights.push_back(gl);
        }
        if (node.skin >= 0) warn(path + ": its skin is ignored (the mesh is drawn in its bind pose)");
        for (int child : node.children) visit(child, world, on_path, depth + 1, path + ".children");
        on_path[std::size_t(index)] = 0;
    }

    // One warning per kind of dropped material property, naming the
    // materials the scene uses (textures are reported by the loader).
    void material_warnings() {
        std::vector<std::string> emissive, alpha, metal, exts;
        for (int i : used_materials) {
            const tinygltf::Material& m = r.model.materials[std::size_t(i)];
            const std::string nm = out.materials[std::size_t(i)].name;
            if (m.emissiveTexture.index >= 0) emissive.push_back(nm);
            if (m.alphaMode == "MASK" || m.alphaMode == "BLEND") alpha.push_back(nm + " (" + m.alphaMode + ")");
            const auto& pbr = m.pbrMetallicRoughness;
            if (pbr.metallicFactor != 0 || pbr.metallicRoughnessTexture.index >= 0 || pbr.roughnessFactor != 1)
                metal.push_back(nm + " (metallic " + Json(pbr.metallicFactor).dump() + ", roughness " +
                                Json(pbr.roughnessFactor).dump() + ")");
            for (const auto& [ext, v] : m.extensions)
                if (ext != "KHR_materials_emissive_strength") exts.push_back(nm + " (" + ext + ")");
        }
        if (!emissive.empty()) warn("emissiveTexture is not applied (the emission is emissiveFactor alone): " + list(emissive));
        if (!alpha.empty()) warn("alphaMode is treated as OPAQUE: " + list(alpha));
        if (!metal.empty())
            warn("metallic-roughness is not modelled (diffuse baseColor/π, no highlight): " + list(metal));
        if (!exts.empty()) warn("material extensions are not read: " + list(exts));
    }
};

// A URI's %XX escapes decoded (tinygltf keeps the URI as written).
std::string decode_uri(const std::string& uri) {
    std::string out;
    for (std::size_t k = 0; k < uri.size(); ++k) {
        if (uri[k] == '%' && k + 2 < uri.size() && std::isxdigit((unsigned char)uri[k + 1]) && std::isxdigit((unsigned char)uri[k + 2])) {
            out += char(std::stoi(uri.substr(k + 1, 2), nullptr, 16));
            k += 2;
        } else {
            out += uri[k];
        }
    }
    return out;
}

// The baseColorTexture into `out`: a file beside the glTF file, or the
// bytes of an image embedded in it (a data: URI or a buffer view, as the
// image loader kept them); nothing (with a warning naming the material)
// where glanz cannot apply it.
void base_color_texture(const Reader& r, const tinygltf::TextureInfo& ti, Material& out,
                        std::vector<std::string>& warnings) {
    const std::string& material = out.name;
    if (ti.index < 0) return;
    const std::string not_applied = "material " + material + ": its baseColorTexture (textures[" + std::to_string(ti.index) + "]) ";
    const tinygltf::Texture& tex = r.model.textures[std::size_t(ti.index)];
    if (tex.source < 0) return;
    const tinygltf::Image& image = r.model.images[std::size_t(tex.source)];
    const bool embedded = image.uri.empty() || image.uri.rfind("data:", 0) == 0;
    if (embedded && image.image.empty()) {
        warnings.push_back(not_applied + "is an embedded image without data: not applied");
        return;
    }
    if (ti.texCoord < 0 || ti.texCoord > 1) {
        warnings.push_back(not_applied + "reads TEXCOORD_" + std::to_string(ti.texCoord) + ": only TEXCOORD_0 and _1 are read; not applied");
        return;
    }
    if (ti.extensions.count("KHR_texture_transform"))
        warnings.push_back(not_applied + "has a KHR_texture_transform, which is ignored: the texture coordinates are used as they are");
    if (tex.sampler >= 0) {
        const tinygltf::Sampler& sm = r.model.samplers[std::size_t(tex.sampler)];
        if (sm.wrapS != TINYGLTF_TEXTURE_WRAP_REPEAT || sm.wrapT != TINYGLTF_TEXTURE_WRAP_REPEAT)
            warnings.push_back(not_applied + "asks for a wrap mode other than REPEAT: REPEAT is used");
    }
    if (embedded) {
        // Named for messages as the image of the file, with the extension of
        // its type so that OpenImageIO picks its reader.
        const std::string& mime = image.mimeType;
        const std::string ext = mime == "image/png" ? ".png" : mime == "image/jpeg" ? ".jpg" : "";
        out.diffuse_texture = r.name + ": images[" + std::to_string(tex.source) + "]" + ext;
        out.diffuse_texture_bytes = std::make_shared<const std::vector<unsigned char>>(image.image);
        return;
    }
    const std::filesystem::path dir = std::filesystem::path(r.name).parent_path();
    std::error_code ec;
    out.diffuse_texture =
        std::filesystem::exists(dir / image.uri, ec) ? (dir / image.uri).string() : (dir / decode_uri(image.uri)).string();
}

Material convert_material(const Reader& r, const tinygltf::Material& m, int i, const std::string& prefix, std::string& textures,
                          std::vector<std::string>& warnings) {
    Material out;
    out.name = prefix + (m.name.empty() ? "materials[" + std::to_string(i) + "]" : m.name);
    const std::string path = "materials[" + std::to_string(i) + "].pbrMetallicRoughness.baseColorFactor";
    const glm::dvec3 base = color3(r, m.pbrMetallicRoughness.baseColorFactor, path, glm::dvec3(1.0));
    // The glTF BRDF's diffuse lobe is baseColor/π; glanz's model has no 1/π
    // (docs/conventions.md), so it goes into rd.
    out.diffuse = Color(float(base.x / pi), float(base.y / pi), float(base.z / pi));
    out.ambient = out.diffuse;
    out.specular = Color(0.f);
    // The emitted radiance is emissiveFactor times KHR_materials_emissive_strength's
    // factor, in the units of the reflected light: glanz's emission (GL_EMISSION).
    const std::string epath = "materials[" + std::to_string(i) + "]";
    glm::dvec3 emission = color3(r, m.emissiveFactor, epath + ".emissiveFactor", glm::dvec3(0.0));
    if (const auto it = m.extensions.find("KHR_materials_emissive_strength"); it != m.extensions.end()) {
        const tinygltf::Value& k = it->second.Get("emissiveStrength");
        if (k.IsNumber()) {
            const double f = k.GetNumberAsDouble();
            if (!std::isfinite(f) || f < 0)
                r.fail(epath + ".extensions.KHR_materials_emissive_strength.emissiveStrength", "must be finite and non-negative");
            emission *= f;
        }
    }
    out.emission = saturate_finite(Color(float(emission.x), float(emission.y), float(emission.z)));
    // glTF 2.0 makes a reference past its array an invalid file: an error,
    // as a material past its array is, whether glanz applies the map or not.
    const std::pair<const char*, int> refs[] = {
        {"pbrMetallicRoughness.baseColorTexture", m.pbrMetallicRoughness.baseColorTexture.index},
        {"pbrMetallicRoughness.metallicRoughnessTexture", m.pbrMetallicRoughness.metallicRoughnessTexture.index},
        {"normalTexture", m.normalTexture.index},
        {"occlusionTexture", m.occlusionTexture.index},
        {"emissiveTexture", m.emissiveTexture.index}};
    for (const auto& [key, index] : refs)
        if (index >= 0) (void)r.at(r.model.textures, index, "textures", epath + "." + key + ".index");
    std::vector<std::string> maps;
    auto tex = [&](const char* kind, int index) {
        if (index < 0) return;
        std::string s = std::string(kind) + " textures[" + std::to_string(index) + "]";
        const int src = r.model.textures[std::size_t(index)].source;
        if (src >= 0 && !r.model.images[std::size_t(src)].uri.empty() && r.model.images[std::size_t(src)].uri.rfind("data:", 0) != 0)
            s += " (" + r.model.images[std::size_t(src)].uri + ")";
        maps.push_back(s);
    };
    base_color_texture(r, m.pbrMetallicRoughness.baseColorTexture, out, warnings);
    if (out.diffuse_texture.empty()) tex("baseColorTexture", m.pbrMetallicRoughness.baseColorTexture.index);
    tex("metallicRoughnessTexture", m.pbrMetallicRoughness.metallicRoughnessTexture.index);
    tex("normalTexture", m.normalTexture.index);
    tex("occlusionTexture", m.occlusionTexture.index);
    tex("emissiveTexture", m.emissiveTexture.index);
    textures = list(maps);
    return out;
}

// Keeps an embedded image's file bytes as they are (tinygltf calls this for
// data: URIs and buffer views only): OpenImageIO decodes them later, with
// the other textures.
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                      int size, void*) {
    if (size > 0) image->image.assign(bytes, bytes + size);
    return true;
}

Json vec_json(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }
glm::dvec3 json_vec(const Json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

}  // namespace

bool is_gltf_path(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".gltf" || ext == ".glb";
}

// The file's extensionsRequired, read before tinygltf reads the rest: a
// Draco file's accessors have no buffer views, which tinygltf reports first.
std::vector<std::string> required_extensions(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::string text;
    char head[20] = {};
    in.read(head, 20);
    if (in.gcount() == 20 && std::memcmp(head, "glTF", 4) == 0) {
        std::uint32_t length = 0;
        std::memcpy(&length, head + 12, 4);
        if (length > (1u << 30)) return {};
        text.resize(length);
        in.read(text.data(), std::streamsize(length));
        text.resize(std::size_t(in.gcount()));
    } else {
        in.clear();
        in.seekg(0);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const Json j = Json::parse(text, nullptr, false);
    std::vector<std::string> out;
    if (j.is_object() && j.contains("extensionsRequired") && j["extensionsRequired"].is_array())
        for (const Json& e : j["extensionsRequired"])
            if (e.is_string()) out.push_back(e.get<std::string>());
    return out;
}

// tinygltf 2.7 refuses an indices accessor without a buffer view, which a
// Draco primitive's may be: the JSON tinygltf reads has the "indices" of
// Draco primitives taken out (into `indices`, by mesh and primitive, for
// the count check), and `bytes` is the file so changed. False, with nothing
// read, where no Draco primitive has indices.
bool strip_draco_indices(const std::filesystem::path& file, bool glb, std::string& bytes,
                         std::map<std::pair<int, int>, int>& indices) {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
    std::uint32_t json_length = 0;
    std::size_t json_from = 0;
    if (glb) {
        if (bytes.size() < 20) return false;  // tinygltf reports it
        std::memcpy(&json_length, bytes.data() + 12, 4);
        if (json_length > bytes.size() - 20) return false;
        json_from = 20;
    } else {
        json_length = std::uint32_t(std::min<std::size_t>(bytes.size(), 0xffffffffu));
    }
    Json j = Json::parse(bytes.begin() + std::ptrdiff_t(json_from), bytes.begin() + std::ptrdiff_t(json_from + json_length), nullptr, false);
    if (!j.is_object() || !j.contains("meshes") || !j["meshes"].is_array()) return false;
    for (std::size_t m = 0; m < j["meshes"].size(); ++m) {
        Json& mesh = j["meshes"][m];
        if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
        for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
            Json& prim = mesh["primitives"][p];
            if (!prim.is_object() || !prim.contains("indices") || !prim["indices"].is_number_unsigned() || prim["indices"].get<std::uint64_t>() > 0x7fffffff ||
                !prim.contains("extensions") || !prim["extensions"].is_object() ||
                !prim["extensions"].contains("KHR_draco_mesh_compression"))
                continue;
            indices[{int(m), int(p)}] = prim["indices"].get<int>();
            prim.erase("indices");
        }
    }
    if (indices.empty()) return false;
    std::string text = j.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (!glb) {
        bytes = std::move(text);
        return true;
    }
    // The JSON chunk padded with spaces to 4 bytes, as the format asks, then
    // the chunks that followed it.
    while (text.size() % 4) text += ' ';
    const std::size_t rest = std::min(bytes.size(), 20 + ((std::size_t(json_length) + 3) & ~std::size_t(3)));
    std::string out = bytes.substr(0, 12);
    const std::uint32_t chunk = std::uint32_t(text.size()), total = std::uint32_t(20 + text.size() + (bytes.size() - rest));
    std::memcpy(out.data() + 8, &total, 4);
    out.append(reinterpret_cast<const char*>(&chunk), 4);
    out += "JSON";
    out += text;
    out.append(bytes, rest);
    bytes = std::move(out);
    return true;
}

ImportedFile import_gltf_in_process(const std::filesystem::path& file, const std::string& where) {
    const Reader pre{tinygltf::Model{}, where, file.string()};
    for (const std::string& e : required_extensions(file)) {
        if (e == "KHR_lights_punctual" || e == "KHR_materials_emissive_strength" || e == "KHR_draco_mesh_compression") continue;
        pre.fail("extensionsRequired", e + " is required, but glanz does not support it");
    }
    // glanz's own checks of the accessors, buffer views and indices next:
    // tinygltf does not make all of them.
    check_gltf(file, where);
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keep_image_bytes, nullptr);
    std::string err, warn;
    char magic[4] = {};
    std::ifstream(file, std::ios::binary).read(magic, 4);
    const bool glb = std::memcmp(magic, "glTF", 4) == 0;
    std::map<std::pair<int, int>, int> draco_indices;
    std::string bytes;
    bool ok;
    if (strip_draco_indices(file, glb, bytes, draco_indices)) {
        const std::string dir = tinygltf::GetBaseDir(file.string());
        if (bytes.size() > 0xffffffffu) throw InputError(file_place(where, "glTF", file.string()) + ": is larger than 4 GiB");
        ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                               unsigned(bytes.size()), dir)
                 : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), dir);
        bytes.clear();
        bytes.shrink_to_fit();
    } else {
        ok = glb ? loader.LoadBinaryFromFile(&model, &err, &warn, file.string())
                 : loader.LoadASCIIFromFile(&model, &err, &warn, file.string());
    }
    const Reader r{model, where, file.string()};
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        throw InputError(file_place(where, "glTF", file.string()) + ": " + (err.empty() ? "tinygltf cannot read it" : err));
    }
    Import im{r, {}, {}, {}, {}, {}, {}};
    im.draco_indices = std::move(draco_indices);
    std::vector<std::string> unread;
    for (const std::string& e : model.extensionsUsed)
        if (e != "KHR_lights_punctual" && e != "KHR_materials_emissive_strength" && e != "KHR_draco_mesh_compression" && std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(), e) ==
                                              model.extensionsRequired.end())
            unread.push_back(e);
    if (!unread.empty()) im.warn("extensionsUsed: not read: " + list(unread));
    if (!model.animations.empty()) im.warn(std::to_string(model.animations.size()) + " animations are ignored (the static pose is used)");
    if (!model.skins.empty()) im.warn(std::to_string(model.skins.size()) + " skins are ignored (meshes are drawn in their bind pose)");
    std::string w = warn;
    while (!w.empty() && (w.back() == '\n' || w.back() == ' ')) w.pop_back();
    if (!w.empty()) im.warn("tinygltf: " + w);

    // Each texture's image and sampler must exist (the materials' textures
    // are checked with the materials).
    for (std::size_t t = 0; t < model.textures.size(); ++t) {
        const tinygltf::Texture& tex = model.textures[t];
        const std::string tp = "textures[" + std::to_string(t) + "]";
        if (tex.source >= 0) (void)r.at(model.images, tex.source, "images", tp + ".source");
        if (tex.sampler >= 0) (void)r.at(model.samplers, tex.sampler, "samplers", tp + ".sampler");
    }
    const std::string prefix = file.filename().string() + ":";
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
        std::string textures;
        im.out.materials.push_back(convert_material(r, model.materials[i], int(i), prefix, textures, im.content.warnings));
        im.out.textures.push_back(textures);
    }

    // The roots: the default scene's nodes (else the first scene's), else,
    // in a file without scenes, every node that no other node has as a child.
    std::vector<int> roots;
    if (!model.scenes.empty()) {
        const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
        roots = r.at(model.scenes, s, "scenes", "scene").nodes;
        if (model.scenes.size() > 1)
            im.warn("the file has " + std::to_string(model.scenes.size()) + " scenes; only scenes[" + std::to_string(s) + "] is read");
    } else {
        std::vector<char> child(model.nodes.size(), 0);
        for (const tinygltf::Node& n : model.nodes)
            for (int c : n.children)
                if (c >= 0 && std::size_t(c) < child.size()) child[std::size_t(c)] = 1;
        for (std::size_t i = 0; i < model.nodes.size(); ++i)
            if (!child[i]) roots.push_back(int(i));
        if (!model.nodes.empty()) im.warn("the file has no scenes; every root node is read");
    }
    std::vector<char> on_path(model.nodes.size(), 0);
    for (int n : roots) im.visit(n, dmat4(1.0), on_path, 0, "scenes.nodes");
    im.material_warnings();
    if (!model.lights.empty() && im.content.lights.empty())
        im.warn("the file's " + std::to_string(model.lights.size()) + " KHR_lights_punctual lights are used by no node of the scene");

    Json j;
    j["cameras"] = Json::array();
    for (const GltfCamera& c : im.content.cameras)
        j["cameras"].push_back({{"index", c.index}, {"name", c.name}, {"node", c.node}, {"orthographic", c.orthographic},
                                {"yfov", c.yfov}, {"aspect", c.aspect}, {"xmag", c.xmag}, {"ymag", c.ymag},
                                {"znear", c.znear}, {"zfar", c.zfar}, {"eye", vec_json(c.eye)},
                                {"forward", vec_json(c.forward)}, {"up", vec_json(c.up)}});
    j["lights"] = Json::array();
    for (const GltfLight& l : im.content.lights)
        j["lights"].push_back({{"index", l.index}, {"name", l.name}, {"node", l.node}, {"type", l.type},
                               {"intensity", vec_json(l.intensity)}, {"range", l.range}, {"inner", l.inner},
                               {"outer", l.outer}, {"position", vec_json(l.position)}, {"direction", vec_json(l.direction)}});
    j["two_sided"] = Json::array();
    for (char t : im.content.two_sided) j["two_sided"].push_back(bool(t));
    j["warnings"] = im.content.warnings;
    // Names from the file may hold bytes that are not UTF-8: replaced, not refused.
    im.out.gltf = j.dump(-1, ' ', false, Json::error_handler_t::replace);
    return std::move(im.out);
}

GltfContent gltf_content(const ImportedFile& f) {
    GltfContent g;
    const Json j = Json::parse(f.gltf);
    for (const Json& c : j.at("cameras")) {
        GltfCamera gc;
        gc.index = c.at("index");
        gc.name = c.at("name");
        gc.node = c.at("node");
        gc.orthographic = c.at("orthographic");
        gc.yfov = c.at("yfov");
        gc.aspect = c.at("aspect");
        gc.xmag = c.at("xmag");
        gc.ymag = c.at("ymag");
        gc.znear = c.at("znear");
        gc.zfar = c.at("zfar");
        gc.eye = json_vec(c.at("eye"));
        gc.forward = json_vec(c.at("forward"));
        gc.up = json_vec(c.at("up"));
        g.cameras.push_back(gc);
    }
    for (const Json& l : j.at("lights")) {
        GltfLight gl;
        gl.index = l.at("index");
        gl.name = l.at("name");
        gl.node = l.at("node");
        gl.type = l.at("type");
        gl.intensity = json_vec(l.at("intensity"));
        gl.range = l.at("range");
        gl.inner = l.at("inner");
        gl.outer = l.at("outer");
        gl.position = json_vec(l.at("position"));
        gl.direction = json_vec(l.at("direction"));
        g.lights.push_back(gl);
    }
    for (const Json& t : j.at("two_sided")) g.two_sided.push_back(t.get<bool>());
    g.warnings = j.at("warnings").get<std::vector<std::string>>();
    if (g.two_sided.size() != f.meshes.size()) throw std::runtime_error("glTF import: one two_sided flag per mesh expected");
    return g;
}

}  // namespace glanz
