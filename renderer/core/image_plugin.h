#pragma once
// The boundary to OpenImageIO. Debian's libOpenImageIO pulls in some 260
// shared libraries (ffmpeg, OpenCV, gstreamer, ...), whose loading costs a
// process half a second and 130 MB before main: so glanz links none of it,
// and the code that uses it (renderer/oiio/) is a plugin, glanz_oiio.so
// beside the executable, loaded on the first call of image_plugin(). The
// plugin holds no glanz code but its own and the headers' (it is linked
// without glanz_core, with every symbol resolved), so there is no state of
// glanz's twice; it exports one symbol, glanz_image_plugin, and nothing of
// it can interpose on the executable or be interposed by it. What it throws
// (InputError, std::runtime_error) is caught by the executable as ever:
// libstdc++ matches exception types by their mangled name.
//
// Programs that start rarely (the tests, the Python module, the tools) link
// the same code in directly (the CMake target glanz_oiio_objects); then
// image_plugin() returns it without loading anything.
#include "core/error.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace glanz {

struct CompareOptions;
struct CompareReport;
struct IesProfile;
struct Material;

enum class PixelType { u8, u16, f32 };

// An image to encode: interleaved channels, rows from the top.
struct ImageOut {
    int width = 0, height = 0, channels = 0;
    PixelType type = PixelType::u8;
    const void* pixels = nullptr;
    std::vector<std::string> channel_names;  // empty: the format's default (R, G, B, A)
    // The data window's origin within a display window of full_width ×
    // full_height (0: the data window's size), for a region written as EXR.
    int x = 0, y = 0, full_width = 0, full_height = 0;
    std::vector<std::pair<std::string, std::string>> attributes;  // header attributes, strings
    // The colour is not premultiplied by the alpha (OpenImageIO's
    // oiio:UnassociatedAlpha): a reader must not divide it.
    bool unassociated_alpha = false;
};

// An image read back: its header, and its pixels as float when asked for.
struct ImageIn {
    std::string format;  // the reader's name: "openexr", "png", ...
    int width = 0, height = 0, channels = 0;
    int x = 0, y = 0, z = 0, depth = 1, full_x = 0, full_y = 0, full_width = 0, full_height = 0;
    bool deep = false;
    std::vector<std::string> channel_names;
    std::vector<std::pair<std::string, std::string>> attributes;  // the string-valued ones
    std::vector<float> pixels;                                    // width·height·channels, or empty

    const std::string* attribute(const std::string& name) const {
        for (const auto& [k, v] : attributes)
            if (k == name) return &v;
        return nullptr;
    }
};

// Filtered lookups into the diffuse textures of one frame.
class TextureSampler {
public:
    virtual ~TextureSampler() = default;
    // Material m's image, read and made ready for lookups; the handle for
    // sample(). InputError naming the material and the file on failure.
    virtual void* add(const Material& m) = 0;
    // The linear RGB colour at texture coordinates (s, t), t = 0 at the
    // image's top row, over the footprint of the derivatives, wrapped
    // periodically.
    virtual void sample(void* handle, float s, float t, float dsdx, float dtdx, float dsdy, float dtdy,
                        float rgb[3]) const = 0;
};

class ImagePlugin {
public:
    virtual ~ImagePlugin() = default;
    // The bytes of the image file in the format of `path`'s extension
    // (nothing is written). std::runtime_error naming `path` when the
    // encoder fails; InputError when `budget` (encoder_fault_after_bytes)
    // ran out.
    virtual std::vector<unsigned char> encode(const std::filesystem::path& path, const ImageOut& image,
                                              std::optional<std::uint64_t> budget) const = 0;
    // The image file's header, and its pixels if asked for; false with
    // *why set when it cannot be read as an image.
    virtual bool read(const std::filesystem::path& path, bool pixels, ImageIn& image, std::string& why) const = 0;
    // render/compare.h's comparison; the difference image's bytes go to
    // *difference when options.difference is set.
    virtual CompareReport compare(const CompareOptions& options, std::vector<unsigned char>* difference) const = 0;
    // render/ies_plot.h's plot as the bytes of an image file of `path`'s
    // format; intensity(γ, C) in candela.
    virtual std::vector<unsigned char> ies_plot(const IesProfile& profile, int size,
                                                const std::function<double(double, double)>& intensity,
                                                const std::filesystem::path& path) const = 0;
    virtual std::unique_ptr<TextureSampler> texture_sampler() const = 0;
    // The size of material m's diffuse texture (file or embedded bytes),
    // without its pixels; false with *why set when it cannot be opened.
    struct TextureHeader {
        int width = 0, height = 0, channels = 0;
    };
    virtual bool texture_header(const Material& m, TextureHeader& header, std::string& why) const = 0;
};

// A fault for testing, never set in normal use: the memory an encoder
// writes into takes this many bytes, counting rewrites (OpenEXR writes its
// offset table twice), and refuses the rest, as a full disk would if the
// encoder wrote to it directly. The encode then fails as on a full disk
// (InputError "PATH: no space left on device"). For the images glanz
// renders (render/image_output.h) in EXR and PNG.
std::optional<std::uint64_t>& encoder_fault_after_bytes();

// The image code: linked in, or the plugin, loaded on the first call. A
// plugin that is missing or broken is an InputError naming its path.
const ImagePlugin& image_plugin();

// Where the plugin is looked for: beside the running executable.
std::filesystem::path image_plugin_path();

// What the export `symbol` of the shared library at `path`, a function
// T symbol(), returns: the library loaded on first use, RTLD_LOCAL, so that
// nothing of it joins the global scope the executable's symbols are looked
// up in, and never unloaded (its code runs until exit). A library that is
// missing, lacks the symbol or returns null is an InputError
// "cannot load glanz's <what> <path> (<needed_for>): <why>".
InputError plugin_error(const std::filesystem::path& path, const std::string& what, const std::string& needed_for,
                        const std::string& why);
void* plugin_export(const std::filesystem::path& path, const char* symbol, const std::string& what,
                    const std::string& needed_for);
template <class T>
T plugin_value(const std::filesystem::path& path, const char* symbol, const std::string& what,
               const std::string& needed_for) {
    const auto entry = reinterpret_cast<T (*)()>(plugin_export(path, symbol, what, needed_for));
    const T value = entry();
    if (!value) throw plugin_error(path, what, needed_for, std::string("its ") + symbol + " returned nothing");
    return value;
}

}  // namespace glanz

// The plugin's one export (and, linked in, what image_plugin() finds).
extern "C" const glanz::ImagePlugin* glanz_image_plugin();
