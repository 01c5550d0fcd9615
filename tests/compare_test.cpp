// `glanz compare`: images with known differences, written here, give their
// exact per-channel errors, counts within the tolerance, edge masks and
// exit codes.
#include "render/compare.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <vector>

namespace glanz {
namespace {

using namespace test;

constexpr int W = 8, H = 4;

// An EXR of W×H pixels with channels R, G, B (and object.id when `ids` is
// given), each pixel's colour from `color`.
void write_exr(const fs::path& file, const std::vector<float>& rgb, const std::vector<float>* ids = nullptr) {
    const int n = ids ? 4 : 3;
    OIIO::ImageSpec spec(W, H, n, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B"};
    if (ids) spec.channelnames.push_back("object.id");
    std::vector<float> px;
    for (int k = 0; k < W * H; ++k) {
        for (int c = 0; c < 3; ++c) px.push_back(rgb[std::size_t(3 * k + c)]);
        if (ids) px.push_back((*ids)[std::size_t(k)]);
    }
    auto out = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(out && out->open(file.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
}

void write_png(const fs::path& file, const std::vector<unsigned char>& rgb) {
    OIIO::ImageSpec spec(W, H, 3, OIIO::TypeDesc::UINT8);
    auto out = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(out && out->open(file.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, rgb.data()));
    out->close();
}

std::size_t at(int x, int y, int c) { return std::size_t(3 * (y * W + x) + c); }

struct Pair {
    TempDir dir;
    fs::path a = dir / "a.exr", b = dir / "b.exr";
    std::vector<float> ca = std::vector<float>(3 * W * H, 0.5f), cb = ca;
};

TEST(Compare, KnownDifferencesGiveTheirErrors) {
    Pair p;
    p.cb[at(1, 1, 0)] = 0.6f;    // beyond 1.5/255
    p.cb[at(2, 2, 1)] = 0.503f;  // within
    write_exr(p.a, p.ca);
    write_exr(p.b, p.cb);
    CompareOptions o;
    o.a = p.a;
    o.b = p.b;
    const CompareReport r = compare_images(o);
    ASSERT_EQ(r.channels.size(), 3u);
    const double dr = double(0.6f - 0.5f), dg = double(0.503f - 0.5f);
    EXPECT_EQ(r.channels[0].name, "R");
    EXPECT_NEAR(r.channels[0].max, dr, 1e-7);
    EXPECT_NEAR(r.channels[0].mean, dr / (W * H), 1e-9);
    EXPECT_NEAR(r.channels[0].rmse, dr / std::sqrt(double(W * H)), 1e-8);
    EXPECT_NEAR(r.channels[1].max, dg, 1e-7);
    EXPECT_NEAR(r.channels[1].mean, dg / (W * H), 1e-10);
    EXPECT_EQ(r.channels[2].max, 0.0);
    EXPECT_EQ(r.compared, W * H);
    EXPECT_EQ(r.outside, 1);
    EXPECT_FALSE(r.failed);  // no --fail: a report only
    // 1 of 32 pixels outside is 3.125 %.
    o.fail_percent = 3.0;
    EXPECT_TRUE(compare_images(o).failed);
    o.fail_percent = 3.2;
    EXPECT_FALSE(compare_images(o).failed);
    o.tolerance = 0.2;
    o.fail_percent = 0.0;
    EXPECT_EQ(compare_images(o).outside, 0);
}

TEST(Compare, EdgesOfTheObjectLayerAreLeftOut) {
    Pair p;
    // Objects 0 | 1 split between columns 3 and 4; the images differ
    // strongly in column 4 and slightly (within) at column 7.
    std::vector<float> ids(W * H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) ids[std::size_t(y * W + x)] = x < 4 ? 0.f : 1.f;
    for (int y = 0; y < H; ++y) p.cb[at(4, y, 2)] = 0.9f;
    p.cb[at(7, 0, 2)] = 0.501f;
    write_exr(p.a, p.ca, &ids);
    write_exr(p.b, p.cb);
    CompareOptions o;
    o.a = p.a;
    o.b = p.b;
    EXPECT_EQ(compare_images(o).outside, H);
    o.edge_pixels = 1;  // columns 3 and 4
    o.difference = p.dir / "d.exr";
    CompareReport r = compare_images(o);
    EXPECT_EQ(r.masked, 2 * H);
    EXPECT_EQ(r.compared, W * H - 2 * H);
    EXPECT_EQ(r.outside, 0);
    EXPECT_NEAR(r.channels[2].max, double(0.501f - 0.5f), 1e-7);
    EXPECT_NEAR(r.channels[2].mean, double(0.501f - 0.5f) / double(r.compared), 1e-10);
    // The difference image: |a − b| where compared, 0 where left out.
    const std::vector<float> d = read_float_pixels(o.difference);
    ASSERT_EQ(d.size(), std::size_t(3 * W * H));
    EXPECT_EQ(d[at(4, 1, 2)], 0.f);
    EXPECT_EQ(d[at(7, 0, 2)], 0.501f - 0.5f);
    EXPECT_EQ(d[at(0, 0, 0)], 0.f);
    o.edge_pixels = 2;  // columns 2 … 5
    o.difference.clear();
    EXPECT_EQ(compare_images(o).masked, 4 * H);
    // The layer may come from a third file.
    const fs::path c = p.dir / "c.exr";
    write_exr(c, p.ca, &ids);
    write_exr(p.a, p.ca);
    o.edges_from = c;
    EXPECT_EQ(compare_images(o).masked, 4 * H);
    o.edges_from.clear();
    EXPECT_NE(input_error_of([&] { compare_images(o); }).find("object layer"), std::string::npos);
}

TEST(Compare, EightBitLevelsAndNotANumber) {
    TempDir dir;
    std::vector<unsigned char> a(3 * W * H, 100), b = a;
    b[at(0, 0, 0)] = 101;  // 1/255: within 1.5/255
    b[at(1, 0, 1)] = 102;  // 2/255: outside
    write_png(dir / "a.png", a);
    write_png(dir / "b.png", b);
    CompareOptions o;
    o.a = dir / "a.png";
    o.b = dir / "b.png";
    const CompareReport r = compare_images(o);
    EXPECT_EQ(r.outside, 1);
    EXPECT_NEAR(r.channels[0].max, 1.0 / 255, 1e-7);
    EXPECT_NEAR(r.channels[1].max, 2.0 / 255, 1e-7);

    Pair p;
    p.cb[at(3, 3, 1)] = NAN;
    write_exr(p.a, p.ca);
    write_exr(p.b, p.cb);
    o.a = p.a;
    o.b = p.b;
    const CompareReport nan = compare_images(o);
    EXPECT_EQ(nan.outside, 1);
    EXPECT_TRUE(std::isinf(nan.channels[1].max));
}

TEST(Compare, TheCommandsExitCodes) {
    Pair p;
    p.cb[at(1, 1, 0)] = 0.6f;
    write_exr(p.a, p.ca);
    write_exr(p.b, p.cb);
    const std::string ab = quoted(p.a) + " " + quoted(p.b);
    CliResult r = run_glanz("compare " + ab);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("31 of 32 pixels"), std::string::npos) << r.out;
    EXPECT_EQ(run_glanz("compare " + ab + " --fail 3").exit_code, 1);
    EXPECT_EQ(run_glanz("compare " + ab + " --fail 3.2").exit_code, 0);
    EXPECT_EQ(run_glanz("compare " + ab + " --tolerance 0.2 --fail 0").exit_code, 0);

    // Bad input: exit 2 and a message naming what is wrong.
    TempDir dir;
    OIIO::ImageSpec spec(W + 1, H, 3, OIIO::TypeDesc::FLOAT);
    std::vector<float> px(std::size_t(3 * (W + 1) * H), 0.f);
    auto out = OIIO::ImageOutput::create((dir / "wide.exr").string());
    ASSERT_TRUE(out && out->open((dir / "wide.exr").string(), spec));
    out->write_image(OIIO::TypeDesc::FLOAT, px.data());
    out->close();
    write_png(dir / "a.png", std::vector<unsigned char>(3 * W * H, 7));
    const std::pair<std::string, std::string> bad[] = {
        {quoted(p.a) + " " + quoted(dir / "wide.exr"), "9x4"},
        {quoted(p.a) + " " + quoted(dir / "missing.exr"), "missing.exr"},
        {quoted(p.a) + " " + quoted(dir / "a.png"), "sRGB"},
        {quoted(p.a), "two images"},
        {ab + " --tolerance -1", "--tolerance"},
        {ab + " --fail 101", "--fail"},
        {ab + " --edges 1", "object layer"},
        {ab + " --edges-from " + quoted(p.a), "--edges"},
        {ab + " --diff " + quoted(dir / "d.bmp"), "d.bmp"},
    };
    for (const auto& [args, expected] : bad) {
        r = run_glanz("compare " + args);
        EXPECT_EQ(r.exit_code, 2) << args;
        EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
    }
}

}  // namespace
}  // namespace glanz
