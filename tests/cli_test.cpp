// The glanz executable: exit codes and messages for bad input and for a
// failed write, atomic output, 8-bit output, --stats, info and --help.
#include "render/plan_info.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <cstdlib>
#include <cstring>
#include <set>
#include <vector>

extern char** environ;

using namespace glanz;
using namespace glanz::test;

namespace {

// 40×30, one exact sphere, a tessellated sphere of 8×4 segments (48
// triangles) and a box (12 triangles).
const char* good_scene = R"({
  "camera": {"eye": [0, 1.5, 5], "target": [0, 0.5, 0], "fovy": 40},
  "image": {"width": 40, "height": 30},
  "materials": {"white": {"diffuse": 0.8, "specular": 0.4, "shininess": 20}},
  "objects": [
    {"shape": "sphere", "center": [-1, 0.5, 0], "radius": 0.5, "exact": true, "material": "white"},
    {"shape": "sphere", "center": [1, 0.5, 0], "radius": 0.5, "segments": [8, 4], "material": "white"},
    {"shape": "box", "min": [-0.3, 0, -0.3], "max": [0.3, 0.6, 0.3], "material": "white"}
  ],
  "lights": [
    {"type": "ambient", "intensity": 0.05},
    {"type": "point", "position": [2, 4, 3], "intensity": 20},
    {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "cutoff": 30, "exponent": 4, "intensity": 10}
  ]
})";

struct Workspace {
    TempDir dir;
    fs::path scene = dir / "scene.json";
    Workspace() { write_text(scene, good_scene); }
    fs::path write(const std::string& name, const std::string& text) const {
        const fs::path p = dir / name;
        write_text(p, text);
        return p;
    }
};

void expect_contains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "no \"" << part << "\" in: " << text;
}

std::vector<float> read_exr_pixels(const fs::path& file, int& channels) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) {
        ADD_FAILURE() << "cannot open " << file;
        return {};
    }
    const OIIO::ImageSpec& spec = in->spec();
    channels = spec.nchannels;
    std::vector<float> px(std::size_t(spec.width) * spec.height * spec.nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
    return px;
}

// Sets an environment variable for the glanz processes started in one scope
// (GLANZ_WRITE_FAULT_AFTER_BYTES, GLANZ_WRITE_PAUSE_AFTER_BYTES: core/atomic_file.h).
struct ScopedEnv {
    ScopedEnv(const char* name, std::size_t value) : name_(name) { ::setenv(name, std::to_string(value).c_str(), 1); }
    ~ScopedEnv() { ::unsetenv(name_); }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

private:
    const char* name_;
};

struct WriteFaultEnv : ScopedEnv {
    explicit WriteFaultEnv(std::size_t bytes) : ScopedEnv("GLANZ_WRITE_FAULT_AFTER_BYTES", bytes) {}
};

// GLANZ_NAMED_TEMPORARY_FILES=1 for one scope, or not set.
struct NamedTemporariesEnv {
    explicit NamedTemporariesEnv(bool named) {
        if (named) ::setenv("GLANZ_NAMED_TEMPORARY_FILES", "1", 1);
    }
    ~NamedTemporariesEnv() { ::unsetenv("GLANZ_NAMED_TEMPORARY_FILES"); }
    NamedTemporariesEnv(const NamedTemporariesEnv&) = delete;
    NamedTemporariesEnv& operator=(const NamedTemporariesEnv&) = delete;
};

// A file that cannot be written whole (a full disk) is the environment's
// fault, like an unwritable place: exit 2 with "glanz: error: OUT: no space
// left on device", whatever byte the write stops at (here the first and
// three quarters in; output_test.cpp cuts at every byte in-process). The earlier image keeps its bytes and no
// temporary file is left. Either way of writing: without a name, or under a
// temporary one.
void expect_write_faults_fail_cleanly(const std::string& ext, bool named) {
    const NamedTemporariesEnv way(named);
    const Workspace w;
    const fs::path out = w.dir / ("out" + ext);
    const std::string render = "render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet";
    ASSERT_EQ(run_glanz(render).exit_code, 0);
    const std::string before = read_bytes(out);
    const std::set<std::string> files = listing(w.dir.path());
    const std::string changed = render + " --set image.background=0.5";
    for (const std::size_t cut : {std::size_t(0), before.size() - before.size() / 4}) {
        const WriteFaultEnv fault(cut);
        const CliResult r = run_glanz(changed);
        EXPECT_EQ(r.exit_code, 2) << ext << " cut at " << cut << ": " << r.err;
        EXPECT_EQ(r.err, "glanz: error: " + out.string() + ": no space left on device\n");
        EXPECT_TRUE(read_bytes(out) == before) << ext << " cut at " << cut;
        EXPECT_EQ(listing(w.dir.path()), files);
    }
    // The fault is all that stopped it.
    ASSERT_EQ(run_glanz(changed).exit_code, 0);
    EXPECT_NE(read_bytes(out), before);
    EXPECT_EQ(listing(w.dir.path()), files);
}

void expect_write_faults_fail_cleanly(const std::string& ext) {
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        expect_write_faults_fail_cleanly(ext, named);
    }
}

// Runs build/glanz with `args` and standard output on /dev/full (a full
// disk): the exit code and standard error.
CliResult run_glanz_into_full_stdout(const std::string& args) {
    TempDir capture;
    const fs::path err = capture / "stderr.txt";
    const std::string cmd = std::string("'") + GLANZ_EXE + "' " + args + " >/dev/full 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = read_bytes(err);
    return r;
}

// Starts build/glanz with `args`, its output discarded; returns the PID.
pid_t spawn_glanz(const std::vector<std::string>& args) {
    std::vector<std::string> all = {GLANZ_EXE};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, GLANZ_EXE, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    return rc == 0 ? pid : -1;
}

// IEC 61966-2-1 and rounding to nearest, in double precision.
int srgb8(double v) { return int(std::lround(255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055))); }

std::vector<int> read_rgb8(const fs::path& file) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) {
        ADD_FAILURE() << "cannot open " << file;
        return {};
    }
    const OIIO::ImageSpec& spec = in->spec();
    EXPECT_EQ(spec.nchannels, 3);
    std::vector<std::uint8_t> px(std::size_t(spec.width) * spec.height * 3);
    EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
    return std::vector<int>(px.begin(), px.end());
}

}  // namespace

TEST(Cli, BadSceneExitsTwoAndNamesTheLocation) {
    const Workspace w;
    struct Case {
        std::string name, text;
        std::vector<std::string> parts;
    };
    const std::vector<Case> cases = {
        {"malformed.json", "{\n  \"image\": {\n    \"width\": 64,,\n  }\n}", {"invalid JSON", "line 3"}},
        {"typo.json",
         R"({"lights": [{"type": "ambient", "intensity": 0.1}, {"type": "point", "position": [0, 1, 0], "intensty": 5}]})",
         {"lights[1].intensty", "unknown key"}},
        {"cutoff.json", R"({"lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 120}]})",
         {"lights[0].cutoff", "120"}},
        {"mesh.json", R"({"objects": [{"shape": "mesh", "file": "missing.obj"}]})", {"objects[0].file", "missing.obj"}},
        {"material.json", R"({"objects": [{"shape": "sphere", "material": "chrome"}]})", {"objects[0].material", "chrome"}},
    };
    for (const Case& c : cases) {
        const fs::path scene = w.write(c.name, c.text);
        const CliResult r = run_glanz("render " + quoted(scene) + " -o " + quoted(w.dir / "out.png") + " --quiet");
        EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
        expect_contains(r.err, scene.string());
        for (const std::string& p : c.parts) expect_contains(r.err, p);
        EXPECT_FALSE(fs::exists(w.dir / "out.png")) << c.name;
    }
    // A mesh with a face that points past its vertices.
    w.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    const fs::path scene = w.write("badmesh.json", R"({"objects": [{"shape": "mesh", "file": "bad.obj"}]})");
    const CliResult r = run_glanz("info " + quoted(scene));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, "objects[0].file");
    expect_contains(r.err, "bad.obj");
}

TEST(Cli, BadOverridesExitTwo) {
    const Workspace w;
    const std::string base = "render " + quoted(w.scene) + " -o " + quoted(w.dir / "out.png") + " --quiet ";
    CliResult r = run_glanz(base + "--set image.spp=3");
    EXPECT_EQ(r.exit_code, 2);
    expect_contains(r.err, "image.spp");
    r = run_glanz(base + "--set lights.7.intensity=1");
    EXPECT_EQ(r.exit_code, 2);
    expect_contains(r.err, "lights.7.intensity");
}

TEST(Cli, UnknownFlagsAndBadArgumentsExitTwo) {
    const Workspace w;
    const std::string out = quoted(w.dir / "out.png");
    struct Case {
        std::string args, part;
    };
    const std::vector<Case> cases = {
        {"render " + quoted(w.scene) + " -o " + out + " --frobnicate", "--frobnicate"},
        {"render " + quoted(w.scene) + " -o " + out + " --spp", "--spp"},
        {"render " + quoted(w.scene) + " -o " + out + " --threads 0", "--threads"},
        {"render " + quoted(w.scene) + " -o " + out + " --shading toon", "toon"},
        {"render " + quoted(w.scene), "-o"},
        {"paint " + quoted(w.scene), "paint"},
    };
    for (const Case& c : cases) {
        const CliResult r = run_glanz(c.args);
        EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
        expect_contains(r.err, c.part);
    }
    EXPECT_FALSE(fs::exists(w.dir / "out.png"));
}

TEST(Cli, BadOutputExtensionExitsTwo) {
    const Workspace w;
    CliResult r = run_glanz("render " + quoted(w.scene) + " -o " + quoted(w.dir / "out.bmp") + " --quiet");
    EXPECT_EQ(r.exit_code, 2);
    expect_contains(r.err, "out.bmp");
    expect_contains(r.err, ".exr");  // names the formats that work
    EXPECT_FALSE(fs::exists(w.dir / "out.bmp"));
    r = run_glanz("render " + quoted(w.scene) + " -o " + quoted(w.dir / "nodir" / "out.png") + " --quiet");
    EXPECT_EQ(r.exit_code, 2);
    expect_contains(r.err, "nodir");
}

TEST(Cli, FailedRenderLeavesTheEarlierImageIntact) {
    const Workspace w;
    const fs::path out = w.dir / "out.png";
    CliResult r = run_glanz("render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string before = read_bytes(out);
    ASSERT_GT(before.size(), 100u);
    {
        auto in = OIIO::ImageInput::open(out.string());
        ASSERT_TRUE(in);
        EXPECT_EQ(in->spec().width, 40);
        EXPECT_EQ(in->spec().height, 30);
    }
    const std::set<std::string> files = listing(w.dir.path());
    const fs::path bad = w.write("bad.json", R"({"image": {"width": 40, "height": 30, "spp": 2}})");
    r = run_glanz("render " + quoted(bad) + " -o " + quoted(out) + " --quiet");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(read_bytes(out), before);
    // The same with a scene that loads but whose override breaks it.
    r = run_glanz("render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet --set objects.0.radius=-2");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(read_bytes(out), before);
    // Nothing but the new bad scene was added: no temporary file is left.
    std::set<std::string> expected = files;
    expected.insert("bad.json");
    EXPECT_EQ(listing(w.dir.path()), expected);
    // A successful render replaces the file and leaves no temporary file either.
    r = run_glanz("render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet --set image.background=1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(read_bytes(out), before);
    EXPECT_EQ(listing(w.dir.path()), expected);
}

TEST(Cli, ExrWriteFaultExitsTwoAndKeepsTheEarlierImage) { expect_write_faults_fail_cleanly(".exr"); }
TEST(Cli, PngWriteFaultExitsTwoAndKeepsTheEarlierImage) { expect_write_faults_fail_cleanly(".png"); }
TEST(Cli, JpegWriteFaultExitsTwoAndKeepsTheEarlierImage) { expect_write_faults_fail_cleanly(".jpg"); }
TEST(Cli, TiffWriteFaultExitsTwoAndKeepsTheEarlierImage) { expect_write_faults_fail_cleanly(".tif"); }

// The file of glanz process `pid` that holds `bytes` bytes, waited for up
// to 5 s (a hang guard: the render and the first bytes take milliseconds):
// with `named`, `name` in `dir`; else a file of `dir` without a name, found
// among the process's open files ("DIR/#INODE (deleted)"). Empty if none.
fs::path wait_for_paused_file(pid_t pid, const fs::path& dir, const fs::path& name, bool named, std::uintmax_t bytes) {
    const fs::path fds = "/proc/" + std::to_string(pid) + "/fd";
    for (int k = 0; k < 1000; ++k, ::usleep(5000)) {
        std::error_code ec;
        if (named) {
            if (fs::exists(dir / name, ec) && fs::file_size(dir / name, ec) == bytes) return dir / name;
            continue;
        }
        for (fs::directory_iterator it(fds, ec), end; !ec && it != end; it.increment(ec)) {
            const std::string link = fs::read_symlink(it->path(), ec).string();
            if (!ec && link.starts_with(dir.string() + "/#") && link.ends_with(" (deleted)") &&
                fs::file_size(it->path(), ec) == bytes)
                return it->path();
        }
    }
    return {};
}

// SIGINT, SIGTERM or SIGHUP while the image is being written (the write
// stopped after 64 bytes by GLANZ_WRITE_PAUSE_AFTER_BYTES) ends glanz by
// that signal and leaves no file: the temporary file had no name, or its
// name is removed. The earlier image stays.
TEST(Cli, SignalDuringTheWriteLeavesNoTemporaryFile) {
    const Workspace w;
    const fs::path out = w.dir / "out.png";
    ASSERT_EQ(run_glanz("render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet").exit_code, 0);
    const std::string before = read_bytes(out);
    const std::set<std::string> files = listing(w.dir.path());
    const ScopedEnv pause("GLANZ_WRITE_PAUSE_AFTER_BYTES", 64);
    for (const bool named : {false, true}) {
        const NamedTemporariesEnv way(named);
        for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
            SCOPED_TRACE(std::string(named ? "named" : "unnamed") + ", signal " + std::to_string(sig));
            const pid_t pid = spawn_glanz({"render", w.scene.string(), "-o", out.string(), "--quiet",
                                           "--set", "image.background=0.5"});
            ASSERT_GT(pid, 0);
            const std::string tmp = ".out.tmp" + std::to_string(pid) + ".png";
            EXPECT_FALSE(wait_for_paused_file(pid, w.dir.path(), tmp, named, 64).empty()) << "no paused write";
            // Without a name, nothing of the write shows in the directory.
            if (!named) {
                EXPECT_EQ(listing(w.dir.path()), files);
            }
            ::kill(pid, sig);
            int status = 0;
            ASSERT_EQ(::waitpid(pid, &status, 0), pid);
            EXPECT_TRUE(WIFSIGNALED(status)) << "status " << status;
            if (WIFSIGNALED(status)) {
                EXPECT_EQ(WTERMSIG(status), sig);
            }
            EXPECT_EQ(listing(w.dir.path()), files);
            EXPECT_TRUE(read_bytes(out) == before);
        }
    }
}

// SIGKILL cannot be caught. A glanz killed during the write leaves no file
// where the temporary file has no name; where it has one, the next write
// beside it removes it.
TEST(Cli, KilledRunLeavesNoTemporaryFile) {
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        const NamedTemporariesEnv way(named);
        const Workspace w;
        const fs::path out = w.dir / "out.png";
        const ScopedEnv pause("GLANZ_WRITE_PAUSE_AFTER_BYTES", 64);
        const pid_t pid = spawn_glanz({"render", w.scene.string(), "-o", out.string(), "--quiet"});
        ASSERT_GT(pid, 0);
        const std::string tmp = ".out.tmp" + std::to_string(pid) + ".png";
        EXPECT_FALSE(wait_for_paused_file(pid, w.dir.path(), tmp, named, 64).empty()) << "no paused write";
        ::kill(pid, SIGKILL);
        int status = 0;
        ASSERT_EQ(::waitpid(pid, &status, 0), pid);
        if (named) {
            ASSERT_TRUE(fs::exists(w.dir / tmp)) << "SIGKILL leaves the named temporary file";
        } else {
            EXPECT_EQ(listing(w.dir.path()), (std::set<std::string>{"scene.json"}));
        }
        ::unsetenv("GLANZ_WRITE_PAUSE_AFTER_BYTES");
        ASSERT_EQ(run_glanz("render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet").exit_code, 0);
        EXPECT_EQ(listing(w.dir.path()), (std::set<std::string>{"scene.json", "out.png"}));
    }
}

// The scene's tonemap reaches the 8-bit writers: a background of (4, 2, 1),
// four times the display range, is white after clamp and the orange
// (1, 0.5, 0.25) after preserve-hue. PNG is exact; the flat JPEG within 2
// codes (output_test.cpp derives the bound).
TEST(Cli, EightBitOutputIsTheSrgbOfTheSceneTonemap) {
    const Workspace w;
    const fs::path scene = w.write("orange.json", R"({"image": {"width": 32, "height": 16, "background": [4, 2, 1]}})");
    struct Case {
        std::string tonemap;
        std::vector<int> rgb;
    };
    const std::vector<Case> cases = {{"clamp", {255, 255, 255}}, {"preserve-hue", {255, srgb8(0.5), srgb8(0.25)}}};
    for (const Case& c : cases)
        for (const char* ext : {".png", ".jpg"}) {
            const fs::path out = w.dir / (c.tonemap + ext);
            const CliResult r = run_glanz("render " + quoted(scene) + " -o " + quoted(out) + " --quiet --set output.tonemap=" + c.tonemap);
            ASSERT_EQ(r.exit_code, 0) << r.err;
            const std::vector<int> px = read_rgb8(out);
            ASSERT_EQ(px.size(), std::size_t(32 * 16 * 3));
            const int tolerance = std::string(ext) == ".png" ? 0 : 2;
            for (std::size_t k = 0; k < px.size(); ++k)
                ASSERT_NEAR(px[k], c.rgb[k % 3], tolerance) << out << ", channel " << k % 3;
        }
}

TEST(Cli, StatsJson) {
    const Workspace w;
    const fs::path stats = w.dir / "stats.json";
    const CliResult r = run_glanz("render " + quoted(w.scene) + " -o " + quoted(w.dir / "out.exr") +
                                  " --quiet --spp 4 --threads 1 --stats " + quoted(stats));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(read_bytes(stats));  // throws (fails) if invalid
    double sum = 0;
    for (const char* k : {"load", "bvh", "render", "write", "total"}) {
        ASSERT_TRUE(j["time"].contains(k)) << k;
        ASSERT_TRUE(j["time"][k].is_number()) << k;
        EXPECT_GE(j["time"][k].get<double>(), 0) << k;
        if (std::string(k) != "total") sum += j["time"][k].get<double>();
    }
    EXPECT_GE(j["time"]["total"].get<double>(), sum * (1 - 1e-9));
    ASSERT_TRUE(j["rays"]["primary"].is_number_integer());
    ASSERT_TRUE(j["rays"]["shadow"].is_number_integer());
    EXPECT_EQ(j["rays"]["primary"].get<long>(), 40L * 30 * 4);
    EXPECT_GT(j["rays"]["shadow"].get<long>(), 0);
    ASSERT_TRUE(j["mrays_per_s"].is_number());
    const double render_s = j["time"]["render"].get<double>();
    if (render_s > 0) {
        EXPECT_NEAR(j["mrays_per_s"].get<double>(),
                    double(j["rays"]["primary"].get<long>() + j["rays"]["shadow"].get<long>()) / render_s * 1e-6,
                    1e-6 * j["mrays_per_s"].get<double>());
    }
    EXPECT_EQ(j["triangles"], 48 + 12);
    EXPECT_EQ(j["width"], 40);
    EXPECT_EQ(j["height"], 30);
    EXPECT_EQ(j["spp"], 4);
    EXPECT_EQ(j["threads"], 1);
    // The film holds only the colour layer (no AOV asked for): 12 bytes a pixel.
    EXPECT_EQ(j["film_bytes"], 40 * 30 * 12);
    ASSERT_TRUE(j["highlights"].is_number_integer());
    // No temporary stats or image file is left beside them.
    EXPECT_EQ(listing(w.dir.path()), (std::set<std::string>{"scene.json", "out.exr", "stats.json"}));
}

// --stats checks its writes like the image: a device (a full device node
// of the test's own, never /dev/full itself, which a writer that replaced
// its target would destroy) is refused before the render, "-" writes the
// JSON to standard output, and a full standard output is an error.
TEST(Cli, StatsToDevicesAndStandardOutput) {
    const Workspace w;
    const fs::path out = w.dir / "out.png", full = w.dir / "full.json";
    const std::string render = "render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet --stats ";
    CliResult r;
    if (::mknod(full.c_str(), S_IFCHR | 0600, makedev(1, 7)) == 0) {
        r = run_glanz(render + quoted(full));
        EXPECT_EQ(r.exit_code, 2) << r.err;
        expect_contains(r.err, full.string() + ": is a character device");
        EXPECT_FALSE(fs::exists(out));  // refused before the render
        EXPECT_TRUE(fs::is_character_file(full));
    } else {
        std::printf("no device node case: mknod failed (%s)\n", std::strerror(errno));
    }
    r = run_glanz(render + "-");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["width"], 40);
    r = run_glanz_into_full_stdout(render + "-");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err, "glanz: error: standard output: no space left on device\n");
}

// A stats write cut short keeps the earlier stats file and exits 2.
TEST(Cli, StatsWriteFaultKeepsTheEarlierFile) {
    const Workspace w;
    const fs::path out = w.dir / "out.png", stats = w.dir / "stats.json";
    // 4×3 pixels: a PNG much smaller than the stats.
    const std::string render = "render " + quoted(w.scene) + " -o " + quoted(out) +
                               " --quiet --set image.width=4 --set image.height=3 --stats " + quoted(stats);
    ASSERT_EQ(run_glanz(render).exit_code, 0);
    const std::string before = read_bytes(stats);
    // A budget that the PNG fits in and the stats do not.
    const std::size_t png = fs::file_size(out);
    ASSERT_LT(png, before.size());
    const WriteFaultEnv fault(png);
    const CliResult r = run_glanz(render);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err, "glanz: error: " + stats.string() + ": no space left on device\n");
    EXPECT_EQ(read_bytes(stats), before);
    EXPECT_EQ(listing(w.dir.path()), (std::set<std::string>{"scene.json", "out.png", "stats.json"}));
}

// --stats naming the image or the scene (also by another path to it) is an
// input error before anything is written.
TEST(Cli, StatsMayNotReplaceTheImageOrTheScene) {
    const Workspace w;
    const fs::path out = w.dir / "out.png";
    ASSERT_EQ(run_glanz("render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet").exit_code, 0);
    const std::string image = read_bytes(out);
    fs::create_symlink("scene.json", w.dir / "alias.json");
    const std::string render = "render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet --set image.background=1 --stats ";
    struct Case {
        fs::path stats;
        std::string part;
    };
    for (const Case& c : {Case{w.dir / "." / "out.png", "is the -o image"},
                          Case{w.scene, "is the scene file"}, Case{w.dir / "alias.json", "is the scene file"}}) {
        const CliResult r = run_glanz(render + quoted(c.stats));
        EXPECT_EQ(r.exit_code, 2) << c.stats << ": " << r.err;
        expect_contains(r.err, "--stats " + c.stats.string());
        expect_contains(r.err, c.part);
    }
    EXPECT_TRUE(read_bytes(out) == image);
    EXPECT_EQ(read_bytes(w.scene), good_scene);
}

// An option that takes a value, given twice (but --set, which adds up), or
// with an empty value (an empty -o or --camera would mean its default), is
// an error naming the option, for every command.
TEST(Cli, RepeatedOrMisplacedOutputOptionsExitTwo) {
    const Workspace w;
    const std::string a = quoted(w.dir / "a.png"), b = quoted(w.dir / "b.png");
    struct Case {
        std::string args, part;
    };
    const std::vector<Case> cases = {
        {"render " + quoted(w.scene) + " -o " + a + " -o " + b, "-o given twice"},
        {"render " + quoted(w.scene) + " --output " + a + " -o " + b, "-o given twice"},
        {"render " + quoted(w.scene) + " -o " + a + " --stats " + quoted(w.dir / "x.json") + " --stats " + quoted(w.dir / "y.json"), "--stats given twice"},
        {"info " + quoted(w.scene) + " -o " + a + " -o " + b, "-o given twice"},
        {"ies x.ies -o " + a + " -o " + b, "-o given twice"},
        {"render " + quoted(w.scene) + " -o " + a + " --spp 4 --spp=9", "--spp given twice"},
        {"render " + quoted(w.scene) + " -o " + a + " --threads 1 --threads 2", "--threads given twice"},
        {"render " + quoted(w.scene) + " -o " + a + " --seed 1 --seed 1", "--seed given twice"},
        {"render " + quoted(w.scene) + " -o " + a + " --shading flat --shading phong", "--shading given twice"},
        {"render " + quoted(w.scene) + " -o " + a + " --camera 0 --camera 1", "--camera given twice"},
        {"render " + quoted(w.scene) + " -o " + a + " --region 0,0,1,1 --region 0,0,2,2", "--region given twice"},
        {"info " + quoted(w.scene) + " --target-error 0.1 --target-error 0.2", "--target-error given twice"},
        {"compare " + a + " " + b + " --tolerance 1 --tolerance 2", "--tolerance given twice"},
        {"compare " + a + " " + b + " --diff " + quoted(w.dir / "d.png") + " --diff " + quoted(w.dir / "e.png"), "--diff given twice"},
        {"merge " + quoted(w.dir / "p.exr") + " -o " + a + " --stats " + quoted(w.dir / "x.json") + " --stats=" + quoted(w.dir / "y.json"), "--stats given twice"},
        {"render " + quoted(w.scene) + " -o ''", "-o: the value is empty"},
        {"render " + quoted(w.scene) + " -o " + a + " --camera ''", "--camera: the value is empty"},
        {"render " + quoted(w.scene) + " -o " + a + " --stats=", "--stats: the value is empty"},
        {"ies x.ies -o ''", "-o: the value is empty"},
        {"compare " + a + " " + b + " --diff ''", "--diff: the value is empty"},
    };
    for (const Case& c : cases) {
        const CliResult r = run_glanz(c.args);
        EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
        expect_contains(r.err, c.part);
    }
    EXPECT_EQ(listing(w.dir.path()), (std::set<std::string>{"scene.json"}));
    // --set adds up.
    EXPECT_EQ(run_glanz("render " + quoted(w.scene) + " -o " + a + " --quiet --set image.width=8 --set image.height=6").exit_code, 0);
}

// info -o checks what render -o would refuse before any work (a farm asks
// before it submits): an AOV without an 8-bit form, JPEG's 16 bits. It
// writes nothing, and an output that a render could write passes.
TEST(Cli, InfoChecksTheOutputItIsGiven) {
    const Workspace w;
    const std::string depth = " --set 'output.aovs=[\"depth\"]'";
    const CliResult png = run_glanz("info " + quoted(w.scene) + " -o " + quoted(w.dir / "a.png") + depth);
    EXPECT_EQ(png.exit_code, 2) << png.err;
    expect_contains(png.err, "a.png: the \"depth\" AOV (output.aovs) has no form in an 8- or 16-bit image");
    const CliResult jpeg = run_glanz("info " + quoted(w.scene) + " -o " + quoted(w.dir / "a.jpg") + " --set output.bits=16");
    EXPECT_EQ(jpeg.exit_code, 2) << jpeg.err;
    expect_contains(jpeg.err, "a.jpg: JPEG holds 8 bits");
    const CliResult exr = run_glanz("info " + quoted(w.scene) + " -o " + quoted(w.dir / "a.exr") + depth);
    EXPECT_EQ(exr.exit_code, 0) << exr.err;
    expect_contains(exr.out, "image:");
    EXPECT_EQ(listing(w.dir.path()), (std::set<std::string>{"scene.json"}));
    // A target error that the render would refuse of the scene, info refuses.
    const CliResult spectral = run_glanz("info " + quoted(w.scene) + " --target-error 0.1 --set 'color={\"mode\": \"spectral\"}'");
    EXPECT_EQ(spectral.exit_code, 2) << spectral.err;
    expect_contains(spectral.err, "error: --target-error 0.1, --set color={\"mode\": \"spectral\"} on " + w.scene.string() +
                                      ": image.target_error: not supported in spectral mode");
    EXPECT_EQ(run_glanz("info " + quoted(w.scene) + " --target-error 0.1").exit_code, 0);
}

// A FIFO as -o is refused before the render (writing it would block, and
// replacing it would destroy it); a link is written through.
TEST(Cli, SpecialAndLinkedOutputs) {
    const Workspace w;
    ASSERT_EQ(::mkfifo((w.dir / "fifo.png").c_str(), 0600), 0);
    const CliResult r = run_glanz("render " + quoted(w.scene) + " -o " + quoted(w.dir / "fifo.png") + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, "fifo.png: is a FIFO");
    EXPECT_TRUE(fs::is_fifo(w.dir / "fifo.png"));
    fs::create_directory(w.dir / "real");
    fs::create_symlink("real/target.png", w.dir / "link.png");
    ASSERT_EQ(run_glanz("render " + quoted(w.scene) + " -o " + quoted(w.dir / "link.png") + " --quiet").exit_code, 0);
    EXPECT_TRUE(fs::is_symlink(w.dir / "link.png"));
    EXPECT_EQ(read_rgb8(w.dir / "real" / "target.png").size(), std::size_t(40 * 30 * 3));
}

// The IES plot is written the same way: a cut write exits 2 and keeps the
// earlier plot; a full standard output for the summary is an error too.
TEST(Cli, IesPlotWriteFaultKeepsTheEarlierPlot) {
    const Workspace w;
    const fs::path plot = w.dir / "plot.png";
    const std::string ies = "ies " + quoted(fs::path(GLANZ_SOURCE_DIR) / "scenes/ies/narrow_downlight.ies") + " -o " + quoted(plot);
    ASSERT_EQ(run_glanz(ies).exit_code, 0);
    const std::string before = read_bytes(plot);
    write_text(plot, "earlier");
    {
        const WriteFaultEnv fault(before.size() / 2);
        const CliResult r = run_glanz(ies);
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_EQ(r.err, "glanz: error: " + plot.string() + ": no space left on device\n");
        EXPECT_EQ(read_bytes(plot), "earlier");
    }
    const CliResult r = run_glanz_into_full_stdout(ies);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, "glanz: error: standard output: no space left on device");
    EXPECT_EQ(listing(w.dir.path()), (std::set<std::string>{"scene.json", "plot.png"}));
}

TEST(Cli, ThreadCountDoesNotChangeTheImage) {
    const Workspace w;
    const std::string base = "render " + quoted(w.scene) + " --quiet --spp 4 --set image.jitter=true ";
    ASSERT_EQ(run_glanz(base + "--threads 1 -o " + quoted(w.dir / "one.exr")).exit_code, 0);
    ASSERT_EQ(run_glanz(base + "--threads 2 -o " + quoted(w.dir / "two.exr")).exit_code, 0);
    int c1 = 0, c2 = 0;
    const std::vector<float> a = read_exr_pixels(w.dir / "one.exr", c1), b = read_exr_pixels(w.dir / "two.exr", c2);
    EXPECT_EQ(c1, 3);
    EXPECT_EQ(c1, c2);
    ASSERT_EQ(a.size(), std::size_t(40 * 30 * 3));
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));
}

TEST(Cli, InfoPrintsTheTriangleCount) {
    const Workspace w;
    CliResult r = run_glanz("info " + quoted(w.scene));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_contains(r.out, "60 triangles");
    expect_contains(r.out, "1 exact spheres");
    r = run_glanz("info " + quoted(w.scene) + " --set objects.1.segments=[16,8]");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_contains(r.out, std::to_string(2 * 16 * 7 + 12) + " triangles");
}

TEST(Cli, HelpMentionsEveryFlag) {
    const CliResult r = run_glanz("--help");
    EXPECT_EQ(r.exit_code, 0);
    for (const char* flag : {"render", "info", "-o", "--output", "--spp", "--shading", "--set", "--threads", "--stats",
                             "--quiet", "--help", "--version"})
        expect_contains(r.out, flag);
    const CliResult v = run_glanz("--version");
    EXPECT_EQ(v.exit_code, 0);
    expect_contains(v.out, "glanz");
}

// Every channel of the EXR, AOV layers included, is finite: each light's
// share of a sample is saturated, and so is its sum over 4 samples as the
// image's is (4 · 0.8 · 3e38 > FLT_MAX), and a hit on a facet of 1e13 can have
// an overflowed distance in Embree's float arithmetic (an 8×4 sphere: its
// plane offset |Ng|·|v0| ≈ 1e26 · 1e13 is beyond the float range).
TEST(Cli, AovLayersSaturateLikeTheImage) {
    const Workspace w;
    struct Case {
        std::string scene;
        int layer_channel;  // the first channel of the layer under test
    };
    const Case cases[] = {
        {R"({"camera": {"eye": [0, 2, 4], "target": [0, 0, 0]}, "image": {"width": 8, "height": 8, "spp": 4},
             "output": {"aovs": ["lights"]},
             "objects": [{"shape": "quad", "corner": [-2, 0, -2], "edge1": [4, 0, 0], "edge2": [0, 0, 4]}],
             "lights": [{"type": "directional", "direction": [0, -1, 0], "intensity": 3e38}]})",
         3},
        {R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, -1]}, "image": {"width": 8, "height": 8},
             "output": {"aovs": ["depth", "position"]},
             "objects": [{"shape": "sphere", "radius": 1e13, "segments": [8, 4]}],
             "lights": [{"type": "ambient", "intensity": 1}]})",
         3},
    };
    for (const Case& c : cases) {
        const fs::path scene = w.write("aov.json", c.scene), out = w.dir / "aov.exr";
        const CliResult r = run_glanz("render " + quoted(scene) + " -o " + quoted(out) + " --quiet");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        int channels = 0;
        const std::vector<float> px = read_exr_pixels(out, channels);
        ASSERT_EQ(px.size(), std::size_t(64 * channels));
        int lit = 0;
        for (std::size_t k = 0; k < 64; ++k) {
            for (int ch = 0; ch < channels; ++ch) ASSERT_TRUE(std::isfinite(px[k * channels + ch])) << c.scene << " pixel " << k << " channel " << ch;
            if (px[k * channels] == 0.f) continue;  // background
            ++lit;
            // The quad: 0.8 · 3e38 per sample that hits it, a sum that
            // saturates at FLT_MAX from two samples on, then divided by the
            // 4 samples, as the image's colour (on the quad's edge one
            // sample may hit alone: a quarter of it); the sphere: every
            // pixel hits it, in front of the eye.
            const float v = px[k * channels + c.layer_channel];
            const double one_of_four = 0.8 * 3e38 / 4;
            const bool quad_value = v == std::numeric_limits<float>::max() / 4 || std::abs(v / one_of_four - 1) < 1e-6;
            if (channels != 7) {
                EXPECT_EQ(v, px[k * channels]) << "pixel " << k << ": the share of the one light is the image";
            }
            EXPECT_TRUE(channels == 7 ? v > 0.f : quad_value) << "pixel " << k << ": " << v;
        }
        EXPECT_GT(lit, 16);
    }
}

// --spp states and enforces the range and the square of image.spp: the
// range quoted by each message is the same, its ends are accepted by both,
// and the values just past them are refused by both.
TEST(Cli, SppOptionStatesAndEnforcesTheRangeOfTheScene) {
    const Workspace w;
    auto range_in = [](const std::string& message) {
        const auto a = message.find("[1, "), b = message.find(']', a);
        return a == std::string::npos || b == std::string::npos ? std::string() : message.substr(a, b - a + 1);
    };
    const std::string info = "info " + quoted(w.scene) + " ";
    const CliResult option = run_glanz(info + "--spp 8192"), scene = run_glanz(info + "--set image.spp=8192");
    EXPECT_EQ(option.exit_code, 2);
    EXPECT_EQ(scene.exit_code, 2);
    expect_contains(option.err, "--spp: expected a square number in [1, 4096]");
    expect_contains(scene.err, "image.spp: must be an integer in [1, 4096]");
    EXPECT_EQ(range_in(option.err), range_in(scene.err));
    for (const char* spp : {"1", "4096"}) {
        EXPECT_EQ(run_glanz(info + "--spp " + spp).exit_code, 0) << spp;
        EXPECT_EQ(run_glanz(info + "--set image.spp=" + spp).exit_code, 0) << spp;
    }
    for (const char* spp : {"0", "3", "4097", "4225", "1048576"}) {
        const CliResult o = run_glanz(info + "--spp " + spp), s = run_glanz(info + "--set image.spp=" + spp);
        EXPECT_EQ(o.exit_code, 2) << spp;
        EXPECT_EQ(s.exit_code, 2) << spp;
        expect_contains(o.err, "--spp: expected a square number in [1, 4096]");
        expect_contains(s.err, "image.spp");
    }
}

// --seed takes what image.seed takes, by the scene's one rule (an integer in
// [0, 2^53], as a JSON value), and refuses the rest with the option's own
// message and exit code 2, whatever part of the rule the value breaks.
TEST(Cli, SeedOptionTakesWhatTheSceneTakes) {
    const Workspace w;
    const std::string info = "info " + quoted(w.scene) + " ";
    for (const char* seed : {"0", "7", "7.0", "9007199254740992"}) {
        EXPECT_EQ(run_glanz(info + "--seed " + seed).exit_code, 0) << seed;
        EXPECT_EQ(run_glanz(info + "--set image.seed=" + seed).exit_code, 0) << seed;
    }
    for (const std::string seed : {"-3", "1.5", "x", "007", "\"7\"", "9007199254740993", "99999999999999999999"}) {
        const CliResult o = run_glanz(info + "--seed " + quoted(fs::path(seed))),
                        s = run_glanz(info + "--set image.seed=" + quoted(fs::path(seed)));
        EXPECT_EQ(o.exit_code, 2) << seed;
        EXPECT_EQ(s.exit_code, 2) << seed;
        EXPECT_EQ(o.err, "glanz: --seed: expected an integer in [0, 9007199254740992], got \"" + seed +
                             "\"\nRun 'glanz info --help' for usage.\n");
        expect_contains(s.err, "image.seed: must be an integer in [0, 9007199254740992]");
    }
    EXPECT_EQ(run_glanz(info + "--seed ''").err, "glanz: --seed: the value is empty\nRun 'glanz info --help' for usage.\n");
}

// --stats naming a file that the scene reads (a mesh, an IES table, a
// spectrum; also by another path to it) is an input error naming both,
// and the file keeps its bytes.
TEST(Cli, StatsMayNotReplaceAFileTheSceneReads) {
    const Workspace w;
    const std::string obj = "v -1 0 -1\nv 1 0 -1\nv 0 0 1\nf 1 3 2\n";
    const std::string ies = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0.1 0.1 0\n1 1 10\n0 90\n0\n100 100\n";
    const std::string csv = "380 1\n780 1\n";
    w.write("tri.obj", obj);
    w.write("lamp.ies", ies);
    w.write("flat.csv", csv);
    fs::create_directory(w.dir / "sub");
    const fs::path scene = w.write("reads.json", R"({
      "camera": {"eye": [0, 2, 4], "target": [0, 0, 0]}, "image": {"width": 8, "height": 6},
      "materials": {"m": {"diffuse": {"file": "flat.csv"}}},
      "objects": [{"shape": "mesh", "file": "tri.obj", "material": "m"}],
      "lights": [{"type": "goniometric", "position": [0, 1, 0], "ies": "sub/../lamp.ies"},
                 {"type": "mesh", "file": "tri.obj", "translate": [0, 3, 0], "intensity": 1, "visible": false}]
    })");
    const std::string render = "render " + quoted(scene) + " -o " + quoted(w.dir / "out.png") + " --quiet --stats ";
    struct Case {
        fs::path stats;
        std::string part;
    };
    const std::string s = scene.string();
    for (const Case& c : {Case{w.dir / "tri.obj", "is the mesh file " + (w.dir / "tri.obj").string() +
                                                      " that the scene reads (" + s + ": objects[0].file)"},
                          Case{w.dir / "sub" / ".." / "lamp.ies", "is the IES file " + (w.dir / "sub/../lamp.ies").string() +
                                                                       " that the scene reads (" + s + ": lights[0].ies)"},
                          Case{w.dir / "flat.csv", "is the spectrum file " + (w.dir / "flat.csv").string() +
                                                       " that the scene reads (" + s + ": materials.m.diffuse.file)"}}) {
        const CliResult r = run_glanz(render + quoted(c.stats));
        EXPECT_EQ(r.exit_code, 2) << c.stats << ": " << r.err;
        expect_contains(r.err, "--stats " + c.stats.string() + ": " + c.part);
    }
    EXPECT_EQ(read_bytes(w.dir / "tri.obj"), obj);
    EXPECT_EQ(read_bytes(w.dir / "lamp.ies"), ies);
    EXPECT_EQ(read_bytes(w.dir / "flat.csv"), csv);
    // The mesh light's file alone is checked too.
    const fs::path light_only = w.write("light.json", R"({"lights": [{"type": "mesh", "file": "tri.obj", "intensity": 1}]})");
    const CliResult r = run_glanz("render " + quoted(light_only) + " -o " + quoted(w.dir / "out.png") + " --quiet --stats " +
                                  quoted(w.dir / "tri.obj"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, "is the mesh file " + (w.dir / "tri.obj").string() + " that the scene reads (" +
                               light_only.string() + ": lights[0].file)");
    EXPECT_EQ(read_bytes(w.dir / "tri.obj"), obj);
    // Any other path is written.
    EXPECT_EQ(run_glanz(render + quoted(w.dir / "stats.json")).exit_code, 0);
    EXPECT_TRUE(fs::exists(w.dir / "stats.json"));
}

// No output of a command may replace a file it reads or another of its
// outputs: -o and the AOV files beside an 8-bit image against the scene's
// texture (also by another path to it), --stats against those AOV files, one
// scene's --stats against another scene of the command, merge's -o against a
// part, compare's --diff against a compared image. Each is an input error
// naming both before anything is written, and every file keeps its bytes.
TEST(Cli, OutputsMayNotReplaceAFileTheCommandReadsOrWrites) {
    const Workspace w;
    const fs::path tex = w.dir / "tex.png";
    ASSERT_EQ(run_glanz("render " + quoted(w.scene) + " -o " + quoted(tex) + " --quiet --set image.width=8 --set image.height=8").exit_code, 0);
    fs::create_symlink("tex.png", w.dir / "alias.png");
    const fs::path textured = w.write("textured.json", R"({
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "image": {"width": 16, "height": 12},
      "materials": {"t": {"diffuse_texture": "tex.png"}},
      "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "t"}],
      "lights": [{"type": "ambient", "intensity": 1}]
    })");
    const std::string texture = read_bytes(tex), scene = read_bytes(w.scene);
    const std::string reads_tex = ": is the texture file " + tex.string() + " that the scene reads (" + textured.string() + ": material t)";
    const std::string render = "render " + quoted(textured) + " --quiet ";
    struct Case {
        std::string args, message;
    };
    const fs::path out = w.dir / "out.png", normal = w.dir / "out.normal.png", albedo = w.dir / "out.albedo.png";
    fs::copy_file(tex, normal);
    const std::string side = read_bytes(normal);
    for (const Case& c : {
             Case{render + "-o " + quoted(tex), "-o " + tex.string() + reads_tex},
             Case{render + "-o " + quoted(w.dir / "alias.png"), "-o " + (w.dir / "alias.png").string() + reads_tex},
             Case{render + "-o " + quoted(out) + " --set 'materials.t.diffuse_texture=\"out.normal.png\"' --set 'output.aovs=[\"normal\"]'",
                  "-o " + out.string() + ": the AOV file " + normal.string() + ": is the texture file " + normal.string()},
             Case{render + "-o " + quoted(out) + " --set 'output.aovs=[\"albedo\"]' --stats " + quoted(albedo),
                  "--stats " + albedo.string() + ": is the AOV file " + albedo.string() + " of -o " + out.string()},
             // info -o refuses what render would (a farm asks it first).
             Case{"info " + quoted(textured) + " -o " + quoted(tex), "-o " + tex.string() + reads_tex},
             // glanz ies against its own IES file.
             Case{"ies " + quoted(tex) + " -o " + quoted(w.dir / "alias.png"),
                  "-o " + (w.dir / "alias.png").string() + ": is the IES file " + tex.string()},
         }) {
        const CliResult r = run_glanz(c.args);
        EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
        expect_contains(r.err, c.message);
    }
    EXPECT_EQ(read_bytes(tex), texture);
    EXPECT_EQ(read_bytes(normal), side);
    EXPECT_FALSE(fs::exists(out) || fs::exists(albedo));

    // Two scenes, a.json and aa.json: a's stats, a{stem}.json, would be aa.json.
    fs::create_directory(w.dir / "two");
    const fs::path a = w.dir / "two" / "a.json", aa = w.dir / "two" / "aa.json";
    fs::copy_file(w.scene, a);
    fs::copy_file(w.scene, aa);
    const CliResult two = run_glanz("render " + quoted(a) + " " + quoted(aa) + " --quiet -o " +
                                    quoted(w.dir / "two" / "{stem}.png") + " --stats " + quoted(w.dir / "two" / "a{stem}.json"));
    EXPECT_EQ(two.exit_code, 2) << two.err;
    expect_contains(two.err, "--stats " + aa.string() + ": is the scene file " + aa.string() + ", which this command renders too");
    EXPECT_EQ(read_bytes(aa), scene);

    // merge -o a part, compare --diff an image it reads.
    const fs::path p1 = w.dir / "p1.exr", p2 = w.dir / "p2.exr";
    ASSERT_EQ(run_glanz("render " + quoted(w.scene) + " --quiet -o " + quoted(p1) + " --region 0,0,20,30").exit_code, 0);
    ASSERT_EQ(run_glanz("render " + quoted(w.scene) + " --quiet -o " + quoted(p2) + " --region 20,0,40,30").exit_code, 0);
    const std::string part = read_bytes(p2);
    const CliResult merge = run_glanz("merge " + quoted(p1) + " " + quoted(p2) + " -o " + quoted(p2));
    EXPECT_EQ(merge.exit_code, 2) << merge.err;
    expect_contains(merge.err, "-o " + p2.string() + ": is the part " + p2.string());
    EXPECT_EQ(read_bytes(p2), part);
    for (const fs::path& diff : {tex, w.dir / "alias.png"}) {
        const CliResult compare = run_glanz("compare " + quoted(w.dir / "alias.png") + " " + quoted(tex) + " --diff " + quoted(diff));
        EXPECT_EQ(compare.exit_code, 2) << compare.err;
        expect_contains(compare.err, "--diff " + diff.string() + ": is ");
    }
    EXPECT_EQ(read_bytes(tex), texture);
    // Other names are written.
    EXPECT_EQ(run_glanz(render + "-o " + quoted(out) + " --set 'output.aovs=[\"albedo\"]' --stats " + quoted(w.dir / "s.json")).exit_code, 0);
    EXPECT_TRUE(fs::exists(out) && fs::exists(albedo) && fs::exists(w.dir / "s.json"));
}

// Each command prints its own usage for --help and -h, to standard output
// with status 0; the overview stays with `glanz --help`.
TEST(Cli, EachCommandHasItsOwnHelp) {
    struct Case {
        std::string command;
        std::vector<std::string> has, lacks;
    };
    const std::vector<Case> cases = {
        {"render", {"-o, --output", "--spp", "--shading", "--set", "--threads", "--stats", "--quiet", "{stem}", "--help"}, {"glanz ies"}},
        {"info", {"--spp", "--shading", "--set", "--json", "--help", "bounding box"}, {"--threads", "--stats", "--quiet"}},
        {"ies", {"-o, --output", "polar", "--help"}, {"--spp", "--set"}},
    };
    for (const Case& c : cases)
        for (const char* flag : {"--help", "-h"}) {
            const CliResult r = run_glanz(c.command + " " + flag);
            EXPECT_EQ(r.exit_code, 0) << c.command << " " << flag << ": " << r.err;
            EXPECT_EQ(r.err, "");
            EXPECT_EQ(r.out.rfind("Usage: glanz " + c.command + " ", 0), 0u) << r.out;
            for (const std::string& p : c.has) expect_contains(r.out, p);
            for (const std::string& p : c.lacks) EXPECT_EQ(r.out.find(p), std::string::npos) << c.command << ": " << p;
            // Help wins over whatever else is wrong on the line.
            EXPECT_EQ(run_glanz(c.command + " --frobnicate=1 " + flag).exit_code, 2);
            EXPECT_EQ(run_glanz(c.command + " x.json " + flag).exit_code, 0);
        }
    const CliResult overview = run_glanz("--help");
    EXPECT_EQ(overview.out.rfind("glanz - ", 0), 0u);
    expect_contains(overview.out, "glanz COMMAND --help");
    EXPECT_EQ(run_glanz("help render").out, run_glanz("render --help").out);
    // A bad option points at the command's usage.
    expect_contains(run_glanz("info x.json --threads 2").err, "Run 'glanz info --help' for usage.");
}

// The tools' --help prints their usage with status 0 and touches nothing
// (tcs_chart took it as its output folder).
TEST(Cli, ToolsHaveHelp) {
    for (const char* exe : {BENCH_EXE, TCS_CHART_EXE}) {
        const TempDir dir;
        const std::string name = fs::path(exe).filename().string();
        for (const char* flag : {"--help", "-h"}) {
            const std::string cmd = "cd " + quoted(dir.path()) + " && '" + exe + "' " + flag + " >out.txt 2>err.txt";
            const int status = std::system(cmd.c_str());
            EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << name << " " << flag;
            expect_contains(read_bytes(dir / "out.txt"), "usage: " + name);
            EXPECT_EQ(read_bytes(dir / "err.txt"), "");
            EXPECT_EQ(listing(dir.path()), (std::set<std::string>{"out.txt", "err.txt"}));
        }
    }
}

// --opt=value for every option with a value, and -oFILE, give the image
// and stats of the spaced form.
TEST(Cli, OptionValuesAfterAnEqualsSign) {
    const Workspace w;
    const std::string s = quoted(w.scene);
    const fs::path a = w.dir / "a.exr", b = w.dir / "b.exr", c = w.dir / "c.exr";
    const CliResult spaced = run_glanz("render " + s + " --quiet -o " + quoted(a) + " --spp 4 --threads 2 --set image.width=24 " +
                                       "--shading gouraud --stats -");
    ASSERT_EQ(spaced.exit_code, 0) << spaced.err;
    const CliResult equals = run_glanz("render " + s + " --quiet --output=" + quoted(b) + " --spp=4 --threads=2 " +
                                       "--set=image.width=24 --shading=gouraud --stats=-");
    ASSERT_EQ(equals.exit_code, 0) << equals.err;
    ASSERT_EQ(run_glanz("render " + s + " --quiet -o" + quoted(c) + " --spp=4 --set=image.width=24 --shading=gouraud").exit_code, 0);
    const nlohmann::json js = nlohmann::json::parse(equals.out);
    EXPECT_EQ(js["spp"], 4);
    EXPECT_EQ(js["threads"], 2);
    EXPECT_EQ(js["width"], 24);
    EXPECT_EQ(js["vertex_evaluations"], nlohmann::json::parse(spaced.out)["vertex_evaluations"]);
    EXPECT_GT(js["vertex_evaluations"].get<double>(), 0);  // Gouraud: lit at the vertices
    int ca = 0, cb = 0, cc = 0;
    const std::vector<float> pa = read_exr_pixels(a, ca), pb = read_exr_pixels(b, cb), pc = read_exr_pixels(c, cc);
    ASSERT_EQ(pa.size(), std::size_t(24 * 30 * 3));
    EXPECT_TRUE(pa == pb);
    EXPECT_TRUE(pa == pc);
    // A flag without a value takes none; a value-less option still needs one.
    struct Case {
        std::string args, part;
    };
    for (const Case& k : {Case{"--quiet=1", "--quiet takes no value"}, Case{"--spp=", "--spp: the value is empty"},
                          Case{"--threads=0", "--threads: expected an integer in [1, 4096]"},
                          Case{"--shading=toon", "--shading: expected flat, gouraud or phong, got \"toon\""},
                          Case{"--output=" + quoted(b), "--output given twice"}, Case{"--sett=x=1", "unknown option \"--sett=x=1\""}}) {
        const CliResult r = run_glanz("render " + s + " -o " + quoted(a) + " " + k.args);
        EXPECT_EQ(r.exit_code, 2) << k.args;
        expect_contains(r.err, k.part);
    }
    // After "--" every argument is a scene, even one that starts with '-'.
    fs::copy_file(w.scene, w.dir / "-x.json");
    const CliResult dash = run_glanz("render -o " + quoted(w.dir / "d.png") + " --quiet -- " + quoted(w.dir / "-x.json"));
    EXPECT_EQ(dash.exit_code, 0) << dash.err;
    EXPECT_TRUE(fs::exists(w.dir / "d.png"));
}

// Both spellings of a JSON path reach the same value, and an index equal to
// a list's length appends to it.
TEST(Cli, SetAcceptsBothPathSpellingsAndAppends) {
    const Workspace w;
    std::vector<std::vector<float>> images;
    for (const char* set : {"'lights[1].intensity=3'", "lights.1.intensity=3", "'lights[1].position[1]=2' --set lights.1.intensity=3"}) {
        const fs::path out = w.dir / ("p" + std::to_string(images.size()) + ".exr");
        const CliResult r = run_glanz("render " + quoted(w.scene) + " --quiet -o " + quoted(out) + " --set " + set);
        ASSERT_EQ(r.exit_code, 0) << set << ": " << r.err;
        int ch = 0;
        images.push_back(read_exr_pixels(out, ch));
    }
    EXPECT_TRUE(images[0] == images[1]);
    EXPECT_FALSE(images[0] == images[2]);  // the light moved
    CliResult r = run_glanz("info " + quoted(w.scene) + " --set 'lights[3]={\"type\": \"directional\", \"direction\": [0, -1, 0]}'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_contains(r.out, "1 ambient, 1 point, 1 directional, 1 spot");
    r = run_glanz("info " + quoted(w.scene) + " --set 'lights[4].type=point'");
    EXPECT_EQ(r.exit_code, 2);
    expect_contains(r.err, "--set lights[4].type=point: lights has 3 entries, no index 4 (3 appends)");
}

// An error in a value that --set, --spp or --shading put there names the
// option, and the scene it was applied to; the scene's own errors name
// the file, whatever else was set.
TEST(Cli, ErrorsInOptionValuesNameTheOption) {
    const Workspace w;
    const std::string s = w.scene.string();
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {"--set 'lights[2].cutoff=200'", "glanz: error: --set lights[2].cutoff=200 on " + s + ": lights[2].cutoff: must be in (0, 90], got 200\n"},
        {"--set lights.2.cutoff=200", "glanz: error: --set lights.2.cutoff=200 on " + s + ": lights[2].cutoff: must be in (0, 90], got 200\n"},
        {"--set 'lights[2]={\"type\": \"spot\"}'",
         "glanz: error: --set lights[2]={\"type\": \"spot\"} on " + s + ": lights[2]: missing required key \"position\"\n"},
        {"--set 'lights[1]={\"type\": \"point\", \"position\": [0, 1, \"x\"]}'",
         "glanz: error: --set lights[1]={\"type\": \"point\", \"position\": [0, 1, \"x\"]} on " + s +
             ": lights[1].position[2]: must be a number, got \"x\"\n"},
        {"--set 'lights[1].color=1'", "glanz: error: --set lights[1].color=1 on " + s + ": lights[1].color: unknown key (expected one of: "},
        {"--set 'shading={\"algorithm\": \"gouraud\", \"interpolation\": \"screen\"}' --shading phong",
         "glanz: error: --shading phong on " + s + ": shading.interpolation: is an option of Gouraud shading\n"},
        {"--set objects.1.file=missing.obj --set 'objects[1].shape=mesh'", "glanz: error: --set objects.1.file=missing.obj on " + s + ": objects[1].file: "},
        // The entries and members an option creates are its own.
        {"--set 'lights[3].intensity=1'", "glanz: error: --set lights[3].intensity=1 on " + s + ": lights[3]: missing required key \"type\"\n"},
        {"--set a.b.c=1", "glanz: error: --set a.b.c=1 on " + s + ": a: unknown key (expected one of: "},
        // An error of two values names the options that set either.
        {"--set camera.target=[0,1.5,5]", "glanz: error: --set camera.target=[0,1.5,5] on " + s + ": camera: eye and target must differ\n"},
        {"--set 'output.aovs=[\"window_depth\"]'",
         "glanz: error: --set output.aovs=[\"window_depth\"] on " + s + ": camera: the window_depth AOV needs camera.near (and camera.far)\n"},
        {"--set camera.near=5 --set camera.far=2",
         "glanz: error: --set camera.far=2, --set camera.near=5 on " + s + ": camera.far: must be greater than camera.near (5), got 2\n"},
    };
    for (const Case& c : cases) {
        const CliResult r = run_glanz("info " + quoted(w.scene) + " " + c.args);
        EXPECT_EQ(r.exit_code, 2) << c.args;
        EXPECT_EQ(r.err.substr(0, c.message.size()), c.message) << c.args;
    }
    // A check after loading names the option too.
    const CliResult region = run_glanz("render " + quoted(w.scene) + " -o " + quoted(w.dir / "part.exr") +
                                       " --region 0,0,4,4 --target-error 0.05");
    EXPECT_EQ(region.exit_code, 2);
    EXPECT_EQ(region.err, "glanz: error: --region: not supported with a target error (--target-error 0.05 on " + s +
                              ": image.target_error): the rounds stop on the whole image's error\n");
        // The file's own error, with an unrelated --set.
    const fs::path bad = w.write("cutoff.json", R"({"lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 120}]})");
    const CliResult r = run_glanz("info " + quoted(bad) + " --set image.width=8 --spp 4 --shading flat");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "glanz: error: " + bad.string() + ": lights[0].cutoff: must be in (0, 90], got 120\n");
}

// Several scenes in one call: each image as its own call makes it; a
// failure is reported, the later scenes still render, and the status is
// the first failure's. Without {stem} in -o several scenes are refused.
TEST(Cli, SeveralScenesInOneCall) {
    const Workspace w;
    const fs::path a = w.write("a.json", good_scene);
    std::string other = good_scene;
    other.replace(other.find("\"height\": 30}"), 13, "\"height\": 30, \"background\": 0.25}");
    const fs::path b = w.write("b.json", other);
    const fs::path bad = w.write("bad.json", R"({"image": {"spp": 2}})");
    fs::create_directory(w.dir / "one");
    fs::create_directory(w.dir / "all");
    for (const fs::path& p : {a, b})
        ASSERT_EQ(run_glanz("render " + quoted(p) + " --quiet -o " + quoted(w.dir / "one" / (p.stem().string() + ".png"))).exit_code, 0);
    CliResult r = run_glanz("render " + quoted(a) + " " + quoted(b) + " --quiet -o " + quoted(w.dir / "all" / "{stem}.png") +
                            " --stats " + quoted(w.dir / "all" / "{stem}.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(listing(w.dir / "all"), (std::set<std::string>{"a.png", "b.png", "a.json", "b.json"}));
    for (const char* n : {"a.png", "b.png"}) EXPECT_TRUE(read_bytes(w.dir / "all" / n) == read_bytes(w.dir / "one" / n)) << n;
    EXPECT_FALSE(read_bytes(w.dir / "all" / "a.png") == read_bytes(w.dir / "all" / "b.png"));
    fs::remove_all(w.dir / "all");
    fs::create_directory(w.dir / "all");
    r = run_glanz("render " + quoted(a) + " " + quoted(bad) + " " + quoted(b) + " --quiet -o " + quoted(w.dir / "all" / "{stem}.png"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "glanz: error: " + bad.string() + ": image.spp: must be a square number (n·n stratified samples), got 2\n");
    EXPECT_EQ(listing(w.dir / "all"), (std::set<std::string>{"a.png", "b.png"}));
    struct Case {
        std::string args, message;
    };
    const std::string out = quoted(w.dir / "x.png");
    for (const Case& c : {Case{"-o " + out, "glanz: -o " + (w.dir / "x.png").string() + ": with 2 scenes the name must contain {stem}\n"},
                          Case{"-o " + quoted(w.dir / "{stem}.png") + " --stats " + quoted(w.dir / "s.json"), "with 2 scenes the name must contain {stem} (or be '-')"},
                          Case{"-o " + quoted(w.dir / "x{stem}.png") + " " + quoted(w.dir / "all" / "a.json"), "would both write"}}) {
        r = run_glanz("render " + quoted(a) + " " + quoted(b) + " --quiet " + c.args);
        EXPECT_EQ(r.exit_code, 2) << c.args;
        expect_contains(r.err, c.message);
    }
    EXPECT_FALSE(fs::exists(w.dir / "x.png"));
}

// info states the camera, the bounding box in world coordinates, the
// colour mode with its wavelengths and passes, the tone map and each area
// light's sampling.
TEST(Cli, InfoShowsCostAndFraming) {
    const Workspace w;
    CliResult r = run_glanz("info " + quoted(w.scene));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The horizontal field of view: 2·atan(tan(20°)·4/3) = 51.774°.
    expect_contains(r.out, "camera:     perspective, eye [0, 1.5, 5], target [0, 0.5, 0], up [0, 1, 0], fovy 40 deg "
                           "(horizontal 51.774), 40x30 pixels\n");
    // The exact sphere reaches x = −1.5, the tessellated one x = 1.5 (a
    // vertex at u = 0), the poles y = 0 and 1, the equator z = ±0.5.
    expect_contains(r.out, "bounds:     [-1.5, 0, -0.5] to [1.5, 1, 0.5], size [3, 1, 1]\n");
    expect_contains(r.out, "color:      RGB\n");
    expect_contains(r.out, "tonemap:    clamp");
    // Moved by 1000: the exact sphere spans x in [998.5, 999.5]; the box starts at −0.3.
    r = run_glanz("info " + quoted(w.scene) + " --set objects.0.translate=[1000,0,0] --set output.tonemap=preserve-hue");
    expect_contains(r.out, "bounds:     [-0.3, 0, -0.5] to [999.5, 1, 0.5], size [999.8, 1, 1]\n");
    expect_contains(r.out, "tonemap:    preserve-hue");
    r = run_glanz("info " + quoted(w.scene) + " --set output.tonemap=filmic");
    expect_contains(r.out, "tonemap:    filmic (PNG, JPEG, TIFF; EXR is linear)\n");
    // (830 − 360)/5 + 1 = 95 wavelengths in groups of 16: 6 passes; 48 in 3 at 10 nm.
    r = run_glanz("info " + quoted(w.scene) + " --set color=spectral");
    expect_contains(r.out, "color:      spectral, 95 wavelengths per sample (5 nm bins), 6 passes per camera ray");
    r = run_glanz("info " + quoted(w.scene) + " --set 'color={\"mode\": \"spectral\", \"wavelengths\": {\"bins\": 10}}'");
    expect_contains(r.out, "48 wavelengths per sample (10 nm bins), 3 passes");
    r = run_glanz("info " + quoted(w.scene) + " --set 'color={\"mode\": \"spectral\", \"wavelengths\": {\"stratified\": 8, \"seed\": 3}}'");
    expect_contains(r.out, "spectral, 8 stratified wavelengths per sample (seed 3), 1 pass per camera ray");
    r = run_glanz("info " + quoted(w.scene) + " --set camera.type=orthographic --set camera.height=3 " +
                  "--set 'lights[3]={\"type\": \"quad\", \"corner\": [0, 3, 0], \"edge1\": [1, 0, 0], \"edge2\": [0, 0, 1], "
                  "\"intensity\": 1, \"samples\": 10, \"sampling\": \"stratified\"}' " +
                  "--set 'lights[4]={\"type\": \"disk\", \"center\": [0, 3, 0], \"normal\": [0, -1, 0], \"radius\": 1, "
                  "\"intensity\": 1, \"samples\": 8, \"sampling\": \"solid-angle\", \"shadows\": false}'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_contains(r.out, "orthographic, eye [0, 1.5, 5], target [0, 0.5, 0], up [0, 1, 0], view 4 x 3, 40x30 pixels");
    // ⌈√10⌉ = 4: a 4×4 grid.
    expect_contains(r.out, "  lights[3]: quad, stratified, 10 samples (taken as 4x4 = 16)\n");
    expect_contains(r.out, "  lights[4]: disk, solid-angle, 8 samples, no shadows\n");
}

// `glanz info --json` holds what the text says, as numbers: the text is
// made from it (render/plan_info.h), line for line, for the same scene and
// options, here with an area light, spectral colour, a tone map, adaptive
// sampling and a warning.
TEST(Cli, InfoJsonIsWhatTheTextSays) {
    const Workspace w;
    // (A render refuses a target error in spectral mode, and so does info:
    // the adaptive line is checked below without the spectral colour.)
    const std::string options =
        " --shading flat --set output.tonemap=filmic --set image.spp=4 "
        "--set 'color={\"mode\": \"spectral\", \"wavelengths\": {\"stratified\": 8, \"seed\": 3}}' "
        "--set 'lights[3]={\"type\": \"quad\", \"corner\": [0, 3, 0], \"edge1\": [1, 0, 0], \"edge2\": [0, 0, 1], "
        "\"intensity\": 1, \"samples\": 10, \"sampling\": \"stratified\"}'";
    // The text and the JSON of `info` for the same options: the text is
    // info_text of the JSON.
    auto info_of = [&](const std::string& with, std::string& text) {
        const CliResult t = run_glanz("info " + quoted(w.scene) + with);
        const CliResult json = run_glanz("info " + quoted(w.scene) + with + " --json");
        EXPECT_EQ(t.exit_code, 0) << t.err;
        EXPECT_EQ(json.exit_code, 0) << json.err;
        const nlohmann::ordered_json j = nlohmann::ordered_json::parse(json.out);
        EXPECT_EQ(glanz::info_text(j), t.out);
        text = t.out;
        return j;
    };
    std::string text;
    const nlohmann::ordered_json j = info_of(options, text);
    ASSERT_FALSE(HasFailure());
    EXPECT_EQ(j["image"]["width"], 40);
    EXPECT_EQ(j["image"]["samples_at"], "jittered strata");
    EXPECT_EQ(j["adaptive"], false);
    EXPECT_EQ(j["tonemap"], "filmic");
    EXPECT_EQ(j["color"]["mode"], "spectral");
    EXPECT_EQ(j["color"]["wavelengths"], 8);
    EXPECT_EQ(j["color"]["stratified_seed"], 3);
    EXPECT_EQ(j["camera"]["type"], "perspective");
    // 2·atan(tan(20°)·4/3) = 51.774°, as in InfoShowsCostAndFraming.
    EXPECT_NEAR(j["camera"]["horizontal_fovy"].get<double>(), 51.774, 5e-4);
    EXPECT_EQ(j["bounds"]["min"], nlohmann::ordered_json::parse("[-1.5, 0.0, -0.5]"));
    EXPECT_EQ(j["bounds"]["max"], nlohmann::ordered_json::parse("[1.5, 3.0, 1.0]"));  // the quad light's corner
    ASSERT_EQ(j["area_lights"].size(), 1u);
    EXPECT_EQ(j["area_lights"][0]["light"], 3);
    EXPECT_EQ(j["area_lights"][0]["grid"], 4);  // ⌈√10⌉
    EXPECT_EQ(j["conventions"], "glanz");
    ASSERT_FALSE(j["warnings"].empty());
    expect_contains(j["warnings"][0].get<std::string>(), "changes nothing on exact spheres");
    expect_contains(text, "warning:    " + j["warnings"][0].get<std::string>());
    EXPECT_EQ(run_glanz("info " + quoted(w.scene) + " --json=1").exit_code, 2);
    // Adaptive sampling, in RGB.
    std::string adaptive_text;
    EXPECT_EQ(info_of(" --set image.target_error=0.02 --set image.spp=4", adaptive_text)["adaptive"]["target_error"], 0.02);
    // A path that is not UTF-8 still gives JSON text, the byte as U+FFFD.
    const fs::path latin1 = w.write("sc\xe9ne.json", good_scene);
    const CliResult odd = run_glanz("info " + quoted(latin1) + " --json");
    ASSERT_EQ(odd.exit_code, 0) << odd.err;
    expect_contains(nlohmann::ordered_json::parse(odd.out)["scene"].get<std::string>(), "sc\xef\xbf\xbdne.json");
}

// A silent no-op gets one warning: flat or Gouraud shading on exact
// spheres, and a mesh file's texture maps (once per file).
TEST(Cli, SilentNoOpsAreWarnedOnce) {
    const Workspace w;
    auto count = [](const std::string& text, const std::string& part) {
        int n = 0;
        for (auto k = text.find(part); k != std::string::npos; k = text.find(part, k + 1)) ++n;
        return n;
    };
    const std::string two_exact = " --set 'objects[3]={\"shape\": \"sphere\", \"exact\": true, \"center\": [0, 2, 0]}'";
    CliResult r = run_glanz("info " + quoted(w.scene) + " --shading flat" + two_exact);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.out, "changes nothing on exact spheres"), 1) << r.out;
    expect_contains(r.out, "objects[0]: flat shading (--shading flat) changes nothing on exact spheres");
    r = run_glanz("info " + quoted(w.scene) + " --set shading=gouraud");
    EXPECT_EQ(count(r.out, "gouraud shading (--set shading=gouraud) changes nothing on exact spheres"), 1) << r.out;
    r = run_glanz("render " + quoted(w.scene) + " -o " + quoted(w.dir / "o.png") + " --shading gouraud");
    EXPECT_EQ(count(r.err, "glanz: warning: " + w.scene.string() + ": objects[0]: gouraud shading"), 1) << r.err;
    for (const char* quiet : {"--shading phong", "--shading flat --set objects.0.exact=false"})
        EXPECT_EQ(count(run_glanz("info " + quoted(w.scene) + " " + quiet).out, "exact spheres:"), 0) << quiet;

    w.write("tri.obj", "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl wood\nf 1 2 3\n");
    w.write("tri.mtl", "newmtl wood\nKd 0.5 0.3 0.1\nmap_Ks wood.png\n");
    const fs::path scene = w.write("tex.json", R"({"objects": [{"shape": "mesh", "file": "tri.obj"},
        {"shape": "mesh", "file": "tri.obj", "translate": [2, 0, 0]}]})");
    r = run_glanz("info " + quoted(scene));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.out, "texture maps are not applied"), 1) << r.out;
    expect_contains(r.out, (w.dir / "tri.obj").string() + ": texture maps are not applied (glanz applies diffuse colour "
                                                         "maps only): material tri.obj:wood (Specular wood.png)");
    // The object's own material replaces the file's: nothing is dropped.
    r = run_glanz("info " + quoted(scene) + " --set 'materials={\"m\": {}}' --set objects.0.material=m --set objects.1.material=m");
    EXPECT_EQ(count(r.out, "texture"), 0) << r.out;
    // A glTF's baseColorTexture, as Assimp reports it, is applied: nothing to warn about.
    const fs::path gltf = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
    if (!fs::exists(gltf)) GTEST_SKIP() << gltf << " is not installed (assimp-testmodels)";
    const fs::path g = w.write("gltf.json", R"({"objects": [{"shape": "mesh", "file": ")" + gltf.string() + R"("}]})");
    r = run_glanz("info " + quoted(g));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.out, "texture maps are not applied"), 0) << r.out;
}

// glanz links neither Assimp nor libdraco (their loading would cost each
// start-up): a file only they read is imported in the helper glanz-import,
// and without it (GLANZ_IMPORT_HELPER empty or not a program) it is an input
// error naming the file, exit 2. glanz's own readers (PLY, OBJ) and glTF's
// go ahead in-process, glTF with the warning that the safety net is gone.
TEST(Cli, ThirdPartyImportersRunOnlyInTheHelper) {
    const Workspace w;
    w.write("tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    w.write("tri.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const fs::path off = w.write("off.json", R"({"objects": [{"shape": "mesh", "file": "tri.off"}]})");
    const fs::path ply = w.write("ply.json", R"({"objects": [{"shape": "mesh", "file": "tri.ply"}]})");
    for (const char* env : {"GLANZ_IMPORT_HELPER=", "GLANZ_IMPORT_HELPER=/nonexistent/glanz-import"}) {
        CliResult r = run_program(GLANZ_EXE, "info " + quoted(off), env);
        EXPECT_EQ(r.exit_code, 2) << env;
        EXPECT_EQ(r.err, "glanz: error: " + off.string() +
                             ": objects[0].file: cannot import mesh " + (w.dir / "tri.off").string() +
                             ": glanz reads this format only in its import helper "
                             "glanz-import, which is not beside the program (nor in its build tree)\n")
            << env;
        r = run_program(GLANZ_EXE, "info " + quoted(ply), env);
        EXPECT_EQ(r.exit_code, 0) << env << ": " << r.err;
        EXPECT_EQ(r.err, "") << env;
        expect_contains(r.out, "1 triangle");
    }
    // The helper named, or found in the build tree.
    for (const std::string& env : {std::string(), "GLANZ_IMPORT_HELPER=" + quoted(fs::path(GLANZ_EXE).parent_path() / "glanz-import")}) {
        const CliResult r = run_program(GLANZ_EXE, "info " + quoted(off), env);
        EXPECT_EQ(r.exit_code, 0) << env << ": " << r.err;
        expect_contains(r.out, "1 triangle");
    }
    const fs::path draco = "/usr/share/assimp/models/glTF2/draco/2CylinderEngine.gltf";
    const fs::path box = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
    if (!fs::exists(draco) || !fs::exists(box)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const fs::path d = w.write("draco.json", R"({"objects": [{"shape": "gltf", "file": ")" + draco.string() + R"("}]})");
    const fs::path b = w.write("box.json", R"({"objects": [{"shape": "gltf", "file": ")" + box.string() + R"("}]})");
    const std::string warning = "glanz: warning: glanz-import not found; meshes are imported in-process\n";
    CliResult r = run_program(GLANZ_EXE, "info " + quoted(d), "GLANZ_IMPORT_HELPER=");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, warning + "glanz: error: " + d.string() + ": objects[0].file: glTF " + draco.string() +
                         ": meshes[23].primitives[0].extensions.KHR_draco_mesh_compression: Draco-compressed geometry is "
                         "decoded only in glanz's import helper glanz-import, which did not run\n");
    r = run_glanz("info " + quoted(d));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    r = run_program(GLANZ_EXE, "info " + quoted(b), "GLANZ_IMPORT_HELPER=");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, warning);
}
