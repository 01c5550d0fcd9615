#include "scene/gltf_check.h"

#include "core/error.h"
#include "scene/file_place.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <vector>

namespace glanz {

namespace {

using Json = nlohmann::json;

struct Fail {
    std::string where;
    [[noreturn]] void operator()(const std::string& what) const { throw InputError(where + ": " + what); }
};

// Where a buffer's bytes are: a range of a file (external .bin, the BIN
// chunk of a .glb) or decoded data: URI text.
struct BufferData {
    std::filesystem::path file;
    std::uint64_t offset = 0, size = 0;
    std::string decoded;
    bool in_memory = false;
    // Why its data is unusable, reported only when a used accessor needs
    // it: Assimp reads only the buffers it needs.
    std::string problem;
};

int base64_value(unsigned char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

std::optional<std::string> decode_base64(const std::string& text, std::size_t from) {
    std::string out;
    out.reserve((text.size() - from) / 4 * 3);
    std::uint32_t acc = 0;
    int bits = 0;
    std::size_t i = from;
    for (; i < text.size() && text[i] != '='; ++i) {
        const int v = base64_value(static_cast<unsigned char>(text[i]));
        if (v < 0) return std::nullopt;
        acc = (acc << 6) | std::uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out += char((acc >> bits) & 0xff);
        }
    }
    for (; i < text.size(); ++i)
        if (text[i] != '=') return std::nullopt;
    return out;
}

// A non-negative integer member, or `fallback` when it is absent.
std::uint64_t uint_member(const Json& obj, const char* key, std::uint64_t fallback, const std::string& path, const Fail& fail) {
    const auto it = obj.find(key);
    if (it == obj.end()) return fallback;
    if (!it->is_number_unsigned()) fail(path + "." + key + ": must be a non-negative integer");
    return it->get<std::uint64_t>();
}

const Json& element(const Json& root, const char* array, std::uint64_t index, const std::string& from, const Fail& fail) {
    const auto it = root.find(array);
    if (it == root.end() || !it->is_array() || index >= it->size())
        fail(from + ": refers to " + array + "[" + std::to_string(index) + "], which does not exist");
    const Json& e = (*it)[index];
    if (!e.is_object()) fail(std::string(array) + "[" + std::to_string(index) + "]: must be an object");
    return e;
}

std::uint64_t component_bytes(std::uint64_t type) {
    switch (type) {
        case 5120: case 5121: return 1;  // (unsigned) byte
        case 5122: case 5123: return 2;  // (unsigned) short
        case 5125: case 5126: return 4;  // unsigned int, float
        default: return 0;
    }
}

std::uint64_t component_count(const std::string& type) {
    static const std::pair<const char*, std::uint64_t> types[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                                  {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    for (const auto& [name, n] : types)
        if (type == name) return n;
    return 0;
}

struct Gltf {
    Json json;
    std::vector<BufferData> buffers;
    std::string name;  // the file, for messages
    Fail fail;  // its messages name the file

    [[noreturn]] void fail_at(const std::string& path, const std::string& what) const { fail(path + ": " + what); }

    // `length` bytes of buffer `b` from `offset`; the range was checked.
    std::string read(std::uint64_t b, std::uint64_t offset, std::uint64_t length) const {
        const BufferData& d = buffers[b];
        if (d.in_memory) return d.decoded.substr(offset, length);
        std::string out(length, '\0');
        std::ifstream in(d.file, std::ios::binary);
        in.seekg(std::streamoff(d.offset + offset));
        in.read(out.data(), std::streamsize(length));
        if (std::uint64_t(in.gcount()) != length) fail_at("buffers[" + std::to_string(b) + "]", "cannot be read");
        return out;
    }
};

// A span of `count` elements of `element_bytes`, `stride` apart, from
// Buffer view `view` (referred to at `from`): its buffer, which must exist
// and be readable, its byte offset, length and stride. Whether the view lies
// inside its buffer is for the caller to check, naming what it needs.
struct ViewRange {
    std::string path;
    std::uint64_t buffer = 0, offset = 0, length = 0, stride = 0;
};
ViewRange view_range(const Gltf& g, std::uint64_t view, const std::string& from) {
    const Json& bv = element(g.json, "bufferViews", view, from, g.fail);
    ViewRange r;
    r.path = "bufferViews[" + std::to_string(view) + "]";
    r.buffer = uint_member(bv, "buffer", ~0ull, r.path, g.fail);
    if (r.buffer >= g.buffers.size()) g.fail_at(r.path + ".buffer", "refers to a buffer that does not exist");
    if (!g.buffers[r.buffer].problem.empty()) g.fail_at("buffers[" + std::to_string(r.buffer) + "]", g.buffers[r.buffer].problem);
    r.offset = uint_member(bv, "byteOffset", 0, r.path, g.fail);
    r.length = uint_member(bv, "byteLength", ~0ull, r.path, g.fail);
    if (r.length == ~0ull) g.fail_at(r.path, "has no byteLength");
    r.stride = uint_member(bv, "byteStride", 0, r.path, g.fail);
    return r;
}

// `offset` in buffer view `view`: checks that it fits and returns the
// buffer and the byte offset of its first element there.
std::pair<std::uint64_t, std::uint64_t> check_span(const Gltf& g, std::uint64_t view, std::uint64_t offset,
                                                   std::uint64_t count, std::uint64_t element_bytes,
                                                   std::uint64_t stride, const std::string& path) {
    const ViewRange r = view_range(g, view, path);
    if (stride == 0) stride = r.stride ? r.stride : element_bytes;
    // Done in long double: counts and offsets from a file may overflow 64 bits.
    const long double need =
        count == 0 ? 0.0L : (long double)offset + (long double)stride * (long double)(count - 1) + (long double)element_bytes;
    if (need > (long double)r.length)
        g.fail_at(path, std::to_string(count) + " elements of " + std::to_string(element_bytes) + " bytes, " +
                            std::to_string(stride) + " apart, from byte " + std::to_string(offset) + " need " +
                            std::to_string((unsigned long long)need) + " bytes, but " + r.path + " has " +
                            std::to_string(r.length));
    if ((long double)r.offset + (long double)r.length > (long double)g.buffers[r.buffer].size)
        g.fail_at(r.path, "bytes " + std::to_string(r.offset) + " to " + std::to_string(r.offset + r.length) +
                               " lie outside buffers[" + std::to_string(r.buffer) + "], which has " +
                               std::to_string(g.buffers[r.buffer].size));
    return {r.buffer, r.offset + offset};
}

// The largest of `count` unsigned integers of `type` (5121, 5123, 5125),
// `stride` apart, in a checked span.
std::uint64_t max_of(const Gltf& g, std::uint64_t buffer, std::uint64_t offset, std::uint64_t count,
                     std::uint64_t type, std::uint64_t stride) {
    const std::uint64_t size = component_bytes(type);
    if (count == 0) return 0;
    // One read of the whole span; an index buffer is small next to what
    // Assimp holds of the same file.
    const std::string bytes = g.read(buffer, offset, stride * (count - 1) + size);
    std::uint64_t largest = 0;
    for (std::uint64_t i = 0; i < count; ++i) {
        const char* p = bytes.data() + i * stride;
        std::uint64_t v = 0;
        if (size == 1) v = std::uint8_t(*p);
        else if (size == 2) { std::uint16_t x; std::memcpy(&x, p, 2); v = x; }
        else { std::uint32_t x; std::memcpy(&x, p, 4); v = x; }
        largest = std::max(largest, v);
    }
    return largest;
}

// Checks that accessor `a` lies inside its data; with `vertices`, it is an
// index accessor whose values must stay below *vertices.
void check_accessor(const Gltf& g, std::uint64_t a, const std::string& from, const std::uint64_t* vertices) {
    const Json& acc = element(g.json, "accessors", a, from, g.fail);
    const std::string path = "accessors[" + std::to_string(a) + "]";
    const std::uint64_t type = uint_member(acc, "componentType", 0, path, g.fail);
    const std::uint64_t csize = component_bytes(type);
    const auto t = acc.find("type");
    const std::uint64_t ncomp = t != acc.end() && t->is_string() ? component_count(t->get<std::string>()) : 0;
    if (csize == 0 || ncomp == 0) g.fail_at(path, "has no valid componentType and type");
    const std::uint64_t count = uint_member(acc, "count", ~0ull, path, g.fail);
    if (count == ~0ull) g.fail_at(path, "has no count");
    const bool index = vertices != nullptr;
    if (index && (ncomp != 1 || (type != 5121 && type != 5123 && type != 5125)))
        g.fail_at(path, "indices must be unsigned byte, short or int scalars");
    auto too_large = [&](std::uint64_t largest, const std::string& in) {
        g.fail_at(from, "index " + std::to_string(largest) + " in " + in + " is out of range: the primitive has " +
                            std::to_string(*vertices) + " vertices");
    };
    if (acc.contains("bufferView")) {
        const std::uint64_t offset = uint_member(acc, "byteOffset", 0, path, g.fail);
        const auto [buffer, start] =
            check_span(g, uint_member(acc, "bufferView", 0, path, g.fail), offset, count, csize * ncomp, 0, path);
        if (index) {
            const Json& bv = element(g.json, "bufferViews", uint_member(acc, "bufferView", 0, path, g.fail), path, g.fail);
            const std::uint64_t stride = uint_member(bv, "byteStride", 0, path, g.fail);
            const std::uint64_t largest = max_of(g, buffer, start, count, type, stride ? stride : csize);
            if (count > 0 && largest >= *vertices) too_large(largest, path);
        }
    }
    if (const auto sp = acc.find("sparse"); sp != acc.end()) {
        const std::string sp_path = path + ".sparse";
        if (!sp->is_object()) g.fail_at(sp_path, "must be an object");
        const std::uint64_t n = uint_member(*sp, "count", 0, sp_path, g.fail);
        const auto ind = sp->find("indices"), val = sp->find("values");
        if (ind == sp->end() || val == sp->end() || !ind->is_object() || !val->is_object())
            g.fail_at(sp_path, "needs indices and values");
        const std::uint64_t itype = uint_member(*ind, "componentType", 0, sp_path + ".indices", g.fail);
        if (itype != 5121 && itype != 5123 && itype != 5125)
            g.fail_at(sp_path + ".indices.componentType", "must be an unsigned integer type");
        const auto [ib, istart] = check_span(g, uint_member(*ind, "bufferView", ~0ull, sp_path + ".indices", g.fail),
                                             uint_member(*ind, "byteOffset", 0, sp_path + ".indices", g.fail), n,
                                             component_bytes(itype), component_bytes(itype), sp_path + ".indices");
        if (n > 0 && max_of(g, ib, istart, n, itype, component_bytes(itype)) >= count)
            g.fail_at(sp_path + ".indices", "an element index is not below the accessor's count " + std::to_string(count));
        const auto [vb, vstart] = check_span(g, uint_member(*val, "bufferView", ~0ull, sp_path + ".values", g.fail),
                                             uint_member(*val, "byteOffset", 0, sp_path + ".values", g.fail), n,
                                             csize * ncomp, csize * ncomp, sp_path + ".values");
        if (index && n > 0) {
            const std::uint64_t largest = max_of(g, vb, vstart, n, type, csize);
            if (largest >= *vertices) too_large(largest, sp_path + ".values");
        }
    }
}

// A KHR_draco_mesh_compression primitive's extension: its buffer view
// exists and lies inside its buffer (the decoder reads all of it), and its
// attributes map names to Draco unique ids. Its accessors may lack buffer
// views (the spec allows it): check_accessor skips those.
void check_draco(const Gltf& g, const Json& prim, const std::string& ppath) {
    const auto exts = prim.find("extensions");
    if (exts == prim.end() || !exts->is_object()) return;
    const auto ext = exts->find("KHR_draco_mesh_compression");
    if (ext == exts->end()) return;
    const std::string path = ppath + ".extensions.KHR_draco_mesh_compression";
    if (!ext->is_object()) g.fail_at(path, "must be an object");
    const auto view = ext->find("bufferView");
    if (view == ext->end() || !view->is_number_unsigned()) g.fail_at(path + ".bufferView", "must be a buffer view index");
    const std::uint64_t v = view->get<std::uint64_t>();
    if (const auto views = g.json.find("bufferViews"); views == g.json.end() || !views->is_array() || v >= views->size())
        g.fail_at(path + ".bufferView", "refers to bufferViews[" + std::to_string(v) + "], which does not exist");
    const ViewRange r = view_range(g, v, path + ".bufferView");
    if ((long double)r.offset + (long double)r.length > (long double)g.buffers[r.buffer].size)
        g.fail_at(path + ".bufferView", r.path + " (bytes " + std::to_string(r.offset) + " to " +
                                            std::to_string(r.offset + r.length) + ") lies outside buffers[" +
                                            std::to_string(r.buffer) + "], which has " +
                                            std::to_string(g.buffers[r.buffer].size));
    const auto attrs = ext->find("attributes");
    if (attrs == ext->end() || !attrs->is_object()) g.fail_at(path + ".attributes", "must be an object");
    for (const auto& [name, id] : attrs->items())
        if (!id.is_number_unsigned() || id.get<std::uint64_t>() > 0xffffffffu)
            g.fail_at(path + ".attributes." + name, "must be a Draco attribute id (a non-negative integer)");
}

// The buffers and where their bytes are; a .glb's BIN chunk is buffer 0's.
void locate_buffers(Gltf& g, const std::filesystem::path& file, std::uint64_t bin_offset, std::uint64_t bin_size, bool glb) {
    const auto it = g.json.find("buffers");
    if (it == g.json.end()) return;
    if (!it->is_array()) g.fail_at("buffers", "must be an array");
    for (std::size_t b = 0; b < it->size(); ++b) {
        const Json& buf = (*it)[b];
        const std::string path = "buffers[" + std::to_string(b) + "]";
        if (!buf.is_object()) g.fail_at(path, "must be an object");
        const std::uint64_t length = uint_member(buf, "byteLength", ~0ull, path, g.fail);
        if (length == ~0ull) g.fail_at(path, "has no byteLength");
        BufferData d;
        const auto uri = buf.find("uri");
        std::uint64_t available = 0;
        if (uri == buf.end()) {
            if (!glb || b != 0) d.problem = "has no uri";
            d.file = file;
            d.offset = bin_offset;
            available = bin_size;
        } else if (!uri->is_string()) {
            d.problem = "uri must be a string";
        } else if (const std::string u = uri->get<std::string>(); u.rfind("data:", 0) == 0) {
            const auto comma = u.find(',');
            auto data = comma == std::string::npos || u.rfind(";base64", comma) == std::string::npos
                            ? std::nullopt
                            : decode_base64(u, comma + 1);
            if (data) {
                d.decoded = std::move(*data);
                d.in_memory = true;
                available = d.decoded.size();
            } else {
                d.problem = "uri: a data: URI must hold valid base64";
            }
        } else {
            d.file = file.parent_path() / u;
            std::error_code ec;
            available = std::filesystem::file_size(d.file, ec);
            if (ec) d.problem = "uri: cannot read " + d.file.string();
        }
        if (d.problem.empty() && available < length)
            d.problem = "byteLength is " + std::to_string(length) + ", but its data has " + std::to_string(available) + " bytes";
        d.size = length;
        g.buffers.push_back(std::move(d));
    }
}

std::uint32_t le32(const char* p) {
    const auto* u = reinterpret_cast<const unsigned char*>(p);
    return std::uint32_t(u[0]) | std::uint32_t(u[1]) << 8 | std::uint32_t(u[2]) << 16 | std::uint32_t(u[3]) << 24;
}

}  // namespace

void check_gltf(const std::filesystem::path& file, const std::string& where) {
    std::error_code ec;
    const std::uint64_t size = std::filesystem::file_size(file, ec);
    if (ec) return;
    std::ifstream in(file, std::ios::binary);
    char head[20] = {};
    in.read(head, sizeof head);
    const std::size_t got = std::size_t(in.gcount());
    in.clear();
    Gltf g;
    g.name = file.string();
    g.fail = Fail{file_place(where, "glTF", g.name)};
    std::uint64_t bin_offset = 0, bin_size = 0;
    const bool glb = got >= 4 && std::memcmp(head, "glTF", 4) == 0;
    std::string text;
    if (glb) {
        // Header (magic, version, length), then chunks of (length, type, data).
        if (got < 20 || le32(head + 4) != 2) return;  // glTF 1.0 binary: Assimp's other reader
        if (std::memcmp(head + 16, "JSON", 4) != 0) g.fail("no JSON chunk after the header");
        const std::uint64_t json_length = le32(head + 12);
        if (20 + json_length > size) g.fail("the JSON chunk runs past the end of the file");
        text.resize(json_length);
        in.seekg(20);
        in.read(text.data(), std::streamsize(json_length));
        const std::uint64_t next = 20 + ((json_length + 3) & ~std::uint64_t(3));
        char chunk[8];
        in.seekg(std::streamoff(next));
        if (next + 8 <= size && in.read(chunk, 8) && std::memcmp(chunk + 4, "BIN\0", 4) == 0) {
            bin_offset = next + 8;
            bin_size = std::min<std::uint64_t>(le32(chunk), size - bin_offset);
        }
    } else {
        const char* first = std::find_if(head, head + got, [](char c) { return !std::isspace((unsigned char)c); });
        if (first == head + got || *first != '{') return;  // not glTF JSON: Assimp decides
        if (size > (std::uint64_t(1) << 30)) return;     // no JSON scene text is that large
        text.resize(size);
        in.seekg(0);
        in.read(text.data(), std::streamsize(size));
    }
    g.json = Json::parse(text, nullptr, false);
    text.clear();
    text.shrink_to_fit();
    if (g.json.is_discarded() || !g.json.is_object()) {
        if (glb) g.fail("the JSON chunk is not valid JSON");
        return;  // Assimp's reader has its own errors for broken JSON
    }
    // glTF 1.0 keeps its objects in dictionaries; only 2.0 is checked.
    const auto asset = g.json.find("asset");
    if (asset == g.json.end() || !asset->is_object() || !asset->contains("version") || !(*asset)["version"].is_string() ||
        (*asset)["version"].get<std::string>().rfind("2", 0) != 0)
        return;
    locate_buffers(g, file, bin_offset, bin_size, glb);

    // The accessors of skins and animations, which Assimp also reads; those
    // of mesh primitives follow. Accessors nothing uses are left unchecked,
    // as Assimp never reads them (Assimp's IncorrectVertexArrays test file
    // has some pointing past its truncated buffer).
    auto check_users = [&](const char* array, const char* sub, std::initializer_list<const char*> keys) {
        const auto it = g.json.find(array);
        if (it == g.json.end() || !it->is_array()) return;
        for (std::size_t i = 0; i < it->size(); ++i) {
            const Json& o = (*it)[i];
            const std::string path = std::string(array) + "[" + std::to_string(i) + "]";
            auto check = [&](const Json& user, const std::string& upath) {
                for (const char* key : keys)
                    if (user.is_object() && user.contains(key) && user[key].is_number_unsigned())
                        check_accessor(g, user[key].get<std::uint64_t>(), upath + "." + key, nullptr);
            };
            if (!sub) check(o, path);
            else if (o.is_object() && o.contains(sub) && o[sub].is_array())
                for (std::size_t k = 0; k < o[sub].size(); ++k) check(o[sub][k], path + "." + sub + "[" + std::to_string(k) + "]");
        }
    };
    // A perspective camera's aspectRatio and zfar, where given: tinygltf
    // reads an absent one as 0, so only here can a 0 in the file be told
    // from none. The spec asks aspectRatio > 0 and zfar > znear.
    if (const auto cameras = g.json.find("cameras"); cameras != g.json.end() && cameras->is_array())
        for (std::size_t c = 0; c < cameras->size(); ++c) {
            const Json& cam = (*cameras)[c];
            if (!cam.is_object() || !cam.contains("perspective") || !cam["perspective"].is_object()) continue;
            const Json& p = cam["perspective"];
            const std::string path = "cameras[" + std::to_string(c) + "].perspective";
            if (const auto a = p.find("aspectRatio"); a != p.end() && !(a->is_number() && a->get<double>() > 0))
                g.fail_at(path + ".aspectRatio", "must be a positive number, got " + a->dump());
            const auto zfar = p.find("zfar"), znear = p.find("znear");
            if (zfar != p.end() && znear != p.end() && znear->is_number() &&
                !(zfar->is_number() && zfar->get<double>() > znear->get<double>()))
                g.fail_at(path + ".zfar", "must be greater than znear (" + znear->dump() + "), got " + zfar->dump());
        }
    // Images in buffer views are read (embedded textures): their views must
    // lie within their buffers.
    if (const auto images = g.json.find("images"); images != g.json.end() && images->is_array())
        for (std::size_t i = 0; i < images->size(); ++i) {
            const Json& im = (*images)[i];
            const std::string path = "images[" + std::to_string(i) + "]";
            if (!im.is_object() || !im.contains("bufferView")) continue;
            if (!im["bufferView"].is_number_unsigned()) g.fail_at(path + ".bufferView", "must be a buffer view index");
            check_span(g, im["bufferView"].get<std::uint64_t>(), 0, 0, 1, 0, path + ".bufferView");
        }
    check_users("skins", nullptr, {"inverseBindMatrices"});
    check_users("animations", "samplers", {"input", "output"});
    const auto meshes = g.json.find("meshes");
    if (meshes == g.json.end()) return;
    if (!meshes->is_array()) g.fail_at("meshes", "must be an array");
    for (std::size_t m = 0; m < meshes->size(); ++m) {
        const Json& mesh = (*meshes)[m];
        const std::string mpath = "meshes[" + std::to_string(m) + "]";
        if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
            g.fail_at(mpath, "needs an array of primitives");
        const Json& prims = mesh["primitives"];
        for (std::size_t p = 0; p < prims.size(); ++p) {
            const Json& prim = prims[p];
            const std::string ppath = mpath + ".primitives[" + std::to_string(p) + "]";
            if (!prim.is_object() || !prim.contains("attributes") || !prim["attributes"].is_object())
                g.fail_at(ppath, "needs an attributes object");
            for (const auto& [name, value] : prim["attributes"].items())
                if (value.is_number_unsigned())
                    check_accessor(g, value.get<std::uint64_t>(), ppath + ".attributes." + name, nullptr);
            if (const auto targets = prim.find("targets"); targets != prim.end() && targets->is_array())
                for (std::size_t t = 0; t < targets->size(); ++t)
                    if ((*targets)[t].is_object())
                        for (const auto& [name, value] : (*targets)[t].items())
                            if (value.is_number_unsigned())
                                check_accessor(g, value.get<std::uint64_t>(),
                                               ppath + ".targets[" + std::to_string(t) + "]." + name, nullptr);
            check_draco(g, prim, ppath);
            const auto ind = prim.find("indices");
            if (ind == prim.end()) continue;
            if (!ind->is_number_unsigned()) g.fail_at(ppath + ".indices", "must be an accessor index");
            std::uint64_t vertices = 0;  // without POSITION no index is in range
            if (const Json& attr = prim["attributes"]; attr.contains("POSITION")) {
                const Json& pos = attr["POSITION"];
                if (!pos.is_number_unsigned()) g.fail_at(ppath + ".attributes.POSITION", "must be an accessor index");
                const Json& acc = element(g.json, "accessors", pos.get<std::uint64_t>(), ppath, g.fail);
                vertices = uint_member(acc, "count", 0, ppath, g.fail);
            }
            check_accessor(g, ind->get<std::uint64_t>(), ppath + ".indices", &vertices);
        }
    }
}

}  // namespace glanz
