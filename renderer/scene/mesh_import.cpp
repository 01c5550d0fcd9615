#include "scene/mesh_import.h"

#include "core/error.h"
#include "scene/gltf_import.h"
#include "scene/isolated_import.h"
#include "scene/obj_reader.h"
#include "scene/ply_reader.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <tuple>
#include <unordered_map>

namespace glanz {

// What a file repeats per face (OBJ's v/vn pairs) becomes one vertex.
void weld_vertices(Mesh& m) {
    struct Key {
        vec3 p, n;
        vec2 uv;
        bool operator==(const Key& o) const {
            return std::memcmp(this, &o, sizeof(Key)) == 0;
        }
    };
    struct Hash {
        std::size_t operator()(const Key& k) const {
            std::uint32_t w[sizeof(Key) / 4];
            std::memcpy(w, &k, sizeof w);
            std::size_t h = 1469598103934665603ull;
            for (std::uint32_t x : w) h = (h ^ x) * 1099511628211ull;
            return h;
        }
    };
    static_assert(sizeof(Key) == 8 * sizeof(float), "no padding: keys compare and hash as bytes");
    const bool normals = m.normals.size() == m.positions.size();
    const bool uvs = m.uvs.size() == m.positions.size();
    std::unordered_map<Key, unsigned, Hash> index;
    std::vector<vec3> positions, out_normals;
    std::vector<vec2> out_uvs;
    std::vector<unsigned> remap(m.positions.size(), ~0u);
    for (uvec3& t : m.triangles) {
        for (int k = 0; k < 3; ++k) {
            unsigned& r = remap[t[k]];
            if (r == ~0u) {
                Key key{m.positions[t[k]], normals ? m.normals[t[k]] : vec3(0.f), uvs ? m.uvs[t[k]] : vec2(0.f)};
                const auto [it, fresh] = index.emplace(key, unsigned(positions.size()));
                if (fresh) {
                    positions.push_back(key.p);
                    if (normals) out_normals.push_back(key.n);
                    if (uvs) out_uvs.push_back(key.uv);
                }
                r = it->second;
            }
            t[k] = r;
        }
    }
    m.positions = std::move(positions);
    m.normals = std::move(out_normals);
    m.uvs = std::move(out_uvs);
}

namespace {

std::atomic<std::size_t> imports_started{0};

}  // namespace

std::size_t mesh_imports_started() { return imports_started.load(); }

// 10 s and 2 s per MiB: Assimp read OBJ, binary PLY and STL files of 13 to
// 36 MB at 3.4 to 8 MiB/s on a loaded machine, so a file gets about seven
// times what it needs; the peak sizes were 5.7 to 7 times the file, so the
// memory limit leaves nine times that above 1 GiB.
double import_time_limit(std::uintmax_t bytes) { return 10 + 2 * double(bytes) / double(1 << 20); }

std::uintmax_t import_memory_limit(std::uintmax_t bytes) { return (std::uintmax_t(1) << 30) + 64 * bytes; }

ImportedFile import_mesh_file(const std::filesystem::path& file, const std::string& where,
                              const MeshImportParams& params, MeshReader reader) {
    // The cheap checks stay in this process: no helper for a missing file.
    auto fail = [&](const std::string& what) { throw InputError(where + ": " + what); };
    const std::string kind = reader == MeshReader::gltf ? "glTF file" : "mesh file";
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec)) fail("the " + kind + " is a directory: " + file.string());
    if (!std::filesystem::is_regular_file(file, ec)) fail(kind + " not found: " + file.string());
    if (!std::ifstream(file).good()) fail(kind + " not readable: " + file.string());
    ++imports_started;
    // glanz's own PLY reader is bounded code that checks what it reads: it
    // runs here, without the helper (scene/ply_reader.h).
    if (reader == MeshReader::assimp)
        if (std::optional<ImportedFile> f = read_ply(file, where)) return std::move(*f);
    // So is the OBJ reader, for the files it reads as Assimp does; Assimp
    // picks its OBJ reader by the extension, in any case.
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    if (reader == MeshReader::assimp && ext == ".obj")
        if (std::optional<ImportedFile> f = read_obj(file, where)) return std::move(*f);
    // `why`: why the helper did not run, for a program that links no Assimp.
    auto in_process = [&](const char* why) {
        if (reader == MeshReader::gltf) return import_gltf_in_process(file, where);
        if (!import_with_assimp)
            fail("cannot import mesh " + file.string() + ": glanz reads this format only in its import helper glanz-import, " + why);
        return import_with_assimp(file, where);
    };
    if (!params.isolated) return in_process("and this import is not isolated");
    const double timeout = params.timeout > 0 ? params.timeout : import_time_limit(std::filesystem::file_size(file, ec));
    const std::string helper = import_helper_path();
    if (!helper.empty())
        if (std::optional<ImportedFile> f =
                run_isolated(reader == MeshReader::gltf ? std::vector<std::string>{helper, file.string(), where, "gltf"}
                                                        : std::vector<std::string>{helper, file.string(), where},
                             where, file.string(), timeout))
            return std::move(*f);
    // No helper to run (a glanz binary copied without it) or no process to
    // run it in: the import goes ahead here, without the safety net, where
    // the program has the importer.
    const bool here = reader == MeshReader::gltf || import_with_assimp;
    static std::once_flag warned;
    if (helper.empty() && here)
        std::call_once(warned, [] { std::fprintf(stderr, "glanz: warning: glanz-import not found; meshes are imported in-process\n"); });
    return in_process(helper.empty() ? "which is not beside the program (nor in its build tree)" : "which could not be started");
}

}  // namespace glanz

namespace glanz {

const ImportedFile& MeshImportCache::get(const std::filesystem::path& file, const std::string& where, MeshReader reader) {
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::canonical(file, ec);
    // A path that does not resolve fails in the import, which names the error.
    const auto key = std::make_tuple(ec ? file.string() : canonical.string(), params_.isolated, params_.timeout, reader);
    if (const auto it = files_.find(key); it != files_.end()) return it->second;
    return files_.emplace(key, import_mesh_file(file, where, params_, reader)).first->second;
}

}  // namespace glanz
