// Fuzz target: scene text and --set overrides through the scene loader.
//
// Input: JSON scene text, then any number of overrides (KEY=VALUE), each
// after a NUL byte. Mesh and IES paths resolve against the shipped scenes/
// folder. A scene either loads or is rejected with an InputError; anything
// else escaping (another exception, a crash, a sanitizer report) is a bug.
// A scene that loads is rendered at a few pixels when it is small enough,
// and its image must be free of NaN, Inf and negative values.
#include "accel/accel.h"
#include "core/error.h"
#include "render/plan.h"
#include "render/render.h"
#include "scene/load_scene.h"

#include <xmmintrin.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

// Large tessellations load (the limit is 2²² quads per sphere) but would
// make every run slow; the loader is what is fuzzed, rendering is a check.
constexpr std::size_t max_render_triangles = 20000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> parts(1);
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == 0) parts.emplace_back();
        else parts.back() += char(data[i]);
    }
    glanz::Json j = glanz::Json::parse(parts[0], nullptr, false);
    if (j.is_discarded()) return 0;  // not JSON: the parser's own business
    glanz::LoadOptions opt;
    opt.overrides.assign(parts.begin() + 1, parts.end());
    // Mesh files (the shipped scenes' own) import in-process, as in
    // fuzz_mesh: libFuzzer sees no coverage of a helper process.
    opt.mesh_import.isolated = false;
    glanz::Scene scene;
    try {
        scene = glanz::load_scene_json(std::move(j), "fuzz.json", GLANZ_SCENES_DIR, opt);
    } catch (const glanz::InputError&) {
        return 0;
    }
    if (glanz::triangle_count(scene) > max_render_triangles || scene.spheres.size() > 1000) return 0;
    scene.image.width = std::min(scene.image.width, 4);
    scene.image.height = std::min(scene.image.height, 3);
    scene.image.spp = std::min(scene.image.spp, 4);
    const unsigned mxcsr = _mm_getcsr();
    const glanz::Accel accel(scene, glanz::accel_options(scene));
    const glanz::Plan plan = glanz::make_plan(scene);
    glanz::RenderStats stats;
    const glanz::Film film = glanz::render(scene, accel, plan, glanz::RenderOptions{}, stats);
    _mm_setcsr(mxcsr);
    for (const glanz::Color& c : film.color)
        if (!glanz::is_finite(c) || glanz::min_channel(c) < 0) {
            std::fprintf(stderr, "bad pixel value %g %g %g\n", c.r, c.g, c.b);
            std::abort();
        }
    return 0;
}
