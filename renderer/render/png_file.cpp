#include "render/png_file.h"

#include "core/error.h"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace glanz {

namespace {

struct Sink {
    std::vector<unsigned char> bytes;
    std::optional<std::uint64_t> budget;
    bool refused = false;
    bool out_of_memory = false;
};

void write_bytes(png_structp png, png_bytep data, png_size_t size) {
    Sink& s = *static_cast<Sink*>(png_get_io_ptr(png));
    std::size_t n = size;
    if (s.budget) {
        n = std::size_t(std::min<std::uint64_t>(size, *s.budget));
        *s.budget -= n;
    }
    try {
        s.bytes.insert(s.bytes.end(), data, data + n);
    } catch (const std::bad_alloc&) {
        s.out_of_memory = true;
        png_error(png, "out of memory");
    }
    if (n < size) {
        s.refused = true;
        png_error(png, "no space left");
    }
}

void flush_bytes(png_structp) {}

// libpng reports an error by longjmp to the setjmp in encode(), whose frame
// holds no C++ object with a destructor; the message is kept for it.
struct ErrorText {
    char text[256] = "";
};

void on_error(png_structp png, png_const_charp message) {
    ErrorText& e = *static_cast<ErrorText*>(png_get_error_ptr(png));
    std::snprintf(e.text, sizeof e.text, "%s", message ? message : "unknown error");
    png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

struct Header {
    int width, height, bit_depth, color_type;
    bool srgb, linear;
};

// Everything libpng does, between its setjmp and its longjmp: no C++
// object lives in this frame.
bool encode(const Header& h, png_text* texts, int ntexts, png_bytepp rows, Sink& sink, ErrorText& error) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, on_error, on_warning);
    if (!png) {
        std::snprintf(error.text, sizeof error.text, "cannot start libpng");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, info ? &info : nullptr);
        return false;
    }
    png_set_write_fn(png, &sink, write_bytes, flush_bytes);
    png_set_IHDR(png, info, png_uint_32(h.width), png_uint_32(h.height), h.bit_depth, h.color_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (h.srgb) png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_ABSOLUTE);
    else if (h.linear) png_set_gAMA(png, info, 1.0);
    png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
    if (ntexts > 0) png_set_text(png, info, texts, ntexts);
    // Level 3 with the Sub filter on every row encodes a 640×480 render in
    // about a third of the time of level 6 with libpng's adaptive filter
    // choice (which tries five filters on each row), for a file about a
    // fifth larger (docs/performance.md); the pixels are the same.
    png_set_compression_level(png, 3);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

std::vector<unsigned char> encode_png(const std::filesystem::path& path, const ImageOut& image,
                                      std::optional<std::uint64_t> budget) {
    auto fail = [&](const std::string& why) -> std::runtime_error {
        return std::runtime_error(path.string() + ": cannot encode the image: " + why);
    };
    static constexpr int color_types[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                          PNG_COLOR_TYPE_RGB_ALPHA};
    if (image.channels < 1 || image.channels > 4) throw fail(std::to_string(image.channels) + " channels");
    if (image.type == PixelType::f32) throw fail("PNG holds integers");
    if (image.width < 1 || image.height < 1) throw fail("no pixels");
    const bool wide = image.type == PixelType::u16;
    Header h{image.width, image.height, wide ? 16 : 8, color_types[image.channels - 1], false, false};
    std::vector<png_text> texts;
    for (const auto& [key, value] : image.attributes) {
        if (key == "oiio:ColorSpace") {
            h.srgb = value == "sRGB";
            h.linear = value == "Linear";
        }
        png_text t{};
        t.compression = PNG_TEXT_COMPRESSION_NONE;
        t.key = const_cast<char*>(key.c_str());
        t.text = const_cast<char*>(value.c_str());
        t.text_length = value.size();
        texts.push_back(t);
    }
    // Rows as PNG stores them: 16-bit samples big-endian, copied; 8-bit ones
    // as they are (libpng copies each row before it filters it).
    const std::size_t row = std::size_t(image.width) * std::size_t(image.channels) * (wide ? 2 : 1);
    std::vector<unsigned char> swapped;
    auto* pixels = static_cast<unsigned char*>(const_cast<void*>(image.pixels));
    if (wide) {
        swapped.resize(row * std::size_t(image.height));
        const auto* in = static_cast<const std::uint16_t*>(image.pixels);
        for (std::size_t k = 0; k < swapped.size() / 2; ++k) {
            swapped[2 * k] = (unsigned char)(in[k] >> 8);
            swapped[2 * k + 1] = (unsigned char)(in[k] & 0xff);
        }
        pixels = swapped.data();
    }
    std::vector<png_bytep> rows(std::size_t(image.height));
    for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = pixels + y * row;
    Sink sink;
    sink.budget = budget;
    ErrorText error;
    const bool ok = encode(h, texts.data(), int(texts.size()), rows.data(), sink, error);
    if (sink.refused) throw InputError(path.string() + ": no space left on device");
    if (sink.out_of_memory) throw std::bad_alloc();
    if (!ok) throw fail(error.text);
    return std::move(sink.bytes);
}

}  // namespace glanz
