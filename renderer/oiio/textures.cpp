#include "oiio/oiio.h"

#include "core/color.h"
#include "core/error.h"
#include "core/srgb.h"
#include "scene/material.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <map>
#include <mutex>

namespace glanz::oiio {

namespace {

// Material m's diffuse texture opened for reading: its file, or its
// embedded bytes (Material::diffuse_texture_bytes) through a memory proxy
// that lives as long as the reader. `in` is null when the image cannot be
// opened (OIIO::geterror() says why).
struct TextureImage {
    std::unique_ptr<OIIO::Filesystem::IOMemReader> proxy;
    std::unique_ptr<OIIO::ImageInput> in;  // after proxy: closed before it
};

TextureImage open_texture_image(const Material& m) {
    TextureImage t;
    if (!m.diffuse_texture_bytes) {
        t.in = OIIO::ImageInput::open(m.diffuse_texture);
        return t;
    }
    const std::vector<unsigned char>& b = *m.diffuse_texture_bytes;
    t.proxy = std::make_unique<OIIO::Filesystem::IOMemReader>(b.data(), b.size());
    t.in = OIIO::ImageInput::open(m.diffuse_texture, nullptr, t.proxy.get());
    return t;
}


// Linear RGB images in memory, by the name the TextureSystem knows them by.
struct Pixels {
    int width = 0, height = 0;
    std::vector<float> rgb;
};
std::mutex registry_mutex;
std::map<std::string, std::shared_ptr<const Pixels>> registry;

// The TextureSystem's ImageCache opens an image through this instead of a
// file: one untiled, unmipped float image, whose MIP levels the cache makes
// itself ("automip") from these linear values.
class MemoryInput final : public OIIO::ImageInput {
public:
    const char* format_name() const override { return "glanz-linear-rgb"; }
    bool open(const std::string& name, OIIO::ImageSpec& spec) override {
        {
            const std::lock_guard lock(registry_mutex);
            const auto it = registry.find(name);
            if (it == registry.end()) return false;
            pixels_ = it->second;
        }
        m_spec = OIIO::ImageSpec(pixels_->width, pixels_->height, 3, OIIO::TypeDesc::FLOAT);
        spec = m_spec;
        return true;
    }
    bool close() override {
        pixels_.reset();
        return true;
    }
    bool read_native_scanline(int subimage, int miplevel, int y, int, void* data) override {
        if (!pixels_ || subimage != 0 || miplevel != 0 || y < 0 || y >= pixels_->height) return false;
        const std::size_t row = std::size_t(pixels_->width) * 3;
        std::memcpy(data, pixels_->rgb.data() + std::size_t(y) * row, row * sizeof(float));
        return true;
    }

private:
    std::shared_ptr<const Pixels> pixels_;
};

OIIO::ImageInput* make_memory_input() { return new MemoryInput; }

// The image as linear RGB: integer formats decoded from sRGB (unless the
// file says it is linear), float formats as they are; one channel is grey,
// a fourth (alpha) is ignored.
std::shared_ptr<Pixels> read_linear(const Material& m) {
    auto fail = [&](const std::string& why) {
        throw InputError("material " + m.name + ": cannot read its diffuse texture " + m.diffuse_texture + ": " + why);
    };
    const TextureImage image = open_texture_image(m);
    OIIO::ImageInput* in = image.in.get();
    if (!in) fail(OIIO::geterror());
    const OIIO::ImageSpec spec = in->spec();
    const int nc = spec.nchannels;
    if (nc < 1 || spec.width < 1 || spec.height < 1) fail("the image has no pixels");
    auto out = std::make_shared<Pixels>();
    out->width = spec.width;
    out->height = spec.height;
    std::vector<float> raw(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(nc));
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, raw.data())) fail(in->geterror());
    const bool floating = spec.format.is_floating_point();
    const std::string space = spec.get_string_attribute("oiio:ColorSpace");
    const bool encoded = !floating && !OIIO::Strutil::iequals(space, "linear");
    out->rgb.resize(std::size_t(spec.width) * std::size_t(spec.height) * 3);
    // A texel scales a reflectance: a float image's NaN and negative values
    // become 0 and its values above the colours' bound that bound, before
    // the MIP levels mix them with their neighbours.
    constexpr float most = float(max_color_channel);
    for (std::size_t i = 0, n = std::size_t(spec.width) * std::size_t(spec.height); i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            const float x = raw[i * std::size_t(nc) + std::size_t(nc >= 3 ? c : 0)];
            const float linear = encoded ? srgb_decode(x) : x;
            out->rgb[i * 3 + std::size_t(c)] = linear > 0.f ? std::min(linear, most) : 0.f;
        }
    return out;
}


std::atomic<unsigned> frames{0};

// A private TextureSystem per frame: nothing a previous frame cached (a
// file since changed) is seen again.
class Sampler final : public TextureSampler {
public:
    Sampler() : ts_(OIIO::TextureSystem::create(false)), frame_(frames++) {
        ts_->attribute("automip", 1);
        ts_->attribute("accept_untiled", 1);
        // Bilinear within a level, so that a magnified texel's centre shows
        // the texel itself (the default smart bicubic would blur it).
        opt_.swrap = opt_.twrap = OIIO::TextureOpt::WrapPeriodic;
        opt_.interpmode = OIIO::TextureOpt::InterpBilinear;
    }
    ~Sampler() override {
        const std::lock_guard lock(registry_mutex);
        for (const std::string& n : names_) registry.erase(n);
        OIIO::TextureSystem::destroy(ts_);
    }
    Sampler(const Sampler&) = delete;
    Sampler& operator=(const Sampler&) = delete;

    void* add(const Material& m) override {
        const std::string name = "glanz-texture:" + std::to_string(frame_) + ":" + std::to_string(names_.size());
        {
            const std::lock_guard lock(registry_mutex);
            registry[name] = read_linear(m);
            names_.push_back(name);
        }
        const OIIO::ustring uname(name);
        if (!ts_->imagecache()->add_file(uname, make_memory_input, nullptr, true))
            throw InputError("material " + m.name + ": diffuse texture " + m.diffuse_texture + ": " + ts_->geterror());
        OIIO::TextureSystem::TextureHandle* handle = ts_->get_texture_handle(uname);
        if (!handle || !ts_->good(handle))
            throw InputError("material " + m.name + ": diffuse texture " + m.diffuse_texture + ": " + ts_->geterror());
        return handle;
    }
    void sample(void* handle, float s, float t, float dsdx, float dtdx, float dsdy, float dtdy,
                float rgb[3]) const override {
        OIIO::TextureOpt opt = opt_;
        ts_->texture(static_cast<OIIO::TextureSystem::TextureHandle*>(handle), ts_->get_perthread_info(), opt, s, t,
                     dsdx, dtdx, dsdy, dtdy, 3, rgb);
    }

private:
    OIIO::TextureSystem* ts_;
    unsigned frame_;
    OIIO::TextureOpt opt_;
    std::vector<std::string> names_;  // in the registry, removed with the frame
};

}  // namespace

std::unique_ptr<TextureSampler> texture_sampler() { return std::make_unique<Sampler>(); }

bool texture_header(const Material& m, ImagePlugin::TextureHeader& header, std::string& why) {
    const TextureImage image = open_texture_image(m);
    if (!image.in) {
        why = OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = image.in->spec();
    header = {spec.width, spec.height, spec.nchannels};
    return true;
}

}  // namespace glanz::oiio
