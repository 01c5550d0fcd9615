#include "scene/ply_reader.h"

#include "core/error.h"
#include "scene/mesh_weld.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

namespace glanz {

namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };
constexpr std::size_t type_size[] = {1, 1, 2, 2, 4, 4, 4, 8};
bool is_integer(Type t) { return t != Type::f32 && t != Type::f64; }

std::optional<Type> type_named(std::string_view s) {
    static const std::pair<std::string_view, Type> names[] = {
        {"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
        {"short", Type::i16},  {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
        {"int", Type::i32},    {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
        {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64}};
    for (const auto& [name, t] : names)
        if (s == name) return t;
    return std::nullopt;
}

struct Property {
    std::string name;
    Type type = Type::f32;  // of the values (a list's entries)
    bool list = false;
    Type count_type = Type::u8;
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> props;
};

enum class Format { ascii, little, big };

// The file through a window of at most 1 MiB: the whole file is never held.
// At least 4 KiB, more than the longest word or value read at once.
class Input {
public:
    Input(const std::filesystem::path& file, std::uintmax_t size)
        : f_(std::fopen(file.c_str(), "rb")), buf_(std::size_t(std::clamp<std::uintmax_t>(size + 1, 4096, 1 << 20))) {}
    ~Input() {
        if (f_) std::fclose(f_);
    }
    Input(const Input&) = delete;
    Input& operator=(const Input&) = delete;
    bool is_open() const { return f_ != nullptr; }
    // At least n bytes (n at most the window) at data(); false where the file ends first.
    bool fill(std::size_t n) {
        if (end_ - pos_ >= n) return true;
        std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
        end_ -= pos_;
        pos_ = 0;
        while (end_ < n && !eof_) {
            const std::size_t got = std::fread(buf_.data() + end_, 1, buf_.size() - end_, f_);
            if (got == 0) eof_ = true;
            end_ += got;
        }
        return end_ >= n;
    }
    const char* data() const { return buf_.data() + pos_; }
    void skip(std::size_t n) {
        pos_ += n;
        read_ += n;
    }
    // Skips n bytes however many; false where the file ends first.
    bool skip_bytes(std::uint64_t n) {
        while (n > 0) {
            const std::size_t k = std::size_t(std::min<std::uint64_t>(n, buf_.size()));
            if (!fill(k)) {
                skip(end_ - pos_);
                return false;
            }
            skip(k);
            n -= k;
        }
        return true;
    }
    std::uint64_t read() const { return read_; }  // bytes consumed so far

private:
    std::FILE* f_;
    std::vector<char> buf_;
    std::size_t pos_ = 0, end_ = 0;
    std::uint64_t read_ = 0;
    bool eof_ = false;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && is_space(line[i])) ++i;
        const std::size_t start = i;
        while (i < line.size() && !is_space(line[i])) ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out;
}

struct Reader {
    const std::filesystem::path& file;
    const std::string& where;
    Input in;
    std::uint64_t size = 0;
    Format format = Format::ascii;

    [[noreturn]] void fail(const std::string& what) const { throw InputError(where + ": PLY file " + file.string() + ": " + what); }

    // ---- header ----

    // One header line without its end of line; false at the end of the file.
    bool line(std::string& out) {
        constexpr std::size_t max_line = 4096;
        out.clear();
        for (;;) {
            if (!in.fill(1)) return !out.empty();
            const char c = *in.data();
            in.skip(1);
            if (c == '\n') break;
            if (out.size() == max_line) fail("a header line is longer than " + std::to_string(max_line) + " characters");
            out.push_back(c);
        }
        if (!out.empty() && out.back() == '\r') out.pop_back();
        return true;
    }

    // nullopt: a file for Assimp (see read_ply).
    std::optional<std::vector<Element>> header() {
        std::string text;
        line(text);  // "ply", checked by the caller
        std::vector<Element> elements;
        bool formatted = false;
        // As many lines as check_counts_fit reads for Assimp.
        for (int n = 2; n <= 10000; ++n) {
            if (!line(text)) break;
            const std::vector<std::string_view> w = words(text);
            const std::string at = "header line " + std::to_string(n) + ": ";
            if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
            if (w[0] == "end_header") {
                if (!formatted) fail(at + "end_header before the format line");
                return elements;
            }
            if (w[0] == "format") {
                if (w.size() != 3 || formatted) fail(at + "expected one line \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
                if (w[1] == "ascii") format = Format::ascii;
                else if (w[1] == "binary_little_endian") format = Format::little;
                else if (w[1] == "binary_big_endian") format = Format::big;
                else fail(at + "unknown format \"" + std::string(w[1]) + "\"");
                formatted = true;
            } else if (w[0] == "element") {
                std::uint64_t count = 0;
                if (w.size() != 3 || std::from_chars(w[2].data(), w[2].data() + w[2].size(), count).ec != std::errc() ||
                    std::from_chars(w[2].data(), w[2].data() + w[2].size(), count).ptr != w[2].data() + w[2].size())
                    fail(at + "expected \"element NAME COUNT\"");
                if (w[1] == "material" || w[1] == "tristrips") return std::nullopt;
                elements.push_back({std::string(w[1]), count, {}});
            } else if (w[0] == "property") {
                if (elements.empty()) fail(at + "a property before the first element");
                Property p;
                std::optional<Type> t, ct;
                if (w.size() == 5 && w[1] == "list") {
                    p.list = true;
                    ct = type_named(w[2]);
                    t = type_named(w[3]);
                    if (ct && !is_integer(*ct)) fail(at + "a list's count must be of an integer type");
                } else if (w.size() == 3) {
                    t = type_named(w[1]);
                    ct = Type::u8;
                }
                if (!t || !ct) fail(at + "expected \"property TYPE NAME\" or \"property list TYPE TYPE NAME\" with the types of PLY");
                p.type = *t;
                p.count_type = *ct;
                p.name = std::string(w.back());
                if (elements.back().name == "face" && p.name == "material_index") return std::nullopt;
                elements.back().props.push_back(std::move(p));
            }
            // Other lines are comments, as Assimp takes them (Blender wrote
            // "Created by Blender3D 247 ..." into the header of Wuson.ply).
        }
        // The same message as check_counts_fit's for Assimp.
        throw InputError(where + ": PLY file " + file.string() + " has no end_header line");
    }

    // ---- values ----

    // A binary scalar at p.
    template <class T>
    T raw(const char* p) const {
        T v;
        std::memcpy(&v, p, sizeof v);
        if (format == Format::big && sizeof(T) > 1) {
            using U = std::conditional_t<sizeof(T) == 2, std::uint16_t, std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
            U u;
            std::memcpy(&u, &v, sizeof u);
            if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
            else if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
            else u = __builtin_bswap64(u);
            std::memcpy(&v, &u, sizeof u);
        }
        return v;
    }
    double binary_value(const char* p, Type t) const {
        switch (t) {
            case Type::i8: return raw<std::int8_t>(p);
            case Type::u8: return raw<std::uint8_t>(p);
            case Type::i16: return raw<std::int16_t>(p);
            case Type::u16: return raw<std::uint16_t>(p);
            case Type::i32: return raw<std::int32_t>(p);
            case Type::u32: return raw<std::uint32_t>(p);
            case Type::f32: return raw<float>(p);
            case Type::f64: return raw<double>(p);
        }
        return 0;
    }

    // The next ASCII word; false at the end of the file.
    bool word(std::string_view& out) {
        constexpr std::size_t max_word = 256;
        for (;;) {
            if (!in.fill(1)) return false;
            if (!is_space(*in.data())) break;
            in.skip(1);
        }
        std::size_t n = 1;
        while (in.fill(n + 1) && !is_space(in.data()[n]))
            if (++n > max_word) fail("a value longer than " + std::to_string(max_word) + " characters");
        out = std::string_view(in.data(), n);
        in.skip(n);  // the window keeps the word until the next fill
        return true;
    }

    // Reads one value of type t (ASCII or binary); false at the end of the file.
    // Floats are read as floats where the file has floats, so that an ASCII
    // number is rounded once, to the nearest float.
    bool value(Type t, double& out, float* as_float = nullptr) {
        if (format != Format::ascii) {
            if (!in.fill(type_size[int(t)])) return false;
            out = binary_value(in.data(), t);
            if (as_float) *as_float = float(out);
            in.skip(type_size[int(t)]);
            return true;
        }
        std::string_view w;
        if (!word(w)) return false;
        if (w.size() > 1 && w[0] == '+') w.remove_prefix(1);
        const char* end = w.data() + w.size();
        std::from_chars_result r{};
        if (t == Type::f32) {
            float f = 0;
            r = std::from_chars(w.data(), end, f);
            out = f;
        } else if (t == Type::f64) {
            r = std::from_chars(w.data(), end, out);
        } else {
            long long i = 0;
            r = std::from_chars(w.data(), end, i);
            out = double(i);
        }
        if (r.ec != std::errc() || r.ptr != end) fail("\"" + std::string(w) + "\" is not a number of the property's type");
        if (as_float) *as_float = float(out);
        return true;
    }
};

}  // namespace

std::optional<ImportedFile> read_ply(const std::filesystem::path& file, const std::string& where) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (ec) return std::nullopt;  // Assimp names the error
    Reader r{file, where, Input(file, size), size};
    if (!r.in.is_open()) return std::nullopt;
    // Only the lowercase magic word on a line of its own: the spellings
    // Assimp also accepts stay with Assimp.
    if (!r.in.fill(4) || std::memcmp(r.in.data(), "ply", 3) != 0) return std::nullopt;
    if (r.in.data()[3] != '\n' && !(r.in.data()[3] == '\r' && r.in.fill(5) && r.in.data()[4] == '\n')) return std::nullopt;
    const std::optional<std::vector<Element>> elements = r.header();
    if (!elements) return std::nullopt;

    // Every element takes at least one byte a value in binary (one for an
    // element without properties) and two characters a value in ASCII: a
    // header that promises more than the file holds fails before anything
    // is allocated for it (10^12 vertices in a file of a few bytes).
    const std::uint64_t data_bytes = r.size > r.in.read() ? r.size - r.in.read() : 0;
    long double promised = 0;
    for (const Element& e : *elements) {
        std::size_t least = 0;
        for (const Property& p : e.props)
            least += r.format == Format::ascii ? 2 : type_size[int(p.list ? p.count_type : p.type)];
        promised += (long double)e.count * (long double)std::max<std::size_t>(least, 1);
    }
    if (promised > (long double)data_bytes)
        throw InputError(where + ": mesh " + file.string() + ": its header promises more vertices and faces than its " +
                         std::to_string(r.size) + " bytes can hold");

    const Element* vertex = nullptr;
    const Element* face = nullptr;
    for (const Element& e : *elements) {
        if (e.name == "vertex" && !vertex) vertex = &e;
        else if (e.name == "face" && !face) face = &e;
    }
    if (!vertex) r.fail("it has no element vertex");
    if (vertex->count > 0xffffffffull) r.fail("more than 2^32 - 1 vertices");
    // The vertex properties glanz reads, by their index in the element.
    auto find = [](const Element& e, std::initializer_list<const char*> names) {
        for (const char* name : names)
            for (std::size_t i = 0; i < e.props.size(); ++i)
                if (e.props[i].name == name) return int(i);
        return -1;
    };
    const int xyz[3] = {find(*vertex, {"x"}), find(*vertex, {"y"}), find(*vertex, {"z"})};
    const int nxyz[3] = {find(*vertex, {"nx"}), find(*vertex, {"ny"}), find(*vertex, {"nz"})};
    int uv[2] = {-1, -1};
    static const std::pair<const char*, const char*> uv_names[] = {
        {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
    for (const auto& [u, v] : uv_names)
        if (uv[0] < 0 && find(*vertex, {u}) >= 0 && find(*vertex, {v}) >= 0) uv[0] = find(*vertex, {u}), uv[1] = find(*vertex, {v});
    for (int k = 0; k < 3; ++k)
        if (xyz[k] < 0) r.fail(std::string("its element vertex has no property ") + "xyz"[k]);
    const bool has_normals = nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0;
    const bool has_uvs = uv[0] >= 0;
    for (int i : {xyz[0], xyz[1], xyz[2], has_normals ? nxyz[0] : -1, has_normals ? nxyz[1] : -1, has_normals ? nxyz[2] : -1, uv[0], uv[1]})
        if (i >= 0 && vertex->props[i].list) r.fail("the vertex property " + vertex->props[i].name + " is a list");
    int indices = -1;
    if (face) {
        indices = find(*face, {"vertex_indices", "vertex_index"});
        if (indices < 0) r.fail("its element face has no property vertex_indices");
        const Property& p = face->props[indices];
        if (!p.list || !is_integer(p.type)) r.fail("the face property " + p.name + " is not a list of integers");
    }

    ImportedFile out;
    ImportedMesh im;
    im.material_slot = 0;
    Mesh& m = im.mesh;
    const std::size_t nv = std::size_t(vertex->count);
    m.positions.resize(nv);
    if (has_normals) m.normals.resize(nv);
    if (has_uvs) m.uvs.resize(nv);
    if (face) m.triangles.reserve(std::size_t(face->count));
    // Where each property of the vertex goes: a float of positions, normals or uvs.
    std::vector<float*> slot(vertex->props.size(), nullptr);
    auto missing = [&](const Element& e, std::uint64_t i) {
        r.fail("the file ends in element " + e.name + " " + std::to_string(i) + " of " + std::to_string(e.count) +
               " (it is truncated)");
    };

    for (const Element& e : *elements) {
        const bool is_vertex = &e == vertex, is_face = &e == face;
        bool fixed = true;
        std::size_t record = 0;
        for (const Property& p : e.props) {
            fixed = fixed && !p.list;
            record += type_size[int(p.type)];
        }
        if (!is_vertex && !is_face && fixed && r.format != Format::ascii) {
            const std::uint64_t start = r.in.read();
            if (!r.in.skip_bytes(e.count * record)) missing(e, record ? (r.in.read() - start) / record : 0);
            continue;
        }
        for (std::uint64_t i = 0; i < e.count; ++i) {
            if (is_vertex) {
                for (int k = 0; k < 3; ++k) {
                    slot[xyz[k]] = &m.positions[i][k];
                    if (has_normals) slot[nxyz[k]] = &m.normals[i][k];
                }
                if (has_uvs) slot[uv[0]] = &m.uvs[i][0], slot[uv[1]] = &m.uvs[i][1];
            }
            for (std::size_t pi = 0; pi < e.props.size(); ++pi) {
                const Property& p = e.props[pi];
                double v = 0;
                if (!p.list) {
                    if (r.format != Format::ascii && !(is_vertex && slot[pi])) {
                        if (!r.in.skip_bytes(type_size[int(p.type)])) missing(e, i);
                    } else if (!r.value(p.type, v, is_vertex ? slot[pi] : nullptr)) {
                        missing(e, i);
                    }
                    continue;
                }
                double count = 0;
                if (!r.value(p.count_type, count)) missing(e, i);
                if (count < 0) r.fail("element " + e.name + " " + std::to_string(i) + " has a list of " + std::to_string((long long)count) + " entries");
                const auto n = std::uint64_t(count);
                if (!(is_face && int(pi) == indices)) {
                    if (r.format != Format::ascii) {
                        if (!r.in.skip_bytes(n * type_size[int(p.type)])) missing(e, i);
                    } else {
                        for (std::uint64_t k = 0; k < n; ++k)
                            if (!r.value(p.type, v)) missing(e, i);
                    }
                    continue;
                }
                if (n < 3) ++out.skipped_non_triangles;  // points and lines
                // A polygon becomes a fan around its first vertex, as on the Assimp path.
                unsigned first = 0, prev = 0;
                for (std::uint64_t k = 0; k < n; ++k) {
                    if (!r.value(p.type, v)) missing(e, i);
                    if (!(v >= 0 && v < double(nv)))
                        throw InputError(where + ": mesh " + file.string() + ": face " + std::to_string(i) +
                                         " uses vertex index " + std::to_string((long long)v) + ", but the file has " +
                                         std::to_string(nv) + " vertices");
                    const auto idx = unsigned(v);
                    if (k == 0) first = idx;
                    else if (k >= 2) m.triangles.push_back({first, prev, idx});
                    prev = idx;
                }
            }
        }
    }

    std::size_t kept = 0;
    for (const uvec3& t : m.triangles) {
        if (is_finite(m.positions[t.x]) && is_finite(m.positions[t.y]) && is_finite(m.positions[t.z])) m.triangles[kept++] = t;
        else ++out.skipped_nonfinite;
    }
    m.triangles.resize(kept);
    m.triangles.shrink_to_fit();
    if (m.triangles.empty()) throw InputError(where + ": mesh " + file.string() + " contains no usable triangles");
    weld_indexed(m);
    out.meshes.push_back(std::move(im));
    // The material Assimp's PLY reader gives a file without materials, as
    // convert_material (mesh_import.cpp) converts it.
    Material mat;
    mat.name = file.filename().string() + ":unnamed";
    mat.ambient = mat.diffuse = mat.specular = Color(1.f);
    out.materials.push_back(mat);
    out.textures.push_back("");
    return out;
}

}  // namespace glanz
