// What 8-bit outputs show: the display layer resolved from tone-mapped
// samples, the exposure, and the filmic tone curve. EXR stays linear.
#include "test_util.h"

#include "render/image_output.h"
#include "render/run.h"
#include "render/spectral.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstring>

namespace glanz::test {
namespace {

// IEC 61966-2-1, in double, then the 8-bit code as the writer rounds it.
int srgb8(double v) {
    const double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
    return int(std::lround(255 * e));
}

template <class T>
std::vector<T> read_pixels(const fs::path& file, OIIO::TypeDesc type, int& channels) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) {
        ADD_FAILURE() << "cannot open " << file << ": " << OIIO::geterror();
        return {};
    }
    channels = in->spec().nchannels;
    std::vector<T> px(std::size_t(in->spec().width) * in->spec().height * channels);
    EXPECT_TRUE(in->read_image(0, 0, 0, channels, type, px.data())) << in->geterror();
    return px;
}

// A white triangle light of radiance 6 seen head-on by an orthographic
// camera, on black: its oblique edges cut pixels at every fraction of the
// 2×2 strata (stratum centres: no jitter, so each pixel covers k/4 exactly).
const char* emitter_scene = R"({
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2},
  "image": {"width": 40, "height": 40, "spp": 4, "jitter": false},
  "lights": [{"type": "triangle", "vertices": [[-0.83, -0.71, 0], [0.77, -0.52, 0], [-0.1, 0.87, 0]], "radiance": 6}]
})";

TEST(Display, EmitterEdgesAreAntialiasedIn8Bit) {
    const TempDir dir;
    write_text(dir / "s.json", emitter_scene);
    render_to(dir / "s.json", dir / "s.png");
    int ch = 0;
    const std::vector<std::uint8_t> px = read_pixels<std::uint8_t>(dir / "s.png", OIIO::TypeDesc::UINT8, ch);
    ASSERT_EQ(ch, 3);
    ASSERT_EQ(px.size(), 40u * 40 * 3);
    // A sample on the emitter shows min(6, 1) = 1, one off it 0: a pixel
    // with k of its 4 samples on it shows k/4, sRGB-encoded.
    int count[5] = {};
    for (std::size_t k = 0; k < px.size(); k += 3) {
        EXPECT_TRUE(px[k] == px[k + 1] && px[k] == px[k + 2]) << "pixel " << k / 3;
        int which = -1;
        for (int q = 0; q <= 4; ++q)
            if (px[k] == srgb8(q / 4.0)) which = q;
        ASSERT_GE(which, 0) << "pixel " << k / 3 << " shows " << int(px[k]);
        ++count[which];
    }
    // Inside, outside, and every partial coverage along the edges (neither
    // the background's 0 nor the clipped 255).
    EXPECT_GT(count[0], 400);
    EXPECT_GT(count[4], 300);
    for (int q = 1; q <= 3; ++q) EXPECT_GT(count[q], 5) << q << "/4 covered";
    RecordProperty("edge_pixels", count[1] + count[2] + count[3]);
}

// The EXR holds the linear average, bit for bit the film's colour without
// a display layer, and the render makes no display layer for it.
TEST(Display, ExrIsTheLinearAverageBitForBit) {
    const TempDir dir;
    write_text(dir / "s.json", emitter_scene);
    render_to(dir / "s.json", dir / "s.exr", {"output.exposure=3", "output.tonemap=filmic"});
    int ch = 0;
    const std::vector<float> exr = read_pixels<float>(dir / "s.exr", OIIO::TypeDesc::FLOAT, ch);
    ASSERT_EQ(ch, 3);
    const Scene scene = scene_from_json(emitter_scene);
    const Film plain = render_scene(scene);
    ASSERT_EQ(exr.size(), plain.color.size() * 3);
    EXPECT_EQ(std::memcmp(exr.data(), plain.color.data(), exr.size() * sizeof(float)), 0);
    int edge = 0;  // pixels between 0 and 6: the linear average of the coverage
    for (const Color& c : plain.color) edge += c.r > 0 && c.r < 6;
    EXPECT_GT(edge, 15);

    // The colour layer is the same with the display layer made beside it.
    const Accel accel(scene, accel_options(scene));
    RenderOptions ro;
    ro.display = RenderOptions::Display{Tonemap::clamp, 1.f};
    RenderStats rs;
    const unsigned int mxcsr = _mm_getcsr();
    const Film with = render(scene, accel, make_plan(scene), ro, rs);
    _mm_setcsr(mxcsr);
    ASSERT_EQ(with.display.size(), with.color.size());
    EXPECT_TRUE(plain.display.empty());
    EXPECT_EQ(std::memcmp(with.color.data(), plain.color.data(), plain.color.size() * sizeof(Color)), 0);

    // --stats: the EXR's film is the colour layer alone, the PNG's twice that.
    const std::string base = "render " + quoted(dir / "s.json") + " --quiet --stats " + quoted(dir / "st.json") + " -o ";
    for (const char* ext : {"exr", "png"}) {
        ASSERT_EQ(run_glanz(base + quoted(dir / (std::string("o.") + ext))).exit_code, 0);
        const Json st = Json::parse(read_bytes(dir / "st.json"));
        EXPECT_EQ(st["film_bytes"].get<std::uint64_t>(), (ext[0] == 'e' ? 1u : 2u) * 40 * 40 * sizeof(Color)) << ext;
    }
}

// With one RGB sample a pixel the render makes no display layer: the
// writer maps the colour layer itself, and each 8-bit pixel is its one
// sample's display_map, sRGB-encoded, as the layer would have held it.
TEST(Display, OneSampleAPixelIsMappedByTheWriter) {
    const TempDir dir;
    write_text(dir / "s.json", emitter_scene);
    const std::vector<std::string> sets = {"image.spp=1", "output.exposure=-2", "output.tonemap=filmic"};
    render_to(dir / "s.json", dir / "s.png", sets);
    int ch = 0;
    const std::vector<std::uint8_t> px = read_pixels<std::uint8_t>(dir / "s.png", OIIO::TypeDesc::UINT8, ch);
    ASSERT_EQ(ch, 3);

    Scene scene = scene_from_json(emitter_scene);
    scene.image.spp = 1;
    const Accel accel(scene, accel_options(scene));
    RenderOptions ro;
    ro.display = RenderOptions::Display{Tonemap::filmic, std::exp2(-2.f)};
    RenderStats rs;
    const unsigned int mxcsr = _mm_getcsr();
    const Film film = render(scene, accel, make_plan(scene), ro, rs);
    _mm_setcsr(mxcsr);
    EXPECT_TRUE(film.display.empty());
    ASSERT_EQ(px.size(), film.color.size() * 3);
    int levels[256] = {};
    for (std::size_t k = 0; k < film.color.size(); ++k) {
        const Color shown = display_map(film.color[k], Tonemap::filmic, std::exp2(-2.f));
        for (int c = 0; c < 3; ++c) ASSERT_EQ(int(px[k * 3 + std::size_t(c)]), srgb8((&shown.r)[c])) << "pixel " << k;
        ++levels[px[k * 3]];
    }
    // The emitter's pixels are mapped, not clipped: neither black nor white.
    EXPECT_GT(levels[srgb8(display_map(Color(6.f), Tonemap::filmic, std::exp2(-2.f)).r)], 300);
    EXPECT_EQ(levels[255], 0);

    // --stats: the film is the colour layer alone.
    ASSERT_EQ(run_glanz("render " + quoted(dir / "s.json") + " --quiet --set image.spp=1 --stats " + quoted(dir / "st.json") +
                        " -o " + quoted(dir / "o.png"))
                  .exit_code,
              0);
    EXPECT_EQ(Json::parse(read_bytes(dir / "st.json"))["film_bytes"].get<std::uint64_t>(), 40u * 40 * sizeof(Color));
}

// In a spectral frame each sample is taken to sRGB before its tone map: at
// 1 spp that is the clamp of the converted film, exactly.
TEST(Display, SpectralSamplesAreMappedInSrgb) {
    const Scene scene = scene_from_json(R"({
      "color": {"mode": "spectral", "wavelengths": {"stratified": 8}, "white_balance": "A"},
      "camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
      "image": {"width": 32, "height": 24},
      "objects": [{"shape": "sphere", "radius": 1, "exact": true}],
      "lights": [{"type": "point", "position": [1, 2, 3], "intensity": {"blackbody": 2700, "scale": 40}}]
    })");
    const Accel accel(scene, accel_options(scene));
    RenderOptions ro;
    ro.display = RenderOptions::Display{Tonemap::clamp, 1.f};
    RenderStats rs;
    const unsigned int mxcsr = _mm_getcsr();
    const Film film = render_spectral(scene, accel, make_plan(scene), ro, rs);
    _mm_setcsr(mxcsr);
    ASSERT_EQ(film.display.size(), film.color.size());
    int clipped = 0;
    for (std::size_t k = 0; k < film.color.size(); ++k) {
        const Color& c = film.color[k];
        const Color want{std::min(std::max(c.r, 0.f), 1.f), std::min(std::max(c.g, 0.f), 1.f),
                         std::min(std::max(c.b, 0.f), 1.f)};
        ASSERT_EQ(film.display[k], want) << "pixel " << k;
        clipped += max_channel(c) > 1;
    }
    EXPECT_GT(clipped, 0);  // the light is bright enough to clip
}

// ---- the filmic curve: Narkowicz's fit at its closed-form points ----------

double aces(double x) { return x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14); }

TEST(Filmic, ClosedFormAtKnownPoints) {
    EXPECT_EQ(filmic_curve(0.f), 0.f);
    EXPECT_EQ(filmic_curve(-1.f), 0.f);
    EXPECT_EQ(filmic_curve(std::nanf("")), 0.f);
    // f(1) = 2.54 / 3.16. The float evaluation rounds each of its ~8
    // operations once: within 8 ulps of 0.8 (8 · 6e-8 relative).
    EXPECT_NEAR(filmic_curve(1.f), 2.54 / 3.16, 8 * 6e-8);
    for (double x : {0.01, 0.18, 0.5, 2.0, 5.0}) EXPECT_NEAR(filmic_curve(float(x)), aces(x), 8 * 6e-8 * aces(x)) << x;
    // The white point: f(x_w) = 1 at the positive root of 0.08x² − 0.56x − 0.14.
    const double xw = (0.56 + std::sqrt(0.56 * 0.56 + 4 * 0.08 * 0.14)) / (2 * 0.08);
    EXPECT_NEAR(xw, 7.2417, 1e-4);
    EXPECT_NEAR(aces(xw), 1.0, 1e-12);
    EXPECT_LT(filmic_curve(float(xw * 0.999)), 1.f);
    EXPECT_GT(filmic_curve(float(xw * 0.999)), 0.9999f);  // f'(x_w)·x_w·1e-3 ≈ 2e-5 below 1
    EXPECT_EQ(filmic_curve(float(xw * 1.001)), 1.f);
    // The limit: clamped to 1 all the way to the float range and beyond.
    for (float x : {8.f, 100.f, 1e20f, 3e38f, INFINITY}) EXPECT_EQ(filmic_curve(x), 1.f) << x;
}

TEST(Filmic, MonotoneAndPerChannel) {
    float last = 0.f;
    for (int i = 0; i <= 200000; ++i) {
        const float x = float(i) * 5e-5f;  // [0, 10] in steps of 5e-5
        const float y = filmic_curve(x);
        ASSERT_GE(y, last) << "at " << x;
        ASSERT_LE(y, 1.f);
        last = y;
    }
    const Color c = tonemap(Color{0.5f, -2.f, 20.f}, Tonemap::filmic);
    EXPECT_NEAR(c.r, aces(0.5), 8 * 6e-8);
    EXPECT_EQ(c.g, 0.f);
    EXPECT_EQ(c.b, 1.f);
}

// ---- exposure ----------------------------------------------------------------

// A one-sided white quad lit head-on by a directional light of 0.25: every
// pixel is exactly 0.25 (rd·I·n·l with n·l = 1).
std::string quarter_scene(const std::string& output) {
    return R"({
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 1},
      "image": {"width": 8, "height": 8},
      "output": )" + output + R"(,
      "materials": {"w": {"diffuse": 1, "specular": 0}},
      "objects": [{"shape": "quad", "corner": [-2, -2, 0], "edge1": [4, 0, 0], "edge2": [0, 4, 0], "material": "w"}],
      "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 0.25}]
    })";
}

TEST(Exposure, ScalesEightBitOutputsOnly) {
    const TempDir dir;
    struct Case {
        const char* output;
        int code;
    };
    // 0.25 at 0, +1 and −2 stops, clamped; +3 stops under the filmic curve: f(2).
    const Case cases[] = {{R"({})", srgb8(0.25)},
                          {R"({"exposure": 1})", srgb8(0.5)},
                          {R"({"exposure": -2})", srgb8(0.0625)},
                          {R"({"exposure": 3, "tonemap": "filmic"})", srgb8(aces(2.0))},
                          {R"({"exposure": 3})", 255}};
    std::vector<float> first_exr;
    for (const Case& c : cases) {
        write_text(dir / "s.json", quarter_scene(c.output));
        render_to(dir / "s.json", dir / "s.png");
        render_to(dir / "s.json", dir / "s.exr");
        int ch = 0;
        const auto png = read_pixels<std::uint8_t>(dir / "s.png", OIIO::TypeDesc::UINT8, ch);
        ASSERT_EQ(png.size(), 8u * 8 * 3);
        for (std::uint8_t v : png) ASSERT_EQ(int(v), c.code) << c.output;
        const auto exr = read_pixels<float>(dir / "s.exr", OIIO::TypeDesc::FLOAT, ch);
        for (float v : exr) ASSERT_EQ(v, 0.25f) << c.output << ": EXR is linear and unscaled";
    }
    EXPECT_NE(input_error_of([] { scene_from_json(quarter_scene(R"({"exposure": 65})")); }).find("output.exposure"),
              std::string::npos);
}

}  // namespace
}  // namespace glanz::test
