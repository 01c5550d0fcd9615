#include "render/run.h"

#include "accel/accel.h"
#include "core/atomic_file.h"
#include "render/image_output.h"
#include "render/plan.h"
#include "render/progress.h"
#include "render/render.h"
#include "render/spectral.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>

namespace glanz {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void write_stats(const std::filesystem::path& path, const Timings& t, const RenderStats& rs, const Scene& scene,
                 int threads) {
    nlohmann::ordered_json j;
    j["time"] = {{"load", t.load}, {"bvh", t.bvh}, {"render", t.render}, {"write", t.write}, {"total", t.total}};
    j["rays"] = {{"primary", rs.primary_rays}, {"shadow", rs.shadow_rays}};
    j["mrays_per_s"] = t.render > 0 ? double(rs.primary_rays + rs.shadow_rays) / t.render * 1e-6 : 0.0;
    j["triangles"] = triangle_count(scene);
    j["width"] = scene.image.width;
    j["height"] = scene.image.height;
    j["spp"] = scene.image.spp;
    j["threads"] = threads;
    j["vertex_evaluations"] = rs.vertex_evaluations;
    j["highlights"] = rs.highlights;
    j["film_bytes"] = rs.film_bytes;
    j["warnings"] = scene.warnings;
    const std::filesystem::path tmp = temporary_path_for(path);
    {
        std::ofstream out(tmp);
        if (!out) throw InputError(path.string() + ": cannot write the stats file");
        out << j.dump(2) << "\n";
        if (!out) throw InputError(path.string() + ": cannot write the stats file");
    }
    if (const std::error_code ec = commit_temporary(tmp, path))
        throw InputError(path.string() + ": cannot write the stats file: " + ec.message());
}

}  // namespace

void run_render(const RunConfig& c) {
    const auto t_start = Clock::now();
    check_output_path(c.output);  // fail before the work, not after
    if (c.stats) {
        std::error_code ec;
        const auto dir = c.stats->parent_path().empty() ? std::filesystem::path(".") : c.stats->parent_path();
        if (!std::filesystem::is_directory(dir, ec)) throw InputError(c.stats->string() + ": directory does not exist");
    }
    std::unique_ptr<tbb::global_control> limit;
    if (c.threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, c.threads);
    const int threads = c.threads > 0 ? c.threads : tbb::info::default_concurrency();

    Timings t;
    auto t0 = Clock::now();
    const Scene scene = load_scene(c.scene, c.load);
    const Plan plan = make_plan(scene);
    t.load = seconds_since(t0);
    if (!c.quiet)
        for (const std::string& w : scene.warnings) std::fprintf(stderr, "glanz: warning: %s\n", w.c_str());

    t0 = Clock::now();
    const Accel accel(scene, accel_options(scene));
    t.bvh = seconds_since(t0);

    t0 = Clock::now();
    ProgressBar bar(!c.quiet);
    RenderOptions ro;
    ro.progress = [&bar](double f) { bar.update(f); };
    RenderStats rs;
    // A spectral scene is a set of passes of the same render (render/spectral.h).
    const Film film = scene.spectral ? render_spectral(scene, accel, plan, ro, rs) : render(scene, accel, plan, ro, rs);
    bar.finish();
    t.render = seconds_since(t0);

    t0 = Clock::now();
    ImageMetadata meta;
    meta.attributes.push_back({"glanz:scene", scene.path});
    meta.attributes.push_back({"glanz:settings", scene.settings_json});
    write_image(film, scene, c.output, meta);
    t.write = seconds_since(t0);
    t.total = seconds_since(t_start);
    if (c.stats) write_stats(*c.stats, t, rs, scene, threads);
}

std::string run_info(const std::filesystem::path& path, const LoadOptions& options) {
    const Scene scene = load_scene(path, options);
    return describe(scene, make_plan(scene));
}

}  // namespace glanz
