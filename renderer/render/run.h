#pragma once
// One whole render as the CLI runs it: load, plan, build, render, write,
// report. Separate from argument parsing so tests and tools can call it.
#include "render/film.h"
#include "scene/load_scene.h"

#include <filesystem>
#include <optional>
#include <string>

namespace glanz {

struct RunConfig {
    std::filesystem::path scene;
    std::filesystem::path output;
    LoadOptions load;
    int threads = 0;  // 0: all cores
    std::optional<std::filesystem::path> stats;  // "-": standard output; never the image or the scene
    bool quiet = false;
    // --region: render only this window of the image, into an EXR that keeps
    // the full image as its display window (glanz merge assembles them).
    std::optional<PixelWindow> region;
};

struct Timings {
    double load = 0, bvh = 0, render = 0, write = 0, total = 0;
};

// Throws InputError for bad input, a full disk or an unwritable place;
// other exceptions are internal failures.
void run_render(const RunConfig& config);

// Whether two paths name one file: the same inode when both exist, else the
// same place once links are followed.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// Writes the text of a --stats file: "-" is standard output, anything else
// is written atomically.
void write_stats_file(const std::filesystem::path& path, const std::string& text);

// `glanz info`: the plan of a scene as text.
std::string run_info(const std::filesystem::path& scene, const LoadOptions& options);

}  // namespace glanz
