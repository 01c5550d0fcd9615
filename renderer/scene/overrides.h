#pragma once
// --set KEY=VALUE: change any scene value by its JSON path before the scene
// is read, so experiments can sweep without editing files.
//   lights.1.intensity=5   lights[1].intensity=5   image.width=320   materials.white.diffuse=[1,0,0]
// A path is written as the error messages print it (lights[1].cutoff) or
// with dots only (lights.1.cutoff), or mixed. A component of digits after
// a dot indexes an array, and is a key of an object; [n] indexes arrays
// only. VALUE is parsed as JSON; if it is not valid JSON it is taken as a
// string (shading=flat). A missing object key is created (and then checked
// like any key of the file); an array index must exist, or be the array's
// length, which appends.
#include "scene/json_fields.h"

#include <string>
#include <vector>

namespace glanz {

// One component of a JSON path: a key or index, and whether it was written [n].
struct JsonPathPart {
    std::string text;
    bool bracketed = false;
};

// Splits "lights[1].cutoff" or "lights.1.cutoff". Throws InputError (the
// message without a prefix) for an empty component or an unclosed bracket.
std::vector<JsonPathPart> split_json_path(const std::string& key);

// VALUE as an override reads it: JSON, or else a plain string. Throws
// InputError, prefixed with `label`, for JSON nested too deep or with a key
// given twice.
Json override_value(const std::string& text, const std::string& label);

// Applies one override to `scene` and returns where its value begins, as
// Field::path spells it: the value it set ("lights[1].cutoff"), or the first
// node it created ("lights[3]" for lights[3].intensity appended to three
// lights). Errors name the override.
std::string apply_override(Json& scene, const std::string& assignment);

}  // namespace glanz
