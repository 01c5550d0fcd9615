// Outputs a rasterizer's images can be compared with: the window-space
// depth, eye-space normals, coverage as alpha, linear and 16-bit PNG, and
// the PNG files beside an image that hold its AOVs.
#include "test_util.h"

#include "render/image_output.h"
#include "render/merge.h"
#include "render/run.h"

#include <OpenImageIO/imageio.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>

namespace glanz::test {
namespace {

// Every channel of an integer image as the file stores it, without OIIO's
// association of the alpha.
std::vector<std::uint16_t> read_codes(const fs::path& file, int& channels, int& bits) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(file.string(), &config);
    if (!in) {
        ADD_FAILURE() << "cannot open " << file << ": " << OIIO::geterror();
        return {};
    }
    channels = in->spec().nchannels;
    bits = int(in->spec().format.size()) * 8;
    std::vector<std::uint16_t> px(std::size_t(in->spec().width) * in->spec().height * channels);
    // Read as the file's own integers, widened without scaling.
    if (bits == 8) {
        std::vector<std::uint8_t> b(px.size());
        EXPECT_TRUE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, b.data())) << in->geterror();
        for (std::size_t k = 0; k < b.size(); ++k) px[k] = b[k];
    } else {
        EXPECT_TRUE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT16, px.data())) << in->geterror();
    }
    return px;
}

// The EXR's channels by name.
std::map<std::string, std::vector<float>> read_layers(const fs::path& file) {
    auto in = OIIO::ImageInput::open(file.string());
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in) return {};
    const OIIO::ImageSpec& s = in->spec();
    std::vector<float> px(std::size_t(s.width) * s.height * s.nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
    std::map<std::string, std::vector<float>> layers;
    for (int c = 0; c < s.nchannels; ++c) {
        std::vector<float>& l = layers[s.channelnames[c]];
        for (std::size_t k = 0; k < std::size_t(s.width) * s.height; ++k) l.push_back(px[k * s.nchannels + c]);
    }
    return layers;
}

// GL's window depth of eye-space depth d, through the projection matrix as
// OpenGL forms it (glFrustum or glOrtho; glDepthRange(0, 1)), in double.
double gl_window_depth(bool perspective, double n, double f, double d) {
    const double z_eye = -d;
    double z_clip, w_clip;
    if (perspective) {
        z_clip = -(f + n) / (f - n) * z_eye - 2 * f * n / (f - n);
        w_clip = -z_eye;
    } else {
        z_clip = -2 / (f - n) * z_eye - (f + n) / (f - n);
        w_clip = 1;
    }
    return 0.5 * (z_clip / w_clip) + 0.5;
}

// A floor and a tilted wall under a camera looking down at them: depths
// from about 3 to 12 across the image, and background in the top rows.
std::string depth_scene(const std::string& camera_extra) {
    return R"({
  "camera": {"eye": [0.3, 2.5, 6], "target": [0, 0.5, 0], "up": [0, 1, 0], "fovy": 50)" + camera_extra + R"(},
  "image": {"width": 64, "height": 48},
  "output": {"aovs": ["depth", "window_depth", "normal", "eye_normal"]},
  "objects": [
    {"shape": "quad", "corner": [-4, 0, 3], "edge1": [8, 0, 0], "edge2": [0, 0, -6]},
    {"shape": "quad", "corner": [-3, 0, -3], "edge1": [6, 0, 0], "edge2": [0, 3, -1]},
    {"shape": "sphere", "center": [1, 0.6, 0.5], "radius": 0.6}
  ],
  "lights": [{"type": "point", "position": [2, 5, 4], "intensity": 20}]
})";
}

TEST(RasterOutputs, WindowDepthIsGlDepthBufferValue) {
    const TempDir dir;
    struct Case {
        std::string extra;
        bool perspective;
        double n, f;
    };
    const Case cases[] = {{R"(, "near": 0.5, "far": 20)", true, 0.5, 20},
                          {R"(, "near": 2.9, "far": 9)", true, 2.9, 9},  // depths beyond both planes
                          {R"(, "type": "orthographic", "height": 6, "near": 1, "far": 15)", false, 1, 15}};
    for (const Case& c : cases) {
        write_text(dir / "s.json", depth_scene(c.extra));
        render_to(dir / "s.json", dir / "s.exr");
        auto l = read_layers(dir / "s.exr");
        ASSERT_EQ(l.count("window_depth.Z"), 1u);
        int hits = 0, background = 0;
        for (std::size_t k = 0; k < l["depth.Z"].size(); ++k) {
            const double d = l["depth.Z"][k], w = l["window_depth.Z"][k];
            if (d == 0) {  // no hit: the depth buffer's cleared value
                EXPECT_EQ(w, 1.0) << k;
                ++background;
                continue;
            }
            ++hits;
            // The map in float: a + b/d with |a|, |b/d| ≤ f/(f − n) ≈ 1.5, a few float roundings.
            EXPECT_NEAR(w, gl_window_depth(c.perspective, c.n, c.f, d), 4e-7 * std::max(1.0, std::abs(w))) << c.extra << " " << k;
        }
        EXPECT_GT(hits, 1500) << c.extra;
        EXPECT_GT(background, 50) << c.extra;
    }
    // The infinite projection: f → ∞ in glFrustum's matrix.
    write_text(dir / "s.json", depth_scene(R"(, "near": 0.25)"));
    render_to(dir / "s.json", dir / "s.exr");
    auto l = read_layers(dir / "s.exr");
    for (std::size_t k = 0; k < l["depth.Z"].size(); ++k)
        if (l["depth.Z"][k] > 0) {
            EXPECT_NEAR(l["window_depth.Z"][k], 1 - 0.25 / l["depth.Z"][k], 2e-7) << k;
        }
}

TEST(RasterOutputs, WindowDepthOfAPlaneFacingTheCamera) {
    // A wall at distance 4 along the view axis, near 1, far 10:
    // f(d − n)/((f − n)d) = 10·3/(9·4) = 5/6 at every pixel it covers.
    const TempDir dir;
    write_text(dir / "s.json", R"({
      "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fovy": 40, "near": 1, "far": 10},
      "image": {"width": 16, "height": 16},
      "output": {"aovs": ["window_depth"]},
      "objects": [{"shape": "quad", "corner": [-5, -5, 0], "edge1": [10, 0, 0], "edge2": [0, 10, 0]}],
      "lights": [{"type": "directional", "direction": [0, 0, -1]}]
    })");
    render_to(dir / "s.json", dir / "s.exr");
    auto l = read_layers(dir / "s.exr");
    ASSERT_EQ(l["window_depth.Z"].size(), 256u);
    for (float w : l["window_depth.Z"]) EXPECT_NEAR(w, 5.0 / 6.0, 2e-7);
    EXPECT_EQ(l.count("depth.Z"), 0u);  // only what was asked for
}

TEST(RasterOutputs, EyeNormalIsTheViewMatrixTimesTheNormal) {
    const TempDir dir;
    write_text(dir / "s.json", depth_scene(""));
    render_to(dir / "s.json", dir / "s.exr", {R"(output.aovs=["normal", "eye_normal"])"});
    auto l = read_layers(dir / "s.exr");
    // GLM's gluLookAt, an implementation of its own.
    const glm::dmat3 view(glm::lookAt(glm::dvec3(0.3, 2.5, 6), glm::dvec3(0, 0.5, 0), glm::dvec3(0, 1, 0)));
    int hits = 0;
    for (std::size_t k = 0; k < l["normal.X"].size(); ++k) {
        const glm::dvec3 n(l["normal.X"][k], l["normal.Y"][k], l["normal.Z"][k]);
        const glm::dvec3 e = view * n;
        hits += glm::length(n) > 0;
        EXPECT_NEAR(l["eye_normal.X"][k], e.x, 1e-6) << k;
        EXPECT_NEAR(l["eye_normal.Y"][k], e.y, 1e-6) << k;
        EXPECT_NEAR(l["eye_normal.Z"][k], e.z, 1e-6) << k;
    }
    EXPECT_GT(hits, 1500);
    // The floor's normal (0, 1, 0) faces the camera from above: positive eye z.
    int floor = 0;
    for (std::size_t k = 0; k < l["normal.Y"].size(); ++k)
        if (l["normal.Y"][k] == 1.f) {
            ++floor;
            EXPECT_GT(l["eye_normal.Z"][k], 0.3f) << k;
        }
    EXPECT_GT(floor, 500);
}

// An orthographic camera with one world unit per pixel, 2×2 strata at their
// centres: a square whose left and right edges fall between the strata of
// columns 2 and 5 covers half of those columns' samples; its top edge
// (between the strata of row 1) half of row 1's.
const char* coverage_scene = R"({
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 8},
  "image": {"width": 8, "height": 8, "spp": 4, "jitter": false, "background": [0.2, 0.4, 0.6]},
  "output": {"aovs": ["alpha"]},
  "objects": [{"shape": "quad", "corner": [-1.5, -5, 0], "edge1": [3, 0, 0], "edge2": [0, 7.5, 0]}],
  "lights": [{"type": "ambient", "intensity": 0.5}]
})";

TEST(RasterOutputs, AlphaIsTheCoverageOfTheSamples) {
    const TempDir dir;
    write_text(dir / "s.json", coverage_scene);
    render_to(dir / "s.json", dir / "s.exr");
    auto l = read_layers(dir / "s.exr");
    ASSERT_EQ(l.count("A"), 1u);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const double col = x == 2 || x == 5 ? 0.5 : x > 2 && x < 5 ? 1 : 0;
            const double row = y == 1 ? 0.5 : y > 1 ? 1 : 0;
            EXPECT_EQ(l["A"][y * 8 + x], float(col * row)) << x << "," << y;
        }

    // With the error AOV the pixel is rendered as batches (render/error.h);
    // at strata centres every batch takes the same samples: the same coverage.
    render_to(dir / "s.json", dir / "e.exr", {R"(output.aovs=["alpha", "error"])"});
    EXPECT_EQ(read_layers(dir / "e.exr")["A"], l["A"]);

    // In a PNG: RGBA, the colour not divided by the alpha (a GL framebuffer
    // cleared to the background with alpha 0 holds the same).
    render_to(dir / "s.json", dir / "s.png");
    int ch = 0, bits = 0;
    const std::vector<std::uint16_t> px = read_codes(dir / "s.png", ch, bits);
    ASSERT_EQ(ch, 4);
    ASSERT_EQ(bits, 8);
    const auto srgb = [](double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055; };
    for (int k = 0; k < 64; ++k) {
        EXPECT_EQ(px[4 * k + 3], std::lround(255 * l["A"][k])) << k;
        // The edge pixels' colours as they are, not divided by their alpha;
        // half a code, as the display layer's mean and the EXR's agree to a
        // float rounding.
        for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(px[4 * k + c] - 255 * srgb(l[std::string(1, "RGB"[c])][k])), 0.501) << k;
        // A background pixel keeps the background's colour at alpha 0.
        if (l["A"][k] == 0) {
            EXPECT_EQ(px[4 * k + 2], std::lround(255 * (1.055 * std::pow(0.6, 1 / 2.4) - 0.055))) << k;
        }
    }
}

TEST(RasterOutputs, LinearAndSixteenBitEncodings) {
    // The coverage scene's pixels: background, the square (ra·Ia = 0.4) and
    // their mixtures at the edges, all within [0, 1].
    const TempDir dir;
    write_text(dir / "s.json", coverage_scene);
    render_to(dir / "s.json", dir / "ref.exr");
    const std::vector<float> ref = read_float_pixels(dir / "ref.exr");  // R, G, B, A
    const auto srgb = [](double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055; };
    struct Case {
        const char* encoding;
        int bits;
    };
    for (const Case c : {Case{"linear", 8}, Case{"linear", 16}, Case{"srgb", 16}}) {
        render_to(dir / "s.json", dir / "s.png",
                  {std::string("output.encoding=\"") + c.encoding + "\"", "output.bits=" + std::to_string(c.bits)});
        int ch = 0, bits = 0;
        const std::vector<std::uint16_t> px = read_codes(dir / "s.png", ch, bits);
        ASSERT_EQ(bits, c.bits);
        ASSERT_EQ(ch, 4);
        const double top = c.bits == 16 ? 65535 : 255;
        for (std::size_t k = 0; k < 64; ++k)
            for (int j = 0; j < 3; ++j) {
                const double v = std::clamp(double(ref[4 * k + j]), 0.0, 1.0);
                // The display layer is the average of the four samples' clamped
                // values: here all within [0, 1], so it equals the linear mean to
                // a float rounding, below half a 16-bit code.
                const double expected = top * (std::string(c.encoding) == "srgb" ? srgb(v) : v);
                EXPECT_LE(std::abs(px[4 * k + j] - expected), 0.5 + 1e-3) << c.encoding << c.bits << " " << k;
            }
    }
}

TEST(RasterOutputs, AovsOfAPngGoBesideIt) {
    const TempDir dir;
    write_text(dir / "s.json", depth_scene(R"(, "near": 0.5, "far": 20)"));
    render_to(dir / "s.json", dir / "s.exr");
    auto l = read_layers(dir / "s.exr");
    // depth has no integer form: the scene without it.
    render_to(dir / "s.json", dir / "s.png", {R"(output.aovs=["window_depth", "eye_normal", "normal"])"});
    const auto names = listing(dir.path());
    for (const char* f : {"s.png", "s.window_depth.png", "s.eye_normal.png", "s.normal.png"})
        EXPECT_EQ(names.count(f), 1u) << f;
    int ch = 0, bits = 0;
    std::vector<std::uint16_t> wd = read_codes(dir / "s.window_depth.png", ch, bits);
    ASSERT_EQ(ch, 1);
    ASSERT_EQ(bits, 16);
    for (std::size_t k = 0; k < wd.size(); ++k)
        EXPECT_EQ(wd[k], std::lround(65535 * std::clamp(double(l["window_depth.Z"][k]), 0.0, 1.0))) << k;
    std::vector<std::uint16_t> en = read_codes(dir / "s.eye_normal.png", ch, bits);
    ASSERT_EQ(ch, 3);
    for (std::size_t k = 0; k < wd.size(); ++k)
        for (int c = 0; c < 3; ++c) {
            const float v = l[std::string("eye_normal.") + "XYZ"[c]][k];
            EXPECT_NEAR(en[3 * k + c], 65535 * (0.5 * v + 0.5), 0.5 + 1e-3) << k;
        }
}

TEST(RasterOutputs, WhatAnOutputCannotHoldIsAnInputError) {
    const TempDir dir;
    write_text(dir / "s.json", depth_scene(R"(, "near": 0.5, "far": 20)"));
    write_text(dir / "keep.png", "earlier");
    std::string e = input_error_of([&] { render_to(dir / "s.json", dir / "keep.png"); });
    EXPECT_NE(e.find("keep.png"), std::string::npos) << e;
    EXPECT_NE(e.find("\"depth\" AOV"), std::string::npos) << e;
    EXPECT_EQ(read_bytes(dir / "keep.png"), "earlier");
    EXPECT_EQ(listing(dir.path()), (std::set<std::string>{"keep.png", "s.json"}));

    e = input_error_of([&] { render_to(dir / "s.json", dir / "s.jpg", {"output.aovs=[]", "output.bits=16"}); });
    EXPECT_NE(e.find("JPEG holds 8 bits"), std::string::npos) << e;
    e = input_error_of([&] { render_to(dir / "s.json", dir / "s.jpg", {"output.aovs=[\"alpha\"]"}); });
    EXPECT_NE(e.find("JPEG has no alpha"), std::string::npos) << e;

    // The clip planes the window depth needs.
    write_text(dir / "s.json", depth_scene(""));
    e = input_error_of([&] { render_to(dir / "s.json", dir / "s.exr"); });
    EXPECT_NE(e.find("camera"), std::string::npos) << e;
    EXPECT_NE(e.find("needs camera.near"), std::string::npos) << e;
    e = input_error_of([&] { render_to(dir / "s.json", dir / "s.exr", {"camera.type=\"orthographic\"", "camera.near=1"}); });
    EXPECT_NE(e.find("needs camera.far"), std::string::npos) << e;
    e = input_error_of([&] { render_to(dir / "s.json", dir / "s.exr", {"camera.near=2", "camera.far=1"}); });
    EXPECT_NE(e.find("camera.far: must be greater than camera.near"), std::string::npos) << e;
    e = input_error_of([&] { render_to(dir / "s.json", dir / "s.exr", {"output.bits=12"}); });
    EXPECT_NE(e.find("output.bits: must be 8 or 16"), std::string::npos) << e;

    // The command line's exit code.
    const CliResult r = run_glanz("render " + quoted(dir / "s.json") + " -o " + quoted(dir / "s.png") + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << r.err;
}

TEST(RasterOutputs, RegionsMergeWithTheNewLayers) {
    const TempDir dir;
    std::string s = depth_scene(R"(, "near": 0.5, "far": 20)");
    s.replace(s.find(R"("aovs": [)"), 9, R"("aovs": ["alpha", )");
    s.replace(s.find(R"("height": 48})"), 13, R"("height": 48, "spp": 4})");
    write_text(dir / "s.json", s);
    render_to(dir / "s.json", dir / "full.exr");
    for (const char* region : {"0,0,64,20", "0,20,64,48"}) {
        RunConfig c;
        c.scene = dir / "s.json";
        c.output = dir / (std::string("part") + region[2] + ".exr");
        c.quiet = true;
        c.threads = 2;
        int x0, y0, x1, y1;
        ASSERT_EQ(std::sscanf(region, "%d,%d,%d,%d", &x0, &y0, &x1, &y1), 4);
        c.region = PixelWindow{x0, y0, x1, y1};
        run_render(c);
    }
    MergeConfig m;
    m.parts = {dir / "part0.exr", dir / "part2.exr"};
    m.output = dir / "merged.exr";
    run_merge(m);
    auto full = read_layers(dir / "full.exr"), merged = read_layers(dir / "merged.exr");
    for (const char* ch : {"A", "window_depth.Z", "eye_normal.X", "eye_normal.Z", "R"}) {
        ASSERT_EQ(merged.count(ch), 1u) << ch;
        EXPECT_EQ(std::memcmp(full[ch].data(), merged[ch].data(), full[ch].size() * sizeof(float)), 0) << ch;
    }
}

}  // namespace
}  // namespace glanz::test
