#include "render/spectral.h"

#include "core/cie_data.h"
#include "core/color_space.h"
#include "core/sequence.h"
#include "scene/scene.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace glanz {

namespace {

const SpectralBins& bins5() {
    static const SpectralBins b = make_spectral_bins(5.0);
    return b;
}

// Per-channel weights of one pass, multiplied by the CMFs: the XYZ that one
// unit of value in each channel adds.
struct PassMatrix {
    std::array<glm::dvec3, 3> xyz;
};

PassMatrix make_pass_matrix(const std::array<double, 3>& lambda, const std::array<double, 3>& weight) {
    PassMatrix m;
    for (int c = 0; c < 3; ++c) m.xyz[c] = weight[c] > 0 ? weight[c] * eval_cmf(lambda[c]) : glm::dvec3(0.0);
    return m;
}

glm::dvec3 apply(const PassMatrix& m, const Color& v) {
    return m.xyz[0] * double(v.r) + m.xyz[1] * double(v.g) + m.xyz[2] * double(v.b);
}

Color to_color(const glm::dvec3& v) { return Color(float(v.x), float(v.y), float(v.z)); }

// Runs f(i) for i in [0, n), in parallel blocks.
template <class F>
void for_each_pixel(std::size_t n, F&& f) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
    });
}

// Accumulates one Color layer of each pass into XYZ.
template <class Layer>
void accumulate(std::vector<glm::dvec3>& sum, const Layer& layer, const PassMatrix& m) {
    for_each_pixel(layer.size(), [&](std::size_t i) { sum[i] += apply(m, layer[i]); });
}

// XYZ layer -> linear sRGB layer with `to_rgb` (XYZ -> sRGB, white balance).
template <class Layer>
void convert(Layer& out, const std::vector<glm::dvec3>& xyz, const glm::dmat3& to_rgb) {
    out.resize(xyz.size());
    for_each_pixel(xyz.size(), [&](std::size_t i) {
        const glm::dvec3 rgb = to_rgb * xyz[i];
        // A value outside float's range cannot come from finite input, but
        // the film must never hold NaN or Inf.
        const Color c = to_color(rgb);
        out[i] = is_finite(c) ? c : Color(0.f);
    });
}

}  // namespace

std::vector<SpectralPass> make_spectral_passes(const WavelengthSampling& s) {
    std::vector<std::vector<double>> lambda, weight;  // per set
    if (s.kind == WavelengthSampling::Kind::bins) {
        const SpectralBins b = make_spectral_bins(s.step);
        double y_sum = 0;
        for (std::size_t i = 0; i < b.wavelengths.size(); ++i) y_sum += b.weights[i] * eval_cmf(b.wavelengths[i]).y;
        lambda.push_back(b.wavelengths);
        weight.emplace_back();
        for (double w : b.weights) weight.back().push_back(w / y_sum);
    } else {
        // The hero offset: one hash of the seed. Set g sits at (g + u)/sets
        // of a stratum, so the sets together are stratified too.
        const std::uint32_t h = hash_combine(hash_combine(hash_u32(0x73706563u), std::uint32_t(s.seed)),
                                             std::uint32_t(s.seed >> 32));
        const double u = double(to_unit_float(h));
        const double range = lambda_max - lambda_min;
        const double w = range / s.count / cie_1931_observer().y_integral;
        const int sets = std::max(1, s.sets);
        for (int g = 0; g < sets; ++g) {
            const double offset = (g + u) / sets;
            lambda.emplace_back();
            weight.emplace_back();
            for (int i = 0; i < s.count; ++i) {
                lambda.back().push_back(lambda_min + range * (i + offset) / s.count);
                weight.back().push_back(w);
            }
        }
    }
    // Three per pass; a last incomplete pass is padded with weight 0.
    std::vector<SpectralPass> passes;
    for (std::size_t g = 0; g < lambda.size(); ++g) {
        const std::vector<double>& l = lambda[g];
        for (std::size_t i = 0; i < l.size(); i += 3) {
            SpectralPass p;
            p.set = int(g);
            for (std::size_t c = 0; c < 3; ++c) {
                p.lambda[c] = i + c < l.size() ? l[i + c] : l.back();
                p.weight[c] = i + c < l.size() ? weight[g][i + c] : 0.0;
            }
            passes.push_back(p);
        }
    }
    return passes;
}

SpectralFilm render_spectral_film(const Scene& scene, const Accel& accel, const Plan& plan,
                                  const RenderOptions& options, RenderStats& stats) {
    const SpectralScene& ss = *scene.spectral;
    const std::vector<SpectralPass> passes = make_spectral_passes(ss.wavelengths);
    const std::size_t n = std::size_t(scene.image.width) * std::size_t(scene.image.height);

    // The albedo layer is a reflectance: its XYZ is taken under D65 and
    // divided by the white's Y over the same wavelengths, so rd = 1 gives Y = 1.
    const Spectrum& d65 = srgb_color_space().illuminant;
    double albedo_norm = 0;
    for (const SpectralPass& p : passes)
        for (int c = 0; c < 3; ++c) albedo_norm += p.weight[c] * eval_spectrum(d65, p.lambda[c]) * eval_cmf(p.lambda[c]).y;

    SpectralFilm out;
    std::vector<glm::dvec3> albedo;
    std::vector<std::vector<glm::dvec3>> lights;
    out.xyz.assign(n, glm::dvec3(0.0));
    Scene pass_scene = scene;  // one copy; each pass rewrites only its colours
    const int sets = ss.wavelengths.kind == WavelengthSampling::Kind::stratified ? std::max(1, ss.wavelengths.sets) : 1;
    const std::uint32_t set_seed = hash_combine(std::uint32_t(ss.wavelengths.seed), std::uint32_t(ss.wavelengths.seed >> 32));
    for (std::size_t k = 0; k < passes.size(); ++k) {
        const SpectralPass& p = passes[k];
        set_pass_wavelengths(pass_scene, ss, p.lambda);
        Plan pass_plan = make_plan(pass_scene);
        RenderOptions ro = options;
        if (options.progress)
            ro.progress = [&options, k, count = passes.size()](double f) { options.progress((double(k) + f) / double(count)); };
        ro.sample_sets = sets;
        ro.sample_set = p.set;
        ro.sample_set_seed = set_seed;
        RenderStats rs;
        Film film = render(pass_scene, accel, pass_plan, ro, rs);
        stats += rs;

        const PassMatrix m = make_pass_matrix(p.lambda, p.weight);
        accumulate(out.xyz, film.color, m);
        if (!film.albedo.empty()) {
            if (albedo.empty()) albedo.assign(n, glm::dvec3(0.0));
            std::array<double, 3> w{};
            for (int c = 0; c < 3; ++c) w[c] = p.weight[c] * eval_spectrum(d65, p.lambda[c]) / albedo_norm;
            accumulate(albedo, film.albedo, make_pass_matrix(p.lambda, w));
        }
        if (!film.lights.empty()) {
            if (lights.empty()) lights.assign(film.lights.size(), std::vector<glm::dvec3>(n, glm::dvec3(0.0)));
            for (std::size_t l = 0; l < film.lights.size(); ++l) accumulate(lights[l], film.lights[l], m);
        }
        if (k == 0) out.rgb = std::move(film);  // keeps the geometric AOVs
    }
    if (sets > 1 && (plan.aov_depth || plan.aov_normal || plan.aov_position || plan.aov_object)) {
        // The passes of a set see only that set's pixel samples; the
        // geometric AOVs (no wavelength in them) come from one pass over all.
        set_pass_wavelengths(pass_scene, ss, passes[0].lambda);
        RenderOptions ro = options;
        ro.progress = nullptr;
        RenderStats rs;
        Film film = render(pass_scene, accel, make_plan(pass_scene), ro, rs);
        out.rgb.depth = std::move(film.depth);
        out.rgb.normal = std::move(film.normal);
        out.rgb.position = std::move(film.position);
        out.rgb.object = std::move(film.object);
    }

    const ColorSpace& cs = srgb_color_space();
    glm::dmat3 to_rgb = cs.xyz_to_rgb;
    if (ss.white_balance) to_rgb = make_white_balance(cs, *ss.white_balance, bins5()) * to_rgb;
    convert(out.rgb.color, out.xyz, to_rgb);
    if (!albedo.empty()) convert(out.rgb.albedo, albedo, cs.xyz_to_rgb);  // a reflectance: no white balance
    for (std::size_t l = 0; l < lights.size(); ++l) convert(out.rgb.lights[l], lights[l], to_rgb);
    return out;
}

Film render_spectral(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options,
                     RenderStats& stats) {
    return std::move(render_spectral_film(scene, accel, plan, options, stats).rgb);
}

}  // namespace glanz
