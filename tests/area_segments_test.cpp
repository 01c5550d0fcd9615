// The shadow segments towards points on an area light (AreaSegments,
// lighting/visibility.h): direction and length against the stated gap,
// computed here in double from its definition; the cases with nothing to
// trace; and each entry's bits independent of its place and of the count.
#include "lighting/visibility.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>

namespace glanz {
namespace {

using glm::dvec3;
constexpr int W = packet_width;

TEST(AreaSegments, StopShortOfThePointByTheGap) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    AreaSegments s;
    for (int round = 0; round < 200; ++round) {
        dvec3 point[W], normal[W];
        vec3 o[W];
        for (int i = 0; i < W; ++i) {
            point[i] = dvec3(u(rng), u(rng), u(rng));
            normal[i] = glm::normalize(dvec3(u(rng), u(rng), u(rng)));
            o[i] = vec3(float(u(rng)), float(u(rng)), float(u(rng)));
            s.set(i, point[i], normal[i], o[i]);
        }
        s.make(W);
        for (int i = 0; i < W; ++i) {
            const dvec3 v = point[i] - dvec3(o[i]);
            const double dist = glm::length(v);
            const double cos_light = std::abs(glm::dot(normal[i], v)) / dist;
            const double extent = std::max({std::abs(point[i].x), std::abs(point[i].y), std::abs(point[i].z)});
            const double gap = 1e-4 * dist + std::ldexp(extent, -18) / cos_light;
            const ShadowSegment seg = s.segment(i);
            EXPECT_NEAR(seg.tfar, dist - gap, 2.5e-7 * dist) << "entry " << i;
            EXPECT_LT(seg.tfar, dist);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(seg.dir[c], v[c] / dist, 1e-7) << "entry " << i;
            EXPECT_EQ(s.origin(i), o[i]);
        }
    }
}

TEST(AreaSegments, NothingToTraceFromThePointOrEdgeOn) {
    AreaSegments s;
    const dvec3 up(0.0, 1.0, 0.0);
    s.set(0, dvec3(0.5, 2.0, -0.25), up, vec3(0.5f, 2.0f, -0.25f));  // from the point itself
    s.set(1, dvec3(1.0, 2.0, 0.0), up, vec3(-1.0f, 2.0f, 0.0f));     // in the light's plane: edge-on
    s.make(2);
    for (int i = 0; i < 2; ++i) EXPECT_LE(s.segment(i).tfar, 0.f) << "entry " << i;
    EXPECT_EQ(s.segment(0).dir, vec3(0.f));
}

TEST(AreaSegments, AnEntrysBitsDoNotDependOnItsPlaceOrTheCount) {
    const dvec3 point(0.3, 1.99, -0.1), normal(0.0, -1.0, 0.0);
    const vec3 o(0.1f, 0.0f, 0.7f);
    AreaSegments one;
    one.set(0, point, normal, o);
    one.make(1);
    const ShadowSegment ref = one.segment(0);
    for (int n = 1; n <= W; ++n) {
        AreaSegments s;
        for (int i = 0; i < n; ++i) s.set(i, point + dvec3(0.01 * i, 0.0, 0.0), normal, o);
        s.set(n - 1, point, normal, o);
        s.make(n);
        const ShadowSegment seg = s.segment(n - 1);
        EXPECT_EQ(std::bit_cast<std::uint32_t>(seg.tfar), std::bit_cast<std::uint32_t>(ref.tfar)) << "n " << n;
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(std::bit_cast<std::uint32_t>(seg.dir[c]), std::bit_cast<std::uint32_t>(ref.dir[c])) << "n " << n;
    }
}

}  // namespace
}  // namespace glanz
