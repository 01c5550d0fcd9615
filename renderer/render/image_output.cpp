#include "render/image_output.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/image_file.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <memory>
#include <stdexcept>

namespace glanz {

ImageFormat check_output_path(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    ImageFormat f;
    if (ext == ".exr") f = ImageFormat::exr;
    else if (ext == ".png") f = ImageFormat::png;
    else if (ext == ".jpg" || ext == ".jpeg") f = ImageFormat::jpeg;
    else if (ext == ".tif" || ext == ".tiff") f = ImageFormat::tiff;
    else throw InputError(path.string() + ": unsupported output format \"" + ext + "\" (use .exr, .png, .jpg or .tif)");
    (void)resolve_output_target(path);  // a missing directory, a FIFO or a device
    return f;
}

// K. Narkowicz, "ACES Filmic Tone Mapping Curve" (blog post, 2016): a
// rational fit of the ACES reference rendering and sRGB output transforms,
//     f(x) = x·(2.51·x + 0.03) / (x·(2.43·x + 0.59) + 0.14),
// clamped to [0, 1]. f(0) = 0; f rises monotonically for x ≥ 0 (the
// numerator of f' is 1.408·x² + 0.7028·x + 0.0042 > 0) through f(1) =
// 2.54/3.16 and reaches 1 at the white point x_w = (0.56 + √0.3584)/0.16 ≈
// 7.24, the root of 0.08·x² − 0.56·x − 0.14; beyond it (towards the limit
// 2.51/2.43) it is clamped to 1. Applied per channel, as in the post, without
// the post's 0.6 pre-scale (that is the exposure's to choose).
float filmic_curve(float x) {
    if (!(x > 0.f)) return 0.f;
    // Past the white point the curve is clamped, and x² would overflow.
    if (x >= 8.f) return 1.f;
    return std::min(1.f, x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f));
}

Color tonemap(const Color& c, Tonemap mode) {
    Color x{std::max(c.r, 0.f), std::max(c.g, 0.f), std::max(c.b, 0.f)};
    if (mode == Tonemap::filmic) return {filmic_curve(x.r), filmic_curve(x.g), filmic_curve(x.b)};
    if (mode == Tonemap::preserve_hue) {
        const float m = max_channel(x);
        if (m > 1.f) x = x / m;
    }
    return clamp01(x);
}

float exposure_scale(const OutputSettings& out) { return std::exp2(out.exposure); }

Color display_map(const Color& c, Tonemap mode, float scale) {
    // A colour near the float range times 2^64 overflows: saturated, it keeps its hue.
    return tonemap(scale == 1.f ? c : saturate_finite(c * scale), mode);
}

float srgb_encode(float v) {
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

namespace {

// Builds the interleaved channels and their names for an EXR.
void exr_channels(const Film& film, const Scene& scene, bool display_layer, std::vector<std::string>& names,
                  std::vector<float>& data) {
    struct Layer {
        std::string name;
        std::vector<std::string> channels;
        std::function<float(std::size_t, int)> value;
    };
    std::vector<Layer> layers;
    layers.push_back({"", {"R", "G", "B"}, [&](std::size_t k, int c) { return (&film.color[k].r)[c]; }});
    if (!film.albedo.empty()) layers.push_back({"albedo.", {"R", "G", "B"}, [&](std::size_t k, int c) { return (&film.albedo[k].r)[c]; }});
    if (!film.depth.empty()) layers.push_back({"depth.", {"Z"}, [&](std::size_t k, int) { return film.depth[k]; }});
    if (!film.normal.empty()) layers.push_back({"normal.", {"X", "Y", "Z"}, [&](std::size_t k, int c) { return film.normal[k][c]; }});
    if (!film.position.empty()) layers.push_back({"position.", {"X", "Y", "Z"}, [&](std::size_t k, int c) { return film.position[k][c]; }});
    if (!film.object.empty()) layers.push_back({"object.", {"id"}, [&](std::size_t k, int) { return film.object[k]; }});
    if (!film.error.empty()) layers.push_back({"error.", {"R", "G", "B"}, [&](std::size_t k, int c) { return (&film.error[k].r)[c]; }});
    for (std::size_t j = 0; j < film.lights.size(); ++j)
        layers.push_back({"light" + std::to_string(j) + ".", {"R", "G", "B"},
                          [&, j](std::size_t k, int c) { return (&film.lights[j][k].r)[c]; }});
    // A region's part keeps what an 8-bit merge of it shows (render/merge.h).
    if (display_layer && !film.display.empty())
        layers.push_back({"display.", {"R", "G", "B"}, [&](std::size_t k, int c) { return (&film.display[k].r)[c]; }});
    (void)scene;
    for (const Layer& l : layers)
        for (const std::string& c : l.channels) names.push_back(l.name + c);
    const std::size_t n = std::size_t(film.width) * film.height;
    data.resize(n * names.size());
    // The colour is saturated where it is summed; the layers are not (a
    // light's share summed over samples, the depth of a hit whose distance
    // overflowed), so every channel is saturated here, where all are written.
    std::size_t ch = 0;
    for (const Layer& l : layers) {
        for (int c = 0; c < int(l.channels.size()); ++c, ++ch)
            for (std::size_t k = 0; k < n; ++k) data[k * names.size() + ch] = saturate_finite(l.value(k, c));
    }
}

}  // namespace

void write_image(const Film& film, const Scene& scene, const std::filesystem::path& path, const ImageMetadata& meta) {
    const ImageFormat format = check_output_path(path);
    OIIO::ImageSpec spec;
    std::vector<float> fdata;
    std::vector<std::uint8_t> bdata;
    if (format == ImageFormat::exr) {
        std::vector<std::string> names;
        exr_channels(film, scene, meta.display_layer, names, fdata);
        spec = OIIO::ImageSpec(film.width, film.height, int(names.size()), OIIO::TypeDesc::FLOAT);
        // A region keeps its place: the data window within the full image.
        spec.x = film.x0;
        spec.y = film.y0;
        spec.full_x = 0;
        spec.full_y = 0;
        spec.full_width = film.display_width();
        spec.full_height = film.display_height();
        spec.channelnames = names;
        spec.attribute("compression", "zip");
        for (const auto& [k, v] : meta.attributes) spec.attribute(k, v);
    } else {
        if (film.width != film.display_width() || film.height != film.display_height())
            throw InputError(path.string() + ": a region of the image can only be written as EXR");
        spec = OIIO::ImageSpec(film.width, film.height, 3, OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        if (format == ImageFormat::jpeg) spec.attribute("Compression", "jpeg:95");
        bdata.resize(std::size_t(film.width) * film.height * 3);
        const bool resolved = film.display.size() == film.color.size();
        const float scale = exposure_scale(scene.output);
        for (std::size_t k = 0; k < film.color.size(); ++k) {
            const Color c = resolved ? film.display[k] : display_map(film.color[k], scene.output.tonemap, scale);
            for (int ch = 0; ch < 3; ++ch)
                bdata[3 * k + ch] = std::uint8_t(std::lround(255.f * srgb_encode((&c.r)[ch])));
        }
    }
    spec.attribute("Software", "glanz");
    if (format == ImageFormat::exr) write_image_file(path, spec, OIIO::TypeDesc::FLOAT, fdata.data());
    else write_image_file(path, spec, OIIO::TypeDesc::UINT8, bdata.data());
}

}  // namespace glanz
