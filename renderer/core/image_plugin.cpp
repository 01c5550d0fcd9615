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

namespace {

const ImagePlugin* load() {
    if (glanz_image_plugin) return glanz_image_plugin();
    const std::string path = image_plugin_path().string();
    auto fail = [&](const std::string& why) {
        return InputError("cannot load glanz's image plugin " + path + " (needed to read or write images): " + why);
    };
    // RTLD_LOCAL: nothing of it joins the global scope the executable's
    // symbols are looked up in. Never unloaded: its code runs until exit.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = ::dlerror();
        throw fail(why ? why : "unknown error");
    }
    using Entry = const ImagePlugin* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "glanz_image_plugin"));
    if (!entry) throw fail("it has no glanz_image_plugin");
    const ImagePlugin* plugin = entry();
    if (!plugin) throw fail("it returned no image code");
    return plugin;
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
