#pragma once
// What the file-reading fuzz targets share: a broken property aborts (the
// fuzzer's crash), and each input is written to a file in a directory of
// the process's own, for the reader under test to open.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace glanz_fuzz {

[[noreturn]] inline void fail(const char* what) {
    std::fprintf(stderr, "%s\n", what);
    std::abort();
}

// <temp>/glanz_<target>_<pid>, made once per process.
inline std::filesystem::path own_dir(const std::string& target) {
    const auto d = std::filesystem::temp_directory_path() / ("glanz_" + target + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

inline void write_input(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

}  // namespace glanz_fuzz
