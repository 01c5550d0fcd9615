// Fuzz target: mesh files through Assimp (PLY: glanz's own reader) and glanz's import, normals and
// checks, as a scene's `mesh` object reads them.
//
// Input: the first byte picks the file's extension (obj, ply, gltf, off,
// stl, glb; then glb and gltf for glanz's glTF reader); the rest is the file. The file is either rejected with an
// InputError or becomes meshes whose every triangle indexes existing
// vertices with finite positions and finite unit normals.
#include "core/error.h"
#include "fuzz_files.h"
#include "scene/load_scene.h"

#include <cmath>

using glanz_fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    // 6 and 7: glb and gltf as a "gltf" object, read by glanz's glTF import
    // (tinygltf, and libdraco for KHR_draco_mesh_compression) instead of Assimp.
    static const char* const exts[] = {"obj", "ply", "gltf", "off", "stl", "glb", "glb", "gltf"};
    static const std::filesystem::path dir = glanz_fuzz::own_dir("fuzz_mesh");
    const std::string name = std::string("input.") + exts[data[0] % 8];
    glanz_fuzz::write_input(dir / name, data + 1, size - 1);
    const char* shape = data[0] % 8 >= 6 ? "gltf" : "mesh";
    glanz::Json j = {{"objects", glanz::Json::array({{{"shape", shape}, {"file", name}}})}};
    glanz::Scene scene;
    try {
        // In-process, so that the fuzzer sees (and steers by) the coverage of
        // Assimp and glanz's import; the isolated path that turns Assimp's
        // own crashes into input errors is replayed by tools/ci_fuzz.sh.
        glanz::LoadOptions options;
        options.mesh_import.isolated = false;
        scene = glanz::load_scene_json(std::move(j), "fuzz.json", dir, options);
    } catch (const glanz::InputError&) {
        return 0;
    }
    for (const glanz::Mesh& m : scene.meshes) {
        if (m.normals.size() != m.positions.size()) fail("normals and positions differ in count");
        for (const glanz::uvec3& t : m.triangles)
            for (int k = 0; k < 3; ++k) {
                if (t[k] >= m.positions.size()) fail("index out of range");
                if (!glanz::is_finite(m.positions[t[k]])) fail("non-finite position");
                const glanz::vec3 n = m.normals[t[k]];
                if (!glanz::is_finite(n) || std::abs(glm::length(n) - 1.f) > 1e-3f) fail("unusable normal");
            }
    }
    return 0;
}
