#pragma once
// One whole render as the CLI runs it: load, plan, build, render, write,
// report. Separate from argument parsing so tests and tools can call it.
#include "render/plan.h"
#include "render/render.h"
#include "scene/load_scene.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <stdexcept>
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

// The parts of a run, for callers that hold a loaded scene (the Python module).

// A render stopped by RenderOptions::cancel.
struct RenderCancelled : std::runtime_error {
    RenderCancelled() : std::runtime_error("render cancelled") {}
};

struct Rendered {
    Film film;
    RenderStats stats;
    Timings time;     // bvh and render
    int threads = 0;  // the threads it ran with
};

// Builds the BVH and renders (RGB or spectral) with `threads` (0: all cores).
// Throws RenderCancelled when options.cancel was set before the last tile.
Rendered render_loaded(const Scene& scene, const Plan& plan, int threads, const RenderOptions& options);

// What --stats writes.
nlohmann::ordered_json stats_json(const Timings& t, const RenderStats& rs, const Scene& scene, int threads);

// The image as `glanz render -o` writes it (the format by the extension, the
// scene in an EXR's header), atomically.
void write_rendered(const Film& film, const Scene& scene, const std::filesystem::path& output);

// The plan as `glanz info` states it, as JSON.
nlohmann::ordered_json info_json(const Scene& scene, const Plan& plan);

// Throws InputError for bad input, a full disk or an unwritable place;
// other exceptions are internal failures.
void run_render(const RunConfig& config);

// `glanz info`: the plan of a scene as text.
std::string run_info(const std::filesystem::path& scene, const LoadOptions& options);

}  // namespace glanz
