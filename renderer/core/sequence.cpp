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

// Sobol dimension 1 is linear over GF(2) in the index bits: the XOR of the
// direction numbers of the set bits. Tabulated a byte at a time, so that a
// full 32-bit (shuffled) index costs four lookups, not 32 steps.
struct Dimension1Table {
    std::uint32_t bytes[4][256];
    constexpr Dimension1Table() : bytes{} {
        std::uint32_t v[32] = {};
        v[0] = 0x80000000u;
        for (int j = 1; j < 32; ++j) v[j] = v[j - 1] ^ (v[j - 1] >> 1);
        for (int b = 0; b < 4; ++b)
            for (int x = 0; x < 256; ++x) {
                std::uint32_t r = 0;
                for (int j = 0; j < 8; ++j)
                    if (x >> j & 1) r ^= v[8 * b + j];
                bytes[b][x] = r;
            }
    }
};
constexpr Dimension1Table dimension1;

}  // namespace

float rng_uniform(std::uint32_t pixel, std::uint32_t sample, std::uint32_t dimension) {
    return to_unit_float(hash_combine(hash_combine(hash_u32(pixel), sample), dimension));
}

std::uint32_t seed_key(std::uint64_t seed) {
    if (seed == 0) return 0;
    const std::uint32_t k = hash_combine(hash_u32(std::uint32_t(seed)), std::uint32_t(seed >> 32));
    return k == 0 ? 1 : k;
}

std::uint32_t make_sequence_seed(std::uint32_t pixel, std::uint32_t light) {
    return hash_combine(hash_combine(0x5eed5eedu, pixel), light);
}

std::uint32_t sobol_bits(std::uint32_t index, int dimension) {
    if (dimension == 0) return reverse_bits(index);
    // Dimension 1: primitive polynomial x + 1, all initial m = 1, so each
    // direction number is the previous one XOR itself shifted by one.
    const auto& t = dimension1.bytes;
    return t[0][index & 0xffu] ^ t[1][index >> 8 & 0xffu] ^ t[2][index >> 16 & 0xffu] ^ t[3][index >> 24];
}

namespace {

// owen_scramble, inlined into the lane loop of sample_sobol_lanes.
[[gnu::always_inline]] inline std::uint32_t scramble(std::uint32_t bits, std::uint32_t seed) {
    // In bit-reversed order, multiplication and addition carry only from low
    // to high bits, so each reversed-back bit depends only on more
    // significant ones: a nested uniform scramble, randomised by the seed.
    std::uint32_t x = reverse_bits(bits);
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return reverse_bits(x);
}

}  // namespace

std::uint32_t owen_scramble(std::uint32_t bits, std::uint32_t seed) { return scramble(bits, seed); }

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
    const auto& t = dimension1.bytes;
    for (int i = 0; i < n; ++i) {
        // Shuffling the index with the same scramble keeps the first 2^k
        // indices inside one aligned block of 2^k Sobol points, which is
        // still a net. sobol_bits written out, for the loop's vector code.
        const std::uint32_t shuffled = scramble(index, s[i].shuffle);
        const std::uint32_t d1 = t[0][shuffled & 0xffu] ^ t[1][shuffled >> 8 & 0xffu] ^ t[2][shuffled >> 16 & 0xffu] ^
                                 t[3][shuffled >> 24];
        x[i] = to_unit_float(scramble(reverse_bits(shuffled), s[i].x));
        y[i] = to_unit_float(scramble(d1, s[i].y));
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
