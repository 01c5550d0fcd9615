#pragma once
// The scene file reader: JSON → Scene, strictly (see SCENE-FORMAT.md).
#include "scene/json_fields.h"
#include "scene/mesh_import.h"
#include "scene/scene.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glanz {

// Limits that keep absurd requests from reaching an allocation.
constexpr int max_image_side = 32768;
constexpr long max_image_pixels = 1L << 26;  // 67 M pixels: ~800 MB of film
constexpr int max_spp = 4096;                // 64×64 strata
constexpr long max_sphere_segments = 1L << 22;  // u·v, 8 M triangles
// All the scene's triangles together: about 100 bytes each with the BVH, 7 GB.
constexpr std::size_t max_scene_triangles = std::size_t(1) << 26;
constexpr std::uintmax_t max_scene_file_bytes = 64u << 20;

struct LoadOptions {
    std::vector<std::string> overrides;  // --set KEY=VALUE, in order
    std::optional<ShadingAlgorithm> shading;  // --shading: every object's algorithm
    MeshImportParams mesh_import;             // how mesh files are read (in a helper process by default)
    std::size_t max_triangles = max_scene_triangles;  // the scene's total (lower only to test the limit)
};

// Reads, overrides, validates and prepares (vertex normals) a scene.
// Throws InputError naming the file and the JSON path.
Scene load_scene(const std::filesystem::path& file, const LoadOptions& options = {});

// The same from JSON already in memory; `label` names it in messages and mesh
// paths are relative to `base_dir`.
Scene load_scene_json(Json j, const std::string& label, const std::filesystem::path& base_dir,
                      const LoadOptions& options = {});

}  // namespace glanz
