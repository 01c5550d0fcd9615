#include "scene/conventions.h"

#include <vector>

namespace glanz {

namespace {

// OpenGL's fixed-function defaults (OpenGL 2.1, tables 6.10 and 6.11): a
// light's attenuation (1, 0, 0), GL_LIGHT_MODEL_TWO_SIDE false,
// GL_LIGHT_MODEL_LOCAL_VIEWER false, GL_LIGHT_MODEL_AMBIENT 0.2, the
// material's ambient 0.2, diffuse 0.8, specular 0, emission 0, shininess 0
// with the Blinn-Phong highlight; a rasterizer has no shadows, and so no
// shadow terminator to smooth.
constexpr const char* opengl = R"({
  "camera": {"viewer": "infinite"},
  "materials": {"ambient": 0.2, "diffuse": 0.8, "specular": 0, "emission": 0, "shininess": 0, "highlight": "blinn"},
  "objects": {"two_sided": false, "terminator": "none"},
  "lights": {
    "point": {"falloff": [1, 0, 0], "shadows": false},
    "spot": {"falloff": [1, 0, 0], "shadows": false},
    "goniometric": {"falloff": [1, 0, 0], "shadows": false},
    "directional": {"shadows": false},
    "quad": {"shadows": false}, "disk": {"shadows": false}, "triangle": {"shadows": false}, "mesh": {"shadows": false}
  },
  "ambient": 0.2
})";

// glTF 2.0's (docs/gltf.md): a material's diffuse is its baseColor, white by
// default, with the Lambertian 1/π ("over_pi") and no highlight;
// doubleSided false; KHR_lights_punctual's inverse-square lights with
// shadows, spots of outerConeAngle π/4 and innerConeAngle 0 with the
// extension's smooth cone. glTF has no ambient light, so none is added.
constexpr const char* gltf = R"({
  "materials": {"diffuse": 1, "specular": 0, "over_pi": true},
  "objects": {"two_sided": false},
  "lights": {
    "point": {"falloff": "inverse-square", "shadows": true},
    "spot": {"falloff": "inverse-square", "cutoff": 45, "inner": 0, "shadows": true},
    "directional": {"shadows": true}
  }
})";

constexpr ConventionsPreset presets[] = {
    {"glanz", "{}"},
    {"opengl", opengl},
    {"gltf", gltf},
};

// The keys of `defaults` that `target` (an object) does not have.
void fill(Json& target, const Json& defaults) {
    if (!target.is_object()) return;  // the reader reports the wrong type
    for (const auto& [key, value] : defaults.items())
        if (!target.contains(key)) target[key] = value;
}

}  // namespace

std::span<const ConventionsPreset> conventions_presets() { return presets; }

Json apply_conventions(Json& j, const std::string& file, std::string& name) {
    const ConventionsPreset* preset = &presets[0];
    if (j.is_object() && j.contains("conventions")) {
        std::vector<std::string_view> names;
        for (const ConventionsPreset& p : presets) names.push_back(p.name);
        const Field f{j["conventions"], "conventions", file};
        if (!f.value.is_string()) f.fail("must be a string, got " + f.shown());
        const std::string given = f.value.get<std::string>();
        preset = nullptr;
        for (const ConventionsPreset& p : presets)
            if (given == p.name) preset = &p;
        if (!preset) {
            std::string known;
            for (std::string_view n : names) known += (known.empty() ? "" : ", ") + std::string(n);
            f.fail("must be one of " + known + ", got \"" + given + "\"");
        }
    }
    name = preset->name;
    const Json d = Json::parse(preset->defaults);
    if (!j.is_object()) return d;
    if (d.contains("camera")) {
        if (!j.contains("camera")) j["camera"] = Json::object();
        fill(j["camera"], d["camera"]);
    }
    auto each = [&](const char* list, auto&& f) {
        if (!j.contains(list)) return;
        Json& l = j[list];
        if (l.is_array())
            for (Json& e : l) f(e);
        else if (l.is_object())
            for (auto& [key, e] : l.items()) f(e);
    };
    if (d.contains("materials")) each("materials", [&](Json& m) { fill(m, d["materials"]); });
    if (d.contains("objects")) each("objects", [&](Json& o) { fill(o, d["objects"]); });
    if (d.contains("lights"))
        each("lights", [&](Json& l) {
            if (l.is_object() && l.contains("type") && l["type"].is_string() && d["lights"].contains(l["type"].get<std::string>()))
                fill(l, d["lights"][l["type"].get<std::string>()]);
        });
    if (d.contains("ambient")) {
        bool has_ambient = false;
        each("lights", [&](Json& l) { has_ambient |= l.is_object() && l.contains("type") && l["type"] == "ambient"; });
        if (!j.contains("lights")) j["lights"] = Json::array();
        if (j["lights"].is_array() && !has_ambient) j["lights"].push_back({{"type", "ambient"}, {"intensity", d["ambient"]}});
    }
    return d;
}

}  // namespace glanz
