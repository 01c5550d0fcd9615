#include "render/image_output.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_plugin.h"
#include "core/srgb.h"
#include "render/exr_plugin.h"
#include "render/png_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <type_traits>
#include <memory>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

namespace {

template <Tonemap M>
[[gnu::always_inline]] inline Color tonemap_as(const Color& c) {
    Color x{std::max(c.r, 0.f), std::max(c.g, 0.f), std::max(c.b, 0.f)};
    if constexpr (M == Tonemap::filmic) return {filmic_curve(x.r), filmic_curve(x.g), filmic_curve(x.b)};
    if constexpr (M == Tonemap::preserve_hue) {
        const float m = max_channel(x);
        if (m > 1.f) x = x / m;
    }
    return clamp01(x);
}

template <Tonemap M>
[[gnu::always_inline]] inline Color display_map_as(const Color& c, float scale) {
    // A colour near the float range times 2^64 overflows: saturated, it keeps its hue.
    return tonemap_as<M>(scale == 1.f ? c : saturate_finite(c * scale));
}

// f.template operator()<M>() for the mode's constant: the mode is chosen
// once for a loop, which then has its tone map inlined.
template <class F>
decltype(auto) with_tonemap(Tonemap mode, F&& f) {
    switch (mode) {
        case Tonemap::filmic: return f.template operator()<Tonemap::filmic>();
        case Tonemap::preserve_hue: return f.template operator()<Tonemap::preserve_hue>();
        case Tonemap::clamp: break;
    }
    return f.template operator()<Tonemap::clamp>();
}

}  // namespace

Color tonemap(const Color& c, Tonemap mode) {
    return with_tonemap(mode, [&]<Tonemap M>() { return tonemap_as<M>(c); });
}

float exposure_scale(const OutputSettings& out) { return std::exp2(out.exposure); }

Color display_map(const Color& c, Tonemap mode, float scale) {
    return with_tonemap(mode, [&]<Tonemap M>() { return display_map_as<M>(c, scale); });
}

void display_map(const Color* in, std::size_t n, Tonemap mode, float scale, Color* out) {
    with_tonemap(mode, [&]<Tonemap M>() {
        for (std::size_t k = 0; k < n; ++k) out[k] = display_map_as<M>(in[k], scale);
    });
}

namespace {

// Layer channel c's value at pixel k: layer[k]'s float component c.
template <class Layer>
const float& component(const Layer& layer, std::size_t k, std::size_t c) {
    using T = typename Layer::value_type;
    static_assert(sizeof(T) % sizeof(float) == 0);
    return reinterpret_cast<const float*>(layer.data())[k * (sizeof(T) / sizeof(float)) + c];
}

// Builds the interleaved channels and their names for an EXR.
void exr_channels(const Film& film, bool display_layer, std::vector<std::string>& names, TransientBuffer<float>& data) {
    const std::size_t n = std::size_t(film.width) * film.height;
    struct Source {
        const float* first;  // pixel 0's value
        std::size_t stride;  // floats from a pixel's value to the next's
    };
    std::vector<Source> sources;
    for_each_layer(film, [&](const std::string&, const std::string& prefix, auto channels, const auto& layer) {
        // A region's part keeps what an 8-bit merge of it shows (render/merge.h).
        if (layer.empty() || (prefix == "display." && !display_layer)) return;
        using T = typename std::decay_t<decltype(layer)>::value_type;
        static_assert(sizeof(T) % sizeof(float) == 0);
        std::size_t c = 0;
        for (const char* ch : channels) {
            names.push_back(prefix + ch);
            sources.push_back({&component(layer, 0, c++), sizeof(T) / sizeof(float)});
        }
    });
    const std::size_t nc = names.size();
    data.resize(n * nc);
    // The colour is saturated where it is summed; the layers are not (a
    // light's share summed over samples, the depth of a hit whose distance
    // overflowed), so every channel is saturated here, where all are written.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t ch = 0; ch < nc; ++ch) {
            const Source s = sources[ch];
            float* out = data.data() + ch;
            for (std::size_t k = r.begin(); k < r.end(); ++k) out[k * nc] = saturate_finite(s.first[k * s.stride]);
        }
    });
}

}  // namespace

namespace {

// How an AOV layer shows in a 16-bit linear PNG beside an 8- or 16-bit
// image, or nullptr where it has no such form (a distance, an id, a colour
// without a tone map).
using SidecarMap = float (*)(float);

float unit_interval(float v) { return std::clamp(v, 0.f, 1.f); }
float signed_unit(float v) { return std::clamp(0.5f * v + 0.5f, 0.f, 1.f); }  // a unit vector's component

SidecarMap sidecar_map(const std::string& aov) {
    if (aov == "window_depth" || aov == "albedo") return unit_interval;
    if (aov == "normal" || aov == "eye_normal") return signed_unit;
    return nullptr;
}

[[noreturn]] void no_integer_form(const std::filesystem::path& path, const std::string& aov) {
    throw InputError(path.string() + ": the \"" + aov + "\" AOV (output.aovs) has no form in an 8- or 16-bit image; "
                     "write an EXR, or ask for window_depth, eye_normal, normal, albedo or alpha, which such outputs hold");
}

std::filesystem::path sidecar_path(const std::filesystem::path& path, const std::string& aov) {
    return path.parent_path() / (path.stem().string() + "." + aov + ".png");
}

}  // namespace

std::vector<std::filesystem::path> image_files(const std::filesystem::path& path, const OutputSettings& out) {
    std::vector<std::filesystem::path> files{path};
    if (check_output_path(path) == ImageFormat::exr) return files;
    for (const Aov a : out.aovs) {
        const std::string name(aov_names[int(a)]);
        if (sidecar_map(name)) files.push_back(sidecar_path(path, name));
    }
    return files;
}

namespace {

// `pixels` pixels of `nc` linear values in [0, 1], rounded to the integers
// of `bits` bits, the first `encoded` channels through the sRGB curve:
// straight from the film, without a float copy of the image (megabytes of
// fresh pages). values(k, n, scratch) gives the values of pixels [k, k + n),
// pixel by pixel, in `scratch` (room for n · nc) or where they already lie;
// n ≤ quantise_run, a run whose loops stay in L1.
constexpr std::size_t quantise_run = 256;

template <class T, class Values>
TransientBuffer<T> quantised(std::size_t pixels, int nc, int encoded, int bits, Values&& values) {
    const float top = float((1u << bits) - 1);
    TransientBuffer<T> q(pixels * std::size_t(nc));
    const Srgb8Table& table = srgb8_table();
    // On the render's threads, which are idle by now. A value does not
    // depend on which thread computes it.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pixels, 16384), [&](const tbb::blocked_range<std::size_t>& r) {
        float scratch[quantise_run * 4];  // nc ≤ 4: RGBA, or a sidecar's 1–3 channels
        for (std::size_t k = r.begin(); k < r.end(); k += quantise_run) {
            const std::size_t n = std::min(quantise_run, r.end() - k);
            const float* v = values(k, n, scratch);
            T* out = q.data() + k * std::size_t(nc);
            const std::size_t m = n * std::size_t(nc);
            if constexpr (sizeof(T) == 1)
                if (encoded == nc) {  // 8-bit sRGB without alpha, the usual case
                    srgb8(table, v, m, out);
                    continue;
                }
            // Copies: a store through T* (unsigned char) could change nc or
            // encoded, which the compiler would then read again and again.
            const int channels = nc, curve = encoded;
            for (std::size_t i = 0; i < m; i += std::size_t(channels))
                for (int c = 0; c < channels; ++c) {
                    if (c >= curve) out[i + c] = T(std::lround(top * v[i + c]));
                    else if constexpr (sizeof(T) == 1) out[i + c] = srgb8(table, v[i + c]);
                    else out[i + c] = T(std::lround(top * srgb_encode(v[i + c])));
                }
        }
    });
    return q;
}

// Encoded here (PNG: render/png_file.h; EXR: render/exr_plugin.h) or by the
// image code (core/image_plugin.h), and written here.
void write_encoded(const std::filesystem::path& path, const ImageOut& image) {
    const std::optional<std::uint64_t> budget = encoder_fault_after_bytes();
    const ImageFormat format = check_output_path(path);
    write_file_atomically(path, format == ImageFormat::png   ? encode_png(path, image, budget)
                                : format == ImageFormat::exr ? encode_exr(path, image, budget)
                                                             : image_plugin().encode(path, image, budget));
}

template <class Values>
void write_integer_file(const std::filesystem::path& path, ImageOut image, int encoded, int bits, Values&& values) {
    image.attributes.emplace_back("Software", "glanz");
    const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
    TransientBuffer<std::uint16_t> wide;
    TransientBuffer<std::uint8_t> narrow;
    if (bits == 16) {
        wide = quantised<std::uint16_t>(n, image.channels, encoded, 16, values);
        image.type = PixelType::u16;
        image.pixels = wide.data();
    } else {
        narrow = quantised<std::uint8_t>(n, image.channels, encoded, 8, values);
        image.type = PixelType::u8;
        image.pixels = narrow.data();
    }
    write_encoded(path, image);
}

// What JPEG cannot hold: 16 bits and an alpha channel.
void check_jpeg(const std::filesystem::path& path, ImageFormat format, int bits, bool alpha) {
    if (format != ImageFormat::jpeg) return;
    if (bits == 16) throw InputError(path.string() + ": JPEG holds 8 bits; output.bits 16 needs .png or .tif");
    if (alpha) throw InputError(path.string() + ": JPEG has no alpha channel; write .png, .tif or .exr for the alpha AOV");
}

}  // namespace

void check_output(const std::filesystem::path& path, const OutputSettings& out) {
    const ImageFormat format = check_output_path(path);
    if (format == ImageFormat::exr) return;
    check_jpeg(path, format, out.bits, std::find(out.aovs.begin(), out.aovs.end(), Aov::alpha) != out.aovs.end());
    for (Aov a : out.aovs) {
        const std::string name(aov_names[int(a)]);
        if (a != Aov::alpha && !sidecar_map(name)) no_integer_form(path, name);
    }
}

void write_image(const Film& film, const Scene& scene, const std::filesystem::path& path, const ImageMetadata& meta) {
    const ImageFormat format = check_output_path(path);
    if (format == ImageFormat::exr) {
        std::vector<std::string> names;
        TransientBuffer<float> data;
        exr_channels(film, meta.display_layer, names, data);
        ImageOut image;
        image.width = film.width;
        image.height = film.height;
        image.channels = int(names.size());
        image.type = PixelType::f32;
        image.pixels = data.data();
        // A region keeps its place: the data window within the full image.
        image.x = film.x0;
        image.y = film.y0;
        image.full_width = film.display_width();
        image.full_height = film.display_height();
        image.channel_names = names;
        image.attributes.emplace_back("compression", "zip");
        for (const auto& kv : meta.attributes) image.attributes.push_back(kv);
        image.attributes.emplace_back("Software", "glanz");
        write_encoded(path, image);
        return;
    }
    if (film.width != film.display_width() || film.height != film.display_height())
        throw InputError(path.string() + ": a region of the image can only be written as EXR");
    const OutputSettings& out = scene.output;
    check_jpeg(path, format, out.bits, !film.coverage.empty());
    // Every layer is checked before any file is written.
    std::vector<std::pair<std::string, std::vector<float>>> sidecars;
    for_each_layer(film, [&](const std::string& aov, const std::string&, auto channels, const auto& layer) {
        if (layer.empty() || aov.empty() || aov == "alpha") return;
        const SidecarMap map = sidecar_map(aov);
        if (!map) no_integer_form(path, aov);
        std::vector<float>& v = sidecars.emplace_back(aov, std::vector<float>()).second;
        v.resize(layer.size() * channels.size());
        for (std::size_t k = 0; k < layer.size(); ++k)
            for (std::size_t c = 0; c < channels.size(); ++c) v[k * channels.size() + c] = map(component(layer, k, c));
    });

    const bool alpha = !film.coverage.empty();
    const bool resolved = film.display.size() == film.color.size();
    const float scale = exposure_scale(out);
    ImageOut image;
    image.width = film.width;
    image.height = film.height;
    image.channels = alpha ? 4 : 3;
    image.attributes.emplace_back("oiio:ColorSpace", out.encoding == Encoding::srgb ? "sRGB" : "Linear");
    // The colour as a GL framebuffer cleared to the background with alpha 0
    // holds it, not divided by the alpha: OIIO must not un-premultiply it.
    image.unassociated_alpha = alpha;
    if (format == ImageFormat::jpeg) image.attributes.emplace_back("Compression", "jpeg:95");
    static_assert(sizeof(Color) == 3 * sizeof(float));
    const auto floats = [](const Color* c) { return reinterpret_cast<const float*>(c); };
    write_integer_file(path, image, out.encoding == Encoding::srgb ? 3 : 0, out.bits,
                       [&](std::size_t k, std::size_t n, float* scratch) -> const float* {
        Color shown[quantise_run];
        if (!resolved) display_map(film.color.data() + k, n, out.tonemap, scale, shown);
        const Color* c = resolved ? film.display.data() + k : shown;
        if (!alpha) {
            if (resolved) return floats(c);
            std::copy_n(floats(c), 3 * n, scratch);
            return scratch;
        }
        for (std::size_t i = 0; i < n; ++i) {
            std::copy_n(floats(c + i), 3, scratch + 4 * i);
            scratch[4 * i + 3] = film.coverage[k + i];  // coverage is linear whatever the colour's encoding
        }
        return scratch;
    });
    for (const auto& [aov, layer] : sidecars) {
        const std::vector<float>& values = layer;  // a binding a lambda can capture
        ImageOut side;
        side.width = film.width;
        side.height = film.height;
        side.channels = int(values.size() / film.color.size());
        side.attributes.emplace_back("oiio:ColorSpace", "Linear");
        const std::size_t nc = std::size_t(side.channels);
        write_integer_file(sidecar_path(path, aov), side, 0, 16,
                           [&](std::size_t k, std::size_t, float*) { return values.data() + k * nc; });
    }
}

}  // namespace glanz
