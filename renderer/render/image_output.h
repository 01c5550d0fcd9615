#pragma once
// Writing the film: EXR linear float with every AOV layer and the scene in
// the header; PNG/JPEG/TIFF as 8-bit sRGB after the display mapping.
// The file is made in memory (render/png_file.h, render/exr_file.h, the
// image plugin for the other formats) and written to a temporary name
// beside the target, renamed at the end (core/atomic_file.h), so a failed
// render or write never destroys an earlier image.
#include "core/atomic_file.h"
#include "core/srgb.h"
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
// also checks that the directory exists and that the target is not a special
// file (resolve_output_target), before anything is rendered.
ImageFormat check_output_path(const std::filesystem::path& path);

// The tone map of one linear colour into [0, 1], negative channels first set
// to 0: per-channel clamp; division by the largest channel when it exceeds 1
// (which keeps the hue); or the filmic curve (filmic_curve) per channel.
Color tonemap(const Color& c, Tonemap mode);

// Narkowicz's fit of the ACES filmic curve (RRT and sRGB ODT), in [0, 1]
// for x ≥ 0; see image_output.cpp.
float filmic_curve(float x);

// The factor 2^exposure of the output's exposure in stops.
float exposure_scale(const OutputSettings& out);

// What an 8-bit output shows of a linear colour, before the sRGB encoding:
// the colour times `scale` (exposure_scale), then the tone map.
Color display_map(const Color& c, Tonemap mode, float scale);

// display_map of in[0 … n) into out[0 … n), the mode chosen once for the
// loop: the same values, without a call per pixel.
void display_map(const Color* in, std::size_t n, Tonemap mode, float scale, Color* out);

// check_output_path, and that an 8- or 16-bit output can hold what the scene
// asks for: a JPEG neither 16 bits nor alpha; AOVs only where they have a PNG
// form beside the image (write_image). InputError "PATH: reason" otherwise.
void check_output(const std::filesystem::path& path, const OutputSettings& out);

// The files write_image writes at `path` for a scene with these settings:
// the image, then an 8- or 16-bit image's AOV files beside it (NAME.<aov>.png).
std::vector<std::filesystem::path> image_files(const std::filesystem::path& path, const OutputSettings& out);

struct ImageMetadata {
    std::vector<std::pair<std::string, std::string>> attributes;  // name, value
    // EXR: also film.display, as the layer `display.` (a region's part,
    // which an 8-bit merge shows: render/merge.h).
    bool display_layer = false;
};

// 8- and 16-bit outputs show film.display when the render made it (each
// pixel the average of its samples' display_map, so an edge over a bright
// emitter is antialiased), else display_map of film.color, sRGB- or
// linearly encoded (output.encoding, output.bits), with the coverage as
// alpha when the film has it. Their AOV layers go to 16-bit linear PNGs
// beside the image, NAME.<aov>.png: window_depth and albedo clamped to
// [0, 1], normals as (n + 1)/2; other layers are an InputError, before any
// file is written. EXR holds film.color and the AOVs, linear: no exposure,
// no tone map.
// Throws InputError "PATH: reason" when the file cannot be written (a full
// disk, an unwritable place), std::runtime_error when the encoder fails.
// The faults for testing are write_fault_after_bytes() (core/atomic_file.h)
// and encoder_fault_after_bytes() (core/image_plugin.h).
void write_image(const Film& film, const Scene& scene, const std::filesystem::path& path, const ImageMetadata& meta);

}  // namespace glanz
