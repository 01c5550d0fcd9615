#pragma once
// Triangle meshes from files, through Assimp (OBJ/MTL, PLY, glTF, ...).
//
// Assimp only reads, validates and flattens the node hierarchy; glanz splits
// polygons and welds vertices itself (see import_mesh_file). Nothing
// generates or smooths normals: the choice belongs to the scene
// (`normals: file | average | face`).
#include "scene/scene.h"

#include <filesystem>
#include <string>
#include <vector>

namespace glanz {

struct ImportedMesh {
    Mesh mesh;               // normals empty when the file has none
    int material_slot = -1;  // into ImportedFile::materials, -1 for none
};

struct ImportedFile {
    std::vector<ImportedMesh> meshes;
    std::vector<Material> materials;  // from the file (MTL Ka/Kd/Ks/Ns, ...)
    std::size_t skipped_nonfinite = 0;   // triangles with a NaN/Inf vertex
    std::size_t skipped_non_triangles = 0;  // points and lines
};

struct MeshImportParams {
    // Assimp runs in a helper process (see isolated_import.h): a crash or a
    // memory error inside it becomes an InputError instead of ending glanz.
    // Starting the helper costs per file (docs/robustness.md, mesh import).
    bool isolated = true;
    // Seconds the helper may take before it is stopped; 0: 60 s plus 1 s per
    // MiB of the file, far more than Assimp needs (about 10 MiB/s on OBJ).
    double timeout = 0;
};

// `where` names the scene location for messages ("scene.json: objects[3].file").
// Throws InputError for unreadable files, files Assimp rejects or crashes
// on, glTF accessors outside their buffers, out-of-range indices and files
// without triangles.
ImportedFile import_mesh_file(const std::filesystem::path& file, const std::string& where,
                              const MeshImportParams& params = {});

}  // namespace glanz
