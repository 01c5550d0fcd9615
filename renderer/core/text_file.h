#pragma once
// Reading a whole input file (scene, IES table, spectrum, CIE data) into
// memory, with the checks every such file needs, in one place: it exists, is
// a regular file, is not absurdly large, and can be read. Errors are
// InputErrors that name the file and what it was meant to be.
#include "core/error.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace glanz {

constexpr std::uintmax_t max_text_file_bytes = 64u << 20;

// That `file` is an input file that exists, is a regular file and has a
// size; returns the size. `what` names the kind of file in messages
// ("scene file", "IES file").
inline std::uintmax_t check_input_file(const std::filesystem::path& file, const std::string& what) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw InputError(name + ": " + what + " not found");
    if (std::filesystem::is_directory(file, ec)) throw InputError(name + ": the " + what + " is a directory");
    if (!std::filesystem::is_regular_file(file, ec)) throw InputError(name + ": " + what + " is not a regular file");
    const auto size = std::filesystem::file_size(file, ec);
    if (ec) throw InputError(name + ": cannot read the " + what + ": " + ec.message());
    return size;
}

// The whole of `file`, checked by check_input_file and against max_bytes.
inline std::string read_text_file(const std::filesystem::path& file, const std::string& what,
                                  std::uintmax_t max_bytes = max_text_file_bytes) {
    const std::string name = file.string();
    if (check_input_file(file, what) > max_bytes)
        throw InputError(name + ": the " + what + " is larger than " + std::to_string(max_bytes >> 20) + " MiB");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(name + ": cannot open the " + what);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(name + ": cannot read the " + what);
    return ss.str();
}

}  // namespace glanz
