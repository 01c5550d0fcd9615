#pragma once
// Regions of one image and their assembly, for rendering an image in parts
// on several machines: `glanz render --region` writes a part, an EXR whose
// data window is the region and whose display window is the whole image;
// `glanz merge` checks that the parts belong together and cover the image,
// and writes the whole image as `glanz render` would have.
#include "render/film.h"
#include "scene/scene.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glanz {

// The EXR header attributes that make a file a glanz part, and that the
// parts of one image share (all but the stats).
namespace part_attr {
inline constexpr const char* scene_hash = "glanz:scene_hash";  // scene_hash() of the scene as rendered
inline constexpr const char* options = "glanz:options";        // JSON: --set list, --shading, spp, seed
inline constexpr const char* tonemap = "glanz:tonemap";        // the scene's output.tonemap
inline constexpr const char* exposure = "glanz:exposure";      // the scene's output.exposure, in stops
inline constexpr const char* encoding = "glanz:encoding";      // the scene's output.encoding
inline constexpr const char* bits = "glanz:bits";              // the scene's output.bits, "8" or "16"
inline constexpr const char* stats = "glanz:stats";            // JSON: the part's --stats document
}  // namespace part_attr

// FNV-1a 64 of the scene's canonical JSON (Scene::settings_json: after
// --set and --shading), 16 hex digits.
std::string scene_hash(const std::string& settings_json);

// The scene format's name of a tone map, and back (none for an unknown name).
std::string tonemap_name(Tonemap t);
std::optional<Tonemap> tonemap_of_name(const std::string& name);
// output.exposure as the header records it.
std::string exposure_text(float stops);

// Throws InputError naming --region unless 0 <= x0 < x1 <= width and
// 0 <= y0 < y1 <= height.
void check_region(const PixelWindow& r, int width, int height);

struct MergeConfig {
    std::vector<std::filesystem::path> parts;
    std::filesystem::path output;
    std::optional<std::filesystem::path> stats;  // the parts' stats summed; "-": standard output
};

// Assembles the parts into the whole image (every layer) and writes it.
// Throws InputError naming the file(s) when a file is not a glanz part, the
// parts differ in scene, options, display window or channels, a pixel is in
// no part, or parts that overlap disagree on a pixel.
void run_merge(const MergeConfig& config);

}  // namespace glanz
