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
    std::vector<std::array<float, 4>> materials;  // [m · max_wavelengths + k]
    std::array<std::array<float, 4>, max_wavelengths> xyz{};  // weight_k · cmf(lambda_k)
};

struct SpectralColors {
    // Tables at lambda_min, lambda_min + 1 nm, …, lambda_max: a spectrum's
    // values there, read with linear interpolation. Every built-in table is
    // piecewise linear between whole nanometres, so this reproduces
    // eval_spectrum exactly up to float rounding; a file's spectrum with
    // finer detail is resampled to 1 nm.
    static constexpr int grid = int(lambda_max - lambda_min) + 1;

    // Four values per grid point, read together with one interpolation.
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

    const float* table(int t) const { return tables.data() + std::size_t(t) * grid; }
    std::size_t material_index(const Material& m) const { return std::size_t(&m - materials); }
};

// The tables of `scene` (whose `spectral` is set) and its passes.
SpectralColors make_spectral_colors(const Scene& scene);

// Passes per packet: the bins reference's groups of 16 wavelengths; 1 for stratified.
int spectral_pass_count(const WavelengthSampling& sampling);

// The wavelengths of N lanes: where each lane's lambda_k falls in the grid.
// Empty for RGB (N = 3), which reads the scene's colours directly.
template <int N>
struct LaneWavelengths {
    const SpectralColors* colors = nullptr;
    const SpectralPass* pass = nullptr;
    int index[N][packet_width];    // grid cell: lambda_k in [index, index + 1] nm above lambda_min
    float frac[N][packet_width];   // position inside the cell, in [0, 1]
};
template <>
struct LaneWavelengths<3> {};

// Table t at lane i's wavelength k.
template <int N>
inline float spectral_value(const LaneWavelengths<N>& w, int t, int k, int i) {
    if (w.pass->fixed) return w.pass->values[std::size_t(t) * max_wavelengths + std::size_t(k)];
    const float* v = w.colors->table(t) + w.index[k][i];
    return v[0] + w.frac[k][i] * (v[1] - v[0]);
}

// A table of quads at lane i's wavelength k, as one SSE register: the four
// interpolations in one instruction each (the compiler does not find this).
template <int N>
inline __m128 spectral_quad(const LaneWavelengths<N>& w, const SpectralColors::Quad* table, int k, int i) {
    const float* q = table[w.index[k][i]].data();
    const __m128 a = _mm_loadu_ps(q), b = _mm_loadu_ps(q + 4);
    return _mm_add_ps(a, _mm_mul_ps(_mm_set1_ps(w.frac[k][i]), _mm_sub_ps(b, a)));
}

// Material m's (ambient, diffuse, specular, 0) at lane i's wavelength k.
template <int N>
inline __m128 material_quad(const LaneWavelengths<N>& w, const Material& m, int k, int i) {
    const SpectralColors& c = *w.colors;
    const std::size_t mi = c.material_index(m);
    if (w.pass->fixed) return _mm_loadu_ps(w.pass->materials[mi * max_wavelengths + std::size_t(k)].data());
    return spectral_quad(w, c.material_quads.data() + mi * SpectralColors::grid, k, i);
}
inline float quad_lane(__m128 q, int c) {
    alignas(16) float v[4];
    _mm_store_ps(v, q);
    return v[c];
}

// Table t at all of lane i's wavelengths.
template <int N>
inline Channels<N> spectral_channels(const LaneWavelengths<N>& w, int t, int i) {
    Channels<N> out;
    for (int k = 0; k < N; ++k) out.c[k] = spectral_value(w, t, k, i);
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
    float u[packet_width];
    for (int i = 0; i < packet_width; ++i) u[i] = hero_offset(colors.seed, pixel[i], sample[i]);
    constexpr float stratum = float(lambda_max - lambda_min) / float(N);
    for (int k = 0; k < N; ++k)
        for (int i = 0; i < packet_width; ++i) {
            const float x = stratum * (float(k) + u[i]);
            const int cell = std::min(std::max(int(x), 0), SpectralColors::grid - 2);
            w.index[k][i] = cell;
            w.frac[k][i] = std::min(std::max(x - float(cell), 0.f), 1.f);
        }
}

// Table t at every lane's wavelength k, times factor[i]: a loop over the
// lanes, which compiles to gathers.
template <int N>
inline void spectral_lanes(const LaneWavelengths<N>& w, int t, const float* factor, float (*out)[packet_width]) {
    if (w.pass->fixed) {
        for (int k = 0; k < N; ++k)
            for (int i = 0; i < packet_width; ++i)
                out[k][i] = w.pass->values[std::size_t(t) * max_wavelengths + std::size_t(k)] * factor[i];
        return;
    }
    const float* v = w.colors->table(t);
    for (int k = 0; k < N; ++k)
        for (int i = 0; i < packet_width; ++i) {
            const int c = w.index[k][i];
            out[k][i] = (v[c] + w.frac[k][i] * (v[c + 1] - v[c])) * factor[i];
        }
}

// Lane i's N channels as CIE XYZ: sum over k of weight_k · cmf(lambda_k) · v_k.
template <int N>
Channels<3> to_xyz(const LaneWavelengths<N>& w, int i, const Channels<N>& v) {
    const SpectralPass& p = *w.pass;
    __m128 sum = _mm_setzero_ps();
    if (p.fixed)
        for (int k = 0; k < N; ++k)
            sum = _mm_add_ps(sum, _mm_mul_ps(_mm_set1_ps(v.c[k]), _mm_loadu_ps(p.xyz[std::size_t(k)].data())));
    else
        for (int k = 0; k < N; ++k)
            sum = _mm_add_ps(sum, _mm_mul_ps(_mm_set1_ps(p.weight[k] * v.c[k]), spectral_quad(w, w.colors->cmf.data(), k, i)));
    alignas(16) float xyz[4];
    _mm_store_ps(xyz, sum);
    Channels<3> out;
    for (int a = 0; a < 3; ++a) out.c[a] = saturate_finite(xyz[a]);
    return out;
}

}  // namespace glanz
