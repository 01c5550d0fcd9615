// Area lights end to end: every Monte Carlo strategy against the exact
// integral, the ratio estimator with real shadow rays through an Accel, the
// point-light limit, validation, determinism and independence of the seeds.
//
// Statistical checks use fixed seeds and a bound of 4 standard errors: a
// correct estimator passes each one with probability 99.994% (normal
// approximation; the means are over ≥ 1000 independent seeds). The maps'
// pdfs are checked in spherical_sampling_test.cpp and not repeated here.
#include "lighting/area_estimators.h"

#include "lighting/lighting_model.h"
#include "lighting/polygon_integral.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

using namespace glanz;
using namespace glanz::test;
using glm::dvec3;

namespace {

constexpr double kPi = std::numbers::pi;

double channel(const Color& c, int k) { return k == 0 ? c.r : (k == 1 ? c.g : c.b); }

struct Stats {
    std::array<double, 3> sum{}, sum2{};
    int n = 0;
    void add(const Color& c) {
        for (int k = 0; k < 3; ++k) {
            sum[k] += channel(c, k);
            sum2[k] += channel(c, k) * channel(c, k);
        }
        ++n;
    }
    double mean(int k) const { return sum[k] / n; }
    double standard_error(int k) const {
        const double m = mean(k);
        return std::sqrt(std::max(0.0, sum2[k] / n - m * m) / (n - 1));
    }
};

AreaLightParams params(AreaSampling s, int samples, Color radiance = Color(2.f, 1.5f, 1.f)) {
    AreaLightParams p;
    p.emission = radiance;
    p.by_intensity = false;
    p.samples = samples;
    p.sampling = s;
    return p;
}

AreaLight with_sampling(AreaLight l, AreaSampling s, int samples) {
    l.sampling = s;
    l.samples = samples;
    return l;
}

Material diffuse_material() {
    Material m;
    m.diffuse = Color(0.7f, 0.5f, 0.3f);
    m.specular = Color(0.f);
    return m;
}

Material phong_material(float p) {
    Material m;
    m.diffuse = Color(0.f);
    m.specular = Color(0.4f, 0.6f, 0.8f);
    m.shininess = p;
    return m;
}

Material both_material(float p, Highlight h = Highlight::phong) {
    Material m;
    m.diffuse = Color(0.5f, 0.4f, 0.3f);
    m.specular = Color(0.5f, 0.6f, 0.7f);
    m.shininess = p;
    m.highlight = h;
    return m;
}

ShadePoint shade_point(const Material& m, vec3 n = {0, 0, 1}, vec3 e = glm::normalize(vec3(0.3f, -0.2f, 1.f))) {
    ShadePoint sp;
    sp.p = vec3(0.f);
    sp.p_error = vec3(0.f);
    sp.ng = n;
    sp.n = n;
    sp.e = e;
    sp.p_shadow = sp.p;
    sp.lifted = false;
    sp.material = &m;
    return sp;
}

// The emitters of the statistical tests, each facing the origin.
struct Config {
    std::string name;
    AreaLight light;
};

std::vector<Config> configs() {
    const AreaLightParams p = params(AreaSampling::analytic, 1);
    std::vector<Config> c;
    // A rectangle overhead (front = edge1 × edge2 = −z).
    c.push_back({"rectangle", make_quad_light({-0.5, 0.6, 1.2}, {1.2, 0, 0}, {0, -1.0, 0}, p)});
    // A rectangle standing on the horizon: part of it is below n·ω = 0.
    c.push_back({"rectangle below horizon",
                 make_quad_light({-0.6, 1.0, -0.5}, {1.2, 0, 0}, {0, 0, 1.5}, p)});
    // A sheared parallelogram: solid-angle sampling falls back to area.
    c.push_back({"parallelogram", make_quad_light({-0.4, -0.3, 0.9}, {0.3, 0.8, 0.1}, {0.9, 0.2, 0}, p)});
    c.push_back({"triangle", make_triangle_light({-0.8, -0.2, 0.7}, {0.1, 0.9, 1.1}, {0.6, -0.5, 0.5}, p)});
    c.push_back({"disk", make_disk_light({0.3, -0.2, 1.0}, {-0.3, 0.1, -1.0}, 0.6, p)});
    // Two triangles of different areas, not coplanar (a roof), both facing down.
    const std::vector<AreaTriangle> roof = {{{-1, -0.5, 1.0}, {0, 0.5, 1.4}, {0, -0.5, 1.4}},
                                            {{0, -0.5, 1.4}, {0, 0.5, 1.4}, {0.5, 0.5, 1.1}}};
    c.push_back({"mesh", make_mesh_light(roof, p)});
    return c;
}

Color exact_value(const AreaLight& light, const ShadePoint& sp) {
    return eval_area_light(with_sampling(light, AreaSampling::analytic, 1), sp, 0, nullptr).color;
}

// Mean over `seeds` independent seeds, against `want`, per channel.
void expect_mean_matches(const AreaLight& light, const ShadePoint& sp, const Accel* accel, const Color& want,
                         int seeds, const std::string& what) {
    Stats s;
    for (int i = 0; i < seeds; ++i) s.add(eval_area_light(light, sp, make_area_seed(i, 0, 7), accel).color);
    for (int k = 0; k < 3; ++k) {
        const double w = channel(want, k);
        EXPECT_NEAR(s.mean(k), w, 4 * s.standard_error(k) + 1e-6 * std::abs(w))
            << what << " channel " << k << " (standard error " << s.standard_error(k) << ")";
    }
}

constexpr std::array<AreaSampling, 4> mc_strategies = {AreaSampling::uniform, AreaSampling::stratified,
                                                      AreaSampling::solid_angle, AreaSampling::sobol};
const char* name_of(AreaSampling s) {
    switch (s) {
        case AreaSampling::uniform: return "uniform";
        case AreaSampling::stratified: return "stratified";
        case AreaSampling::solid_angle: return "solid_angle";
        case AreaSampling::sobol: return "sobol";
        case AreaSampling::analytic: return "analytic";
    }
    return "?";
}

// A scene that holds only occluders, for a real Accel.
Scene occluder_scene(const std::string& objects) {
    return scene_from_json(R"({"objects": [)" + objects + "]}");
}

}  // namespace

TEST(AreaLight, AnalyticDiskOnAxisMatchesClosedForms) {
    // A disk of radius r at height h, facing the point: ∫cos dω = π r²/(r² + h²)
    // and, with the lobe axis r = n (view along n), ∫cos^p dω = 2π(1 − cos^{p+1}α)/(p+1).
    const double r = 0.7, h = 1.3, cos_a = h / std::sqrt(h * h + r * r);
    const AreaLight disk = make_disk_light({0, 0, h}, {0, 0, -1}, r, params(AreaSampling::analytic, 1));
    const Material d = diffuse_material();
    const Color got_d = eval_area_light(disk, shade_point(d, {0, 0, 1}, {0, 0, 1}), 0, nullptr).color;
    const double lambert = kPi * r * r / (r * r + h * h);
    EXPECT_NEAR(got_d.r, 2.0 * 0.7 * lambert, 1e-6 * 2.0 * 0.7 * lambert);
    for (float p : {1.f, 20.f, 10.5f, 3000.f}) {
        const Material s = phong_material(p);
        const Color got = eval_area_light(disk, shade_point(s, {0, 0, 1}, {0, 0, 1}), 0, nullptr).color;
        const double want = 2.0 * 0.4 * 2 * kPi * (1 - std::pow(cos_a, p + 1)) / (p + 1);
        EXPECT_NEAR(got.r, want, 1e-6 * want) << "p = " << p;
    }
}

TEST(AreaLight, AnalyticRectangleIsLambertsFormula) {
    // A rectangle above its corner: ∫cos dω has a closed form (the form factor
    // of a rectangle parallel to the surface, without 1/π).
    const double a = 1.3, b = 0.7, h = 0.9;
    const AreaLight q = make_quad_light({0, 0, h}, {0, b, 0}, {a, 0, 0}, params(AreaSampling::analytic, 1));
    const Material m = diffuse_material();
    const Color got = eval_area_light(q, shade_point(m), 0, nullptr).color;
    const double x = a / h, y = b / h;
    const double want = 0.5 * (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
                               y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y)));
    EXPECT_NEAR(got.r, 2.0 * 0.7 * want, 1e-6 * want);
    // Seen from behind, a one-sided emitter gives nothing; a two-sided one the same.
    const ShadePoint below = [&] {
        ShadePoint sp = shade_point(m, {0, 0, 1});
        sp.p = sp.p_shadow = vec3(0.2f, 0.2f, 2.f * float(h));
        sp.n = sp.ng = vec3(0, 0, -1);
        return sp;
    }();
    EXPECT_EQ(eval_area_light(q, below, 0, nullptr).color, Color(0.f));
    AreaLight two = q;
    two.two_sided = true;
    ShadePoint mirrored = shade_point(m);
    mirrored.p = mirrored.p_shadow = vec3(0, 0, 2.f * float(h));
    mirrored.n = mirrored.ng = vec3(0, 0, -1);
    EXPECT_NEAR(eval_area_light(two, mirrored, 0, nullptr).color.r, got.r, 1e-6 * got.r);
}

TEST(AreaLight, MonteCarloMeansMatchTheExactIntegral) {
    const Material diffuse = diffuse_material(), phong = phong_material(20.f), both = both_material(7.5f);
    for (const Config& c : configs())
        for (const Material* m : {&diffuse, &phong, &both}) {
            const ShadePoint sp = shade_point(*m);
            const Color want = exact_value(c.light, sp);
            ASSERT_GT(max_channel(want), 0.f) << c.name;
            for (AreaSampling s : mc_strategies)
                expect_mean_matches(with_sampling(c.light, s, 8), sp, nullptr, want, 1500,
                                    c.name + " / " + name_of(s) + " / p " + std::to_string(m->shininess));
        }
}

TEST(AreaLight, BlinnPhongAnalyticSamplesTheHighlight) {
    // No closed form: the diffuse term is exact, the highlight an unbiased
    // estimate, checked against the mean of many uniform-sampling estimates.
    const Material m = both_material(30.f, Highlight::blinn);
    const ShadePoint sp = shade_point(m);
    const AreaLight light = configs()[0].light;
    Stats ref;
    for (int i = 0; i < 4000; ++i)
        ref.add(eval_area_light(with_sampling(light, AreaSampling::solid_angle, 16), sp, make_area_seed(i, 1, 0),
                                nullptr)
                    .color);
    Stats got;
    for (int i = 0; i < 1000; ++i)
        got.add(eval_area_light(with_sampling(light, AreaSampling::analytic, 16), sp, make_area_seed(i, 2, 0),
                                nullptr)
                    .color);
    for (int k = 0; k < 3; ++k) {
        const double se = std::hypot(ref.standard_error(k), got.standard_error(k));
        EXPECT_NEAR(got.mean(k), ref.mean(k), 4 * se) << "channel " << k;
        EXPECT_GT(got.standard_error(k), 0.0);  // it is an estimate, not a closed form
    }
}

TEST(AreaLight, ShadowedEstimatorsWithARealAccel) {
    // An occluder at z = 1 over x < 0 hides exactly the half x < 0 of a light
    // at z = 2 from the origin: the shadowed integral is the exact integral
    // of the visible half.
    const Scene scene = occluder_scene(R"({"shape": "quad", "corner": [-10, -10, 1], "edge1": [10, 0, 0], "edge2": [0, 20, 0]})");
    const Accel accel(scene);
    const AreaLight light = make_quad_light({-1, -1, 2}, {0, 2, 0}, {2, 0, 0}, params(AreaSampling::analytic, 1));
    const AreaLight visible = make_quad_light({0, -1, 2}, {0, 2, 0}, {1, 0, 0}, params(AreaSampling::analytic, 1));
    const Material m = both_material(12.f);
    const ShadePoint sp = shade_point(m, {0, 0, 1}, glm::normalize(vec3(-0.4f, 0.1f, 1.f)));
    const Color want = exact_value(visible, sp);
    const Color unshadowed = exact_value(light, sp);
    ASSERT_LT(max_channel(want), 0.8f * max_channel(unshadowed));
    for (AreaSampling s : mc_strategies)
        expect_mean_matches(with_sampling(light, s, 8), sp, &accel, want, 1000, std::string("shadowed ") + name_of(s));

    // The ratio estimator is consistent: its error shrinks with N.
    double error[2];
    const int ns[2] = {4, 256};
    for (int j = 0; j < 2; ++j) {
        Stats r;
        for (int i = 0; i < 400; ++i)
            r.add(eval_area_light(with_sampling(light, AreaSampling::analytic, ns[j]), sp, make_area_seed(i, 3, 0),
                                  &accel)
                      .color);
        error[j] = std::abs(r.mean(1) - want.g) + 4 * r.standard_error(1);
    }
    EXPECT_LT(error[1], 0.01 * want.g);
    EXPECT_LT(error[1], 0.25 * error[0]);
}

TEST(AreaLight, SamplesBehindTheGeometricNormalAreBlocked) {
    // A shading normal tilted away from ng: with shadows on (an empty Accel),
    // directions below ng's horizon are blocked by the surface itself, so the
    // diffuse integral is Arvo's moment ∫max(0, n·ω) over ng·ω ≥ 0.
    const Scene scene = occluder_scene(R"({"shape": "quad", "corner": [20, 20, -5], "edge1": [1, 0, 0], "edge2": [0, 1, 0]})");
    const Accel accel(scene);
    const Material m = diffuse_material();
    ShadePoint sp = shade_point(m, glm::normalize(vec3(0.f, 0.6f, 1.f)));
    sp.ng = vec3(0, 0, 1);
    const AreaLight light = configs()[1].light;  // stands on the horizon z = 0
    const dvec3 c = light.corner;
    const std::array<dvec3, 4> v = {c, c + light.edge1, c + light.edge1 + light.edge2, c + light.edge2};
    const double clipped = eval_polygon_moment(v, dvec3(sp.n), 1, dvec3(sp.ng));
    const Color want = light.radiance * m.diffuse * float(clipped);
    ASSERT_LT(max_channel(want), 0.95f * max_channel(exact_value(light, sp)));
    for (AreaSampling s : mc_strategies)
        expect_mean_matches(with_sampling(light, s, 8), sp, &accel, want, 1000, std::string("ng ") + name_of(s));
    // A lifted shadow origin (terminator offset) lets the ray decide: nothing
    // blocks it here, so the whole integral over n·ω > 0 comes back.
    sp.lifted = true;
    for (AreaSampling s : mc_strategies)
        expect_mean_matches(with_sampling(light, s, 8), sp, &accel, exact_value(light, sp), 1000,
                            std::string("lifted ") + name_of(s));
}

TEST(AreaLight, RatioEstimatorIsExactWhenFullyLitOrFullyShadowed) {
    const Material m = both_material(12.f);
    const ShadePoint sp = shade_point(m);
    for (const Config& c : configs()) {
        const AreaLight light = with_sampling(c.light, AreaSampling::analytic, 16);
        const AreaResult free = eval_area_light(light, sp, 42, nullptr);
        EXPECT_EQ(free.shadow_rays, 0u);
        {
            // Something in the scene, nowhere near the light's directions.
            const Scene scene = occluder_scene(R"({"shape": "quad", "corner": [20, 20, -5], "edge1": [1, 0, 0], "edge2": [0, 1, 0]})");
            const Accel accel(scene);
            const AreaResult lit = eval_area_light(light, sp, 42, &accel);
            EXPECT_EQ(lit.color, free.color) << c.name;
            EXPECT_GT(lit.shadow_rays, 0u);
            EXPECT_LE(lit.shadow_rays, 16u);
        }
        {
            // A large occluder between the point and every light.
            const Scene scene = occluder_scene(R"({"shape": "quad", "corner": [-50, -50, 0.05], "edge1": [100, 0, 0], "edge2": [0, 100, 0]},
                                                  {"shape": "quad", "corner": [-50, 0.05, -50], "edge1": [100, 0, 0], "edge2": [0, 0, 100]})");
            const Accel accel(scene);
            const AreaResult dark = eval_area_light(light, sp, 42, &accel);
            EXPECT_EQ(dark.color, Color(0.f)) << c.name;
            EXPECT_GT(dark.shadow_rays, 0u);
        }
    }
}

TEST(AreaLight, TinyFarQuadIsThePointLight) {
    // A quad of side s at distance D, facing the point, with intensity I,
    // against the point light of intensity I at its centre (inverse square).
    const Color intensity(3.f, 2.f, 1.f);
    const dvec3 dir = glm::normalize(dvec3(0.3, -0.4, 1.0));
    const double D = 10.0;
    const dvec3 centre = D * dir;
    const dvec3 a = glm::normalize(glm::cross(dir, dvec3(1, 0, 0)));
    const dvec3 b = glm::cross(a, dir);  // a × b = −dir: the front faces the point
    const Material m = both_material(8.f);
    const ShadePoint sp = shade_point(m, glm::normalize(vec3(0.1f, 0.2f, 1.f)));
    const Color point = eval_light_term(m, sp.n, vec3(dir), sp.e, intensity * float(1.0 / (D * D)));
    for (double side : {1e-3, 1e-4}) {
        AreaLightParams p;
        p.emission = intensity;
        p.by_intensity = true;
        p.samples = 16;
        const AreaLight quad = make_quad_light(centre - 0.5 * side * (a + b), side * a, side * b, p);
        for (AreaSampling s : {AreaSampling::analytic, AreaSampling::uniform, AreaSampling::stratified,
                               AreaSampling::solid_angle, AreaSampling::sobol}) {
            const Color got = eval_area_light(with_sampling(quad, s, 16), sp, 5, nullptr).color;
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(channel(got, k), channel(point, k), 1e-4 * channel(point, k))
                    << "side " << side << " " << name_of(s) << " channel " << k;
        }
    }
}

TEST(AreaLight, ZeroAreaEmittersAreRejected) {
    const AreaLightParams p = params(AreaSampling::solid_angle, 16);
    auto msg = [](auto f) { return input_error_of(f); };
    EXPECT_NE(msg([&] { make_quad_light({0, 0, 1}, {1, 0, 0}, {2, 0, 0}, p); }).find("no area"), std::string::npos);
    EXPECT_NE(msg([&] { make_quad_light({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, p); }).find("no area"), std::string::npos);
    EXPECT_NE(msg([&] { make_triangle_light({0, 0, 1}, {1, 1, 1}, {2, 2, 1}, p); }).find("no area"),
              std::string::npos);
    EXPECT_NE(msg([&] { make_disk_light({0, 0, 1}, {0, 0, -1}, 0.0, p); }).find("radius"), std::string::npos);
    EXPECT_NE(msg([&] { make_disk_light({0, 0, 1}, {0, 0, 0}, 1.0, p); }).find("normal"), std::string::npos);
    const std::vector<AreaTriangle> flat = {{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}};
    EXPECT_NE(msg([&] { make_mesh_light(flat, p); }).find("no area"), std::string::npos);
    AreaLightParams bad = p;
    bad.samples = 0;
    EXPECT_NE(msg([&] { make_quad_light({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, bad); }).find("samples"), std::string::npos);
    bad = p;
    bad.emission = Color(-1.f);
    EXPECT_NE(msg([&] { make_quad_light({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, bad); }).find("radiance"),
              std::string::npos);
    // A mesh keeps its triangles with area and drops the others.
    const std::vector<AreaTriangle> mixed = {{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}}};
    const AreaLight mesh = make_mesh_light(mixed, p);
    EXPECT_EQ(mesh.triangles.size(), 1u);
    EXPECT_DOUBLE_EQ(mesh.area, 1.0);
    // Intensity becomes radiance I / A.
    AreaLightParams by_i = p;
    by_i.by_intensity = true;
    by_i.emission = Color(6.f);
    EXPECT_EQ(make_quad_light({0, 0, 1}, {2, 0, 0}, {0, 1.5, 0}, by_i).radiance, Color(2.f));
}

TEST(AreaLight, EmitterGeometry) {
    const AreaLightParams p = params(AreaSampling::solid_angle, 16);
    const AreaLight disk = make_disk_light({1, 2, 3}, {0.2, -1, 0.3}, 0.5, p);
    const std::vector<AreaTriangle> fan = make_emitter_triangles(disk, 32);
    ASSERT_EQ(fan.size(), 32u);
    double area = 0;
    for (const AreaTriangle& t : fan) {
        const dvec3 n = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
        area += 0.5 * glm::length(n);
        EXPECT_GT(glm::dot(n, disk.normal), 0.0);  // counter-clockwise seen from the front
    }
    EXPECT_NEAR(area, disk.area, 1e-12);
    const AreaLight quad = make_quad_light({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, p);
    for (const AreaTriangle& t : make_emitter_triangles(quad)) EXPECT_GT(glm::cross(t.v1 - t.v0, t.v2 - t.v0).z, 0.0);
    EXPECT_FALSE(needs_emitter_in_accel(quad));
    EXPECT_FALSE(needs_emitter_in_accel(disk));
    EXPECT_TRUE(needs_emitter_in_accel(configs()[5].light));  // the roof
}

TEST(AreaLight, EmitterInTheAccelDoesNotShadowItself) {
    // The emitter's own triangles in the Accel (as a visible light would put
    // them): unshadowed and shadowed estimates agree bit for bit.
    const Material m = both_material(12.f);
    const ShadePoint sp = shade_point(m);
    for (const Config& c : {configs()[0], configs()[1], configs()[3], configs()[4]}) {
        Scene scene;
        Mesh mesh;
        for (const AreaTriangle& t : make_emitter_triangles(c.light)) {
            const unsigned base = unsigned(mesh.positions.size());
            for (const dvec3& v : {t.v0, t.v1, t.v2}) {
                mesh.positions.push_back(vec3(v));
                mesh.normals.push_back(vec3(0, 0, 1));
            }
            mesh.triangles.push_back(uvec3(base, base + 1, base + 2));
        }
        scene.meshes.push_back(mesh);
        scene.materials.push_back(Material{});
        const Accel accel(scene);
        for (AreaSampling s : {AreaSampling::uniform, AreaSampling::solid_angle, AreaSampling::sobol}) {
            const AreaLight light = with_sampling(c.light, s, 64);
            for (std::uint32_t seed = 0; seed < 20; ++seed) {
                const AreaResult with = eval_area_light(light, sp, seed, &accel);
                const AreaResult without = eval_area_light(light, sp, seed, nullptr);
                EXPECT_EQ(with.color, without.color) << c.name << " " << name_of(s) << " seed " << seed;
            }
        }
    }
}

TEST(AreaLight, DeterministicAndIndependentOfThePacketWidth) {
    const Scene scene = occluder_scene(R"({"shape": "quad", "corner": [-10, -10, 0.8], "edge1": [10, 0, 0], "edge2": [0, 20, 0]})");
    const Accel accel(scene);
    const Material m = both_material(9.f);
    const ShadePoint sp = shade_point(m);
    for (const Config& c : configs())
        for (AreaSampling s : {AreaSampling::uniform, AreaSampling::stratified, AreaSampling::solid_angle,
                               AreaSampling::sobol, AreaSampling::analytic}) {
            const AreaLight light = with_sampling(c.light, s, 13);
            const AreaResult a = eval_area_light(light, sp, 1234, &accel);
            const AreaResult b = eval_area_light(light, sp, 1234, &accel);
            AreaEvalOptions single;
            single.lanes = 1;
            const AreaResult one = eval_area_light(light, sp, 1234, &accel, single);
            EXPECT_EQ(std::memcmp(&a.color, &b.color, sizeof(Color)), 0);
            EXPECT_EQ(std::memcmp(&a.color, &one.color, sizeof(Color)), 0) << c.name << " " << name_of(s);
            EXPECT_EQ(a.shadow_rays, one.shadow_rays);
            if (s == AreaSampling::stratified) {
                EXPECT_LE(a.shadow_rays, 16u);  // 13 rounds up to 4×4
            }
            if (s != AreaSampling::analytic) {
                EXPECT_NE(a.color, eval_area_light(light, sp, 1235, &accel).color) << c.name << " " << name_of(s);
            }
        }
    EXPECT_NE(make_area_seed(1, 0, 0), make_area_seed(0, 1, 0));
    EXPECT_NE(make_area_seed(1, 0, 0), make_area_seed(0, 0, 1));
}

TEST(AreaLight, NeighbouringSeedsAreUncorrelated) {
    // Per-pixel estimates X(pixel) over a 64×64 image: the sample correlation
    // of X with its right neighbour, its lower neighbour, the next pixel
    // sample and the next light is ~N(0, 1/n) for independent estimates.
    const Material m = both_material(15.f);
    const ShadePoint sp = shade_point(m);
    const AreaLight base = configs()[1].light;  // partly below the horizon
    constexpr int w = 64, n = w * w;
    for (AreaSampling s : mc_strategies) {
        const AreaLight light = with_sampling(base, s, 4);
        auto x = [&](int pixel, int sample, int l) {
            return double(eval_area_light(light, sp, make_area_seed(pixel, sample, l), nullptr).color.g);
        };
        std::vector<double> v(n + w + 1), next_sample(n), next_light(n);
        for (int i = 0; i < n + w + 1; ++i) v[i] = x(i, 0, 0);
        for (int i = 0; i < n; ++i) {
            next_sample[i] = x(i, 1, 0);
            next_light[i] = x(i, 0, 1);
        }
        auto correlation = [&](auto&& other) {
            double ma = 0, mb = 0;
            for (int i = 0; i < n; ++i) {
                ma += v[i];
                mb += other(i);
            }
            ma /= n;
            mb /= n;
            double sab = 0, saa = 0, sbb = 0;
            for (int i = 0; i < n; ++i) {
                const double a = v[i] - ma, b = other(i) - mb;
                sab += a * b;
                saa += a * a;
                sbb += b * b;
            }
            return sab / std::sqrt(saa * sbb);
        };
        const double bound = 4 / std::sqrt(double(n));
        EXPECT_LT(std::abs(correlation([&](int i) { return v[i + 1]; })), bound) << name_of(s) << " right";
        EXPECT_LT(std::abs(correlation([&](int i) { return v[i + w]; })), bound) << name_of(s) << " below";
        EXPECT_LT(std::abs(correlation([&](int i) { return next_sample[i]; })), bound) << name_of(s) << " sample";
        EXPECT_LT(std::abs(correlation([&](int i) { return next_light[i]; })), bound) << name_of(s) << " light";
    }
}
