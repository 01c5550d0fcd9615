#pragma once
// Shared helpers for the renderer's tests: scenes from JSON text, in-process
// renders, temporary directories, and running the glanz executable.
#include "accel/accel.h"
#include "core/error.h"
#include "lighting/direct_lighting.h"
#include "render/film.h"
#include "render/plan.h"
#include "render/render.h"
#include "render/run.h"
#include "scene/load_scene.h"

#include <OpenImageIO/imageio.h>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <xmmintrin.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace glanz::test {

namespace fs = std::filesystem;

// eval_lighting in RGB on arrays of Color, in which the tests keep their
// expectations: packet_width totals and, unless null, ctx.lights.size() ×
// packet_width shares. Every entry goes in and comes back, so one the call
// does not write keeps its value.
inline void eval_lighting_rgb(const LightingContext& ctx, const ShadePoint* points, const bool* active, bool shadows,
                              Color* out, Color* per_light, LightingCounts& counts) {
    const std::size_t n = per_light ? ctx.lights.size() * packet_width : 0;
    Channels<3> c[packet_width];
    std::vector<Channels<3>> shares(n);
    for (int i = 0; i < packet_width; ++i) c[i] = to_channels(out[i]);
    for (std::size_t k = 0; k < n; ++k) shares[k] = to_channels(per_light[k]);
    eval_lighting(ctx, points, active, shadows, c, per_light ? shares.data() : nullptr, counts);
    for (int i = 0; i < packet_width; ++i) out[i] = to_color(c[i]);
    for (std::size_t k = 0; k < n; ++k) per_light[k] = to_color(shares[k]);
}

// A fresh directory under the system's temporary directory, removed with
// everything in it when the object goes out of scope.
class TempDir {
public:
    TempDir() {
        static std::atomic<int> counter{0};
        const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
        path_ = fs::temp_directory_path() /
                ("glanz_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
                 std::to_string(stamp % 1000000007));
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const fs::path& path() const { return path_; }
    fs::path operator/(const std::string& name) const { return path_ / name; }

private:
    fs::path path_;
};

inline void write_text(const fs::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << "cannot write " << file;
}

// The names in a directory, to check that nothing (no temporary file) is
// left beside an output.
inline std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

inline std::string read_bytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A scene from JSON text, labelled "test.json"; mesh paths are relative to `base`.
inline Scene scene_from_json(const std::string& text, const LoadOptions& options = {},
                             const fs::path& base = fs::temp_directory_path()) {
    return load_scene_json(Json::parse(text), "test.json", base, options);
}

// The message of the InputError that `f` throws, or "" (and a test failure)
// when it throws none.
template <class F>
std::string input_error_of(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InputError";
    return "";
}

// Renders in-process as the CLI does: Accel, plan, render. render() sets
// flush-to-zero on the calling thread; the caller's floating-point mode is
// restored so that the other tests of the binary run unaffected.
inline Film render_scene(const Scene& scene, RenderStats* stats_out = nullptr) {
    const unsigned int mxcsr = _mm_getcsr();
    const Accel accel(scene, accel_options(scene));
    const Plan plan = make_plan(scene);
    RenderStats stats;
    Film film = render(scene, accel, plan, RenderOptions{}, stats);
    _mm_setcsr(mxcsr);
    if (stats_out) *stats_out = stats;
    return film;
}

// The ray through window point (px, py) (row 0 at the top) as OpenGL defines
// it: gluLookAt + gluPerspective (or glOrtho with the view height), and
// gluUnProject at depths 0 and 1, in double precision. The origin is the
// unprojected point at depth 0 (the eye plane for the orthographic camera,
// whose near plane is put at 0); `dir` is unit.
struct GlRay {
    glm::dvec3 origin, dir, near_point;
};

inline GlRay gl_ray(const Camera& c, int width, int height, double px, double py) {
    const glm::dmat4 view = glm::lookAt(glm::dvec3(c.eye), glm::dvec3(c.target), glm::dvec3(c.up));
    const double aspect = double(width) / double(height);
    glm::dmat4 proj;
    if (c.type == CameraType::perspective) {
        proj = glm::perspective(glm::radians(double(c.fovy)), aspect, 0.1, 100.0);
    } else {
        const double hh = 0.5 * double(c.height), hw = hh * aspect;
        proj = glm::ortho(-hw, hw, -hh, hh, 0.0, 100.0);
    }
    const glm::dvec4 viewport(0, 0, width, height);
    const double win_y = double(height) - py;
    const glm::dvec3 p0 = glm::unProject(glm::dvec3(px, win_y, 0.0), view, proj, viewport);
    const glm::dvec3 p1 = glm::unProject(glm::dvec3(px, win_y, 1.0), view, proj, viewport);
    GlRay r;
    r.dir = glm::normalize(p1 - p0);
    r.near_point = p0;
    r.origin = c.type == CameraType::perspective ? glm::dvec3(c.eye) : p0;
    return r;
}

// A loaded scene's coordinates are relative to Scene::origin (the eye);
// these give the file's world coordinates back, for expectations written in them.
inline vec3 to_world(const Scene& s, const vec3& p) { return vec3(glm::dvec3(p) + s.origin); }
inline vec3 to_scene(const Scene& s, const vec3& p) { return vec3(glm::dvec3(p) - s.origin); }
inline Camera world_camera(const Scene& s) {
    Camera c = s.camera;
    c.eye = to_world(s, c.eye);
    c.target = to_world(s, c.target);
    return c;
}

struct CliResult {
    int exit_code = -1;
    std::string out, err;
};

inline std::string quoted(const fs::path& p) {
    std::string s(1, '\'');
    s += p.string();
    s += '\'';
    return s;
}

// Runs the program `exe` with `args` (already shell-quoted where needed),
// after the environment assignments `env` (e.g. "LD_DEBUG=files").
inline CliResult run_program(const fs::path& exe, const std::string& args, const std::string& env = "") {
    TempDir capture;
    const fs::path out = capture / "stdout.txt", err = capture / "stderr.txt";
    const std::string cmd = env + " " + quoted(exe) + " " + args + " >" + quoted(out) + " 2>" + quoted(err);
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_bytes(out);
    r.err = read_bytes(err);
    return r;
}

// Runs build/glanz with `args` (already shell-quoted where needed).
inline CliResult run_glanz(const std::string& args) { return run_program(GLANZ_EXE, args); }

// Renders `scene` to `out` as `glanz render --quiet --threads 2` does, with
// the --set overrides `sets`.
inline void render_to(const fs::path& scene, const fs::path& out, const std::vector<std::string>& sets = {}) {
    RunConfig c;
    c.scene = scene;
    c.output = out;
    c.quiet = true;
    c.threads = 2;
    c.load.overrides = sets;
    run_render(c);
}

// Every channel of an image file's pixels as float, interleaved; empty when
// the file cannot be read.
inline std::vector<float> read_float_pixels(const fs::path& file) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) return {};
    std::vector<float> px(std::size_t(in->spec().width) * in->spec().height * in->spec().nchannels);
    if (!in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::FLOAT, px.data())) return {};
    return px;
}

}  // namespace glanz::test
