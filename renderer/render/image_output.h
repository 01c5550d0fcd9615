#pragma once
// Writing the film: EXR linear float with every AOV layer and the scene in
// the header; PNG/JPEG/TIFF as 8-bit sRGB after the display mapping.
// Files are written to a temporary name beside the target and renamed at the
// end, so a failed render or write never destroys an earlier image.
#include "render/film.h"
#include "scene/scene.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glanz {

enum class ImageFormat { exr, png, jpeg, tiff };

// The format for a path's extension, or InputError naming the supported ones;
// also checks that the directory exists, before anything is rendered.
ImageFormat check_output_path(const std::filesystem::path& path);

// The display mapping of one linear colour into [0, 1]: per-channel clamp, or
// division by the largest channel when it exceeds 1 (which keeps the hue).
Color tonemap(const Color& c, Tonemap mode);

// The sRGB transfer function (IEC 61966-2-1) of a value in [0, 1].
float srgb_encode(float linear);

struct ImageMetadata {
    std::vector<std::pair<std::string, std::string>> attributes;  // name, value
};

void write_image(const Film& film, const Scene& scene, const std::filesystem::path& path, const ImageMetadata& meta);

// A fault for testing the atomic write, never set in normal use: an EXR or PNG
// is then written through a file that takes this many bytes and refuses the
// rest, as a full disk does. It starts from GLANZ_WRITE_FAULT_AFTER_BYTES,
// read once, so that the executable can be tested too. (OpenImageIO 2.4's
// JPEG writer ignores such a file and its TIFF writer reads back what it
// wrote, so those two formats are written as usual.)
std::optional<std::uint64_t>& write_fault_after_bytes();

}  // namespace glanz
