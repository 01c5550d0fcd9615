#pragma once
// The scene file reader: JSON → Scene, strictly (see docs/scene-format.md).
#include "scene/json_fields.h"
#include "scene/mesh_import.h"
#include "scene/prepare.h"
#include "scene/scene.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glanz {

struct LoadOptions {
    std::vector<std::string> overrides;  // --set KEY=VALUE, in order
    // --spp, --target-error and --shading, applied after the overrides.
    // Errors in the values that these options set name the option, not the
    // file.
    std::optional<int> spp;                   // --spp: image.spp
    std::optional<double> target_error;       // --target-error: image.target_error
    std::optional<ShadingAlgorithm> shading;  // --shading: every object's algorithm
    // --camera NAME|INDEX: the glTF camera of a scene whose camera is
    // {"gltf": FILE} (a glTF file given as the scene is one): all digits is
    // an index into the file's cameras, anything else a camera's or its node's name.
    std::optional<std::string> camera;
    MeshImportParams mesh_import;             // how mesh files are read (in a helper process by default)
    std::size_t max_triangles = max_scene_triangles;  // the scene's total (lower only to test the limit)
};

// Reads, overrides and validates a scene, then prepares it (prepare.h).
// Throws InputError naming the file and the JSON path.
Scene load_scene(const std::filesystem::path& file, const LoadOptions& options = {});

// The scene file's JSON as load_scene reads it (size limit, duplicate keys,
// depth), for callers that keep it to change and load again; for a glTF
// file, gltf_scene_json's.
Json read_scene_file(const std::filesystem::path& file);

// The scene that a glTF file given as the scene stands for: its meshes, its
// camera and its lights (docs/gltf.md).
Json gltf_scene_json(const std::filesystem::path& file);

// The same from JSON already in memory; `label` names it in messages and mesh
// paths are relative to `base_dir`.
Scene load_scene_json(Json j, const std::string& label, const std::filesystem::path& base_dir,
                      const LoadOptions& options = {});

}  // namespace glanz
