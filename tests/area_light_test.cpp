// Area lights end to end: every Monte Carlo strategy against the exact
// integral, the ratio estimator with real shadow rays through an Accel, the
// point-light limit, validation, determinism and independence of the seeds.
//
// Statistical checks use fixed seeds and a bound of 4 standard errors, two-
// sided: a correct estimator fails each one with probability about 6e-5
// (normal approximation; the means are over ≥ 1000 independent seeds), and
// as the seeds are fixed the outcome is deterministic anyway. The standard
// errors are held below 0.2% of the value, so a 1% bias fails. The maps'
// pdfs are checked in spherical_sampling_test.cpp and not repeated here.
#include "lighting/area_estimators.h"

#include "lighting/lighting_model.h"
#include "lighting/polygon_integral.h"
#include "lighting/shade_lanes.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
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

// Each mean below is over enough independent seeds that its standard error
// is below 0.2% of its value (checked): the 4σ bound is then under 0.8%, so a
// bias of 1% exceeds it by more than one standard error and fails. A pilot of
// 1000 seeds measures the spread, and the run is extended to the count that
// is expected to bring the standard error to 0.15% (6.7σ for a 1% bias),
// capped at 400000 seeds.
constexpr double max_relative_error = 0.002, aimed_relative_error = 0.0015;
constexpr int pilot_seeds = 1000, max_seeds = 400000;

// Mean over independent seeds (make_area_seed(i, 0, 7), i = 0, 1, …)
// against `want`, per channel, allowing `slack` for the reference's own
// error. A channel with want 0 must be 0 at every seed.
Stats expect_mean_matches(const AreaLight& light, const ShadePoint& sp, const Accel* accel, const Color& want,
                          const std::string& what, const Color& slack = Color(0.f)) {
    Stats s;
    auto run = [&](int seeds) {
        while (s.n < seeds) s.add(eval_area_light(light, sp, make_area_seed(s.n, 0, 7), accel).color);
    };
    run(pilot_seeds);
    double needed = 0;
    for (int k = 0; k < 3; ++k)
        if (channel(want, k) != 0)
            needed = std::max(needed, s.n * std::pow(s.standard_error(k) / (aimed_relative_error * channel(want, k)), 2));
    run(int(std::min<double>(max_seeds, needed)));
    for (int k = 0; k < 3; ++k) {
        const double w = channel(want, k);
        EXPECT_LE(s.standard_error(k), max_relative_error * std::abs(w))
            << what << " channel " << k << ": too noisy after " << s.n << " seeds";
        EXPECT_NEAR(s.mean(k), w, 4 * s.standard_error(k) + 1e-6 * std::abs(w) + channel(slack, k))
            << what << " channel " << k << " (standard error " << s.standard_error(k) << ", " << s.n << " seeds)";
    }
    return s;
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
// With the eye at the world origin, so that the scene's coordinates are the
// file's: the shading points and lights below are given in them.
Scene occluder_scene(const std::string& objects) {
    return scene_from_json(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, -1]}, "objects": [)" + objects + "]}");
}

// --- An independent reference: the model of area_light.h integrated over a
// quad emitter's area by Gauss-Legendre quadrature, in double, with its own
// statement of the lobes and its own visibility test.

// The two integrals of the model, per unit radiance: ∫max(0, n·ω)·V dω and
// ∫spec(ω)·V dω (spec counted where n·ω > 0).
struct Terms {
    double diffuse = 0, spec = 0;
};

Color combine(const Material& m, const Color& radiance, const Terms& t) {
    Color c(0.f);
    for (int k = 0; k < 3; ++k) {
        const double v = channel(radiance, k) * (channel(m.diffuse, k) * t.diffuse + channel(m.specular, k) * t.spec);
        (k == 0 ? c.r : k == 1 ? c.g : c.b) = float(v);
    }
    return c;
}

// The shading point as the quadrature sees it.
struct Receiver {
    dvec3 p, n, e;
    double exponent;
    Highlight highlight;
};

Receiver receiver(const ShadePoint& sp) {
    return {dvec3(sp.p), glm::normalize(dvec3(sp.n)), glm::normalize(dvec3(sp.e)), double(sp.material->shininess),
            sp.material->highlight};
}

double spec_lobe(const Receiver& r, const dvec3& w) {
    if (r.highlight == Highlight::phong) {
        const dvec3 mirror = 2.0 * glm::dot(r.n, r.e) * r.n - r.e;
        return std::pow(std::max(0.0, glm::dot(w, mirror)), r.exponent);
    }
    const dvec3 h = glm::normalize(w + r.e);
    return std::pow(std::max(0.0, glm::dot(r.n, h)), r.exponent);
}

// Does the segment a → b pass through the box [lo, hi]? (slabs)
bool segment_hits_box(const dvec3& a, const dvec3& b, const dvec3& lo, const dvec3& hi) {
    double t0 = 0, t1 = 1;
    for (int k = 0; k < 3; ++k) {
        const double d = b[k] - a[k];
        if (d == 0) {
            if (a[k] < lo[k] || a[k] > hi[k]) return false;
            continue;
        }
        double ta = (lo[k] - a[k]) / d, tb = (hi[k] - a[k]) / d;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return false;
    }
    return true;
}

// ∫ over the quad light (corner + s·edge1 + t·edge2) of the two terms times
// V·cos θ_light/d² dA. The parameter square is cut into cells × cells, each
// integrated by a 4 × 4 Gauss-Legendre rule. A cell whose probes (its 16
// nodes and 4 corners) disagree on visibility is split in four, down to
// `depth` levels; there it is kept with per-node visibility, and its whole
// unshadowed integral is added to *unresolved, a bound on the error that
// the cut cells can make. `visible` null: no occluder.
struct QuadRule {
    int cells = 32, depth = 0;
};

Terms integrate_quad_light(const AreaLight& light, const Receiver& r, const std::function<bool(const dvec3&)>& visible,
                           QuadRule rule, Terms* unresolved = nullptr) {
    static constexpr std::array<double, 4> x = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                                0.8611363115940526};
    static constexpr std::array<double, 4> wt = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                                 0.3478548451374538};
    const QuadEmitter& q = std::get<QuadEmitter>(light.shape);
    const dvec3 cross = glm::cross(q.edge1, q.edge2);
    const double area = glm::length(cross);
    const dvec3 front = cross / area;
    auto at = [&](double s, double t) { return q.corner + s * q.edge1 + t * q.edge2; };
    Terms sum;
    std::function<void(double, double, double, int)> cell = [&](double s0, double t0, double h, int level) {
        Terms part, full;
        int lit = 0, probes = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                const dvec3 q = at(s0 + 0.5 * h * (1 + x[i]), t0 + 0.5 * h * (1 + x[j]));
                const dvec3 v = q - r.p;
                const double d2 = glm::dot(v, v);
                const dvec3 w = v / std::sqrt(d2);
                const double cos_light = -glm::dot(front, w), cos_n = glm::dot(r.n, w);
                const bool seen = !visible || visible(q);
                lit += seen;
                ++probes;
                if (!(cos_light > 0) || !(cos_n > 0)) continue;
                const double jac = 0.25 * h * h * wt[i] * wt[j] * area * cos_light / d2;
                full.diffuse += jac * cos_n;
                full.spec += jac * spec_lobe(r, w);
                if (seen) {
                    part.diffuse += jac * cos_n;
                    part.spec += jac * spec_lobe(r, w);
                }
            }
        if (visible)
            for (double cs : {s0, s0 + h})
                for (double ct : {t0, t0 + h}) {
                    lit += visible(at(cs, ct));
                    ++probes;
                }
        const bool mixed = lit != 0 && lit != probes;
        if (mixed && level < rule.depth) {
            const double k = 0.5 * h;
            for (double cs : {s0, s0 + k})
                for (double ct : {t0, t0 + k}) cell(cs, ct, k, level + 1);
            return;
        }
        if (mixed && unresolved) {
            unresolved->diffuse += full.diffuse;
            unresolved->spec += full.spec;
        }
        sum.diffuse += part.diffuse;
        sum.spec += part.spec;
    };
    const double h = 1.0 / rule.cells;
    for (int i = 0; i < rule.cells; ++i)
        for (int j = 0; j < rule.cells; ++j) cell(i * h, j * h, h, 0);
    return sum;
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

// Shininess 0 is the lighting model's 1 wherever n·ω > 0 (eval_lobe), also
// where the reflection r faces away from the light: the highlight of a
// rectangle above its corner is rs·L times its solid angle,
// atan(ab / (h √(a² + b² + h²))), seen from a grazing eye whose r points
// away from it.
TEST(AreaLight, AnalyticShininessZeroIsTheSolidAngle) {
    const double a = 1.3, b = 0.7, h = 0.9;
    const AreaLight q = make_quad_light({0, 0, h}, {0, b, 0}, {a, 0, 0}, params(AreaSampling::analytic, 1));
    const Material m = phong_material(0.f);
    const double omega = std::atan(a * b / (h * std::sqrt(a * a + b * b + h * h)));
    for (const vec3 e : {glm::normalize(vec3(1.f, 1.f, 0.05f)), glm::normalize(vec3(0.3f, -0.2f, 1.f))}) {
        const Color got = eval_area_light(q, shade_point(m, {0, 0, 1}, e), 0, nullptr).color;
        EXPECT_NEAR(got.r, 0.4 * 2.0 * omega, 1e-6 * omega) << e.x;
        EXPECT_NEAR(got.b, 0.8 * 1.0 * omega, 1e-6 * omega) << e.x;
    }
}

TEST(AreaLight, MonteCarloMeansMatchTheExactIntegral) {
    const Material diffuse = diffuse_material(), phong = phong_material(20.f), both = both_material(7.5f);
    for (const Config& c : configs())
        for (const Material* m : {&diffuse, &phong, &both}) {
            const ShadePoint sp = shade_point(*m);
            const Color want = exact_value(c.light, sp);
            ASSERT_GT(max_channel(want), 0.f) << c.name;
            for (AreaSampling s : mc_strategies)
                expect_mean_matches(with_sampling(c.light, s, 32), sp, nullptr, want,
                                    c.name + " / " + name_of(s) + " / p " + std::to_string(m->shininess));
        }
}

TEST(AreaLight, BlinnPhongAnalyticSamplesTheHighlight) {
    // No closed form: the diffuse term is exact and the highlight an unbiased
    // estimate from the sobol samples. The reference is the quadrature above,
    // with its own Blinn lobe; halving its cells changes it by < 1e-9
    // relative, far below the standard errors of the means.
    const AreaLight light = configs()[0].light;
    const Material highlight_only = [] {
        Material m = phong_material(30.f);
        m.highlight = Highlight::blinn;
        return m;
    }();
    const Material both = both_material(30.f, Highlight::blinn);
    for (const Material* m : {&highlight_only, &both}) {
        const ShadePoint sp = shade_point(*m);
        const Receiver r = receiver(sp);
        const Terms fine = integrate_quad_light(light, r, nullptr, {64, 0});
        const Terms coarse = integrate_quad_light(light, r, nullptr, {32, 0});
        ASSERT_NEAR(coarse.diffuse, fine.diffuse, 1e-9 * fine.diffuse);
        ASSERT_NEAR(coarse.spec, fine.spec, 1e-9 * fine.spec);
        const Color want = combine(*m, light.radiance, fine);
        const std::string what = is_black(m->diffuse) ? "highlight" : "both";
        const Stats got =
            expect_mean_matches(with_sampling(light, AreaSampling::analytic, 16), sp, nullptr, want, what);
        EXPECT_GT(got.standard_error(1), 0.0);  // it is an estimate, not a closed form
        for (AreaSampling s : mc_strategies)
            expect_mean_matches(with_sampling(light, s, 16), sp, nullptr, want, what + " / " + name_of(s));
    }
}

TEST(AreaLight, ShadowedEstimatorsWithARealAccel) {
    // A box off the light's axis, between a 2 × 2 light at z = 2 and three
    // shading points: one sees all of the light, one part of it (the shadow
    // on the light is a slanted hexagon, symmetric about nothing), one none.
    // The references integrate
    // the model over the visible part of the light, visibility decided by the
    // quadrature's own segment-box test.
    const dvec3 lo(0.2, -0.4, 0.8), hi(1.4, 0.9, 1.2);
    const Scene scene = occluder_scene(R"({"shape": "box", "min": [0.2, -0.4, 0.8], "max": [1.4, 0.9, 1.2]})");
    const Accel accel(scene);
    const AreaLight light = make_quad_light({-1, -1, 2}, {0, 2, 0}, {2, 0, 0}, params(AreaSampling::analytic, 1));
    struct Place {
        std::string name;
        vec3 p;
    };
    const std::array<Place, 3> places = {
        Place{"lit", {-1.5f, 0.f, 0.f}}, Place{"penumbra", {0.f, 0.f, 0.f}}, Place{"umbra", {0.8f, 0.25f, 0.6f}}};
    const Material diffuse = diffuse_material(), phong = phong_material(12.f);
    for (const Place& place : places)
        for (const Material* m : {&diffuse, &phong}) {
            ShadePoint sp = shade_point(*m, {0, 0, 1}, glm::normalize(vec3(-0.4f, 0.1f, 1.f)));
            sp.p = sp.p_shadow = place.p;
            const std::string what = place.name + (m == &diffuse ? " diffuse" : " phong");
            const Receiver r = receiver(sp);
            auto visible = [&](const dvec3& q) { return !segment_hits_box(r.p, q, lo, hi); };
            // Cells down to 1/16384 of the light's side along the shadow's
            // edges; what those cut cells could still be wrong by (measured:
            // at most 3e-4 of the penumbra's value) joins the tolerance.
            // Depth 8 must agree with depth 9 within both bounds.
            Terms unresolved, unresolved_coarse;
            const Terms fine = integrate_quad_light(light, r, visible, {32, 9}, &unresolved);
            const Terms coarse = integrate_quad_light(light, r, visible, {32, 8}, &unresolved_coarse);
            const Terms all = integrate_quad_light(light, r, nullptr, {32, 0});
            const bool spec = is_black(m->diffuse);
            const double term = spec ? fine.spec : fine.diffuse, term_all = spec ? all.spec : all.diffuse;
            const double bound = spec ? unresolved.spec : unresolved.diffuse;
            EXPECT_LE(std::abs((spec ? coarse.spec : coarse.diffuse) - term),
                      bound + (spec ? unresolved_coarse.spec : unresolved_coarse.diffuse))
                << what;
            if (place.name == "lit") {
                EXPECT_EQ(term, term_all) << what;
            } else if (place.name == "umbra") {
                EXPECT_EQ(term, 0.0) << what;
            } else {
                EXPECT_GT(term, 0.2 * term_all) << what;
                EXPECT_LT(term, 0.8 * term_all) << what;
                EXPECT_LE(bound, 5e-4 * term) << what;
            }
            const Color want = combine(*m, light.radiance, fine);
            const Color slack = combine(*m, light.radiance, unresolved);
            for (AreaSampling s : mc_strategies)
                expect_mean_matches(with_sampling(light, s, 32), sp, &accel, want, what + " / " + name_of(s), slack);
            // The ratio estimator T·R, R = A/B with A = Σf·V/pdf, B = Σf/pdf
            // over the same N sobol points: since R·B = A, E[R] − E[A]/E[B] =
            // −Cov(R, B)/E[B], so its bias is at most SD(T·R)·CV(B)
            // (Cauchy-Schwarz). Both spreads are measured over the seeds,
            // B's from the unshadowed sobol estimate with the same N (one
            // term per material, so it is T·B/N up to the factor rs·L or rd·L).
            // Measured in the penumbra: at N = 4 the bias is 5% of the phong
            // value (13.6σ), within its bound of 11%; at N = 64 the bound is
            // 2.4e-4 of the value (0.3σ) and the standard error below 0.2%
            // (checked), so a bias of 1% beyond the estimator's own fails.
            for (int n : {4, 64}) {
                const AreaLight ratio = with_sampling(light, AreaSampling::analytic, n);
                const AreaLight sums = with_sampling(light, AreaSampling::sobol, n);
                Stats est, b;
                const int seeds = n == 4 ? 20000 : 4000;
                for (int i = 0; i < seeds; ++i) {
                    est.add(eval_area_light(ratio, sp, make_area_seed(i, 3, 0), &accel).color);
                    b.add(eval_area_light(sums, sp, make_area_seed(i, 3, 0), nullptr).color);
                }
                for (int k = 0; k < 3; ++k) {
                    const double w = channel(want, k);
                    const double sd = est.standard_error(k) * std::sqrt(seeds - 1.0);
                    const double cv_b = b.standard_error(k) * std::sqrt(seeds - 1.0) / b.mean(k);
                    const double bias = sd * cv_b;
                    if (n == 64) {
                        EXPECT_LE(est.standard_error(k), max_relative_error * w) << what << " N " << n;
                        EXPECT_LE(bias, 0.25 * max_relative_error * w) << what << " N " << n;
                    }
                    EXPECT_NEAR(est.mean(k), w, 4 * est.standard_error(k) + bias + 1e-6 * w + channel(slack, k))
                        << what << " analytic N " << n << " channel " << k << " (standard error "
                        << est.standard_error(k) << ", bias bound " << bias << ")";
                }
            }
        }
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
    const QuadEmitter& q = std::get<QuadEmitter>(light.shape);
    const dvec3 c = q.corner;
    const std::array<dvec3, 4> v = {c, c + q.edge1, c + q.edge1 + q.edge2, c + q.edge2};
    const double clipped = eval_polygon_moment(v, dvec3(sp.n), 1, dvec3(sp.ng));
    const Color want = light.radiance * m.diffuse * float(clipped);
    ASSERT_LT(max_channel(want), 0.95f * max_channel(exact_value(light, sp)));
    for (AreaSampling s : mc_strategies)
        expect_mean_matches(with_sampling(light, s, 32), sp, &accel, want, std::string("ng ") + name_of(s));
    // A lifted shadow origin (terminator offset) lets the ray decide: nothing
    // blocks it here, so the whole integral over n·ω > 0 comes back.
    sp.lifted = true;
    for (AreaSampling s : mc_strategies)
        expect_mean_matches(with_sampling(light, s, 32), sp, &accel, exact_value(light, sp),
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
    EXPECT_EQ(std::get<MeshEmitter>(mesh.shape).triangles.size(), 1u);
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
        EXPECT_GT(glm::dot(n, std::get<DiskEmitter>(disk.shape).normal), 0.0);  // counter-clockwise seen from the front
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

TEST(AreaLight, PacketLanesAreIndependentOfEachOther) {
    // eval_lighting takes an area light's samples at all lanes in step and
    // packs their shadow rays together. Each lane must still get exactly
    // what its point alone gets: the same bits, whatever its neighbours'
    // points, materials, seeds, or whether they are active at all, and the
    // same shadow-ray count in total. The occluder (the half-space x < 0 at
    // z = 0.8) shadows some lanes fully, some partly, some not at all.
    const Scene scene = occluder_scene(R"({"shape": "quad", "corner": [-10, -10, 0.8], "edge1": [10, 0, 0], "edge2": [0, 20, 0]})");
    const Accel accel(scene);
    const std::array<Material, 4> materials = {diffuse_material(), both_material(9.f), both_material(20.f, Highlight::blinn),
                                               both_material(7.5f)};
    for (const Config& c : configs())
        for (AreaSampling s : {AreaSampling::uniform, AreaSampling::stratified, AreaSampling::solid_angle,
                               AreaSampling::sobol, AreaSampling::analytic})
            for (bool two_sided : {false, true}) {
                AreaLight light = with_sampling(c.light, s, 13);
                light.two_sided = two_sided;
                ShadeLanes lanes;
                clear_lanes(lanes);
                for (int i = 0; i < packet_width; ++i) {
                    if (i == 5 || i == 11) continue;  // inactive
                    ShadePoint sp = shade_point(materials[i % 4], glm::normalize(vec3(0.05f * (i % 5), 0.f, 1.f)));
                    sp.p = sp.p_shadow = vec3(0.12f * (i - 8), 0.05f * (i % 3), i == 14 ? 2.f : 0.f);  // 14: above the light
                    sp.lifted = i == 7;
                    if (i == 7) sp.ng = glm::normalize(vec3(0.9f, 0.f, 0.3f));
                    sp.pixel = 100u + unsigned(i);
                    sp.sample = unsigned(i % 4);
                    set_lane(lanes, i, sp, true);
                }
                LightingContext ctx;
                const std::vector<Light> lights = {AmbientLight{}, light};
                ctx.lights = lights;
                ctx.accel = &accel;
                ColorLanes out;
                std::vector<Channels<3>> shares(2 * packet_width);
                LightingCounts counts;
                eval_lighting(ctx, lanes, true, out, shares.data(), counts);

                // Not a vacuous comparison: rays were traced, and most lanes
                // receive light.
                int lit = 0;
                for (int i = 0; i < packet_width; ++i) lit += max_channel(to_color(out[i])) > 0.f;
                EXPECT_GT(counts.shadow_rays, 0u);
                EXPECT_GE(lit, 8);

                std::uint64_t want_rays = 0;
                const std::string what = c.name + " " + name_of(s) + (two_sided ? " two-sided" : "");
                for (int i = 0; i < packet_width; ++i) {
                    Color want(0.f);
                    if (lanes.active[i]) {
                        const AreaResult r = eval_area_light(light, lane_point(lanes, i),
                                                             make_area_seed(lanes.pixel[i], lanes.sample[i], 1), &accel);
                        want = saturate_finite(r.color);
                        want_rays += r.shadow_rays;
                    }
                    const Color got = to_color(out[i]), share = to_color(shares[packet_width + i]);
                    EXPECT_EQ(std::memcmp(&got, &want, sizeof(Color)), 0) << what << " lane " << i;
                    EXPECT_EQ(std::memcmp(&share, &want, sizeof(Color)), 0) << what << " lane " << i;
                }
                EXPECT_EQ(counts.shadow_rays, want_rays) << what;
            }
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

