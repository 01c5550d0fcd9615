// Writing images: the temporary file and rename when the writer fails part
// way (through the byte-budget fault of image_output.h), and the 8-bit sRGB
// encoding after each tonemap, read back with OpenImageIO.
#include "test_util.h"

#include "core/image_plugin.h"
#include "render/image_output.h"

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <vector>

using namespace glanz;
using namespace glanz::test;

namespace {

// Sets one of the writer's faults for one scope, so that no other test sees it.
struct WriteFault {
    WriteFault(std::optional<std::uint64_t>& seam, std::uint64_t bytes) : seam_(seam) { seam_ = bytes; }
    explicit WriteFault(std::uint64_t bytes) : WriteFault(write_fault_after_bytes(), bytes) {}
    ~WriteFault() { seam_.reset(); }
    WriteFault(const WriteFault&) = delete;
    WriteFault& operator=(const WriteFault&) = delete;

private:
    std::optional<std::uint64_t>& seam_;
};

Film flat_film(int width, int height, Color c) {
    Film f;
    f.width = width;
    f.height = height;
    f.color.assign(std::size_t(width) * height, c);
    return f;
}

// A film whose pixels are all different, so that a file cut short anywhere
// is a different file.
Film varied_film(int width, int height) {
    Film f = flat_film(width, height, Color(0));
    for (std::size_t k = 0; k < f.color.size(); ++k)
        f.color[k] = Color(float(k % 13) / 12.f, float(k % 7) / 6.f, float(k) / float(f.color.size()));
    return f;
}

const ImageMetadata meta{{{"glanz:scene", "test.json"}, {"glanz:settings", "{}"}}};

const Film& cut_film() {
    static const Film film = varied_film(16, 8);
    return film;
}

// The size of the file that write_image makes of cut_film().
std::uint64_t full_size(const std::string& ext) {
    const TempDir dir;
    write_image(cut_film(), Scene{}, dir / ("out" + ext), meta);
    return fs::file_size(dir / ("out" + ext));
}

void expect_no_space_error(const InputError& e, const fs::path& out) {
    const std::string expected = out.string() + ": no space left on device";
    EXPECT_EQ(std::string(e.what()), expected);
}

// For every budget n in [first, last) of `seam` the write of cut_film()
// fails as on a full disk (InputError "OUT: no space left on device"), the
// earlier image keeps its bytes and nothing else is left in the directory;
// with a budget of `enough` the new image is written (its pixels are those
// of a write without the fault; the bytes may differ in the header's time).
void expect_cuts_fail_cleanly(std::optional<std::uint64_t>& seam, const std::string& ext, std::uint64_t first,
                              std::uint64_t last, std::uint64_t enough) {
    const TempDir dir;
    const fs::path out = dir / ("out" + ext), reference = dir / ("reference" + ext);
    const Scene scene;
    write_image(flat_film(16, 8, Color(0.25f, 0.5f, 0.75f)), scene, out, meta);
    write_image(cut_film(), scene, reference, meta);
    const std::string before = read_bytes(out);
    const std::vector<float> expected = read_float_pixels(reference);
    ASSERT_FALSE(expected.empty());
    ASSERT_NE(read_float_pixels(out), expected);
    fs::remove(reference);
    const std::set<std::string> files = listing(dir.path());
    for (std::uint64_t n = first; n < last; ++n) {
        const WriteFault fault(seam, n);
        try {
            write_image(cut_film(), scene, out, meta);
            ADD_FAILURE() << ext << ": a write cut at byte " << n << " succeeded";
        } catch (const InputError& e) {
            expect_no_space_error(e, out);
        }
        ASSERT_EQ(read_bytes(out), before) << ext << ", cut at byte " << n;
        ASSERT_EQ(listing(dir.path()), files) << ext << ", cut at byte " << n;
    }
    const WriteFault fits(seam, enough);
    write_image(cut_film(), scene, out, meta);
    EXPECT_EQ(read_float_pixels(out), expected);
    EXPECT_EQ(listing(dir.path()), files);
}

// An EXR holds a table of chunk offsets (8 bytes per chunk) after the
// header, which OpenEXR's core library writes last, when the file is
// closed: a 16×8 ZIP image (16 scanlines per chunk) is one chunk, so the
// last 8 bytes the encoder writes are its table.
constexpr std::uint64_t exr_table = 8;

}  // namespace

// Every cut of the file on the disk, for each format, fails and keeps the
// earlier image. (OpenImageIO 2.4's PNG writer reported a short write only
// in geterror(), its JPEG writer ended the process, and TIFF went unchecked.)
TEST(AtomicWrite, ExrCutAtAnyByteKeepsTheEarlierImage) {
    const std::uint64_t size = full_size(".exr");
    expect_cuts_fail_cleanly(write_fault_after_bytes(), ".exr", 0, size, size);
}

TEST(AtomicWrite, PngCutAtAnyByteKeepsTheEarlierImage) {
    const std::uint64_t size = full_size(".png");
    expect_cuts_fail_cleanly(write_fault_after_bytes(), ".png", 0, size, size);
}

TEST(AtomicWrite, JpegCutAtAnyByteKeepsTheEarlierImage) {
    const std::uint64_t size = full_size(".jpg");
    expect_cuts_fail_cleanly(write_fault_after_bytes(), ".jpg", 0, size, size);
}

TEST(AtomicWrite, TiffCutAtAnyByteKeepsTheEarlierImage) {
    const std::uint64_t size = full_size(".tif");
    expect_cuts_fail_cleanly(write_fault_after_bytes(), ".tif", 0, size, size);
}

// A cut in the offset table, which the encoder writes when it closes the
// file, is an error too: a file with a table of zeros would be renamed
// into place otherwise.
TEST(AtomicWrite, ExrCutInTheOffsetTableKeepsTheEarlierImage) {
    const std::uint64_t size = full_size(".exr");
    expect_cuts_fail_cleanly(encoder_fault_after_bytes(), ".exr", size - exr_table, size, size);
}

// The same through the encoder's stream, at every byte of an EXR
// (render/exr_file.h).
TEST(AtomicWrite, ExrEncoderCutAtAnyByteKeepsTheEarlierImage) {
    const std::uint64_t size = full_size(".exr");
    expect_cuts_fail_cleanly(encoder_fault_after_bytes(), ".exr", 0, size, size);
}

// The same through the encoder's stream, at every byte of a PNG.
TEST(AtomicWrite, PngEncoderCutAtAnyByteKeepsTheEarlierImage) {
    const std::uint64_t size = full_size(".png");
    expect_cuts_fail_cleanly(encoder_fault_after_bytes(), ".png", 0, size, size);
}

namespace {

// IEC 61966-2-1, in double precision.
double srgb(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055; }

Color expected_tonemap(Color c, Tonemap mode) {
    double x[3] = {c.r, c.g, c.b};
    for (double& v : x) v = std::max(v, 0.0);
    const double m = std::max({x[0], x[1], x[2]});
    for (double& v : x) v = mode == Tonemap::preserve_hue && m > 1 ? v / m : std::min(v, 1.0);
    return Color(float(x[0]), float(x[1]), float(x[2]));
}

// 255 · sRGB of a channel in [0, 1], before rounding.
double code_of(float v) { return 255 * srgb(double(v)); }

std::vector<std::uint8_t> read_rgb8(const fs::path& file, int width, int height) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) {
        ADD_FAILURE() << "cannot open " << file << ": " << OIIO::geterror();
        return {};
    }
    EXPECT_EQ(in->spec().width, width);
    EXPECT_EQ(in->spec().height, height);
    EXPECT_EQ(in->spec().nchannels, 3);
    std::vector<std::uint8_t> px(std::size_t(width) * height * 3);
    EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data())) << in->geterror();
    return px;
}

// Linear colours with every channel over [0, 2]: the first are chosen (an
// orange at 4× the display range whose hue preserve-hue keeps, white, black,
// values on the linear segment), the rest a sweep.
Film test_colours(int width, int height) {
    Film f = flat_film(width, height, Color(0));
    const std::vector<Color> chosen = {{4, 2, 1},         {1, 1, 1},          {0, 0, 0},          {1.5f, 1.5f, 1.5f},
                                       {0.001f, 0.002f, 0.003f}, {3, 0.3f, 0.03f}, {0.2f, 8, 0.5f}, {0.9f, 0.1f, 1}};
    const std::size_t n = f.color.size();
    for (std::size_t k = 0; k < n; ++k)
        f.color[k] = k < chosen.size() ? chosen[k]
                                       : Color(2.f * float(k) / float(n), 2.f * float(n - k) / float(n),
                                               2.f * float((k * 7919) % n) / float(n));
    return f;
}

}  // namespace

// PNG is lossless, so each code is the rounded 255 · sRGB(tonemap(c)),
// computed here in double. The library works in float: about six roundings
// of relative size 2^-24 on a value ≤ 1 put its 255 · sRGB within about
// 1e-4 of the double one (3.8e-5 at most over 2^22 even steps of [0, 1]),
// so a code may go either way only where the exact
// value is within 2e-4 of a half; everywhere else it must match exactly.
TEST(EightBitOutput, PngIsTheRoundedSrgbOfTheTonemap) {
    const TempDir dir;
    const Film film = test_colours(64, 64);
    for (const Tonemap mode : {Tonemap::clamp, Tonemap::preserve_hue}) {
        Scene scene;
        scene.output.tonemap = mode;
        const fs::path png = dir / "out.png";
        write_image(film, scene, png, meta);
        const std::vector<std::uint8_t> px = read_rgb8(png, 64, 64);
        ASSERT_EQ(px.size(), film.color.size() * 3);
        int near_half = 0;
        for (std::size_t k = 0; k < film.color.size(); ++k) {
            const Color t = expected_tonemap(film.color[k], mode);
            for (int ch = 0; ch < 3; ++ch) {
                const double x = code_of((&t.r)[ch]);
                const int got = px[3 * k + ch];
                if (std::abs(x - std::floor(x) - 0.5) < 2e-4) {
                    ++near_half;
                    EXPECT_TRUE(got == int(std::floor(x)) || got == int(std::ceil(x))) << k << "," << ch << ": " << x;
                } else {
                    ASSERT_EQ(got, int(std::lround(x))) << "pixel " << k << " channel " << ch << " linear "
                                                        << (&film.color[k].r)[ch] << ", mode " << int(mode);
                }
            }
        }
        EXPECT_LT(near_half, 30);  // 12288 channels × 4e-4 ≈ 5 expected
        std::printf("png, tonemap %d: %d of %zu channels within 2e-4 of a half code\n", int(mode), near_half,
                    3 * film.color.size());
    }
    // The chosen colours by name: clamp turns the orange (4, 2, 1) white,
    // preserve-hue keeps it orange at (1, 0.5, 0.25).
    Scene scene;
    scene.output.tonemap = Tonemap::preserve_hue;
    write_image(film, scene, dir / "hue.png", meta);
    std::vector<std::uint8_t> px = read_rgb8(dir / "hue.png", 64, 64);
    EXPECT_EQ(px[0], 255);
    EXPECT_EQ(px[1], std::lround(255 * srgb(0.5)));   // 188
    EXPECT_EQ(px[2], std::lround(255 * srgb(0.25)));  // 137
    scene.output.tonemap = Tonemap::clamp;
    write_image(film, scene, dir / "clamp.png", meta);
    px = read_rgb8(dir / "clamp.png", 64, 64);
    EXPECT_EQ(px[0], 255);
    EXPECT_EQ(px[1], 255);
    EXPECT_EQ(px[2], 255);
}

// JPEG (quality 95) on flat 16×16 patches aligned to the 16×16 blocks of
// 4:2:0 chroma subsampling: inside a patch only the DC coefficients are
// non-zero, and only pixels at least 4 from a patch edge are compared, out
// of reach of the decoder's chroma upsampling across patches. What remains:
// Y, Cb, Cr rounded to integers (±0.5) plus the DC quantisation (step 2 at
// quality 95 over a DC of 8 × the level: ±0.125), ±0.625 per component;
// back to RGB the worst coefficient sum is B = Y + 1.772 Cb, 2.77 × 0.625 =
// 1.73, and the final rounding adds 0.5: 2.23, so no channel may be off by
// more than 2 codes from the exact sRGB code.
TEST(EightBitOutput, JpegFlatPatchesAreWithinTwoCodes) {
    const TempDir dir;
    const int size = 16, cols = 8, rows = 4, width = cols * size, height = rows * size;
    const Film colours = test_colours(cols, rows);
    Film film = flat_film(width, height, Color(0));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            film.color[std::size_t(y) * width + x] = colours.color[std::size_t(y / size) * cols + x / size];
    for (const Tonemap mode : {Tonemap::clamp, Tonemap::preserve_hue}) {
        Scene scene;
        scene.output.tonemap = mode;
        const fs::path jpg = dir / "out.jpg";
        write_image(film, scene, jpg, meta);
        const std::vector<std::uint8_t> px = read_rgb8(jpg, width, height);
        ASSERT_EQ(px.size(), film.color.size() * 3);
        double worst = 0;
        for (int p = 0; p < cols * rows; ++p) {
            const Color t = expected_tonemap(colours.color[p], mode);
            for (int y = 4; y < size - 4; ++y)
                for (int x = 4; x < size - 4; ++x) {
                    const std::size_t k = std::size_t((p / cols) * size + y) * width + (p % cols) * size + x;
                    for (int ch = 0; ch < 3; ++ch) {
                        const double err = px[3 * k + ch] - std::lround(code_of((&t.r)[ch]));
                        worst = std::max(worst, std::abs(err));
                        ASSERT_LE(std::abs(err), 2) << "patch " << p << " channel " << ch << ", mode " << int(mode);
                    }
                }
        }
        std::printf("jpeg, tonemap %d: largest error %g codes\n", int(mode), worst);
    }
}
