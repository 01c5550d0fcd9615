// The samplers' shortcuts (emitter_shapes.h, spherical_sampling.h) against
// the long way they replace, as identities that hold to rounding:
//   - a sample's weight times its direction's length is 1 / pdf of
//     to_solid_angle, for every shape sampled by area, and the weight is Ω
//     for a spherical rectangle, whose direction is unit;
//   - the spherical rectangle's corner angles, formed from the frame's
//     coordinates without normals, sum to 2π + Ω (Girard), and b0² + c0² = 1;
//   - a spherical rectangle's sample lies on the light along its direction.
#include "lighting/emitter_shapes.h"

#include "lighting/polygon_integral.h"
#include "lighting/spherical_sampling.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

using namespace glanz;
using glm::dvec3;

namespace {

// Points around a light, some close to its plane, none on it.
std::vector<dvec3> points_around(unsigned seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> g(-3.0, 3.0);
    std::vector<dvec3> out;
    while (int(out.size()) < count) {
        const dvec3 p(g(rng), g(rng), g(rng));
        if (std::abs(p.z - 1.0) > 1e-3) out.push_back(p);
    }
    return out;
}

// A rectangle at z = 1, not axis-aligned, and a sheared parallelogram.
const QuadEmitter rectangle{{-0.4, -0.3, 1.0}, {0.9, 0.3, 0.0}, {-0.2, 0.6, 0.0}};
const QuadEmitter sheared{{-0.4, -0.3, 1.0}, {0.9, 0.3, 0.0}, {0.1, 0.6, 0.0}};

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

TEST(AreaSampleWeight, AreaMapWeightIsTheReciprocalOfToSolidAnglesPdf) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const QuadEmitter& q : {rectangle, sheared}) {
        for (const dvec3& p : points_around(1, 200)) {
            const QuadSampler s = make_sampler(q, p, false);
            for (int k = 0; k < 8; ++k) {
                const double u1 = u(rng), u2 = u(rng);
                const Direction d = sample(s, u1, u2);
                const DirectionSample ref = to_solid_angle(sample_parallelogram(q.corner, q.edge1, q.edge2, u1, u2), p);
                ASSERT_GT(ref.pdf, 0.0);
                // The direction need not be unit; weight · |direction| is 1 / pdf.
                EXPECT_LT(relative(d.weight * glm::length(d.direction), 1.0 / ref.pdf), 1e-13);
                EXPECT_LT(glm::length(glm::normalize(d.direction) - ref.direction), 1e-15);
                EXPECT_EQ(d.point, ref.point);
            }
        }
    }
}

TEST(AreaSampleWeight, DiskAndTriangleWeightsAreTheReciprocalOfTheirPdfs) {
    const DiskEmitter disk{{0.2, 0.1, 1.0}, {0, 0, -1}, 0.7, {}};
    const TriangleEmitter tri{{{-0.5, -0.5, 1.0}, {0.7, -0.2, 1.0}, {0.1, 0.8, 1.0}}};
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const dvec3& p : points_around(2, 200)) {
        const DiskSampler ds = make_sampler(disk, p, false);
        const TriangleSampler ts = make_sampler(tri, p, false);  // by area
        for (int k = 0; k < 8; ++k) {
            const double u1 = u(rng), u2 = u(rng);
            const DirectionSample rd = to_solid_angle(sample_disk(disk.center, disk.normal, disk.radius, u1, u2), p);
            const Direction dd = sample(ds, u1, u2);
            EXPECT_LT(relative(dd.weight * glm::length(dd.direction), 1.0 / rd.pdf), 1e-13);
            const AreaTriangle& t = tri.triangle;
            const DirectionSample rt = to_solid_angle(sample_triangle(t.v0, t.v1, t.v2, u1, u2), p);
            const Direction dt = sample(ts, u1, u2);
            EXPECT_LT(relative(dt.weight * glm::length(dt.direction), 1.0 / rt.pdf), 1e-13);
        }
    }
}

TEST(AreaSampleWeight, SphericalRectangleAnglesSumToTheSolidAngle) {
    int stable = 0;
    for (const dvec3& p : points_around(5, 400)) {
        const SphericalRectangle r = make_spherical_rectangle(p, rectangle.corner, rectangle.edge1, rectangle.edge2);
        ASSERT_TRUE(r.rectangular);
        if (!is_stable(r)) continue;
        ++stable;
        // Girard: the angles' excess over 2π is the area, which
        // eval_polygon_solid_angle finds by another way (Van Oosterom-Strackee).
        EXPECT_NEAR(r.angle_sum, r.solid_angle, 1e-13 * (1.0 + r.solid_angle));
        EXPECT_NEAR(r.b0 * r.b0 + r.c0_sq, 1.0, 1e-15);
        // The sample map's ends: u1 = 0 is the edge x = x0, u1 → 1 the edge x1.
        const DirectionSample lo = sample_spherical_rectangle(r, 0.0, 0.5);
        const DirectionSample hi = sample_spherical_rectangle(r, 1.0 - 0x1p-40, 0.5);
        const double size = glm::length(rectangle.edge1);
        EXPECT_NEAR(glm::dot(lo.point - rectangle.corner, r.x), 0.0, 1e-9 * size);
        EXPECT_NEAR(glm::dot(hi.point - rectangle.corner, r.x), size, 1e-9 * size);
    }
    EXPECT_GT(stable, 300);
}

TEST(AreaSampleWeight, SphericalRectangleSamplesLieOnTheLightAlongTheirDirection) {
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const dvec3 n = glm::normalize(glm::cross(rectangle.edge1, rectangle.edge2));
    for (const dvec3& p : points_around(7, 100)) {
        const QuadSampler s = make_sampler(rectangle, p, true);
        if (!s.rect_ok) continue;
        for (int k = 0; k < 8; ++k) {
            const Direction d = sample(s, u(rng), u(rng));
            ASSERT_GT(d.weight, 0.0);
            EXPECT_EQ(d.weight, s.rect.solid_angle);
            EXPECT_NEAR(glm::length(d.direction), 1.0, 1e-15);
            EXPECT_NEAR(glm::dot(d.point - rectangle.corner, n), 0.0, 1e-12);
            const dvec3 v = d.point - p;
            EXPECT_LT(glm::length(v / glm::length(v) - d.direction), 1e-13);
        }
    }
}

}  // namespace
