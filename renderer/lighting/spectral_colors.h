#pragma once
// The spectral mode's colours: every spectrum of the scene tabulated once per
// frame, and the wavelengths each pixel sample carries through the lanes.
//
// A spectral frame renders N wavelengths per pixel sample (N = 4, 8 or 16)
// in one pass: the lanes hold N channels, channel k being the radiance at
// the lane's wavelength lambda_k. Stratified sampling gives each pixel
// sample its own hero offset u and the wavelengths
//     lambda_k = 360 nm + 470 nm · (k + u) / N,        k = 0 … N−1
// (Wilkie et al. 2014); the bins reference gives every sample the same bin
// wavelengths, 16 at a time: each packet is shaded once per group of 16
// (a SpectralPass), on the same camera rays. Each sample's channels become
// CIE XYZ right after shading (to_xyz), so the film is XYZ and the N
// channels never leave the packet.
#include "core/channels.h"
#include "core/packet.h"
#include "core/sequence.h"
#include "core/spectrum.h"
#include "scene/scene.h"
#include "scene/spectral_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>
#include <xmmintrin.h>

namespace glanz {

// What a material coefficient is, for the table it reads.
enum class MaterialTerm { ambient = 0, diffuse = 1, specular = 2 };

// One group of wavelengths that a packet is shaded with.
struct SpectralPass {
    bool fixed = false;  // the bins: lambda[] for every sample, else each sample's own
    std::array<float, max_wavelengths> lambda{};
    // Per wavelength: its Monte Carlo or trapezoid weight over the
    // normalising integral of ȳ, so that to_xyz of a flat spectrum of 1 has Y = 1.
    std::array<float, max_wavelengths> weight{};
    // Fixed: every table at the pass's wavelengths, so that the lanes read
    // them without interpolating.
    std::vector<float> values;     // [t · max_wavelengths + k]
    std::vector<float> materials;  // [(m · 3 + term) · max_wavelengths + k]
    std::array<std::array<float, 4>, max_wavelengths> xyz{};  // weight_k · cmf(lambda_k)
};

struct SpectralColors {
    // Tables at lambda_min, lambda_min + 1 nm, …, lambda_max: a spectrum's
    // values there, read with linear interpolation. Every built-in table is
    // piecewise linear between whole nanometres, so this reproduces
    // eval_spectrum exactly up to float rounding; a file's spectrum with
    // finer detail is resampled to 1 nm.
    static constexpr int grid = int(lambda_max - lambda_min) + 1;

    // Four values per grid point, read together.
    using Quad = std::array<float, 4>;

    const Material* materials = nullptr;  // the scene's: a lane's material index is its offset
    // Per material: (ambient, diffuse, specular, 0) at [m · grid + nm].
    std::vector<Quad> material_quads;
    // x̄, ȳ, z̄ of the CIE 1931 observer, and 0.
    std::vector<Quad> cmf;
    // Tables of one value: one per light (its intensity, scale or radiance),
    // the background, and the sum of the ambient lights (the model's Ia).
    std::vector<float> tables;
    int light0 = 0, background = 0, ambient = 0;

    int count = 16;        // wavelengths per pixel sample and pass
    std::uint32_t seed = 0;
    std::vector<SpectralPass> passes;  // one (stratified), or the bins' groups of 16

    // Stratified sampling reads the tables again, laid out by stratum: in a
    // "row table", row r holds the `count` values at
    //     lambda_min + (k · rows + r) / row_steps_per_nm,    k = 0 … count−1,
    // for r = 0 … rows, at [r · count + k]. A pixel sample's wavelengths sit
    // at the same place inside their strata, so they are one row and a
    // fraction: one interpolation of `count` contiguous values. Rows 1/8 nm
    // apart put every whole nanometre on the grid, so that interpolating
    // them gives the 1 nm tables' values (up to float rounding).
    static constexpr int row_steps_per_nm = 8;
    int rows = 0;                        // row steps per stratum: 470 · 8 / count
    std::vector<float> row_materials;    // [(m · 3 + term) · row_table_size() + …]
    std::vector<float> row_tables;       // [t · row_table_size() + …], t as in `tables`
    std::vector<float> row_cmf;          // x̄, ȳ, z̄: [a · row_table_size() + …]

    const float* table(int t) const { return tables.data() + std::size_t(t) * grid; }
    std::size_t material_index(const Material& m) const { return std::size_t(&m - materials); }
    std::size_t row_table_size() const { return std::size_t(rows + 1) * std::size_t(count); }
    const float* row_table(const std::vector<float>& v, std::size_t t) const { return v.data() + t * row_table_size(); }
};

// The tables of `scene` (whose `spectral` is set) and its passes.
SpectralColors make_spectral_colors(const Scene& scene);

// The bytes make_spectral_colors(scene) allocates (for the memory estimate).
std::size_t spectral_colors_bytes(const Scene& scene);

// Passes per packet: the bins reference's groups of 16 wavelengths; 1 for stratified.
int spectral_pass_count(const WavelengthSampling& sampling);

// The wavelengths of N lanes. Stratified: lane i's sit at row offset
// row[i] (r · N) and fraction frac[i] of every row table. The bins' passes
// (pass->fixed) give every lane the same wavelengths, read from the pass.
// Empty for RGB (N = 3), which reads the scene's colours directly.
template <int N>
struct LaneWavelengths {
    const SpectralColors* colors = nullptr;
    const SpectralPass* pass = nullptr;
    int row[packet_width];
    float frac[packet_width];  // in [0, 1]
};
template <>
struct LaneWavelengths<3> {};

// Up to 8 floats as one vector (GCC's vector extension): the interpolation
// of a row and the sums of to_xyz over the N wavelengths are vector
// operations, which the compiler does not find in the loops. 16 values are
// two vectors of 8 (GCC's generic 64-byte vectors go through memory on AVX2).
// (The attribute is spelled per size: GCC drops it in a dependent alias.)
template <int N>
struct RowVectorOf;
template <>
struct RowVectorOf<4> {
    typedef float type __attribute__((vector_size(16)));
};
template <>
struct RowVectorOf<8> {
    typedef float type __attribute__((vector_size(32)));
};
template <int N>
constexpr int row_chunk = N < 8 ? N : 8;
template <int N>
using RowChunk = typename RowVectorOf<row_chunk<N>>::type;

template <int N>
inline RowChunk<N> load_chunk(const float* p) {
    RowChunk<N> v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// Lane i's N values of a row table.
template <int N>
inline void row_values(const LaneWavelengths<N>& w, const float* table, int i, float* out) {
    constexpr int C = row_chunk<N>;
    const float* a = table + w.row[i];
    const float f = w.frac[i];
    for (int c = 0; c < N; c += C) {
        const RowChunk<N> lo = load_chunk<N>(a + c), hi = load_chunk<N>(a + N + c);
        const RowChunk<N> v = lo + f * (hi - lo);
        std::memcpy(out + c, &v, sizeof v);
    }
}

// Coefficient `term` of material m at lane i's N wavelengths.
template <int N>
inline void material_values(const LaneWavelengths<N>& w, const Material& m, MaterialTerm term, int i, float* out) {
    const SpectralColors& c = *w.colors;
    const std::size_t mi = c.material_index(m);
    if (w.pass->fixed) {
        std::memcpy(out, &w.pass->materials[(mi * 3 + std::size_t(term)) * max_wavelengths], N * sizeof(float));
        return;
    }
    row_values(w, c.row_table(c.row_materials, mi * 3 + std::size_t(term)), i, out);
}

// Table t at all of lane i's wavelengths.
template <int N>
inline Channels<N> spectral_channels(const LaneWavelengths<N>& w, int t, int i) {
    Channels<N> out;
    if (w.pass->fixed)
        for (int k = 0; k < N; ++k) out.c[k] = w.pass->values[std::size_t(t) * max_wavelengths + std::size_t(k)];
    else
        row_values(w, w.colors->row_table(w.colors->row_tables, std::size_t(t)), i, out.c);
    return out;
}

// The hero offset of sample s of pixel p, in [0, 1): a hash of the pixel
// rotated by the golden ratio per sample, so that a pixel's samples cover
// the strata evenly for any sample count.
inline float hero_offset(std::uint32_t seed, std::uint32_t pixel, std::uint32_t sample) {
    constexpr double golden = 0.6180339887498949;
    const double u = double(to_unit_float(hash_combine(hash_u32(pixel), seed))) + golden * double(sample);
    // float(u − floor u) can round up to 1 when u is just below an integer.
    return std::min(float(u - std::floor(u)), 0x1.fffffep-1f);
}

// Every lane carries the wavelengths of `pass` for its pixel's sample:
// lane i those of sample[i] of pixel[i]. The lanes at once, so that the
// loop over them compiles to SIMD code.
template <int N>
void set_lane_wavelengths(LaneWavelengths<N>& w, const SpectralColors& colors, const SpectralPass& pass,
                          const std::uint32_t* pixel, const std::uint32_t* sample) {
    static_assert(N != 3 && N <= max_wavelengths);
    w.colors = &colors;
    w.pass = &pass;
    if (pass.fixed) return;  // the lanes read the pass's values
    const int rows = colors.rows;
    for (int i = 0; i < packet_width; ++i) {
        const float x = float(rows) * hero_offset(colors.seed, pixel[i], sample[i]);
        const int r = std::min(std::max(int(x), 0), rows - 1);
        w.row[i] = r * N;
        w.frac[i] = std::min(std::max(x - float(r), 0.f), 1.f);
    }
}

// Table t at every lane's wavelength k, times factor[i].
template <int N>
inline void spectral_lanes(const LaneWavelengths<N>& w, int t, const float* factor, float (*out)[packet_width]) {
    if (w.pass->fixed) {
        for (int k = 0; k < N; ++k)
            for (int i = 0; i < packet_width; ++i)
                out[k][i] = w.pass->values[std::size_t(t) * max_wavelengths + std::size_t(k)] * factor[i];
        return;
    }
    const float* table = w.colors->row_table(w.colors->row_tables, std::size_t(t));
    for (int i = 0; i < packet_width; ++i) {
        float v[N];
        row_values(w, table, i, v);
        for (int k = 0; k < N; ++k) out[k][i] = v[k] * factor[i];
    }
}

// Lane i's N channels as CIE XYZ: sum over k of weight_k · cmf(lambda_k) · v_k.
template <int N>
Channels<3> to_xyz(const LaneWavelengths<N>& w, int i, const Channels<N>& v) {
    const SpectralPass& p = *w.pass;
    float xyz[3];
    if (p.fixed) {
        // The bins: in the order of the wavelengths.
        __m128 sum = _mm_setzero_ps();
        for (int k = 0; k < N; ++k)
            sum = _mm_add_ps(sum, _mm_mul_ps(_mm_set1_ps(v.c[k]), _mm_loadu_ps(p.xyz[std::size_t(k)].data())));
        alignas(16) float q[4];
        _mm_store_ps(q, sum);
        for (int a = 0; a < 3; ++a) xyz[a] = q[a];
    } else {
        // Stratified: the N products a vector at a time, then summed pairwise.
        const SpectralColors& c = *w.colors;
        constexpr int C = row_chunk<N>;
        float wv[N];
        for (int k = 0; k < N; ++k) wv[k] = p.weight[std::size_t(k)] * v.c[k];
        for (int a = 0; a < 3; ++a) {
            float cmf[N];
            row_values(w, c.row_table(c.row_cmf, std::size_t(a)), i, cmf);
            RowChunk<N> sum = load_chunk<N>(wv) * load_chunk<N>(cmf);
            for (int k = C; k < N; k += C) sum += load_chunk<N>(wv + k) * load_chunk<N>(cmf + k);
            float h[C];
            std::memcpy(h, &sum, sizeof h);
            for (int n = C / 2; n >= 1; n /= 2)
                for (int k = 0; k < n; ++k) h[k] += h[k + n];
            xyz[a] = h[0];
        }
    }
    Channels<3> out;
    for (int a = 0; a < 3; ++a) out.c[a] = saturate_finite(xyz[a]);
    return out;
}

}  // namespace glanz
