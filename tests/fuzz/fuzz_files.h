#pragma once
// What the file-reading fuzz targets share: a broken property aborts (the
// fuzzer's crash), each input is written to a file in a directory of the
// process's own, for the reader under test to open, and a mesh that glanz's
// own readers return is checked.
#include "core/error.h"
#include "scene/mesh_import.h"
#include "scene/scene.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace glanz_fuzz {

[[noreturn]] inline void fail(const char* what) {
    std::fprintf(stderr, "%s\n", what);
    std::abort();
}

// <temp>/glanz_<target>_<pid>, made once per process.
inline std::filesystem::path own_dir(const std::string& target) {
    const auto d = std::filesystem::temp_directory_path() / ("glanz_" + target + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

inline void write_input(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

// The input written to `file` and read by one of glanz's own readers,
// read(file, where): its meshes, or nullopt where the reader leaves the file
// to Assimp or rejects it with an InputError (the expected outcomes).
template <class Read>
std::optional<glanz::ImportedFile> read_own(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size,
                                            Read&& read) {
    write_input(file, data, size);
    try {
        return read(file, "fuzz.json: objects[0].file");
    } catch (const glanz::InputError&) {
        return std::nullopt;
    }
}

// A mesh from glanz's PLY or OBJ reader: triangles, each indexing existing
// vertices with finite positions; normals and texture coordinates none or
// one per position; every vertex used, and no two with the same bits
// (welded).
inline void check_read_mesh(const glanz::Mesh& m) {
    if (m.triangles.empty()) fail("a mesh without triangles");
    if (!m.normals.empty() && m.normals.size() != m.positions.size()) fail("normals and positions differ in count");
    if (!m.uvs.empty() && m.uvs.size() != m.positions.size()) fail("texture coordinates and positions differ in count");
    std::vector<bool> used(m.positions.size(), false);
    for (const glanz::uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
            if (t[k] >= m.positions.size()) fail("index out of range");
            if (!glanz::is_finite(m.positions[t[k]])) fail("non-finite position");
            used[t[k]] = true;
        }
    for (bool u : used)
        if (!u) fail("an unused vertex");
    std::set<std::string> distinct;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        std::string key(reinterpret_cast<const char*>(&m.positions[i]), sizeof(glanz::vec3));
        if (!m.normals.empty()) key.append(reinterpret_cast<const char*>(&m.normals[i]), sizeof(glanz::vec3));
        if (!m.uvs.empty()) key.append(reinterpret_cast<const char*>(&m.uvs[i]), sizeof(glanz::vec2));
        if (!distinct.insert(key).second) fail("two vertices with the same bits: not welded");
    }
}

}  // namespace glanz_fuzz
