#include "lighting/spectral_colors.h"

#include "core/cie_data.h"
#include "core/color_space.h"
#include "core/sequence.h"

#include <algorithm>
#include <cmath>

namespace glanz {

namespace {

constexpr int pass_wavelengths = max_wavelengths;

float value_at(double v) { return saturate_finite(float(v)); }

// Appends f at every grid point as a table.
template <class F>
void add_table_of(SpectralColors& c, F f) {
    for (int k = 0; k < SpectralColors::grid; ++k) c.tables.push_back(value_at(f(lambda_min + k)));
}

void add_table(SpectralColors& c, const Spectrum& s) {
    add_table_of(c, [&](double l) { return eval_spectrum(s, l); });
}

}  // namespace

std::size_t spectral_colors_bytes(const Scene& scene) {
    const WavelengthSampling& w = scene.spectral->wavelengths;
    const std::size_t materials = scene.materials.size(), tables = scene.lights.size() + 2;
    std::size_t floats = (materials + 1) * 4 * SpectralColors::grid + tables * SpectralColors::grid;
    if (w.kind == WavelengthSampling::Kind::stratified) {
        const std::size_t rows = std::size_t(lambda_max - lambda_min) * SpectralColors::row_steps_per_nm / std::size_t(w.count);
        floats += (materials * 3 + tables + 3) * (rows + 1) * std::size_t(w.count);
    } else {
        floats += std::size_t(spectral_pass_count(w)) * (materials * 3 + tables) * max_wavelengths;
    }
    return floats * sizeof(float);
}

int spectral_pass_count(const WavelengthSampling& s) {
    if (s.kind == WavelengthSampling::Kind::stratified) return 1;
    const int n = int(make_spectral_bins(s.step).wavelengths.size());
    return (n + pass_wavelengths - 1) / pass_wavelengths;
}

namespace {

// The passes of `s` over the tables of c.
std::vector<SpectralPass> make_passes(const SpectralColors& c, const WavelengthSampling& s) {
    if (s.kind == WavelengthSampling::Kind::stratified) {
        // Each wavelength is uniform on the range: weight = (470 nm / N) / ∫ȳ.
        SpectralPass p;
        const double w = (lambda_max - lambda_min) / s.count / cie_1931_observer().y_integral;
        for (int k = 0; k < s.count; ++k) p.weight[k] = float(w);
        return {p};
    }
    // The trapezoid weights over Σ weight·ȳ, as spectrum_to_xyz divides.
    const SpectralBins b = make_spectral_bins(s.step);
    double y_sum = 0;
    for (std::size_t i = 0; i < b.wavelengths.size(); ++i) y_sum += b.weights[i] * eval_cmf(b.wavelengths[i]).y;
    std::vector<SpectralPass> passes(std::size_t(spectral_pass_count(s)));
    for (std::size_t g = 0; g < passes.size(); ++g) {
        SpectralPass& p = passes[g];
        p.fixed = true;
        for (int k = 0; k < pass_wavelengths; ++k) {
            const std::size_t i = g * pass_wavelengths + std::size_t(k);
            // A last pass that the bins do not fill repeats their last
            // wavelength with a weight of 0.
            p.lambda[k] = float(i < b.wavelengths.size() ? b.wavelengths[i] : b.wavelengths.back());
            p.weight[k] = i < b.wavelengths.size() ? float(b.weights[i] / y_sum) : 0.f;
        }
        // The tables at the pass's wavelengths: whole nanometres, grid points.
        const auto at = [&](int k) { return std::size_t(std::lround(p.lambda[k] - lambda_min)); };
        const std::size_t tables = c.tables.size() / SpectralColors::grid;
        p.values.assign(tables * max_wavelengths, 0.f);
        for (std::size_t t = 0; t < tables; ++t)
            for (int k = 0; k < max_wavelengths; ++k) p.values[t * max_wavelengths + k] = c.table(int(t))[at(k)];
        const std::size_t materials = c.material_quads.size() / SpectralColors::grid;
        p.materials.assign(materials * 3 * max_wavelengths, 0.f);
        for (std::size_t m = 0; m < materials; ++m)
            for (std::size_t term = 0; term < 3; ++term)
                for (int k = 0; k < max_wavelengths; ++k)
                    p.materials[(m * 3 + term) * max_wavelengths + std::size_t(k)] =
                        c.material_quads[m * SpectralColors::grid + at(k)][term];
        for (int k = 0; k < max_wavelengths; ++k)
            for (int a = 0; a < 4; ++a) p.xyz[k][a] = p.weight[k] * c.cmf[at(k)][a];
    }
    return passes;
}

// A 1 nm table (values at v[0], v[stride], …) as a row table of c: linear
// interpolation between the whole nanometres, in double, at every row step.
void add_row_table(const SpectralColors& c, std::vector<float>& out, const float* v, std::size_t stride) {
    const int n = c.count;
    for (int r = 0; r <= c.rows; ++r)
        for (int k = 0; k < n; ++k) {
            const int step = k * c.rows + r;  // in 1/8 nm above lambda_min
            const int nm = std::min(step / SpectralColors::row_steps_per_nm, SpectralColors::grid - 2);
            const double t = double(step - nm * SpectralColors::row_steps_per_nm) / SpectralColors::row_steps_per_nm;
            const double a = v[std::size_t(nm) * stride], b = v[std::size_t(nm + 1) * stride];
            out.push_back(float(a + t * (b - a)));
        }
}

void add_row_tables(SpectralColors& c) {
    constexpr int strata_steps = int(lambda_max - lambda_min) * SpectralColors::row_steps_per_nm;
    static_assert(strata_steps % 16 == 0 && strata_steps % 8 == 0 && strata_steps % 4 == 0);
    c.rows = strata_steps / c.count;
    const std::size_t materials = c.material_quads.size() / SpectralColors::grid;
    c.row_materials.reserve(materials * 3 * c.row_table_size());
    for (std::size_t m = 0; m < materials; ++m)
        for (int term = 0; term < 3; ++term)
            add_row_table(c, c.row_materials, c.material_quads[m * SpectralColors::grid].data() + term, 4);
    const std::size_t tables = c.tables.size() / SpectralColors::grid;
    c.row_tables.reserve(tables * c.row_table_size());
    for (std::size_t t = 0; t < tables; ++t) add_row_table(c, c.row_tables, c.table(int(t)), 1);
    for (int a = 0; a < 3; ++a) add_row_table(c, c.row_cmf, c.cmf[0].data() + a, 4);
}

}  // namespace

SpectralColors make_spectral_colors(const Scene& scene) {
    const SpectralScene& ss = *scene.spectral;
    SpectralColors c;
    c.materials = scene.materials.data();
    c.material_quads.reserve(scene.materials.size() * SpectralColors::grid);
    c.tables.reserve((scene.lights.size() + 2) * SpectralColors::grid);
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        // Materials that came without a spectrum (a mesh file's) are upsampled.
        const SpectralMaterial m = i < ss.materials.size()
                                       ? ss.materials[i]
                                       : make_rgb_spectral_material(scene.materials[i].ambient, scene.materials[i].diffuse,
                                                                    scene.materials[i].specular);
        for (int k = 0; k < SpectralColors::grid; ++k) {
            const double l = lambda_min + k;
            c.material_quads.push_back({value_at(eval_spectrum(m.ambient, l)), value_at(eval_spectrum(m.diffuse, l)),
                                        value_at(eval_spectrum(m.specular, l)), 0.f});
        }
    }
    c.light0 = 0;
    for (std::size_t j = 0; j < scene.lights.size(); ++j) add_table(c, ss.lights[j]);
    c.background = c.light0 + int(scene.lights.size());
    add_table(c, ss.background);
    c.ambient = c.background + 1;
    add_table_of(c, [&](double l) {
        double sum = 0;
        for (std::size_t j = 0; j < scene.lights.size(); ++j)
            if (std::holds_alternative<AmbientLight>(scene.lights[j])) sum += eval_spectrum(ss.lights[j], l);
        return sum;
    });
    for (int k = 0; k < SpectralColors::grid; ++k) {
        const glm::dvec3 v = eval_cmf(lambda_min + k);
        c.cmf.push_back({value_at(v.x), value_at(v.y), value_at(v.z), 0.f});
    }
    c.seed = hash_combine(hash_combine(hash_u32(0x73706563u), std::uint32_t(ss.wavelengths.seed)),
                          std::uint32_t(ss.wavelengths.seed >> 32));
    c.seed = keyed(c.seed, seed_key(scene.image.seed));
    c.count = ss.wavelengths.kind == WavelengthSampling::Kind::stratified ? ss.wavelengths.count : pass_wavelengths;
    c.passes = make_passes(c, ss.wavelengths);
    if (ss.wavelengths.kind == WavelengthSampling::Kind::stratified) add_row_tables(c);
    return c;
}

}  // namespace glanz
