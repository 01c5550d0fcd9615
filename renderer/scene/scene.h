#pragma once
// The scene as plain data. Loading a scene touches no Embree: Scene is a value
// that the loader fills, `prepare` completes (normals), and the renderer reads.
#include "core/color.h"
#include "core/math.h"
#include "scene/camera.h"
#include "scene/light.h"
#include "scene/material.h"
#include "scene/value_origin.h"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace glanz {

struct SpectralScene;  // scene/spectral_scene.h

struct ImageSettings {
    int width = 640;
    int height = 480;
    int spp = 1;  // 1 = pixel centre; n·n = n×n strata
    bool jitter = true;  // only used when spp > 1
    std::uint64_t seed = 0;
    Color background{0.f};
    // Render in rounds until the estimated relative RMSE is below this
    // (render/error.h); 0: a fixed number of samples.
    double target_error = 0;
};

// The names of the scene format, in the order of each enum.
enum class Tonemap { clamp, preserve_hue, filmic };
inline constexpr std::string_view tonemap_names[] = {"clamp", "preserve-hue", "filmic"};
enum class Aov { depth, normal, position, albedo, object, lights, window_depth, eye_normal, alpha, error };
inline constexpr std::string_view aov_names[] = {"depth",  "normal",       "position",   "albedo", "object",
                                                 "lights", "window_depth", "eye_normal", "alpha",  "error"};
enum class Encoding { srgb, linear };
inline constexpr std::string_view encoding_names[] = {"srgb", "linear"};

// How PNG, JPEG and TIFF files show the linear image (EXR ignores all but
// the AOVs): the image times 2^exposure, then the tone map, then the
// encoding, in 8 or 16 bits.
struct OutputSettings {
    Tonemap tonemap = Tonemap::clamp;
    float exposure = 0;  // stops
    Encoding encoding = Encoding::srgb;
    int bits = 8;
    std::vector<Aov> aovs;
};

enum class ShadingAlgorithm { flat, gouraud, phong };
enum class FlatAt { last, first, centroid };
enum class Interpolation { perspective, screen };

// A shading algorithm and its options (see docs/scene-format.md, "shading").
struct Shading {
    ShadingAlgorithm algorithm = ShadingAlgorithm::phong;
    FlatAt flat_at = FlatAt::last;
    Interpolation interpolation = Interpolation::perspective;
    bool clamp_vertex_colors = true;  // flat at a vertex and Gouraud
    // GL_LIGHT_MODEL_COLOR_CONTROL = GL_SEPARATE_SPECULAR_COLOR: a vertex's
    // specular sum is clamped apart from the rest and added after.
    bool separate_specular = false;
    bool vertex_shadows = false;
    bool normalize = true;
};

// Whether Gouraud shading traces shadow rays from the vertices.
inline bool traces_vertex_shadows(const Shading& s) {
    return s.algorithm == ShadingAlgorithm::gouraud && s.vertex_shadows;
}

// How prepare() (scene/prepare.h) makes a mesh's vertex normals: keep the
// file's (repairing unusable ones), average the faces', or one per face.
enum class NormalSource { file, average, face };
enum class NormalWeighting { uniform, area, angle };
struct NormalRecipe {
    NormalSource source = NormalSource::average;
    NormalWeighting weighting = NormalWeighting::angle;
    float crease = 180;  // degrees; 180 averages across every edge
};

// A triangle mesh in the scene's coordinates (see Scene::origin) with one material. Triangles wind
// counter-clockwise seen from the front, as OpenGL's default front face.
struct Mesh {
    std::vector<vec3> positions;
    std::vector<vec3> normals;  // one per position, unit length (after prepare)
    std::vector<uvec3> triangles;
    std::vector<vec2> uvs;  // texture coordinates, one per position; empty: none
    NormalRecipe normal_recipe;
    bool prepared = false;  // prepare() has made its normals
    std::string label;      // names it in messages ("scene.json: objects[2]"); empty: "meshes[i]"
    int material = 0;
    int back_material = -1;  // lights the back side of a two-sided mesh (GL_BACK); −1: `material`
    int object = 0;  // index of the scene object it came from
    Shading shading;
    bool two_sided = true;
    // false: the file's normals keep their length (OpenGL with GL_NORMALIZE
    // off), and the dot products of the model scale with it.
    bool normalize = true;
    // Shadow rays start from the point lifted onto the vertices' tangent
    // planes (Hanika 2021) instead of the flat triangle: smooth shadow
    // terminators on coarse meshes with smooth normals. The loader sets it
    // for smooth-shaded objects unless they say "terminator": "none".
    bool terminator_offset = false;
    // Gouraud with vertex_shadows: where each vertex's shadow rays start
    // (scene/vertex_shadow_starts.h; prepare() makes them). Else empty.
    std::vector<vec3> shadow_starts;
    // ≥ 0: this mesh is the visible surface of area light `emitter` (an index
    // into Scene::lights); the camera sees its radiance, nothing lights it.
    int emitter = -1;
};

// An analytic sphere: intersected exactly, with the exact normal.
struct Sphere {
    vec3 center{0.f};
    float radius = 1;
    int material = 0;
    int back_material = -1;  // as Mesh::back_material
    int object = 0;
    bool two_sided = true;
};

// How rays meet triangles ("triangles" in the scene file). Embree's robust
// test is watertight along shared edges; glanz's own test also at shared
// vertices, at about 1.45× the render time; the fast test is neither.
enum class TriangleTest { robust, watertight, fast };
inline constexpr std::string_view triangle_test_names[] = {"robust", "watertight", "fast"};

struct Scene {
    std::string path;           // the scene file, for messages and metadata
    std::string settings_json;  // the effective scene after --set overrides
    // The values that options set, for the messages of checks made after
    // loading (value_place).
    std::vector<ValueOrigin> origins;
    // Every position in the Scene (camera, meshes, spheres, lights) is
    // relative to this world point; world = origin + p, in double. The
    // loader puts it at the camera's eye, so that float coordinates keep
    // their precision near the camera however far the scene is from the
    // world's origin. Whatever reports world coordinates (the `position`
    // AOV) adds it back.
    glm::dvec3 origin{0.0};
    Camera camera;
    ImageSettings image;
    OutputSettings output;
    TriangleTest triangles = TriangleTest::robust;
    std::string conventions = "glanz";  // the preset of defaults (scene/conventions.h)
    std::vector<Material> materials;
    std::vector<Mesh> meshes;
    std::vector<Sphere> spheres;
    std::vector<Light> lights;
    int object_count = 0;
    std::vector<std::string> warnings;
    // The files the scene reads besides itself, so that no output of the
    // render replaces one: kind ("mesh file"), where the scene names it
    // (file: JSON path) and the path as it was opened.
    struct InputFile {
        std::string kind, where, path;
    };
    std::vector<InputFile> inputs;
    // The spectra of the colours when the file asks for the spectral mode
    // ("color": {"mode": "spectral"}); null in RGB mode. Immutable, shared by
    // copies, so the passes of a spectral render copy only the RGB values.
    std::shared_ptr<const SpectralScene> spectral;
};

// The material that lights the side of a two-sided surface the viewer sees.
inline int side_material(int material, int back_material, bool two_sided, bool back) {
    return back && two_sided && back_material >= 0 ? back_material : material;
}

inline std::size_t triangle_count(const Scene& s) {
    std::size_t n = 0;
    for (const Mesh& m : s.meshes) n += m.triangles.size();
    return n;
}

inline std::size_t vertex_count(const Scene& s) {
    std::size_t n = 0;
    for (const Mesh& m : s.meshes) n += m.positions.size();
    return n;
}

}  // namespace glanz
