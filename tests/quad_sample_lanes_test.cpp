// A quad light's samples for a packet's lanes at once against sample() at
// each lane alone, which spherical_sampling_test.cpp and
// area_sample_weight_test.cpp hold to the maps' geometry and weights: the
// same bits in every field, for rectangles and sheared parallelograms,
// lanes by solid angle and by area mixed, every number of wanted lanes
// (each path of sample_lanes), and the hard cases: a point in the light's
// plane, a corner of the light as the point, a far tiny light.
#include "lighting/emitter_shapes.h"
#include "lighting/quad_sample_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <string>

namespace glanz {
namespace {

using glm::dvec3;
constexpr int W = packet_width;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same_bits(const Direction& a, const Direction& b, const std::string& where) {
    EXPECT_EQ(bits(a.weight), bits(b.weight)) << where << ": weight " << a.weight << " against " << b.weight;
    if (!(b.weight > 0.0)) return;  // no sample: the caller reads the weight only
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(bits(a.point[c]), bits(b.point[c])) << where << ": point[" << c << "]";
        EXPECT_EQ(bits(a.direction[c]), bits(b.direction[c])) << where << ": direction[" << c << "]";
        EXPECT_EQ(bits(a.light_normal[c]), bits(b.light_normal[c])) << where << ": light_normal[" << c << "]";
    }
}

dvec3 unit(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    for (;;) {
        const dvec3 v(g(rng), g(rng), g(rng));
        if (glm::length(v) > 1e-3) return glm::normalize(v);
    }
}

// Samples of every wanted lane, for all lanes at once and one at a time; a
// lane not wanted keeps what out held.
struct Round {
    QuadEmitter q;
    dvec3 p[W];
    bool by_solid_angle[W], use[W], want[W];
};

// Returns how many wanted lanes sampled the spherical rectangle.
int check(const Round& r, std::mt19937_64& rng, const std::string& what) {
    QuadSampler s[W];
    for (int i = 0; i < W; ++i)
        if (r.use[i]) s[i] = make_sampler(r.q, r.p[i], r.by_solid_angle[i]);
    const QuadSamplerLanes lanes = make_sampler_lanes(r.q, s, r.use);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    int rects = 0;
    for (int k = 0; k < 8; ++k) {
        double u1[W], u2[W];
        for (int i = 0; i < W; ++i) {
            // Also the ends of the unit square, where the maps clamp.
            u1[i] = k == 0 ? 0.0 : k == 1 ? std::nextafter(1.0, 0.0) : u01(rng);
            u2[i] = k == 0 ? 0.0 : k == 1 ? std::nextafter(1.0, 0.0) : u01(rng);
        }
        Direction out[W];
        const Direction marker{dvec3(7.0), dvec3(7.0), dvec3(7.0), 7.0};
        for (Direction& d : out) d = marker;
        sample_lanes(lanes, u1, u2, r.want, out);
        for (int i = 0; i < W; ++i) {
            const std::string where = what + ", sample " + std::to_string(k) + ", lane " + std::to_string(i);
            if (!r.want[i]) {
                expect_same_bits(out[i], marker, where + " (not wanted)");
                continue;
            }
            rects += s[i].rect_ok;
            expect_same_bits(out[i], sample(s[i], u1[i], u2[i]), where);
        }
    }
    return rects;
}

TEST(QuadSampleLanes, SameBitsAsOneLaneAtATime) {
    std::mt19937_64 rng(20261224);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int rect_samples = 0, area_samples = 0;
    for (int round = 0; round < 600; ++round) {
        Round r;
        const bool far = round % 5 == 0, sheared = round % 7 == 3;
        const double size = far ? 0.2 : 0.1 + 1.5 * (u(rng) + 1.0);
        r.q.corner = far ? dvec3(u(rng), 30.0 + u(rng), u(rng)) : dvec3(u(rng), 1.0 + u(rng), u(rng));
        r.q.edge1 = size * unit(rng);
        const dvec3 side = glm::normalize(glm::cross(r.q.edge1, unit(rng)));
        r.q.edge2 = size * (0.2 + std::abs(u(rng))) * (sheared ? glm::normalize(side + 0.3 * r.q.edge1 / size) : side);
        // 0 to 16 wanted lanes: each of sample_lanes's paths.
        const int wanted = round % (W + 1);
        for (int i = 0; i < W; ++i) {
            r.p[i] = dvec3(2.0 * u(rng), u(rng) - 0.5, 2.0 * u(rng));
            r.by_solid_angle[i] = (round + i) % 4 != 0;
            r.use[i] = i < wanted || (round + i) % 3 == 0;
            r.want[i] = i < wanted;
            r.use[i] = r.use[i] || r.want[i];
        }
        const int rects = check(r, rng, "round " + std::to_string(round));
        rect_samples += rects;
        area_samples += 8 * wanted - rects;
    }
    // Both maps were taken, many times each.
    EXPECT_GT(rect_samples, 10000);
    EXPECT_GT(area_samples, 5000);
}

TEST(QuadSampleLanes, HardCasesSameBits) {
    std::mt19937_64 rng(7);
    Round r;
    r.q.corner = dvec3(-0.5, 1.0, -0.5);
    r.q.edge1 = dvec3(1.0, 0.0, 0.0);
    r.q.edge2 = dvec3(0.0, 0.0, 1.0);
    const dvec3 hard[] = {
        dvec3(0.2, 1.0, 0.1),             // in the light's plane, on it
        dvec3(3.0, 1.0, 0.0),             // in its plane, beside it
        r.q.corner,                       // a corner: by area, a point at distance 0
        r.q.corner + r.q.edge1,           // another
        dvec3(0.0, 1.0 - 1e-12, 0.0),     // a hair below its centre
        dvec3(0.0, 1.0 + 1e-9, 0.0),      // a hair behind it
        dvec3(0.0, -1e6, 0.0),            // so far that the map is unstable
        dvec3(1e-300, 0.999, -1e-300),    // tiny coordinates
    };
    for (bool by_solid_angle : {true, false}) {
        for (int i = 0; i < W; ++i) {
            r.p[i] = hard[i % std::size(hard)];
            r.by_solid_angle[i] = by_solid_angle;
            r.use[i] = r.want[i] = true;
        }
        check(r, rng, by_solid_angle ? "by solid angle" : "by area");
        // The same with a few lanes only: one at a time.
        for (int i = 0; i < W; ++i) r.want[i] = i % 6 == 0;
        check(r, rng, by_solid_angle ? "three lanes, by solid angle" : "three lanes, by area");
    }
}

}  // namespace
}  // namespace glanz
