// The exact diffuse integral of a quad light at a packet's lanes against
// exact_cosine at each lane alone, which polygon_integral_test.cpp holds to
// the closed forms, over random lights, points and normals that take both
// of its paths, and the hard cases one by one. A polygon clipped by the
// tangent plane, or degenerate, is exact_cosine's own: the same bits. The
// others differ only by the arc lengths' arctangent (core/atan2_lanes.h),
// each within 4 ulp of the angle, ≤ π: Lambert's half sum of Θ (n·Γ), with
// |n·Γ| ≤ 1 and ΣΘ ≤ 2π for a convex quad, moves by at most 4·2π·2⁻⁵² / 2,
// doubled here for the scalar atan2's own rounding.
#include "lighting/emitter_shapes.h"
#include "lighting/quad_cosine_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <string>

namespace glanz {
namespace {

using glm::dvec3;
constexpr int W = packet_width;

struct Lanes {
    dvec3 p[W], n[W];
    bool want[W];
};

constexpr double tolerance = 8.0 * 3.141592653589793 * 0x1p-52;

// Whether some corner of q is below the tangent plane at p: clip's case.
bool clipped(const QuadEmitter& q, const dvec3& p, const dvec3& n) {
    const dvec3 v[4] = {q.corner, q.corner + q.edge1, q.corner + q.edge1 + q.edge2, q.corner + q.edge2};
    bool below = false;
    for (const dvec3& c : v) below = below || glm::dot(n, c - p) < 0.0;
    return below;
}

// The lanes' results against exact_cosine's; a lane not wanted must be 0.
void expect_same(const QuadEmitter& q, bool two_sided, const Lanes& l) {
    double out[W];
    exact_cosine_lanes(q, two_sided, l.p, l.n, l.want, out);
    for (int i = 0; i < W; ++i) {
        const double expected = l.want[i] ? exact_cosine(q, two_sided, l.p[i], l.n[i]) : 0.0;
        const auto where = [&] {
            return "lane " + std::to_string(i) + ", p (" + std::to_string(l.p[i].x) + ", " + std::to_string(l.p[i].y) +
                   ", " + std::to_string(l.p[i].z) + ")";
        };
        if (!l.want[i] || clipped(q, l.p[i], l.n[i]))
            EXPECT_EQ(std::bit_cast<std::uint64_t>(out[i]), std::bit_cast<std::uint64_t>(expected))
                << where() << ": " << out[i] << " against " << expected;
        else
            EXPECT_NEAR(out[i], expected, tolerance) << where();
    }
}

dvec3 unit(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    for (;;) {
        const dvec3 v(g(rng), g(rng), g(rng));
        if (glm::length(v) > 1e-3) return glm::normalize(v);
    }
}

TEST(QuadCosineLanes, AgreesWithOnePointAtATime) {
    std::mt19937_64 rng(20261224);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int clipped_lanes = 0, facing_away = 0, whole = 0;
    for (int round = 0; round < 400; ++round) {
        // Near lights of size 0.1–3, and far ones: 0.2 at about 30.
        const bool far = round % 4 == 0;
        QuadEmitter q;
        const double size = far ? 0.2 : 0.1 + 1.5 * (u(rng) + 1.0);
        q.corner = far ? dvec3(u(rng), 30.0 + u(rng), u(rng)) : dvec3(u(rng), 1.0 + u(rng), u(rng));
        q.edge1 = size * unit(rng);
        q.edge2 = size * (0.2 + std::abs(u(rng))) * glm::normalize(glm::cross(q.edge1, unit(rng)));
        const bool two_sided = round % 3 == 0;
        const dvec3 front = glm::normalize(glm::cross(q.edge1, q.edge2));
        Lanes l;
        for (int i = 0; i < W; ++i) {
            l.p[i] = dvec3(2.0 * u(rng), u(rng), 2.0 * u(rng));
            l.n[i] = unit(rng);
            l.want[i] = i % 7 != 3;
            if (!l.want[i]) continue;
            if (!two_sided && !(glm::dot(front, l.p[i] - q.corner) > 0.0)) {
                ++facing_away;
                continue;
            }
            ++(clipped(q, l.p[i], l.n[i]) ? clipped_lanes : whole);
        }
        expect_same(q, two_sided, l);
    }
    // Both paths, and the one-sided light seen from behind, are taken often.
    EXPECT_GT(clipped_lanes, 1000);
    EXPECT_GT(whole, 1000);
    EXPECT_GT(facing_away, 300);
}

TEST(QuadCosineLanes, AgreesInTheHardCases) {
    QuadEmitter q;
    q.corner = dvec3(-0.5, 1.0, -0.5);
    q.edge1 = dvec3(1.0, 0.0, 0.0);
    q.edge2 = dvec3(0.0, 0.0, 1.0);
    const dvec3 down(0.0, -1.0, 0.0), up(0.0, 1.0, 0.0);
    Lanes l;
    const dvec3 points[W] = {
        dvec3(0.0, 0.0, 0.0),          // under the centre
        dvec3(0.2, 1.0, 0.1),          // in the light's plane, inside it: degenerate
        dvec3(3.0, 1.0, 0.0),          // in its plane, outside it
        q.corner,                      // at a corner: one vertex at the origin
        q.corner + 0.5 * q.edge1,      // on an edge
        dvec3(0.0, 1.0 - 1e-13, 0.0),  // just under the plane: degenerate by the 1e-12 bound
        dvec3(0.0, 1.0 - 1e-9, 0.0),   // just under it, not degenerate
        dvec3(0.0, 2.0, 0.0),          // above: behind a one-sided light
        dvec3(5.0, 0.999, 0.0),        // grazing, far to the side
        dvec3(0.0, -1e6, 0.0),         // a million below: a tiny solid angle
        dvec3(0.5, 0.0, 0.0),          // the tangent plane through two corners (n below)
        dvec3(0.0, 0.0, 0.0), dvec3(0.0, 0.0, 0.0), dvec3(0.0, 0.0, 0.0), dvec3(0.0, 0.0, 0.0),
        dvec3(0.0, 0.0, 0.0),
    };
    for (int i = 0; i < W; ++i) {
        l.p[i] = points[i];
        l.n[i] = up;
        l.want[i] = true;
    }
    l.n[10] = glm::normalize(dvec3(-1.0, 0.0, 0.0));  // x = 0.5 plane: two corners on it, two above
    l.n[11] = glm::normalize(dvec3(1.0, 1.0, 0.0));   // tilted: clipped
    l.n[12] = down;                                   // the light wholly below the tangent plane
    l.n[13] = glm::normalize(dvec3(0.0, 1.0, 1e-300));
    l.n[14] = dvec3(1.0, 0.0, 0.0);  // tangent plane through the light's centre line
    l.want[15] = false;
    for (bool two_sided : {false, true}) expect_same(q, two_sided, l);
}

}  // namespace
}  // namespace glanz
