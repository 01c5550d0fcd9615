// Fuzz target: glanz's own OBJ reader (scene/obj_reader.h), which runs in
// glanz's process, without the import helper's protection.
//
// Input: the file. It is either left to Assimp (nullopt), rejected with an
// InputError, or becomes meshes with triangles, each of whose triangles
// indexes existing vertices with finite positions, whose normals and
// texture coordinates are none or one per position, whose vertices are all
// used and distinct (welded), and whose material slots name materials.
#include "core/error.h"
#include "fuzz_files.h"
#include "scene/obj_reader.h"

#include <set>

using glanz_fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file = glanz_fuzz::own_dir("fuzz_obj") / "input.obj";
    glanz_fuzz::write_input(file, data, size);
    std::optional<glanz::ImportedFile> f;
    try {
        f = glanz::read_obj(file, "fuzz.json: objects[0].file");
    } catch (const glanz::InputError&) {
        return 0;
    }
    if (!f) return 0;
    if (f->meshes.empty()) fail("no meshes, and no error");
    if (f->textures.size() != f->materials.size()) fail("texture notes and materials differ in count");
    for (const glanz::ImportedMesh& im : f->meshes) {
        if (im.material_slot < -1 || im.material_slot >= int(f->materials.size())) fail("material slot out of range");
        const glanz::Mesh& m = im.mesh;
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
    return 0;
}
