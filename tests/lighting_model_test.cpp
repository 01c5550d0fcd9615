// The lecture's lighting model at one point: reflection and half vectors,
// Phong and Blinn-Phong lobes, the spot law and the falloffs, against values
// worked out by hand.
#include "lighting/falloff.h"
#include "lighting/light_sample.h"
#include "lighting/lighting_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace glanz;

namespace {

// The highlight alone, without the n·l rule of the term.
float eval_specular(const Material& m, const vec3& n, const vec3& l, const vec3& e) {
    return lobe_power(highlight_cosine(m.highlight == Highlight::blinn, n, l, e), m.shininess);
}


void expect_vec_near(const vec3& got, const glm::dvec3& want, double tol) {
    EXPECT_NEAR(got.x, want.x, tol);
    EXPECT_NEAR(got.y, want.y, tol);
    EXPECT_NEAR(got.z, want.z, tol);
}

Material phong_material(float p, Highlight h = Highlight::phong) {
    Material m;
    m.diffuse = Color(0.5f, 0.25f, 1.f);
    m.specular = Color(0.2f, 0.4f, 0.6f);
    m.shininess = p;
    m.highlight = h;
    return m;
}

}  // namespace

TEST(LightingModel, ReflectionVectorIsTwoNdotLTimesNMinusL) {
    // n = z, l = (0.6, 0, 0.8): n·l = 0.8, r = 1.6·z − l = (−0.6, 0, 0.8).
    expect_vec_near(reflect_about<vec3>({0.6f, 0, 0.8f}, {0, 0, 1}), {-0.6, 0, 0.8}, 1e-7);
    // n = y, l = (1, 1, 0)/√2: r = (−1, 1, 0)/√2.
    const float s = float(1 / std::sqrt(2.0));
    expect_vec_near(reflect_about<vec3>({s, s, 0}, {0, 1, 0}), {-1 / std::sqrt(2.0), 1 / std::sqrt(2.0), 0}, 1e-7);
    // A tilted normal n = (0, 0.6, 0.8), l = x: n·l = 0, so r = −l.
    expect_vec_near(reflect_about<vec3>({1, 0, 0}, {0, 0.6f, 0.8f}), {-1, 0, 0}, 1e-7);
    // l = n reflects onto itself.
    expect_vec_near(reflect_about<vec3>({0, 0.6f, 0.8f}, {0, 0.6f, 0.8f}), {0, 0.6, 0.8}, 1e-7);
}

TEST(LightingModel, HalfVectorIsNormalisedSum) {
    vec3 h;
    // l = (0.6, 0, 0.8), e = z: l + e = (0.6, 0, 1.8), |l + e| = √3.6.
    ASSERT_TRUE(half_vector({0.6f, 0, 0.8f}, {0, 0, 1}, h));
    expect_vec_near(h, {0.6 / std::sqrt(3.6), 0, 1.8 / std::sqrt(3.6)}, 1e-7);
    // l = x, e = y: h = (1, 1, 0)/√2.
    ASSERT_TRUE(half_vector({1, 0, 0}, {0, 1, 0}, h));
    expect_vec_near(h, {1 / std::sqrt(2.0), 1 / std::sqrt(2.0), 0}, 1e-7);
}

TEST(LightingModel, HalfVectorOfOppositeVectorsIsRejected) {
    vec3 h(7.f);
    const vec3 e = glm::normalize(vec3(1, 2, 3));
    EXPECT_FALSE(half_vector(-e, e, h));
    // Blinn's highlight then counts as zero, never NaN.
    const Material m = phong_material(16, Highlight::blinn);
    const float s = eval_specular(m, {0, 0, 1}, -e, e);
    EXPECT_EQ(s, 0.f);
    // Nearly opposite vectors still give a finite unit half vector.
    const vec3 l = glm::normalize(-e + vec3(0, 1e-3f, 0));
    ASSERT_TRUE(half_vector(l, e, h));
    EXPECT_NEAR(glm::length(h), 1.0, 1e-6);
}

TEST(LightingModel, PhongLobeIsReflectionDotEyeToThePower) {
    // n = z, l = (0.6, 0, 0.8) → r = (−0.6, 0, 0.8); e = z: r·e = 0.8.
    const Material m = phong_material(10);
    EXPECT_NEAR(eval_specular(m, {0, 0, 1}, {0.6f, 0, 0.8f}, {0, 0, 1}), std::pow(0.8, 10), 1e-6);
    // e = r: the peak of the lobe.
    EXPECT_NEAR(eval_specular(m, {0, 0, 1}, {0.6f, 0, 0.8f}, {-0.6f, 0, 0.8f}), 1.0, 1e-6);
    // e = l: r·e = −0.36 + 0.64 = 0.28.
    EXPECT_NEAR(eval_specular(m, {0, 0, 1}, {0.6f, 0, 0.8f}, {0.6f, 0, 0.8f}), std::pow(0.28, 10), 1e-9);
    // e below the reflection's hemisphere: r·e < 0 gives 0.
    EXPECT_EQ(eval_specular(m, {0, 0, 1}, {0.6f, 0, 0.8f}, {0.6f, 0, -0.8f}), 0.f);
}

TEST(LightingModel, BlinnLobeIsNormalDotHalfToThePower) {
    // n = z, l = (0.6, 0, 0.8), e = z: n·h = 1.8/√3.6, (n·h)² = 0.9, so (n·h)^10 = 0.9^5.
    const Material m = phong_material(10, Highlight::blinn);
    EXPECT_NEAR(eval_specular(m, {0, 0, 1}, {0.6f, 0, 0.8f}, {0, 0, 1}), std::pow(0.9, 5), 1e-6);
    // l = e = n: h = n.
    EXPECT_NEAR(eval_specular(m, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}), 1.0, 1e-7);
}

TEST(LightingModel, LightTermIsDiffusePlusSpecularTimesIntensity) {
    const Material m = phong_material(10);
    const Color I(2, 3, 4);
    const Color c = eval_light_term(m, {0, 0, 1}, {0.6f, 0, 0.8f}, {0, 0, 1}, I);
    const double spec = std::pow(0.8, 10);
    EXPECT_NEAR(c.r, (0.5 * 0.8 + 0.2 * spec) * 2, 1e-6);
    EXPECT_NEAR(c.g, (0.25 * 0.8 + 0.4 * spec) * 3, 1e-6);
    EXPECT_NEAR(c.b, (1.0 * 0.8 + 0.6 * spec) * 4, 1e-6);
    // Without the specular term (the plan found no rs > 0): rd·(n·l)·I only.
    const Color d = eval_light_term(m, {0, 0, 1}, {0.6f, 0, 0.8f}, {0, 0, 1}, I, false);
    EXPECT_NEAR(d.r, 0.5 * 0.8 * 2, 1e-6);
    EXPECT_NEAR(d.g, 0.25 * 0.8 * 3, 1e-6);
    EXPECT_NEAR(d.b, 1.0 * 0.8 * 4, 1e-6);
}

TEST(LightingModel, SpecularCountsOnlyWhereTheLightIsInFront) {
    // The lobes themselves are non-zero in each case; the n·l > 0 rule removes them.
    for (Highlight hl : {Highlight::phong, Highlight::blinn}) {
        const Material m = phong_material(1, hl);
        const vec3 n(0, 0, 1);
        // n·l = 0 exactly: l = x, e = y·… with a positive lobe.
        const vec3 l0(1, 0, 0), e0 = glm::normalize(vec3(-1, 0, 1));
        if (hl == Highlight::phong) ASSERT_GT(eval_specular(m, n, l0, e0), 0.5f);
        else ASSERT_GT(eval_specular(m, n, l0, glm::normalize(vec3(0, 0, 1))), 0.5f);
        EXPECT_TRUE(is_black(eval_light_term(m, n, l0, e0, Color(1.f))));
        EXPECT_TRUE(is_black(eval_light_term(m, n, l0, {0, 0, 1}, Color(1.f))));
        // Light slightly below the horizon.
        const vec3 l1 = glm::normalize(vec3(1, 0, -0.01f));
        ASSERT_GT(eval_specular(m, n, l1, {0, 0, 1}) + eval_specular(m, n, l1, glm::normalize(vec3(-1, 0, 0.01f))), 0.f);
        EXPECT_TRUE(is_black(eval_light_term(m, n, l1, {0, 0, 1}, Color(5.f))));
        EXPECT_TRUE(is_black(eval_light_term(m, n, l1, glm::normalize(vec3(-1, 0, 0.01f)), Color(5.f))));
    }
}

TEST(LightingModel, LobePowerIsFiniteAndInUnitRange) {
    const float one_up = std::nextafter(1.f, 2.f), one_down = std::nextafter(1.f, 0.f);
    const float xs[] = {1.f, one_up, one_down, 0.f, -0.f, -1e-30f, -0.5f, -1.f, -one_up, 0.5f, 1e-30f,
                        std::numeric_limits<float>::denorm_min(), 2.f};
    const float ps[] = {0.f, 1.f, 1e4f, 1e6f};
    for (float p : ps)
        for (float x : xs) {
            const float y = lobe_power(x, p);
            EXPECT_TRUE(std::isfinite(y)) << "x=" << x << " p=" << p;
            EXPECT_GE(y, 0.f) << "x=" << x << " p=" << p;
            EXPECT_LE(y, 1.f) << "x=" << x << " p=" << p;
        }
    for (float p : ps) {
        EXPECT_EQ(lobe_power(1.f, p), 1.f) << p;
        EXPECT_EQ(lobe_power(one_up, p), 1.f) << p;  // rounding past the peak is still the peak
        EXPECT_EQ(lobe_power(-0.5f, p), 0.f) << p;   // max(0, x) = 0
        EXPECT_EQ(lobe_power(-1.f, p), 0.f) << p;
    }
    for (float p : {1.f, 1e4f, 1e6f}) {
        EXPECT_EQ(lobe_power(0.f, p), 0.f);
        EXPECT_EQ(lobe_power(-0.f, p), 0.f);
    }
    // Values against double precision: (1 − 2⁻²⁴)^p.
    for (float p : {1.f, 1e4f, 1e6f})
        EXPECT_NEAR(lobe_power(one_down, p), std::pow(double(one_down), double(p)), 1e-5 * std::pow(double(one_down), double(p)));
    EXPECT_EQ(lobe_power(0.5f, 0.f), 1.f);
    EXPECT_EQ(lobe_power(0.5f, 1.f), 0.5f);
    EXPECT_NEAR(lobe_power(0.5f, 4.f), 0.0625, 1e-9);
    EXPECT_EQ(lobe_power(0.5f, 1e6f), 0.f);  // underflows to 0, not to NaN
}

// ---- the spot law ---------------------------------------------------------------

TEST(SpotLaw, ZeroOutsideCosPowerInsideEdgeCountsAsInside) {
    const float cos_cutoff = 0.75f;
    EXPECT_EQ(spot_factor(0.75f, cos_cutoff, 8), float(std::pow(0.75, 8)));  // cos α = cos Θ: inside
    EXPECT_EQ(spot_factor(0.75f, cos_cutoff, 0), 1.f);
    EXPECT_EQ(spot_factor(std::nextafter(0.75f, 0.f), cos_cutoff, 8), 0.f);  // just outside
    EXPECT_EQ(spot_factor(0.5f, cos_cutoff, 0), 0.f);
    EXPECT_EQ(spot_factor(-1.f, cos_cutoff, 2), 0.f);
    EXPECT_NEAR(spot_factor(0.9f, cos_cutoff, 8), std::pow(0.9, 8), 1e-7);
    EXPECT_EQ(spot_factor(1.f, cos_cutoff, 8), 1.f);
    // Θ = 90°: the whole front hemisphere, the edge cos α = 0 inside.
    EXPECT_EQ(spot_factor(0.f, 0.f, 0), 1.f);
    EXPECT_EQ(spot_factor(0.f, 0.f, 3), 0.f);
    EXPECT_EQ(spot_factor(-1e-7f, 0.f, 0), 0.f);
}

TEST(SpotLaw, SampleLightAppliesConeExponentAndFalloff) {
    SpotLight s;
    s.position = {0, 4, 0};
    s.direction = {0, -1, 0};
    s.cos_cutoff = float(std::cos(30 * M_PI / 180));
    s.exponent = 8;
    s.intensity = Color(20, 10, 5);
    const Light light = s;
    LightSample ls;
    // On the axis, d = 2: I/d².
    ASSERT_TRUE(sample_light(light, {0, 2, 0}, ls));
    EXPECT_NEAR(ls.intensity.r, 20.0 / 4, 1e-6);
    EXPECT_NEAR(ls.intensity.b, 5.0 / 4, 1e-6);
    EXPECT_NEAR(ls.distance, 2.0, 1e-6);
    expect_vec_near(ls.l, {0, 1, 0}, 1e-7);
    EXPECT_TRUE(ls.shadows);
    // 1 off the axis at depth 2: cos α = 2/√5 > cos 30°, d² = 5.
    ASSERT_TRUE(sample_light(light, {1, 2, 0}, ls));
    const double ca = 2 / std::sqrt(5.0);
    EXPECT_NEAR(ls.intensity.r, 20 * std::pow(ca, 8) / 5, 1e-6);
    EXPECT_NEAR(ls.intensity.g, 10 * std::pow(ca, 8) / 5, 1e-6);
    expect_vec_near(ls.l, {-1 / std::sqrt(5.0), 2 / std::sqrt(5.0), 0}, 1e-7);
    // 45° off the axis: outside a 30° cone.
    EXPECT_FALSE(sample_light(light, {2, 2, 0}, ls));
    // Behind the spot.
    EXPECT_FALSE(sample_light(light, {0, 5, 0}, ls));
}

TEST(SpotLaw, ConeEdgeAtExactlyRepresentableAngle) {
    // Light at the origin, axis −y, p = (3, −4, 0): −l·axis = 4/5 = 0.8 in
    // float exactly as the cutoff's cosine is computed here, so the point is on
    // the edge and must count as inside.
    SpotLight s;
    s.position = {0, 0, 0};
    s.direction = {0, -1, 0};
    s.exponent = 2;
    s.intensity = Color(25.f);
    s.falloff.kind = Falloff::Kind::none;
    const vec3 p(3, -4, 0);
    const vec3 l = (s.position - p) / 5.f;
    s.cos_cutoff = glm::dot(-l, s.direction);
    LightSample ls;
    ASSERT_TRUE(sample_light(s, p, ls));
    EXPECT_NEAR(ls.intensity.r, 25 * 0.64, 1e-5);
    s.cos_cutoff = std::nextafter(s.cos_cutoff, 1.f);
    EXPECT_FALSE(sample_light(s, p, ls));
}

// ---- falloff -------------------------------------------------------------------

TEST(Falloff, InverseSquareNoneAndPolynomial) {
    Falloff f;
    EXPECT_EQ(eval_falloff(f, 2), 0.25f);
    EXPECT_EQ(eval_falloff(f, 0.5f), 4.f);
    f.kind = Falloff::Kind::none;
    EXPECT_EQ(eval_falloff(f, 2), 1.f);
    EXPECT_EQ(eval_falloff(f, 1e6f), 1.f);
    f = Falloff{Falloff::Kind::polynomial, 1, 0.5f, 0.25f};
    EXPECT_NEAR(eval_falloff(f, 2), 1.0 / (1 + 0.5 * 2 + 0.25 * 4), 1e-7);  // 1/3
    EXPECT_NEAR(eval_falloff(f, 0), 1.0, 1e-7);
    f = Falloff{Falloff::Kind::polynomial, 0, 1, 0};
    EXPECT_NEAR(eval_falloff(f, 4), 0.25, 1e-7);  // 1/d
    f = Falloff{Falloff::Kind::polynomial, 2, 0, 0};
    EXPECT_NEAR(eval_falloff(f, 4), 0.5, 1e-7);  // constant
}

TEST(Falloff, PointLightDeliversIntensityTimesFalloff) {
    PointLight pl;
    pl.position = {1, 3, -2};
    pl.intensity = Color(8, 4, 2);
    const vec3 p(1, 1, -2);  // d = 2, straight below
    LightSample ls;
    ASSERT_TRUE(sample_light(pl, p, ls));
    EXPECT_NEAR(ls.intensity.r, 2.0, 1e-6);
    EXPECT_NEAR(ls.intensity.g, 1.0, 1e-6);
    EXPECT_NEAR(ls.distance, 2.0, 1e-6);
    expect_vec_near(ls.l, {0, 1, 0}, 1e-7);
    pl.falloff.kind = Falloff::Kind::none;
    ASSERT_TRUE(sample_light(pl, p, ls));
    EXPECT_NEAR(ls.intensity.r, 8.0, 1e-6);
    pl.falloff = Falloff{Falloff::Kind::polynomial, 1, 0.5f, 0.25f};
    ASSERT_TRUE(sample_light(pl, p, ls));
    EXPECT_NEAR(ls.intensity.r, 8.0 / 3, 1e-6);
    EXPECT_NEAR(ls.intensity.b, 2.0 / 3, 1e-6);
}

TEST(Falloff, DirectionalLightHasNoFalloff) {
    DirectionalLight dl;
    dl.direction = glm::normalize(vec3(-1, -1, 0));
    dl.intensity = Color(3.f);
    LightSample ls;
    ASSERT_TRUE(sample_light(dl, {100, -50, 7}, ls));
    EXPECT_EQ(ls.intensity, Color(3.f));
    expect_vec_near(ls.l, {1 / std::sqrt(2.0), 1 / std::sqrt(2.0), 0}, 1e-7);
    EXPECT_TRUE(std::isinf(ls.distance));
}

TEST(Falloff, SampleAtDistanceZeroIsFalseNotNaN) {
    const vec3 q(0.25f, -1.5f, 3.f);
    LightSample ls;
    PointLight pl;
    pl.position = q;
    EXPECT_FALSE(sample_light(pl, q, ls));
    pl.falloff = Falloff{Falloff::Kind::polynomial, 0, 0, 1};
    EXPECT_FALSE(sample_light(pl, q, ls));
    pl.falloff.kind = Falloff::Kind::none;
    EXPECT_FALSE(sample_light(pl, q, ls));
    SpotLight sl;
    sl.position = q;
    EXPECT_FALSE(sample_light(sl, q, ls));
    // So close that d² underflows: no direction, so no light.
    pl.position = vec3(0.f);
    EXPECT_FALSE(sample_light(pl, vec3(1e-30f, 0, 0), ls));
    // A tiny but representable distance delivers a finite value.
    pl.falloff = Falloff{};
    if (sample_light(pl, vec3(1e-10f, 0, 0), ls)) {
        EXPECT_TRUE(is_finite(ls.intensity));
    }
    // The ambient light has no direction.
    EXPECT_FALSE(sample_light(AmbientLight{Color(1.f)}, q, ls));
}
