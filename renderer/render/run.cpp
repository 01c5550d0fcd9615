#include "render/run.h"

#include "accel/accel.h"
#include "core/atomic_file.h"
#include "render/image_output.h"
#include "render/merge.h"
#include "render/plan_info.h"
#include "render/progress.h"
#include "render/spectral.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <span>
#include <system_error>

namespace glanz {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// What changes the image besides the scene file: the overrides in order,
// --shading, the effective spp and seed.
std::string options_json(const RunConfig& c, const Scene& scene) {
    static const char* shading[] = {"flat", "gouraud", "phong"};
    nlohmann::ordered_json j;
    j["set"] = c.load.overrides;
    j["shading"] = c.load.shading ? nlohmann::ordered_json(shading[int(*c.load.shading)]) : nlohmann::ordered_json();
    j["spp"] = scene.image.spp;
    j["seed"] = scene.image.seed;
    return j.dump();
}

}  // namespace

void write_stats_file(const std::filesystem::path& path, const std::string& text) {
    const std::span<const unsigned char> bytes(reinterpret_cast<const unsigned char*>(text.data()), text.size());
    if (path == "-") write_standard_output(bytes);
    else write_file_atomically(path, bytes);
}

nlohmann::ordered_json error_json(const ErrorEstimate& e) {
    return {{"rmse", e.rmse}, {"relative_rmse", e.relative_rmse}, {"max_pixel", e.max_pixel}};
}

nlohmann::ordered_json stats_json(const Timings& t, const RenderStats& rs, const Scene& scene, int threads,
                                  const ErrorReport* error) {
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
    if (error) {
        j["error"] = error_json(error->estimate);
        nlohmann::ordered_json a;
        a["target_error"] = error->target;
        a["max_batches"] = error->max_batches;
        a["batch_light_samples"] = error->light_samples;
        a["batches"] = error->batches;
        a["pixel_samples"] = error->pixel_samples;
        a["rounds"] = nlohmann::ordered_json::array();
        for (const ErrorRound& r : error->rounds) a["rounds"].push_back({{"batches", r.batches}, {"error", error_json(r.estimate)}});
        j["batches"] = a;
    }
    return j;
}

Rendered render_loaded(const Scene& scene, const Plan& plan, int threads, const RenderOptions& options) {
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
    Rendered r;
    r.threads = threads > 0 ? threads : tbb::info::default_concurrency();
    auto t0 = Clock::now();
    const Accel accel(scene, accel_options(scene));
    r.time.bvh = seconds_since(t0);
    t0 = Clock::now();
    // A spectral scene is a set of passes of the same render (render/spectral.h).
    if (renders_batches(plan)) {
        r.error.emplace();
        r.film = render_with_error(scene, accel, plan, options, r.stats, *r.error);
    } else {
        r.film = scene.spectral ? render_spectral(scene, accel, plan, options, r.stats)
                                : render(scene, accel, plan, options, r.stats);
    }
    r.time.render = seconds_since(t0);
    if (options.cancel && options.cancel->load()) throw RenderCancelled();
    return r;
}

void write_rendered(const Film& film, const Scene& scene, const std::filesystem::path& output,
                    const std::string& options, const nlohmann::ordered_json& stats, bool part) {
    ImageMetadata meta;
    meta.display_layer = part;
    meta.attributes.push_back({"glanz:scene", scene.path});
    meta.attributes.push_back({"glanz:settings", scene.settings_json});
    meta.attributes.push_back({part_attr::scene_hash, scene_hash(scene.settings_json)});
    meta.attributes.push_back({part_attr::options, options});
    meta.attributes.push_back({part_attr::tonemap, tonemap_name(scene.output.tonemap)});
    meta.attributes.push_back({part_attr::exposure, exposure_text(scene.output.exposure)});
    meta.attributes.push_back({part_attr::encoding, std::string(encoding_names[int(scene.output.encoding)])});
    meta.attributes.push_back({part_attr::bits, std::to_string(scene.output.bits)});
    meta.attributes.push_back({part_attr::stats, stats.dump()});
    write_image(film, scene, output, meta);
}

void run_render(const RunConfig& c) {
    const auto t_start = Clock::now();
    const ImageFormat format = check_output_path(c.output);  // fail before the work, not after
    if (c.region && format != ImageFormat::exr)
        throw InputError("--region: " + c.output.string() +
                         ": only an EXR keeps the region's place in the image; write the part as .exr");
    std::unique_ptr<tbb::global_control> limit;
    if (c.threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, c.threads);

    auto t0 = Clock::now();
    const Scene scene = load_scene(c.scene, c.load);
    if (c.region) check_region(*c.region, scene.image.width, scene.image.height);
    check_output(c.output, scene.output);  // what the format can hold of what the scene asks for
    if (c.region && scene.image.target_error > 0)
        throw InputError("--region: not supported with a target error (" +
                         value_place(scene.origins, scene.path, "image.target_error") +
                         "): the rounds stop on the whole image's error");
    check_written_files(scene, c.output, c.stats, c.other_scenes);  // once the files the scene reads are known
    const Plan plan = make_plan(scene);
    if (renders_batches(plan)) check_error_supported(scene, plan);
    const double load = seconds_since(t0);
    if (!c.quiet)
        for (const std::string& w : scene.warnings) std::fprintf(stderr, "glanz: warning: %s\n", w.c_str());

    ProgressBar bar(!c.quiet);
    RenderOptions ro;
    ro.progress = [&bar](double f) { bar.update(f); };
    ro.window = c.region;
    // 8-bit outputs average what they show; an EXR keeps the linear average
    // alone, but for a region's part, which may be merged into an 8-bit image.
    if (format != ImageFormat::exr || c.region) ro.display = RenderOptions::Display{scene.output.tonemap, exposure_scale(scene.output)};
    const Rendered r = render_loaded(scene, plan, c.threads, ro);
    bar.finish();
    Timings t = r.time;
    t.load = load;

    t0 = Clock::now();
    // The header is made before the file is written: its stats have no
    // write time, and the total ends here.
    Timings header = t;
    header.total = seconds_since(t_start);
    const ErrorReport* error = r.error ? &*r.error : nullptr;
    write_rendered(r.film, scene, c.output, options_json(c, scene), stats_json(header, r.stats, scene, r.threads, error),
                   c.region.has_value());
    t.write = seconds_since(t0);
    t.total = seconds_since(t_start);
    if (c.stats) write_stats_file(*c.stats, stats_json(t, r.stats, scene, r.threads, error).dump(2) + "\n");
}

void check_written_files(const Scene& scene, const std::filesystem::path& output,
                         const std::optional<std::filesystem::path>& stats,
                         const std::vector<std::filesystem::path>& other_scenes) {
    std::vector<CommandFile> writes;
    const std::vector<std::filesystem::path> images = image_files(output, scene.output);
    writes.push_back({images[0], "the -o image " + images[0].string(), "-o " + images[0].string()});
    for (std::size_t i = 1; i < images.size(); ++i)
        writes.push_back({images[i], "the AOV file " + images[i].string() + " of -o " + output.string(),
                          "-o " + output.string() + ": the AOV file " + images[i].string()});
    if (stats && *stats != "-") {
        (void)resolve_output_target(*stats);  // a missing directory, a FIFO or a device
        writes.push_back({*stats, "the --stats file " + stats->string(), "--stats " + stats->string()});
    }
    std::vector<CommandFile> reads{{scene.path, "the scene file " + scene.path, ""}};
    for (const Scene::InputFile& in : scene.inputs)
        reads.push_back({in.path, "the " + in.kind + " " + in.path + " that the scene reads (" + in.where + ")", ""});
    for (const std::filesystem::path& other : other_scenes)
        reads.push_back({other, "the scene file " + other.string() + ", which this command renders too", ""});
    check_writes(writes, reads);
}

std::string run_info(const std::filesystem::path& path, const LoadOptions& options,
                     const std::optional<std::filesystem::path>& output, bool json) {
    const Scene scene = load_scene(path, options);
    if (output) {
        check_output(*output, scene.output);
        check_written_files(scene, *output);
    }
    const Plan plan = make_plan(scene);
    // What a render would refuse of this scene, info refuses too (a farm
    // asks it before it submits).
    if (renders_batches(plan)) check_error_supported(scene, plan);
    const nlohmann::ordered_json info = info_json(scene, plan);
    // A path (in the scene, or in a warning) need not be UTF-8, which JSON
    // text must be: such bytes are written as U+FFFD.
    return json ? info.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n" : info_text(info);
}

}  // namespace glanz
