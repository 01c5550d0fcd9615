// PNG files encoded by glanz (render/png_file.h) against the same
// image encoded by OpenImageIO (the image plugin's encoder): OpenImageIO's
// reader sees the same pixels, bit for bit, and the same attributes.
#include "test_util.h"

#include "core/image_plugin.h"
#include "render/png_file.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

using namespace glanz;
using namespace glanz::test;

namespace {

struct Decoded {
    OIIO::ImageSpec spec;
    std::vector<unsigned char> pixels;  // native type
    std::map<std::string, std::string> attributes;
};

Decoded decode(const std::vector<unsigned char>& bytes, const char* name = "image.png") {
    Decoded d;
    OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open(name, nullptr, &proxy);
    if (!in) {
        ADD_FAILURE() << "OpenImageIO cannot read " << name << ": " << OIIO::geterror();
        return d;
    }
    d.spec = in->spec();
    d.pixels.resize(d.spec.image_bytes());
    EXPECT_TRUE(in->read_image(0, 0, 0, d.spec.nchannels, d.spec.format, d.pixels.data())) << in->geterror();
    for (const OIIO::ParamValue& p : d.spec.extra_attribs) d.attributes[p.name().string()] = p.get_string();
    return d;
}

}  // namespace

TEST(PngFile, OpenImageIOReadsWhatItWouldHaveWritten) {
    const ImagePlugin& oiio = *glanz_image_plugin();  // linked in: OpenImageIO's encoder
    const int w = 13, h = 7;  // odd sizes: no row is a multiple of 4 bytes
    std::uint32_t state = 12345;
    auto next = [&] { return state = state * 1664525u + 1013904223u; };  // every bit pattern of a sample is hit
    int cases = 0;
    for (const int bits : {8, 16})
        for (const int nc : {1, 2, 3, 4})
            for (const char* space : {"sRGB", "Linear"}) {
                std::vector<std::uint8_t> narrow(std::size_t(w) * h * nc);
                std::vector<std::uint16_t> wide(narrow.size());
                for (auto& v : narrow) v = std::uint8_t(next() >> 24);
                for (auto& v : wide) v = std::uint16_t(next() >> 16);
                ImageOut image;
                image.width = w;
                image.height = h;
                image.channels = nc;
                image.type = bits == 16 ? PixelType::u16 : PixelType::u8;
                image.pixels = bits == 16 ? static_cast<const void*>(wide.data()) : narrow.data();
                image.attributes = {{"oiio:ColorSpace", space}, {"Software", "glanz"}};
                image.unassociated_alpha = nc == 2 || nc == 4;
                const std::string what = std::to_string(bits) + " bits, " + std::to_string(nc) + " channels, " + space;
                const Decoded mine = decode(encode_png("x.png", image, std::nullopt));
                const Decoded theirs = decode(oiio.encode("x.png", image, std::nullopt));
                EXPECT_EQ(mine.spec.nchannels, nc) << what;
                EXPECT_EQ(mine.spec.format, theirs.spec.format) << what;
                EXPECT_EQ(mine.spec.channelnames, theirs.spec.channelnames) << what;
                EXPECT_EQ(mine.spec.width, w) << what;
                EXPECT_EQ(mine.spec.height, h) << what;
                EXPECT_EQ(mine.attributes, theirs.attributes) << what;
                EXPECT_EQ(mine.attributes.at("oiio:ColorSpace"), space) << what;
                EXPECT_EQ(mine.attributes.at("Software"), "glanz") << what;
                EXPECT_EQ(mine.pixels, theirs.pixels) << what;
                // And the values themselves, not only agreement (big-endian
                // 16-bit samples decoded to the machine's order).
                const std::vector<unsigned char> sent(
                    static_cast<const unsigned char*>(image.pixels),
                    static_cast<const unsigned char*>(image.pixels) + narrow.size() * (bits == 16 ? 2 : 1));
                if (nc != 2 && nc != 4) {  // braced: EXPECT_EQ ends in an if-else of its own
                    EXPECT_EQ(mine.pixels, sent) << what;
                }
                ++cases;
            }
    EXPECT_EQ(cases, 16);
}

TEST(PngFile, FloatAndBadChannelCountsAreRefused) {
    const std::vector<float> px(12, 0.5f);
    ImageOut image;
    image.width = 2;
    image.height = 2;
    image.channels = 3;
    image.type = PixelType::f32;
    image.pixels = px.data();
    EXPECT_THROW(encode_png("x.png", image, std::nullopt), std::runtime_error);
    image.type = PixelType::u8;
    image.channels = 5;
    EXPECT_THROW(encode_png("x.png", image, std::nullopt), std::runtime_error);
}

