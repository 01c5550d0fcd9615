#pragma once
// Errors that cross the library boundary.
//
// InputError is the user's fault (bad scene, bad file, bad flag): the CLI
// prints its message and exits with code 2. Anything else that escapes is an
// internal failure (exit 1). The message must say what is wrong and where:
// "scene.json: lights[2].cutoff: must be in (0, 90] degrees, got 120".
#include <stdexcept>
#include <string>
#include <utility>

namespace glanz {

struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
    // Where, apart from the message, for callers that are not a terminal
    // (the Python module): the file and the JSON path as the message names
    // them ("lights[2].cutoff"; an override's key as written). Empty when the
    // error has none.
    InputError(const std::string& message, std::string file_, std::string path_)
        : std::runtime_error(message), file(std::move(file_)), path(std::move(path_)) {}
    std::string file, path;
};

}  // namespace glanz
