#include "core/sequence.h"

namespace glanz {
namespace {

std::uint32_t reverse_bits(std::uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

// Roberts' R2 steps 1/g and 1/g² for the plastic number g (x³ = x + 1),
// as 0.32 fixed point.
constexpr double plastic = 1.32471795724474602596;
constexpr std::uint32_t r2_step_x = static_cast<std::uint32_t>(4294967296.0 / plastic);
constexpr std::uint32_t r2_step_y = static_cast<std::uint32_t>(4294967296.0 / (plastic * plastic));

// Sobol dimension 1 (primitive polynomial x + 1, all initial m = 1) is
// linear over GF(2) in the index bits: the XOR of the direction numbers of
// the set bits, each the previous one XOR itself shifted by one. Direction
// number j so has bit 31 − k set where the binomial C(j, k) is odd, which by
// Lucas's theorem is where k's binary digits are a subset of j's. Bit 31 − k
// of the point is then the XOR of the index bits j ⊇ k: a superset sum over
// the five binary digits of a bit's position, five shift-and-XOR steps,
// read in reverse bit order.
std::uint32_t dimension1_reversed(std::uint32_t index) {
    std::uint32_t b = index;
    b ^= (b >> 1) & 0x55555555u;
    b ^= (b >> 2) & 0x33333333u;
    b ^= (b >> 4) & 0x0f0f0f0fu;
    b ^= (b >> 8) & 0x00ff00ffu;
    b ^= (b >> 16) & 0x0000ffffu;
    return b;
}

// owen_scramble in bit-reversed order: in that order multiplication and
// addition carry only from low to high bits, so each reversed-back bit
// depends only on more significant ones, a nested uniform scramble,
// randomised by the seed.
[[gnu::always_inline]] inline std::uint32_t reversed_scramble(std::uint32_t x, std::uint32_t seed) {
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

}  // namespace

std::uint32_t seed_key(std::uint64_t seed) {
    if (seed == 0) return 0;
    const std::uint32_t k = hash_combine(hash_u32(std::uint32_t(seed)), std::uint32_t(seed >> 32));
    return k == 0 ? 1 : k;
}

std::uint32_t make_sequence_seed(std::uint32_t pixel, std::uint32_t light) {
    return hash_combine(hash_combine(0x5eed5eedu, pixel), light);
}

std::uint32_t sobol_bits(std::uint32_t index, int dimension) {
    return reverse_bits(dimension == 0 ? index : dimension1_reversed(index));
}

std::uint32_t owen_scramble(std::uint32_t bits, std::uint32_t seed) {
    return reverse_bits(reversed_scramble(reverse_bits(bits), seed));
}

SobolScramble make_sobol_scramble(std::uint32_t seed) {
    return {hash_combine(seed, 0u), hash_combine(seed, 1u), hash_combine(seed, 2u)};
}

glm::vec2 sample_sobol(std::uint32_t index, const SobolScramble& s) {
    float x, y;
    sample_sobol_lanes(index, &s, 1, &x, &y);
    return {x, y};
}

void sample_sobol_lanes(std::uint32_t index, const SobolScramble* __restrict s, int n, float* __restrict x,
                        float* __restrict y) {
    // Shuffling the index with the same scramble keeps the first 2^k indices
    // inside one aligned block of 2^k Sobol points, which is still a net.
    // Each dimension's bits are then scrambled by their own seed. Written
    // out, owen_scramble's reversals meet those of sobol_bits and cancel:
    // what is left is shifts, masks and multiplications, vector code.
    const std::uint32_t reversed_index = reverse_bits(index);
    for (int i = 0; i < n; ++i) {
        const std::uint32_t shuffled = reverse_bits(reversed_scramble(reversed_index, s[i].shuffle));
        x[i] = to_unit_float(reverse_bits(reversed_scramble(shuffled, s[i].x)));
        y[i] = to_unit_float(reverse_bits(reversed_scramble(dimension1_reversed(shuffled), s[i].y)));
    }
}

void sample_jitter_lanes(std::uint32_t index, int grid, const std::uint32_t* __restrict seeds, int n,
                         double* __restrict u1, double* __restrict u2) {
    const std::uint32_t g = std::uint32_t(grid);
    const double cx = double(index % g), cy = double(index / g % g), m = grid;
    for (int i = 0; i < n; ++i) {
        u1[i] = (cx + double(rng_uniform(seeds[i], index, 0u))) / m;
        u2[i] = (cy + double(rng_uniform(seeds[i], index, 1u))) / m;
    }
}

glm::vec2 sample_sobol(std::uint32_t index, std::uint32_t seed) {
    return sample_sobol(index, make_sobol_scramble(seed));
}

glm::vec2 sample_r2(std::uint32_t index, std::uint32_t seed) {
    std::uint32_t x = hash_combine(seed, 3u) + index * r2_step_x;
    std::uint32_t y = hash_combine(seed, 4u) + index * r2_step_y;
    return {to_unit_float(x), to_unit_float(y)};
}

glm::vec2 sample_sequence(SequenceKind kind, std::uint32_t index, std::uint32_t seed) {
    switch (kind) {
        case SequenceKind::sobol: return sample_sobol(index, seed);
        case SequenceKind::r2: return sample_r2(index, seed);
        case SequenceKind::random: break;
    }
    return {rng_uniform(seed, index, 0u), rng_uniform(seed, index, 1u)};
}

}  // namespace glanz
