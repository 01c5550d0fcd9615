#pragma once
// PNG files encoded here, compressed by libdeflate, without the image plugin
// (core/image_plugin.h): the common output, written by a process that then
// never loads OpenImageIO. The chunks are those OpenImageIO 2.4 writes for
// the same image (sRGB with gAMA and cHRM, or gAMA 1 for linear; oFFs 0,0;
// a tEXt chunk per attribute), so that its reader sees the same pixels and
// attributes, oiio:ColorSpace among them.
#include "core/image_plugin.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace glanz {

// `image` with 1 to 4 channels of u8 or u16 (grey, grey + alpha, RGB,
// RGBA), not premultiplied; its oiio:ColorSpace attribute "sRGB" or
// "Linear" chooses the colour chunks. std::runtime_error naming `path` for an
// image PNG cannot hold; InputError "PATH: no space left on device" when `budget`
// (encoder_fault_after_bytes) runs out.
std::vector<unsigned char> encode_png(const std::filesystem::path& path, const ImageOut& image,
                                      std::optional<std::uint64_t> budget);

}  // namespace glanz
