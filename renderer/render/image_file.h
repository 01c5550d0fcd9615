#pragma once
// Image files made in memory with OpenImageIO and written by glanz itself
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
std::vector<unsigned char> encode_image(const std::filesystem::path& path, const OIIO::ImageSpec& spec,
                                        OIIO::TypeDesc type, const void* pixels);

// encode_image, then write_file_atomically.
void write_image_file(const std::filesystem::path& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                      const void* pixels);

// A fault for testing, never set in normal use: the memory the encoder
// writes into takes this many bytes, counting rewrites (OpenEXR writes its
// offset table twice), and refuses the rest, as a full disk would if the
// encoder wrote to it directly. The encode then fails as on a full disk
// (InputError "PATH: no space left on device"). For the formats written
// through a memory stream (EXR, PNG, JPEG); not for JPEG, whose library
// would end the process.
std::optional<std::uint64_t>& encoder_fault_after_bytes();

}  // namespace glanz
