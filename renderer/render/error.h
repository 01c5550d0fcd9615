#pragma once
// glanz's estimate of its own error: each pixel is the mean of independent
// batches (RenderOptions::batches), and the spread of the batches gives the
// standard error of that mean, per pixel (the `error` AOV) and over the
// image (--stats "error"). With image.target_error the frame is rendered in
// rounds that add batches where the error is largest, until the image's
// estimated relative RMSE is below the target. docs/experiments/error.md
// states the estimator, its assumptions and its calibration.
#include "render/film.h"
#include "render/plan.h"
#include "render/render.h"

#include <cstdint>
#include <vector>

namespace glanz {

struct ErrorEstimate {
    double rmse = 0;           // sqrt of the mean estimated variance over pixels and channels
    double relative_rmse = 0;  // rmse / the image's mean over pixels and channels
    double max_pixel = 0;      // the largest standard error of a pixel's channel
};

struct ErrorRound {
    std::uint64_t batches = 0;  // rendered in this round
    ErrorEstimate estimate;     // after it
};

struct ErrorReport {
    double target = 0;  // image.target_error; 0: a fixed render with the error AOV
    int max_batches = 0;  // per pixel
    std::vector<int> light_samples;  // per light: the area samples of one batch (0: not an area light)
    std::vector<ErrorRound> rounds;
    std::uint64_t batches = 0, pixel_samples = 0;  // over all rounds
    ErrorEstimate estimate;  // of the final image
};

// Whether the frame is rendered in batches: the error AOV or a target error.
inline bool renders_batches(const Plan& p) { return p.aov_error || p.adaptive; }

// Throws InputError where the estimate would be wrong: spectral frames and
// sampled area lights at vertices (flat, Gouraud), whose samples are keyed
// by the vertex and so shared by every batch.
void check_error_supported(const Scene& scene, const Plan& plan);

// The image-level estimate from the pixels' moments and the film's colour.
ErrorEstimate estimate_error(const Film& film, const std::vector<PixelMoments>& moments);
// The same from the film's error layer (a merge of parts has no moments).
ErrorEstimate estimate_error(const Film& film);

// Renders in batches (see above). The film has the `error` layer when the
// plan asks for it.
Film render_with_error(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options,
                       RenderStats& stats, ErrorReport& report);

}  // namespace glanz
