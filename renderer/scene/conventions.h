#pragma once
// Presets of defaults, chosen by the scene's top-level "conventions" key
// (docs/conventions.md, "Conventions presets"). A preset is data: the keys it
// gives every part of the scene that leaves them out, so explicit values
// always win. Adding a preset is adding one entry to the table in
// conventions.cpp.
#include "scene/json_fields.h"

#include <span>
#include <string>

namespace glanz {

struct ConventionsPreset {
    const char* name;
    // JSON text: {"camera": {…}, "materials": {…}, "objects": {…},
    // "lights": {"<type>": {…}, …}, "ambient": colour}. "materials" also
    // makes the default material of objects without one; "ambient" is added
    // as an ambient light where the scene has none. Every part is optional.
    const char* defaults;
};

// Every preset; the first ("glanz") is the default and changes nothing.
std::span<const ConventionsPreset> conventions_presets();

// The preset that `j` names in its "conventions" key (the first when absent;
// an unknown name is an error on that key), with its defaults filled into
// `j` where `j` has no value. Returns the preset's defaults, whose
// "materials" part the loader reads as the default material.
Json apply_conventions(Json& j, const std::string& file, std::string& name);

}  // namespace glanz
