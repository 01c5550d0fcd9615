// The "conventions" presets: "opengl" gives every key a scene leaves out
// OpenGL's fixed-function default (each asserted against the value OpenGL
// 2.1's state tables 6.10 and 6.11 give it), explicit values win, and the
// default preset changes nothing.
#include "test_util.h"

#include "scene/spectral_scene.h"

namespace glanz::test {
namespace {

const char* scene_text(const std::string& top, const std::string& material, const std::string& object,
                       const std::string& light, const std::string& extra_light = "") {
    static std::string s;
    s = R"({)" + top + R"("camera": {"eye": [0, 0, 5]},
        "materials": {"m": {)" + material + R"(}},
        "objects": [{"shape": "sphere", "material": "m")" + object + R"(}, {"shape": "quad", "corner": [-1, -1, -1],
                     "edge1": [2, 0, 0], "edge2": [0, 2, 0])" + object + R"(}],
        "lights": [{"type": "point", "position": [0, 3, 3])" + light + R"(},
                   {"type": "spot", "position": [0, 3, 3], "direction": [0, -1, 0], "cutoff": 30)" + light + R"(},
                   {"type": "directional", "direction": [0, -1, 0]},
                   {"type": "quad", "corner": [-1, 4, -1], "edge1": [2, 0, 0], "edge2": [0, 0, 2], "intensity": 1})" +
        extra_light + "]}";
    return s.c_str();
}

void expect_material(const Material& m, float ambient, float diffuse, float specular, float emission, float shininess,
                     Highlight highlight, const std::string& what) {
    EXPECT_EQ(m.ambient, Color(ambient)) << what;
    EXPECT_EQ(m.diffuse, Color(diffuse)) << what;
    EXPECT_EQ(m.specular, Color(specular)) << what;
    EXPECT_EQ(m.emission, Color(emission)) << what;
    EXPECT_EQ(m.shininess, shininess) << what;
    EXPECT_EQ(m.highlight, highlight) << what;
}

TEST(Conventions, OpenGlPresetGivesOpenGlsDefaults) {
    const Scene s = scene_from_json(scene_text(R"("conventions": "opengl", )", "", "", ""));
    EXPECT_EQ(s.conventions, "opengl");
    // GL_AMBIENT 0.2, GL_DIFFUSE 0.8, GL_SPECULAR 0, GL_EMISSION 0, GL_SHININESS 0 of a material,
    // for a material of the scene and for the default material (the quad has none).
    ASSERT_EQ(s.materials.size(), 2u);
    expect_material(s.materials[0], 0.2f, 0.8f, 0.f, 0.f, 0.f, Highlight::blinn, "materials.m");
    expect_material(s.materials[1], 0.2f, 0.8f, 0.f, 0.f, 0.f, Highlight::blinn, "the default material");
    // GL_LIGHT_MODEL_TWO_SIDE false; no shadows, so no terminator offset.
    ASSERT_EQ(s.meshes.size(), 3u);  // and the area light's surface
    for (const Mesh& m : s.meshes) {
        if (m.emitter >= 0) continue;
        EXPECT_FALSE(m.two_sided);
        EXPECT_FALSE(m.terminator_offset);
    }
    // GL_LIGHT_MODEL_LOCAL_VIEWER false with a perspective camera.
    EXPECT_EQ(s.camera.viewer, Viewer::infinite);
    // Attenuation (kc, kl, kq) = (1, 0, 0), and no shadows.
    ASSERT_EQ(s.lights.size(), 5u);
    for (int j : {0, 1}) {
        const Falloff f = j == 0 ? std::get<PointLight>(s.lights[j]).falloff : std::get<SpotLight>(s.lights[j]).falloff;
        EXPECT_EQ(f.kind, Falloff::Kind::polynomial) << j;
        EXPECT_EQ(f.kc, 1.f) << j;
        EXPECT_EQ(f.kl, 0.f) << j;
        EXPECT_EQ(f.kq, 0.f) << j;
    }
    for (int j = 0; j < 4; ++j) EXPECT_FALSE(casts_shadows(s.lights[j])) << j;
    // GL_LIGHT_MODEL_AMBIENT 0.2 as an ambient light, after the scene's lights.
    ASSERT_TRUE(std::holds_alternative<AmbientLight>(s.lights[4]));
    EXPECT_EQ(std::get<AmbientLight>(s.lights[4]).intensity, Color(0.2f));
}

TEST(Conventions, ExplicitValuesWinOverThePreset) {
    const Scene s = scene_from_json(scene_text(
        R"("conventions": "opengl", )",
        R"("ambient": 0.1, "diffuse": 0.3, "specular": 0.4, "emission": 0.5, "shininess": 7, "highlight": "phong")",
        R"(, "two_sided": true, "terminator": "offset")", R"(, "falloff": [0, 0, 1], "shadows": true)",
        R"(, {"type": "ambient", "intensity": 0.05})"));
    expect_material(s.materials[0], 0.1f, 0.3f, 0.4f, 0.5f, 7.f, Highlight::phong, "materials.m");
    for (const Mesh& m : s.meshes) {
        if (m.emitter >= 0) continue;
        EXPECT_TRUE(m.two_sided);
        EXPECT_TRUE(m.terminator_offset);
    }
    const Falloff f = std::get<PointLight>(s.lights[0]).falloff;
    EXPECT_EQ(f.kc, 0.f);
    EXPECT_EQ(f.kq, 1.f);
    EXPECT_TRUE(casts_shadows(s.lights[0]));
    // The scene's own ambient light replaces GL_LIGHT_MODEL_AMBIENT: none is added.
    ASSERT_EQ(s.lights.size(), 5u);
    EXPECT_EQ(std::get<AmbientLight>(s.lights[4]).intensity, Color(0.05f));
    const Scene v = scene_from_json(R"({"conventions": "opengl", "camera": {"viewer": "local"}})");
    EXPECT_EQ(v.camera.viewer, Viewer::local);
}

// glTF 2.0's defaults: the colour is a baseColor (white by default) whose
// Lambertian BRDF is baseColor/π, no highlight; doubleSided false;
// KHR_lights_punctual's inverse-square lights, spots of outerConeAngle π/4
// and innerConeAngle 0 with the smooth cone; shadows; no ambient light.
TEST(Conventions, GltfPresetGivesGltfsDefaults) {
    const double pi = 3.14159265358979323846;
    const Scene s = scene_from_json(scene_text(R"("conventions": "gltf", )", R"("diffuse": [0.8, 0.4, 0.2])", "", "",
                                               R"(, {"type": "spot", "position": [0, 3, 3], "direction": [0, -1, 0]})"));
    EXPECT_EQ(s.conventions, "gltf");
    ASSERT_EQ(s.materials.size(), 2u);
    const Color base(float(double(0.8f) / pi), float(double(0.4f) / pi), float(double(0.2f) / pi));
    EXPECT_EQ(s.materials[0].diffuse, base);
    EXPECT_EQ(s.materials[0].ambient, base);  // follows the diffuse colour, as in the glTF import
    EXPECT_EQ(s.materials[0].specular, Color(0.f));
    // The default material: glTF's white baseColor.
    EXPECT_EQ(s.materials[1].diffuse, Color(float(1 / pi)));
    EXPECT_EQ(s.materials[1].specular, Color(0.f));
    for (const Mesh& m : s.meshes) {
        if (m.emitter < 0) {
            EXPECT_FALSE(m.two_sided);
        }
    }
    // The scene's five lights and no ambient light added.
    ASSERT_EQ(s.lights.size(), 5u);
    for (const Light& l : s.lights) EXPECT_FALSE(std::holds_alternative<AmbientLight>(l));
    for (int j : {0, 1, 4}) {
        const Falloff f = j == 0 ? std::get<PointLight>(s.lights[j]).falloff : std::get<SpotLight>(s.lights[j]).falloff;
        EXPECT_EQ(f.kind, Falloff::Kind::inverse_square) << j;
    }
    for (int j = 0; j < 4; ++j) EXPECT_TRUE(casts_shadows(s.lights[j])) << j;
    // The spot without cone keys: outer π/4, inner 0, smooth.
    const SpotLight& sp = std::get<SpotLight>(s.lights[4]);
    EXPECT_FLOAT_EQ(sp.cutoff_versine, float(1 - std::cos(pi / 4)));
    EXPECT_TRUE(sp.smooth_cone);
    EXPECT_EQ(sp.cos_inner, 1.f);
    // The spot with a cutoff keeps it, inner 0 below it.
    const SpotLight& sp30 = std::get<SpotLight>(s.lights[1]);
    EXPECT_FLOAT_EQ(sp30.cutoff_versine, float(1 - std::cos(pi / 6)));
    EXPECT_TRUE(sp30.smooth_cone);
}

TEST(Conventions, ExplicitValuesWinOverTheGltfPreset) {
    const Scene s = scene_from_json(scene_text(
        R"("conventions": "gltf", )", R"("diffuse": 0.3, "ambient": 0.1, "specular": 0.4, "over_pi": false)",
        R"(, "two_sided": true)", R"(, "falloff": "none", "shadows": false)",
        R"(, {"type": "spot", "position": [0, 3, 3], "direction": [0, -1, 0], "cutoff": 20, "inner": 10},
             {"type": "ambient", "intensity": 0.05})"));
    expect_material(s.materials[0], 0.1f, 0.3f, 0.4f, 0.f, 32.f, Highlight::phong, "materials.m");
    for (const Mesh& m : s.meshes) {
        if (m.emitter < 0) {
            EXPECT_TRUE(m.two_sided);
        }
    }
    EXPECT_EQ(std::get<PointLight>(s.lights[0]).falloff.kind, Falloff::Kind::none);
    EXPECT_FALSE(casts_shadows(s.lights[0]));
    ASSERT_EQ(s.lights.size(), 6u);
    EXPECT_FLOAT_EQ(std::get<SpotLight>(s.lights[4]).cos_inner, float(std::cos(10 * 3.14159265358979323846 / 180)));
    EXPECT_FLOAT_EQ(std::get<SpotLight>(s.lights[4]).cutoff_versine,
                    float(1 - std::cos(20 * 3.14159265358979323846 / 180)));
    EXPECT_EQ(std::get<AmbientLight>(s.lights[5]).intensity, Color(0.05f));
    // "over_pi" on its own, in the default preset: rd = diffuse/π, ra = ambient/π.
    const Scene g = scene_from_json(R"({"materials": {"m": {"diffuse": 0.5, "ambient": 0.25, "over_pi": true}},
        "objects": [{"shape": "sphere", "material": "m"}]})");
    EXPECT_EQ(g.materials[0].diffuse, Color(float(0.5 / 3.14159265358979323846)));
    EXPECT_EQ(g.materials[0].ambient, Color(float(0.25 / 3.14159265358979323846)));
}

// In the spectral mode "over_pi" divides the reflectance spectra too: the
// same colour with and without it, at every tabulated wavelength.
TEST(Conventions, OverPiDividesTheSpectra) {
    const Scene s = scene_from_json(R"({"color": "spectral", "materials": {"a": {"diffuse": [0.7, 0.4, 0.2], "over_pi": true},
        "b": {"diffuse": [0.7, 0.4, 0.2]}}, "objects": [{"shape": "sphere", "material": "a"}, {"shape": "sphere", "material": "b"}]})");
    ASSERT_TRUE(s.spectral);
    for (auto part : {&SpectralMaterial::diffuse, &SpectralMaterial::ambient}) {
        const Spectrum& a = s.spectral->materials[0].*part;
        const Spectrum& b = s.spectral->materials[1].*part;
        ASSERT_EQ(a.values.size(), b.values.size());
        ASSERT_FALSE(a.values.empty());
        for (std::size_t i = 0; i < a.values.size(); ++i) {
            EXPECT_EQ(a.wavelengths[i], b.wavelengths[i]);
            EXPECT_NEAR(a.values[i], b.values[i] / 3.14159265358979323846, 1e-15) << i;
        }
    }
}

TEST(Conventions, GlanzPresetIsTheDefault) {
    const Scene a = scene_from_json(scene_text("", "", "", ""));
    const Scene b = scene_from_json(scene_text(R"("conventions": "glanz", )", "", "", ""));
    for (const Scene* s : {&a, &b}) {
        EXPECT_EQ(s->conventions, "glanz");
        expect_material(s->materials[0], 0.8f, 0.8f, 0.f, 0.f, 32.f, Highlight::phong, "glanz");
        EXPECT_EQ(s->lights.size(), 4u);
        EXPECT_TRUE(s->meshes[0].two_sided);
        EXPECT_TRUE(s->meshes[0].terminator_offset);
        EXPECT_EQ(std::get<PointLight>(s->lights[0]).falloff.kind, Falloff::Kind::inverse_square);
        EXPECT_TRUE(casts_shadows(s->lights[0]));
        EXPECT_EQ(s->camera.viewer, Viewer::automatic);
    }
    EXPECT_NE(input_error_of([] { scene_from_json(R"({"conventions": "vulkan"})"); })
                  .find("conventions: must be one of glanz, opengl, gltf, got \"vulkan\""),
              std::string::npos);
}

}  // namespace
}  // namespace glanz::test
