#include "core/sequence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

namespace glanz {
namespace {

// Every elementary interval [i/2^a, (i+1)/2^a) × [j/2^b, (j+1)/2^b) with
// a + b = k holds exactly one of the 2^k points.
bool is_net(const std::vector<glm::vec2>& pts, int k) {
    for (int a = 0; a <= k; ++a) {
        int b = k - a;
        std::vector<int> count(std::size_t(1) << k, 0);
        for (const glm::vec2& p : pts) {
            int i = static_cast<int>(std::floor(p.x * float(1 << a)));
            int j = static_cast<int>(std::floor(p.y * float(1 << b)));
            ++count[(std::size_t(i) << b) + std::size_t(j)];
        }
        for (int c : count)
            if (c != 1) return false;
    }
    return true;
}

TEST(Sequence, UnscrambledSobolValues) {
    // Dimension 0 is van der Corput: 0, 1/2, 1/4, 3/4, 1/8 ...
    EXPECT_EQ(sobol_bits(0, 0), 0u);
    EXPECT_EQ(sobol_bits(1, 0), 0x80000000u);
    EXPECT_EQ(sobol_bits(2, 0), 0x40000000u);
    EXPECT_EQ(sobol_bits(3, 0), 0xc0000000u);
    // Dimension 1, direction numbers 1/2, 3/4, 5/8: 0, 1/2, 3/4, 1/4, 5/8, 1/8, 3/8, 7/8.
    const double expected[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
    for (std::uint32_t i = 0; i < 8; ++i) EXPECT_EQ(sobol_bits(i, 1) * 0x1p-32, expected[i]);
    std::vector<glm::vec2> pts;
    for (std::uint32_t i = 0; i < 1024; ++i)
        pts.push_back({to_unit_float(sobol_bits(i, 0)), to_unit_float(sobol_bits(i, 1))});
    EXPECT_TRUE(is_net(pts, 10));
}

TEST(Sequence, SobolDimensionOneIsTheXorOfItsDirectionNumbers) {
    // The generator's recurrence v_j = v_{j-1} ^ (v_{j-1} >> 1), one bit at a
    // time, for indices with bits in every byte (the shuffled indices are
    // full 32-bit numbers): the tabulated dimension must agree to the bit.
    for (std::uint32_t k = 0; k < 20000; ++k) {
        const std::uint32_t index = k < 64 ? (1u << (k % 32)) | (k >= 32 ? 0x80000000u : 0u) : hash_u32(k);
        std::uint32_t expected = 0, v = 0x80000000u;
        for (std::uint32_t i = index; i != 0; i >>= 1, v ^= v >> 1)
            if (i & 1u) expected ^= v;
        ASSERT_EQ(sobol_bits(index, 1), expected) << "index " << index;
    }
}

TEST(Sequence, ScrambledSobolIsStratifiedForEveryPowerOfTwo) {
    for (std::uint32_t seed : {0u, 1u, 12345u, make_sequence_seed(77, 3)}) {
        for (int k = 0; k <= 10; ++k) {
            std::vector<glm::vec2> pts;
            for (std::uint32_t i = 0; i < (1u << k); ++i) pts.push_back(sample_sobol(i, seed));
            EXPECT_TRUE(is_net(pts, k)) << "seed " << seed << ", k " << k;
        }
    }
}

TEST(Sequence, OwenScrambleIsNested) {
    // Values sharing their top m bits still share them after scrambling, and
    // the map is a bijection (checked on the top 12 bits).
    std::uint32_t seed = 0xdeadbeefu;
    for (std::uint32_t x = 0; x < 4096; ++x) {
        std::uint32_t a = (x << 20) | hash_u32(x) >> 12, b = (x << 20) | hash_u32(x + 9999) >> 12;
        EXPECT_EQ(owen_scramble(a, seed) >> 20, owen_scramble(b, seed) >> 20);
    }
    std::set<std::uint32_t> top;
    for (std::uint32_t x = 0; x < 4096; ++x) top.insert(owen_scramble(x << 20, seed) >> 20);
    EXPECT_EQ(top.size(), 4096u);
    // The scramble is not the identity.
    int moved = 0;
    for (std::uint32_t x = 0; x < 256; ++x) moved += owen_scramble(x << 24, seed) != (x << 24);
    EXPECT_GT(moved, 200);
}

TEST(Sequence, SobolLanesAreTheScrambledSobolPointsToTheBit) {
    // Point `index` of many seeds at once, for counts that fill whole
    // vectors and counts that leave a remainder, at indices whose shuffle
    // reaches every byte of the dimension-1 table, against the point made
    // from its parts: the index shuffled by an Owen scramble, each
    // dimension's bits scrambled by their own seed (Burley 2020). The one-
    // point sample_sobol is the same lanes' code, with n = 1.
    for (int n : {16, 5, 1}) {
        std::vector<SobolScramble> s(static_cast<std::size_t>(n));
        std::vector<float> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
        for (std::uint32_t seed = 0; seed < 200; ++seed) {
            for (int i = 0; i < n; ++i) s[std::size_t(i)] = make_sobol_scramble(hash_combine(seed, std::uint32_t(i)));
            for (std::uint32_t index : {0u, 1u, 2u, 3u, 7u, 64u, 255u, 256u, 65537u, 0xfffffffeu, seed * 2654435761u}) {
                sample_sobol_lanes(index, s.data(), n, x.data(), y.data());
                for (int i = 0; i < n; ++i) {
                    const SobolScramble& si = s[std::size_t(i)];
                    const std::uint32_t shuffled = owen_scramble(index, si.shuffle);
                    const float px = to_unit_float(owen_scramble(sobol_bits(shuffled, 0), si.x));
                    const float py = to_unit_float(owen_scramble(sobol_bits(shuffled, 1), si.y));
                    ASSERT_EQ(x[std::size_t(i)], px) << "seed " << seed << ", index " << index << ", lane " << i;
                    ASSERT_EQ(y[std::size_t(i)], py) << "seed " << seed << ", index " << index << ", lane " << i;
                    const glm::vec2 one = sample_sobol(index, si);
                    ASSERT_EQ(one.x, px);
                    ASSERT_EQ(one.y, py);
                }
            }
        }
    }
}

TEST(Sequence, JitterLanesFillEachCellOfTheGridOnce) {
    // Sample `index` of a grid × grid stratification lies in cell
    // (index mod grid, (index div grid) mod grid), jittered there by the two
    // uniform numbers of (seed, index); the first grid² indices cover every
    // cell once. With grid 1 the point is the jitter itself, to the bit, at
    // every index (the uniform strategy's points).
    for (int n : {16, 5, 1}) {
        std::vector<std::uint32_t> seeds(static_cast<std::size_t>(n));
        std::vector<double> u1(static_cast<std::size_t>(n)), u2(static_cast<std::size_t>(n));
        for (std::uint32_t seed = 0; seed < 20; ++seed) {
            for (int i = 0; i < n; ++i) seeds[std::size_t(i)] = hash_combine(seed, std::uint32_t(i));
            for (int grid : {1, 2, 3, 7, 64}) {
                std::vector<int> hits(std::size_t(grid * grid), 0);
                for (std::uint32_t index = 0; index < std::uint32_t(grid * grid + 5); ++index) {
                    sample_jitter_lanes(index, grid, seeds.data(), n, u1.data(), u2.data());
                    const int cx = int(index) % grid, cy = int(index) / grid % grid;
                    for (int i = 0; i < n; ++i) {
                        const double x = u1[std::size_t(i)], y = u2[std::size_t(i)];
                        const float j1 = rng_uniform(seeds[std::size_t(i)], index, 0u);
                        const float j2 = rng_uniform(seeds[std::size_t(i)], index, 1u);
                        ASSERT_TRUE(x >= double(cx) / grid && x < double(cx + 1) / grid && y >= double(cy) / grid &&
                                    y < double(cy + 1) / grid)
                            << "grid " << grid << ", index " << index << ": (" << x << ", " << y << ")";
                        EXPECT_NEAR(x * grid - cx, j1, 1e-12);
                        EXPECT_NEAR(y * grid - cy, j2, 1e-12);
                        if (grid == 1) {
                            ASSERT_EQ(x, double(j1));
                            ASSERT_EQ(y, double(j2));
                        }
                        if (i == 0 && index < std::uint32_t(grid * grid)) ++hits[std::size_t(std::min(int(y * grid), grid - 1) * grid + std::min(int(x * grid), grid - 1))];
                    }
                }
                EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), grid * grid) << "grid " << grid;
            }
        }
    }
}

TEST(Sequence, ValuesInUnitIntervalNeverOne) {
    EXPECT_LT(to_unit_float(0xffffffffu), 1.0f);
    EXPECT_EQ(to_unit_float(0u), 0.0f);
    for (std::uint32_t i = 0; i < 20000; ++i) {
        std::uint32_t seed = hash_u32(i);
        for (glm::vec2 p : {sample_sobol(i, seed), sample_r2(i, seed),
                            sample_sequence(SequenceKind::random, i, seed)}) {
            ASSERT_GE(p.x, 0.0f);
            ASSERT_LT(p.x, 1.0f);
            ASSERT_GE(p.y, 0.0f);
            ASSERT_LT(p.y, 1.0f);
        }
        float r = rng_uniform(i, i * 7, i % 5);
        ASSERT_GE(r, 0.0f);
        ASSERT_LT(r, 1.0f);
    }
}

TEST(Sequence, DeterministicAndSeedDependent) {
    for (auto kind : {SequenceKind::sobol, SequenceKind::r2, SequenceKind::random}) {
        int same = 0;
        for (std::uint32_t i = 0; i < 256; ++i) {
            glm::vec2 p = sample_sequence(kind, i, make_sequence_seed(10, 0));
            EXPECT_EQ(p, sample_sequence(kind, i, make_sequence_seed(10, 0)));
            same += p == sample_sequence(kind, i, make_sequence_seed(11, 0));
            same += p == sample_sequence(kind, i, make_sequence_seed(10, 1));
        }
        EXPECT_EQ(same, 0);
    }
    EXPECT_NE(make_sequence_seed(1, 2), make_sequence_seed(2, 1));
    EXPECT_NE(rng_uniform(1, 2, 3), rng_uniform(1, 3, 2));
}

TEST(Sequence, R2IsAnAdditiveRecurrence) {
    // Consecutive points differ by (1/g, 1/g²) mod 1, g the plastic number.
    const double g = 1.32471795724474602596;
    std::uint32_t seed = make_sequence_seed(5, 0);
    for (std::uint32_t i = 0; i < 1000; ++i) {
        glm::vec2 a = sample_r2(i, seed), b = sample_r2(i + 1, seed);
        double dx = std::fmod(double(b.x) - a.x + 1.0, 1.0);
        double dy = std::fmod(double(b.y) - a.y + 1.0, 1.0);
        ASSERT_NEAR(dx, 1.0 / g, 1.2e-7);
        ASSERT_NEAR(dy, 1.0 / (g * g), 1.2e-7);
    }
}

TEST(Sequence, R2IsEvenlySpread) {
    // 4096 points in 8 × 8 cells: an i.i.d. sample would deviate by ~8 per
    // cell; R2's low discrepancy keeps every cell within 3 of 64.
    std::vector<int> count(64, 0);
    std::uint32_t seed = make_sequence_seed(99, 2);
    for (std::uint32_t i = 0; i < 4096; ++i) {
        glm::vec2 p = sample_r2(i, seed);
        ++count[std::size_t(p.x * 8) * 8 + std::size_t(p.y * 8)];
    }
    for (int c : count) EXPECT_NEAR(c, 64, 3);
}

TEST(Sequence, HashRngIsUniform) {
    // Mean within 4 standard errors and 16 bins within 4 binomial sigmas.
    const int n = 200000;
    double sum = 0;
    std::vector<int> bins(16, 0);
    for (int i = 0; i < n; ++i) {
        float r = rng_uniform(std::uint32_t(i % 1000), std::uint32_t(i / 1000), 2);
        sum += r;
        ++bins[std::size_t(r * 16)];
    }
    EXPECT_NEAR(sum / n, 0.5, 4 * std::sqrt(1.0 / 12.0 / n));
    double sigma = std::sqrt(n * (1.0 / 16) * (15.0 / 16));
    for (int b : bins) EXPECT_NEAR(b, n / 16.0, 4 * sigma);
    // Neighbouring dimensions are uncorrelated: |corr| < 4/sqrt(n).
    double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    for (int i = 0; i < n; ++i) {
        double x = rng_uniform(std::uint32_t(i), 0, 0), y = rng_uniform(std::uint32_t(i), 0, 1);
        sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
    }
    double cov = sxy / n - sx / n * sy / n;
    double corr = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_LT(std::abs(corr), 4.0 / std::sqrt(double(n)));
}

}  // namespace
}  // namespace glanz
