#pragma once
// One whole render as the CLI runs it: load, plan, build, render, write,
// report. Separate from argument parsing so tests and tools can call it.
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
};

struct Timings {
    double load = 0, bvh = 0, render = 0, write = 0, total = 0;
};

// Throws InputError for bad input, a full disk or an unwritable place;
// other exceptions are internal failures.
void run_render(const RunConfig& config);

// `glanz info`: the plan of a scene as text.
std::string run_info(const std::filesystem::path& scene, const LoadOptions& options);

}  // namespace glanz
