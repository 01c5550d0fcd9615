#pragma once
// Completes and checks a Scene, however it was made: the loader calls it last,
// and code that builds a Scene directly calls it before rendering. It makes
// each mesh's vertex normals by its NormalRecipe, drops triangles outside the
// representable range (with a warning) and meshes left empty, and checks
// what the renderer relies on: indices in range, the limits, the image. It
// can be called again (prepared meshes keep their normals).
#include "scene/scene.h"

#include <cstddef>
#include <cstdint>

namespace glanz {

// Limits that keep absurd requests from reaching an allocation.
constexpr int max_image_side = 32768;
constexpr long max_image_pixels = 1L << 26;  // 67 M pixels: ~800 MB of film
constexpr int max_spp = 4096;                // 64×64 strata
constexpr long max_sphere_segments = 1L << 22;  // u·v, 8 M triangles
// All the scene's triangles together: about 100 bytes each with the BVH, 7 GB.
constexpr std::size_t max_scene_triangles = std::size_t(1) << 26;
constexpr std::uintmax_t max_scene_file_bytes = 64u << 20;

struct PrepareLimits {
    std::size_t max_triangles = max_scene_triangles;  // the scene's total
};

// Throws InputError naming the scene (Scene::path) and the part at fault.
void prepare(Scene& scene, const PrepareLimits& limits = {});

}  // namespace glanz
