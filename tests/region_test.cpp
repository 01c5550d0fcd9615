// Regions of the image and their merge: a region's pixels are the same
// pixels of the whole render, bit for bit, in every layer (RGB and spectral,
// each shading algorithm, area lights, jittered samples, windows that cut
// the tiles); `glanz merge` assembles parts into the whole EXR or PNG and
// refuses sets that do not make one image.
#include "render/merge.h"
#include "render/spectral.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <xmmintrin.h>

#include <cstring>

using namespace glanz;
using namespace glanz::test;

namespace {

const char* every_aov = R"(["depth", "normal", "position", "albedo", "object", "lights"])";

// 64×48 (4×3 tiles): tessellated spheres (vertex lighting for flat and
// Gouraud), an exact sphere and a floor, lit by an ambient, a point, a quad
// light (stratified: jittered per pixel sample) and a disk light (Sobol), with
// every AOV. `shading` is the top-level shading; `per_object` gives the
// spheres flat, Gouraud with vertex shadows, and Phong.
std::string scene_text(const std::string& shading, bool per_object, int spp) {
    const auto obj_shading = [&](const char* s) { return per_object ? std::string(R"(, "shading": )") + s : ""; };
    return R"({
  "camera": {"eye": [0, 1.5, 5], "target": [0, 0.5, 0], "fovy": 40},
  "image": {"width": 64, "height": 48, "spp": )" + std::to_string(spp) + R"(},
  "shading": ")" + shading + R"(",
  "output": {"aovs": )" + every_aov + R"(},
  "materials": {"m": {"diffuse": [0.8, 0.6, 0.4], "specular": 0.5, "shininess": 20}},
  "objects": [
    {"shape": "sphere", "center": [-1.2, 0.5, 0], "radius": 0.5, "segments": [10, 5], "material": "m")" +
           obj_shading(R"("flat")") + R"(},
    {"shape": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "segments": [12, 6], "material": "m")" +
           obj_shading(R"({"algorithm": "gouraud", "vertex_shadows": true})") + R"(},
    {"shape": "sphere", "center": [1.2, 0.5, 0], "radius": 0.5, "segments": [16, 8], "material": "m")" +
           obj_shading(R"("phong")") + R"(},
    {"shape": "sphere", "center": [0.6, 1.4, -0.8], "radius": 0.3, "exact": true, "material": "m"},
    {"shape": "quad", "corner": [-4, 0, 3], "edge1": [8, 0, 0], "edge2": [0, 0, -6], "material": "m"}
  ],
  "lights": [
    {"type": "ambient", "intensity": 0.05},
    {"type": "point", "position": [2, 4, 3], "intensity": 12},
    {"type": "quad", "corner": [-1, 2.5, -0.5], "edge1": [1, 0, 0], "edge2": [0, 0, 1], "intensity": 10,
     "samples": 4, "sampling": "stratified"},
    {"type": "disk", "center": [1.5, 2, 1], "normal": [0, -1, 0], "radius": 0.4, "intensity": 6,
     "samples": 4, "sampling": "sobol"}
  ]
})";
}

// Windows that cut tiles and blocks anywhere, one that is a tile, a pixel
// in the corner, a row and a column.
const std::vector<PixelWindow> windows = {
    {5, 3, 37, 29}, {16, 16, 32, 32}, {63, 47, 64, 48}, {0, 17, 64, 18}, {31, 0, 33, 48}, {1, 1, 63, 47}};

Film render_window(const Scene& scene, std::optional<PixelWindow> window, RenderStats& stats) {
    const unsigned int mxcsr = _mm_getcsr();
    const Accel accel(scene, accel_options(scene));
    const Plan plan = make_plan(scene);
    RenderOptions ro;
    ro.window = window;
    Film film = scene.spectral ? render_spectral(scene, accel, plan, ro, stats) : render(scene, accel, plan, ro, stats);
    _mm_setcsr(mxcsr);
    return film;
}

// The bits of a layer's values, so that equality is of the bits (0 and −0
// differ, and a NaN would not equal itself).
template <class T>
bool same_bits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// Counts the pixels of `part` (the window w) that differ from the full
// film's in some layer, reporting the first of each layer.
template <class Layer>
int differing(const char* name, const Layer& full, const Layer& part, const Film& ff, const Film& pf,
              const PixelWindow& w) {
    if (full.size() != ff.color.size() || part.size() != pf.color.size()) {
        ADD_FAILURE() << name << ": layer sizes " << full.size() << ", " << part.size();
        return 1;
    }
    int bad = 0;
    for (int y = w.y0; y < w.y1; ++y)
        for (int x = w.x0; x < w.x1; ++x)
            if (!same_bits(full[ff.index(x, y)], part[pf.index(x - w.x0, y - w.y0)]) && bad++ == 0)
                ADD_FAILURE() << name << " differs first at pixel " << x << "," << y;
    return bad;
}

void expect_region_equals_full(const Scene& scene, const std::string& what) {
    RenderStats full_stats;
    const Film full = render_window(scene, std::nullopt, full_stats);
    ASSERT_FALSE(full.lights.empty());
    for (const PixelWindow& w : windows) {
        SCOPED_TRACE(what + ", window " + std::to_string(w.x0) + "," + std::to_string(w.y0) + "," +
                     std::to_string(w.x1) + "," + std::to_string(w.y1));
        RenderStats st;
        const Film part = render_window(scene, w, st);
        ASSERT_EQ(part.width, w.width());
        ASSERT_EQ(part.height, w.height());
        EXPECT_EQ(part.x0, w.x0);
        EXPECT_EQ(part.y0, w.y0);
        EXPECT_EQ(part.display_width(), 64);
        EXPECT_EQ(part.display_height(), 48);
        // Only the window's samples are traced.
        EXPECT_EQ(st.primary_rays, std::uint64_t(w.width()) * std::uint64_t(w.height()) * std::uint64_t(scene.image.spp));
        int bad = differing("colour", full.color, part.color, full, part, w);
        bad += differing("depth", full.depth, part.depth, full, part, w);
        bad += differing("normal", full.normal, part.normal, full, part, w);
        bad += differing("position", full.position, part.position, full, part, w);
        bad += differing("albedo", full.albedo, part.albedo, full, part, w);
        bad += differing("object", full.object, part.object, full, part, w);
        ASSERT_EQ(part.lights.size(), full.lights.size());
        for (std::size_t j = 0; j < full.lights.size(); ++j)
            bad += differing(("light" + std::to_string(j)).c_str(), full.lights[j], part.lights[j], full, part, w);
        EXPECT_EQ(bad, 0);
    }
}

}  // namespace

TEST(Region, RgbRegionsEqualTheFullRenderForEveryShadingAlgorithm) {
    expect_region_equals_full(scene_from_json(scene_text("phong", true, 4)), "per-object shading, spp 4");
    for (const char* alg : {"flat", "gouraud", "phong"})
        expect_region_equals_full(scene_from_json(scene_text(alg, false, 4)), std::string(alg) + ", spp 4");
    // One sample (the pixel centre) and a 3×3 jittered grid.
    expect_region_equals_full(scene_from_json(scene_text("phong", true, 1)), "spp 1");
    expect_region_equals_full(scene_from_json(scene_text("gouraud", false, 9)), "gouraud, spp 9");
}

TEST(Region, SpectralRegionsEqualTheFullRender) {
    // Stratified wavelengths (each pixel sample its own) and the bins.
    for (const char* color : {R"({"mode": "spectral", "wavelengths": {"stratified": 4, "seed": 3}})",
                              R"({"mode": "spectral", "wavelengths": {"bins": 10}})"}) {
        LoadOptions o;
        o.overrides = {std::string("color=") + color};
        expect_region_equals_full(scene_from_json(scene_text("phong", true, 4), o), color);
        o.shading = ShadingAlgorithm::gouraud;
        expect_region_equals_full(scene_from_json(scene_text("phong", false, 4), o), std::string(color) + " gouraud");
    }
    for (const char* name : {"cornell_blackbody.json", "tcs_chart_f11.json"}) {
        LoadOptions o;
        o.overrides = {"image.width=64", "image.height=48", "image.spp=4", std::string("output.aovs=") + every_aov};
        expect_region_equals_full(load_scene(fs::path(GLANZ_SOURCE_DIR) / "scenes/spectral" / name, o), name);
    }
}

namespace {

// ---- the command line: parts written by `glanz render --region`, `glanz merge`

struct Exr {
    OIIO::ImageSpec spec;
    std::vector<float> px;  // the data window, interleaved
};

Exr read_exr(const fs::path& file) {
    Exr e;
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) {
        ADD_FAILURE() << "cannot open " << file << ": " << OIIO::geterror();
        return e;
    }
    e.spec = in->spec();
    e.px.resize(std::size_t(e.spec.width) * e.spec.height * e.spec.nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, e.spec.nchannels, OIIO::TypeDesc::FLOAT, e.px.data()));
    return e;
}

// Written here with OpenImageIO itself: parts spoilt on purpose.
void write_exr(const fs::path& file, const OIIO::ImageSpec& spec, const std::vector<float>& px) {
    auto out = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(out && out->open(file.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) &&
                out->close());
}

// Each channel of `part` against the same channel and pixel of `full`
// (looked up by name), bit for bit: the number of values that differ. A
// region's part has one layer more, what an 8-bit merge shows ("display.").
int differing_values(const Exr& full, const Exr& part) {
    std::vector<std::string> names;
    for (const std::string& c : part.spec.channelnames)
        if (c.rfind("display.", 0) != 0 || full.spec.channelindex(c) >= 0) names.push_back(c);
    EXPECT_EQ(full.spec.channelnames, names);
    const int nc = full.spec.nchannels;
    int bad = 0;
    for (int c = 0; c < nc; ++c) {
        const int pc = part.spec.channelindex(full.spec.channelnames[c]);
        if (pc < 0) return -1;
        for (int y = 0; y < part.spec.height; ++y)
            for (int x = 0; x < part.spec.width; ++x) {
                const int fx = part.spec.x + x - full.spec.x, fy = part.spec.y + y - full.spec.y;
                const float a = full.px[(std::size_t(fy) * full.spec.width + fx) * nc + c];
                const float b = part.px[(std::size_t(y) * part.spec.width + x) * part.spec.nchannels + pc];
                if (!same_bits(a, b) && bad++ == 0)
                    ADD_FAILURE() << full.spec.channelnames[c] << " differs first at " << part.spec.x + x << ","
                                  << part.spec.y + y;
            }
    }
    return bad;
}

void expect_contains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "no \"" << part << "\" in: " << text;
}

struct Farm {
    TempDir dir;
    fs::path scene = dir / "scene.json";
    // Bright enough that the tonemaps differ (a channel above 1).
    Farm() { write_text(scene, scene_text("phong", true, 4)); }
    std::string render(const std::string& out, const std::string& extra = "") const {
        return "render " + quoted(scene) + " -o " + quoted(dir / out) + " --quiet " + extra;
    }
    std::string region(const std::string& out, const PixelWindow& w, const std::string& extra = "") const {
        return render(out, "--region " + std::to_string(w.x0) + "," + std::to_string(w.y0) + "," + std::to_string(w.x1) +
                               "," + std::to_string(w.y1) + " " + extra);
    }
    std::string merge(const std::vector<std::string>& parts, const std::string& out, const std::string& extra = "") const {
        std::string cmd = "merge";
        for (const std::string& p : parts) {
            cmd += ' ';
            cmd += quoted(dir / p);
        }
        return cmd + " -o " + quoted(dir / out) + " " + extra;
    }
};

// Four parts that cut the tiles (the splits at 27 and 19 are no multiple of 16).
const std::vector<PixelWindow> quarters = {{0, 0, 27, 19}, {27, 0, 64, 19}, {0, 19, 27, 48}, {27, 19, 64, 48}};

void render_quarters(const Farm& f, const std::string& extra = "") {
    for (std::size_t i = 0; i < quarters.size(); ++i) {
        const CliResult r = run_glanz(f.region(std::string("q") + std::to_string(i) + ".exr", quarters[i],
                                               "--stats " + quoted(f.dir / (std::string("q") + std::to_string(i) + ".json")) + " " + extra));
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
}

const std::vector<std::string> quarter_files = {"q0.exr", "q1.exr", "q2.exr", "q3.exr"};

}  // namespace

TEST(Region, CliPartsKeepTheirPlaceAndEqualTheFullRender) {
    const Farm f;
    ASSERT_EQ(run_glanz(f.render("full.exr")).exit_code, 0);
    render_quarters(f);
    const Exr full = read_exr(f.dir / "full.exr");
    EXPECT_EQ(full.spec.nchannels, 3 + 3 + 1 + 3 + 3 + 1 + 4 * 3);  // RGB and every AOV, four lights
    for (std::size_t i = 0; i < quarters.size(); ++i) {
        const Exr part = read_exr(f.dir / quarter_files[i]);
        const PixelWindow& w = quarters[i];
        EXPECT_EQ(part.spec.x, w.x0);
        EXPECT_EQ(part.spec.y, w.y0);
        EXPECT_EQ(part.spec.width, w.width());
        EXPECT_EQ(part.spec.height, w.height());
        EXPECT_EQ(part.spec.full_x, 0);
        EXPECT_EQ(part.spec.full_y, 0);
        EXPECT_EQ(part.spec.full_width, 64);
        EXPECT_EQ(part.spec.full_height, 48);
        EXPECT_EQ(differing_values(full, part), 0) << quarter_files[i];
        // Every header records the same scene and options.
        for (const char* a : {part_attr::scene_hash, part_attr::options, part_attr::tonemap, "glanz:settings"})
            EXPECT_EQ(part.spec.get_string_attribute(a), full.spec.get_string_attribute(a)) << a;
    }
}

TEST(Region, HeaderRecordsTheSceneHashOptionsAndStats) {
    const Farm f;
    const fs::path stats = f.dir / "stats.json";
    ASSERT_EQ(run_glanz(f.render("a.exr", "--spp 9 --shading gouraud --set lights.1.intensity=7 --stats " + quoted(stats)))
                  .exit_code,
              0);
    const Exr a = read_exr(f.dir / "a.exr");
    // FNV-1a 64 of the settings text, computed here from its definition.
    const std::string settings = a.spec.get_string_attribute("glanz:settings");
    std::uint64_t h = 14695981039346656037ull;
    for (const unsigned char c : settings) h = (h ^ c) * 1099511628211ull;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    EXPECT_EQ(a.spec.get_string_attribute(part_attr::scene_hash), hex);
    const nlohmann::json s = nlohmann::json::parse(settings);
    EXPECT_EQ(s["image"]["spp"], 9);
    EXPECT_EQ(s["shading"], "gouraud");
    EXPECT_EQ(s["lights"][1]["intensity"], 7);
    const nlohmann::json o = nlohmann::json::parse(a.spec.get_string_attribute(part_attr::options));
    EXPECT_EQ(o["set"], nlohmann::json({"lights.1.intensity=7"}));  // --spp is not an override
    EXPECT_EQ(o["shading"], "gouraud");
    EXPECT_EQ(o["spp"], 9);
    EXPECT_EQ(o["seed"], 0);
    EXPECT_EQ(a.spec.get_string_attribute(part_attr::tonemap), "clamp");
    // The stats in the header are those of --stats, but for the write,
    // which comes after the header is made.
    nlohmann::json header = nlohmann::json::parse(a.spec.get_string_attribute(part_attr::stats));
    nlohmann::json file = nlohmann::json::parse(read_bytes(stats));
    EXPECT_EQ(header["time"]["write"], 0.0);
    EXPECT_EQ(header["rays"], file["rays"]);
    EXPECT_EQ(header["rays"]["primary"], 64 * 48 * 9);
    for (nlohmann::json* j : {&header, &file}) j->erase("time"), j->erase("mrays_per_s");
    EXPECT_EQ(header, file);
    // The hash follows the scene: another override, another hash.
    ASSERT_EQ(run_glanz(f.render("b.exr", "--spp 9 --shading gouraud --set lights.1.intensity=8")).exit_code, 0);
    EXPECT_NE(read_exr(f.dir / "b.exr").spec.get_string_attribute(part_attr::scene_hash), hex);
}

TEST(Region, MergeOfFourPartsIsTheFullImageAndSumsTheStats) {
    const Farm f;
    ASSERT_EQ(run_glanz(f.render("full.exr", "--set output.tonemap=preserve-hue")).exit_code, 0);
    render_quarters(f, "--set output.tonemap=preserve-hue");
    const fs::path stats = f.dir / "merged.json";
    CliResult r = run_glanz(f.merge(quarter_files, "merged.exr", "--stats " + quoted(stats)));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Exr full = read_exr(f.dir / "full.exr"), merged = read_exr(f.dir / "merged.exr");
    EXPECT_EQ(merged.spec.x, 0);
    EXPECT_EQ(merged.spec.width, 64);
    EXPECT_EQ(merged.spec.height, 48);
    EXPECT_EQ(differing_values(full, merged), 0);
    // A PNG cannot hold the parts' depth, position, object and light
    // layers, as a render to PNG cannot: refused before anything is written.
    r = run_glanz(f.merge(quarter_files, "merged.png"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("merged.png: the \"depth\" AOV"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(f.dir / "merged.png"));
    EXPECT_FALSE(fs::exists(f.dir / "merged.normal.png"));

    // Counts and times are the sums of the parts'.
    const nlohmann::json m = nlohmann::json::parse(read_bytes(stats));
    std::uint64_t primary = 0, shadow = 0, vertices = 0, highlights = 0, film = 0;
    double render_s = 0;
    for (std::size_t i = 0; i < quarters.size(); ++i) {
        const nlohmann::json p = nlohmann::json::parse(read_bytes(f.dir / (std::string("q") + std::to_string(i) + ".json")));
        EXPECT_EQ(p["rays"]["primary"], quarters[i].width() * quarters[i].height() * 4);
        primary += p["rays"]["primary"].get<std::uint64_t>();
        shadow += p["rays"]["shadow"].get<std::uint64_t>();
        vertices += p["vertex_evaluations"].get<std::uint64_t>();
        highlights += p["highlights"].get<std::uint64_t>();
        film += p["film_bytes"].get<std::uint64_t>();
        render_s += p["time"]["render"].get<double>();
    }
    EXPECT_EQ(m["rays"]["primary"], 64 * 48 * 4);
    EXPECT_EQ(m["rays"]["primary"], primary);
    EXPECT_EQ(m["rays"]["shadow"], shadow);
    EXPECT_EQ(m["vertex_evaluations"], vertices);
    EXPECT_EQ(m["highlights"], highlights);
    EXPECT_EQ(m["film_bytes"], film);
    EXPECT_NEAR(m["time"]["render"].get<double>(), render_s, 1e-12 * render_s + 1e-15);
    EXPECT_EQ(m["parts"], 4);
    EXPECT_EQ(m["width"], 64);
    // The merged header holds the same sums.
    const nlohmann::json hm = nlohmann::json::parse(merged.spec.get_string_attribute(part_attr::stats));
    EXPECT_EQ(hm["rays"], m["rays"]);

    // The PNG goes through the scene's tonemap as render's does: preserve-hue
    // here, which differs from clamp where a channel passes 1.
    const std::string png = "--set output.tonemap=preserve-hue --set output.aovs=[]";
    ASSERT_EQ(run_glanz(f.render("full.png", png)).exit_code, 0);
    render_quarters(f, png);
    r = run_glanz(f.merge(quarter_files, "merged.png"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_bytes(f.dir / "merged.png"), read_bytes(f.dir / "full.png"));
    ASSERT_EQ(run_glanz(f.render("clamp.png", "--set output.aovs=[]")).exit_code, 0);
    EXPECT_NE(read_bytes(f.dir / "clamp.png"), read_bytes(f.dir / "full.png"));
}

TEST(Region, AnEightBitMergeShowsWhatTheRenderShows) {
    // The parts carry each pixel's displayed samples (spp 4 here), with the
    // scene's exposure and filmic curve: the merged PNG is the render's.
    const Farm f;
    // With the AOVs a PNG holds (its alpha, and files beside it), in 16 bits.
    const std::string look = "--set output.tonemap=filmic --set output.exposure=1.5 --set output.bits=16 "
                             "--set 'output.aovs=[\"alpha\", \"normal\", \"albedo\"]'";
    const CliResult full = run_glanz(f.render("full.png", look));
    ASSERT_EQ(full.exit_code, 0) << full.err;
    render_quarters(f, look);
    const CliResult r = run_glanz(f.merge(quarter_files, "merged.png"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* name : {".png", ".normal.png", ".albedo.png"}) {
        const std::vector<float> a = read_float_pixels(f.dir / ("merged" + std::string(name)));
        EXPECT_FALSE(a.empty()) << name;
        EXPECT_EQ(a, read_float_pixels(f.dir / ("full" + std::string(name)))) << name;
    }
    EXPECT_EQ(read_exr(f.dir / "q0.exr").spec.get_string_attribute(part_attr::exposure), "1.5");
}

TEST(Region, MergeAcceptsOverlapsThatAgree) {
    const Farm f;
    ASSERT_EQ(run_glanz(f.render("full.exr")).exit_code, 0);
    ASSERT_EQ(run_glanz(f.region("a.exr", {0, 0, 40, 48})).exit_code, 0);
    ASSERT_EQ(run_glanz(f.region("b.exr", {20, 0, 64, 48}, "--threads 1")).exit_code, 0);
    const CliResult r = run_glanz(f.merge({"a.exr", "b.exr"}, "m.exr"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(differing_values(read_exr(f.dir / "full.exr"), read_exr(f.dir / "m.exr")), 0);
}

TEST(Region, MergeRefusesSetsThatAreNotOneImage) {
    const Farm f;
    render_quarters(f);
    const auto refused = [&](const std::vector<std::string>& parts, const std::vector<std::string>& words) {
        const CliResult r = run_glanz(f.merge(parts, "m.exr"));
        EXPECT_EQ(r.exit_code, 2) << r.err;
        for (const std::string& w : words) expect_contains(r.err, w);
        EXPECT_FALSE(fs::exists(f.dir / "m.exr"));
    };
    // A part missing: its rectangle is named.
    refused({"q0.exr", "q1.exr", "q3.exr"}, {"0,19,27,48", "in no part", "783 pixels"});
    refused({"q1.exr", "q2.exr", "q3.exr"}, {"0,0,27,19", "513 pixels"});

    // Overlapping parts that differ in one value of one layer.
    Exr spoilt = read_exr(f.dir / "q3.exr");
    const int depth = spoilt.spec.channelindex("depth.Z");
    ASSERT_GE(depth, 0);
    spoilt.px[(std::size_t(5) * spoilt.spec.width + 7) * spoilt.spec.nchannels + depth] += 0.25f;
    write_exr(f.dir / "spoilt.exr", spoilt.spec, spoilt.px);
    refused({"q0.exr", "q1.exr", "q2.exr", "q3.exr", "spoilt.exr"},
            {"q3.exr and " + (f.dir / "spoilt.exr").string(), "differ at pixel 34,24", "depth.Z"});

    // Another scene, other options, another size, other channels.
    ASSERT_EQ(run_glanz(f.region("other.exr", quarters[3], "--set lights.1.intensity=13")).exit_code, 0);
    refused({"q0.exr", "q1.exr", "q2.exr", "other.exr"}, {"other.exr", "q0.exr", "different scenes"});
    // The same scene text (spp 4 already in the file) through an override:
    // the same hash, other options.
    ASSERT_EQ(run_glanz(f.region("opts.exr", quarters[3], "--set image.spp=4")).exit_code, 0);
    EXPECT_EQ(read_exr(f.dir / "opts.exr").spec.get_string_attribute(part_attr::scene_hash),
              read_exr(f.dir / "q0.exr").spec.get_string_attribute(part_attr::scene_hash));
    refused({"q0.exr", "q1.exr", "q2.exr", "opts.exr"}, {"opts.exr", "different options", "image.spp=4"});
    Exr wide = read_exr(f.dir / "q3.exr");
    wide.spec.full_width = 80;
    write_exr(f.dir / "wide.exr", wide.spec, wide.px);
    refused({"q0.exr", "q1.exr", "q2.exr", "wide.exr"}, {"wide.exr", "64x48 vs 80x48"});
    Exr fewer = read_exr(f.dir / "q3.exr");
    OIIO::ImageSpec s3 = fewer.spec;
    s3.nchannels -= 1;
    s3.channelnames.pop_back();
    std::vector<float> px;
    for (std::size_t k = 0; k < fewer.px.size(); ++k)
        if (int(k % fewer.spec.nchannels) != fewer.spec.nchannels - 1) px.push_back(fewer.px[k]);
    write_exr(f.dir / "fewer.exr", s3, px);
    refused({"q0.exr", "q1.exr", "q2.exr", "fewer.exr"}, {"fewer.exr", "different channels"});

    // Files that are not glanz parts: an EXR without the header, a PNG, text.
    const Exr q3 = read_exr(f.dir / "q3.exr");
    OIIO::ImageSpec bare(q3.spec.width, q3.spec.height, q3.spec.nchannels, OIIO::TypeDesc::FLOAT);
    bare.channelnames = q3.spec.channelnames;
    write_exr(f.dir / "bare.exr", bare, q3.px);
    refused({"q0.exr", "bare.exr"}, {"bare.exr", "not a glanz part", "glanz:"});
    ASSERT_EQ(run_glanz(f.render("full.png", "--set output.aovs=[]")).exit_code, 0);
    refused({"full.png"}, {"full.png", "not a glanz part", "not an EXR"});
    write_text(f.dir / "text.exr", "not an image\n");
    refused({"q0.exr", "text.exr"}, {"text.exr", "not a glanz part"});

    // The complete set passes: only the spoilt files were wrong.
    const CliResult r = run_glanz(f.merge(quarter_files, "m.exr"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(Region, BadRegionOptionsExitTwoNamingTheOption) {
    const Farm f;
    for (const std::string bad : {"1,2,3", "0,0,10,x", "0,0,-1,5", "5,0,5,10", "0,9,10,3", "0,0,65,48", "0,0,64,49",
                                   "0,,10,10", " 0,0,1,1"}) {
        const CliResult r = run_glanz(f.render("p.exr", "--region '" + bad + "'"));
        EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
        expect_contains(r.err, "--region");
        EXPECT_FALSE(fs::exists(f.dir / "p.exr")) << bad;
    }
    // The edges are in: the whole image as one region.
    EXPECT_EQ(run_glanz(f.render("p.exr", "--region 0,0,64,48")).exit_code, 0);
    for (const char* ext : {".png", ".jpg", ".tif"}) {
        const CliResult r = run_glanz(f.render(std::string("p") + ext, "--region 0,0,8,8"));
        EXPECT_EQ(r.exit_code, 2) << ext;
        expect_contains(r.err, "--region");
        expect_contains(r.err, "EXR");
    }
    const CliResult r = run_glanz(f.render("q.exr", "--region 0,0,8,8 --region 0,0,8,8"));
    EXPECT_EQ(r.exit_code, 2);
    expect_contains(r.err, "--region given twice");
}

TEST(Region, HelpNamesRegionAndMerge) {
    const CliResult r = run_glanz("--help");
    EXPECT_EQ(r.exit_code, 0);
    for (const char* word : {"--region X0,Y0,X1,Y1", "glanz merge PART.exr...", "display window", "data window"})
        expect_contains(r.out, word);
    const CliResult m = run_glanz("merge");
    EXPECT_EQ(m.exit_code, 2);
    expect_contains(m.err, "missing PART.exr");
    const CliResult o = run_glanz("merge a.exr");
    EXPECT_EQ(o.exit_code, 2);
    expect_contains(o.err, "missing -o OUT");
}
