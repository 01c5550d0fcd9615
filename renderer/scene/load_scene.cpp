#include "scene/load_scene.h"

#include "core/text_file.h"
#include "scene/conventions.h"
#include "scene/file_place.h"
#include "scene/gltf_import.h"
#include "scene/json_text.h"
#include "scene/mesh_import.h"
#include "scene/normals.h"
#include "scene/overrides.h"
#include "scene/shapes.h"
#include "scene/spectral_scene.h"
#include "scene/textures.h"
#include "scene/transform.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <charconv>
#include <iomanip>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace glanz {

namespace {

// Reads colours as linear sRGB and, in the spectral mode, as spectra too
// (scene/spectral_scene.h). Spectral forms ({"illuminant": ...}) are
// accepted in both modes.
// It also records the files that the scene reads (spectra, IES tables,
// meshes): every reader of a light's or material's keys has it.
struct ColorReader {
    std::filesystem::path base_dir;
    SpectralScene* spectral = nullptr;  // null: RGB mode
    std::vector<Scene::InputFile>* inputs = nullptr;

    void note(const char* kind, const Field& f, const std::filesystem::path& path) const {
        if (inputs) inputs->push_back({kind, f.file + ": " + f.path, path.string()});
    }
    SpectralColor read(const Field& f, SpectrumRole role) const {
        if (f.value.is_object() && f.value.contains("file") && f.value["file"].is_string())
            note("spectrum file", Field{f.value["file"], join_path(f.path, "file"), f.file},
                 base_dir / f.value["file"].get<std::string>());
        return read_spectral_color(f, role, spectral != nullptr, base_dir);
    }
    // A light's colour, or `def` when the key is absent.
    Color light_color(Object& o, const char* key, Color def, Spectrum& spectrum) const {
        if (!o.has(key)) {
            if (spectral) spectrum = make_rgb_spectrum(def, SpectrumRole::emission);
            return def;
        }
        SpectralColor c = read(o[key], SpectrumRole::emission);
        spectrum = std::move(c.spectrum);
        return c.rgb;
    }
};

// ---- camera, image, output -------------------------------------------------

Camera read_camera(Object o) {
    Camera c;
    if (o.has("type")) c.type = CameraType(o["type"].choice({"perspective", "orthographic"}));
    if (o.has("eye")) c.eye = o["eye"].vector();
    if (o.has("target")) c.target = o["target"].vector();
    if (o.has("up")) c.up = o["up"].direction();
    // Both cameras' keys are read and checked, each used by its own type, so
    // a sweep can switch camera.type with --set without editing the file.
    if (o.has("fovy")) {
        Field f = o["fovy"];
        // Checked as the float the camera uses (179.999999999 is 180 there).
        c.fovy = float(f.number());
        if (!(c.fovy > 0.f && c.fovy < 180.f)) f.fail("must be in (0, 180) degrees, got " + f.shown_as(c.fovy));
    }
    if (o.has("height")) c.height = o["height"].single(0, max_coordinate, true);
    // GL_LIGHT_MODEL_LOCAL_VIEWER: "local" is GL_TRUE, "infinite" GL_FALSE.
    if (o.has("viewer")) c.viewer = Viewer(1 + o["viewer"].choice({"local", "infinite"}));
    // The clip planes of the window_depth AOV, as glFrustum or glOrtho take them.
    if (o.has("near")) c.near = o["near"].single(0, max_coordinate, true);
    if (o.has("far")) {
        Field f = o["far"];
        c.far = f.single(0, max_coordinate, true);
        if (c.near > 0 && !(c.far > c.near)) {
            std::ostringstream near;
            near << std::setprecision(9) << c.near;
            f.fail_with({join_path(o.path(), "near")},
                        "must be greater than camera.near (" + near.str() + "), got " + f.shown_as(c.far));
        }
    }
    const vec3 f = c.target - c.eye;
    if (normalize_or(f, vec3(0.f)) == vec3(0.f)) o.fail_on({"eye", "target"}, "eye and target must differ");
    if (glm::length(glm::cross(glm::normalize(f), c.up)) < 1e-6f)
        o.fail_on({"eye", "target", "up"}, "up must not be parallel to the view direction");
    o.finish();
    return c;
}

ImageSettings read_image(Object o, const ColorReader& cr) {
    ImageSettings im;
    if (o.has("width")) im.width = o["width"].integer(1, max_image_side);
    if (o.has("height")) im.height = o["height"].integer(1, max_image_side);
    if (long(im.width) * im.height > max_image_pixels)
        o.fail_on({"width", "height"}, "width·height = " + std::to_string(long(im.width) * im.height) + " pixels exceeds the limit of " +
                      std::to_string(max_image_pixels));
    if (o.has("spp")) {
        Field f = o["spp"];
        im.spp = f.integer(1, max_spp);
        const int n = int(std::lround(std::sqrt(double(im.spp))));
        if (n * n != im.spp) f.fail("must be a square number (n·n stratified samples), got " + f.shown());
    }
    if (o.has("jitter")) im.jitter = o["jitter"].boolean();
    if (o.has("seed")) im.seed = o["seed"].whole_number();
    if (o.has("target_error")) im.target_error = o["target_error"].number(0, 1, true);
    if (o.has("background")) {
        SpectralColor c = cr.read(o["background"], SpectrumRole::emission);
        im.background = c.rgb;
        if (cr.spectral) cr.spectral->background = std::move(c.spectrum);
    }
    o.finish();
    return im;
}

OutputSettings read_output(Object o) {
    OutputSettings out;
    if (o.has("tonemap")) out.tonemap = Tonemap(o["tonemap"].choice(tonemap_names));
    // ±64 stops scale any finite colour to a float or to 0 and back: wider than any display needs.
    if (o.has("exposure")) out.exposure = float(o["exposure"].number(-64, 64));
    if (o.has("encoding")) out.encoding = Encoding(o["encoding"].choice(encoding_names));
    if (o.has("bits")) {
        Field f = o["bits"];
        out.bits = f.integer(8, 16);
        if (out.bits != 8 && out.bits != 16) f.fail("must be 8 or 16, got " + f.shown());
    }
    if (o.has("aovs")) {
        Field f = o["aovs"];
        if (!f.value.is_array()) f.fail("must be an array of AOV names");
        for (std::size_t i = 0; i < f.value.size(); ++i) {
            const Field e{f.value[i], index_path(f.path, i), f.file};
            const Aov a = Aov(e.choice(aov_names));
            for (Aov seen : out.aovs)
                if (seen == a) e.fail("is listed twice");
            out.aovs.push_back(a);
        }
    }
    o.finish();
    return out;
}

// The window_depth AOV maps depth through the clip planes: it needs them.
void check_window_depth(const Scene& scene, Object& top) {
    const auto& aovs = scene.output.aovs;
    if (std::find(aovs.begin(), aovs.end(), Aov::window_depth) == aovs.end()) return;
    const Camera& c = scene.camera;
    const Field at = top.has("camera") ? top["camera"] : top.self();
    if (!(c.near > 0)) at.fail_with({"output.aovs"}, "the window_depth AOV needs camera.near (and camera.far)");
    if (c.type == CameraType::orthographic && std::isinf(c.far))
        at.fail_with({"output.aovs"}, "the window_depth AOV of an orthographic camera needs camera.far");
}

// ---- shading ---------------------------------------------------------------

Shading read_shading(const Field& f) {
    Shading s;
    const std::initializer_list<std::string_view> names = {"flat", "gouraud", "phong"};
    if (f.value.is_string()) {
        s.algorithm = ShadingAlgorithm(f.choice(names));
        return s;
    }
    Object o(f);
    s.algorithm = ShadingAlgorithm(o["algorithm"].choice(names));
    // Each option belongs to one algorithm; an option of another one is a mistake.
    auto option = [&](const char* key, ShadingAlgorithm owner, const char* owner_name) -> std::optional<Field> {
        if (!o.has(key)) return std::nullopt;
        Field v = o[key];
        if (s.algorithm != owner) v.fail(std::string("is an option of ") + owner_name + " shading");
        return v;
    };
    if (auto v = option("flat_at", ShadingAlgorithm::flat, "flat")) s.flat_at = FlatAt(v->choice({"last", "first", "centroid"}));
    if (auto v = option("interpolation", ShadingAlgorithm::gouraud, "Gouraud"))
        s.interpolation = Interpolation(v->choice({"perspective", "screen"}));
    // Vertex colours: flat at its provoking vertex and Gouraud.
    auto vertex_option = [&](const char* key) -> std::optional<Field> {
        if (!o.has(key)) return std::nullopt;
        Field v = o[key];
        if (s.algorithm == ShadingAlgorithm::phong) v.fail("is an option of flat and Gouraud shading");
        return v;
    };
    if (auto v = vertex_option("clamp_vertex_colors")) s.clamp_vertex_colors = v->boolean();
    if (auto v = vertex_option("separate_specular")) s.separate_specular = v->boolean();
    if (auto v = option("vertex_shadows", ShadingAlgorithm::gouraud, "Gouraud")) s.vertex_shadows = v->boolean();
    if (auto v = option("normalize", ShadingAlgorithm::phong, "Phong")) s.normalize = v->boolean();
    o.finish();
    return s;
}

// ---- materials ---------------------------------------------------------------

Material read_material(Object o, const std::string& name, const ColorReader& cr) {
    Material m;
    m.name = name;
    // Each coefficient as RGB and, in the spectral mode, as a spectrum; the
    // defaults are the RGB defaults upsampled.
    auto coefficient = [&](const char* key, const SpectralColor& def) {
        return o.has(key) ? cr.read(o[key], SpectrumRole::reflectance) : def;
    };
    auto rgb_default = [&](const Color& c) {
        return SpectralColor{c, cr.spectral ? make_rgb_spectrum(c, SpectrumRole::reflectance) : Spectrum{}};
    };
    SpectralColor diffuse = coefficient("diffuse", rgb_default(m.diffuse));
    SpectralColor ambient = coefficient("ambient", diffuse);
    const SpectralColor specular = coefficient("specular", rgb_default(m.specular));
    // "over_pi": diffuse and ambient are reflectances (glTF's baseColor), and
    // the model takes the Lambertian BRDF's 1/π of them, in double as the
    // glTF import does.
    if (o.has("over_pi") && o["over_pi"].boolean())
        for (SpectralColor* c : {&diffuse, &ambient}) {
            c->rgb = Color(float(c->rgb.r / M_PI), float(c->rgb.g / M_PI), float(c->rgb.b / M_PI));
            if (cr.spectral) c->spectrum = scale_spectrum(c->spectrum, 1 / M_PI);
        }
    m.diffuse = diffuse.rgb;
    m.ambient = ambient.rgb;
    m.specular = specular.rgb;
    if (cr.spectral) cr.spectral->materials.push_back({ambient.spectrum, diffuse.spectrum, specular.spectrum});
    if (o.has("emission")) {
        // GL_EMISSION. RGB only: a spectral frame has tables for ra, rd, rs.
        Field f = o["emission"];
        m.emission = cr.read(f, SpectrumRole::emission).rgb;
        if (cr.spectral && !is_black(m.emission)) f.fail("a material's emission is not available in spectral mode");
    }
    if (o.has("shininess")) m.shininess = float(o["shininess"].number(0, 1e7));
    if (o.has("highlight")) m.highlight = Highlight(o["highlight"].choice({"phong", "blinn"}));
    if (o.has("diffuse_texture")) {
        Field f = o["diffuse_texture"];
        const std::string t = f.string();
        if (t.empty()) f.fail("must name an image file");
        if (cr.spectral) f.fail("diffuse textures are RGB: not available in spectral mode");
        m.diffuse_texture = (cr.base_dir / t).string();
    }
    o.finish();
    return m;
}

// ---- lights ------------------------------------------------------------------

// The cosine of a spot's angle in degrees. cos(90°) in float is not exactly
// 0; the cone of Θ = 90° is the whole front hemisphere, so make its edge exact.
float spot_cos(double degrees) { return degrees == 90 ? 0.f : float(std::cos(degrees * M_PI / 180)); }

// An object's or a mesh light's "scale": a number or three, each factor's
// magnitude in (1e-30, 1e15], the range of a vector's components.
vec3 read_scale(const Field& f) {
    const vec3 s = f.value.is_number() ? vec3(float(f.number(-max_coordinate, max_coordinate))) : f.vector();
    for (int i = 0; i < 3; ++i)
        if (!(std::abs(s[i]) > 1e-30f)) f.fail("must have every factor of magnitude above 1e-30, got " + f.shown());
    return s;
}

Falloff read_falloff(const Field& f) {
    Falloff fo;
    if (f.value.is_string()) {
        fo.kind = f.choice({"inverse-square", "none"}) == 0 ? Falloff::Kind::inverse_square : Falloff::Kind::none;
        return fo;
    }
    if (!f.value.is_array() || f.value.size() != 3)
        f.fail("must be \"inverse-square\", \"none\" or [kc, kl, kq], got " + f.shown());
    fo.kind = Falloff::Kind::polynomial;
    float* k[3] = {&fo.kc, &fo.kl, &fo.kq};
    for (int i = 0; i < 3; ++i) *k[i] = float(Field{f.value[i], index_path(f.path, i), f.file}.number(0, 1e30));
    if (fo.kc + fo.kl + fo.kq <= 0)
        f.fail("at least one of kc, kl, kq must be positive (in single precision, as the light uses them), got " + f.shown());
    return fo;
}

// An area light: the emitter's geometry, intensity I (L = I/A) or radiance L,
// and how it is sampled. `visible` reports whether the camera sees it.
// Its geometry is relative to `origin` (Scene::origin), in double.
AreaLight read_area_light(Object& o, const std::string& type, const std::filesystem::path& base_dir, bool& visible,
                          const ColorReader& cr, Spectrum& spectrum, MeshImportCache& imports, const dvec3& origin) {
    AreaLightParams p;
    const bool by_i = o.has("intensity"), by_l = o.has("radiance");
    if (by_i == by_l)
        o.fail_on({"intensity", "radiance"}, "give exactly one of \"intensity\" (I, with L = I/A) and \"radiance\" (L)");
    p.by_intensity = by_i;
    SpectralColor emission = cr.read(o[by_i ? "intensity" : "radiance"], SpectrumRole::emission);
    p.emission = emission.rgb;
    spectrum = std::move(emission.spectrum);
    if (o.has("two_sided")) p.two_sided = o["two_sided"].boolean();
    if (o.has("samples")) p.samples = o["samples"].integer(1, max_area_samples);
    if (o.has("sampling"))
        p.sampling = AreaSampling(o["sampling"].choice(area_sampling_names));
    if (o.has("adaptive")) {
        Field f = o["adaptive"];
        if (f.value.is_boolean())
            p.adaptive = f.boolean() ? AreaAdaptive::pilot : AreaAdaptive::off;
        else if (f.value.is_string() && f.value.get<std::string>() == "unbiased")
            p.adaptive = AreaAdaptive::unbiased;
        else
            f.fail("must be true, false or \"unbiased\"");
        // Only an exact unshadowed integral makes agreeing samples final.
        if (p.adaptive != AreaAdaptive::off && p.sampling != AreaSampling::analytic)
            f.fail_with({join_path(o.path(), "sampling")}, "needs \"sampling\": \"analytic\", whose unshadowed integral is exact; other strategies "
                   "estimate it from every sample");
    }
    if (o.has("pilot")) p.pilot = o["pilot"].integer(1, max_area_samples);
    if (o.has("shadows")) p.shadows = o["shadows"].boolean();
    visible = o.has("visible") ? o["visible"].boolean() : true;
    const Field where = o.self();
    std::string import_where;  // how the mesh import names its errors
    try {
        auto point = [&](const Field& f) { return dvec3(f.vector()) - origin; };
        if (type == "quad") return make_quad_light(point(o["corner"]), dvec3(o["edge1"].vector()), dvec3(o["edge2"].vector()), p);
        if (type == "disk")
            return make_disk_light(point(o["center"]), dvec3(o["normal"].vector()),
                                   o["radius"].number(0, max_coordinate, true), p);
        if (type == "triangle") {
            Field f = o["vertices"];
            if (!f.value.is_array() || f.value.size() != 3) f.fail("must be three vertices [[x, y, z], [x, y, z], [x, y, z]]");
            dvec3 v[3];
            for (int k = 0; k < 3; ++k) v[k] = point(Field{f.value[k], index_path(f.path, k), f.file});
            return make_triangle_light(v[0], v[1], v[2], p);
        }
        // mesh: a mesh file, placed like an object.
        Field file = o["file"];
        Transform t;
        if (o.has("translate")) t.translate = o["translate"].vector();
        if (o.has("rotate")) t.rotate = o["rotate"].vector();
        if (o.has("scale")) t.scale = read_scale(o["scale"]);
        cr.note("mesh file", file, base_dir / file.string());
        import_where = file.where();
        const ImportedFile& imp = imports.get(base_dir / file.string(), import_where);
        const glm::dmat4 M = glm::translate(glm::dmat4(1.0), -origin) * make_matrix(t);
        std::vector<AreaTriangle> tris;
        for (const ImportedMesh& im : imp.meshes) {
            auto at = [&](unsigned i) { return dvec3(M * glm::dvec4(dvec3(im.mesh.positions[i]), 1.0)); };
            // A mirroring transform flips the winding, as apply_matrix does for meshes.
            const bool flip = glm::determinant(glm::dmat3(M)) < 0;
            for (const uvec3& tr : im.mesh.triangles)
                tris.push_back({at(tr.x), at(flip ? tr.z : tr.y), at(flip ? tr.y : tr.z)});
        }
        return make_mesh_light(tris, p);
    } catch (const FieldError&) {
        throw;
    } catch (const InputError& e) {
        const std::string what = e.what();
        // Errors of the mesh import already name the file and path.
        if (!import_where.empty() && what.rfind(import_where, 0) == 0) throw;
        // The emitter's own checks begin with the member they refuse
        // ("normal: must not be zero"): the error is at that member.
        if (const auto colon = what.find(": "); colon != std::string::npos && o.has(what.substr(0, colon)))
            o[what.substr(0, colon)].fail(what.substr(colon + 2));
        where.fail(what);
    }
}

// `spectrum` receives the spectrum of the light's colour (spectral mode).
// Positions are made relative to `origin` (Scene::origin).
Light read_light(Object o, const std::filesystem::path& base_dir, bool& visible, const ColorReader& cr,
                 Spectrum& spectrum, MeshImportCache& imports, const dvec3& origin) {
    visible = false;
    const std::string type = o["type"].string();
    auto shadows = [&] { return o.has("shadows") ? o["shadows"].boolean() : true; };
    auto falloff = [&] { return o.has("falloff") ? read_falloff(o["falloff"]) : Falloff{}; };
    auto intensity = [&](Color def) { return cr.light_color(o, "intensity", def, spectrum); };
    auto position = [&] { return vec3(dvec3(o["position"].vector()) - origin); };
    auto range = [&] { return o.has("range") ? o["range"].single(0, max_coordinate, true) : 0.f; };
    // GL_AMBIENT of a light (OpenGL's default for lights other than GL_LIGHT0's
    // is black, and so is glanz's). RGB only: a spectral frame has one table
    // per light, its intensity.
    auto ambient = [&] {
        if (!o.has("ambient")) return Color(0.f);
        Field f = o["ambient"];
        if (cr.spectral) f.fail("a light's ambient colour is not available in spectral mode");
        return cr.read(f, SpectrumRole::emission).rgb;
    };
    // GL_SPECULAR of a light, where it differs from GL_DIFFUSE (the
    // intensity). RGB only, as `ambient`.
    auto specular = [&]() -> std::optional<Color> {
        if (!o.has("specular")) return std::nullopt;
        Field f = o["specular"];
        if (cr.spectral) f.fail("a light's specular colour is not available in spectral mode");
        return cr.read(f, SpectrumRole::emission).rgb;
    };
    Light light;
    if (type == "ambient") {
        (void)o["intensity"];  // required
        light = AmbientLight{intensity(Color(0.f))};
    } else if (type == "point") {
        PointLight l;
        l.position = position();
        l.intensity = intensity(Color(1.f));
        l.ambient = ambient();
        l.specular = specular();
        l.falloff = falloff();
        l.range = range();
        l.shadows = shadows();
        light = l;
    } else if (type == "directional") {
        DirectionalLight l;
        l.direction = o["direction"].direction();
        l.intensity = intensity(Color(1.f));
        l.ambient = ambient();
        l.specular = specular();
        l.shadows = shadows();
        light = l;
    } else if (type == "spot") {
        SpotLight l;
        l.position = position();
        l.direction = o["direction"].direction();
        const double cutoff = o["cutoff"].number(0, 90, true);
        l.cutoff_versine = spot_versine(cutoff);
        l.exponent = o.has("exponent") ? float(o["exponent"].number(0, 1e6)) : 0.f;
        // KHR_lights_punctual's smooth cone from `inner` out to the cutoff.
        if (o.has("inner")) {
            Field f = o["inner"];
            const double inner = f.number(0, 90);
            if (!(inner < cutoff)) f.fail("must be below the cutoff (" + std::to_string(cutoff) + "), got " + f.shown());
            l.smooth_cone = true;
            l.cos_inner = spot_cos(inner);
        }
        l.intensity = intensity(Color(1.f));
        l.ambient = ambient();
        l.specular = specular();
        l.falloff = falloff();
        l.range = range();
        l.shadows = shadows();
        light = l;
    } else if (type == "goniometric") {
        GoniometricLight l;
        l.position = position();
        l.nadir = o.has("direction") ? o["direction"].direction() : vec3(0, -1, 0);
        const vec3 c0 = o.has("c0") ? o["c0"].direction() : vec3(1, 0, 0);
        if (!ies_frame_valid(dvec3(l.nadir), dvec3(c0)))
            o["c0"].fail("must not be parallel to the light's direction (the nadir)");
        l.c0 = c0;
        Field ies = o["ies"];
        cr.note("IES file", ies, base_dir / ies.string());
        try {
            l.profile = std::make_shared<const IesProfile>(load_ies((base_dir / ies.string()).string()));
        } catch (const InputError& e) {
            ies.fail(e.what());
        }
        l.scale = cr.light_color(o, "scale", Color(1.f), spectrum);
        if (o.has("interpolation"))
            l.interpolation = IesInterpolation(o["interpolation"].choice({"bilinear", "catmull-rom"}));
        l.falloff = falloff();
        l.shadows = shadows();
        light = l;
    } else if (type == "quad" || type == "disk" || type == "triangle" || type == "mesh") {
        light = read_area_light(o, type, base_dir, visible, cr, spectrum, imports, origin);
        // The spectrum of L: the file's intensity spectrum divided by the area.
        const AreaLight& al = std::get<AreaLight>(light);
        if (cr.spectral && o.has("intensity")) spectrum = scale_spectrum(spectrum, 1.0 / al.area);
    } else {
        o["type"].fail("must be one of ambient, point, directional, spot, goniometric, quad, disk, triangle, mesh, gltf, "
                       "got \"" + type + "\"");
    }
    o.finish();
    return light;
}

// ---- objects -------------------------------------------------------------------

struct ObjectCommon {
    Transform transform;
    std::optional<NormalSource> normals;
    NormalWeighting weighting = NormalWeighting::angle;
    float crease = 180;  // degrees; 180 averages across every edge
    bool two_sided = true;
    std::optional<bool> terminator_offset;  // absent: terminator_offset_by_default
    std::optional<Shading> shading;
    std::optional<int> material;
    std::optional<int> back_material;
    bool normalize = true;
};

ObjectCommon read_common(Object& o, const std::map<std::string, int>& materials) {
    ObjectCommon c;
    if (o.has("translate")) c.transform.translate = o["translate"].vector();
    if (o.has("rotate")) c.transform.rotate = o["rotate"].vector();
    if (o.has("scale")) c.transform.scale = read_scale(o["scale"]);
    if (o.has("normals")) c.normals = NormalSource(o["normals"].choice({"file", "average", "face"}));
    if (o.has("weighting")) c.weighting = NormalWeighting(o["weighting"].choice({"uniform", "area", "angle"}));
    if (o.has("crease")) {
        Field f = o["crease"];
        c.crease = f.single(0, 180, true);
        if (c.normals && *c.normals != NormalSource::average) f.fail("applies to averaged normals only (\"normals\": \"average\")");
    }
    if (o.has("two_sided")) c.two_sided = o["two_sided"].boolean();
    if (o.has("terminator")) c.terminator_offset = o["terminator"].choice({"none", "offset"}) == 1;
    if (o.has("shading")) c.shading = read_shading(o["shading"]);
    auto material = [&](const char* key) {
        Field f = o[key];
        const std::string name = f.string();
        const auto it = materials.find(name);
        if (it == materials.end()) {
            std::string known;
            for (const auto& [n, i] : materials) known += (known.empty() ? "" : ", ") + n;
            f.fail("unknown material \"" + name + "\" (defined: " + (known.empty() ? "none" : known) + ")");
        }
        return it->second;
    };
    if (o.has("material")) c.material = material("material");
    if (o.has("back_material")) c.back_material = material("back_material");
    if (o.has("normalize")) c.normalize = o["normalize"].boolean();
    return c;
}

// The terminator of an object without a "terminator" key: Hanika's offset
// wherever vertex normals are interpolated across triangles (Phong shading
// and every per-pixel evaluation with shadow rays read it; vertex lighting
// ignores it), none where every triangle has its face normal (quads, boxes,
// "normals": "face"), where the lift would be zero anyway. A scene-wide
// conventions preset (OpenGL's, without shadows) would decide here.
bool terminator_offset_by_default(NormalSource source, bool smooth_shape) {
    return smooth_shape && source != NormalSource::face;
}

// How the mesh's normals are to be made (prepare() makes them), and what the
// object's keys leave unused. `smooth_shape`: the shape's own normals vary
// across its triangles (a tessellated sphere, a mesh file), unlike a quad's
// or a box's.
void set_normal_recipe(Mesh& m, const ObjectCommon& c, bool has_file_normals, bool smooth_shape, const std::string& where,
                       std::vector<std::string>& warnings) {
    NormalSource src = c.normals.value_or(has_file_normals ? NormalSource::file : NormalSource::average);
    if (src == NormalSource::file && !has_file_normals) {
        warnings.push_back(where + ": the file has no normals; using averaged normals");
        src = NormalSource::average;
    }
    if (c.crease < 180 && src == NormalSource::file)
        warnings.push_back(where + ": crease is unused: the normals come from the file (set \"normals\": \"average\")");
    m.normal_recipe = {src, c.weighting, c.crease};
    if (src != NormalSource::file) m.normals.clear();
    m.label = where;
    m.two_sided = c.two_sided;
    m.terminator_offset = c.terminator_offset.value_or(terminator_offset_by_default(src, smooth_shape));
}

// A sphere's [u, v] segments.
std::pair<int, int> read_segments(Object& o, const std::string& file) {
    int u = 64, v = 32;
    if (o.has("segments")) {
        Field f = o["segments"];
        if (!f.value.is_array() || f.value.size() != 2) f.fail("must be [u, v], got " + f.shown());
        u = Field{f.value[0], index_path(f.path, 0), file}.integer(3, 1 << 16);
        v = Field{f.value[1], index_path(f.path, 1), file}.integer(2, 1 << 16);
        if (long(u) * v > max_sphere_segments)
            f.fail("u·v = " + std::to_string(long(u) * v) + " exceeds the limit of " + std::to_string(max_sphere_segments));
    }
    return {u, v};
}

std::string quoted_or_unnamed(const std::string& name) { return name.empty() ? "(unnamed)" : "\"" + name + "\""; }

struct Loader {
    std::string file;
    std::filesystem::path base_dir;
    Scene& scene;
    std::map<std::string, int> material_index;
    Shading default_shading;
    int default_material = -1;
    MeshImportCache imports;
    std::size_t max_triangles = max_scene_triangles;
    std::size_t triangles = 0;  // so far, against max_triangles
    std::set<std::string> warned_textures{};  // mesh files whose texture maps were warned about
    std::set<std::string> warned_gltf{};      // glTF files whose dropped parts were warned about
    bool warned_exact_shading = false;
    Json default_material_keys = Json::object();  // the conventions preset's material defaults

    // The material of objects without one: glanz's defaults, or the
    // conventions preset's (read in RGB; a spectral frame upsamples it).
    int fallback_material() {
        if (default_material < 0) {
            default_material = int(scene.materials.size());
            Material m = read_material(Object(Field{default_material_keys, "conventions", file}), "(default)", ColorReader{});
            scene.materials.push_back(m);
        }
        return default_material;
    }

    // Counts n more triangles against the scene's limit, before they are
    // made where that can be known (tessellated spheres), else right after
    // a file is read (its size already bounds it).
    void count_triangles(std::size_t n, const std::string& where) {
        if (n > max_triangles - triangles)
            throw InputError(where + ": the scene would have " + std::to_string(triangles + n) +
                             " triangles, more than the limit of " + std::to_string(max_triangles));
        triangles += n;
    }

    // Every tessellated sphere's triangles (2uv, an upper bound), counted
    // before any object is made: each sphere may be within its own limit
    // while together they are not. An object that cannot be read here is
    // skipped: read_object rejects it before it tessellates anything.
    void count_spheres(const Field& objects) {
        for (std::size_t i = 0; i < objects.value.size(); ++i) {
            const Field f{objects.value[i], index_path(objects.path, i), file};
            std::size_t n = 0;
            try {
                Object o(f);
                if (o["shape"].string() != "sphere" || (o.has("exact") && o["exact"].boolean())) continue;
                const auto [u, v] = read_segments(o, file);
                n = 2 * std::size_t(u) * std::size_t(v);
            } catch (const InputError&) {
                continue;
            }
            count_triangles(n, file + ": " + f.path);
        }
    }

    // The object's transform after a move by `anchor` (the shape's own place,
    // so that its points are made small, near 0), then the move to the
    // scene's coordinates: all in double, rounded to float once by the caller.
    glm::dmat4 placement(const Transform& t, const vec3& anchor = vec3(0.f)) const {
        return glm::translate(glm::dmat4(1.0), -scene.origin) * make_matrix(t) * glm::translate(glm::dmat4(1.0), dvec3(anchor));
    }

    void add_mesh(Mesh m, const ObjectCommon& c, int material, bool has_file_normals, bool smooth_shape,
                  const std::string& where, bool counted = false, const vec3& anchor = vec3(0.f)) {
        if (!counted) count_triangles(m.triangles.size(), where);
        m.normalize = c.normalize;
        apply_matrix(m, placement(c.transform, anchor));
        set_normal_recipe(m, c, has_file_normals, smooth_shape, where, scene.warnings);
        m.material = material;
        m.back_material = c.back_material.value_or(-1);
        m.object = scene.object_count;
        m.shading = c.shading.value_or(default_shading);
        scene.meshes.push_back(std::move(m));
    }

    // The emitter's surface as a mesh: the camera sees its radiance, and a
    // non-planar emitter shadows itself. (A hidden non-planar emitter must
    // still be in the BVH for its own shadows; it is seen black.)
    // `index` is the light's place in the file, `light_index` in Scene::lights
    // (a glTF lights entry may add several).
    void add_emitter(const AreaLight& light, int index, int light_index, bool visible) {
        Mesh m;
        for (const AreaTriangle& t : make_emitter_triangles(light)) {
            const auto base = unsigned(m.positions.size());
            m.positions.insert(m.positions.end(), {vec3(t.v0), vec3(t.v1), vec3(t.v2)});
            m.triangles.push_back({base, base + 1, base + 2});
        }
        m.normal_recipe.source = NormalSource::face;
        m.label = file + ": lights[" + std::to_string(index) + "]";
        m.material = fallback_material();
        m.object = -1;
        m.two_sided = light.two_sided;
        m.emitter = visible ? light_index : -1;
        if (!visible) m.material = black_material();
        scene.meshes.push_back(std::move(m));
    }

    int black_material() {
        Material m;
        m.name = "(hidden emitter)";
        m.ambient = m.diffuse = m.specular = Color(0.f);
        scene.materials.push_back(m);
        return int(scene.materials.size()) - 1;
    }

    // ---- glTF cameras and lights (docs/gltf.md) ----

    // Where a problem of the file that `f` names is: at f, or for a glTF
    // file given as the scene, in the file alone. Its scene is made up
    // (gltf_scene_json): no field of it is a place the user wrote.
    bool is_scene_file(const std::filesystem::path& path) const {
        return is_gltf_path(file) && path == std::filesystem::path(file);
    }
    std::string place_of(const Field& f, const std::filesystem::path& path) const {
        return is_scene_file(path) ? file : f.where();
    }
    // The JSON path an error at `place` (place_of) gives beside its message.
    std::string path_of(const Field& f, const std::string& place) const { return place == file ? "" : f.path; }
    // What a glTF file says of itself, once per file.
    void warn_file(const std::string& place, const std::filesystem::path& path, const std::vector<std::string>& warnings) {
        if (!warned_gltf.insert(path.string()).second) return;
        for (const std::string& w : warnings) scene.warnings.push_back(file_place(place, "", path.string()) + ": " + w);
    }

    // The file that `f` names at `path`, imported once per scene. A problem
    // inside it is an InputError at `place` (place_of), which also names
    // the field as its file and path (none for a glTF file given as the
    // scene), as a field's own error does.
    const ImportedFile& import_file(const Field& f, const std::filesystem::path& path, const std::string& place,
                                    MeshReader reader) {
        try {
            return imports.get(path, place, reader);
        } catch (const InputError& e) {
            if (!e.file.empty() || !e.path.empty()) throw;
            throw InputError(e.what(), file, path_of(f, place));
        }
    }

    // A glTF file named by `f`, read once per scene, its warnings once;
    // `place`: place_of.
    GltfContent gltf_file(const Field& f, const ImportedFile*& imp, std::string& place) {
        const std::filesystem::path path = base_dir / f.string();
        place = place_of(f, path);
        scene.inputs.push_back({"glTF file", file + ": " + f.path, path.string()});
        imp = &import_file(f, path, place, MeshReader::gltf);
        GltfContent g = gltf_content(*imp);
        warn_file(place, path, g.warnings);
        return g;
    }

    // "camera": {"gltf": FILE, "name": N | "index": I, "viewer": ...}. The
    // camera's aspect (perspective aspectRatio, orthographic xmag/ymag) goes
    // to `aspect` when the file states one.
    Camera read_gltf_camera(Object o, std::optional<double>& aspect) {
        Field f = o["gltf"];
        const ImportedFile* imp = nullptr;
        std::string place;
        const GltfContent g = gltf_file(f, imp, place);
        Camera c;
        if (o.has("viewer")) c.viewer = Viewer(1 + o["viewer"].choice({"local", "infinite"}));
        const bool by_name = o.has("name"), by_index = o.has("index");
        if (by_name && by_index) o.fail_on({"name", "index"}, "give at most one of \"name\" and \"index\"");
        std::string known;
        for (const GltfCamera& gc : g.cameras)
            known += (known.empty() ? "" : ", ") + std::to_string(gc.index) + " " + quoted_or_unnamed(gc.name) +
                     " (node " + quoted_or_unnamed(gc.node) + ", " + (gc.orthographic ? "orthographic" : "perspective") + ")";
        const GltfCamera* chosen = nullptr;
        if (by_index) {
            Field fi = o["index"];
            const int i = fi.integer(0, std::numeric_limits<int>::max());
            for (const GltfCamera& gc : g.cameras)
                if (!chosen && gc.index == i) chosen = &gc;
            if (!chosen)
                fi.fail("no camera with index " + std::to_string(i) + " is placed by a node of the file; its cameras: " +
                        (known.empty() ? "none" : known));
        } else if (by_name) {
            Field fn = o["name"];
            const std::string name = fn.string();
            for (const GltfCamera& gc : g.cameras)
                if (!chosen && gc.name == name) chosen = &gc;
            for (const GltfCamera& gc : g.cameras)
                if (!chosen && gc.node == name) chosen = &gc;
            if (!chosen)
                fn.fail("no camera or camera node named \"" + name + "\"; the file's cameras: " + (known.empty() ? "none" : known));
        } else if (!g.cameras.empty()) {
            chosen = &g.cameras.front();
        }
        o.finish();
        if (!chosen) return default_gltf_camera(*imp, place, c);
        const GltfCamera& gc = *chosen;
        c.eye = vec3(gc.eye);
        // A target as far as the eye is from the origin: the view direction
        // keeps float precision relative to the eye's coordinates.
        c.target = vec3(gc.eye + gc.forward * std::max(1.0, glm::length(gc.eye)));
        c.up = vec3(gc.up);
        if (gc.orthographic) {
            c.type = CameraType::orthographic;
            c.height = float(2 * std::abs(gc.ymag));
            aspect = std::abs(gc.xmag / gc.ymag);
            if (gc.xmag < 0 || gc.ymag < 0)
                scene.warnings.push_back(place + ": camera " + std::to_string(gc.index) +
                                         ": a negative xmag or ymag is taken by its magnitude");
        } else {
            c.type = CameraType::perspective;
            c.fovy = float(gc.yfov * 180 / M_PI);
            if (gc.aspect > 0) aspect = gc.aspect;
        }
        // The clip planes of the window_depth AOV; a perspective camera
        // without zfar is glTF's infinite projection, as glanz's without far.
        if (gc.znear > 0) {
            c.near = float(gc.znear);
            if (gc.zfar > gc.znear) c.far = float(gc.zfar);
        }
        if (normalize_or(c.target - c.eye, vec3(0.f)) == vec3(0.f) ||
            glm::length(glm::cross(glm::normalize(c.target - c.eye), c.up)) < 1e-6f)
            throw FieldError(place + ": camera " + std::to_string(gc.index) +
                                 ": its node's transform leaves no usable view direction and up",
                             file, path_of(f, place));
        return c;
    }

    // No camera in the file: look along −z at the centre of the meshes'
    // bounding box, from far enough that their bounding sphere fills the
    // smaller of the two fields of view (45° vertical).
    Camera default_gltf_camera(const ImportedFile& imp, const std::string& place, Camera c) {
        glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
        for (const ImportedMesh& im : imp.meshes)
            for (const uvec3& t : im.mesh.triangles)
                for (int k = 0; k < 3; ++k) {
                    lo = glm::min(lo, dvec3(im.mesh.positions[t[k]]));
                    hi = glm::max(hi, dvec3(im.mesh.positions[t[k]]));
                }
        if (lo.x > hi.x) {
            scene.warnings.push_back(place + ": the file has no camera and no triangles: glanz's default camera is used");
            return c;
        }
        const glm::dvec3 centre = (lo + hi) / 2.0;
        const double r = std::max(glm::length(hi - lo) / 2, 1e-6 * std::max(1.0, glm::length(centre)));
        const double half_v = 22.5 * M_PI / 180;
        const double half_h = std::atan(std::tan(half_v) * double(scene.image.width) / scene.image.height);
        const double dist = r / std::sin(std::min(half_v, half_h));
        c.type = CameraType::perspective;
        c.fovy = 45;
        c.eye = vec3(centre + glm::dvec3(0, 0, dist));
        c.target = vec3(centre);
        c.up = vec3(0, 1, 0);
        if (c.eye == c.target) c.eye.z = std::nextafter(c.target.z, std::numeric_limits<float>::max());
        scene.warnings.push_back(place + ": the file has no camera: looking along -z at the centre of its bounding box (" +
                                 std::to_string(centre.x) + ", " + std::to_string(centre.y) + ", " + std::to_string(centre.z) +
                                 ") from distance " + std::to_string(dist) + ", fovy 45");
        return c;
    }

    // {"type": "gltf", "file": FILE, "shadows": B}: the file's
    // KHR_lights_punctual lights as glanz lights, placed relative to the eye.
    void read_gltf_lights(Object o, SpectralScene* spectral) {
        (void)o["type"].string();
        Field f = o["file"];
        const bool shadows = o.has("shadows") ? o["shadows"].boolean() : true;
        o.finish();
        const ImportedFile* imp = nullptr;
        std::string at;
        const GltfContent g = gltf_file(f, imp, at);
        auto add = [&](const Light& l, const Color& intensity) {
            scene.lights.push_back(l);
            if (spectral) spectral->lights.push_back(make_rgb_spectrum(intensity, SpectrumRole::emission));
        };
        // Rounded to float first, as a scene file's vectors are.
        auto place = [&](const glm::dvec3& p) { return vec3(dvec3(vec3(p)) - scene.origin); };
        for (const GltfLight& gl : g.lights) {
            const Color intensity(float(gl.intensity.x), float(gl.intensity.y), float(gl.intensity.z));
            if (gl.type == "directional") {
                DirectionalLight l;
                l.direction = glm::normalize(vec3(gl.direction));
                l.intensity = intensity;
                l.shadows = shadows;
                add(l, intensity);
            } else if (gl.type == "point") {
                PointLight l;
                l.position = place(gl.position);
                l.intensity = intensity;
                l.range = float(gl.range);
                l.shadows = shadows;
                add(l, intensity);
            } else {
                SpotLight l;
                l.position = place(gl.position);
                l.direction = glm::normalize(vec3(gl.direction));
                // Through degrees, as a scene file's spot is read.
                l.cutoff_versine = spot_versine(gl.outer * 180 / M_PI);
                l.smooth_cone = true;
                l.cos_inner = spot_cos(gl.inner * 180 / M_PI);
                l.intensity = intensity;
                l.range = float(gl.range);
                l.shadows = shadows;
                add(l, intensity);
            }
        }
        if (g.lights.empty()) {
            // A headlight: white surfaces facing it show their baseColor (π lx on baseColor/π).
            DirectionalLight l;
            l.direction = normalize_or(scene.camera.target - scene.camera.eye, vec3(0, 0, -1));
            l.intensity = Color(float(M_PI));
            l.shadows = shadows;
            add(l, l.intensity);
            scene.warnings.push_back(at + ": the file has no KHR_lights_punctual lights: a directional light of " +
                                     "intensity π along the view direction is used");
        }
    }

    // A file's meshes with its materials (or the object's `material`). A
    // glTF file's meshes are one- or two-sided as their materials say,
    // unless the object sets `two_sided`.
    void add_imported(const ImportedFile& imp, const ObjectCommon& c, int material, const std::string& where,
                      const std::filesystem::path& path, const std::vector<char>* two_sided, bool object_sides) {
        if (imp.skipped_nonfinite)
            scene.warnings.push_back(where + ": skipped " + std::to_string(imp.skipped_nonfinite) +
                                     " triangles with NaN or Inf vertices");
        if (imp.skipped_non_triangles)
            scene.warnings.push_back(where + ": ignored " + std::to_string(imp.skipped_non_triangles) + " points and lines");
        std::vector<int> slot_material(imp.materials.size(), -1);
        std::string textures;  // of the file's materials that are used
        for (std::size_t k = 0; k < imp.meshes.size(); ++k) {
            const ImportedMesh& im = imp.meshes[k];
            int mat = material;
            if (mat < 0 && im.material_slot >= 0) {
                int& sm = slot_material[im.material_slot];
                if (sm < 0) {
                    sm = int(scene.materials.size());
                    scene.materials.push_back(imp.materials[im.material_slot]);
                    if (const std::string& t = imp.textures[im.material_slot]; !t.empty())
                        textures += (textures.empty() ? "" : "; ") + std::string("material ") +
                                    imp.materials[im.material_slot].name + " (" + t + ")";
                }
                mat = sm;
            }
            const bool has_normals = !im.mesh.normals.empty();
            const int used = mat >= 0 ? mat : fallback_material();
            auto textured = [&](int i) { return !scene.materials[std::size_t(i)].diffuse_texture.empty(); };
            Mesh mesh = im.mesh;
            // Texture coordinates that no texture reads would split the
            // vertices at their seams, and with them the averaged normals:
            // dropped, and the vertices welded as without them.
            if (!mesh.uvs.empty() && !textured(used) && !(c.back_material && textured(*c.back_material))) {
                mesh.uvs.clear();
                weld_vertices(mesh);
            }
            add_mesh(std::move(mesh), c, used, has_normals, true, where);
            if (two_sided && !object_sides) scene.meshes.back().two_sided = (*two_sided)[k] != 0;
        }
        // Once per file: another object with the same file adds nothing to know.
        if (!textures.empty() && warned_textures.insert(path.string()).second)
            scene.warnings.push_back(file_place(where, "", path.string()) +
                                     ": texture maps are not applied (glanz applies diffuse colour maps only): " +
                                     textures);
    }

    void read_object(Object o) {
        const std::string where = file + ": " + o.path();
        const std::string shape = o["shape"].string();
        ObjectCommon c = read_common(o, material_index);
        const int material = c.material.value_or(-1);
        if (c.back_material && !c.two_sided)
            scene.warnings.push_back(where + ": back_material is unused: the object is one-sided (GL_LIGHT_MODEL_TWO_SIDE "
                                     "off lights the back with the front material)");
        if (shape == "sphere") {
            const vec3 center = o.has("center") ? o["center"].vector() : vec3(0.f);
            const float radius = o.has("radius") ? o["radius"].single(0, max_coordinate, true) : 1.f;
            const auto [u, v] = read_segments(o, file);
            // `segments` was read above even for an exact sphere: it may stay
            // when a sweep switches a sphere to exact with --set.
            const bool exact = o.has("exact") && o["exact"].boolean();
            if (exact) {
                const Shading sh = c.shading.value_or(default_shading);
                if (sh.algorithm != ShadingAlgorithm::phong && !warned_exact_shading) {
                    warned_exact_shading = true;
                    const std::string p = o.has("shading") ? join_path(o.path(), "shading") : "shading";
                    const ValueOrigin* from = ValueOrigins::of(p);
                    scene.warnings.push_back(where + ": " + (sh.algorithm == ShadingAlgorithm::flat ? "flat" : "gouraud") +
                                             " shading" + (from ? " (" + from->option + ")" : std::string()) +
                                             " changes nothing on exact spheres: they have no facets and are lit per "
                                             "pixel (warned once)");
                }
                const vec3 s = c.transform.scale;
                if (s.x != s.y || s.y != s.z) o["scale"].fail("an exact sphere takes a uniform scale");
                Sphere sp;
                sp.center = vec3(placement(c.transform) * glm::dvec4(dvec3(center), 1.0));
                sp.radius = radius * std::abs(s.x);
                if (!is_finite(sp.center) || !(sp.radius > 0) || !std::isfinite(sp.radius))
                    o.self().fail("the transformed sphere is out of range");
                sp.material = material >= 0 ? material : fallback_material();
                sp.back_material = c.back_material.value_or(-1);
                sp.object = scene.object_count;
                sp.two_sided = c.two_sided;
                scene.spheres.push_back(sp);
            } else {
                // Counted with the other spheres before any was made (count_spheres).
                // Made around 0 and moved to `center` in double: its points far
                // from the origin would round to a coarse float grid.
                add_mesh(make_uv_sphere(vec3(0.f), radius, u, v), c, material >= 0 ? material : fallback_material(), true,
                         true, where, true, center);
            }
        } else if (shape == "quad") {
            const vec3 corner = o["corner"].vector(), e1 = o["edge1"].vector(), e2 = o["edge2"].vector();
            // In double, where the products of floats are exact: the cross
            // product is 0 only for parallel edges, and never overflows.
            if (glm::cross(dvec3(e1), dvec3(e2)) == dvec3(0.0)) o["edge2"].fail("edge1 and edge2 span no area");
            add_mesh(make_quad(corner, e1, e2), c, material >= 0 ? material : fallback_material(), true, false, where);
        } else if (shape == "box") {
            const vec3 lo = o["min"].vector(), hi = o["max"].vector();
            if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) o["max"].fail("must exceed min in every axis");
            add_mesh(make_box(lo, hi), c, material >= 0 ? material : fallback_material(), true, false, where);
        } else if (shape == "mesh" || shape == "gltf") {
            Field f = o["file"];
            const std::filesystem::path path = base_dir / f.string();
            const bool gltf = shape == "gltf";
            scene.inputs.push_back({gltf ? "glTF file" : "mesh file", file + ": " + f.path, path.string()});
            const std::string place = place_of(f, path);
            const ImportedFile& imp = import_file(f, path, place, gltf ? MeshReader::gltf : MeshReader::assimp);
            std::optional<GltfContent> content;
            if (gltf) {
                content = gltf_content(imp);
                // Once per file, as the texture maps below.
                warn_file(is_scene_file(path) ? file : where, path, content->warnings);
            }
            add_imported(imp, c, material, is_scene_file(path) ? file : where, path,
                         content ? &content->two_sided : nullptr, o.has("two_sided"));
        } else {
            o["shape"].fail("must be one of sphere, quad, box, mesh, gltf, got \"" + shape + "\"");
        }
        o.finish();
        ++scene.object_count;
    }
};

}  // namespace

Scene load_scene_json(Json j, const std::string& label, const std::filesystem::path& base_dir, const LoadOptions& options) {
    std::vector<ValueOrigin> origins;
    for (const std::string& a : options.overrides) {
        try {
            origins.push_back({apply_override(j, a), "--set " + a});
        } catch (InputError& e) {
            e.file = label;  // the override's key is the path
            throw;
        }
    }
    // Where image is not an object, reading it reports that.
    const bool image_object = j.is_object() && (!j.contains("image") || j["image"].is_object());
    if (options.spp && image_object) {
        j["image"]["spp"] = *options.spp;
        origins.push_back({"image.spp", "--spp " + std::to_string(*options.spp)});
    }
    if (options.target_error && image_object) {
        j["image"]["target_error"] = *options.target_error;
        char text[32];
        const auto end = std::to_chars(text, text + sizeof text, *options.target_error).ptr;  // shortest: 0.01
        origins.push_back({"image.target_error", "--target-error " + std::string(text, end)});
    }
    if (options.shading) {
        // --shading replaces the algorithm everywhere, options stay as written.
        static const char* names[] = {"flat", "gouraud", "phong"};
        const std::string option = std::string("--shading ") + names[int(*options.shading)];
        auto force = [&](Json& node, const std::string& path) {
            if (node.is_object() && node.contains("algorithm")) node["algorithm"] = names[int(*options.shading)];
            else node = names[int(*options.shading)];
            origins.push_back({path, option});
        };
        if (j.is_object()) {
            force(j["shading"], "shading");
            if (j.contains("objects") && j["objects"].is_array())
                for (std::size_t i = 0; i < j["objects"].size(); ++i)
                    if (Json& o = j["objects"][i]; o.is_object() && o.contains("shading"))
                        force(o["shading"], index_path("objects", i) + ".shading");
        }
    }
    if (options.camera) {
        // --camera picks one of a glTF camera's file cameras: an index when
        // it is all digits, else a name.
        const std::string& v = *options.camera;
        const bool digits = !v.empty() && v.size() <= 9 && v.find_first_not_of("0123456789") == std::string::npos;
        if (!(j.is_object() && j.contains("camera") && j["camera"].is_object() && j["camera"].contains("gltf")))
            throw InputError("--camera " + v + " on " + label +
                             ": the scene's camera does not come from a glTF file (\"camera\": {\"gltf\": FILE})");
        Json& c = j["camera"];
        c.erase("name");
        c.erase("index");
        if (digits) c["index"] = std::stoi(v);
        else c["name"] = v;
        origins.push_back({digits ? "camera.index" : "camera.name", "--camera " + v});
    }
    Scene scene;
    scene.path = label;
    scene.origins = origins;
    const ValueOrigins scope(std::move(origins));
    try {
        scene.settings_json = j.dump();
    } catch (const Json::type_error&) {
        // Only text that is not UTF-8 fails to dump; the file itself was
        // checked by the parser, so it came from an override.
        throw InputError(label + ": a --set override contains text that is not valid UTF-8");
    }
    // The preset's defaults go into the JSON itself, where it has no value.
    const Json preset = apply_conventions(j, label, scene.conventions);
    Loader ld{label, base_dir, scene, {}, {}, -1, MeshImportCache(options.mesh_import), options.max_triangles};
    if (preset.contains("materials")) ld.default_material_keys = preset["materials"];
    Object top(Field{j, "", label});
    if (top.has("description")) (void)top["description"].string();
    if (top.has("conventions")) (void)top["conventions"].string();
    // The colour mode first: it decides how every colour below is read.
    std::optional<SpectralScene> spectral;
    if (top.has("color")) spectral = read_color_mode(top["color"]);
    const ColorReader cr{base_dir, spectral ? &*spectral : nullptr, &scene.inputs};
    // The image first: a glTF camera may set its height, a default glTF camera frames its aspect.
    if (top.has("image")) scene.image = read_image(top["image"], cr);
    if (top.has("camera")) {
        Field f = top["camera"];
        std::optional<double> aspect;
        if (f.value.is_object() && f.value.contains("gltf")) scene.camera = ld.read_gltf_camera(f, aspect);
        else scene.camera = read_camera(f);
        if (aspect) {
            // The file's aspect decides the image's height unless the scene sets one.
            const bool height_set = j.contains("image") && j["image"].is_object() && j["image"].contains("height");
            // In double and bounded before it becomes an int: an aspect
            // (aspectRatio, xmag/ymag) may be as far from 1 as 1e-30 or 1e30.
            const double fit = double(scene.image.width) / *aspect;
            std::ostringstream shown;
            shown << "the glTF camera's aspect " << *aspect;
            if (!height_set) {
                const double height = std::round(fit);
                if (!(height >= 1 && height <= max_image_side && scene.image.width * height <= double(max_image_pixels))) {
                    shown << " makes an image of " << scene.image.width << " by " << fit << " pixels: set image.height";
                    f.fail(shown.str());
                }
                scene.image.height = int(height);
            } else if (std::round(fit) != scene.image.height) {
                scene.warnings.push_back(f.where() + ": " + shown.str() + " differs from the image's " +
                                         std::to_string(scene.image.width) + "x" + std::to_string(scene.image.height) +
                                         ": glanz keeps the vertical field of view (orthographic: the height) and the image's aspect");
            }
        }
    }
    // Everything from here on is placed relative to the eye (Scene::origin),
    // in double before it is rounded to float.
    scene.origin = dvec3(scene.camera.eye);
    scene.camera.target = vec3(dvec3(scene.camera.target) - scene.origin);
    scene.camera.eye = vec3(0.f);
    if (top.has("output")) scene.output = read_output(top["output"]);
    check_window_depth(scene, top);
    if (top.has("triangles")) scene.triangles = TriangleTest(top["triangles"].choice(triangle_test_names));
    if (top.has("shading")) ld.default_shading = read_shading(top["shading"]);
    if (top.has("materials")) {
        Object mats(top["materials"]);
        for (const auto& [name, value] : mats.self().value.items()) {
            ld.material_index[name] = int(scene.materials.size());
            scene.materials.push_back(read_material(mats[name], name, cr));
        }
        mats.finish();
    }
    if (top.has("objects")) {
        Field f = top["objects"];
        if (!f.value.is_array()) f.fail("must be an array of objects");
        ld.count_spheres(f);
        for (std::size_t i = 0; i < f.value.size(); ++i) ld.read_object(Field{f.value[i], index_path(f.path, i), label});
    }
    if (top.has("lights")) {
        Field f = top["lights"];
        if (!f.value.is_array()) f.fail("must be an array of lights");
        for (std::size_t i = 0; i < f.value.size(); ++i) {
            const Field lf{f.value[i], index_path(f.path, i), label};
            if (lf.value.is_object() && lf.value.contains("type") && lf.value["type"] == "gltf") {
                ld.read_gltf_lights(lf, spectral ? &*spectral : nullptr);
                continue;
            }
            bool visible = false;
            Spectrum spectrum;
            scene.lights.push_back(read_light(lf, base_dir, visible, cr, spectrum, ld.imports, scene.origin));
            if (spectral) spectral->lights.push_back(std::move(spectrum));
            if (const auto* al = std::get_if<AreaLight>(&scene.lights.back()); al && (visible || needs_emitter_in_accel(*al)))
                ld.add_emitter(*al, int(i), int(scene.lights.size()) - 1, visible);
        }
    }
    top.finish();
    ld.imports.clear();
    if (spectral) {
        // Materials that did not come from the file's "materials" (mesh
        // files, defaults, hidden emitters) have RGB only: upsample them.
        for (std::size_t i = spectral->materials.size(); i < scene.materials.size(); ++i) {
            const Material& m = scene.materials[i];
            spectral->materials.push_back(make_rgb_spectral_material(m.ambient, m.diffuse, m.specular));
        }
        scene.spectral = std::make_shared<const SpectralScene>(std::move(*spectral));
    }

    prepare(scene, {options.max_triangles});
    check_textures(scene);

    std::vector<bool> used(scene.materials.size(), false);
    for (const Mesh& m : scene.meshes) {
        used[m.material] = true;
        if (m.back_material >= 0) used[m.back_material] = true;
    }
    for (const Sphere& s : scene.spheres) {
        used[s.material] = true;
        if (s.back_material >= 0) used[s.back_material] = true;
    }
    for (std::size_t i = 0; i < used.size(); ++i)
        if (!used[i]) scene.warnings.push_back(label + ": materials." + scene.materials[i].name + ": defined but not used");
    return scene;
}

Json read_scene_file(const std::filesystem::path& file) {
    // A glTF file where a scene is expected is the scene of its meshes, its
    // first camera and its lights (docs/gltf.md).
    if (is_gltf_path(file)) {
        check_input_file(file, "scene file");
        return gltf_scene_json(file);
    }
    const std::string text = read_text_file(file, "scene file", max_scene_file_bytes);
    // A key given twice in one object would silently keep the last value:
    // as much a typo as an unknown key, so it is an error too.
    return parse_json_text(text, file.string());
}

Json gltf_scene_json(const std::filesystem::path& file) {
    const std::string name = file.filename().string();
    return Json{{"camera", {{"gltf", name}}},
                {"objects", Json::array({{{"shape", "gltf"}, {"file", name}}})},
                {"lights", Json::array({{{"type", "gltf"}, {"file", name}}})}};
}

Scene load_scene(const std::filesystem::path& file, const LoadOptions& options) {
    return load_scene_json(read_scene_file(file), file.string(), file.parent_path(), options);
}

}  // namespace glanz
