#pragma once
// One whole render as the CLI runs it: load, plan, build, render, write,
// report. Separate from argument parsing so tests and tools can call it.
#include "render/error.h"
#include "render/film.h"
#include "render/plan.h"
#include "render/render.h"
#include "scene/load_scene.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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
    // The command's other scene files, which no output of this run may replace.
    std::vector<std::filesystem::path> other_scenes;
};

struct Timings {
    double load = 0, bvh = 0, render = 0, write = 0, total = 0;
};

// The parts of a run, for callers that hold a loaded scene (the Python module).

// A render stopped by RenderOptions::cancel.
// An error estimate as --stats records it.
nlohmann::ordered_json error_json(const ErrorEstimate& e);

struct RenderCancelled : std::runtime_error {
    RenderCancelled() : std::runtime_error("render cancelled") {}
};

struct Rendered {
    Film film;
    RenderStats stats;
    Timings time;     // bvh and render
    int threads = 0;  // the threads it ran with
    std::optional<ErrorReport> error;  // rendered in batches (render/error.h)
};

// Builds the BVH and renders (RGB or spectral) with `threads` (0: all cores).
// Throws RenderCancelled when options.cancel was set before the last tile.
Rendered render_loaded(const Scene& scene, const Plan& plan, int threads, const RenderOptions& options);

// What --stats writes.
nlohmann::ordered_json stats_json(const Timings& t, const RenderStats& rs, const Scene& scene, int threads,
                                  const ErrorReport* error = nullptr);

// The image as `glanz render -o` writes it (the format by the extension, the
// scene, its hash, `options` (JSON) and `stats` in an EXR's header:
// render/merge.h), atomically. A `part` (--region) keeps its display layer.
void write_rendered(const Film& film, const Scene& scene, const std::filesystem::path& output,
                    const std::string& options = "{}",
                    const nlohmann::ordered_json& stats = nlohmann::ordered_json::object(), bool part = false);

// No file that a render of `scene` writes (the image at `output`, its AOV
// files, the `stats` file; "-" is standard output) may be a file that it
// reads (the scene file, the files the scene reads, the command's
// `other_scenes`) or another that it writes: InputError naming both
// (check_writes). Checked before anything is rendered or written, by
// render, by info -o and by the Python module's save.
void check_written_files(const Scene& scene, const std::filesystem::path& output,
                         const std::optional<std::filesystem::path>& stats = std::nullopt,
                         const std::vector<std::filesystem::path>& other_scenes = {});

// Throws InputError for bad input, a full disk or an unwritable place;
// other exceptions are internal failures.
void run_render(const RunConfig& config);

// Writes the text of a --stats file: "-" is standard output, anything else
// is written atomically.
void write_stats_file(const std::filesystem::path& path, const std::string& text);

// `glanz info`: the plan of a scene as text, or with `json` as info_json
// (render/plan_info.h). With `output`, first checks that a render of the
// scene could be written there (as render checks before it starts), so that
// a farm can refuse a job before it submits it.
std::string run_info(const std::filesystem::path& scene, const LoadOptions& options,
                     const std::optional<std::filesystem::path>& output = std::nullopt, bool json = false);

}  // namespace glanz
