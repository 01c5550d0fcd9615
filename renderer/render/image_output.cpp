#include "render/image_output.h"

#include "core/atomic_file.h"
#include "core/error.h"

#include <OpenImageIO/filesystem.h>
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
    const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw InputError(path.string() + ": directory " + dir.string() + " does not exist");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path.string() + ": is a directory");
    return f;
}

Color tonemap(const Color& c, Tonemap mode) {
    Color x{std::max(c.r, 0.f), std::max(c.g, 0.f), std::max(c.b, 0.f)};
    if (mode == Tonemap::preserve_hue) {
        const float m = max_channel(x);
        if (m > 1.f) x = x / m;
    }
    return clamp01(x);
}

float srgb_encode(float v) {
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

std::optional<std::uint64_t>& write_fault_after_bytes() {
    static std::optional<std::uint64_t> bytes = []() -> std::optional<std::uint64_t> {
        const char* v = std::getenv("GLANZ_WRITE_FAULT_AFTER_BYTES");
        if (!v || !*v) return std::nullopt;
        return std::strtoull(v, nullptr, 10);
    }();
    return bytes;
}

namespace {

// A file that accepts a budget of bytes and then writes short, as on a full disk.
class FaultyFile final : public OIIO::Filesystem::IOFile {
public:
    FaultyFile(const std::string& name, std::uint64_t budget) : IOFile(name, Write), budget_(budget) {}
    std::size_t write(const void* buf, std::size_t size) override { return IOFile::write(buf, take(size)); }
    std::size_t pwrite(const void* buf, std::size_t size, std::int64_t offset) override {
        return IOFile::pwrite(buf, take(size), offset);
    }

private:
    std::size_t take(std::size_t size) {
        const std::size_t n = std::size_t(std::min<std::uint64_t>(size, budget_));
        budget_ -= n;
        return n;
    }
    std::uint64_t budget_;
};

// Builds the interleaved channels and their names for an EXR.
void exr_channels(const Film& film, const Scene& scene, std::vector<std::string>& names, std::vector<float>& data) {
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
    for (std::size_t j = 0; j < film.lights.size(); ++j)
        layers.push_back({"light" + std::to_string(j) + ".", {"R", "G", "B"},
                          [&, j](std::size_t k, int c) { return (&film.lights[j][k].r)[c]; }});
    (void)scene;
    for (const Layer& l : layers)
        for (const std::string& c : l.channels) names.push_back(l.name + c);
    const std::size_t n = std::size_t(film.width) * film.height;
    data.resize(n * names.size());
    std::size_t ch = 0;
    for (const Layer& l : layers) {
        for (int c = 0; c < int(l.channels.size()); ++c, ++ch)
            for (std::size_t k = 0; k < n; ++k) data[k * names.size() + ch] = l.value(k, c);
    }
}

}  // namespace

void write_image(const Film& film, const Scene& scene, const std::filesystem::path& path, const ImageMetadata& meta) {
    const ImageFormat format = check_output_path(path);
    const std::filesystem::path tmp = temporary_path_for(path);
    // Made before the writer, which may still write to it as it is destroyed.
    std::unique_ptr<FaultyFile> faulty;
    if (write_fault_after_bytes() && (format == ImageFormat::exr || format == ImageFormat::png))
        faulty = std::make_unique<FaultyFile>(tmp.string(), *write_fault_after_bytes());
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) throw std::runtime_error(path.string() + ": OpenImageIO cannot write this format: " + OIIO::geterror());
    if (faulty) out->set_ioproxy(faulty.get());

    OIIO::ImageSpec spec;
    std::vector<float> fdata;
    std::vector<std::uint8_t> bdata;
    if (format == ImageFormat::exr) {
        std::vector<std::string> names;
        exr_channels(film, scene, names, fdata);
        spec = OIIO::ImageSpec(film.width, film.height, int(names.size()), OIIO::TypeDesc::FLOAT);
        spec.channelnames = names;
        spec.attribute("compression", "zip");
        for (const auto& [k, v] : meta.attributes) spec.attribute(k, v);
    } else {
        spec = OIIO::ImageSpec(film.width, film.height, 3, OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        if (format == ImageFormat::jpeg) spec.attribute("Compression", "jpeg:95");
        bdata.resize(std::size_t(film.width) * film.height * 3);
        for (std::size_t k = 0; k < film.color.size(); ++k) {
            const Color c = tonemap(film.color[k], scene.output.tonemap);
            for (int ch = 0; ch < 3; ++ch)
                bdata[3 * k + ch] = std::uint8_t(std::lround(255.f * srgb_encode((&c.r)[ch])));
        }
    }
    spec.attribute("Software", "glanz");

    auto fail = [&](const std::string& what) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error(path.string() + ": " + what);
    };
    if (!out->open(tmp.string(), spec)) {
        // An unwritable place is the user's to fix, like a bad path.
        const std::string why = out->geterror();
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw InputError(path.string() + ": cannot open for writing: " + why);
    }
    const bool ok = format == ImageFormat::exr ? out->write_image(OIIO::TypeDesc::FLOAT, fdata.data())
                                               : out->write_image(OIIO::TypeDesc::UINT8, bdata.data());
    if (!ok) fail("write failed: " + out->geterror());
    if (!out->close()) fail("close failed: " + out->geterror());
    if (const std::error_code ec = commit_temporary(tmp, path))
        throw std::runtime_error(path.string() + ": cannot rename the finished image into place: " + ec.message());
}

}  // namespace glanz
