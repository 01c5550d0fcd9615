// Light sampling: geometry of the maps checked exactly, estimators checked
// statistically. Statistical checks use a fixed seed and a bound of 4
// standard errors, two-sided: a correct sampler fails each with probability
// about 6e-5 (normal approximation); the seed is fixed, so the outcome is
// deterministic anyway.
#include "lighting/spherical_sampling.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "lighting/polygon_integral.h"

namespace glanz {
namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

// The estimators' means are over enough samples that their standard error
// is below 0.2% of the value (checked): the 4σ bound is then under 0.8%, and a
// bias of 1% (a pdf off by 1%) fails.
constexpr double max_relative_error = 0.002;

struct Stats {
    double sum = 0, sum2 = 0;
    int n = 0;
    void add(double x) {
        sum += x;
        sum2 += x * x;
        ++n;
    }
    double mean() const { return sum / n; }
    double standard_error() const {
        double m = mean();
        return std::sqrt(std::max(0.0, sum2 / n - m * m) / (n - 1));
    }
};

// Rectangles with a right angle, random orientation, in front of the origin.
struct Rect {
    dvec3 corner, e1, e2;
};

std::vector<Rect> random_rects(int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> g(-1.0, 1.0), len(0.2, 2.0);
    std::vector<Rect> out;
    while (static_cast<int>(out.size()) < count) {
        dvec3 a(g(rng), g(rng), g(rng)), b(g(rng), g(rng), g(rng));
        if (glm::length(a) < 0.1 || glm::length(glm::cross(a, b)) < 0.1) continue;
        dvec3 x = glm::normalize(a), y = glm::normalize(glm::cross(glm::cross(a, b), a));
        Rect r{3.0 * dvec3(g(rng), g(rng), g(rng)), len(rng) * x, len(rng) * y};
        dvec3 n = glm::cross(x, y);
        if (std::abs(glm::dot(n, r.corner)) < 0.2) continue;
        out.push_back(r);
    }
    return out;
}

std::array<dvec3, 4> quad(const Rect& r) {
    return {r.corner, r.corner + r.e1, r.corner + r.e1 + r.e2, r.corner + r.e2};
}

// Parameters (s, t) of a point in the parallelogram's plane.
glm::dvec2 parameters(const Rect& r, const dvec3& p) {
    dvec3 d = p - r.corner;
    double a11 = glm::dot(r.e1, r.e1), a12 = glm::dot(r.e1, r.e2), a22 = glm::dot(r.e2, r.e2);
    double b1 = glm::dot(d, r.e1), b2 = glm::dot(d, r.e2);
    double det = a11 * a22 - a12 * a12;
    return {(b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det};
}

double plane_distance(const Rect& r, const dvec3& p) {
    return std::abs(glm::dot(glm::normalize(glm::cross(r.e1, r.e2)), p - r.corner));
}

TEST(SphericalRectangle, SolidAngleAndPredicate) {
    // A 1.3 × 0.7 rectangle at height 0.9 above the corner.
    auto r = make_spherical_rectangle({0, 0, 0}, {0, 0, 0.9}, {1.3, 0, 0}, {0, 0.7, 0});
    double expected = std::atan(1.3 * 0.7 / (0.9 * std::sqrt(1.3 * 1.3 + 0.7 * 0.7 + 0.81)));
    EXPECT_NEAR(r.solid_angle, expected, 1e-14);
    EXPECT_NEAR(r.angle_sum, expected, 1e-13);
    EXPECT_TRUE(is_stable(r));
    // Not a rectangle, too small, on the light's plane.
    EXPECT_FALSE(is_stable(make_spherical_rectangle({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0.3, 1, 0})));
    EXPECT_FALSE(is_stable(make_spherical_rectangle({0, 0, 0}, {0, 0, 1e4}, {1, 0, 0}, {0, 1, 0})));
    EXPECT_FALSE(is_stable(make_spherical_rectangle({0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0})));
    // Almost touching is fine for this map.
    auto near = make_spherical_rectangle({0, 0, 0}, {-1, -1, 1e-6}, {2, 0, 0}, {0, 2, 0});
    EXPECT_TRUE(is_stable(near));
    EXPECT_NEAR(near.solid_angle, 2 * pi, 1e-5);
}

TEST(SphericalRectangle, FirstCoordinateIsAreaPreserving) {
    // With u2 = 1 the sample is the far end of the line x = xu; the
    // sub-rectangle [x0, xu] must subtend exactly u1·Ω.
    for (const Rect& r : random_rects(20, 1)) {
        dvec3 o(0.0);
        auto sr = make_spherical_rectangle(o, r.corner, r.e1, r.e2);
        ASSERT_TRUE(is_stable(sr));
        for (double u1 : {0.05, 0.25, 0.5, 0.77, 0.99}) {
            DirectionSample s = sample_spherical_rectangle(sr, u1, 1.0);
            double x = parameters(r, s.point).x;
            Rect sub{r.corner, x * r.e1, r.e2};
            EXPECT_NEAR(eval_polygon_solid_angle(quad(sub)), u1 * sr.solid_angle, 1e-12);
        }
    }
}

TEST(SphericalRectangle, SamplesLieOnTheLightAndFollowTheSolidAngle) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const Rect& r : random_rects(6, 2)) {
        dvec3 o(0.0);
        auto sr = make_spherical_rectangle(o, r.corner, r.e1, r.e2);
        // Cell solid angles of a 3 × 3 split of the light.
        std::array<double, 9> cell{};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                Rect c{r.corner + (i / 3.0) * r.e1 + (j / 3.0) * r.e2, r.e1 / 3.0, r.e2 / 3.0};
                cell[3 * i + j] = eval_polygon_solid_angle(quad(c)) / sr.solid_angle;
            }
        std::array<int, 9> count{};
        const int n = 20000;
        double scale = std::max(glm::length(r.e1), glm::length(r.e2));
        for (int k = 0; k < n; ++k) {
            DirectionSample s = sample_spherical_rectangle(sr, u(rng), u(rng));
            ASSERT_NEAR(s.pdf, 1.0 / sr.solid_angle, 1e-12 / sr.solid_angle);
            glm::dvec2 st = parameters(r, s.point);
            ASSERT_LE(plane_distance(r, s.point), 1e-12 * scale);
            ASSERT_GE(st.x, -1e-12);
            ASSERT_LE(st.x, 1 + 1e-12);
            ASSERT_GE(st.y, -1e-12);
            ASSERT_LE(st.y, 1 + 1e-12);
            ASSERT_NEAR(glm::length(s.direction), 1.0, 1e-12);
            int i = std::min(2, static_cast<int>(st.x * 3)), j = std::min(2, static_cast<int>(st.y * 3));
            ++count[3 * std::max(0, i) + std::max(0, j)];
        }
        for (int c = 0; c < 9; ++c) {
            double sigma = std::sqrt(n * cell[c] * (1 - cell[c]));
            EXPECT_NEAR(count[c], n * cell[c], 4 * sigma + 1) << "cell " << c;
        }
    }
}

TEST(SphericalRectangle, EstimatorsMatchAnalyticIntegrals) {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const Rect& r : random_rects(10, 3)) {
        dvec3 o(0.0), n = glm::normalize(r.corner + 0.5 * r.e1 + 0.5 * r.e2 + dvec3(0.3, -0.5, 0.2));
        auto sr = make_spherical_rectangle(o, r.corner, r.e1, r.e2);
        Stats one, cosine;
        // 16000 samples: the largest standard error is 0.09% of the value.
        for (int k = 0; k < 16000; ++k) {
            DirectionSample s = sample_spherical_rectangle(sr, u(rng), u(rng));
            one.add(1.0 / s.pdf);
            cosine.add(std::max(0.0, glm::dot(n, s.direction)) / s.pdf);
        }
        // f = 1: every sample gives Ω.
        EXPECT_NEAR(one.mean(), eval_polygon_solid_angle(quad(r)), 1e-12);
        double lambert = eval_polygon_cosine(quad(r), n);
        EXPECT_LE(cosine.standard_error(), max_relative_error * lambert);
        EXPECT_NEAR(cosine.mean(), lambert, 4 * cosine.standard_error() + 1e-12);
    }
}

// Triangles: random, in front of the origin.
struct Tri {
    dvec3 v0, v1, v2;
};

std::vector<Tri> random_tris(int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> g(-1.5, 1.5);
    std::vector<Tri> out;
    while (static_cast<int>(out.size()) < count) {
        dvec3 c(g(rng), g(rng), g(rng));
        Tri t{c + dvec3(g(rng), g(rng), g(rng)), c + dvec3(g(rng), g(rng), g(rng)),
              c + dvec3(g(rng), g(rng), g(rng))};
        dvec3 n = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
        if (glm::length(n) < 0.1) continue;
        if (std::abs(glm::dot(glm::normalize(n), t.v0)) < 0.2) continue;
        auto st = make_spherical_triangle({0, 0, 0}, t.v0, t.v1, t.v2);
        if (!is_stable(st)) continue;
        out.push_back(t);
    }
    return out;
}

glm::dvec3 barycentric(const Tri& t, const dvec3& p) {
    dvec3 n = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
    double nn = glm::dot(n, n);
    double b0 = glm::dot(glm::cross(t.v1 - p, t.v2 - p), n) / nn;
    double b1 = glm::dot(glm::cross(t.v2 - p, t.v0 - p), n) / nn;
    return {b0, b1, 1 - b0 - b1};
}

TEST(SphericalTriangle, SolidAngleAndPredicate) {
    auto octant = make_spherical_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    EXPECT_NEAR(octant.solid_angle, pi / 2, 1e-14);
    EXPECT_NEAR(octant.alpha, pi / 2, 1e-14);
    EXPECT_TRUE(is_stable(octant));
    EXPECT_FALSE(is_stable(make_spherical_triangle({0, 0, 0}, {0, 0, 1e4}, {1, 0, 1e4}, {0, 1, 1e4})));
    EXPECT_FALSE(is_stable(make_spherical_triangle({0, 0, 0}, {-1, -1, 1e-6}, {2, -1, 1e-6}, {0, 2, 1e-6})));
    EXPECT_FALSE(is_stable(make_spherical_triangle({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0})));
}

TEST(SphericalTriangle, FirstCoordinateIsAreaPreserving) {
    // With u2 = 1 the sample is c', and triangle (v0, v1, c') subtends u1·Ω.
    for (const Tri& t : random_tris(20, 4)) {
        auto st = make_spherical_triangle({0, 0, 0}, t.v0, t.v1, t.v2);
        for (double u1 : {0.05, 0.25, 0.5, 0.77, 0.99}) {
            DirectionSample s = sample_spherical_triangle(st, u1, 1.0);
            std::array<dvec3, 3> sub = {t.v0, t.v1, s.point};
            EXPECT_NEAR(eval_polygon_solid_angle(sub), u1 * st.solid_angle, 1e-11);
        }
    }
}

TEST(SphericalTriangle, SamplesLieOnTheLightAndMatchLambert) {
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const Tri& t : random_tris(10, 6)) {
        auto st = make_spherical_triangle({0, 0, 0}, t.v0, t.v1, t.v2);
        dvec3 n = glm::normalize((t.v0 + t.v1 + t.v2) / 3.0 + dvec3(0.4, 0.2, -0.3));
        Stats one, cosine;
        // 40000 samples: the largest standard error is 0.12% of the value.
        for (int k = 0; k < 40000; ++k) {
            DirectionSample s = sample_spherical_triangle(st, u(rng), u(rng));
            ASSERT_GT(s.pdf, 0.0);
            dvec3 b = barycentric(t, s.point);
            ASSERT_GE(std::min({b.x, b.y, b.z}), -1e-10);
            dvec3 nt = glm::normalize(glm::cross(t.v1 - t.v0, t.v2 - t.v0));
            ASSERT_NEAR(glm::dot(nt, s.point - t.v0), 0.0, 1e-12);
            ASSERT_NEAR(glm::length(s.point), s.distance, 1e-12);
            one.add(1.0 / s.pdf);
            cosine.add(std::max(0.0, glm::dot(n, s.direction)) / s.pdf);
        }
        std::array<dvec3, 3> v = {t.v0, t.v1, t.v2};
        EXPECT_NEAR(one.mean(), eval_polygon_solid_angle(v), 1e-12);
        const double lambert = eval_polygon_cosine(v, n);
        EXPECT_LE(cosine.standard_error(), max_relative_error * lambert);
        EXPECT_NEAR(cosine.mean(), lambert, 4 * cosine.standard_error() + 1e-12);
    }
}

TEST(SphericalTriangle, SubTriangleFrequencies) {
    // Split at the midpoint of v1 v2: each half must receive its share of Ω.
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const Tri& t : random_tris(5, 7)) {
        auto st = make_spherical_triangle({0, 0, 0}, t.v0, t.v1, t.v2);
        dvec3 m = 0.5 * (t.v1 + t.v2);
        std::array<dvec3, 3> half = {t.v0, t.v1, m};
        double share = eval_polygon_solid_angle(half) / st.solid_angle;
        const int n = 20000;
        int hits = 0;
        for (int k = 0; k < n; ++k) {
            dvec3 b = barycentric(t, sample_spherical_triangle(st, u(rng), u(rng)).point);
            hits += b.y > b.z;  // the v1 side of the median
        }
        EXPECT_NEAR(hits, n * share, 4 * std::sqrt(n * share * (1 - share)) + 1);
    }
}

// Area sampling: ∫ max(0, n·ω) dω estimated with the converted pdf.
double estimate_error_in_sigmas(const std::function<AreaSample(double, double)>& sample,
                                const dvec3& origin, const dvec3& n, double expected,
                                const std::function<bool(const dvec3&)>& on_light) {
    std::mt19937_64 rng(77);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Stats est;
    // 200000 samples: the largest standard error (the disk's) is 0.14% of the value.
    for (int k = 0; k < 200000; ++k) {
        DirectionSample s = to_solid_angle(sample(u(rng), u(rng)), origin);
        EXPECT_TRUE(on_light(s.point));
        EXPECT_GT(s.pdf, 0.0);
        est.add(std::max(0.0, glm::dot(n, s.direction)) / s.pdf);
    }
    EXPECT_LE(est.standard_error(), max_relative_error * expected);
    return std::abs(est.mean() - expected) / est.standard_error();
}

TEST(AreaSampling, ParallelogramTriangleDisk) {
    dvec3 o(0.1, -0.2, 0.05), n = glm::normalize(dvec3(0.2, 0.1, 1.0));
    // A sheared parallelogram: not for Ureña's map, fine by area.
    dvec3 c(-0.5, -0.3, 1.2), e1(1.1, 0.2, 0.1), e2(0.5, 0.9, -0.2);
    std::array<dvec3, 4> pg = {c - o, c + e1 - o, c + e1 + e2 - o, c + e2 - o};
    EXPECT_LT(estimate_error_in_sigmas(
                  [&](double a, double b) { return sample_parallelogram(c, e1, e2, a, b); }, o, n,
                  eval_polygon_cosine(pg, n),
                  [&](const dvec3& p) {
                      Rect r{c, e1, e2};
                      glm::dvec2 st = parameters(r, p);
                      return plane_distance(r, p) < 1e-12 && st.x >= -1e-12 && st.x <= 1 + 1e-12 &&
                             st.y >= -1e-12 && st.y <= 1 + 1e-12;
                  }),
              4.0);
    Tri t{{-0.7, 0.1, 0.9}, {0.8, -0.4, 1.4}, {0.1, 0.9, 0.6}};
    std::array<dvec3, 3> tv = {t.v0 - o, t.v1 - o, t.v2 - o};
    EXPECT_LT(estimate_error_in_sigmas(
                  [&](double a, double b) { return sample_triangle(t.v0, t.v1, t.v2, a, b); }, o,
                  n, eval_polygon_cosine(tv, n),
                  [&](const dvec3& p) {
                      dvec3 b = barycentric(t, p);
                      return std::min({b.x, b.y, b.z}) >= -1e-12;
                  }),
              4.0);
    // A disk of radius R at height h facing the point on its axis:
    // ∫ cos dω = π R² / (h² + R²).
    double R = 0.8, h = 0.6;
    dvec3 axis = glm::normalize(dvec3(0.3, -0.2, 1.0));
    dvec3 centre = o + h * axis;
    EXPECT_LT(estimate_error_in_sigmas(
                  [&](double a, double b) { return sample_disk(centre, -axis, R, a, b); }, o, axis,
                  pi * R * R / (h * h + R * R),
                  [&](const dvec3& p) {
                      return std::abs(glm::dot(axis, p - centre)) < 1e-12 &&
                             glm::length(p - centre) <= R * (1 + 1e-12);
                  }),
              4.0);
}

TEST(AreaSampling, PdfConversion) {
    AreaSample a{{0, 0, 2}, {0, 0, -1}, 0.25};
    DirectionSample s = to_solid_angle(a, {0, 0, 0});
    EXPECT_DOUBLE_EQ(s.pdf, 0.25 * 4.0);
    EXPECT_DOUBLE_EQ(s.distance, 2.0);
    AreaSample tilted{{0, 0, 2}, glm::normalize(dvec3(1, 0, 1)), 0.25};
    EXPECT_NEAR(to_solid_angle(tilted, {0, 0, 0}).pdf, 0.25 * 4.0 * std::sqrt(2.0), 1e-12);
    // Edge-on and degenerate: no sample.
    AreaSample edge_on{{0, 0, 2}, {1, 0, 0}, 0.25};
    EXPECT_EQ(to_solid_angle(edge_on, {0, 0, 0}).pdf, 0.0);
    EXPECT_EQ(to_solid_angle(a, {0, 0, 2}).pdf, 0.0);
    // Concentric disk map: the square's centre is the disk's centre, corners reach the rim.
    EXPECT_NEAR(glm::length(sample_disk({0, 0, 0}, {0, 0, 1}, 2.0, 0.5, 0.5).point), 0.0, 1e-15);
    EXPECT_NEAR(glm::length(sample_disk({0, 0, 0}, {0, 0, 1}, 2.0, 1.0, 0.5).point), 2.0, 1e-15);
}

}  // namespace
}  // namespace glanz
