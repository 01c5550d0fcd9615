// Fuzz target: glanz's own PLY reader (scene/ply_reader.h), which runs in
// glanz's process, without the import helper's protection.
//
// Input: the file. It is either left to Assimp (nullopt), rejected with an
// InputError, or becomes one mesh whose every triangle indexes existing
// vertices with finite positions, whose normals and texture coordinates are
// none or one per position, and whose vertices are all distinct (welded).
#include "core/error.h"
#include "fuzz_files.h"
#include "scene/ply_reader.h"

#include <cstring>
#include <set>

using glanz_fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file = glanz_fuzz::own_dir("fuzz_ply") / "input.ply";
    glanz_fuzz::write_input(file, data, size);
    std::optional<glanz::ImportedFile> f;
    try {
        f = glanz::read_ply(file, "fuzz.json: objects[0].file");
    } catch (const glanz::InputError&) {
        return 0;
    }
    if (!f) return 0;
    if (f->meshes.size() != 1 || f->materials.size() != 1 || f->textures.size() != 1) fail("one mesh and one material");
    const glanz::Mesh& m = f->meshes[0].mesh;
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
    return 0;
}
