#include "core/image_plugin.h"

#include "core/error.h"

#include <dlfcn.h>
#include <unistd.h>

#include <mutex>

// Defined where the image code is linked in (glanz_oiio_objects), else null.
extern "C" const glanz::ImagePlugin* glanz_image_plugin() __attribute__((weak));

namespace glanz {

std::optional<std::uint64_t>& encoder_fault_after_bytes() {
    static std::optional<std::uint64_t> bytes;
    return bytes;
}

std::filesystem::path image_plugin_path() {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return (ec ? std::filesystem::path() : self.parent_path()) / "glanz_oiio.so";
}

InputError plugin_error(const std::filesystem::path& path, const std::string& what, const std::string& needed_for,
                        const std::string& why) {
    return InputError("cannot load glanz's " + what + " " + path.string() + " (" + needed_for + "): " + why);
}

void* plugin_export(const std::filesystem::path& path, const char* symbol, const std::string& what,
                    const std::string& needed_for) {
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = ::dlerror();
        throw plugin_error(path, what, needed_for, why ? why : "unknown error");
    }
    void* entry = ::dlsym(handle, symbol);
    if (!entry) throw plugin_error(path, what, needed_for, std::string("it has no ") + symbol);
    return entry;
}

namespace {

const ImagePlugin* load() {
    if (glanz_image_plugin) return glanz_image_plugin();
    return plugin_value<const ImagePlugin*>(image_plugin_path(), "glanz_image_plugin", "image plugin",
                                            "needed to read or write images");
}

}  // namespace

const ImagePlugin& image_plugin() {
    // A failed load is tried again on the next call (and fails the same way).
    static std::mutex mutex;
    static const ImagePlugin* plugin = nullptr;
    const std::lock_guard lock(mutex);
    if (!plugin) plugin = load();
    return *plugin;
}

}  // namespace glanz
