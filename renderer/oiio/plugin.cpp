#include "oiio/oiio.h"

#include "oiio/image_file.h"
#include "render/compare.h"

#include <OpenImageIO/imageio.h>

namespace glanz::oiio {

namespace {

OIIO::TypeDesc type_of(PixelType t) {
    switch (t) {
    case PixelType::u8: return OIIO::TypeDesc::UINT8;
    case PixelType::u16: return OIIO::TypeDesc::UINT16;
    case PixelType::f32: break;
    }
    return OIIO::TypeDesc::FLOAT;
}

std::vector<unsigned char> encode(const std::filesystem::path& path, const ImageOut& image,
                                  std::optional<std::uint64_t> budget) {
    const OIIO::TypeDesc type = type_of(image.type);
    OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
    spec.x = image.x;
    spec.y = image.y;
    spec.full_x = 0;
    spec.full_y = 0;
    spec.full_width = image.full_width > 0 ? image.full_width : image.width;
    spec.full_height = image.full_height > 0 ? image.full_height : image.height;
    if (!image.channel_names.empty()) spec.channelnames = image.channel_names;
    for (const auto& [k, v] : image.attributes) spec.attribute(k, v);
    if (image.unassociated_alpha) spec.attribute("oiio:UnassociatedAlpha", 1);
    return encode_image(path, spec, type, image.pixels, budget);
}

bool read(const std::filesystem::path& path, bool pixels, ImageIn& image, std::string& why) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) {
        why = OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    image.format = in->format_name();
    image.width = spec.width;
    image.height = spec.height;
    image.channels = spec.nchannels;
    image.x = spec.x;
    image.y = spec.y;
    image.z = spec.z;
    image.depth = spec.depth;
    image.full_x = spec.full_x;
    image.full_y = spec.full_y;
    image.full_width = spec.full_width;
    image.full_height = spec.full_height;
    image.deep = spec.deep;
    image.channel_names = spec.channelnames;
    for (const OIIO::ParamValue& p : spec.extra_attribs)
        if (p.type() == OIIO::TypeDesc::STRING) image.attributes.emplace_back(p.name().string(), p.get_string());
    if (pixels) {
        image.pixels.resize(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
        if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
            why = in->geterror();
            return false;
        }
    }
    return true;
}

class Plugin final : public ImagePlugin {
public:
    std::vector<unsigned char> encode(const std::filesystem::path& path, const ImageOut& image,
                                      std::optional<std::uint64_t> budget) const override {
        return oiio::encode(path, image, budget);
    }
    bool read(const std::filesystem::path& path, bool pixels, ImageIn& image, std::string& why) const override {
        return oiio::read(path, pixels, image, why);
    }
    CompareReport compare(const CompareOptions& options, std::vector<unsigned char>* difference) const override {
        return oiio::compare(options, difference);
    }
    std::vector<unsigned char> ies_plot(const IesProfile& profile, int size,
                                        const std::function<double(double, double)>& intensity,
                                        const std::filesystem::path& path) const override {
        return oiio::ies_plot(profile, size, intensity, path);
    }
    std::unique_ptr<TextureSampler> texture_sampler() const override { return oiio::texture_sampler(); }
    bool texture_header(const Material& m, TextureHeader& header, std::string& why) const override {
        return oiio::texture_header(m, header, why);
    }
};

}  // namespace

}  // namespace glanz::oiio

extern "C" const glanz::ImagePlugin* glanz_image_plugin() {
    static const glanz::oiio::Plugin plugin;
    return &plugin;
}
