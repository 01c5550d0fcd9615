// The goniometric light in the renderer: an IES table as a light source.
#include "lighting/light_sample.h"
#include "test_util.h"

#include <glm/gtc/matrix_transform.hpp>

namespace glanz::test {
namespace {

// LM-63-2002, type C, one horizontal plane, vertical 0..180: I(γ) per entry.
std::string single_plane_ies(const std::vector<double>& gammas, const std::vector<double>& cd) {
    std::ostringstream s;
    s << "IESNA:LM-63-2002\n[TEST] written by the test\nTILT=NONE\n"
      << "1 -1 1 " << gammas.size() << " 1 1 2 0 0 0\n1 1 100\n";
    for (double g : gammas) s << g << " ";
    s << "\n0\n";
    for (double c : cd) s << c << " ";
    s << "\n";
    return s.str();
}

std::string plane_scene(const std::string& light) {
    return R"({
      "camera": {"type": "orthographic", "eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "height": 4},
      "image": {"width": 48, "height": 48},
      "objects": [{"shape": "quad", "corner": [-3, 0, 3], "edge1": [6, 0, 0], "edge2": [0, 0, -6]}],
      "lights": [)" + light + "]}";
}

TEST(Goniometric, ConstantTableEqualsPointLightBitForBit) {
    TempDir dir;
    write_text(dir / "flat.ies", single_plane_ies({0, 45, 90, 135, 180}, {50, 50, 50, 50, 50}));
    const Scene gonio = scene_from_json(
        plane_scene(R"({"type": "goniometric", "position": [0.3, 1.5, -0.2], "ies": "flat.ies"})"), {}, dir.path());
    const Scene point = scene_from_json(
        plane_scene(R"({"type": "point", "position": [0.3, 1.5, -0.2], "intensity": 50})"), {}, dir.path());
    const Film a = render_scene(gonio), b = render_scene(point);
    ASSERT_EQ(a.color.size(), b.color.size());
    int lit = 0;
    for (std::size_t k = 0; k < a.color.size(); ++k) {
        EXPECT_EQ(a.color[k], b.color[k]) << "pixel " << k;
        lit += a.color[k].r > 0.f;
    }
    EXPECT_GT(lit, int(a.color.size()) / 2);  // the comparison saw lit pixels
}

TEST(Goniometric, ScaleMultipliesTheCandela) {
    TempDir dir;
    write_text(dir / "flat.ies", single_plane_ies({0, 90, 180}, {10, 10, 10}));
    const Scene s = scene_from_json(
        plane_scene(R"({"type": "goniometric", "position": [0, 2, 0], "ies": "flat.ies", "scale": [1, 0.5, 2]})"), {},
        dir.path());
    LightSample ls;
    ASSERT_TRUE(sample_light(s.lights[0], to_scene(s, vec3(0, 0, 0)), ls));
    // 10 cd · scale / d², d = 2.
    EXPECT_FLOAT_EQ(ls.intensity.r, 2.5f);
    EXPECT_FLOAT_EQ(ls.intensity.g, 1.25f);
    EXPECT_FLOAT_EQ(ls.intensity.b, 5.0f);
}

TEST(Goniometric, FollowsTheTableAlongGamma) {
    TempDir dir;
    // I(γ) = 100·cos γ on 0..90, zero below the horizon of the lamp.
    std::vector<double> g, cd;
    for (int i = 0; i <= 18; ++i) {
        g.push_back(5.0 * i);
        cd.push_back(100.0 * std::cos(5.0 * i * M_PI / 180));
    }
    write_text(dir / "cos.ies", single_plane_ies(g, cd));
    const Scene s = scene_from_json(
        plane_scene(R"({"type": "goniometric", "position": [0, 1, 0], "direction": [0, -1, 0], "ies": "cos.ies", "falloff": "none"})"),
        {}, dir.path());
    LightSample ls;
    // Straight below: γ = 0.
    ASSERT_TRUE(sample_light(s.lights[0], to_scene(s, vec3(0, 0, 0)), ls));
    EXPECT_NEAR(ls.intensity.r, 100.f, 1e-4f);
    // At 45° (a table angle): exactly the entry.
    ASSERT_TRUE(sample_light(s.lights[0], to_scene(s, vec3(1, 0, 0)), ls));
    EXPECT_NEAR(ls.intensity.r, float(100 * std::cos(M_PI / 4)), 1e-3f);
    // Above the lamp (γ > 90°, outside the table): nothing.
    EXPECT_FALSE(sample_light(s.lights[0], to_scene(s, vec3(0, 2, 0)), ls));
}

TEST(Goniometric, RotatingTheLampRotatesThePattern) {
    TempDir dir;
    // A full table with a bright C = 0 lobe: the pattern has a direction.
    std::ostringstream ies;
    ies << "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 5 1 2 0 0 0\n1 1 100\n0 45 90\n0 90 180 270 360\n"
        << "10 80 20\n10 30 20\n10 15 20\n10 30 20\n10 80 20\n";
    write_text(dir / "lobe.ies", ies.str());
    auto lamp = [&](const std::string& nadir, const std::string& c0) {
        return scene_from_json(plane_scene(R"({"type": "goniometric", "position": [0, 0, 0], "direction": )" + nadir +
                                           R"(, "c0": )" + c0 + R"(, "ies": "lobe.ies"})"),
                               {}, dir.path());
    };
    const Scene a = lamp("[0, -1, 0]", "[1, 0, 0]");
    // The same lamp turned by an arbitrary rotation R.
    const mat4 R = glm::rotate(glm::rotate(mat4(1.f), 0.7f, vec3(1, 2, 3)), 1.9f, vec3(-2, 0.5, 1));
    auto rot = [&](const vec3& v) { return vec3(R * glm::vec4(v, 0.f)); };
    auto js = [](const vec3& v) {
        std::ostringstream o;
        o.precision(9);
        o << "[" << v.x << ", " << v.y << ", " << v.z << "]";
        return o.str();
    };
    const Scene b = lamp(js(rot({0, -1, 0})), js(rot({1, 0, 0})));
    int checked = 0;
    for (int i = 0; i < 200; ++i) {
        const vec3 p(std::sin(i * 1.7f) * 2, -std::abs(std::cos(i * 0.9f)) * 2 - 0.1f, std::sin(i * 0.37f) * 2);
        LightSample la, lb;
        const bool ha = sample_light(a.lights[0], to_scene(a, p), la), hb = sample_light(b.lights[0], to_scene(b, rot(p)), lb);
        ASSERT_EQ(ha, hb) << i;
        if (!ha) continue;
        EXPECT_NEAR(la.intensity.r, lb.intensity.r, 1e-3f * la.intensity.r + 1e-4f) << i;
        ++checked;
    }
    EXPECT_GT(checked, 150);
}

TEST(Goniometric, BadLampsNameTheirPlace) {
    TempDir dir;
    write_text(dir / "flat.ies", single_plane_ies({0, 90}, {1, 1}));
    auto err = [&](const std::string& light) {
        return input_error_of([&] { scene_from_json(plane_scene(light), {}, dir.path()); });
    };
    EXPECT_NE(err(R"({"type": "goniometric", "position": [0, 1, 0], "direction": [0, -1, 0], "c0": [0, 2, 0], "ies": "flat.ies"})")
                  .find("lights[0].c0"),
              std::string::npos);
    const std::string missing = err(R"({"type": "goniometric", "position": [0, 1, 0], "ies": "nope.ies"})");
    EXPECT_NE(missing.find("lights[0].ies"), std::string::npos) << missing;
    EXPECT_NE(missing.find("nope.ies"), std::string::npos) << missing;
    write_text(dir / "bad.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 100\n0 90\n0\n5 -1\n");
    const std::string negative = err(R"({"type": "goniometric", "position": [0, 1, 0], "ies": "bad.ies"})");
    EXPECT_NE(negative.find("bad.ies:7"), std::string::npos) << negative;
}

}  // namespace
}  // namespace glanz::test

namespace glanz::test {
namespace {

TEST(IesCommand, SummaryPlotAndBadFiles) {
    TempDir dir;
    const fs::path plot = dir / "plot.png";
    const CliResult ok = run_glanz("ies " + quoted(fs::path(GLANZ_SOURCE_DIR) / "scenes/ies/batwing_wide.ies") + " -o " +
                                   quoted(plot));
    EXPECT_EQ(ok.exit_code, 0) << ok.err;
    EXPECT_NE(ok.out.find("quadrant"), std::string::npos) << ok.out;
    EXPECT_NE(ok.out.find("lm"), std::string::npos) << ok.out;
    EXPECT_GT(fs::file_size(plot), 1000u);
    // A malformed file: exit 2, the file and line named.
    write_text(dir / "bad.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 100\n0 x\n0\n5 5\n");
    const CliResult bad = run_glanz("ies " + quoted(dir / "bad.ies"));
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("bad.ies:5"), std::string::npos) << bad.err;
    // Without -o the plot lands in the current directory as NAME_polar.png.
    {
        const fs::path cwd = fs::current_path();
        fs::current_path(dir.path());
        const CliResult def = run_glanz("ies " + quoted(fs::path(GLANZ_SOURCE_DIR) / "scenes/ies/narrow_downlight.ies"));
        fs::current_path(cwd);
        EXPECT_EQ(def.exit_code, 0) << def.err;
        EXPECT_TRUE(fs::exists(dir / "narrow_downlight_polar.png"));
    }
    // The plot is a PNG; another extension is a usage error.
    EXPECT_EQ(run_glanz("ies " + quoted(dir / "bad.ies") + " -o " + quoted(dir / "p.exr")).exit_code, 2);
}

}  // namespace
}  // namespace glanz::test
