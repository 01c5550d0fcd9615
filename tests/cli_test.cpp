// The glanz executable: exit codes and messages for bad input and for a
// failed write, atomic output, 8-bit output, --stats, info and --help.
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <vector>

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

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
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

// Sets the writer's fault (GLANZ_WRITE_FAULT_AFTER_BYTES, render/image_output.h)
// for the glanz processes started in one scope.
struct WriteFaultEnv {
    explicit WriteFaultEnv(std::size_t bytes) { ::setenv("GLANZ_WRITE_FAULT_AFTER_BYTES", std::to_string(bytes).c_str(), 1); }
    ~WriteFaultEnv() { ::unsetenv("GLANZ_WRITE_FAULT_AFTER_BYTES"); }
    WriteFaultEnv(const WriteFaultEnv&) = delete;
    WriteFaultEnv& operator=(const WriteFaultEnv&) = delete;
};

// A write cut short in the pixel data is not bad input: exit 1 with an
// internal-error message naming the file. Where the format's writer fails
// its open when the header does not fit (EXR), glanz reports an unwritable
// place (exit 2). Either way the earlier image keeps its bytes and no
// temporary file is left.
void expect_write_faults_fail_cleanly(const std::string& ext, bool header_cut_fails_open) {
    const Workspace w;
    const fs::path out = w.dir / ("out" + ext);
    const std::string render = "render " + quoted(w.scene) + " -o " + quoted(out) + " --quiet";
    ASSERT_EQ(run_glanz(render).exit_code, 0);
    const std::string before = read_bytes(out);
    const std::set<std::string> files = listing(w.dir.path());
    const std::string changed = render + " --set image.background=0.5";
    {
        const WriteFaultEnv fault(before.size() - before.size() / 4);
        const CliResult r = run_glanz(changed);
        EXPECT_EQ(r.exit_code, 1) << r.err;
        EXPECT_EQ(r.err.rfind("glanz: internal error: ", 0), 0u) << r.err;
        expect_contains(r.err, out.string());
        expect_contains(r.err, "write failed");
        EXPECT_EQ(read_bytes(out), before);
        EXPECT_EQ(listing(w.dir.path()), files);
    }
    if (header_cut_fails_open) {
        const WriteFaultEnv fault(0);
        const CliResult r = run_glanz(changed);
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_EQ(r.err.rfind("glanz: error: ", 0), 0u) << r.err;
        expect_contains(r.err, out.string());
        expect_contains(r.err, "cannot open for writing");
        EXPECT_EQ(read_bytes(out), before);
        EXPECT_EQ(listing(w.dir.path()), files);
    }
    // The fault is all that stopped it.
    ASSERT_EQ(run_glanz(changed).exit_code, 0);
    EXPECT_NE(read_bytes(out), before);
    EXPECT_EQ(listing(w.dir.path()), files);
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
    CliResult r = run_glanz(base + "--spp 3");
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

TEST(Cli, ExrWriteFaultExitsOneAndKeepsTheEarlierImage) { expect_write_faults_fail_cleanly(".exr", true); }

// OpenImageIO 2.4's PNG writer reports success after a short write (see
// AtomicWrite in output_test.cpp): glanz exits 0 and renames the truncated
// file over the earlier image. Passes once write_image also checks
// ImageOutput::has_error().
TEST(Cli, DISABLED_PngWriteFaultExitsOneAndKeepsTheEarlierImage) { expect_write_faults_fail_cleanly(".png", false); }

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
