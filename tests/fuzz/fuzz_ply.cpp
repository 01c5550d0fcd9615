// Fuzz target: glanz's own PLY reader (scene/ply_reader.h), which runs in
// glanz's process, without the import helper's protection.
//
// Input: the file. It is either left to Assimp (nullopt), rejected with an
// InputError, or becomes one mesh whose every triangle indexes existing
// vertices with finite positions, whose normals and texture coordinates are
// none or one per position, and whose vertices are all distinct (welded).
#include "fuzz_files.h"
#include "scene/ply_reader.h"


using glanz_fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file = glanz_fuzz::own_dir("fuzz_ply") / "input.ply";
    const std::optional<glanz::ImportedFile> f = glanz_fuzz::read_own(file, data, size, glanz::read_ply);
    if (!f) return 0;
    if (f->meshes.size() != 1 || f->materials.size() != 1 || f->textures.size() != 1) fail("one mesh and one material");
    glanz_fuzz::check_read_mesh(f->meshes[0].mesh);
    return 0;
}
