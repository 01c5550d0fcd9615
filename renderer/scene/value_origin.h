#pragma once
// Which values of a scene a command-line option put there (--set, --spp,
// --shading, --target-error, --camera). An error in such a value is the
// option's, not the file's, and its message names the option.
#include <string>
#include <vector>

namespace glanz {

struct ValueOrigin {
    std::string path;    // as Field::path spells it: lights[1].cutoff
    std::string option;  // --set lights[1].cutoff=200
};

// The option among `origins` that set `path` or a value that contains it
// (the most specific, then the last given); null when the file did.
const ValueOrigin* origin_of(const std::vector<ValueOrigin>& origins, const std::string& path);

// Where an error of the value at `path` is, and of the values at `others`
// that it depends on: "scene.json: camera", or, with the options that set
// any of them, "--set camera.eye=[0,1,0], --set camera.target=[0,1,0] on
// scene.json: camera".
std::string value_place(const std::vector<ValueOrigin>& origins, const std::string& file, const std::string& path,
                        const std::vector<std::string>& others = {});

}  // namespace glanz
