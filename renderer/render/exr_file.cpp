#include "render/exr_file.h"

#include "core/error.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <openexr.h>

#include <libdeflate.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <ctime>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

namespace glanz {

namespace {

// The file in memory, written at any offset, with the byte budget of
// encoder_fault_after_bytes(): a write beyond it is refused, and the refusal
// remembered for the caller to check after.
class MemoryFile {
public:
    explicit MemoryFile(std::optional<std::uint64_t> budget) : budget_(budget) {}

    // Writes what the budget allows of the bytes; false if that is not all.
    bool write(std::size_t offset, const void* data, std::size_t size) {
        if (budget_) {
            const std::size_t allowed = std::size_t(std::min<std::uint64_t>(size, *budget_));
            *budget_ -= allowed;
            if (allowed < size) refused_ = true;
            size = allowed;
        }
        if (bytes_.size() < offset + size) bytes_.resize(offset + size);
        if (size) std::memcpy(bytes_.data() + offset, data, size);
        return !refused_;
    }
    void reserve(std::size_t n) { bytes_.reserve(n); }
    bool refused() const { return refused_; }
    std::vector<unsigned char> take() { return std::move(bytes_); }

private:
    std::vector<unsigned char> bytes_;
    std::optional<std::uint64_t> budget_;
    bool refused_ = false;
};

InputError no_space(const std::filesystem::path& path) {
    return InputError(path.string() + ": no space left on device");
}

// A MemoryFile as OpenEXR's C++ library writes it. The library seeks back
// to rewrite its offset table as the file object is destroyed, where it
// drops any error: hence the refusal the caller checks after.
class MemoryStream final : public Imf::OStream {
public:
    explicit MemoryStream(MemoryFile& file) : Imf::OStream("memory"), file_(file) {}

    void write(const char c[], int n) override {
        const std::size_t size = std::size_t(std::max(n, 0));
        const bool written = file_.write(pos_, c, size);
        pos_ += size;
        if (!written) throw std::runtime_error("no space left");
    }
    std::uint64_t tellp() override { return pos_; }
    void seekp(std::uint64_t pos) override { pos_ = std::size_t(pos); }

private:
    MemoryFile& file_;
    std::size_t pos_ = 0;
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

std::runtime_error failure(const std::filesystem::path& path, const std::string& why) {
    return std::runtime_error(path.string() + ": cannot encode the image: " + why);
}

// The attributes as the file holds them: OpenImageIO's names for the
// standard ones, capDate the time of writing where none is given, and no
// "compression" (the header's own field).
std::vector<std::pair<std::string, std::string>> file_attributes(const ImageOut& image) {
    std::vector<std::pair<std::string, std::string>> out;
    bool dated = false;
    for (const auto& [name, value] : image.attributes) {
        if (name == "compression") continue;
        const std::string n = exr_name(name);
        dated = dated || n == "capDate";
        out.emplace_back(n, value);
    }
    if (!dated) out.emplace_back("capDate", local_time_now());
    return out;
}

// Any compression, through OpenEXR's C++ library, one thread.
std::vector<unsigned char> encode_imf(const std::filesystem::path& path, const ImageOut& image,
                                      std::optional<std::uint64_t> budget, Imf::Compression compression,
                                      const Imath::Box2i& data, const Imath::Box2i& display) {
    MemoryFile file(budget);
    MemoryStream stream(file);
    try {
        Imf::Header header(display, data);
        header.compression() = compression;
        for (const auto& [name, value] : file_attributes(image)) header.insert(name, Imf::StringAttribute(value));

        const std::size_t pixel = sizeof(float) * std::size_t(image.channels);
        Imf::FrameBuffer frame;
        for (std::size_t c = 0; c < image.channel_names.size(); ++c) {
            const std::string& name = image.channel_names[c];
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            const char* first = static_cast<const char*>(image.pixels) + c * sizeof(float);
            frame.insert(name, Imf::Slice::Make(Imf::FLOAT, first, data, pixel, pixel * std::size_t(image.width)));
        }
        // Destroyed before the bytes are taken: it writes the offset table then.
        Imf::OutputFile file(stream, header, 0);
        file.setFrameBuffer(frame);
        file.writePixels(image.height);
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        // Iex's exceptions (OpenEXR's failures), and the stream's refusal.
        if (file.refused()) throw no_space(path);
        throw failure(path, e.what());
    }
    if (file.refused()) throw no_space(path);
    return file.take();
}

// --- ZIP, the default: the file's structure by OpenEXR's core library, and
// its chunks (16 scanlines each) compressed here, on all threads, by
// libdeflate, 2–3 times faster than zlib at the same size. What the format
// asks of a chunk: its lines in order, each line's channels in the order of
// their names, each channel's floats little-endian (as in memory here);
// the bytes split into those at even and at odd offsets, one after the
// other; each byte but the first replaced by its difference from the one
// before, plus 128, modulo 256; that compressed as a zlib stream, or the
// chunk stored as it was where that is not smaller.

constexpr int zip_lines = 16;
constexpr int zip_level = 4;  // zlib's level in OpenEXR; libdeflate's 4 is as small

struct Compressor {
    libdeflate_compressor* c = libdeflate_alloc_compressor(zip_level);
    std::vector<unsigned char> raw, tmp, out;  // reused from chunk to chunk
    Compressor() = default;
    Compressor(const Compressor&) : Compressor() {}
    Compressor& operator=(const Compressor&) = delete;
    ~Compressor() { libdeflate_free_compressor(c); }
};

// Chunk `k` of the image's data window: its bytes as the file holds them.
std::vector<unsigned char> zip_chunk(const ImageOut& image, const std::vector<int>& order, int k, Compressor& z) {
    if (!z.c) throw std::bad_alloc();
    const int y0 = k * zip_lines, y1 = std::min(image.height, y0 + zip_lines);
    const std::size_t w = std::size_t(image.width), nc = std::size_t(image.channels);
    const float* pixels = static_cast<const float*>(image.pixels);
    z.raw.resize(std::size_t(y1 - y0) * nc * w * sizeof(float));
    float* out = reinterpret_cast<float*>(z.raw.data());
    for (int y = y0; y < y1; ++y)
        for (const int c : order) {
            const float* row = pixels + std::size_t(y) * w * nc + std::size_t(c);
            for (std::size_t x = 0; x < w; ++x) *out++ = row[x * nc];
        }
    const std::size_t n = z.raw.size();
    z.tmp.resize(n);
    // The split and the differences in one pass: split byte i's difference
    // from split byte i − 1, both read from the raw bytes, so that every
    // output byte is independent of the others (vector code).
    const std::size_t half = n / 2;  // n is a multiple of 4: floats
    const unsigned char* __restrict r = z.raw.data();
    unsigned char* __restrict t = z.tmp.data();
    const auto delta = [](unsigned char b, unsigned char before) { return static_cast<unsigned char>(b - before + 128); };
    t[0] = r[0];
    for (std::size_t j = 1; j < half; ++j) t[j] = delta(r[2 * j], r[2 * j - 2]);
    t[half] = delta(r[1], r[n - 2]);  // the first odd byte after the last even one
    for (std::size_t j = 1; j < half; ++j) t[half + j] = delta(r[2 * j + 1], r[2 * j - 1]);
    z.out.resize(libdeflate_zlib_compress_bound(z.c, n));
    const std::size_t size = libdeflate_zlib_compress(z.c, z.tmp.data(), n, z.out.data(), z.out.size());
    if (size == 0 || size >= n) return z.raw;
    return {z.out.begin(), z.out.begin() + std::ptrdiff_t(size)};
}

// The file as OpenEXR's core library writes it, at the offsets it chooses.
struct Sink {
    MemoryFile file;
    std::string error;  // OpenEXR's last message
};

std::int64_t sink_write(exr_const_context_t, void* user, const void* buffer, std::uint64_t size, std::uint64_t offset,
                        exr_stream_error_func_ptr_t) {
    Sink& s = *static_cast<Sink*>(user);
    return s.file.write(std::size_t(offset), buffer, std::size_t(size)) ? std::int64_t(size) : -1;
}

// OpenEXR calls its error handler with the context locked, where asking it
// for the user data would wait for ever: the sink of this thread's write.
thread_local Sink* current_sink = nullptr;

void sink_error(exr_const_context_t, exr_result_t code, const char* msg) {
    if (current_sink) current_sink->error = msg ? msg : exr_get_default_error_message(code);
}

std::vector<unsigned char> encode_zip(const std::filesystem::path& path, const ImageOut& image,
                                      std::optional<std::uint64_t> budget, const Imath::Box2i& data,
                                      const Imath::Box2i& display) {
    // The chunks first, on all threads, each thread with one compressor.
    std::vector<int> order(std::size_t(image.channels));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return image.channel_names[std::size_t(a)] < image.channel_names[std::size_t(b)]; });
    const int chunks = (image.height + zip_lines - 1) / zip_lines;
    std::vector<std::vector<unsigned char>> packed(static_cast<std::size_t>(chunks));
    tbb::enumerable_thread_specific<Compressor> compressors;
    tbb::parallel_for(0, chunks, [&](int k) { packed[std::size_t(k)] = zip_chunk(image, order, k, compressors.local()); });

    Sink sink{MemoryFile(budget), {}};
    // The chunks, each after its y and size, the offset table and room for
    // the header: no growth on the way.
    std::size_t total = 64 * 1024;
    for (const std::vector<unsigned char>& c : packed) total += c.size() + 16;
    sink.file.reserve(total);
    current_sink = &sink;
    struct Reset {
        ~Reset() { current_sink = nullptr; }
    } reset;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.user_data = &sink;
    init.write_fn = sink_write;
    init.error_handler_fn = sink_error;
    exr_context_t ctxt = nullptr;
    const std::string name = path.string();
    auto check = [&](exr_result_t r) {
        if (r == EXR_ERR_SUCCESS) return;
        if (ctxt) exr_finish(&ctxt);
        if (sink.file.refused()) throw no_space(path);
        if (r == EXR_ERR_OUT_OF_MEMORY) throw std::bad_alloc();
        throw failure(path, sink.error.empty() ? exr_get_default_error_message(r) : sink.error);
    };
    check(exr_start_write(&ctxt, name.c_str(), EXR_WRITE_FILE_DIRECTLY, &init));
    int part = 0;
    check(exr_add_part(ctxt, nullptr, EXR_STORAGE_SCANLINE, &part));
    const exr_attr_box2i_t data_window{{data.min.x, data.min.y}, {data.max.x, data.max.y}};
    const exr_attr_box2i_t display_window{{display.min.x, display.min.y}, {display.max.x, display.max.y}};
    const exr_attr_v2f_t centre{0.f, 0.f};
    check(exr_initialize_required_attr(ctxt, part, &display_window, &data_window, 1.f, &centre, 1.f,
                                       EXR_LINEORDER_INCREASING_Y, EXR_COMPRESSION_ZIP));
    const auto attributes = file_attributes(image);
    bool long_names = false;
    for (const std::string& n : image.channel_names) long_names = long_names || n.size() > 31;
    for (const auto& a : attributes) long_names = long_names || a.first.size() > 31;
    if (long_names) check(exr_set_longname_support(ctxt, 1));
    for (const std::string& n : image.channel_names) {
        const int r = exr_add_channel(ctxt, part, n.c_str(), EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
        check(exr_result_t(r));
    }
    for (const auto& [n, value] : attributes) check(exr_attr_set_string(ctxt, part, n.c_str(), value.c_str()));
    check(exr_write_header(ctxt));
    for (int k = 0; k < chunks; ++k) {
        const std::vector<unsigned char>& c = packed[std::size_t(k)];
        check(exr_write_scanline_chunk(ctxt, part, data.min.y + k * zip_lines, c.data(), c.size()));
    }
    // Writes the offset table, and ends the context whatever it returns.
    const exr_result_t finished = exr_finish(&ctxt);
    ctxt = nullptr;
    check(finished);
    return sink.file.take();
}

std::vector<unsigned char> encode(const std::filesystem::path& path, const ImageOut& image,
                                  std::optional<std::uint64_t> budget) {
    auto fail = [&](const std::string& why) { return failure(path, why); };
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
    if (compression == Imf::ZIP_COMPRESSION) return encode_zip(path, image, budget, data, display);
    return encode_imf(path, image, budget, compression, data, display);
}

}  // namespace

}  // namespace glanz

extern "C" glanz::ExrEncoder glanz_exr_encoder() { return &glanz::encode; }
