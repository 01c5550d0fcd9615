#include "scene/obj_reader.h"

#include "core/error.h"
#include "scene/mesh_weld.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

namespace glanz {

namespace {

// The number at the start of w, as obj_number reads it; `used` the characters it takes.
std::optional<float> number_prefix(std::string_view w, std::size_t& used) {
    // The powers Assimp multiplies its fraction digits by, as double literals.
    static constexpr double tenth_powers[16] = {1e0,  1e-1, 1e-2,  1e-3,  1e-4,  1e-5,  1e-6,  1e-7,
                                                1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14, 1e-15};
    std::size_t i = 0;
    auto digit = [&](std::size_t k) { return k < w.size() && w[k] >= '0' && w[k] <= '9'; };
    // Assimp takes a comma for the decimal point too.
    auto point = [&](std::size_t k) { return k < w.size() && (w[k] == '.' || w[k] == ','); };
    const bool negative = !w.empty() && w[0] == '-';
    if (!w.empty() && (w[0] == '-' || w[0] == '+')) ++i;
    if (!digit(i) && !(point(i) && digit(i + 1))) return std::nullopt;  // also nan, inf
    // Up to 19 digits fit an unsigned 64-bit integer; Assimp reads 0 past that.
    auto integer = [&](std::uint64_t& v) {
        v = 0;
        for (int n = 0; digit(i); ++i, ++n) {
            if (n == 19) return false;
            v = v * 10 + std::uint64_t(w[i] - '0');
        }
        return true;
    };
    float f = 0;
    std::uint64_t v = 0;
    if (!point(i)) {
        if (!integer(v)) return std::nullopt;
        f = float(v);
    }
    if (point(i) && digit(i + 1)) {
        ++i;
        v = 0;
        unsigned n = 0;
        for (; digit(i) && n < 15; ++i, ++n) v = v * 10 + std::uint64_t(w[i] - '0');
        while (digit(i)) ++i;  // digits past the 15th are dropped
        f += float(double(v) * tenth_powers[n]);
    } else if (i < w.size() && w[i] == '.') {
        ++i;  // "1." is 1
    }
    if (i < w.size() && (w[i] == 'e' || w[i] == 'E')) {
        ++i;
        const bool down = i < w.size() && w[i] == '-';
        if (i < w.size() && (w[i] == '-' || w[i] == '+')) ++i;
        if (!integer(v)) return std::nullopt;
        float e = float(v);
        if (down) e = -e;
        f *= std::pow(10.0f, e);
    }
    if (negative) f = -f;
    used = i;
    return f;  // Inf past the float range
}

}  // namespace

std::optional<float> obj_number(std::string_view w) {
    std::size_t used = 0;
    const std::optional<float> f = number_prefix(w, used);
    if (!f || used != w.size() || !std::isfinite(*f)) return std::nullopt;
    return f;
}

namespace {

// Thrown inside the reader for a file that goes to Assimp.
struct LeaveToAssimp {};

constexpr std::size_t max_line = 64 * 1024;
constexpr unsigned none = ~0u;

// A text file line by line through a window of 1 MiB: the whole file is never held.
class Lines {
public:
    explicit Lines(const std::filesystem::path& file) : f_(std::fopen(file.c_str(), "rb")), buf_(1 << 20) {}
    ~Lines() {
        if (f_) std::fclose(f_);
    }
    Lines(const Lines&) = delete;
    Lines& operator=(const Lines&) = delete;
    bool is_open() const { return f_ != nullptr; }
    // The next line without its end of line; false at the end of the file.
    // `too_long` is set for a line longer than max_line.
    bool next(std::string_view& line, bool& too_long) {
        too_long = false;
        for (;;) {
            const char* start = buf_.data() + pos_;
            if (const void* nl = std::memchr(start, '\n', end_ - pos_)) {
                const std::size_t n = std::size_t(static_cast<const char*>(nl) - start);
                line = std::string_view(start, n);
                pos_ += n + 1;
                ++number_;
                too_long = n > max_line;
                return true;
            }
            if (eof_) {
                if (pos_ == end_) return false;
                line = std::string_view(start, end_ - pos_);
                pos_ = end_;
                ++number_;
                too_long = line.size() > max_line;
                return true;
            }
            if (end_ - pos_ > max_line) {
                ++number_;
                too_long = true;
                return true;
            }
            std::memmove(buf_.data(), start, end_ - pos_);
            end_ -= pos_;
            pos_ = 0;
            const std::size_t got = std::fread(buf_.data() + end_, 1, buf_.size() - end_, f_);
            if (got == 0) eof_ = true;
            end_ += got;
        }
    }
    std::size_t number() const { return number_; }  // of the line last returned, from 1

private:
    std::FILE* f_;
    std::vector<char> buf_;
    std::size_t pos_ = 0, end_ = 0, number_ = 0;
    bool eof_ = false;
};

// The words of a line, split at spaces and tabs.
std::size_t split(std::string_view line, std::vector<std::string_view>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out.size();
}

// The first 40 characters of a word, in quotes, for a message.
std::string excerpt(std::string_view word) {
    std::string q(1, '"');
    q.append(word.substr(0, 40));
    q += '"';
    return q;
}

struct MtlMaterial {
    explicit MtlMaterial(std::string n) : name(std::move(n)) {}
    std::string name;
    // Assimp's defaults for a material that states nothing.
    std::array<float, 3> kd{0.6f, 0.6f, 0.6f}, ka{0, 0, 0}, ks{0, 0, 0};
    float ns = 0;
    bool has_ka = false;
    std::string map_kd;
};

// A mesh as Assimp's OBJ parser makes them: a new one for each object,
// group and change of material.
struct ObjMesh {
    unsigned material = none;  // none: Assimp's default material, slot 0
    std::vector<uvec3> triangles;  // corners: numbers into Reader::corners
    // Whether a face has normals, texture coordinates: then the mesh has
    // them, zero at the corners of the faces that have none, as in Assimp.
    bool normals = false, uvs = false;
};

struct Reader {
    Reader(const std::filesystem::path& f, const std::string& w) : file(f), where(w) {}
    const std::filesystem::path& file;
    const std::string& where;
    std::size_t line = 0;

    std::vector<vec3> positions, normals;
    std::vector<vec2> uvs;
    // Each distinct (v, vt, vn) corner once, found through an open table.
    std::vector<std::array<unsigned, 3>> corners;
    std::vector<unsigned> table = std::vector<unsigned>(1024, none);
    // The largest index a face uses and its line: a face may use vertices
    // defined after it, so the ranges are checked at the end.
    std::array<std::int64_t, 3> max_index{-1, -1, -1};
    std::array<std::size_t, 3> max_line_of{0, 0, 0};
    bool vt_read_as_normal = false;  // a v/vt before any vt, after a vn
    std::size_t points_and_lines = 0;

    std::vector<MtlMaterial> materials{MtlMaterial{"DefaultMaterial"}};
    std::map<std::string, unsigned> material_by_name{{"DefaultMaterial", 0}};
    unsigned current_material = none;
    struct Object {
        std::string name;
        std::vector<std::size_t> meshes;
    };
    std::vector<Object> objects;
    std::vector<ObjMesh> meshes;
    std::size_t current_object = none, current_mesh = none;
    std::string active_group;

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(where + ": OBJ file " + file.string() + ", line " + std::to_string(line) + ": " + what);
    }

    float number(std::string_view w) const { return checked_number(w, [&](const std::string& what) { fail(what); }); }

    // A number. A number followed by more characters ("3.1+e2") is read by
    // Assimp as far as it goes; NaN, Inf and numbers past the float range
    // are read by Assimp as such, and glanz drops the triangles they touch
    // (docs/robustness.md): such files stay with Assimp.
    template <class Fail>
    static float checked_number(std::string_view w, const Fail& fail) {
        std::size_t used = 0;
        const std::string_view unsigned_word = w.substr(!w.empty() && (w[0] == '-' || w[0] == '+'));
        if (!unsigned_word.empty() && std::strchr("nNiI", unsigned_word[0])) throw LeaveToAssimp{};
        const std::optional<float> f = number_prefix(w, used);
        if (f && (used != w.size() || !std::isfinite(*f))) throw LeaveToAssimp{};
        if (!f) fail("\"" + std::string(w.substr(0, 40)) + "\" is not a finite number");
        return *f;
    }

    // Assimp's bookkeeping of objects, meshes and materials, step by step,
    // so that its faces land in the same meshes.
    void create_mesh() {
        current_mesh = meshes.size();
        meshes.emplace_back();
        if (current_object != none) objects[current_object].meshes.push_back(current_mesh);
    }
    void create_object(std::string_view name) {
        current_object = objects.size();
        objects.push_back({std::string(name), {}});
        create_mesh();
        if (current_material != none) meshes[current_mesh].material = current_material;
    }
    void use_material(const std::string& name) {
        if (current_material != none && materials[current_material].name == name) return;
        auto it = material_by_name.find(name);
        if (it == material_by_name.end()) {
            // Assimp keeps a material the MTL files do not define, with its defaults.
            it = material_by_name.emplace(name, unsigned(materials.size())).first;
            materials.push_back(MtlMaterial{name});
        }
        current_material = it->second;
        const bool new_mesh = current_mesh == none || (meshes[current_mesh].material != none &&
                                                        meshes[current_mesh].material != current_material &&
                                                        !meshes[current_mesh].triangles.empty());
        if (new_mesh) create_mesh();
        meshes[current_mesh].material = current_material;
    }

    void read_mtl(std::string_view name) {
        const std::filesystem::path path = file.parent_path() / std::string(name);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec) || std::filesystem::file_size(path, ec) > (16u << 20))
            throw LeaveToAssimp{};
        Lines in(path);
        if (!in.is_open()) throw LeaveToAssimp{};
        std::string_view text;
        bool too_long = false;
        std::vector<std::string_view> w;
        MtlMaterial* m = nullptr;
        auto mtl_fail = [&](const std::string& what) {
            throw InputError(where + ": MTL file " + path.string() + ", line " + std::to_string(in.number()) + ": " + what);
        };
        auto color = [&](std::array<float, 3>& c) {
            if (w.size() != 4) throw LeaveToAssimp{};
            for (int k = 0; k < 3; ++k) c[k] = checked_number(w[k + 1], mtl_fail);
        };
        while (in.next(text, too_long)) {
            if (too_long) mtl_fail("the line is longer than " + std::to_string(max_line) + " bytes");
            if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
            for (const char c : text)
                if ((unsigned char)c < 0x20 && c != '\t') mtl_fail("a control character (is it a text file?)");
            if (split(text, w) == 0 || w[0][0] == '#') continue;
            const std::string_view key = w[0];
            if (key == "newmtl") {
                if (w.size() != 2 || material_by_name.count(std::string(w[1]))) throw LeaveToAssimp{};
                material_by_name.emplace(std::string(w[1]), unsigned(materials.size()));
                current_material = unsigned(materials.size());
                // Assimp gives each new material to the mesh being built.
                if (current_mesh != none) meshes[current_mesh].material = current_material;
                materials.push_back(MtlMaterial{std::string(w[1])});
                m = &materials.back();
                continue;
            }
            if (!m) throw LeaveToAssimp{};
            std::array<float, 3> unused{};
            if (key == "Kd") color(m->kd);
            else if (key == "Ka") color(m->ka), m->has_ka = true;
            else if (key == "Ks") color(m->ks);
            else if (key == "Ke" || key == "Tf") color(unused);
            else if (key == "Ns" || key == "Ni" || key == "d" || key == "Tr" || key == "illum" || key == "Km") {
                if (w.size() != 2) throw LeaveToAssimp{};
                const float f = checked_number(w[1], mtl_fail);
                if (key == "Ns") m->ns = f;
            } else if (key == "map_Kd") {
                // Options (-s, -o, ...) and names with spaces stay with Assimp.
                if (w.size() != 2 || w[1][0] == '-' || w[1][0] == '*') throw LeaveToAssimp{};
                m->map_kd = std::string(w[1]);
            } else {
                throw LeaveToAssimp{};  // other maps: Assimp names them in the texture warning
            }
        }
    }

    // The corner number of (v, vt, vn), each an index or none.
    unsigned corner(unsigned v, unsigned vt, unsigned vn) {
        auto hash = [](unsigned a, unsigned b, unsigned c) {
            std::uint64_t h = (std::uint64_t(a) * 0x9e3779b97f4a7c15ull) ^ (std::uint64_t(b) * 0xc2b2ae3d27d4eb4full) ^
                              (std::uint64_t(c) * 0x165667b19e3779f9ull);
            return h ^ (h >> 31);
        };
        if (2 * (corners.size() + 1) > table.size()) {
            std::vector<unsigned> bigger(2 * table.size(), none);
            for (unsigned i = 0; i < corners.size(); ++i) {
                const auto& c = corners[i];
                std::size_t s = hash(c[0], c[1], c[2]) & (bigger.size() - 1);
                while (bigger[s] != none) s = (s + 1) & (bigger.size() - 1);
                bigger[s] = i;
            }
            table = std::move(bigger);
        }
        for (std::size_t s = hash(v, vt, vn) & (table.size() - 1);; s = (s + 1) & (table.size() - 1)) {
            if (table[s] == none) {
                table[s] = unsigned(corners.size());
                corners.push_back({v, vt, vn});
                return table[s];
            }
            const auto& c = corners[table[s]];
            if (c[0] == v && c[1] == vt && c[2] == vn) return table[s];
        }
    }

    // One index of a corner: 1-based, or negative counting back from the
    // `count` defined so far, as Assimp resolves them.
    unsigned index(std::string_view s, int kind, std::size_t count) {
        static const char* const names[] = {"vertex", "texture coordinate", "normal"};
        const bool negative = !s.empty() && s[0] == '-';
        const std::string_view digits = negative ? s.substr(1) : s;
        if (digits.empty() || digits.size() > 10 ||
            !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
            fail(excerpt(s) + " is not a " + names[kind] + " index");
        // Assimp reads "07" as two indices; such files stay with it.
        if (digits.size() > 1 && digits[0] == '0') throw LeaveToAssimp{};
        std::int64_t i = 0;
        for (char c : digits) i = i * 10 + (c - '0');
        // Assimp's words for it, which the messages of broken files have had.
        if (i == 0) fail(std::string(names[kind]) + " index 0: OBJ: Invalid face index. (OBJ counts from 1)");
        const std::int64_t resolved = negative ? std::int64_t(count) - i : i - 1;
        if (resolved < 0)
            fail(std::string(names[kind]) + " index -" + std::to_string(i) + " reaches before the first of the " +
                 std::to_string(count) + " defined so far");
        if (resolved >= std::int64_t(none)) fail(std::string(names[kind]) + " index " + std::string(s) + " is too large");
        if (resolved > max_index[kind]) max_index[kind] = resolved, max_line_of[kind] = line;
        return unsigned(resolved);
    }

    void face(const std::vector<std::string_view>& w) {
        if (w.size() < 2) throw LeaveToAssimp{};  // Assimp ignores an empty face
        // A face of one or two corners is a point or a line: its indices are
        // checked, and it is ignored and counted as those of other files are
        // (Assimp's validation refuses it, having typed it a triangle).
        const bool polygon = w.size() >= 4;
        if (!polygon) ++points_and_lines;
        if (current_object == none) create_object("defaultobject");
        if (current_mesh == none) create_mesh();
        ObjMesh& mesh = meshes[current_mesh];
        unsigned first = 0, prev = 0;
        bool face_n = false, face_uv = false;
        for (std::size_t k = 1; k < w.size(); ++k) {
            const std::string_view c = w[k];
            const std::size_t s1 = c.find('/');
            const std::size_t s2 = s1 == std::string_view::npos ? s1 : c.find('/', s1 + 1);
            if (s2 != std::string_view::npos && c.find('/', s2 + 1) != std::string_view::npos)
                fail(excerpt(c) + " has more than three indices");
            const unsigned v = index(c.substr(0, s1), 0, positions.size());
            unsigned vt = none, vn = none;
            if (s1 != std::string_view::npos) {
                const std::string_view t = c.substr(s1 + 1, s2 == std::string_view::npos ? s2 : s2 - s1 - 1);
                // Assimp reads v/vt as v//vn in a file that has normals but
                // no texture coordinates yet: a file that defines them later
                // stays with it. One that defines none has its indices out of
                // range (Assimp would skip them without a word).
                if (!t.empty()) {
                    if (uvs.empty() && !normals.empty()) vt_read_as_normal = true;
                    vt = index(t, 1, uvs.size());
                } else if (s2 == std::string_view::npos) {
                    fail(excerpt(c) + " ends in a slash");
                }
                if (s2 != std::string_view::npos) vn = index(c.substr(s2 + 1), 2, normals.size());
            }
            // Assimp gives the normals of a face that has fewer than its
            // corners to its first corners: such files stay with it.
            const bool has_n = vn != none, has_uv = vt != none;
            if (k == 1) face_n = has_n, face_uv = has_uv;
            if (face_n != has_n || face_uv != has_uv) throw LeaveToAssimp{};
            if (!polygon) continue;
            mesh.normals = mesh.normals || has_n;
            mesh.uvs = mesh.uvs || has_uv;
            const unsigned id = corner(v, vt, vn);
            // A polygon becomes a fan around its first vertex, as on the Assimp path.
            if (k == 1) first = id;
            else if (k >= 3) mesh.triangles.push_back({first, prev, id});
            prev = id;
        }
    }

    void statement(std::string_view text, bool hash, std::vector<std::string_view>& w) {
        if (split(text, w) == 0 || w[0][0] == '#') return;
        if (text[0] == ' ' || text[0] == '\t') throw LeaveToAssimp{};  // Assimp skips indented lines
        const std::string_view key = w[0];
        // A comment after a statement, a continued line: Assimp's reading of them decides.
        if (hash || text.back() == '\\') throw LeaveToAssimp{};
        if (key == "v" || key == "vn") {
            if (key == "v" && (w.size() == 5 || w.size() == 7)) throw LeaveToAssimp{};  // w, vertex colours
            if (w.size() != 4) fail("expected 3 coordinates after " + std::string(key));
            (key == "v" ? positions : normals).push_back({number(w[1]), number(w[2]), number(w[3])});
        } else if (key == "vt") {
            if (w.size() == 2) throw LeaveToAssimp{};  // u alone
            if (w.size() != 3 && w.size() != 4) fail("expected 2 or 3 coordinates after vt");
            uvs.push_back({number(w[1]), number(w[2])});
            if (w.size() == 4) number(w[3]);
        } else if (key == "f") {
            face(w);
        } else if (key == "usemtl" || key == "mtllib" || key == "o" || key == "g") {
            if (w.size() != 2) throw LeaveToAssimp{};  // names with spaces
            if (key == "usemtl") use_material(std::string(w[1]));
            else if (key == "mtllib") read_mtl(w[1]);
            else if (key == "o") {
                current_object = none;
                for (std::size_t i = 0; i < objects.size() && current_object == none; ++i)
                    if (objects[i].name == w[1]) current_object = i;
                if (current_object == none) create_object(w[1]);
            } else if (w[1] != active_group) {
                create_object(w[1]);
                active_group = std::string(w[1]);
            }
        } else if (key != "s") {
            throw LeaveToAssimp{};  // points, lines, curves, surfaces
        }
    }

    void read() {
        Lines in(file);
        if (!in.is_open()) throw LeaveToAssimp{};
        std::string_view text;
        bool too_long = false;
        std::vector<std::string_view> w;
        while (in.next(text, too_long)) {
            line = in.number();
            if (too_long) fail("the line is longer than " + std::to_string(max_line) + " bytes");
            // Byte order marks and UTF-16: Assimp converts them.
            if (line == 1 && text.size() >= 2 &&
                ((unsigned char)text[0] == 0xef || (unsigned char)text[0] == 0xfe || (unsigned char)text[0] == 0xff))
                throw LeaveToAssimp{};
            if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
            bool hash = false;
            for (const char c : text) {
                hash = hash || c == '#';
                if ((unsigned char)c < 0x20 && c != '\t') {
                    if (c == '\r') throw LeaveToAssimp{};  // old Mac line ends
                    fail("a control character (is it a text file?)");
                }
            }
            statement(text, hash, w);
        }
        static const char* const what[] = {"vertex", "texture coordinate", "normal"};
        const std::size_t counts[] = {positions.size(), uvs.size(), normals.size()};
        for (int k = 0; k < 3; ++k)
            if (max_index[k] >= std::int64_t(counts[k])) {
                line = max_line_of[k];
                fail(std::string(what[k]) + " index " + std::to_string(max_index[k] + 1) + " is beyond the " +
                     std::to_string(counts[k]) + " the file defines");
            }
        if (vt_read_as_normal) throw LeaveToAssimp{};
    }

    ImportedFile result() {
        table = {};
        ImportedFile out;
        out.skipped_non_triangles = points_and_lines;
        const std::string prefix = file.filename().string() + ":";
        for (const MtlMaterial& mm : materials) {
            // As convert_material (mesh_import.cpp) converts Assimp's material.
            Material m;
            m.name = prefix + mm.name;
            m.diffuse = {mm.kd[0], mm.kd[1], mm.kd[2]};
            m.ambient = mm.has_ka ? Color(mm.ka[0], mm.ka[1], mm.ka[2]) : m.diffuse;
            m.specular = {mm.ks[0], mm.ks[1], mm.ks[2]};
            if (mm.ns >= 0) m.shininess = mm.ns;
            for (Color* col : {&m.ambient, &m.diffuse, &m.specular})
                if (min_channel(*col) < 0) *col = Color(0.f);
            if (!mm.map_kd.empty()) {
                std::string rel = mm.map_kd;
                std::replace(rel.begin(), rel.end(), '\\', '/');
                m.diffuse_texture = (file.parent_path() / rel).string();
            }
            out.materials.push_back(std::move(m));
            out.textures.emplace_back();
        }
        // Assimp's PreTransformVertices: one mesh for each material and
        // vertex layout, in that order; the faces in the order of the
        // objects and of their meshes.
        std::vector<ObjMesh*> order;
        for (const Object& o : objects)
            for (std::size_t mi : o.meshes)
                if (!meshes[mi].triangles.empty()) order.push_back(&meshes[mi]);
        std::vector<unsigned> local(corners.size(), none), used;
        for (unsigned slot = 0; slot < materials.size(); ++slot) {
            for (int layout = 0; layout < 4; ++layout) {  // Assimp's order: none, normals, uvs, both
                const bool with_n = layout & 1, with_uv = layout & 2;
                auto belongs = [&](const ObjMesh* om) {
                    return (om->material == none ? 0u : om->material) == slot && om->normals == with_n && om->uvs == with_uv;
                };
                std::size_t count = 0;
                for (const ObjMesh* om : order)
                    if (belongs(om)) count += om->triangles.size();
                if (count == 0) continue;
                ImportedMesh im;
                im.material_slot = int(slot);
                Mesh& m = im.mesh;
                m.triangles.reserve(count);
                const std::size_t most = std::min(corners.size(), 3 * count);
                m.positions.reserve(most);
                if (with_n) m.normals.reserve(most);
                if (with_uv) m.uvs.reserve(most);
                for (ObjMesh* om : order) {
                    if (!belongs(om)) continue;
                    for (uvec3 t : om->triangles) {
                        for (int k = 0; k < 3; ++k) {
                            unsigned& l = local[t[k]];
                            if (l == none) {
                                const auto& c = corners[t[k]];
                                l = unsigned(m.positions.size());
                                used.push_back(t[k]);
                                m.positions.push_back(positions[c[0]]);
                                if (with_n) m.normals.push_back(c[2] == none ? vec3(0.f) : normals[c[2]]);
                                if (with_uv) m.uvs.push_back(c[1] == none ? vec2(0.f) : uvs[c[1]]);
                            }
                            t[k] = l;
                        }
                        m.triangles.push_back(t);
                    }
                    om->triangles = {};  // each mesh goes into one output mesh
                }
                for (unsigned u : used) local[u] = none;
                used.clear();
                out.meshes.push_back(std::move(im));
            }
        }
        // What the file said is in the meshes now: free it before welding them.
        positions = {}, normals = {}, corners = {};
        uvs = {};
        local = {};
        for (ImportedMesh& im : out.meshes) weld_indexed(im.mesh);
        return out;
    }
};

}  // namespace

std::optional<ImportedFile> read_obj(const std::filesystem::path& file, const std::string& where) {
    Reader r{file, where};
    try {
        r.read();
        if (r.objects.empty()) return std::nullopt;  // no faces: Assimp's point clouds and messages
        ImportedFile out = r.result();
        if (out.meshes.empty() && out.skipped_non_triangles)
            throw InputError(where + ": mesh " + file.string() + " contains no usable triangles");  // as on the Assimp path
        if (out.meshes.empty()) return std::nullopt;
        return out;
    } catch (const LeaveToAssimp&) {
        return std::nullopt;
    }
}

}  // namespace glanz
