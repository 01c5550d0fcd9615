#pragma once
// The render loop: camera rays in packets over tiles (TBB), shading
// algorithm, lighting model, film.
#include "accel/accel.h"
#include "lighting/spectral_colors.h"
#include "render/film.h"
#include "render/plan.h"

#include <glm/glm.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace glanz {

class DiffuseTextures;  // shading/texture.h

// The side of the square tiles a frame is rendered in; progress reports one
// step per tile.
constexpr int tile_size = 16;

// One pixel's batches so far (render/error.h): their count, the running mean
// and the sum of squared deviations of their values (Welford), per channel.
// Batches of equal value leave m2 exactly 0.
struct PixelMoments {
    std::uint32_t n = 0;
    double mean[3] = {0, 0, 0}, m2[3] = {0, 0, 0};
};

struct RenderOptions {
    // Called with the fraction done, from render threads, at most every few
    // tiles; must be thread-safe. Null for none.
    std::function<void(double)> progress;
    // Compute the half vectors that are constant over the frame once
    // (directional lights, orthographic camera). Off only to measure what it saves.
    bool constant_half_vectors = true;
    // A spectral frame: the scene's spectra and the wavelengths of its pixel
    // samples (lighting/spectral_colors.h); the film is then CIE XYZ (the
    // `lights` layers too). Null: RGB. render/spectral.h sets it.
    const SpectralColors* spectral = nullptr;
    // Render only this window of the image (within it): the film holds its
    // pixels, each equal to the same pixel of the whole image. None: all.
    std::optional<PixelWindow> window;
    // For an 8-bit output: also make Film::display from each pixel sample's
    // colour, taken to linear sRGB by `to_rgb` (the identity in RGB; in a
    // spectral frame XYZ to sRGB with the white balance, which
    // render/spectral.h sets), times 2^exposure and tone mapped, so that the
    // pixel filter averages what the display shows. Unset (EXR), or one RGB
    // sample a pixel without batches (the writer maps the colour layer
    // itself, to the same values): no layer.
    struct Display {
        Tonemap tonemap = Tonemap::clamp;
        float scale = 1;  // exposure_scale
        glm::dmat3 to_rgb{1.0};
    };
    std::optional<Display> display;
    // The diffuse textures, made once for several calls (the rounds of a
    // target error, render/error.h), so that each round reads the same
    // images and none decodes them again. Null: the call makes its own.
    const DiffuseTextures* textures = nullptr;
    // Set (from any thread) to stop: the tiles not yet begun are skipped and
    // the film is incomplete, which the caller must check. Null for none.
    const std::atomic<bool>* cancel = nullptr;
    // Independent batches of each pixel, for the error estimate
    // (render/error.h). Pixel k of the window gets count[k] more batches;
    // each batch is the pixel's spp samples with `light_samples[j]` samples
    // of area light j, its samples keyed as sample b·spp + s of the pixel
    // (b = moments[k].n when it starts), so that no two batches share a
    // random number. Each batch's value goes into moments[k], and the film's
    // colour is the mean of all the pixel's batches. Of the other layers,
    // `display` and `lights` hold the sum of this call's batch values, the
    // rest the averages over this call's samples. Null: one plain pass.
    struct Batches {
        const std::uint16_t* count = nullptr;
        PixelMoments* moments = nullptr;
        std::vector<int> light_samples;  // per scene light (area lights only)
    };
    const Batches* batches = nullptr;
};

struct RenderStats {
    std::uint64_t primary_rays = 0;
    std::uint64_t primary_packets = 0;  // packets of packet_width camera rays, some lanes perhaps inactive
    std::uint64_t shadow_rays = 0;
    std::uint64_t vertex_evaluations = 0;  // lighting-model evaluations at vertices (flat, Gouraud)
    std::uint64_t highlights = 0;          // highlight lobes evaluated (rs > 0, lit from in front)
    std::uint64_t film_bytes = 0;          // the film's layers: only those the plan asks for

    RenderStats& operator+=(const RenderStats& o) {
        primary_rays += o.primary_rays;
        primary_packets += o.primary_packets;
        shadow_rays += o.shadow_rays;
        vertex_evaluations += o.vertex_evaluations;
        highlights += o.highlights;
        film_bytes += o.film_bytes;
        return *this;
    }
};

// Renders `scene` (whose BVH is `accel`) as `plan` says. The number of
// threads is TBB's current limit; the result is bit-identical for any.
Film render(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options, RenderStats& stats);

}  // namespace glanz
