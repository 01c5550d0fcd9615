#include "render/error.h"

#include "core/error.h"
#include "scene/camera.h"
#include "shading/texture.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>

namespace glanz {

namespace {

// The most batches a pixel gets with a target error, and what each takes
// of an area light's samples: a 32nd, so that `samples` bounds a pixel's
// light samples (up to the rounding to whole samples per batch).
constexpr int adaptive_batches = 32;

// The estimated variance of pixel k's mean, per channel: the batches'
// sample variance over their count.
double pixel_variance(const PixelMoments& m, int c) {
    return m.n > 1 ? m.m2[c] / (double(m.n) * double(m.n - 1)) : 0.0;
}

// The progress of a render in rounds, as the share of the image's pixel
// batches done (one batch of a pixel is spp samples, about equal work) of
// the batches all the rounds are expected to take. That total is known only
// as the rounds go: a fixed render has one round; before the first round of
// a target error it is the bound, max_batches a pixel; after each round it
// is the planner's own prediction of every pixel's final count, or, once the
// plan falls short of the target, a bound again (see `expected`). Within a
// round the render's fraction of its tiles stands for the share of its
// batches. The fraction never goes backwards (a total that grew holds it
// until the work catches up) and stays under 1 until the rounds are done,
// which only the estimate after the last one tells.
class RoundProgress {
public:
    explicit RoundProgress(const std::function<void(double)>& out) : out_(out) {}
    // A round of `batches` begins after `done`, the image now expected to take `total`.
    void begin(double done, double batches, double total) {
        done_ = done;
        batches_ = batches;
        total_ = std::max(total, done + batches);
    }
    // `tiles`: the render's fraction of this round's tiles; from any render thread.
    void update(double tiles) {
        const double f = std::min((done_ + tiles * batches_) / total_, before_the_end);
        double shown = shown_.load();
        while (f > shown && !shown_.compare_exchange_weak(shown, f)) {
        }
        out_(std::max(f, shown));
    }
    void finish() { out_(1.0); }

private:
    static constexpr double before_the_end = 0.99;  // shown as 99 %
    const std::function<void(double)>& out_;
    double done_ = 0, batches_ = 0, total_ = 1;
    std::atomic<double> shown_{0};
};

}  // namespace

void check_error_supported(const Scene& scene, const Plan& plan) {
    // The options that set either value of a clash are named (value_place).
    const std::string what = plan.adaptive ? "image.target_error" : "output.aovs";
    const std::string shown = plan.adaptive ? "" : ": error";
    if (scene.spectral)
        throw InputError(value_place(scene.origins, scene.path, what, {"color"}) + shown +
                             ": not supported in spectral mode (the estimate is of RGB batches)",
                         scene.path, what);
    if (plan.vertex_lighting && plan.area_lights > 0)
        throw InputError(value_place(scene.origins, scene.path, what, {"shading"}) + shown +
                             ": not supported with area lights on flat or Gouraud shaded meshes (a vertex's light "
                             "samples are shared by every batch)",
                         scene.path, what);
}

namespace {

// The estimate over n pixels from `variance(k, c)`, the variance of pixel
// k's channel c.
template <class Variance>
ErrorEstimate estimate_of(const Film& film, std::size_t n, Variance variance) {
    ErrorEstimate e;
    double var = 0, sum = 0;
    for (std::size_t k = 0; k < n; ++k) {
        for (int c = 0; c < 3; ++c) {
            const double v = variance(k, c);
            var += v;
            e.max_pixel = std::max(e.max_pixel, std::sqrt(v));
            sum += double((&film.color[k].r)[c]);
        }
    }
    const double values = 3.0 * double(n);
    e.rmse = std::sqrt(var / values);
    const double mean = sum / values;
    e.relative_rmse = e.rmse == 0 ? 0 : mean > 0 ? e.rmse / mean : std::numeric_limits<double>::infinity();
    return e;
}

}  // namespace

ErrorEstimate estimate_error(const Film& film, const std::vector<PixelMoments>& moments) {
    return estimate_of(film, moments.size(), [&](std::size_t k, int c) { return pixel_variance(moments[k], c); });
}

ErrorEstimate estimate_error(const Film& film) {
    return estimate_of(film, film.error.size(), [&](std::size_t k, int c) {
        const double s = (&film.error[k].r)[c];
        return s * s;
    });
}

Film render_with_error(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options,
                       RenderStats& stats, ErrorReport& report) {
    check_error_supported(scene, plan);
    const PixelWindow window = options.window.value_or(PixelWindow{0, 0, scene.image.width, scene.image.height});
    if (plan.adaptive && (window.width() != scene.image.width || window.height() != scene.image.height))
        throw InputError("--region: not supported with image.target_error (the rounds stop on the whole image's error)");
    const int w = window.width(), h = window.height();
    const std::size_t n = std::size_t(w) * std::size_t(h);
    const double target = scene.image.target_error;
    report.target = target;
    // A fixed render splits each light's samples into two batches; a target
    // error spends up to adaptive_batches of a 32nd each.
    const int split = plan.adaptive ? adaptive_batches : 2;
    report.max_batches = split;
    report.light_samples.assign(scene.lights.size(), 0);
    for (std::size_t j = 0; j < scene.lights.size(); ++j)
        if (const auto* a = std::get_if<AreaLight>(&scene.lights[j]))
            report.light_samples[j] = std::max(1, (a->samples + split - 1) / split);

    std::vector<PixelMoments> moments(n);
    std::vector<std::uint16_t> count(n, 2);
    RenderOptions::Batches batches{count.data(), moments.data(), report.light_samples};
    RenderOptions o = options;
    o.batches = &batches;
    const std::unique_ptr<DiffuseTextures> textures =
        options.textures ? nullptr : DiffuseTextures::make(scene, make_camera_frame(scene.camera, scene.image.width, scene.image.height));
    if (textures) o.textures = textures.get();
    const int spp = scene.image.spp;
    RoundProgress progress(options.progress);
    if (options.progress) o.progress = [&progress](double f) { progress.update(f); };
    // The image's batches as far as known (RoundProgress): the plan's own
    // total while it expects to reach the target; once it does not (a pixel
    // it would give more than its most batches, or a round of doubling),
    // the most that the pixels with error around them can reach.
    double expected = double(split) * double(n);
    bool plan_falls_short = false;

    Film film;  // the first round's: its AOVs are over every pixel
    std::vector<Color> display, lights_sum;
    for (int round = 0;; ++round) {
        std::uint64_t added = 0;
        for (std::uint16_t c : count) added += c;
        progress.begin(double(report.batches), double(added), expected);
        Film f = render(scene, accel, plan, o, stats);
        if (options.cancel && options.cancel->load()) return f;
        if (round == 0) {
            film = std::move(f);
        } else {
            film.color = std::move(f.color);
            if (!f.display.empty())
                for (std::size_t k = 0; k < n; ++k) film.display[k] = film.display[k] + f.display[k];
            for (std::size_t j = 0; j < film.lights.size(); ++j)
                for (std::size_t k = 0; k < n; ++k) film.lights[j][k] = saturate_finite(film.lights[j][k] + f.lights[j][k]);
        }
        report.batches += added;
        report.pixel_samples += added * std::uint64_t(spp);
        const ErrorEstimate e = estimate_error(film, moments);
        report.rounds.push_back({added, e});
        if (!plan.adaptive || e.relative_rmse < target) break;

        // Each pixel's variance of one batch (summed over the channels),
        // averaged over its 3×3 neighbours: a pixel whose few batches agreed
        // by chance still gets the samples its neighbourhood needs.
        std::vector<double> one(n), smooth(n);
        for (std::size_t k = 0; k < n; ++k)
            one[k] = moments[k].n > 1 ? (moments[k].m2[0] + moments[k].m2[1] + moments[k].m2[2]) / double(moments[k].n - 1) : 0.0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                double s = 0;
                int m = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        if (x + dx >= 0 && x + dx < w && y + dy >= 0 && y + dy < h) {
                            s += one[std::size_t(y + dy) * w + std::size_t(x + dx)];
                            ++m;
                        }
                smooth[std::size_t(y) * w + std::size_t(x)] = s / m;
            }
        // The counts that reach the target's variance with the fewest
        // batches: n_k ∝ σ_k (Lagrange), aiming 10 % under the target; at
        // most doubling a pixel's batches per round, so that the estimates
        // the next round is planned on grow with it.
        const double mean = e.rmse > 0 && std::isfinite(e.relative_rmse) ? e.rmse / e.relative_rmse : 0.0;
        const double allowed = 3.0 * double(n) * std::pow(0.9 * target * mean, 2);
        double sigma_sum = 0;
        for (double v : smooth) sigma_sum += std::sqrt(v);
        std::uint64_t more = 0;
        double planned = 0, most = 0;  // the plan's total; the most the rounds can still reach
        for (std::size_t k = 0; k < n; ++k) {
            const int have = int(moments[k].n);
            const double want = allowed > 0 ? std::sqrt(smooth[k]) * sigma_sum / allowed : double(split);
            // No pixel takes more than `split` batches; a tiny target wants
            // more than an int holds (or infinitely many).
            const double need = std::fmin(std::ceil(want), double(split));
            const int add = std::clamp(int(need) - have, 0, std::min(have, split - have));
            count[k] = std::uint16_t(add);
            more += std::uint64_t(add);
            planned += std::clamp(need, double(have + add), double(split));
            most += smooth[k] > 0 || add > 0 ? split : have;
            plan_falls_short = plan_falls_short || want > split;
        }
        if (more == 0) {
            // The plan says enough, the estimate does not: double where it sees error.
            for (std::size_t k = 0; k < n; ++k) {
                const int have = int(moments[k].n);
                const bool noisy = moments[k].m2[0] + moments[k].m2[1] + moments[k].m2[2] > 0;
                count[k] = std::uint16_t(noisy ? std::min(have, split - have) : 0);
                more += count[k];
            }
            plan_falls_short = true;
        }
        expected = plan_falls_short ? most : planned;
        if (more == 0) break;  // every noisy pixel has its most batches
    }
    if (options.progress) progress.finish();
    report.estimate = report.rounds.back().estimate;
    if (plan.aov_error) {
        film.error.resize(n);
        for (std::size_t k = 0; k < n; ++k)
            film.error[k] = Color(float(std::sqrt(pixel_variance(moments[k], 0))), float(std::sqrt(pixel_variance(moments[k], 1))),
                                  float(std::sqrt(pixel_variance(moments[k], 2))));
    }
    // The batches' sums become means.
    for (std::size_t k = 0; k < n; ++k) {
        const float inv = 1.f / float(moments[k].n);
        if (!film.display.empty()) film.display[k] = film.display[k] * inv;
        for (auto& l : film.lights) l[k] = l[k] * inv;
    }
    stats.film_bytes = film_bytes(film);
    return film;
}

}  // namespace glanz
