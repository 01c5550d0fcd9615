#pragma once
// Triangle meshes from files, through Assimp (OBJ/MTL, PLY, glTF, ...).
//
// Assimp only reads, validates and flattens the node hierarchy; glanz splits
// polygons and welds vertices itself (see import_mesh_file). Nothing
// generates or smooths normals: the choice belongs to the scene
// (`normals: file | average | face`).
#include "scene/scene.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace glanz {

struct ImportedMesh {
    Mesh mesh;               // normals empty when the file has none
    int material_slot = -1;  // into ImportedFile::materials, -1 for none
};

struct ImportedFile {
    std::vector<ImportedMesh> meshes;
    std::vector<Material> materials;  // from the file (MTL Ka/Kd/Ks/Ns, ...)
    // index = materials: the texture maps a material names, which glanz
    // does not apply ("diffuse wood.png, normals bump.png"); empty if none.
    std::vector<std::string> textures;
    std::size_t skipped_nonfinite = 0;   // triangles with a NaN/Inf vertex
    std::size_t skipped_non_triangles = 0;  // points and lines
    // A glTF file read by tinygltf (scene/gltf_import.h): its cameras,
    // lights, sidedness and warnings as JSON text; empty from Assimp.
    std::string gltf;
};

// Which reader a mesh file goes through: Assimp (a "mesh" object) or
// tinygltf (a "gltf" object, a glTF scene).
enum class MeshReader { assimp, gltf };

struct MeshImportParams {
    // Assimp runs in a helper process (see isolated_import.h): a crash or a
    // memory error inside it becomes an InputError instead of ending glanz.
    // Starting the helper costs per file (docs/robustness.md, mesh import).
    bool isolated = true;
    // Seconds the helper may take before it is stopped; 0: import_time_limit.
    double timeout = 0;
};

// Bounds on the parameters that make geometry from nothing (checked before
// Assimp reads the file): NFF's sphere tessellation (20·4^8 = 1.3 M
// triangles a sphere) and AC3D's subdivision levels (256 times the faces).
constexpr int max_nff_tess = 8;
constexpr int max_ac3d_subdiv = 4;

// What the import helper may take for a file of `bytes`, fitted to the file:
// the time, and the memory it may allocate (RLIMIT_DATA, set by the helper
// on itself; see docs/robustness.md for the measurements behind both).
double import_time_limit(std::uintmax_t bytes);
std::uintmax_t import_memory_limit(std::uintmax_t bytes);

// Each distinct file (the same canonical path, read with the same
// MeshImportParams) is imported once per scene: objects that use one file
// copy its meshes from here instead of starting the import again.
class MeshImportCache {
public:
    explicit MeshImportCache(const MeshImportParams& params) : params_(params) {}
    // As import_mesh_file; `where` names the first use in messages.
    const ImportedFile& get(const std::filesystem::path& file, const std::string& where,
                            MeshReader reader = MeshReader::assimp);
    void clear() { files_.clear(); }

private:
    MeshImportParams params_;
    std::map<std::tuple<std::string, bool, double, MeshReader>, ImportedFile> files_;
};

// `where` names the scene location for messages ("scene.json: objects[3].file").
// Throws InputError for unreadable files, files Assimp rejects or crashes
// on, glTF accessors outside their buffers, out-of-range indices and files
// without triangles.
ImportedFile import_mesh_file(const std::filesystem::path& file, const std::string& where,
                              const MeshImportParams& params = {}, MeshReader reader = MeshReader::assimp);

// The file through Assimp in this process, past glanz's own PLY and OBJ
// readers: what the helper runs, and what those readers must give, for
// comparisons (scene/assimp_import.cpp). Weak: it is in the programs linked
// with glanz_importers (the helper, the tests, the tools, the Python module)
// and null in the glanz executable, which imports such files only in the
// helper, so that its start-up does not load Assimp.
[[gnu::weak]] ImportedFile import_with_assimp(const std::filesystem::path& file, const std::string& where);
// Whether a message of Assimp's log says that a reader replaced or dropped a
// vertex or face index (import_with_assimp refuses the file then).
bool is_assimp_index_error(std::string message);

// Merges vertices with bit-identical position, normal and texture
// coordinates and drops those no triangle uses, so that averaged normals see
// the faces around a vertex.
void weld_vertices(Mesh& m);

// How many imports import_mesh_file has started in this process (each
// starts a helper, when isolated): what MeshImportCache saves is counted.
std::size_t mesh_imports_started();

}  // namespace glanz
