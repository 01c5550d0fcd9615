// Fuzz target: glanz's own OBJ reader (scene/obj_reader.h), which runs in
// glanz's process, without the import helper's protection.
//
// Input: the file. It is either left to Assimp (nullopt), rejected with an
// InputError, or becomes meshes with triangles, each of whose triangles
// indexes existing vertices with finite positions, whose normals and
// texture coordinates are none or one per position, whose vertices are all
// used and distinct (welded), and whose material slots name materials.
#include "fuzz_files.h"
#include "scene/obj_reader.h"

using glanz_fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file = glanz_fuzz::own_dir("fuzz_obj") / "input.obj";
    const std::optional<glanz::ImportedFile> f = glanz_fuzz::read_own(file, data, size, glanz::read_obj);
    if (!f) return 0;
    if (f->meshes.empty()) fail("no meshes, and no error");
    if (f->textures.size() != f->materials.size()) fail("texture notes and materials differ in count");
    for (const glanz::ImportedMesh& im : f->meshes) {
        if (im.material_slot < -1 || im.material_slot >= int(f->materials.size())) fail("material slot out of range");
        glanz_fuzz::check_read_mesh(im.mesh);
    }
    return 0;
}
