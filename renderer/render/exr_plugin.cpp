#include "render/exr_plugin.h"

#include "render/exr_file.h"

#include <mutex>

namespace glanz {

std::filesystem::path exr_plugin_path() {
    // image_plugin_path() is beside the running executable.
    const std::filesystem::path beside = image_plugin_path().parent_path() / "glanz_exr.so";
#ifdef GLANZ_EXR_PLUGIN  // set by renderer/CMakeLists.txt; not in the fuzzers' copy of the library
    // Where it was built, only when it is not beside and that one is there:
    // else an error names the place an installed glanz has it.
    std::error_code ec;
    if (!std::filesystem::exists(beside, ec) && std::filesystem::exists(GLANZ_EXR_PLUGIN, ec)) return GLANZ_EXR_PLUGIN;
#endif
    return beside;
}

std::vector<unsigned char> encode_exr(const std::filesystem::path& path, const ImageOut& image,
                                      std::optional<std::uint64_t> budget) {
    // A failed load is tried again on the next call (and fails the same way).
    static std::mutex mutex;
    static ExrEncoder encoder = nullptr;
    {
        const std::lock_guard lock(mutex);
        if (!encoder)
            encoder = plugin_value<ExrEncoder>(exr_plugin_path(), "glanz_exr_encoder", "EXR plugin", "needed to write EXR");
    }
    return encoder(path, image, budget);
}

}  // namespace glanz
