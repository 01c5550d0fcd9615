#pragma once
// Image files made in memory with OpenImageIO, for glanz to write itself
// (core/atomic_file.h). OpenImageIO 2.4 drops some write errors: PNG reports
// a short write only in geterror(), OpenEXR's rewrite of its offset table at
// close and a failing fclose go unreported, and libjpeg ends the process on a
// write error. A write into memory cannot fail that way, and the bytes then
// go to the disk with every write checked. Memory use is the file's size (up
// to twice that while the buffer grows).
#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace glanz {

// The bytes of the image file in the format of `path`'s extension. An
// encoder failure is an internal error (std::runtime_error naming `path`).
// `budget`: encoder_fault_after_bytes() (core/image_plugin.h), for the
// formats written through a memory stream (EXR, PNG, JPEG; not for JPEG,
// whose library would end the process).
std::vector<unsigned char> encode_image(const std::filesystem::path& path, const OIIO::ImageSpec& spec,
                                        OIIO::TypeDesc type, const void* pixels,
                                        std::optional<std::uint64_t> budget = std::nullopt);

}  // namespace glanz
