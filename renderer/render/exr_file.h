#pragma once
// EXR files encoded through OpenEXR, without OpenImageIO's plugin
// (core/image_plugin.h): a render to EXR then never loads OpenImageIO. The
// file holds what OpenImageIO 2.4's EXR writer made of the same image (so
// that its reader, and compare and merge through it, see the same): float
// channels under their names, scanlines of increasing y, the data window at
// (x, y) within a display window from (0, 0), the "compression" attribute
// as the compression, every other attribute a string attribute of its name
// (OpenImageIO's names for the EXR standard ones: DateTime as capDate and so
// on), and capDate the local time when the attributes have no DateTime.
//
// ZIP, the default, is written through OpenEXR's core library with the
// chunks compressed here by libdeflate on all threads; every other
// compression through its C++ library.
//
// Linking OpenEXR's five libraries into glanz costs every start-up (--help
// too) over a millisecond and a megabyte, so this code is a plugin of its
// own, glanz_exr.so, as small as the encoder (render/exr_plugin.h loads it).
// Like glanz_oiio.so it holds no glanz code but its own and the headers',
// and exports only glanz_exr_encoder.
#include "core/image_plugin.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace glanz {

// The bytes of an EXR file of `image`: f32 channels, each named in
// image.channel_names; its "compression" attribute one of none, rle, zips,
// zip, piz, pxr24, b44, b44a, dwaa, dwab (absent: zip). std::runtime_error
// naming `path` when OpenEXR fails; InputError "PATH: no space left on
// device" when `budget` (encoder_fault_after_bytes) runs out, in the rewrite
// of the offset table at the end too.
using ExrEncoder = std::vector<unsigned char> (*)(const std::filesystem::path& path, const ImageOut& image,
                                                  std::optional<std::uint64_t> budget);

}  // namespace glanz

// The plugin's one export.
extern "C" glanz::ExrEncoder glanz_exr_encoder();
