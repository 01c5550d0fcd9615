#pragma once
// The EXR encoder (render/exr_file.h), loaded from glanz_exr.so on first use.
#include "core/image_plugin.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace glanz {

// The bytes of the EXR file of `image` (render/exr_file.h says what it
// holds and how it fails). A plugin that is missing or broken is an
// InputError naming its path.
std::vector<unsigned char> encode_exr(const std::filesystem::path& path, const ImageOut& image,
                                      std::optional<std::uint64_t> budget);

// Where the plugin is looked for: beside the running executable, then (for
// the tests, tools and the Python module of a build) where it was built.
std::filesystem::path exr_plugin_path();

}  // namespace glanz
