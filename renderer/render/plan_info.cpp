#include "render/plan_info.h"

#include "lighting/spectral_colors.h"
#include "scene/spectral_scene.h"

#include <cmath>
#include <numbers>
#include <sstream>

namespace glanz {

namespace {

using nlohmann::ordered_json;

ordered_json vector_json(const dvec3& v) { return ordered_json::array({v.x, v.y, v.z}); }

// The camera in world coordinates (the scene's are relative to its eye).
ordered_json camera_json(const Scene& s) {
    const Camera& c = s.camera;
    const bool perspective = c.type == CameraType::perspective;
    ordered_json j = {{"type", perspective ? "perspective" : "orthographic"},
              {"eye", vector_json(s.origin + dvec3(c.eye))},
              {"target", vector_json(s.origin + dvec3(c.target))},
              {"up", vector_json(dvec3(c.up))}};
    const double aspect = double(s.image.width) / s.image.height;
    if (perspective) {
        constexpr double pi_d = std::numbers::pi;
        j["fovy"] = double(c.fovy);
        j["horizontal_fovy"] = 2 * std::atan(std::tan(double(c.fovy) * pi_d / 360) * aspect) * 180 / pi_d;
    } else {
        j["view"] = ordered_json::array({double(c.height) * aspect, double(c.height)});
    }
    return j;
}

ordered_json bounds_json(const Scene& s) {
    const std::optional<Bounds> b = world_bounds(s);
    if (!b) return nullptr;
    return {{"min", vector_json(b->min)}, {"max", vector_json(b->max)}, {"size", vector_json(b->max - b->min)}};
}

ordered_json color_json(const Scene& s) {
    if (!s.spectral) return {{"mode", "rgb"}};
    const WavelengthSampling& w = s.spectral->wavelengths;
    ordered_json j = {{"mode", "spectral"}};
    if (w.kind == WavelengthSampling::Kind::bins) {
        j["wavelengths"] = make_spectral_bins(w.step).wavelengths.size();
        j["bins_nm"] = w.step;
    } else {
        j["wavelengths"] = w.count;
        j["stratified_seed"] = w.seed;
    }
    j["passes"] = spectral_pass_count(w);
    j["white_balance"] = s.spectral->white_balance_name;
    return j;
}

constexpr const char* shape_names[] = {"quad", "disk", "triangle", "mesh"};

// Each area light and what its cost per shading point is.
ordered_json area_lights_json(const Scene& s) {
    ordered_json list = ordered_json::array();
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
        const auto* a = std::get_if<AreaLight>(&s.lights[i]);
        if (!a) continue;
        ordered_json j = {{"light", i}, {"shape", shape_names[a->shape.index()]}, {"sampling", area_sampling_names[int(a->sampling)]},
                  {"samples", a->samples}};
        if (a->sampling == AreaSampling::stratified) {
            j["grid"] = stratified_grid(a->samples);  // taken as m × m
        }
        j["shadows"] = a->shadows;
        list.push_back(j);
    }
    return list;
}

std::string vector_text(const ordered_json& v) {
    std::ostringstream os;
    os << "[" << v[0].get<double>() << ", " << v[1].get<double>() << ", " << v[2].get<double>() << "]";
    return os.str();
}

std::string camera_text(const ordered_json& c, const ordered_json& image) {
    std::ostringstream os;
    os << c["type"].get<std::string>() << ", eye " << vector_text(c["eye"]) << ", target " << vector_text(c["target"])
       << ", up " << vector_text(c["up"]);
    if (c.contains("fovy"))
        os << ", fovy " << c["fovy"].get<double>() << " deg (horizontal " << c["horizontal_fovy"].get<double>() << ")";
    else
        os << ", view " << c["view"][0].get<double>() << " x " << c["view"][1].get<double>();
    os << ", " << image["width"].get<int>() << "x" << image["height"].get<int>() << " pixels";
    return os.str();
}

std::string bounds_text(const ordered_json& b) {
    if (b.is_null()) return "empty (no geometry)";
    return vector_text(b["min"]) + " to " + vector_text(b["max"]) + ", size " + vector_text(b["size"]);
}

std::string color_text(const ordered_json& c) {
    if (c["mode"] == "rgb") return "RGB";
    std::ostringstream os;
    if (c.contains("bins_nm"))
        os << "spectral, " << c["wavelengths"].get<std::size_t>() << " wavelengths per sample (" << c["bins_nm"].get<double>()
           << " nm bins)";
    else
        os << "spectral, " << c["wavelengths"].get<int>() << " stratified wavelengths per sample (seed "
           << c["stratified_seed"].get<std::uint64_t>() << ")";
    const int passes = c["passes"].get<int>();
    os << ", " << passes << (passes == 1 ? " pass" : " passes") << " per camera ray, white balance "
       << c["white_balance"].get<std::string>();
    return os.str();
}

std::string area_lights_text(const ordered_json& list) {
    std::ostringstream os;
    for (const ordered_json& a : list) {
        const int samples = a["samples"].get<int>();
        const std::string sampling = a["sampling"].get<std::string>();
        const bool shadows = a["shadows"].get<bool>();
        os << "  lights[" << a["light"].get<std::size_t>() << "]: " << a["shape"].get<std::string>() << ", " << sampling
           << ", ";
        if (a.contains("grid")) {
            const int m = a["grid"].get<int>();
            os << samples << " samples (taken as " << m << "x" << m << " = " << m * m << ")";
        } else if (sampling == "analytic") {
            os << "the exact unshadowed integral; " << samples << " Sobol samples for "
               << (shadows ? "the shadow ratio and " : "") << "Blinn-Phong highlights";
        } else {
            os << samples << " samples";
        }
        os << (shadows ? "" : ", no shadows") << "\n";
    }
    return os.str();
}

std::string triangles_text(const std::string& test) {
    if (test == "robust") return "robust (Embree's robust test: watertight along edges)";
    if (test == "watertight") return "watertight (glanz's test: watertight at edges and vertices)";
    return "fast (Embree's fast test: not watertight)";
}

}  // namespace

ordered_json info_json(const Scene& s, const Plan& p) {
    ordered_json j;
    j["scene"] = s.path;
    j["image"] = {{"width", s.image.width},
                  {"height", s.image.height},
                  {"spp", s.image.spp},
                  {"jitter", p.supersampling && s.image.jitter},
                  {"samples_at", !p.supersampling ? "pixel centres" : s.image.jitter ? "jittered strata" : "strata centres"}};
    j["adaptive"] = p.adaptive ? ordered_json{{"target_error", s.image.target_error}} : ordered_json(false);
    j["camera"] = camera_json(s);
    j["bounds"] = bounds_json(s);
    j["color"] = color_json(s);
    j["tonemap"] = tonemap_names[int(s.output.tonemap)];
    j["geometry"] = {{"triangles", p.triangles}, {"vertices", p.vertices}, {"meshes", p.meshes},
                     {"exact_spheres", p.exact_spheres}};
    j["lights"] = {{"ambient", p.ambient_lights}, {"point", p.point_lights}, {"directional", p.directional_lights},
                   {"spot", p.spot_lights}, {"goniometric", p.goniometric_lights}, {"area", p.area_lights},
                   {"area_samples", p.area_samples}};
    j["area_lights"] = area_lights_json(s);
    j["triangles"] = triangle_test_names[int(s.triangles)];
    j["conventions"] = s.conventions;
    j["shadows"] = p.shadows;
    j["specular"] = p.specular;
    j["lighting"] = {{"per_pixel", p.per_pixel_lighting}, {"per_vertex", p.vertex_lighting}};
    ordered_json aovs = ordered_json::array();
    for (Aov a : s.output.aovs) aovs.push_back(aov_names[int(a)]);
    j["aovs"] = aovs;
    j["memory_bytes"] = p.memory_bytes;
    // With textures OpenImageIO is loaded, and counted, already.
    j["jpeg_tiff_extra_bytes"] = p.textures ? std::size_t(0) : image_plugin_bytes;
    j["warnings"] = s.warnings;
    return j;
}

std::string info_text(const ordered_json& j) {
    std::ostringstream os;
    auto yes = [](const ordered_json& b) { return b.get<bool>() ? "yes" : "no"; };
    const ordered_json& image = j["image"];
    const ordered_json& g = j["geometry"];
    const ordered_json& l = j["lights"];
    const ordered_json& lighting = j["lighting"];
    const bool per_pixel = lighting["per_pixel"].get<bool>(), per_vertex = lighting["per_vertex"].get<bool>();
    os << "scene:      " << j["scene"].get<std::string>() << "\n"
       << "image:      " << image["width"].get<int>() << "x" << image["height"].get<int>() << ", "
       << image["spp"].get<int>() << " spp (" << image["samples_at"].get<std::string>() << ")\n";
    if (j["adaptive"].is_object())
        os << "adaptive:   rounds of batches until the estimated relative RMSE is below "
           << std::to_string(j["adaptive"]["target_error"].get<double>()) << " (spp and area samples are upper bounds)\n";
    os << "camera:     " << camera_text(j["camera"], image) << "\n"
       << "bounds:     " << bounds_text(j["bounds"]) << "\n"
       << "color:      " << color_text(j["color"]) << "\n"
       << "tonemap:    " << j["tonemap"].get<std::string>() << " (PNG, JPEG, TIFF; EXR is linear)\n"
       << "geometry:   " << g["triangles"].get<std::size_t>() << " triangles, " << g["vertices"].get<std::size_t>()
       << " vertices in " << g["meshes"].get<std::size_t>() << " meshes, " << g["exact_spheres"].get<std::size_t>()
       << " exact spheres\n"
       << "lights:     " << l["ambient"].get<int>() << " ambient, " << l["point"].get<int>() << " point, "
       << l["directional"].get<int>() << " directional, " << l["spot"].get<int>() << " spot, "
       << l["goniometric"].get<int>() << " goniometric, " << l["area"].get<int>() << " area";
    if (l["area"].get<int>() > 0) os << " (" << l["area_samples"].get<int>() << " samples per shading point)";
    os << "\n"
       << area_lights_text(j["area_lights"])
       << "triangles:  " << triangles_text(j["triangles"].get<std::string>()) << "\n"
       << "conventions: " << j["conventions"].get<std::string>() << "\n"
       << "shadows:    " << yes(j["shadows"]) << "\n"
       << "specular:   " << yes(j["specular"]) << "\n"
       << "lighting:   " << (per_pixel ? "per pixel (Phong, exact)" : "") << (per_pixel && per_vertex ? " and " : "")
       << (per_vertex ? "per vertex (flat, Gouraud)" : "") << (!per_pixel && !per_vertex ? "nothing to light" : "")
       << "\n"
       << "AOVs:       ";
    std::string aovs;
    for (const ordered_json& a : j["aovs"]) aovs += (aovs.empty() ? "" : ", ") + a.get<std::string>();
    const std::size_t mib = std::size_t(1) << 20;
    os << (aovs.empty() ? "none" : aovs) << "\n"
       << "memory:     about " << (j["memory_bytes"].get<std::size_t>() + mib - 1) / mib << " MiB";
    if (const std::size_t extra = j["jpeg_tiff_extra_bytes"].get<std::size_t>(); extra > 0)
        os << " (a JPEG or TIFF output loads " << extra / mib << " MiB of OpenImageIO after the BVH is freed)";
    os << "\n";
    for (const ordered_json& w : j["warnings"]) os << "warning:    " << w.get<std::string>() << "\n";
    return os.str();
}

}  // namespace glanz
