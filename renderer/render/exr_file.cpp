#include "render/exr_file.h"

#include "core/error.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cstring>
#include <ctime>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

namespace glanz {

namespace {

// The bytes OpenEXR writes, in memory, with the byte budget of
// encoder_fault_after_bytes(). OpenEXR seeks back to rewrite its offset
// table as the file object is destroyed, where it drops any error: a
// refused write is therefore also remembered, for the caller to check after.
class MemoryStream final : public Imf::OStream {
public:
    explicit MemoryStream(std::optional<std::uint64_t> budget) : Imf::OStream("memory"), budget_(budget) {}

    void write(const char c[], int n) override {
        std::size_t size = std::size_t(std::max(n, 0));
        if (budget_) {
            const std::size_t allowed = std::size_t(std::min<std::uint64_t>(size, *budget_));
            *budget_ -= allowed;
            if (allowed < size) refused_ = true;
            size = allowed;
        }
        if (bytes_.size() < pos_ + size) bytes_.resize(pos_ + size);
        if (size) std::memcpy(bytes_.data() + pos_, c, size);
        pos_ += size;
        if (refused_) throw std::runtime_error("no space left");
    }
    std::uint64_t tellp() override { return pos_; }
    void seekp(std::uint64_t pos) override { pos_ = std::size_t(pos); }

    bool refused() const { return refused_; }
    std::vector<unsigned char> take() { return std::move(bytes_); }

private:
    std::vector<unsigned char> bytes_;
    std::size_t pos_ = 0;
    std::optional<std::uint64_t> budget_;
    bool refused_ = false;
};

bool compression_of(const std::string& name, Imf::Compression& c) {
    static const std::pair<const char*, Imf::Compression> names[] = {
        {"none", Imf::NO_COMPRESSION},       {"rle", Imf::RLE_COMPRESSION},     {"zips", Imf::ZIPS_COMPRESSION},
        {"zip", Imf::ZIP_COMPRESSION},       {"piz", Imf::PIZ_COMPRESSION},     {"pxr24", Imf::PXR24_COMPRESSION},
        {"b44", Imf::B44_COMPRESSION},       {"b44a", Imf::B44A_COMPRESSION},   {"dwaa", Imf::DWAA_COMPRESSION},
        {"dwab", Imf::DWAB_COMPRESSION}};
    for (const auto& [n, value] : names)
        if (name == n) {
            c = value;
            return true;
        }
    return false;
}

// OpenImageIO's names for the EXR standard string attributes: written
// under the EXR name, they read back under OpenImageIO's.
std::string exr_name(const std::string& name) {
    if (name == "DateTime") return "capDate";
    if (name == "ImageDescription" || name == "description") return "comments";
    if (name == "Copyright") return "owner";
    return name;
}

// The local time as EXR's capDate holds it, "YYYY:MM:DD hh:mm:ss".
std::string local_time_now() {
    const std::time_t now = std::time(nullptr);
    std::tm t{};
    char text[32] = "";
    if (::localtime_r(&now, &t)) std::strftime(text, sizeof text, "%Y:%m:%d %H:%M:%S", &t);
    return text;
}

std::vector<unsigned char> encode(const std::filesystem::path& path, const ImageOut& image,
                                  std::optional<std::uint64_t> budget) {
    auto fail = [&](const std::string& why) -> std::runtime_error {
        return std::runtime_error(path.string() + ": cannot encode the image: " + why);
    };
    if (image.type != PixelType::f32) throw fail("EXR is written as float");
    if (image.width < 1 || image.height < 1) throw fail("no pixels");
    if (image.channels < 1 || std::size_t(image.channels) != image.channel_names.size())
        throw fail(std::to_string(image.channels) + " channels with " + std::to_string(image.channel_names.size()) +
                   " names");
    const Imath::Box2i data(Imath::V2i(image.x, image.y),
                            Imath::V2i(image.x + image.width - 1, image.y + image.height - 1));
    const Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i((image.full_width > 0 ? image.full_width : image.width) - 1,
                                                            (image.full_height > 0 ? image.full_height : image.height) - 1));

    Imf::Compression compression = Imf::ZIP_COMPRESSION;
    for (const auto& [name, value] : image.attributes)
        if (name == "compression" && !compression_of(value, compression))
            throw fail("no EXR compression \"" + value + "\"");
    for (std::size_t c = 0; c < image.channel_names.size(); ++c)
        if (std::count(image.channel_names.begin(), image.channel_names.begin() + c, image.channel_names[c]))
            throw fail("two channels named \"" + image.channel_names[c] + "\"");

    MemoryStream stream(budget);
    try {
        Imf::Header header(display, data);
        header.compression() = compression;
        bool dated = false;
        for (const auto& [name, value] : image.attributes) {
            if (name == "compression") continue;
            const std::string n = exr_name(name);
            dated = dated || n == "capDate";
            header.insert(n, Imf::StringAttribute(value));
        }
        if (!dated) header.insert("capDate", Imf::StringAttribute(local_time_now()));

        const std::size_t pixel = sizeof(float) * std::size_t(image.channels);
        Imf::FrameBuffer frame;
        for (std::size_t c = 0; c < image.channel_names.size(); ++c) {
            const std::string& name = image.channel_names[c];
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            const char* first = static_cast<const char*>(image.pixels) + c * sizeof(float);
            frame.insert(name, Imf::Slice::Make(Imf::FLOAT, first, data, pixel, pixel * std::size_t(image.width)));
        }
        // No threads of OpenEXR's (no pool to start): even so a 1536² image
        // of 28 channels is written faster than OpenImageIO wrote it.
        // Destroyed before the bytes are taken: it writes the offset table then.
        Imf::OutputFile file(stream, header, 0);
        file.setFrameBuffer(frame);
        file.writePixels(image.height);
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        // Iex's exceptions (OpenEXR's failures), and the stream's refusal.
        if (stream.refused()) throw InputError(path.string() + ": no space left on device");
        throw fail(e.what());
    }
    if (stream.refused()) throw InputError(path.string() + ": no space left on device");
    return stream.take();
}

}  // namespace

}  // namespace glanz

extern "C" glanz::ExrEncoder glanz_exr_encoder() { return &glanz::encode; }
