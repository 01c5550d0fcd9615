#include "scene/mesh_import.h"

#include "core/error.h"
#include "scene/gltf_check.h"

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

namespace glanz {

namespace {

Color to_color(const aiColor3D& c) { return {c.r, c.g, c.b}; }

// Assimp's OBJ reader reports Ka = 0 for a material that has no Ka line, so
// "absent" cannot be told from "black". Read the OBJ's MTL files for the
// names of the materials that do state Ka.
std::set<std::string> mtl_materials_with_ka(const std::filesystem::path& obj) {
    std::set<std::string> out;
    std::ifstream in(obj);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string word, lib;
        if (!(ls >> word) || word != "mtllib") continue;
        while (ls >> lib) {
            std::ifstream mtl(obj.parent_path() / lib);
            std::string ml, current;
            while (std::getline(mtl, ml)) {
                std::istringstream ms(ml);
                std::string key;
                if (!(ms >> key)) continue;
                if (key == "newmtl") ms >> current;
                else if (key == "Ka") out.insert(current);
            }
        }
    }
    return out;
}

Material convert_material(const aiMaterial& am, const std::string& prefix, const std::set<std::string>* stated_ka) {
    Material m;
    aiString name;
    const bool named = am.Get(AI_MATKEY_NAME, name) == AI_SUCCESS;
    m.name = prefix + (named ? name.C_Str() : "unnamed");
    aiColor3D c;
    if (am.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) m.diffuse = to_color(c);
    // Without Ka the scene format's default applies: ambient = diffuse.
    m.ambient = m.diffuse;
    const bool has_ka = !stated_ka || (named && stated_ka->count(name.C_Str()));
    if (has_ka && am.Get(AI_MATKEY_COLOR_AMBIENT, c) == AI_SUCCESS) m.ambient = to_color(c);
    if (am.Get(AI_MATKEY_COLOR_SPECULAR, c) == AI_SUCCESS) m.specular = to_color(c);
    float ns = 0;
    if (am.Get(AI_MATKEY_SHININESS, ns) == AI_SUCCESS && std::isfinite(ns) && ns >= 0) m.shininess = ns;
    // Negative, NaN or Inf colours from a file would poison the image.
    for (Color* col : {&m.ambient, &m.diffuse, &m.specular})
        if (!is_finite(*col) || min_channel(*col) < 0) *col = Color(0.f);
    return m;
}

// The texture maps of a material as Assimp reports them (an OBJ's map_Kd,
// a glTF's baseColorTexture), each path once, but the diffuse map that is
// applied (`applied`).
std::string texture_maps(const aiMaterial& am, bool applied) {
    std::string out;
    std::set<std::string> seen;
    for (int t = aiTextureType_DIFFUSE; t <= AI_TEXTURE_TYPE_MAX; ++t) {
        const auto type = aiTextureType(t);
        for (unsigned k = 0; k < am.GetTextureCount(type); ++k) {
            aiString path;
            if (am.GetTexture(type, k, &path) != AI_SUCCESS || !seen.insert(path.C_Str()).second) continue;
            if (applied && type == aiTextureType_DIFFUSE && k == 0) continue;
            out += (out.empty() ? "" : ", ") + std::string(aiTextureTypeToString(type)) + " " + path.C_Str();
        }
    }
    return out;
}

// Assimp's OFF and PLY readers trust the counts in the header: a 300-byte
// file that promises 3e9 vertices makes them allocate gigabytes, and a PLY
// header without end_header can keep the reader busy for minutes. Check the
// promises against the file's size first: a vertex or face takes at least one
// byte in binary PLY and two characters in text.
// The format is told by the content, as Assimp tells it: an OFF file named
// .gltf is still read by the OFF reader.
void check_counts_fit(const std::filesystem::path& file, const std::function<void(const std::string&)>& fail) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (ec) return;  // Assimp reports unreadable files itself
    std::ifstream in(file, std::ios::binary);
    std::string line, head(16, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    in.clear();
    in.seekg(0);
    // Assimp matches the magic words case-insensitively, so does this.
    std::transform(head.begin(), head.end(), head.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    const bool ply = head.rfind("ply", 0) == 0;
    const bool off = !ply && head.find("off") != std::string::npos;
    if (!ply && !off) return;
    long double promised = 0;
    if (ply) {
        bool ascii = false, ended = false;
        for (int n = 0; n < 10000 && std::getline(in, line); ++n) {
            std::istringstream ls(line);
            std::string word, name;
            ls >> word;
            if (word == "format") ascii = line.find("ascii") != std::string::npos;
            if (word == "element") {
                long double count = 0;
                if (ls >> name >> count) promised += count * (ascii ? 2 : 1);
            }
            if (word == "end_header") {
                ended = true;
                break;
            }
        }
        if (!ended) fail("PLY file " + file.string() + " has no end_header line");
    } else {
        // OFF: the keyword, then the vertex and face counts (on the same
        // line or the next), comments after '#'.
        std::vector<std::string> tokens;
        for (int n = 0; n < 100 && tokens.size() < 3 && std::getline(in, line); ++n) {
            if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
            std::istringstream ls(line);
            for (std::string t; tokens.size() < 3 && ls >> t;) tokens.push_back(t);
        }
        if (tokens.size() == 3) {
            const long double nv = std::strtold(tokens[1].c_str(), nullptr), nf = std::strtold(tokens[2].c_str(), nullptr);
            promised = 6 * nv + 8 * nf;  // "0 0 0\n" and "3 0 1 2\n"
        }
    }
    if (promised > (long double)size)
        fail("mesh " + file.string() + ": its header promises more vertices and faces than its " + std::to_string(size) +
             " bytes can hold");
}

// The lines of a text file, lowercased, for check_expansion.
std::vector<std::string> read_lines(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) {
        std::transform(line.begin(), line.end(), line.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
        lines.push_back(std::move(line));
    }
    return lines;
}

// Some of Assimp's readers make geometry from a parameter rather than from
// data: NFF's `tess t` gives every later sphere 20·4^t triangles (an
// 18-byte file with tess 10 made Assimp allocate 3.7 GB), AC3D's `subdiv n`
// subdivides an object n times (4^n times the faces), and counts in NFF
// (`p n`) and AC3D (`numvert`, `numsurf`, `refs`) size arrays before the
// lines they count are read. The parameters are bounded and each count must
// not exceed the lines left in the file, before Assimp reads it. Told by the
// extension, as Assimp picks these readers (AC3D also by its magic word).
void check_expansion(const std::filesystem::path& file, const std::string& ext,
                     const std::function<void(const std::string&)>& fail) {
    std::string head(4, '\0');
    std::ifstream(file, std::ios::binary).read(head.data(), 4);
    const bool nff = ext == ".nff" || ext == ".enff";
    const bool ac3d = ext == ".ac" || ext == ".acc" || ext == ".ac3d" || head == "AC3D";
    if (!nff && !ac3d) return;
    const std::vector<std::string> lines = read_lines(file);
    const std::string name = (nff ? "NFF file " : "AC3D file ") + file.string();
    auto at = [&](std::size_t i) { return name + ":" + std::to_string(i + 1) + ": "; };
    for (std::size_t i = 0; i < lines.size(); ++i) {
        std::istringstream ls(lines[i]);
        std::string word;
        long double n = 0;
        if (!(ls >> word)) continue;
        const std::size_t left = lines.size() - i - 1;
        // The NFF reader takes any line that starts with 'p' for a polygon,
        // its count after the 'p' ("pp": after both; "tpp": after the word).
        const std::string& l = lines[i];
        if (nff && (l[0] == 'p' || l.rfind("tpp", 0) == 0)) {
            std::istringstream cs(l.substr(l[0] == 't' ? 3 : l.size() > 1 && l[1] == 'p' ? 2 : 1));
            if (cs >> n && n > (long double)left)
                fail(at(i) + "the polygon has " + std::to_string((unsigned long long)n) + " vertices, but only " +
                     std::to_string(left) + " lines follow");
            continue;
        }
        if (!(ls >> n)) continue;
        if (nff && word == "tess" && n > max_nff_tess)
            fail(at(i) + "tess " + std::to_string((unsigned long long)std::min(n, 1e18L)) + " exceeds the limit of " +
                 std::to_string(max_nff_tess) + " (a sphere of tess t has 20·4^t triangles)");
        if (ac3d && word == "subdiv" && n > max_ac3d_subdiv)
            fail(at(i) + "subdiv " + std::to_string((unsigned long long)std::min(n, 1e18L)) + " exceeds the limit of " +
                 std::to_string(max_ac3d_subdiv) + " (each level of subdivision makes four times the faces)");
        if (ac3d && (word == "numvert" || word == "numsurf" || word == "refs") && n > (long double)left)
            fail(at(i) + word + " " + std::to_string((unsigned long long)std::min(n, 1e18L)) + " counts more than the " +
                 std::to_string(left) + " lines that follow");
    }
}

// Some of Assimp's readers replace or drop a vertex or face index that is
// out of range and say so only in their log: the OFF reader puts the last
// vertex in place of one past the end, and the DXF, LWO, MD2, ASE and
// IrrMesh readers drop or clamp theirs. Such a file is refused, as glanz's
// own OBJ, PLY and glTF readers refuse it. Errors about other indices
// (bones, materials, clips, UV channels) change nothing glanz renders.
thread_local std::vector<std::string>* index_errors = nullptr;

}  // namespace

bool is_assimp_index_error(std::string m) {
    std::transform(m.begin(), m.end(), m.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    auto has = [&](const char* w) { return m.find(w) != std::string::npos; };
    if (!has("index") || !(has("range") || has("invalid") || has("bounds") || has("outside"))) return false;
    return !(has("bone") || has("material") || has("clip") || has("channel") || has("surface"));
}

namespace {

struct IndexErrorStream : Assimp::LogStream {
    void write(const char* message) override {
        if (!index_errors || !is_assimp_index_error(message)) return;
        // "Error, T0: OFF: Vertex index is out of range\n": the reader's words.
        std::string m(message);
        if (const auto at = m.find(": "); m.rfind("Error", 0) == 0 && at != std::string::npos) m.erase(0, at + 2);
        while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
        index_errors->push_back(m);
    }
};

// Collects the index errors that Assimp logs on this thread while it lives.
class IndexErrors {
public:
    IndexErrors() {
        static std::once_flag once;
        std::call_once(once, [] {
            // No file and no console: only the stream below listens.
            if (Assimp::DefaultLogger::isNullLogger()) Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
            Assimp::DefaultLogger::get()->attachStream(new IndexErrorStream, Assimp::Logger::Err);
        });
        index_errors = &errors;
    }
    ~IndexErrors() { index_errors = nullptr; }
    IndexErrors(const IndexErrors&) = delete;
    IndexErrors& operator=(const IndexErrors&) = delete;
    std::vector<std::string> errors;
};

}  // namespace

ImportedFile import_with_assimp(const std::filesystem::path& file, const std::string& where) {
    auto fail = [&](const std::string& what) { throw InputError(where + ": " + what); };
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    check_counts_fit(file, fail);
    check_expansion(file, ext, fail);
    check_gltf(file, where);
    Assimp::Importer importer;
    // As few of Assimp's own steps as possible: Debian builds it with its
    // assertions on, and a malformed file that slips past its readers can
    // abort the process inside a post-processing step (its triangulation
    // does, on a broken PLY). So glanz triangulates and welds itself:
    // - no aiProcess_Triangulate: polygons are split into fans below;
    // - no aiProcess_JoinIdenticalVertices: its welding merges a finite
    //   vertex into a NaN one, which would drop valid triangles; glanz welds
    //   after dropping the non-finite triangles (weld_vertices);
    // - no normal generation: the scene chooses its normals.
    const unsigned flags = aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure;
    IndexErrors index_log;
    const aiScene* s = importer.ReadFile(file.string(), flags);
    // Assimp turns an exception into its error text: out of memory (the
    // helper's limit) is told apart, for the helper to report it as such.
    if (!s && std::string(importer.GetErrorString()) == std::bad_alloc().what()) throw std::bad_alloc();
    if (!s) fail("cannot import mesh " + file.string() + ": " + importer.GetErrorString());
    if (s->mFlags & AI_SCENE_FLAGS_INCOMPLETE) fail("mesh file is incomplete: " + file.string());
    if (!index_log.errors.empty())
        fail("mesh " + file.string() + ": Assimp: " + index_log.errors[0] +
             (index_log.errors.size() > 1 ? " (and " + std::to_string(index_log.errors.size() - 1) + " more)" : ""));

    ImportedFile out;
    const std::string prefix = file.filename().string() + ":";
    const std::set<std::string> obj_ka = ext == ".obj" ? mtl_materials_with_ka(file) : std::set<std::string>{};
    for (unsigned i = 0; i < s->mNumMaterials; ++i) {
        Material m = convert_material(*s->mMaterials[i], prefix, ext == ".obj" ? &obj_ka : nullptr);
        // The diffuse map, relative to the file's directory; an embedded
        // one ("*0") is not read and stays in the warning.
        aiString map;
        if (s->mMaterials[i]->GetTexture(aiTextureType_DIFFUSE, 0, &map) == AI_SUCCESS && map.length && map.C_Str()[0] != '*') {
            std::string rel = map.C_Str();
            std::replace(rel.begin(), rel.end(), '\\', '/');
            m.diffuse_texture = (file.parent_path() / rel).string();
        }
        out.textures.push_back(texture_maps(*s->mMaterials[i], !m.diffuse_texture.empty()));
        out.materials.push_back(std::move(m));
    }

    for (unsigned mi = 0; mi < s->mNumMeshes; ++mi) {
        const aiMesh& am = *s->mMeshes[mi];
        ImportedMesh im;
        im.material_slot = am.mMaterialIndex < out.materials.size() ? int(am.mMaterialIndex) : -1;
        Mesh& m = im.mesh;
        m.positions.reserve(am.mNumVertices);
        for (unsigned v = 0; v < am.mNumVertices; ++v)
            m.positions.push_back({am.mVertices[v].x, am.mVertices[v].y, am.mVertices[v].z});
        if (am.mNormals)
            for (unsigned v = 0; v < am.mNumVertices; ++v)
                m.normals.push_back({am.mNormals[v].x, am.mNormals[v].y, am.mNormals[v].z});
        // As Assimp gives them: OBJ's and OpenGL's, (0, 0) at the image's bottom left.
        if (am.mTextureCoords[0] && am.mNumUVComponents[0] >= 2)
            for (unsigned v = 0; v < am.mNumVertices; ++v)
                m.uvs.push_back({am.mTextureCoords[0][v].x, am.mTextureCoords[0][v].y});
        for (unsigned f = 0; f < am.mNumFaces; ++f) {
            const aiFace& face = am.mFaces[f];
            if (face.mNumIndices < 3 || !face.mIndices) {
                ++out.skipped_non_triangles;  // points and lines
                continue;
            }
            for (unsigned k = 0; k < face.mNumIndices; ++k)
                if (face.mIndices[k] >= am.mNumVertices)
                    fail("mesh " + file.string() + ": face " + std::to_string(f) + " of mesh " + std::to_string(mi) +
                         " uses vertex index " + std::to_string(face.mIndices[k]) + ", but the mesh has " +
                         std::to_string(am.mNumVertices) + " vertices");
            // A polygon becomes a fan around its first vertex (right for the
            // convex polygons files hold; a concave one would need ear clipping).
            for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
                const uvec3 t(face.mIndices[0], face.mIndices[k], face.mIndices[k + 1]);
                if (!(is_finite(m.positions[t.x]) && is_finite(m.positions[t.y]) && is_finite(m.positions[t.z]))) {
                    ++out.skipped_nonfinite;
                    continue;
                }
                m.triangles.push_back(t);
            }
        }
        weld_vertices(m);
        if (!m.triangles.empty()) out.meshes.push_back(std::move(im));
    }
    if (out.meshes.empty()) fail("mesh " + file.string() + " contains no usable triangles");
    return out;
}

}  // namespace glanz
