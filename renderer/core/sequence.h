#pragma once
// Deterministic sample sequences and a counter-based hash RNG.
//
// Nothing here has state: every value is a pure function of (pixel, light,
// sample index, dimension), so images do not depend on the thread count or
// the order in which tiles run.
//
// Float outputs keep the top 24 bits, (bits >> 8) · 2^-24, so they lie in
// [0, 1) and are never 1.
#include <cstdint>

#include <glm/glm.hpp>

namespace glanz {

// PCG's output permutation (O'Neill): a good 32-bit integer hash. Inline:
// loops over packet lanes hash per lane.
inline std::uint32_t hash_u32(std::uint32_t x) {
    const std::uint32_t state = x * 747796405u + 2891336453u;
    const std::uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
// Order-dependent combination of a running seed with one more value.
inline std::uint32_t hash_combine(std::uint32_t seed, std::uint32_t value) {
    return hash_u32(seed ^ hash_u32(value + 0x9e3779b9u));
}

inline float to_unit_float(std::uint32_t bits) { return static_cast<float>(bits >> 8) * 0x1p-24f; }

// The key of a frame's seed (image.seed, --seed) that the random choices are
// made with: 0 for seed 0, so that the default image stays what it always
// was; otherwise a hash of the seed's 64 bits, never 0.
std::uint32_t seed_key(std::uint64_t seed);
// `value` (a pixel's, a vertex's or a frame's own key) under the seed key.
inline std::uint32_t keyed(std::uint32_t value, std::uint32_t key) {
    return key == 0 ? value : hash_combine(value, key);
}

// Counter-based RNG: independent uniform numbers in [0, 1) for jitter.
// Inline, as the hash: it is drawn in loops over lanes (sample_jitter_lanes)
// and per pixel sample (the camera's jitter).
inline float rng_uniform(std::uint32_t pixel, std::uint32_t sample, std::uint32_t dimension) {
    return to_unit_float(hash_combine(hash_combine(hash_u32(pixel), sample), dimension));
}

// The seed a pixel's sequence for one light is drawn with.
std::uint32_t make_sequence_seed(std::uint32_t pixel, std::uint32_t light);

// The first two Sobol dimensions as 0.32 fixed point (dimension 0 is the
// van der Corput sequence). The first 2^k points form a (0, k, 2)-net.
std::uint32_t sobol_bits(std::uint32_t index, int dimension);

// Nested uniform (Owen) scramble of 0.32 fixed-point bits, hash-based
// (Burley 2020): each output bit depends only on the bits above it, which is
// what keeps elementary intervals intact.
std::uint32_t owen_scramble(std::uint32_t bits, std::uint32_t seed);

// Owen-scrambled, shuffled Sobol point `index` for `seed` (Burley 2020). For
// any k, points 0 .. 2^k - 1 have one point in each elementary interval of
// area 2^-k, and different seeds give independent-looking sets.
glm::vec2 sample_sobol(std::uint32_t index, std::uint32_t seed);

// The three scramble seeds sample_sobol derives from its seed (the index
// shuffle's and each coordinate's), made once for all the points of one seed.
struct SobolScramble {
    std::uint32_t shuffle, x, y;
};
SobolScramble make_sobol_scramble(std::uint32_t seed);
// sample_sobol(index, seed) for s = make_sobol_scramble(seed), to the bit.
glm::vec2 sample_sobol(std::uint32_t index, const SobolScramble& s);
// sample_sobol(index, s[i]) as (x[i], y[i]) for i < n, to the bit: point
// `index` of n seeds at once, as a loop the compiler turns into vector code.
void sample_sobol_lanes(std::uint32_t index, const SobolScramble* s, int n, float* x, float* y);

// Point `index` of n seeds at once, as (u1[i], u2[i]) for seeds[i]: the
// jitter (rng_uniform(seed, index, 0), rng_uniform(seed, index, 1)) within
// cell (index mod grid, (index div grid) mod grid) of a grid × grid
// stratification of [0, 1)², each coordinate (cell + jitter) / grid: the
// first grid² indices take every cell once. With grid 1 the jitter itself,
// a uniform point, at every index. A loop the compiler turns into vector
// code.
void sample_jitter_lanes(std::uint32_t index, int grid, const std::uint32_t* seeds, int n, double* u1, double* u2);

// Roberts' R2 (additive recurrence on the plastic number) with a
// Cranley-Patterson shift from `seed`. Exact 32-bit fixed-point arithmetic, so
// no drift for large indices.
glm::vec2 sample_r2(std::uint32_t index, std::uint32_t seed);

enum class SequenceKind { random, sobol, r2 };

// Dispatch for the renderer: `random` uses rng_uniform with dimensions 0, 1.
glm::vec2 sample_sequence(SequenceKind kind, std::uint32_t index, std::uint32_t seed);

}  // namespace glanz
