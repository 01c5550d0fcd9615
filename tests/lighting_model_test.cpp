// The lecture's lighting model: at one point (reflection and half vectors,
// Phong and Blinn-Phong lobes, the spot law and the falloffs) against values
// worked out by hand, and eval_lighting, which the renderer calls, over a
// packet of points against the model written out in double precision.
#include "lighting/direct_lighting.h"
#include "lighting/falloff.h"
#include "lighting/light_sample.h"
#include "lighting/lighting_model.h"
#include "lighting/shade_lanes.h"
#include "scene/scene.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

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

TEST(LightingModel, TermInChannelsIsTheTermOfEachChannel) {
    // Five channels, a count the RGB renderer never instantiates, each with
    // its own rd, rs and I. Every value is a multiple of 2^-5 with few bits,
    // so each product and sum is exact in float and the comparison is exact.
    Channels<5> rd, rs, intensity;
    for (int k = 0; k < 5; ++k) {
        rd[k] = 0.25f * float(k + 1);
        rs[k] = 0.125f * float(5 - k);
        intensity[k] = float(2 + k);
    }
    const Channels<5> t = eval_term(rd, rs, 0.5f, 0.25f, intensity);
    for (int k = 0; k < 5; ++k)
        EXPECT_EQ(double(t[k]), (0.25 * (k + 1) * 0.5 + 0.125 * (5 - k) * 0.25) * (2 + k)) << "channel " << k;
    // Behind the normal every channel is exactly 0, even with an infinite I.
    const Channels<5> behind = eval_term(rd, rs, -0.5f, 0.25f, Channels<5>(INFINITY));
    for (int k = 0; k < 5; ++k) EXPECT_EQ(behind[k], 0.f) << "channel " << k;
}

TEST(LightingModel, ChannelLanesHoldChannelKOfLaneIAtCKI) {
    // The lane loops index c[k][i] directly; set and [] must agree with that.
    ChannelLanes<4> lanes{};
    for (int i = 0; i < packet_width; ++i) {
        Channels<4> v;
        for (int k = 0; k < 4; ++k) v[k] = float(100 * i + k);
        lanes.set(i, v);
    }
    for (int i = 0; i < packet_width; ++i)
        for (int k = 0; k < 4; ++k) {
            EXPECT_EQ(lanes.c[k][i], float(100 * i + k)) << i << " " << k;
            EXPECT_EQ(lanes[i][k], float(100 * i + k)) << i << " " << k;
        }
    // RGB is channels 0, 1, 2, both ways.
    const Channels<3> c = to_channels(Color(1, 2, 3));
    EXPECT_EQ(c[0], 1.f);
    EXPECT_EQ(c[1], 2.f);
    EXPECT_EQ(c[2], 3.f);
    EXPECT_EQ(to_color(c), Color(1, 2, 3));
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

// spot_factor takes x = 1 − cos α and the cone's 1 − cos Θ.
TEST(SpotLaw, ZeroOutsideCosPowerInsideEdgeCountsAsInside) {
    const float cutoff = 0.25f;  // cos Θ = 0.75
    EXPECT_NEAR(spot_factor(0.25f, cutoff, 8), std::pow(0.75, 8), 1e-7);  // cos α = cos Θ: inside
    EXPECT_EQ(spot_factor(0.25f, cutoff, 0), 1.f);
    EXPECT_EQ(spot_factor(std::nextafter(0.25f, 1.f), cutoff, 8), 0.f);  // just outside
    EXPECT_EQ(spot_factor(0.5f, cutoff, 0), 0.f);
    EXPECT_EQ(spot_factor(2.f, cutoff, 2), 0.f);
    EXPECT_NEAR(spot_factor(0.1f, cutoff, 8), std::pow(0.9, 8), 1e-7);
    EXPECT_EQ(spot_factor(0.f, cutoff, 8), 1.f);
    // Θ = 90°: the whole front hemisphere, the edge cos α = 0 inside.
    EXPECT_EQ(spot_factor(1.f, 1.f, 0), 1.f);
    EXPECT_EQ(spot_factor(1.f, 1.f, 3), 0.f);
    EXPECT_EQ(spot_factor(std::nextafter(1.f, 2.f), 1.f, 0), 0.f);
}

// cosⁿα for an exponent of 1e5 and 1e6 near the axis, where cos α in float
// is 1 and cosⁿα still falls from 1 to 0: against the closed form in
// double, to a few float roundings of the exponent's argument.
TEST(SpotLaw, LargeExponentsFallSmoothlyNearTheAxis) {
    SpotLight s;
    s.position = {0, 0, 0};
    s.direction = {0, -1, 0};
    s.cutoff_versine = spot_versine(10);
    s.falloff.kind = Falloff::Kind::none;
    s.intensity = Color(1.f);
    for (float n : {1e5f, 1e6f}) {
        s.exponent = n;
        int falling = 0;
        for (double deg = 0; deg <= 0.5; deg += 0.001) {
            const double a = deg * M_PI / 180;
            const vec3 p(float(std::sin(a)), -float(std::cos(a)), 0.f);
            LightSample ls;
            ASSERT_TRUE(sample_light(s, p, ls)) << deg;
            // The angle the float point stands at, in double.
            const dvec3 l = glm::normalize(-dvec3(p));
            const double want = std::pow(glm::dot(-l, dvec3(0, -1, 0)), double(n));
            EXPECT_NEAR(ls.intensity.r, want, 2e-6 + 1e-4 * want) << n << " at " << deg << "°";
            falling += want > 0.01 && want < 0.99;
        }
        EXPECT_GT(falling, 10) << n;
    }
}

// A cone of 0.01° holds the points within it and no other: cos Θ in float
// is 1 there, and its cone was every point whose cos α rounds to 1 (0.02°).
TEST(SpotLaw, NarrowConesAreHonoured) {
    for (double cutoff : {0.01, 1e-4}) {
        SpotLight s;
        s.position = {0, 0, 0};
        s.direction = {0, -1, 0};
        s.cutoff_versine = spot_versine(cutoff);
        s.falloff.kind = Falloff::Kind::none;
        for (double f : {0.0, 0.5, 0.98, 1.02, 1.5, 3.0}) {
            const double a = f * cutoff * M_PI / 180;
            const vec3 p(float(std::sin(a)), -float(std::cos(a)), 0.f);
            LightSample ls;
            EXPECT_EQ(sample_light(s, p, ls), f < 1) << cutoff << "° at " << f << " of it";
        }
    }
}

TEST(SpotLaw, SampleLightAppliesConeExponentAndFalloff) {
    SpotLight s;
    s.position = {0, 4, 0};
    s.direction = {0, -1, 0};
    s.cutoff_versine = spot_versine(30);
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
    // Light at the origin, axis −y, p = (3, −4, 0): 1 − cos α as the
    // renderer computes it is the cutoff, so the point is on the edge and
    // must count as inside.
    SpotLight s;
    s.position = {0, 0, 0};
    s.direction = {0, -1, 0};
    s.exponent = 2;
    s.intensity = Color(25.f);
    s.falloff.kind = Falloff::Kind::none;
    const vec3 p(3, -4, 0);
    const vec3 l = (s.position - p) / 5.f;
    s.cutoff_versine = versine_between(-l, s.direction);
    LightSample ls;
    ASSERT_TRUE(sample_light(s, p, ls));
    EXPECT_NEAR(ls.intensity.r, 25 * 0.64, 1e-5);
    s.cutoff_versine = std::nextafter(s.cutoff_versine, 0.f);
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

// ---- eval_lighting: the model the renderer evaluates ---------------------------
//
// A packet of points with different materials under one light of each
// point-like kind, shadows off, against the model written out below in double
// precision from the lights' and materials' parameters alone.

namespace {

using glm::dvec3;

dvec3 to_d(const Color& c) { return {c.r, c.g, c.b}; }
double channel(const Color& c, int k) { return k == 0 ? c.r : (k == 1 ? c.g : c.b); }

// max(0, c)^p with the lobe taken as zero outside (c ≤ 0); p = 0 is ref_term's.
double ref_lobe(double c, double p) { return c > 0 ? std::pow(std::min(c, 1.0), p) : 0.0; }

// I_j(p) and the unit direction to the light, or false where it delivers nothing.
bool ref_light(const Light& light, const dvec3& p, dvec3& l, dvec3& I) {
    auto falloff = [](const Falloff& f, double d) {
        if (f.kind == Falloff::Kind::none) return 1.0;
        if (f.kind == Falloff::Kind::inverse_square) return 1 / (d * d);
        return 1 / (f.kc + f.kl * d + f.kq * d * d);
    };
    if (const auto* pl = std::get_if<PointLight>(&light)) {
        const dvec3 v = dvec3(pl->position) - p;
        const double d = glm::length(v);
        l = v / d;
        I = to_d(pl->intensity) * falloff(pl->falloff, d);
        return true;
    }
    if (const auto* dl = std::get_if<DirectionalLight>(&light)) {
        l = -glm::normalize(dvec3(dl->direction));
        I = to_d(dl->intensity);
        return true;
    }
    if (const auto* sl = std::get_if<SpotLight>(&light)) {
        const dvec3 v = dvec3(sl->position) - p;
        const double d = glm::length(v);
        l = v / d;
        const double cos_alpha = glm::dot(-l, glm::normalize(dvec3(sl->direction)));
        if (1 - cos_alpha > sl->cutoff_versine) return false;
        I = to_d(sl->intensity) * std::pow(cos_alpha, double(sl->exponent)) * falloff(sl->falloff, d);
        return true;
    }
    if (const auto* gl = std::get_if<GoniometricLight>(&light)) {
        // The profile below: one C plane, candela linear in γ between 0°, 90° and 180°.
        const dvec3 v = dvec3(gl->position) - p;
        const double d = glm::length(v);
        l = v / d;
        const double gamma = std::acos(glm::dot(-l, glm::normalize(dvec3(gl->nadir)))) * 180 / M_PI;
        const std::vector<double>& cd = gl->profile->candela;
        const double cd_gamma = gamma <= 90 ? cd[0] + (cd[1] - cd[0]) * gamma / 90 : cd[1] + (cd[2] - cd[1]) * (gamma - 90) / 90;
        I = to_d(gl->scale) * cd_gamma * falloff(gl->falloff, d);
        return cd_gamma > 0;
    }
    return false;  // ambient: the ra·Ia term, no direction
}

// (rd·max(0, n·l) + rs·spec)·I_j, the highlight only where n·l > 0.
dvec3 ref_term(const Light& light, const ShadePoint& sp) {
    dvec3 l, I;
    if (!ref_light(light, dvec3(sp.p), l, I)) return dvec3(0);
    const dvec3 n(sp.n), e(sp.e);
    const double ndotl = glm::dot(n, l);
    if (!(ndotl > 0)) return dvec3(0);
    const Material& m = *sp.material;
    double c;
    if (m.highlight == Highlight::phong) c = glm::dot(2 * ndotl * n - l, e);
    else c = glm::dot(n, glm::normalize(l + e));
    // Shininess 0: OpenGL's max(0, c)^0 = 1 wherever n·l > 0.
    const double lobe = m.shininess == 0 ? 1.0 : ref_lobe(c, m.shininess);
    return (to_d(m.diffuse) * ndotl + to_d(m.specular) * lobe) * I;
}

// The scale of light j's term at a point: (rd + rs)·I_j(p), the bound the
// tolerances are relative to.
dvec3 ref_scale(const Light& light, const ShadePoint& sp) {
    dvec3 l, I;
    if (!ref_light(light, dvec3(sp.p), l, I)) return dvec3(0);
    return (to_d(sp.material->diffuse) + to_d(sp.material->specular)) * I;
}

struct LightingFixture {
    Scene scene;
    std::vector<Material> materials;
    ShadePoint points[packet_width];
    bool active[packet_width];
    Color ambient{0.f};  // Σ Ia

    LightingFixture() {
        auto material = [](Color rd, Color rs, float p, Highlight h, Color ra) {
            Material m;
            m.ambient = ra;
            m.diffuse = rd;
            m.specular = rs;
            m.shininess = p;
            m.highlight = h;
            return m;
        };
        // Phong and Blinn, rs = 0 and > 0, shininess 0, 1 and 7.5.
        materials = {
            material({0.5f, 0.25f, 1.f}, {0, 0, 0}, 7.5f, Highlight::phong, {0.1f, 0.2f, 0.3f}),
            material({0.5f, 0.25f, 1.f}, {0.2f, 0.4f, 0.6f}, 7.5f, Highlight::phong, {0.4f, 0.4f, 0.4f}),
            material({0.3f, 0.6f, 0.2f}, {0.7f, 0.1f, 0.3f}, 7.5f, Highlight::blinn, {0.3f, 0.6f, 0.2f}),
            material({0.3f, 0.6f, 0.2f}, {0.5f, 0.5f, 0.5f}, 1.f, Highlight::phong, {0.9f, 0.1f, 0.5f}),
            material({0.8f, 0.7f, 0.6f}, {0.25f, 0.5f, 0.75f}, 1.f, Highlight::blinn, {0.2f, 0.2f, 0.2f}),
            material({0.2f, 0.4f, 0.8f}, {0.6f, 0.3f, 0.1f}, 0.f, Highlight::phong, {0.5f, 0.5f, 0.5f}),
            material({0.2f, 0.4f, 0.8f}, {0.3f, 0.6f, 0.9f}, 0.f, Highlight::blinn, {0.7f, 0.3f, 0.1f}),
            material({0.6f, 0.6f, 0.6f}, {0, 0, 0}, 1.f, Highlight::blinn, {0.6f, 0.6f, 0.6f}),
        };
        auto profile = std::make_shared<IesProfile>();
        profile->vertical_deg = {0, 90, 180};
        profile->horizontal_deg = {0};
        profile->candela = {50, 20, 0};
        profile->symmetry = IesSymmetry::single_plane;

        PointLight pl;
        pl.position = {0.5f, 3, 1};
        pl.intensity = Color(8, 4, 2);
        DirectionalLight dl;
        dl.direction = glm::normalize(vec3(-0.3f, -1, 0.5f));
        dl.intensity = Color(0.7f, 0.9f, 1.1f);
        SpotLight sl;
        sl.position = {-1, 2.5f, 0};
        sl.direction = glm::normalize(vec3(0.4f, -1, 0));
        sl.cutoff_versine = spot_versine(26);  // lanes 0, 1, 13 and 15 outside
        sl.exponent = 2.5f;
        sl.intensity = Color(6, 9, 3);
        sl.falloff = Falloff{Falloff::Kind::polynomial, 0.5f, 0.25f, 0.5f};
        GoniometricLight gl;
        gl.position = {1.5f, 2, -1};
        gl.profile = profile;
        gl.scale = Color(0.1f, 0.05f, 0.2f);
        PointLight flat;  // no falloff, low: below many of the points' horizons
        flat.position = {-2, 0.2f, -1};
        flat.intensity = Color(0.5f, 1, 1.5f);
        flat.falloff.kind = Falloff::Kind::none;
        const AmbientLight amb{Color(0.05f, 0.1f, 0.15f)};
        scene.lights = {pl, amb, dl, sl, gl, flat};
        ambient = amb.intensity;

        for (int i = 0; i < packet_width; ++i) {
            const float t = float(i);
            ShadePoint& sp = points[i];
            sp.p = {-1.2f + 0.17f * t, 0.05f * t, 0.8f - 0.11f * t};
            sp.n = glm::normalize(vec3(0.4f * std::sin(t), 1, 0.5f * std::cos(1.3f * t)));
            sp.ng = sp.n;
            sp.e = glm::normalize(vec3(std::cos(0.7f * t), 0.8f + 0.1f * t, std::sin(0.9f * t)));
            sp.p_error = vec3(1e-7f);
            sp.p_shadow = sp.p;
            sp.lifted = false;
            sp.material = &materials[i % materials.size()];
            sp.pixel = std::uint32_t(i);
            sp.sample = 0;
            active[i] = i % 5 != 4;  // lanes 4, 9 and 14 inactive
        }
    }

    LightingContext context() const {
        LightingContext ctx;
        ctx.lights = scene.lights;
        ctx.accel = nullptr;  // never touched with shadows off
        ctx.ambient = ambient;
        return ctx;
    }
};

// Compares totals and per-light shares with the model, lane by lane. Returns
// the largest error as a fraction of the term's scale (rd + rs)·I_j.
double check_lighting(const LightingFixture& f, const Color* out, const Color* per_light, bool check_inactive_out) {
    const std::vector<Light>& lights = f.scene.lights;
    double worst = 0;
    for (int i = 0; i < packet_width; ++i) {
        const ShadePoint& sp = f.points[i];
        if (!f.active[i]) {
            for (std::size_t j = 0; j < lights.size(); ++j)
                EXPECT_EQ(per_light[j * packet_width + i], Color(0.f)) << "inactive lane " << i << " light " << j;
            if (check_inactive_out) {
                EXPECT_EQ(out[i], Color(0.f)) << "inactive lane " << i;
            }
            continue;
        }
        dvec3 total = to_d(sp.material->ambient) * to_d(f.ambient), scale(0);
        for (std::size_t j = 0; j < lights.size(); ++j) {
            const Color got = per_light[j * packet_width + i];
            if (std::holds_alternative<AmbientLight>(lights[j])) {
                // ra·Ia, one float product: exact.
                EXPECT_EQ(got, sp.material->ambient * std::get<AmbientLight>(lights[j]).intensity) << "lane " << i;
                continue;
            }
            const dvec3 want = ref_term(lights[j], sp), s = ref_scale(lights[j], sp);
            total += want;
            scale += s;
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(channel(got, k), want[k], 1e-5 * s[k]) << "lane " << i << " light " << j << " channel " << k;
                if (s[k] > 0) worst = std::max(worst, std::abs(channel(got, k) - want[k]) / s[k]);
            }
        }
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(channel(out[i], k), total[k], 1e-5 * (scale[k] + total[k])) << "lane " << i << " channel " << k;
    }
    return worst;
}

}  // namespace

TEST(LightingModel, FixtureCoversTheCasesAwayFromTheirEdges) {
    // The cases the eval_lighting tests rely on occur, and none sits so close
    // to an edge (n·l = 0, the cone, a lobe at shininess 0) that float and
    // double could fall on different sides of it.
    const LightingFixture f;
    int behind_with_lobe = 0, lit = 0, outside_cone = 0, inside_cone = 0;
    for (int i = 0; i < packet_width; ++i) {
        if (!f.active[i]) continue;
        const ShadePoint& sp = f.points[i];
        for (const Light& light : f.scene.lights) {
            dvec3 l, I;
            if (const auto* sl = std::get_if<SpotLight>(&light)) {
                const dvec3 v = glm::normalize(dvec3(sl->position) - dvec3(sp.p));
                const double ca = glm::dot(-v, dvec3(sl->direction));
                ASSERT_GT(std::abs(1 - ca - sl->cutoff_versine), 1e-3) << i;
                ++(1 - ca > sl->cutoff_versine ? outside_cone : inside_cone);
            }
            if (!ref_light(light, dvec3(sp.p), l, I)) continue;
            const dvec3 n(sp.n), e(sp.e);
            const double ndotl = glm::dot(n, l);
            ASSERT_GT(std::abs(ndotl), 1e-3) << i;
            const double c = sp.material->highlight == Highlight::phong ? glm::dot(2 * ndotl * n - l, e)
                                                                        : glm::dot(n, glm::normalize(l + e));
            if (sp.material->shininess == 0) {
                ASSERT_GT(std::abs(c), 1e-3) << i;
            }
            if (ndotl > 0) ++lit;
            else if (c > 0 && !is_black(sp.material->specular)) ++behind_with_lobe;
        }
    }
    EXPECT_GE(behind_with_lobe, 2);  // the n·l > 0 rule removes a non-zero highlight
    EXPECT_GE(lit, 40);
    EXPECT_GE(outside_cone, 2);
    EXPECT_GE(inside_cone, 2);
}

TEST(LightingModel, EvalLightingAtShadePointsMatchesTheModel) {
    const LightingFixture f;
    const LightingContext ctx = f.context();
    Color out[packet_width], per_light[6 * packet_width];
    std::fill(std::begin(per_light), std::end(per_light), Color(-1.f));
    LightingCounts counts;
    test::eval_lighting_rgb(ctx, f.points, f.active, false, out, per_light, counts);
    EXPECT_EQ(counts.shadow_rays, 0u);
    const double worst = check_lighting(f, out, per_light, false);
    std::printf("eval_lighting (points): largest error %.3g of (rd + rs)·I\n", worst);
}

TEST(LightingModel, EvalLightingOnLanesMatchesTheModel) {
    const LightingFixture f;
    const LightingContext ctx = f.context();
    // Every lane holds a real point; the inactive ones must still give 0.
    ShadeLanes s;
    clear_lanes(s);
    for (int i = 0; i < packet_width; ++i) {
        set_lane(s, i, f.points[i], true);
        s.active[i] = f.active[i];
    }
    ColorLanes out;
    Channels<3> shares[6 * packet_width];
    std::fill(std::begin(shares), std::end(shares), Channels<3>(-1.f));
    LightingCounts counts;
    eval_lighting(ctx, s, false, out, shares, counts);
    EXPECT_EQ(counts.shadow_rays, 0u);
    Color totals[packet_width], per_light[6 * packet_width];
    for (int i = 0; i < packet_width; ++i) totals[i] = to_color(out[i]);
    for (int k = 0; k < 6 * packet_width; ++k) per_light[k] = to_color(shares[k]);
    const double worst = check_lighting(f, totals, per_light, true);
    std::printf("eval_lighting (lanes): largest error %.3g of (rd + rs)·I\n", worst);
}

TEST(LightingModel, EvalLightingWithoutHighlightsIsDiffuseOnly) {
    // A plan without specular materials: rs counts as 0 everywhere.
    LightingFixture f;
    LightingContext ctx = f.context();
    ctx.specular = false;
    Color out[packet_width], per_light[6 * packet_width];
    LightingCounts counts;
    test::eval_lighting_rgb(ctx, f.points, f.active, false, out, per_light, counts);
    for (Material& m : f.materials) m.specular = Color(0.f);
    check_lighting(f, out, per_light, false);
}

TEST(LightingModel, EvalLightingWithAConstantHalfVector) {
    // One viewer direction for every lane (an orthographic camera): the
    // directional light's half vector, computed here, is given once.
    LightingFixture f;
    const vec3 e = glm::normalize(vec3(0.2f, 1, 0.4f));
    for (ShadePoint& sp : f.points) sp.e = e;
    LightingContext ctx = f.context();
    const vec3 l = -std::get<DirectionalLight>(f.scene.lights[2]).direction;
    ctx.constant_half.assign(f.scene.lights.size(), vec3(0.f));
    ctx.constant_half[2] = vec3(glm::normalize(dvec3(l) + dvec3(e)));
    Color out[packet_width], per_light[6 * packet_width];
    LightingCounts counts;
    test::eval_lighting_rgb(ctx, f.points, f.active, false, out, per_light, counts);
    check_lighting(f, out, per_light, false);
}

TEST(LightingModel, EvalLightingAtTheLightsPositionIsAmbientOnly) {
    // A point, spot and goniometric light exactly at the shaded point: no
    // direction, so nothing but ra·Ia, and no NaN.
    LightingFixture f;
    const vec3 q = f.points[0].p;
    PointLight pl;
    pl.position = q;
    PointLight pl_none = pl;
    pl_none.falloff.kind = Falloff::Kind::none;
    SpotLight sl;
    sl.position = q;
    sl.cutoff_versine = 1;
    GoniometricLight gl = std::get<GoniometricLight>(f.scene.lights[4]);
    gl.position = q;
    f.scene.lights = {pl, AmbientLight{f.ambient}, pl_none, sl, gl};
    bool active[packet_width] = {true};
    Color out[packet_width], per_light[5 * packet_width];
    LightingCounts counts;
    const LightingContext ctx = f.context();
    test::eval_lighting_rgb(ctx, f.points, active, false, out, per_light, counts);
    EXPECT_EQ(out[0], f.points[0].material->ambient * f.ambient);
    for (int j : {0, 2, 3, 4}) EXPECT_EQ(per_light[j * packet_width], Color(0.f)) << j;
    ShadeLanes s;
    clear_lanes(s);
    set_lane(s, 0, f.points[0], true);
    ColorLanes lanes;
    eval_lighting(ctx, s, false, lanes, nullptr, counts);
    EXPECT_EQ(to_color(lanes[0]), f.points[0].material->ambient * f.ambient);
}
