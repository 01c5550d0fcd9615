#pragma once
// The place that a message gives for a problem inside an input file:
// "<place>: <kind> <file>", the field that names the file and then the
// file; or the file alone where the place already is that file, as for a
// glTF file given as the scene (the scene made of it has no fields that the
// user wrote).
#include <filesystem>
#include <string>

namespace glanz {

inline std::string file_place(const std::string& place, const std::string& kind, const std::string& file) {
    if (std::filesystem::path(place) == std::filesystem::path(file)) return file;
    return place + ": " + (kind.empty() ? file : kind + " " + file);
}

}  // namespace glanz
