// EXR files encoded through OpenEXR (render/exr_file.h, loaded from
// glanz_exr.so by render/exr_plugin.h) against the same image encoded by
// OpenImageIO (the image plugin's encoder, which glanz used before): its
// reader sees the same pixels bit for bit, the same channel names, data and
// display windows, and the same attributes with the same types.
#include "test_util.h"

#include "core/image_plugin.h"
#include "render/exr_plugin.h"
#include "render/image_output.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <regex>
#include <string>
#include <vector>

using namespace glanz;
using namespace glanz::test;

namespace {

struct Decoded {
    OIIO::ImageSpec spec;
    std::vector<float> pixels;
    // Each attribute as "type: value", so that a type that differs shows.
    std::map<std::string, std::string> attributes;
};

Decoded decode(const std::vector<unsigned char>& bytes) {
    Decoded d;
    OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open("image.exr", nullptr, &proxy);
    if (!in) {
        ADD_FAILURE() << "OpenImageIO cannot read the EXR: " << OIIO::geterror();
        return d;
    }
    d.spec = in->spec();
    d.pixels.resize(std::size_t(d.spec.width) * std::size_t(d.spec.height) * std::size_t(d.spec.nchannels));
    EXPECT_TRUE(in->read_image(0, 0, 0, d.spec.nchannels, OIIO::TypeDesc::FLOAT, d.pixels.data())) << in->geterror();
    for (const OIIO::ParamValue& p : d.spec.extra_attribs)
        d.attributes[p.name().string()] = std::string(p.type().c_str()) + ": " + p.get_string();
    return d;
}

std::uint32_t bits_of(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
}

// Samples of every finite bit pattern, and the edges: ±0, subnormals, the
// largest finite, infinities.
std::vector<float> test_samples(std::size_t n, std::uint32_t seed) {
    std::vector<float> v(n);
    const float edges[] = {0.f, -0.f, 1e-40f, -1e-45f, std::numeric_limits<float>::max(),
                           std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(), 1.f};
    std::uint32_t state = seed;
    for (std::size_t k = 0; k < n; ++k) {
        if (k < std::size(edges)) {
            v[k] = edges[k];
            continue;
        }
        state = state * 1664525u + 1013904223u;
        std::uint32_t u = state;
        if (((u >> 23) & 0xff) == 0xff) u &= ~(1u << 30);  // no NaN: its payload is the reader's to keep
        std::memcpy(&v[k], &u, sizeof u);
    }
    return v;
}

struct Case {
    const char* what;
    int width, height, x, y, full_width, full_height;
    std::vector<std::string> names;
    const char* compression = "zip";
    bool smooth = false;  // a gradient, which ZIP compresses; else every bit pattern, which it cannot
};

}  // namespace

TEST(ExrFile, OpenImageIOReadsWhatItWouldHaveWritten) {
    const ImagePlugin& oiio = *glanz_image_plugin();  // linked in: OpenImageIO's encoder
    const std::vector<Case> cases = {
        {"whole image, RGB", 13, 7, 0, 0, 0, 0, {"R", "G", "B"}},
        {"one channel", 5, 3, 0, 0, 0, 0, {"depth.Z"}},
        // A region's part with the layers write_image names (image_output.cpp).
        {"region with layers", 8, 4, 3, 5, 20, 16,
         {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "depth.Z", "normal.X", "normal.Y", "normal.Z",
          "object.id", "light0.R", "light0.G", "light0.B", "error.R", "error.G", "error.B", "display.R", "display.G",
          "display.B"}},
        // More scanlines than one ZIP chunk (16) holds.
        {"several chunks", 9, 40, 0, 2, 9, 50, {"R", "G", "B"}},
        // Another compression than glanz's, as named to OpenImageIO.
        {"piz", 6, 5, 0, 0, 0, 0, {"R", "G", "B", "A"}, "piz"},
        // Chunks that compress, the last of 3 lines, at an odd data window.
        {"smooth", 33, 35, 1, 3, 40, 40, {"R", "G", "B"}, "zip", true},
    };
    std::uint32_t seed = 1;
    for (const Case& c : cases) {
        const int nc = int(c.names.size());
        std::vector<float> px = test_samples(std::size_t(c.width) * c.height * nc, seed++);
        if (c.smooth)
            for (std::size_t k = 0; k < px.size(); ++k) px[k] = 0.25f + float(k % 97) / 256.f;
        ImageOut image;
        image.width = c.width;
        image.height = c.height;
        image.channels = nc;
        image.type = PixelType::f32;
        image.pixels = px.data();
        image.x = c.x;
        image.y = c.y;
        image.full_width = c.full_width;
        image.full_height = c.full_height;
        image.channel_names = c.names;
        // As write_image gives them, and OpenImageIO's standard names that
        // EXR stores under names of its own; a DateTime, so that the two
        // files' times agree.
        image.attributes = {{"compression", c.compression},
                            {"glanz:scene", "scenes/x.json"},
                            {"glanz:settings", R"({"image":{"width":8}})"},
                            {"glanz:stats", "{\"spp\": 4}\n"},
                            {"DateTime", "2026:01:02 03:04:05"},
                            {"ImageDescription", "a test"},
                            {"Copyright", "nobody"},
                            {"Software", "glanz"}};
        const std::vector<unsigned char> bytes = encode_exr("x.exr", image, std::nullopt);
        const Decoded mine = decode(bytes);
        const Decoded theirs = decode(oiio.encode("x.exr", image, std::nullopt));
        SCOPED_TRACE(c.what);
        // Compressed chunks where they are smaller, stored ones elsewhere:
        // both kinds are read back below.
        const std::size_t raw = px.size() * sizeof(float);
        if (c.smooth) {
            EXPECT_LT(bytes.size(), raw / 4);
        } else if (std::string(c.compression) == "zip") {
            EXPECT_GT(bytes.size(), raw);
        }
        EXPECT_EQ(mine.spec.format, OIIO::TypeDesc::FLOAT);
        EXPECT_EQ(mine.spec.channelformats, theirs.spec.channelformats);
        EXPECT_EQ(mine.spec.channelnames, theirs.spec.channelnames);
        EXPECT_EQ(mine.spec.nchannels, nc);
        EXPECT_EQ(mine.spec.width, c.width);
        EXPECT_EQ(mine.spec.height, c.height);
        EXPECT_EQ(mine.spec.x, c.x);
        EXPECT_EQ(mine.spec.y, c.y);
        EXPECT_EQ(mine.spec.full_x, 0);
        EXPECT_EQ(mine.spec.full_y, 0);
        EXPECT_EQ(mine.spec.full_width, c.full_width ? c.full_width : c.width);
        EXPECT_EQ(mine.spec.full_height, c.full_height ? c.full_height : c.height);
        EXPECT_EQ(mine.spec.tile_width, theirs.spec.tile_width);
        EXPECT_EQ(mine.spec.x, theirs.spec.x);
        EXPECT_EQ(mine.spec.y, theirs.spec.y);
        EXPECT_EQ(mine.spec.full_width, theirs.spec.full_width);
        EXPECT_EQ(mine.spec.full_height, theirs.spec.full_height);
        EXPECT_EQ(mine.attributes, theirs.attributes);
        EXPECT_EQ(mine.attributes.at("compression"), std::string("string: ") + c.compression);
        EXPECT_EQ(mine.attributes.at("Software"), "string: glanz");
        EXPECT_EQ(mine.attributes.at("glanz:stats"), "string: {\"spp\": 4}\n");
        EXPECT_EQ(mine.attributes.at("DateTime"), "string: 2026:01:02 03:04:05");
        EXPECT_EQ(mine.attributes.at("ImageDescription"), "string: a test");
        EXPECT_EQ(mine.attributes.at("Copyright"), "string: nobody");
        ASSERT_EQ(mine.pixels.size(), px.size());
        ASSERT_EQ(theirs.pixels.size(), px.size());
        // Bit for bit, and the values sent: the reader may order the
        // channels its own way, so each is found by its name.
        std::size_t differ = 0, wrong = 0;
        for (std::size_t k = 0; k < px.size(); ++k) differ += bits_of(mine.pixels[k]) != bits_of(theirs.pixels[k]);
        for (int rc = 0; rc < nc; ++rc) {
            const auto at = std::find(c.names.begin(), c.names.end(), mine.spec.channelnames[std::size_t(rc)]);
            ASSERT_NE(at, c.names.end());
            const std::size_t sc = std::size_t(at - c.names.begin());
            for (std::size_t p = 0; p < std::size_t(c.width) * c.height; ++p)
                wrong += bits_of(mine.pixels[p * nc + rc]) != bits_of(px[p * nc + sc]);
        }
        EXPECT_EQ(differ, 0u);
        EXPECT_EQ(wrong, 0u);
    }
}

// A side × side float RGB image of the pixels px.
ImageOut rgb_image(int side, const std::vector<float>& px) {
    ImageOut image;
    image.width = image.height = side;
    image.channels = 3;
    image.type = PixelType::f32;
    image.pixels = px.data();
    image.channel_names = {"R", "G", "B"};
    return image;
}

// Without a DateTime, both writers date the file with the local time.
TEST(ExrFile, DatedWithTheTimeOfWriting) {
    const std::vector<float> px(3, 0.5f);
    ImageOut image = rgb_image(1, px);
    image.attributes = {{"compression", "zip"}, {"Software", "glanz"}};
    const Decoded mine = decode(encode_exr("x.exr", image, std::nullopt));
    const Decoded theirs = decode(glanz_image_plugin()->encode("x.exr", image, std::nullopt));
    const std::regex date(R"(string: \d{4}:\d\d:\d\d \d\d:\d\d:\d\d)");
    ASSERT_TRUE(mine.attributes.count("DateTime"));
    EXPECT_TRUE(std::regex_match(mine.attributes.at("DateTime"), date)) << mine.attributes.at("DateTime");
    std::map<std::string, std::string> a = mine.attributes, b = theirs.attributes;
    a.erase("DateTime");
    b.erase("DateTime");
    EXPECT_EQ(a, b);
}

// An image the encoder cannot write is an internal error naming the file,
// as OpenImageIO's encoder gave: OpenEXR's own exceptions (Iex) too.
TEST(ExrFile, EncoderFailuresNameTheFile) {
    const std::vector<float> px(12, 0.5f);
    const ImageOut image = rgb_image(2, px);
    auto failure = [&](const ImageOut& bad) -> std::string {
        try {
            encode_exr("dir/x.exr", bad, std::nullopt);
        } catch (const InputError& e) {
            return std::string("InputError: ") + e.what();
        } catch (const std::runtime_error& e) {
            return e.what();
        }
        return "no error";
    };
    const std::string prefix = "dir/x.exr: cannot encode the image: ";
    ImageOut bad = image;
    bad.attributes = {{"", "a name OpenEXR refuses"}};  // refused by OpenEXR's core library
    EXPECT_EQ(failure(bad).rfind(prefix, 0), 0u) << failure(bad);
    EXPECT_GT(failure(bad).size(), prefix.size());
    bad = image;
    bad.attributes = {{"compression", "jpeg"}};
    EXPECT_EQ(failure(bad), prefix + "no EXR compression \"jpeg\"");
    bad = image;
    bad.channel_names = {"R", "G"};
    EXPECT_EQ(failure(bad), prefix + "3 channels with 2 names");
    bad = image;
    bad.channel_names = {"R", "G", "R"};
    EXPECT_EQ(failure(bad), prefix + "two channels named \"R\"");
    bad = image;
    bad.type = PixelType::u16;
    EXPECT_EQ(failure(bad), prefix + "EXR is written as float");
    EXPECT_EQ(failure(image), "no error");
}

// write_image's EXR of a region's part with layers: the names, windows,
// attributes and values as the film holds them.
TEST(ExrFile, WriteImageKeepsLayersRegionAndAttributes) {
    Film film;
    film.width = 3;
    film.height = 2;
    film.x0 = 4;
    film.y0 = 1;
    film.full_width = 10;
    film.full_height = 6;
    const std::size_t n = 6;
    for (std::size_t k = 0; k < n; ++k) {
        film.color.push_back(Color(float(k), 0.5f, -1.f));
        film.display.push_back(Color(0.25f, float(k) / 8.f, 1.f));
        film.depth.push_back(float(k) + 0.125f);
    }
    film.color[1].r = std::numeric_limits<float>::infinity();  // saturated as written
    const TempDir dir;
    ImageMetadata meta{{{"glanz:scene", "part.json"}, {"glanz:bits", "8"}}, true};
    write_image(film, Scene{}, dir / "part.exr", meta);
    const Decoded d = decode([&] {
        const std::string s = read_bytes(dir / "part.exr");
        return std::vector<unsigned char>(s.begin(), s.end());
    }());
    EXPECT_EQ(d.spec.channelnames,
              (std::vector<std::string>{"R", "G", "B", "depth.Z", "display.R", "display.G", "display.B"}));
    EXPECT_EQ(d.spec.x, 4);
    EXPECT_EQ(d.spec.y, 1);
    EXPECT_EQ(d.spec.width, 3);
    EXPECT_EQ(d.spec.height, 2);
    EXPECT_EQ(d.spec.full_x, 0);
    EXPECT_EQ(d.spec.full_y, 0);
    EXPECT_EQ(d.spec.full_width, 10);
    EXPECT_EQ(d.spec.full_height, 6);
    EXPECT_EQ(d.attributes.at("compression"), "string: zip");
    EXPECT_EQ(d.attributes.at("Software"), "string: glanz");
    EXPECT_EQ(d.attributes.at("glanz:scene"), "string: part.json");
    EXPECT_EQ(d.attributes.at("glanz:bits"), "string: 8");
    ASSERT_EQ(d.pixels.size(), n * 7);
    for (std::size_t k = 0; k < n; ++k) {
        const float* p = &d.pixels[k * 7];
        EXPECT_EQ(p[0], k == 1 ? std::numeric_limits<float>::max() : float(k)) << k;
        EXPECT_EQ(p[1], 0.5f);
        EXPECT_EQ(p[2], -1.f);
        EXPECT_EQ(p[3], float(k) + 0.125f);
        EXPECT_EQ(p[4], 0.25f);
        EXPECT_EQ(p[5], float(k) / 8.f);
        EXPECT_EQ(p[6], 1.f);
    }
}
