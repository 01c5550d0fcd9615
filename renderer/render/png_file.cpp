#include "render/png_file.h"

#include "core/error.h"
#include "core/reused_blocks.h"

#include <libdeflate.h>

#include <algorithm>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

namespace glanz {

namespace {

// libdeflate's level 2 makes the shipped scenes' renders 5–24 % smaller
// than zlib's level 3 did, in about half the time (docs/performance.md);
// higher levels cost more time than they save bytes.
constexpr int deflate_level = 2;

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
    const unsigned char b[4] = {(unsigned char)(v >> 24), (unsigned char)(v >> 16), (unsigned char)(v >> 8),
                                (unsigned char)v};
    out.insert(out.end(), b, b + 4);
}

// A chunk (PNG specification, 5.3): the data's length, the type, the data,
// and the CRC-32 of type and data.
void put_chunk(std::vector<unsigned char>& out, const char (&type)[5], std::span<const unsigned char> data) {
    put_u32(out, std::uint32_t(data.size()));
    const std::size_t from = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put_u32(out, libdeflate_crc32(0, out.data() + from, out.size() - from));
}

struct Words {
    std::vector<unsigned char> bytes;
    Words& u32(std::uint32_t v) {
        put_u32(bytes, v);
        return *this;
    }
    Words& u8(unsigned v) {
        bytes.push_back((unsigned char)v);
        return *this;
    }
};

// The scanlines as PNG stores them: each row is its filter type, 1 (Sub),
// then each byte less the byte of the pixel to its left; 16-bit samples are
// big-endian. Sub on every row costs a pass and compresses renders about as
// well as choosing a filter per row.
TransientBuffer<unsigned char> filtered_rows(const ImageOut& image, bool wide) {
    const std::size_t bpp = std::size_t(image.channels) * (wide ? 2 : 1);
    const std::size_t row = std::size_t(image.width) * bpp;
    TransientBuffer<unsigned char> out((row + 1) * std::size_t(image.height));
    std::vector<unsigned char> bytes(wide ? row : 0);  // a 16-bit row, big-endian
    for (std::size_t y = 0; y < std::size_t(image.height); ++y) {
        const unsigned char* in;
        if (wide) {
            const auto* samples = static_cast<const std::uint16_t*>(image.pixels) + y * (row / 2);
            for (std::size_t k = 0; k < row / 2; ++k) {
                bytes[2 * k] = (unsigned char)(samples[k] >> 8);
                bytes[2 * k + 1] = (unsigned char)(samples[k] & 0xff);
            }
            in = bytes.data();
        } else {
            in = static_cast<const unsigned char*>(image.pixels) + y * row;
        }
        unsigned char* o = out.data() + y * (row + 1);
        o[0] = 1;
        for (std::size_t k = 0; k < bpp; ++k) o[1 + k] = in[k];
        for (std::size_t k = bpp; k < row; ++k) o[1 + k] = (unsigned char)(in[k] - in[k - bpp]);
    }
    return out;
}

struct FreeCompressor {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// The zlib stream of the IDAT data.
TransientBuffer<unsigned char> compressed(const TransientBuffer<unsigned char>& raw) {
    const std::unique_ptr<libdeflate_compressor, FreeCompressor> c(libdeflate_alloc_compressor(deflate_level));
    if (!c) throw std::bad_alloc();
    TransientBuffer<unsigned char> out(libdeflate_zlib_compress_bound(c.get(), raw.size()));
    // Within the bound the stream always fits.
    out.resize(libdeflate_zlib_compress(c.get(), raw.data(), raw.size(), out.data(), out.size()));
    return out;
}

}  // namespace

std::vector<unsigned char> encode_png(const std::filesystem::path& path, const ImageOut& image,
                                      std::optional<std::uint64_t> budget) {
    auto fail = [&](const std::string& why) -> std::runtime_error {
        return std::runtime_error(path.string() + ": cannot encode the image: " + why);
    };
    static constexpr unsigned color_types[] = {0, 4, 2, 6};  // grey, grey + alpha, RGB, RGBA
    if (image.channels < 1 || image.channels > 4) throw fail(std::to_string(image.channels) + " channels");
    if (image.type == PixelType::f32) throw fail("PNG holds integers");
    if (image.width < 1 || image.height < 1) throw fail("no pixels");
    const bool wide = image.type == PixelType::u16;

    std::vector<unsigned char> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    put_chunk(out, "IHDR",
              Words()
                  .u32(std::uint32_t(image.width))
                  .u32(std::uint32_t(image.height))
                  .u8(wide ? 16 : 8)
                  .u8(color_types[image.channels - 1])
                  .u8(0)  // deflate
                  .u8(0)  // the one filter method
                  .u8(0)  // not interlaced
                  .bytes);
    std::string space;
    for (const auto& [key, value] : image.attributes)
        if (key == "oiio:ColorSpace") space = value;
    if (space == "sRGB") {
        // gAMA and cHRM as the sRGB chunk implies them (PNG specification,
        // 11.3.3.5), for readers that know only those; absolute colorimetric.
        put_chunk(out, "gAMA", Words().u32(45455).bytes);
        put_chunk(out, "sRGB", Words().u8(3).bytes);
        put_chunk(out, "cHRM",
                  Words().u32(31270).u32(32900).u32(64000).u32(33000).u32(30000).u32(60000).u32(15000).u32(6000).bytes);
    } else if (space == "Linear") {
        put_chunk(out, "gAMA", Words().u32(100000).bytes);
    }
    put_chunk(out, "oFFs", Words().u32(0).u32(0).u8(0).bytes);  // at 0, 0, in pixels
    for (const auto& [key, value] : image.attributes) {
        // A tEXt keyword is 1–79 Latin-1 characters; glanz's are its own.
        if (key.empty() || key.size() > 79 || key.find('\0') != std::string::npos)
            throw fail("the attribute name '" + key + "' cannot be a PNG keyword");
        std::vector<unsigned char> text(key.begin(), key.end());
        text.push_back(0);
        text.insert(text.end(), value.begin(), value.end());
        put_chunk(out, "tEXt", text);
    }
    // IDAT chunks of at most 1 MiB: a chunk's length must stay below 2^31,
    // and some readers limit it further.
    const TransientBuffer<unsigned char> z = compressed(filtered_rows(image, wide));
    constexpr std::size_t idat_max = std::size_t(1) << 20;
    for (std::size_t from = 0; from < z.size(); from += idat_max)
        put_chunk(out, "IDAT", std::span(z).subspan(from, std::min(idat_max, z.size() - from)));
    put_chunk(out, "IEND", {});
    if (budget && out.size() > *budget) throw InputError(path.string() + ": no space left on device");
    return out;
}

}  // namespace glanz
