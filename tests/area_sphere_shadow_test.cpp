// The exact sphere's tests (accel/sphere_intersect.h): the quick rejection
// of rays whose line passes outside the sphere, in the hit and in the
// shadow-ray test, must never change the answer of the full test.
#include "accel/sphere_intersect.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

using namespace glanz;

namespace {

// A small deterministic generator, so that the rays are the same every run.
struct Lcg {
    std::uint64_t state;
    double next() {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double(state >> 11) * 0x1p-53;
    }
};

}  // namespace

TEST(AreaSphereShadow, QuickRejectionKeepsTheFullTestsAnswersAtTheRim) {
    // Rays whose line passes the centre at r·(1 + δ), δ from −1e-3 to 1e-3
    // on a log scale down to 1e-13 (far inside the quick test's margin, and
    // outside it), from origins near and far, towards and away from the sphere.
    Lcg rng{12345};
    int hits = 0, misses = 0;
    for (const Sphere& s : {Sphere{vec3(0.f, 1.f, 0.f), 1.f}, Sphere{vec3(0.3f, 0.8f, 0.2f), 0.5f},
                            Sphere{vec3(1000.f, -2000.f, 500.f), 0.01f}}) {
        for (int k = 0; k < 20000; ++k) {
            // A unit direction and a unit vector perpendicular to it.
            const double z = 2 * rng.next() - 1, phi = 6.283185307179586 * rng.next();
            const dvec3 u(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
            const dvec3 a = std::abs(u.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
            const dvec3 side = glm::normalize(glm::cross(u, a));
            const double sign = rng.next() < 0.5 ? -1 : 1;
            const double delta = sign * std::pow(10.0, -13 + 10 * rng.next());
            const double along = (rng.next() - 0.5) * 20 * s.radius;  // origin before or past the closest point
            const dvec3 o = dvec3(s.center) + side * (double(s.radius) * (1 + delta)) - u * along;
            const vec3 d = vec3(u) * float(0.5 + rng.next());  // not always unit
            const float tnear = rng.next() < 0.5 ? 0.f : 1e-4f, tfar = float(40 * s.radius * rng.next());
            vec3 normal, full_normal;
            const float t = intersect_sphere(s, vec3(o), d, tnear, tfar, normal);
            const float full = sphere_hit(s, vec3(o), d, tnear, tfar, &full_normal);
            const bool hit = full >= 0;
            EXPECT_EQ(std::bit_cast<std::uint32_t>(t), std::bit_cast<std::uint32_t>(full)) << "delta " << delta << " ray " << k;
            if (hit) {
                EXPECT_EQ(normal, full_normal) << "delta " << delta << " ray " << k;
            }
            EXPECT_EQ(occludes_sphere(s, vec3(o), d, tnear, tfar), hit) << "delta " << delta << " ray " << k;
            (hit ? hits : misses) += 1;
        }
    }
    // Both answers occur often (the test would be empty otherwise).
    EXPECT_GT(hits, 10000);
    EXPECT_GT(misses, 10000);
}

TEST(AreaSphereShadow, ClearMissesAndHits) {
    const Sphere s{vec3(0.f, 1.f, 0.f), 1.f};
    vec3 n;
    // Straight through the centre: blocked within the segment, not beyond it.
    EXPECT_TRUE(occludes_sphere(s, vec3(0.f, 5.f, 0.f), vec3(0, -1, 0), 0.f, 10.f));
    EXPECT_FALSE(occludes_sphere(s, vec3(0.f, 5.f, 0.f), vec3(0, -1, 0), 0.f, 2.9f));
    EXPECT_GE(intersect_sphere(s, vec3(0.f, 5.f, 0.f), vec3(0, -1, 0), 0.f, 10.f, n), 0.f);
    // Passing 1.5 from the centre, and a zero direction.
    EXPECT_FALSE(occludes_sphere(s, vec3(1.5f, 5.f, 0.f), vec3(0, -1, 0), 0.f, 10.f));
    EXPECT_FALSE(occludes_sphere(s, vec3(0.f, 5.f, 0.f), vec3(0.f), 0.f, 10.f));
}
