// The emitters' outlines for the adaptive estimator's probes: the point at
// t lies on the outline at length t·L from its first vertex, and the
// packet's lanes get exactly the bits of a walk to that length one lane
// at a time by binary search, for a quad, a triangle and a disk's 84-gon,
// at the vertices, between them and next to the end.
#include "lighting/emitter_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <string>

namespace glanz {
namespace {

using glm::dvec3;
constexpr int W = packet_width;

// One lane's point, by binary search over the lengths.
dvec3 point_by_search(const Outline& o, double t) {
    const double s = t * o.at[o.size];
    const int i = int(std::upper_bound(o.at.begin() + 1, o.at.begin() + o.size, s) - (o.at.begin() + 1));
    const double len = o.at[i + 1] - o.at[i];
    const dvec3 next = o.v[(i + 1) % o.size];
    return o.v[i] + (next - o.v[i]) * std::clamp(len > 0.0 ? (s - o.at[i]) / len : 0.0, 0.0, 1.0);
}

// The length along the outline from v[0] to p, found by the edge that p
// is on (distance below tol), or -1.
double length_to(const Outline& o, const dvec3& p, double tol) {
    double walked = 0.0;
    for (int i = 0; i < o.size; ++i) {
        const dvec3 a = o.v[i], b = o.v[(i + 1) % o.size];
        const double len = glm::length(b - a);
        const double f = std::clamp(glm::dot(p - a, b - a) / (len * len), 0.0, 1.0);
        if (glm::length(a + f * (b - a) - p) <= tol) return walked + f * len;
        walked += len;
    }
    return -1.0;
}

void check(const Outline& o, const std::string& what) {
    ASSERT_GT(o.size, 2) << what;
    const double perimeter = o.at[o.size];
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int round = 0; round < 40; ++round) {
        double t[W];
        for (int k = 0; k < W; ++k) {
            // The vertices' own t, just beside them, 0, the last double
            // below 1, and random ones.
            const int vertex = (round * W + k) % o.size;
            const double at_vertex = o.at[vertex] / perimeter;
            t[k] = round == 0   ? at_vertex
                   : round == 1 ? std::nextafter(at_vertex, 0.0)
                   : round == 2 ? std::nextafter(at_vertex, 1.0)
                   : round == 3 ? (k % 2 ? 0.0 : std::nextafter(1.0, 0.0))
                                : u01(rng);
        }
        dvec3 p[W];
        o.points(t, p);
        for (int k = 0; k < W; ++k) {
            const std::string where = what + ", t " + std::to_string(t[k]);
            const dvec3 ref = point_by_search(o, t[k]);
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(std::bit_cast<std::uint64_t>(p[k][c]), std::bit_cast<std::uint64_t>(ref[c])) << where;
            const double along = length_to(o, p[k], 1e-12 * perimeter);
            // Next to the end, the point is next to v[0], at length ~0 or ~L.
            const double expected = t[k] * perimeter;
            EXPECT_NEAR(std::min(std::abs(along - expected), std::abs(along + perimeter - expected)), 0.0,
                        1e-12 * perimeter)
                << where;
        }
    }
}

TEST(Outline, PointsAtLengthAlongIt) {
    QuadEmitter q;
    q.corner = dvec3(-0.3, 2.0, 0.1);
    q.edge1 = dvec3(0.9, 0.0, 0.2);
    q.edge2 = dvec3(0.0, 0.0, -0.4);
    check(make_outline(q), "quad");

    TriangleEmitter tri;
    tri.triangle = {dvec3(0.0, 1.0, 0.0), dvec3(2.0, 1.0, 0.5), dvec3(0.3, 1.7, 1.0)};
    check(make_outline(tri), "triangle");

    AreaLightParams params;
    const AreaLight disk = make_disk_light(dvec3(0.5, 3.0, -1.0), glm::normalize(dvec3(0.2, -1.0, 0.1)), 0.7, params);
    const Outline disk_outline = make_outline(std::get<DiskEmitter>(disk.shape));
    EXPECT_EQ(disk_outline.size, disk_polygon_segments);
    check(disk_outline, "disk");
}

}  // namespace
}  // namespace glanz
