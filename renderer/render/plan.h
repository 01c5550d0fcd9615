#pragma once
// What a scene needs, decided once before rendering. The render loop runs and
// allocates only what the plan switches on, and `glanz info` states it
// (render/plan_info.h).
#include "accel/accel.h"
#include "scene/scene.h"

#include <optional>
#include <string>

namespace glanz {

struct Plan {
    std::size_t triangles = 0, vertices = 0, meshes = 0, exact_spheres = 0;
    int ambient_lights = 0, point_lights = 0, directional_lights = 0, spot_lights = 0, goniometric_lights = 0, area_lights = 0;
    int area_samples = 0;          // Σ samples a shading point takes over the area lights (samples_taken)
    Color ambient{0.f};           // Σ Ia over the ambient lights
    bool shadows = false;         // some shadow ray can be traced
    bool specular = false;        // some surface has rs > 0
    bool supersampling = false;   // spp > 1
    bool vertex_lighting = false; // some mesh is flat or Gouraud shaded
    bool per_pixel_lighting = false;  // some surface is Phong shaded or exact
    bool textures = false;        // some material has a diffuse texture (read through the image plugin)
    bool aov_depth = false, aov_normal = false, aov_position = false, aov_albedo = false,
         aov_object = false, aov_lights = false, aov_window_depth = false, aov_eye_normal = false,
         aov_alpha = false, aov_error = false;
    bool adaptive = false;         // image.target_error: rounds until the estimated error is below it
    std::size_t memory_bytes = 0;  // estimate: geometry, BVH, film, AOVs, vertex cache
};

// What loading the image plugin (OpenImageIO's libraries) adds to the
// resident size: to read textures, to write JPEG or TIFF.
constexpr std::size_t image_plugin_bytes = std::size_t(125) << 20;

Plan make_plan(const Scene& scene);

// The BVH's triangle test as the scene chooses it ("triangles"). Everything
// that renders a loaded scene builds its Accel with these options.
Accel::Options accel_options(const Scene& scene);

struct Bounds {
    dvec3 min, max;
};

// The box around every mesh vertex and exact sphere, in world coordinates;
// none for a scene without geometry.
std::optional<Bounds> world_bounds(const Scene& scene);

// The box around a mesh's vertices, in the scene's coordinates; none for a
// mesh without any.
std::optional<Bounds> mesh_bounds(const Mesh& m);

}  // namespace glanz
