#include "oiio/image_file.h"

#include "core/error.h"

#include <OpenImageIO/filesystem.h>

#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace glanz {

namespace {

// A growing buffer the encoder writes into (and may read back), with the
// optional byte budget of encoder_fault_after_bytes() (core/image_plugin.h).
class MemoryStream final : public OIIO::Filesystem::IOProxy {
public:
    explicit MemoryStream(std::optional<std::uint64_t> budget) : IOProxy("", Write), budget_(budget) {}
    const char* proxytype() const override { return "glanz-memory"; }
    std::size_t write(const void* buf, std::size_t size) override {
        const std::size_t n = pwrite(buf, size, m_pos);
        m_pos += std::int64_t(n);
        return n;
    }
    std::size_t pwrite(const void* buf, std::size_t size, std::int64_t offset) override {
        const std::lock_guard lock(mutex_);
        if (offset < 0) return 0;
        if (budget_) {
            const std::size_t n = std::size_t(std::min<std::uint64_t>(size, *budget_));
            *budget_ -= n;
            if (n < size) refused_ = true;
            size = n;
        }
        if (bytes_.size() < std::size_t(offset) + size) bytes_.resize(std::size_t(offset) + size);
        if (size) std::memcpy(bytes_.data() + offset, buf, size);
        return size;
    }
    std::size_t read(void* buf, std::size_t size) override {
        const std::size_t n = pread(buf, size, m_pos);
        m_pos += std::int64_t(n);
        return n;
    }
    std::size_t pread(void* buf, std::size_t size, std::int64_t offset) override {
        const std::lock_guard lock(mutex_);
        if (offset < 0 || std::size_t(offset) >= bytes_.size()) return 0;
        size = std::min(size, bytes_.size() - std::size_t(offset));
        std::memcpy(buf, bytes_.data() + offset, size);
        return size;
    }
    std::size_t size() const override { return bytes_.size(); }

    bool refused() const { return refused_; }
    std::vector<unsigned char> take() { return std::move(bytes_); }

private:
    std::vector<unsigned char> bytes_;
    std::optional<std::uint64_t> budget_;
    bool refused_ = false;
    std::mutex mutex_;
};

bool is_tiff(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".tif" || ext == ".tiff";
}

// An anonymous file in memory, for TIFF: OpenImageIO 2.4's TIFF writer
// reads back what it wrote, but its I/O proxy glue cannot read (the file it
// makes through a proxy lacks its directory), so it writes a real file, this one.
class MemoryFile {
public:
    explicit MemoryFile(const std::filesystem::path& shown) : fd_(::memfd_create("glanz-image", MFD_CLOEXEC)) {
        if (fd_ < 0) throw std::runtime_error(shown.string() + ": cannot make a file in memory: " + std::strerror(errno));
    }
    ~MemoryFile() { ::close(fd_); }
    MemoryFile(const MemoryFile&) = delete;
    MemoryFile& operator=(const MemoryFile&) = delete;
    std::string name() const { return "/proc/self/fd/" + std::to_string(fd_); }
    std::vector<unsigned char> take(const std::filesystem::path& shown) const {
        struct stat st {};
        if (::fstat(fd_, &st) != 0) throw std::runtime_error(shown.string() + ": " + std::strerror(errno));
        std::vector<unsigned char> bytes(std::size_t(st.st_size));
        std::size_t done = 0;
        while (done < bytes.size()) {
            const ssize_t r = ::pread(fd_, bytes.data() + done, bytes.size() - done, off_t(done));
            if (r < 0 && errno == EINTR) continue;
            if (r <= 0) throw std::runtime_error(shown.string() + ": cannot read the encoded image back");
            done += std::size_t(r);
        }
        return bytes;
    }

private:
    int fd_;
};

}  // namespace

std::vector<unsigned char> encode_image(const std::filesystem::path& path, const OIIO::ImageSpec& spec,
                                        OIIO::TypeDesc type, const void* pixels, std::optional<std::uint64_t> budget) {
    auto fail = [&](const std::string& why) -> std::runtime_error {
        return std::runtime_error(path.string() + ": cannot encode the image: " + why);
    };
    std::unique_ptr<MemoryStream> stream;
    std::unique_ptr<MemoryFile> file;
    std::string name = path.string();
    std::string error;
    bool ok = false;
    {
        auto out = OIIO::ImageOutput::create(path.string());
        if (!out) throw fail("OpenImageIO cannot write this format: " + OIIO::geterror());
        if (is_tiff(path)) {
            file = std::make_unique<MemoryFile>(path);
            name = file->name();
        } else {
            if (!out->supports("ioproxy")) throw fail("the writer cannot write to memory");
            stream = std::make_unique<MemoryStream>(budget);
            if (!out->set_ioproxy(stream.get())) throw fail(out->geterror());
        }
        ok = out->open(name, spec) && out->write_image(type, pixels) && out->close();
        // The PNG writer reports a short write only here.
        if (out->has_error()) ok = false;
        error = out->geterror();
        // Destroyed before the bytes are taken: a writer may still write as it goes.
    }
    if (stream && stream->refused()) throw InputError(path.string() + ": no space left on device");
    if (!ok) throw fail(error.empty() ? "unknown error" : error);
    return stream ? stream->take() : file->take(path);
}

}  // namespace glanz
