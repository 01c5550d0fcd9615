// Fuzz target: scene text and --set overrides through the scene loader.
//
// Input: JSON scene text, then any number of overrides (KEY=VALUE), each
// after a NUL byte. The whole input is also read as the text of a scene
// file, which must be rejected when it holds a NUL byte (the JSON parser
// would stop there). Mesh and IES paths resolve against the shipped scenes/
// folder. A scene either loads or is rejected with an InputError; anything
// else escaping (another exception, a crash, a sanitizer report) is a bug.
// A scene that loads is rendered at a few pixels when it is small enough,
// and its image must be free of NaN, Inf and negative values. Spectral
// scenes ("color": {"mode": "spectral"}) go through the spectral render with
// at most 4 passes (10 nm bins become 12 stratified wavelengths), so that
// the spectra of every colour are evaluated without making runs slow.
#include "accel/accel.h"
#include "core/error.h"
#include "render/plan.h"
#include "render/render.h"
#include "render/spectral.h"
#include "scene/json_text.h"
#include "scene/load_scene.h"
#include "scene/spectral_scene.h"

#include <xmmintrin.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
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
    const std::string_view whole(reinterpret_cast<const char*>(data), size);
    try {
        (void)glanz::parse_json_text(whole, "fuzz.json");
        if (whole.find('\0') != std::string_view::npos) {
            std::fprintf(stderr, "scene text with a NUL byte parsed\n");
            std::abort();
        }
    } catch (const glanz::InputError&) {
    }
    glanz::Json j;
    try {
        j = glanz::parse_json_text(parts[0], "fuzz.json");  // as a scene file is read
    } catch (const glanz::InputError&) {
        return 0;
    }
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
    glanz::Film film;
    std::vector<glm::dvec3> xyz;
    if (scene.spectral) {
        glanz::SpectralFilm f = glanz::render_spectral_film(scene, accel, plan, glanz::RenderOptions{}, stats);
        film = std::move(f.rgb);
        xyz = std::move(f.xyz);
    } else {
        film = glanz::render(scene, accel, plan, glanz::RenderOptions{}, stats);
    }
    _mm_setcsr(mxcsr);
    // Spectral: linear sRGB may be negative outside its gamut, but XYZ (a
    // sum of radiance times the non-negative colour matching functions)
    // may not.
    for (const glanz::Color& c : film.color)
        if (!glanz::is_finite(c) || (!scene.spectral && glanz::min_channel(c) < 0)) {
            std::fprintf(stderr, "bad pixel value %g %g %g\n", c.r, c.g, c.b);
            std::abort();
        }
    for (const glm::dvec3& v : xyz)
        if (!(v.x >= 0 && v.y >= 0 && v.z >= 0) || !std::isfinite(v.x + v.y + v.z)) {
            std::fprintf(stderr, "bad XYZ %g %g %g\n", v.x, v.y, v.z);
            std::abort();
        }
    return 0;
}
