// gl_reference: renders one triangle mesh with a real OpenGL rasterizer
// (Mesa's OSMesa, headless), so that glanz's flat / Gouraud / Phong images can
// be compared with what OpenGL itself produces.
//
//   gl_reference INPUT.json OUTPUT.exr|OUTPUT.pfm
//
// flat and gouraud use fixed-function lighting; phong uses a GLSL shader that
// evaluates the same equation per fragment. The conventions are listed in
// README.md next to this file. Exit codes: 0 ok, 2 bad input, 1 GL failure.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"

namespace glanz::gl_reference {

using json = nlohmann::json;
using Vec3 = std::array<double, 3>;
// Column-major, as glLoadMatrixf and glUniformMatrix4fv(..., GL_FALSE, ...) expect.
using Mat4 = std::array<float, 16>;

enum class Mode { flat, gouraud, phong };

struct Camera {
    Vec3 eye{}, target{}, up{};
    double fovy = 0, near = 0, far = 0;
    bool orthographic = false;
    double height = 2;  // orthographic: the view height; the width follows the aspect
};

struct Light {
    Vec3 position{};
    Vec3 diffuse{}, specular{};  // GL_DIFFUSE, GL_SPECULAR (both light.color unless given)
    Vec3 ambient{};              // GL_AMBIENT
    Vec3 attenuation{1, 0, 0};
};

struct Material {
    Vec3 ambient{}, diffuse{}, specular{}, emission{};
    double shininess = 0;
};

// A diffuse texture for fixed-function GL_MODULATE: a float image (its
// values are linear, as uploaded), row 0 = the image's top.
struct Texture {
    int width = 0, height = 0;
    std::vector<float> rgb;  // 3 per texel, row 0 at the top
    bool linear = false;     // GL_LINEAR, else GL_NEAREST (both without MIP levels)
};

struct Input {
    int width = 0, height = 0;
    Camera camera;
    std::vector<float> positions;  // 3 per vertex, world space
    std::vector<float> normals;    // 3 per vertex, normalised on load unless `normalize` is false
    std::vector<float> uvs;        // 2 per vertex with a texture, else empty
    std::optional<Texture> texture;
    std::vector<unsigned> indices;  // 3 per triangle
    Light light;
    Vec3 ambient{};
    Material material;
    std::optional<Material> back_material;  // GL_BACK, where it differs from GL_FRONT
    bool separate_specular = false;          // GL_LIGHT_MODEL_COLOR_CONTROL
    bool normalize = true;                   // GL_NORMALIZE, and the normals as given
    // Every state the input leaves out stays at GL's own default: nothing
    // but the light's position (and what is given) is set.
    bool gl_defaults = false;
    std::set<std::string> given;  // with gl_defaults: the keys that were given
    Mode mode = Mode::phong;
    bool provoking_last = true;
    bool two_sided = true;
    bool clamp_vertex_colors = true;
    bool local_viewer = true;
    Vec3 background{};
};

// ---------------------------------------------------------------- input

// Reads JSON with error messages that name the file and the JSON path, and
// rejects unknown keys so that a typo never passes silently.
struct Reader {
    std::string file;

    [[noreturn]] void fail(const std::string& path, const std::string& what) const {
        throw InputError(file + ": " + path + ": " + what);
    }

    void check_keys(const json& j, const std::string& path, const std::set<std::string>& allowed) const {
        if (!j.is_object()) fail(path.empty() ? "(top level)" : path, "must be an object");
        for (const auto& [key, value] : j.items())
            if (!allowed.count(key)) fail(path.empty() ? key : path + "." + key, "unknown key");
    }

    const json& member(const json& j, const std::string& path, const std::string& key) const {
        auto it = j.find(key);
        if (it == j.end()) fail(path.empty() ? key : path + "." + key, "missing");
        return *it;
    }

    double number(const json& j, const std::string& path) const {
        if (!j.is_number()) fail(path, "must be a number, got " + j.dump());
        double x = j.get<double>();
        if (!std::isfinite(x)) fail(path, "must be finite");
        return x;
    }

    Vec3 vec3(const json& j, const std::string& path) const {
        if (!j.is_array() || j.size() != 3) fail(path, "must be an array of 3 numbers, got " + j.dump());
        return {number(j[0], path + "[0]"), number(j[1], path + "[1]"), number(j[2], path + "[2]")};
    }

    std::string string(const json& j, const std::string& path) const {
        if (!j.is_string()) fail(path, "must be a string, got " + j.dump());
        return j.get<std::string>();
    }

    bool boolean(const json& j, const std::string& path) const {
        if (!j.is_boolean()) fail(path, "must be true or false, got " + j.dump());
        return j.get<bool>();
    }
};

// Shortest form that reads back as the same double: "200", not "200.000000".
std::string str(double x) {
    char buf[32];
    auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
    return std::string(buf, end);
}

double length(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

Camera read_camera(const Reader& r, const json& j) {
    r.check_keys(j, "camera", {"type", "eye", "target", "up", "fovy", "height", "near", "far"});
    Camera c;
    if (j.contains("type")) {
        std::string t = r.string(j["type"], "camera.type");
        if (t != "perspective" && t != "orthographic")
            r.fail("camera.type", "must be \"perspective\" or \"orthographic\", got \"" + t + "\"");
        c.orthographic = t == "orthographic";
    }
    c.eye = r.vec3(r.member(j, "camera", "eye"), "camera.eye");
    c.target = r.vec3(r.member(j, "camera", "target"), "camera.target");
    c.up = r.vec3(r.member(j, "camera", "up"), "camera.up");
    // fovy for the perspective camera, height for the orthographic one.
    if (c.orthographic) c.height = r.number(r.member(j, "camera", "height"), "camera.height");
    else c.fovy = r.number(r.member(j, "camera", "fovy"), "camera.fovy");
    c.near = r.number(r.member(j, "camera", "near"), "camera.near");
    c.far = r.number(r.member(j, "camera", "far"), "camera.far");
    Vec3 f{c.target[0] - c.eye[0], c.target[1] - c.eye[1], c.target[2] - c.eye[2]};
    Vec3 s{f[1] * c.up[2] - f[2] * c.up[1], f[2] * c.up[0] - f[0] * c.up[2], f[0] * c.up[1] - f[1] * c.up[0]};
    if (length(f) == 0) r.fail("camera.target", "must differ from camera.eye");
    if (length(s) <= 1e-9 * length(f) * length(c.up)) r.fail("camera.up", "must not be parallel to the view direction");
    if (c.orthographic && !(c.height > 0)) r.fail("camera.height", "must be > 0, got " + str(c.height));
    if (!c.orthographic && !(c.fovy > 0 && c.fovy < 180))
        r.fail("camera.fovy", "must be in (0, 180) degrees, got " + str(c.fovy));
    if (!(c.near > 0)) r.fail("camera.near", "must be > 0, got " + str(c.near));
    if (!(c.far > c.near)) r.fail("camera.far", "must be > camera.near, got " + str(c.far));
    return c;
}

void read_mesh(const Reader& r, const json& j, Input& in, bool normalize) {
    r.check_keys(j, "mesh", {"positions", "normals", "uvs", "indices"});
    const json& p = r.member(j, "mesh", "positions");
    const json& n = r.member(j, "mesh", "normals");
    const json& t = r.member(j, "mesh", "indices");
    if (!p.is_array() || p.empty()) r.fail("mesh.positions", "must be a non-empty array of [x, y, z]");
    if (!n.is_array() || n.size() != p.size())
        r.fail("mesh.normals", "must have one normal per position (" + std::to_string(p.size()) + ")");
    if (!t.is_array() || t.empty()) r.fail("mesh.indices", "must be a non-empty array of [i, j, k]");
    for (size_t i = 0; i < p.size(); ++i) {
        std::string at = "[" + std::to_string(i) + "]";
        Vec3 pos = r.vec3(p[i], "mesh.positions" + at);
        Vec3 nor = r.vec3(n[i], "mesh.normals" + at);
        double len = length(nor);
        // Pre-normalised, so the result does not depend on GL_NORMALIZE
        // (which is enabled as well, see render_fixed_function).
        if (!(len > 0)) r.fail("mesh.normals" + at, "must not be the zero vector");
        for (int k = 0; k < 3; ++k) {
            in.positions.push_back(static_cast<float>(pos[k]));
            in.normals.push_back(static_cast<float>(normalize ? nor[k] / len : nor[k]));
        }
    }
    if (j.contains("uvs")) {
        const json& uv = j["uvs"];
        if (!uv.is_array() || uv.size() != p.size())
            r.fail("mesh.uvs", "must have one [u, v] per position (" + std::to_string(p.size()) + ")");
        for (size_t i = 0; i < uv.size(); ++i) {
            const std::string at = "mesh.uvs[" + std::to_string(i) + "]";
            if (!uv[i].is_array() || uv[i].size() != 2) r.fail(at, "must be an array of 2 numbers, got " + uv[i].dump());
            for (int k = 0; k < 2; ++k) in.uvs.push_back(static_cast<float>(r.number(uv[i][k], at)));
        }
    }
    for (size_t i = 0; i < t.size(); ++i) {
        std::string at = "mesh.indices[" + std::to_string(i) + "]";
        if (!t[i].is_array() || t[i].size() != 3) r.fail(at, "must be an array of 3 vertex indices");
        for (int k = 0; k < 3; ++k) {
            const json& v = t[i][k];
            bool valid = v.is_number_integer() && v.get<long long>() >= 0 &&
                         v.get<long long>() < static_cast<long long>(p.size());
            if (!valid)
                r.fail(at, "vertex index must be an integer in [0, " + std::to_string(p.size()) + "), got " + v.dump());
            in.indices.push_back(v.get<unsigned>());
        }
    }
}

Input read_input(const std::string& file) {
    Reader r{file};
    std::ifstream stream(file);
    if (!stream) throw InputError(file + ": cannot open");
    json j;
    try {
        j = json::parse(stream);
    } catch (const json::parse_error& e) {
        throw InputError(file + ": " + e.what());
    }
    r.check_keys(j, "", {"width", "height", "camera", "mesh", "light", "ambient", "material", "back_material", "mode",
                         "provoking", "two_sided", "clamp_vertex_colors", "local_viewer", "separate_specular",
                         "normalize", "gl_defaults", "background", "texture"});
    Input in;
    if (j.contains("gl_defaults")) in.gl_defaults = r.boolean(j["gl_defaults"], "gl_defaults");
    if (j.contains("normalize")) in.normalize = r.boolean(j["normalize"], "normalize");
    if (j.contains("separate_specular")) in.separate_specular = r.boolean(j["separate_specular"], "separate_specular");
    for (const auto& [key, value] : j.items()) in.given.insert(key);
    for (auto [key, out] : {std::pair{"width", &in.width}, std::pair{"height", &in.height}}) {
        const json& v = r.member(j, "", key);
        if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 16384)
            r.fail(key, "must be an integer in [1, 16384], got " + v.dump());
        *out = v.get<int>();
    }
    in.camera = read_camera(r, r.member(j, "", "camera"));
    read_mesh(r, r.member(j, "", "mesh"), in, in.normalize);

    const json& l = r.member(j, "", "light");
    r.check_keys(l, "light", {"position", "color", "diffuse", "specular", "ambient", "attenuation"});
    in.light.position = r.vec3(r.member(l, "light", "position"), "light.position");
    if (l.contains("color") || !in.gl_defaults)
        in.light.diffuse = in.light.specular = r.vec3(r.member(l, "light", "color"), "light.color");
    for (const auto& [key, value] : l.items()) in.given.insert("light." + key);
    if (l.contains("diffuse")) in.light.diffuse = r.vec3(l["diffuse"], "light.diffuse");
    if (l.contains("specular")) in.light.specular = r.vec3(l["specular"], "light.specular");
    if (l.contains("ambient")) in.light.ambient = r.vec3(l["ambient"], "light.ambient");
    if (l.contains("attenuation")) in.light.attenuation = r.vec3(l["attenuation"], "light.attenuation");
    const Vec3& a = in.light.attenuation;
    if (a[0] < 0 || a[1] < 0 || a[2] < 0 || (a[0] == 0 && a[1] == 0 && a[2] == 0))
        r.fail("light.attenuation", "must be [kc, kl, kq] >= 0, not all zero");

    if (j.contains("ambient") || !in.gl_defaults) in.ambient = r.vec3(r.member(j, "", "ambient"), "ambient");

    auto read_material = [&](const json& m, const std::string& path) {
        r.check_keys(m, path, {"ambient", "diffuse", "specular", "emission", "shininess"});
        Material out;
        // With gl_defaults only the given coefficients are set (and read).
        auto coefficient = [&](const char* key, Vec3& v) {
            if (m.contains(key) || !in.gl_defaults) v = r.vec3(r.member(m, path, key), path + "." + key);
            if (m.contains(key)) in.given.insert(path + "." + key);
        };
        coefficient("ambient", out.ambient);
        coefficient("diffuse", out.diffuse);
        coefficient("specular", out.specular);
        if (m.contains("shininess") || !in.gl_defaults)
            out.shininess = r.number(r.member(m, path, "shininess"), path + ".shininess");
        if (m.contains("shininess")) in.given.insert(path + ".shininess");
        if (m.contains("emission")) {
            out.emission = r.vec3(m["emission"], path + ".emission");
            in.given.insert(path + ".emission");
        }
        return out;
    };
    if (j.contains("material") || !in.gl_defaults) in.material = read_material(r.member(j, "", "material"), "material");
    if (j.contains("back_material")) in.back_material = read_material(j["back_material"], "back_material");

    std::string mode = r.string(r.member(j, "", "mode"), "mode");
    if (mode == "flat") in.mode = Mode::flat;
    else if (mode == "gouraud") in.mode = Mode::gouraud;
    else if (mode == "phong") in.mode = Mode::phong;
    else r.fail("mode", "must be \"flat\", \"gouraud\" or \"phong\", got \"" + mode + "\"");

    // OpenGL rejects GL_SHININESS outside [0, 128] (GL_INVALID_VALUE); the
    // shader has no such limit.
    double s = in.material.shininess;
    if (in.gl_defaults && in.mode == Mode::phong)
        r.fail("gl_defaults", "is for fixed-function GL (flat, gouraud): the shader has no defaults");
    if (s < 0 || (in.mode != Mode::phong && s > 128))
        r.fail("material.shininess", "must be in [0, 128] for fixed-function GL (any >= 0 for phong), got " +
                                         str(s));

    if (j.contains("provoking")) {
        std::string p = r.string(j["provoking"], "provoking");
        if (p != "last" && p != "first") r.fail("provoking", "must be \"last\" or \"first\", got \"" + p + "\"");
        in.provoking_last = p == "last";
    }
    if (j.contains("two_sided")) in.two_sided = r.boolean(j["two_sided"], "two_sided");
    if (j.contains("clamp_vertex_colors"))
        in.clamp_vertex_colors = r.boolean(j["clamp_vertex_colors"], "clamp_vertex_colors");
    if (j.contains("local_viewer")) in.local_viewer = r.boolean(j["local_viewer"], "local_viewer");
    in.background = r.vec3(r.member(j, "", "background"), "background");
    if (j.contains("texture")) {
        const json& t = j["texture"];
        r.check_keys(t, "texture", {"file", "filter"});
        if (in.mode == Mode::phong) r.fail("texture", "is for fixed-function GL (flat, gouraud)");
        if (in.uvs.empty()) r.fail("mesh.uvs", "missing: the texture needs texture coordinates");
        Texture tex;
        if (t.contains("filter")) {
            const std::string f = r.string(t["filter"], "texture.filter");
            if (f != "nearest" && f != "linear") r.fail("texture.filter", "must be \"nearest\" or \"linear\", got \"" + f + "\"");
            tex.linear = f == "linear";
        }
        // Relative to the input file, as a scene's files are.
        std::filesystem::path file = r.string(r.member(t, "texture", "file"), "texture.file");
        if (file.is_relative()) file = std::filesystem::path(r.file).parent_path() / file;
        auto image = OIIO::ImageInput::open(file.string());
        if (!image) r.fail("texture.file", "cannot read " + file.string() + ": " + OIIO::geterror());
        const OIIO::ImageSpec& spec = image->spec();
        // Integer images would be uploaded as they are stored, which is not
        // the linear value a renderer that decodes sRGB uses.
        if (!spec.format.is_floating_point()) r.fail("texture.file", file.string() + " must be a float image (linear values)");
        if (spec.nchannels < 3) r.fail("texture.file", file.string() + " must have 3 or 4 channels");
        tex.width = spec.width;
        tex.height = spec.height;
        tex.rgb.resize(static_cast<size_t>(tex.width) * tex.height * 3);
        if (!image->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, tex.rgb.data()))
            r.fail("texture.file", "cannot read " + file.string() + ": " + image->geterror());
        in.texture = std::move(tex);
    } else if (!in.uvs.empty()) {
        r.fail("mesh.uvs", "given without a texture");
    }
    return in;
}

// ---------------------------------------------------------------- matrices

// gluLookAt, written out: rows s, u, -f of an orthonormal basis, then the
// translation by -eye. The result is a rigid motion, so eye-space lengths,
// angles and distances equal world-space ones.
Mat4 make_look_at(const Camera& c) {
    auto normalize = [](Vec3 v) {
        double len = length(v);
        return Vec3{v[0] / len, v[1] / len, v[2] / len};
    };
    auto cross = [](const Vec3& a, const Vec3& b) {
        return Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    };
    auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    Vec3 f = normalize({c.target[0] - c.eye[0], c.target[1] - c.eye[1], c.target[2] - c.eye[2]});
    Vec3 s = normalize(cross(f, normalize(c.up)));
    Vec3 u = cross(s, f);
    // m[col * 4 + row]
    Mat4 m{};
    for (int k = 0; k < 3; ++k) {
        m[k * 4 + 0] = static_cast<float>(s[k]);
        m[k * 4 + 1] = static_cast<float>(u[k]);
        m[k * 4 + 2] = static_cast<float>(-f[k]);
    }
    m[12] = static_cast<float>(-dot(s, c.eye));
    m[13] = static_cast<float>(-dot(u, c.eye));
    m[14] = static_cast<float>(dot(f, c.eye));
    m[15] = 1;
    return m;
}

// gluPerspective, written out; fovy is vertical, in degrees.
Mat4 make_perspective(double fovy, double aspect, double near, double far) {
    double f = 1 / std::tan(fovy * M_PI / 360);
    Mat4 m{};
    m[0] = static_cast<float>(f / aspect);
    m[5] = static_cast<float>(f);
    m[10] = static_cast<float>((far + near) / (near - far));
    m[11] = -1;
    m[14] = static_cast<float>(2 * far * near / (near - far));
    return m;
}

// glOrtho(−w/2, w/2, −h/2, h/2, near, far), written out, w = h·aspect.
Mat4 make_orthographic(double height, double aspect, double near, double far) {
    Mat4 m{};
    m[0] = static_cast<float>(2 / (height * aspect));
    m[5] = static_cast<float>(2 / height);
    m[10] = static_cast<float>(-2 / (far - near));
    m[14] = static_cast<float>(-(far + near) / (far - near));
    m[15] = 1;
    return m;
}

std::array<float, 3> transform_point(const Mat4& m, const Vec3& p) {
    std::array<float, 3> r{};
    for (int row = 0; row < 3; ++row)
        r[row] = static_cast<float>(m[row] * p[0] + m[4 + row] * p[1] + m[8 + row] * p[2] + m[12 + row]);
    return r;
}

std::array<float, 4> rgba(const Vec3& c) {
    return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), 1.0f};
}

// ---------------------------------------------------------------- GL

void check_gl(const char* where) {
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) throw std::runtime_error(std::string("OpenGL error 0x") + [&] {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%04x", e);
        return std::string(buf);
    }() + " after " + where);
}

void render_fixed_function(const Input& in, const Mat4& view, const Mat4& projection) {
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(projection.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(view.data());

    // Given after the view matrix is loaded, GL transforms the position by it:
    // the light is specified in world coordinates and stored in eye coordinates.
    auto position = std::array<float, 4>{static_cast<float>(in.light.position[0]),
                                         static_cast<float>(in.light.position[1]),
                                         static_cast<float>(in.light.position[2]), 1.0f};
    glLightfv(GL_LIGHT0, GL_POSITION, position.data());
    // With gl_defaults a state is set only where the input gives it; GL's
    // own defaults hold everywhere else.
    auto set = [&](const std::string& key) { return !in.gl_defaults || in.given.count(key); };
    if (set("light.ambient")) glLightfv(GL_LIGHT0, GL_AMBIENT, rgba(in.light.ambient).data());
    if (set("light.color") || set("light.diffuse")) glLightfv(GL_LIGHT0, GL_DIFFUSE, rgba(in.light.diffuse).data());
    if (set("light.color") || set("light.specular")) glLightfv(GL_LIGHT0, GL_SPECULAR, rgba(in.light.specular).data());
    if (set("light.attenuation")) {
        glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, static_cast<float>(in.light.attenuation[0]));
        glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, static_cast<float>(in.light.attenuation[1]));
        glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, static_cast<float>(in.light.attenuation[2]));
    }
    if (!in.gl_defaults) glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 180.0f);  // not a spot light (GL's default)

    if (set("ambient")) glLightModelfv(GL_LIGHT_MODEL_AMBIENT, rgba(in.ambient).data());
    if (set("local_viewer")) glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, in.local_viewer ? GL_TRUE : GL_FALSE);
    if (set("two_sided")) glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, in.two_sided ? GL_TRUE : GL_FALSE);
    if (set("separate_specular"))
        glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, in.separate_specular ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR);

    glDisable(GL_COLOR_MATERIAL);
    auto material = [&](GLenum face, const Material& m, const std::string& path) {
        if (set(path + ".ambient")) glMaterialfv(face, GL_AMBIENT, rgba(m.ambient).data());
        if (set(path + ".diffuse")) glMaterialfv(face, GL_DIFFUSE, rgba(m.diffuse).data());
        if (set(path + ".specular")) glMaterialfv(face, GL_SPECULAR, rgba(m.specular).data());
        if (set(path + ".emission")) glMaterialfv(face, GL_EMISSION, rgba(m.emission).data());
        if (set(path + ".shininess")) glMaterialf(face, GL_SHININESS, static_cast<float>(m.shininess));
    };
    material(GL_FRONT_AND_BACK, in.material, "material");
    if (in.back_material) material(GL_BACK, *in.back_material, "back_material");

    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    if (in.normalize) glEnable(GL_NORMALIZE);
    else glDisable(GL_NORMALIZE);
    glShadeModel(in.mode == Mode::flat ? GL_FLAT : GL_SMOOTH);
    glProvokingVertex(in.provoking_last ? GL_LAST_VERTEX_CONVENTION : GL_FIRST_VERTEX_CONVENTION);
    // GL clamps lit vertex colours to [0, 1] by default; with false the
    // float buffer receives the unclamped sum.
    glClampColor(GL_CLAMP_VERTEX_COLOR, in.clamp_vertex_colors ? GL_TRUE : GL_FALSE);
    check_gl("setting fixed-function state");

    if (in.texture) {
        // GL_MODULATE: the lit primary colour times the texel; the secondary
        // colour (GL_SEPARATE_SPECULAR_COLOR) is added after, by the colour
        // sum. Texture coordinates have t = 0 at the first row uploaded, so
        // the image goes up bottom row first: (0, 0) is its bottom left.
        const Texture& t = *in.texture;
        std::vector<float> rows(t.rgb.size());
        const size_t row = static_cast<size_t>(t.width) * 3;
        for (int y = 0; y < t.height; ++y)
            std::copy_n(&t.rgb[static_cast<size_t>(t.height - 1 - y) * row], row, &rows[static_cast<size_t>(y) * row]);
        GLuint name = 0;
        glGenTextures(1, &name);
        glBindTexture(GL_TEXTURE_2D, name);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, t.width, t.height, 0, GL_RGB, GL_FLOAT, rows.data());
        const GLint filter = t.linear ? GL_LINEAR : GL_NEAREST;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);  // no MIP levels
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
        glEnable(GL_TEXTURE_2D);
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0, in.uvs.data());
        check_gl("setting up the texture");
    }
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, in.positions.data());
    glNormalPointer(GL_FLOAT, 0, in.normals.data());
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(in.indices.size()), GL_UNSIGNED_INT, in.indices.data());
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    if (in.texture) glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    check_gl("drawing (fixed function)");
}

// The fixed-function equation for one positional light, evaluated per fragment in eye space with the interpolated normal renormalised.
const char* vertex_shader = R"(#version 330
layout(location = 0) in vec3 position;  // world
layout(location = 1) in vec3 normal;    // world
uniform mat4 view;
uniform mat4 projection;
uniform mat3 normal_matrix;             // inverse transpose of view's 3x3
out vec3 eye_position;
out vec3 eye_normal;
void main() {
    vec4 p = view * vec4(position, 1.0);
    eye_position = p.xyz;
    eye_normal = normal_matrix * normal;
    gl_Position = projection * p;
}
)";

const char* fragment_shader = R"(#version 330
in vec3 eye_position;
in vec3 eye_normal;
uniform vec3 light_position;  // eye space
uniform vec3 light_diffuse;   // GL_DIFFUSE
uniform vec3 light_specular;  // GL_SPECULAR
uniform vec3 light_ambient;   // GL_AMBIENT
uniform bool local_viewer;    // GL_LIGHT_MODEL_LOCAL_VIEWER
uniform vec3 me;              // GL_EMISSION
uniform vec3 attenuation;     // kc, kl, kq
uniform vec3 global_ambient;  // GL_LIGHT_MODEL_AMBIENT
uniform vec3 ma;
uniform vec3 md;
uniform vec3 ms;
uniform float shininess;
uniform vec3 back_me, back_ma, back_md, back_ms;  // the GL_BACK material
uniform float back_shininess;
uniform bool two_sided;
out vec4 color;
void main() {
    vec3 n = normalize(eye_normal);
    // As GL_LIGHT_MODEL_TWO_SIDE: back-facing (by window-space winding) uses -n
    // and the back material.
    bool back = two_sided && !gl_FrontFacing;
    if (back) n = -n;
    vec3 me = back ? back_me : me, ma = back ? back_ma : ma, md = back ? back_md : md, ms = back ? back_ms : ms;
    float shininess = back ? back_shininess : shininess;
    vec3 to_light = light_position - eye_position;
    float d = length(to_light);
    vec3 l = to_light / d;
    // The local viewer is at the eye-space origin; the infinite one along +z.
    vec3 v = local_viewer ? normalize(-eye_position) : vec3(0.0, 0.0, 1.0);
    vec3 h = normalize(l + v);
    float att = 1.0 / (attenuation.x + attenuation.y * d + attenuation.z * d * d);
    float n_dot_l = dot(n, l);
    float n_dot_h = max(dot(n, h), 0.0);
    // GL: the specular term counts only where n.l > 0; max(0, n.h)^0 is 1.
    float spec = n_dot_l > 0.0 ? (shininess == 0.0 ? 1.0 : pow(n_dot_h, shininess)) : 0.0;
    vec3 c = me + global_ambient * ma +
             att * (light_ambient * ma + max(n_dot_l, 0.0) * light_diffuse * md + spec * light_specular * ms);
    color = vec4(c, 1.0);
}
)";

GLuint compile_shader(GLenum kind, const char* source) {
    GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shader compilation failed: ") + log);
    }
    return s;
}

void render_phong(const Input& in, const Mat4& view, const Mat4& projection) {
    GLuint program = glCreateProgram();
    glAttachShader(program, compile_shader(GL_VERTEX_SHADER, vertex_shader));
    glAttachShader(program, compile_shader(GL_FRAGMENT_SHADER, fragment_shader));
    glBindFragDataLocation(program, 0, "color");
    glLinkProgram(program);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetProgramInfoLog(program, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shader link failed: ") + log);
    }
    glUseProgram(program);

    // The view matrix is a rotation plus a translation, so its 3x3 part is its
    // own inverse transpose.
    std::array<float, 9> normal_matrix{view[0], view[1], view[2],  //
                                       view[4], view[5], view[6],  //
                                       view[8], view[9], view[10]};
    auto uniform3 = [&](const char* name, const std::array<float, 3>& v) {
        glUniform3f(glGetUniformLocation(program, name), v[0], v[1], v[2]);
    };
    auto f3 = [](const Vec3& v) {
        return std::array<float, 3>{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
    };
    glUniformMatrix4fv(glGetUniformLocation(program, "view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE, projection.data());
    glUniformMatrix3fv(glGetUniformLocation(program, "normal_matrix"), 1, GL_FALSE, normal_matrix.data());
    uniform3("light_position", transform_point(view, in.light.position));
    uniform3("light_diffuse", f3(in.light.diffuse));
    uniform3("light_specular", f3(in.light.specular));
    uniform3("light_ambient", f3(in.light.ambient));
    uniform3("me", f3(in.material.emission));
    glUniform1i(glGetUniformLocation(program, "local_viewer"), in.local_viewer ? 1 : 0);
    uniform3("attenuation", f3(in.light.attenuation));
    uniform3("global_ambient", f3(in.ambient));
    uniform3("ma", f3(in.material.ambient));
    uniform3("md", f3(in.material.diffuse));
    uniform3("ms", f3(in.material.specular));
    glUniform1f(glGetUniformLocation(program, "shininess"), static_cast<float>(in.material.shininess));
    const Material& back = in.back_material ? *in.back_material : in.material;
    uniform3("back_me", f3(back.emission));
    uniform3("back_ma", f3(back.ambient));
    uniform3("back_md", f3(back.diffuse));
    uniform3("back_ms", f3(back.specular));
    glUniform1f(glGetUniformLocation(program, "back_shininess"), static_cast<float>(back.shininess));
    glUniform1i(glGetUniformLocation(program, "two_sided"), in.two_sided ? 1 : 0);
    check_gl("setting shader uniforms");

    GLuint vao = 0, buffers[3] = {};
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, buffers);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, in.positions.size() * sizeof(float), in.positions.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
    glBufferData(GL_ARRAY_BUFFER, in.normals.size() * sizeof(float), in.normals.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, in.indices.size() * sizeof(unsigned), in.indices.data(), GL_STATIC_DRAW);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(in.indices.size()), GL_UNSIGNED_INT, nullptr);
    check_gl("drawing (phong)");
}

// Renders into a 32-bit float RGBA buffer that OSMesa draws into directly, and
// returns it as RGB with row 0 = the top row of the image. With `depth`, also
// the depth buffer, read back as GL_FLOAT (the buffer's integer over
// 2^bits − 1), row 0 at the top.
std::vector<float> render(const Input& in, std::vector<float>* depth = nullptr) {
    // Declared before the context, so that it outlives it.
    std::vector<float> buffer(static_cast<size_t>(in.width) * in.height * 4);
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                              OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context) throw std::runtime_error("OSMesaCreateContextAttribs failed (OpenGL 3.3 compatibility profile)");
    struct ContextGuard {
        OSMesaContext c;
        ~ContextGuard() { OSMesaDestroyContext(c); }
    } guard{context};

    if (!OSMesaMakeCurrent(context, buffer.data(), GL_FLOAT, in.width, in.height))
        throw std::runtime_error("OSMesaMakeCurrent failed for a GL_FLOAT colour buffer");
    OSMesaPixelStore(OSMESA_Y_UP, 1);  // the default, stated: GL's bottom row is stored first
    // With glvnd's libGL.so ahead of libOSMesa.so in the link, gl* calls go to
    // a dispatcher that knows no OSMesa context and return nothing.
    const GLubyte* renderer = glGetString(GL_RENDERER);
    const GLubyte* version = glGetString(GL_VERSION);
    if (!renderer || !version)
        throw std::runtime_error(
            "glGetString returned null: gl* calls do not reach OSMesa (link -lOSMesa, not -lGL first)");
    GLint red_bits = 0, depth_bits = 0, sample_buffers = 0;
    glGetIntegerv(GL_RED_BITS, &red_bits);
    glGetIntegerv(GL_DEPTH_BITS, &depth_bits);
    glGetIntegerv(GL_SAMPLE_BUFFERS, &sample_buffers);
    std::cerr << "GL_RENDERER: " << renderer << "\n"
              << "GL_VERSION:  " << version << "\n"
              << "colour buffer: " << red_bits << " bits per channel, depth " << depth_bits
              << " bits, sample buffers " << sample_buffers << "\n";
    // softpipe (GALLIUM_DRIVER=softpipe) in Mesa 22.3 inverts gl_FrontFacing
    // under OSMesa, which breaks two-sided Phong; llvmpipe is the one verified.
    if (std::string(reinterpret_cast<const char*>(renderer)).rfind("llvmpipe", 0) != 0)
        std::cerr << "warning: not llvmpipe; the conventions were verified with llvmpipe only\n";
    if (red_bits < 32) std::cerr << "warning: the colour buffer is not 32-bit float; values are quantised\n";
    if (sample_buffers != 0) throw std::runtime_error("the framebuffer is multisampled; expected one sample per pixel");

    // Pixel centres only: one sample per pixel, no smoothing of edges.
    glViewport(0, 0, in.width, in.height);
    glDisable(GL_MULTISAMPLE);
    glDisable(GL_DITHER);
    glDisable(GL_POLYGON_SMOOTH);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthRange(0.0, 1.0);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glFrontFace(GL_CCW);
    // A float buffer must receive unclamped fragment colours (and the clear colour).
    glClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_FALSE);
    glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
    glClearColor(static_cast<float>(in.background[0]), static_cast<float>(in.background[1]),
                 static_cast<float>(in.background[2]), 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    check_gl("clearing");

    Mat4 view = make_look_at(in.camera);
    const double aspect = double(in.width) / in.height;
    Mat4 projection = in.camera.orthographic
                          ? make_orthographic(in.camera.height, aspect, in.camera.near, in.camera.far)
                          : make_perspective(in.camera.fovy, aspect, in.camera.near, in.camera.far);
    if (in.mode == Mode::phong) render_phong(in, view, projection);
    else render_fixed_function(in, view, projection);
    glFinish();

    // OSMesa stores GL's window row y = 0 (the bottom) first.
    std::vector<float> rgb(static_cast<size_t>(in.width) * in.height * 3);
    for (int row = 0; row < in.height; ++row) {
        const float* src = &buffer[static_cast<size_t>(in.height - 1 - row) * in.width * 4];
        float* dst = &rgb[static_cast<size_t>(row) * in.width * 3];
        for (int x = 0; x < in.width; ++x)
            for (int k = 0; k < 3; ++k) dst[x * 3 + k] = src[x * 4 + k];
    }
    if (depth) {
        std::vector<float> z(static_cast<size_t>(in.width) * in.height);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, in.width, in.height, GL_DEPTH_COMPONENT, GL_FLOAT, z.data());
        check_gl("reading the depth buffer");
        depth->resize(z.size());
        for (int row = 0; row < in.height; ++row)
            std::copy_n(&z[static_cast<size_t>(in.height - 1 - row) * in.width], in.width,
                        &(*depth)[static_cast<size_t>(row) * in.width]);
    }
    // A NaN would poison any comparison made with this image; d = 0 (a vertex
    // at the light) is the usual cause.
    size_t bad = 0;
    for (float c : rgb) bad += !std::isfinite(c);
    if (bad) throw std::runtime_error(std::to_string(bad) + " colour values are NaN or infinite");
    return rgb;
}

void check_output_name(const std::string& file) {
    std::string ext = std::filesystem::path(file).extension().string();
    if (ext != ".exr" && ext != ".pfm") throw InputError(file + ": output must end in .exr or .pfm (float RGB)");
}

// PFM by hand: OpenImageIO 2.4 reads it but has no writer for it. The format
// stores the bottom row first; a negative scale means little-endian floats.
void write_pfm(const std::string& file, int width, int height, int channels, const std::vector<float>& rgb) {
    static_assert(std::endian::native == std::endian::little);
    std::ofstream out(file, std::ios::binary);
    out << (channels == 3 ? "PF" : "Pf") << "\n" << width << " " << height << "\n-1.0\n";
    for (int row = height - 1; row >= 0; --row)
        out.write(reinterpret_cast<const char*>(&rgb[static_cast<size_t>(row) * width * channels]),
                  static_cast<std::streamsize>(sizeof(float)) * width * channels);
    if (!out.flush()) throw std::runtime_error(file + ": writing failed");
}

void write_exr(const std::string& file, int width, int height, int channels, const std::vector<float>& rgb) {
    auto out = OIIO::ImageOutput::create(file);
    if (!out) throw std::runtime_error(file + ": OpenImageIO cannot write this format: " + OIIO::geterror());
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::FLOAT);
    if (channels == 1) spec.channelnames = {"Z"};
    if (!out->open(file, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()) || !out->close())
        throw std::runtime_error(file + ": writing failed: " + out->geterror());
}

// Writes through a temporary file next to the output, so that a failed run
// leaves an earlier image intact. `channels`: 3 (RGB) or 1 (the depth, Z).
void write_image(const std::string& file, int width, int height, const std::vector<float>& rgb, int channels = 3) {
    std::filesystem::path path(file);
    std::string ext = path.extension().string();
    std::filesystem::path partial = path;
    partial.replace_extension(".partial" + ext);
    if (ext == ".pfm") write_pfm(partial.string(), width, height, channels, rgb);
    else write_exr(partial.string(), width, height, channels, rgb);
    std::filesystem::rename(partial, path);
}

}  // namespace glanz::gl_reference

int main(int argc, char** argv) {
    using namespace glanz::gl_reference;
    if (argc != 3 && argc != 4) {
        std::cerr << "usage: gl_reference INPUT.json OUTPUT.exr|OUTPUT.pfm [DEPTH.exr|DEPTH.pfm]\n";
        return 2;
    }
    try {
        check_output_name(argv[2]);
        if (argc == 4) check_output_name(argv[3]);
        Input in = read_input(argv[1]);
        std::vector<float> depth;
        std::vector<float> rgb = render(in, argc == 4 ? &depth : nullptr);
        write_image(argv[2], in.width, in.height, rgb);
        if (argc == 4) write_image(argv[3], in.width, in.height, depth, 1);
    } catch (const glanz::InputError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
