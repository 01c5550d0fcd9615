#include "render/render.h"

#include "core/fp_mode.h"
#include "core/sequence.h"
#include "render/image_output.h"
#include "scene/camera.h"
#include "shading/shade.h"
#include "shading/vertex_cache.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace glanz {

namespace {

// Samples queue in blocks of 4 × (packet_width / 4) pixels: neighbours, so
// that a packet's rays are coherent.
constexpr int block_w = 4, block_h = packet_width / block_w;

struct Frame {
    const Scene& scene;
    const Accel& accel;
    const Plan& plan;
    CameraFrame camera;
    ShadeFrame shade;
    std::vector<const Mesh*> mesh_of;  // by Embree geometry id; null for the spheres
    std::vector<std::uint8_t> may_be_wide;  // ShadeFrame::may_be_wide
    int strata = 1;  // n, with spp = n·n
    bool jitter = false;
    std::uint32_t seed_key = 0;  // core/sequence.h
    const SpectralColors* spectral = nullptr;  // RenderOptions::spectral
    const RenderOptions::Display* display = nullptr;  // RenderOptions::display
    DepthMap depth_map{};  // for the window_depth AOV
    const RenderOptions::Batches* batches = nullptr;  // RenderOptions::batches
    PixelWindow window{};  // the film's pixels: window.index(x, y) is a pixel's place in every layer
};

// Position of sample s of pixel (x, y) on the image plane, in pixels: in
// stratum s, jittered with the numbers of the pixel's sample g (s, or the
// sample of a batch: RenderOptions::batches). For strata > 1: with one
// sample per pixel trace takes the pixel centre itself, jitter or not, in a
// loop without this function's work.
[[gnu::always_inline]] inline vec2 sample_position(const Frame& f, int x, int y, int s, std::uint32_t g) {
    const int sx = s % f.strata, sy = s / f.strata;
    float jx = 0.5f, jy = 0.5f;
    if (f.jitter) {
        const std::uint32_t pixel = std::uint32_t(y) * std::uint32_t(f.camera.width) + std::uint32_t(x);
        jx = rng_uniform(keyed(pixel, f.seed_key), g, 0);
        jy = rng_uniform(keyed(pixel, f.seed_key), g, 1);
    }
    return {x + (sx + jx) / f.strata, y + (sy + jy) / f.strata};
}

// The pixel samples of one tile that wait for a packet, as arrays.
struct SampleQueue {
    int x[packet_width], y[packet_width], s[packet_width];
    std::uint32_t g[packet_width];  // the sample's index in the pixel's random numbers
    int n = 0;
};

// One tile's sums over each pixel's samples, in RGB or (spectral) XYZ (the
// AOV sums only when the plan has AOVs), indexed by the pixel's place in the
// tile. One per worker, reused tile after tile (start_tile): constructing its
// arrays for every tile cost a few per cent of a frame.
struct TileSums {
    static constexpr int pixels = tile_size * tile_size;
    int x0 = 0, y0 = 0;  // the tile's first pixel
    Channels<3> color[pixels];
    int samples[pixels] = {}, hits[pixels] = {};
    Color display[pixels];  // with Frame::display only
    ShadedSample aov[pixels];
    std::vector<Channels<3>> lights;  // [j · pixels + k], for the `lights` AOV
};

// The sums ready for the tile whose first pixel is (x0, y0): no samples, and
// zero light shares and AOV sums. The colour and display sums are written
// by each pixel's first sample.
void start_tile(TileSums& sums, int x0, int y0, std::size_t light_shares, bool aovs) {
    sums.x0 = x0;
    sums.y0 = y0;
    std::fill(std::begin(sums.samples), std::end(sums.samples), 0);
    std::fill(std::begin(sums.hits), std::end(sums.hits), 0);
    sums.lights.assign(light_shares * TileSums::pixels, Channels<3>(0.f));
    if (aovs)
        for (ShadedSample& a : sums.aov) clear_aovs(a);
}

struct RayCounts {
    std::uint64_t primary = 0, packets = 0;
    LightingCounts lighting;
};

// Adds a sample's film colour (RGB; XYZ in a spectral frame) to its pixel's
// display sum as an 8-bit output shows it, so that the pixel filter
// averages displayed values: a pixel a quarter on a bright emitter is a
// quarter white, not clipped to white.
template <int N>
void add_display_sample(const RenderOptions::Display& d, const Channels<3>& c, bool first, Color& sum) {
    Color rgb = to_color(c);
    if constexpr (N != 3) {
        const glm::dvec3 v = d.to_rgb * glm::dvec3(rgb.r, rgb.g, rgb.b);
        rgb = saturate_finite(Color(float(v.x), float(v.y), float(v.z)));
    }
    const Color shown = display_map(rgb, d.tonemap, d.scale);
    sum = first ? shown : sum + shown;  // each ≤ 1: at most spp ≤ 4096
}

// Traces the queued samples as one packet, shades it in N channels, and adds
// each sample to its pixel's sums in the order of the pixel's samples (so the
// sums do not depend on how samples are packed). The sums are RGB, or XYZ
// in a spectral frame: each sample's wavelengths become XYZ here. Empties
// the queue.
template <int N>
void trace(const Frame& f, SampleQueue& q, TileSums& sums, std::vector<Channels<N>>& shares,
           std::vector<Channels<3>>& film_shares, RayCounts& counts) {
    constexpr int W = packet_width;
    const std::size_t nl = f.shade.light_shares;
    RayHitPacket rh;
    alignas(64) int valid[W];
    vec2 pix[W];
    std::uint32_t pixel[W], sample[W];
    // Lanes past the queue repeat its first sample, inactive. Loops over
    // all lanes without branches: SIMD code.
    int x[W], y[W];
    for (int i = 0; i < W; ++i) {
        const bool on = i < q.n;
        x[i] = on ? q.x[i] : q.x[0];
        y[i] = on ? q.y[i] : q.y[0];
        valid[i] = on ? -1 : 0;
        pixel[i] = std::uint32_t(y[i]) * std::uint32_t(f.camera.width) + std::uint32_t(x[i]);
        sample[i] = on ? q.g[i] : q.g[0];
    }
    if (f.strata == 1) {
        // The pixel centres (sample_position is for strata > 1).
        for (int i = 0; i < W; ++i) pix[i] = vec2(float(x[i]) + 0.5f, float(y[i]) + 0.5f);
    } else {
        for (int i = 0; i < W; ++i) pix[i] = sample_position(f, x[i], y[i], i < q.n ? q.s[i] : q.s[0], sample[i]);
    }
    counts.primary += std::uint64_t(q.n);
    ++counts.packets;
    make_camera_rays(f.camera, pix, valid, rh.ray);
    f.accel.intersect(valid, rh, true);
    // Each lane's colour and shares in the film's three channels: RGB, or
    // the XYZ of a spectral sample, summed over the packet's passes (the
    // bins' groups of wavelengths; one for stratified).
    ShadedSampleN<N> res[W];
    Channels<3> color[W];  // spectral: the XYZ of each lane
    const auto film_color = [&](int i) -> const Channels<3>& {
        if constexpr (N == 3) return res[i].color;
        else return color[i];
    };
    const PacketHits hits{&rh, valid, pix, pixel, sample};
    PacketGeometry<N> geometry;
    prepare_packet(f.shade, hits, geometry);
    if constexpr (N == 3) {
        std::fill(shares.begin(), shares.end(), Channels<N>(0.f));
        shade(f.shade, hits, geometry.hits, geometry.few_triangles(), geometry.lanes, LaneWavelengths<3>{}, res, shares.data(), counts.lighting);
    } else {
        std::fill(film_shares.begin(), film_shares.end(), Channels<3>(0.f));
        for (int i = 0; i < W; ++i) color[i] = Channels<3>(0.f);
        LaneWavelengths<N> wavelengths;
        const std::vector<SpectralPass>& passes = f.spectral->passes;
        for (std::size_t p = 0; p < passes.size(); ++p) {
            set_lane_wavelengths(wavelengths, *f.spectral, passes[p], pixel, sample);
            std::fill(shares.begin(), shares.end(), Channels<N>(0.f));
            // The geometry once per packet: each group of wavelengths but
            // the last shades a copy of it.
            if (p + 1 == passes.size()) {
                shade(f.shade, hits, geometry.hits, geometry.few_triangles(), geometry.lanes, wavelengths, res, shares.data(), counts.lighting);
            } else {
                ShadeLanesN<N> lanes = geometry.lanes;
                shade(f.shade, hits, geometry.hits, geometry.few_triangles(), lanes, wavelengths, res, shares.data(), counts.lighting);
            }
            for (int i = 0; i < q.n; ++i) {
                color[i] = saturate_finite(color[i] + to_xyz(wavelengths, i, res[i].color));
                for (std::size_t j = 0; j < nl; ++j)
                    film_shares[j * W + i] += to_xyz(wavelengths, i, shares[j * W + std::size_t(i)]);
            }
        }
    }
    // With one sample per pixel (in a frame, or a batch), each is its
    // pixel's first: no count to keep.
    const bool single = f.strata == 1;
    for (int i = 0; i < q.n; ++i) {
        const int k = (q.y[i] - sums.y0) * tile_size + (q.x[i] - sums.x0);
        // Every sample's colour, share and albedo is finite (shade saturates
        // its sums); only the sums over samples can overflow, and saturate.
        const bool first = single || sums.samples[k]++ == 0;
        const Channels<3>& c = film_color(i);
        if (first) {
            // Channel by channel: shade writes each lane's channels apart,
            // and a load across two of those stores waits for both.
            for (int ch = 0; ch < 3; ++ch) sums.color[k].c[ch] = c.c[ch];
        } else {
            sums.color[k] = saturate_finite(sums.color[k] + c);
        }
        if (f.display) add_display_sample<N>(*f.display, c, first, sums.display[k]);
        for (std::size_t j = 0; j < nl; ++j) {
            Channels<3>& sum = sums.lights[j * TileSums::pixels + k];
            if constexpr (N == 3) sum = saturate_finite(sum + shares[j * W + i]);
            else sum = saturate_finite(sum + film_shares[j * W + i]);
        }
        if (!f.shade.aovs) continue;
        ShadedSample& a = sums.aov[k];
        if (res[i].hit) {
            ++sums.hits[k];
            a.depth += res[i].depth;
            a.normal += res[i].normal;
            a.position += res[i].position;
            a.albedo = saturate_finite(a.albedo + res[i].albedo);
        }
        if (first) a.object = res[i].object;
    }
    q.n = 0;
}

// Queues the tile's pixel samples block by block (4×4 neighbours: coherent
// packets), and within a block round by round, tracing each full packet.
// With batches, the samples of the pixels' batch `b` of this call.
template <int N>
void queue_samples(const Frame& f, int x1, int y1, TileSums& sums, std::vector<Channels<N>>& shares,
                   std::vector<Channels<3>>& film_shares, RayCounts& counts, int b = 0) {
    constexpr int W = packet_width;
    const int spp = f.strata * f.strata;
    SampleQueue q;
    for (int by = sums.y0; by < y1; by += block_h) {
        for (int bx = sums.x0; bx < x1; bx += block_w) {
            // A whole block into an empty queue: its lanes in order, as
            // the loop below would queue them, but with vector stores,
            // which trace's vector loads need not wait for.
            if (!f.batches && q.n == 0 && bx + block_w <= x1 && by + block_h <= y1) {
                for (int s = 0; s < spp; ++s) {
                    for (int i = 0; i < W; ++i) {
                        q.x[i] = bx + i % block_w;
                        q.y[i] = by + i / block_w;
                        q.s[i] = s;
                        q.g[i] = std::uint32_t(s);
                    }
                    q.n = W;
                    trace(f, q, sums, shares, film_shares, counts);
                }
                continue;
            }
            for (int s = 0; s < spp; ++s) {
                for (int i = 0; i < W; ++i) {
                    const int x = bx + i % block_w, y = by + i / block_w;
                    bool on = (x < x1) & (y < y1);
                    std::uint32_t g = std::uint32_t(s);
                    if (f.batches && on) {
                        const std::size_t k = f.window.index(x, y);
                        on = b < f.batches->count[k];
                        g = f.batches->moments[k].n * std::uint32_t(spp) + std::uint32_t(s);
                    }
                    // Written at the queue's end either way; counted only when valid.
                    q.x[q.n] = x;
                    q.y[q.n] = y;
                    q.s[q.n] = s;
                    q.g[q.n] = g;
                    q.n += on;
                    if (q.n == W) trace(f, q, sums, shares, film_shares, counts);
                }
            }
        }
    }
    if (q.n > 0) trace(f, q, sums, shares, film_shares, counts);
}

// The tile's sums become its pixels: the box filter's average, and the AOVs
// averaged over the samples that hit something.
void resolve(const Frame& f, const TileSums& sums, int x1, int y1, Film& film) {
    const std::size_t nl = f.shade.light_shares;
    const int spp = f.strata * f.strata;
    const float inv_spp = 1.f / float(spp);
    if (spp == 1 && !f.batches && !f.display && !nl && !f.shade.aovs) {
        // Only colours, one sample each: the tile's rows as they are.
        for (int y = sums.y0; y < y1; ++y) {
            const Channels<3>* from = sums.color + (y - sums.y0) * tile_size;
            Color* to = film.color.data() + f.window.index(sums.x0, y);
            for (int x = 0; x < x1 - sums.x0; ++x) to[x] = to_color(from[x]);
        }
        return;
    }
    for (int y = sums.y0; y < y1; ++y) {
        for (int x = sums.x0; x < x1; ++x) {
            const int i = (y - sums.y0) * tile_size + (x - sums.x0);
            const std::size_t k = f.window.index(x, y);
            if (f.batches) {
                // The batches are in the moments and the layers already.
                const PixelMoments& m = f.batches->moments[k];
                film.color[k] = Color(float(m.mean[0]), float(m.mean[1]), float(m.mean[2]));
            } else {
                const Channels<3> c = sums.color[i];
                film.color[k] = to_color(spp == 1 ? c : c * inv_spp);  // finite times ≤ 1
                if (f.display) film.display[k] = spp == 1 ? sums.display[i] : sums.display[i] * inv_spp;
                for (std::size_t j = 0; j < nl; ++j)
                    film.lights[j][k] = to_color(sums.lights[j * TileSums::pixels + i] * inv_spp);
            }
            if (!f.shade.aovs) continue;
            const ShadedSample& a = sums.aov[i];
            const float inv_hits = sums.hits[i] ? 1.f / float(sums.hits[i]) : 0.f;
            if (!film.depth.empty()) film.depth[k] = a.depth * inv_hits;
            const vec3 n = normalize_or(a.normal, vec3(0.f));
            if (!film.normal.empty()) film.normal[k] = n;
            // In world coordinates: the scene's are relative to Scene::origin.
            if (!film.position.empty()) film.position[k] = vec3(dvec3(a.position * inv_hits) + f.scene.origin);
            if (!film.albedo.empty()) film.albedo[k] = a.albedo * inv_hits;
            if (!film.object.empty()) film.object[k] = a.object;
            if (!film.window_depth.empty()) film.window_depth[k] = sums.hits[i] ? window_depth(f.depth_map, a.depth * inv_hits) : 1.f;
            if (!film.eye_normal.empty()) film.eye_normal[k] = eye_vector(f.camera, n);
            if (!film.coverage.empty()) {
                // With batches the hits are over every batch this call traced.
                const float traced = f.batches ? float(f.batches->count[k]) * float(spp) : float(spp);
                film.coverage[k] = float(sums.hits[i]) / traced;
            }
        }
    }
}

// One batch of the tile's pixels that have one (RenderOptions::batches):
// its value joins the pixel's moments and its display and light shares the
// film's sums; the colour sums start again for the next batch.
void resolve_batch(const Frame& f, TileSums& sums, int x1, int y1, Film& film, int b) {
    const std::size_t nl = f.shade.light_shares;
    const float inv_spp = 1.f / float(f.strata * f.strata);
    for (int y = sums.y0; y < y1; ++y) {
        for (int x = sums.x0; x < x1; ++x) {
            const std::size_t k = f.window.index(x, y);
            if (b >= f.batches->count[k]) continue;
            const int i = (y - sums.y0) * tile_size + (x - sums.x0);
            const Color v = to_color(sums.color[i] * inv_spp);
            PixelMoments& m = f.batches->moments[k];
            ++m.n;
            for (int c = 0; c < 3; ++c) {
                const double d = double((&v.r)[c]) - m.mean[c];
                m.mean[c] += d / m.n;
                m.m2[c] += d * (double((&v.r)[c]) - m.mean[c]);
            }
            if (f.display) film.display[k] = film.display[k] + sums.display[i] * inv_spp;
            for (std::size_t j = 0; j < nl; ++j) {
                film.lights[j][k] = saturate_finite(film.lights[j][k] + to_color(sums.lights[j * TileSums::pixels + i] * inv_spp));
                sums.lights[j * TileSums::pixels + i] = Channels<3>(0.f);
            }
            sums.samples[i] = 0;
        }
    }
}

// Tile (tx, ty) of the image, only its pixels in `window`.
template <int N>
void render_tile(const Frame& f, const PixelWindow& window, Film& film, int tx, int ty, TileSums& sums,
                 RayCounts& counts) {
    const std::size_t nl = f.shade.light_shares;
    start_tile(sums, std::max(tx * tile_size, window.x0), std::max(ty * tile_size, window.y0), nl, f.shade.aovs);
    const int x1 = std::min((tx + 1) * tile_size, window.x1), y1 = std::min((ty + 1) * tile_size, window.y1);
    std::vector<Channels<N>> shares(nl * packet_width);
    std::vector<Channels<3>> film_shares(N == 3 ? 0 : nl * packet_width);
    if (f.batches) {
        int most = 0;
        for (int y = sums.y0; y < y1; ++y)
            for (int x = sums.x0; x < x1; ++x) most = std::max(most, int(f.batches->count[f.window.index(x, y)]));
        for (int b = 0; b < most; ++b) {
            queue_samples(f, x1, y1, sums, shares, film_shares, counts, b);
            resolve_batch(f, sums, x1, y1, film, b);
        }
    } else {
        queue_samples(f, x1, y1, sums, shares, film_shares, counts);
    }
    resolve(f, sums, x1, y1, film);
}

}  // namespace

Film render(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options, RenderStats& stats) {
    const RenderFpMode fp_mode;
    Frame f{scene, accel, plan, make_camera_frame(scene.camera, scene.image.width, scene.image.height), {}, {}, {}};
    LightingContext& lighting = f.shade.lighting;
    lighting.lights = scene.lights;
    // A batch takes its own number of each area light's samples.
    std::vector<Light> batch_lights;
    if (options.batches) {
        batch_lights = scene.lights;
        for (std::size_t j = 0; j < batch_lights.size(); ++j)
            if (auto* a = std::get_if<AreaLight>(&batch_lights[j])) a->samples = options.batches->light_samples.at(j);
        lighting.lights = batch_lights;
    }
    f.batches = options.batches;
    lighting.accel = &accel;
    lighting.ambient = plan.ambient;
    lighting.specular = plan.specular;
    lighting.seed_key = f.seed_key = seed_key(scene.image.seed);
    const bool infinite = infinite_viewer(scene.camera);
    if (options.constant_half_vectors && f.camera.type == CameraType::orthographic && infinite)
        lighting.constant_half = make_constant_half_vectors(scene.lights, -f.camera.forward);
    // GL_LIGHT_MODEL_LOCAL_VIEWER where it differs from what the rays see.
    if (infinite != (f.camera.type == CameraType::orthographic)) {
        lighting.view = infinite ? LightingContext::View::infinite : LightingContext::View::local;
        lighting.view_axis = -f.camera.forward;
        lighting.view_eye = f.camera.eye;
    }
    f.strata = int(std::lround(std::sqrt(double(scene.image.spp))));
    f.jitter = scene.image.jitter && f.strata > 1;
    f.spectral = options.spectral;
    // With one RGB sample a pixel, a pixel's display value is display_map of
    // its colour, which the writer makes from the colour layer itself
    // (render/image_output.cpp): the layer would be a copy of that work.
    const bool displayed_colour = f.strata == 1 && !f.batches && !f.spectral;
    if (options.display && !displayed_colour) f.display = &*options.display;

    for (unsigned g = 0; g < accel.geometry_count(); ++g) {
        const GeometryRef& ref = accel.geometry(g);
        const Mesh* m = ref.kind == GeometryRef::Kind::mesh ? &scene.meshes[ref.index] : nullptr;
        f.mesh_of.push_back(m);
        // An orthographic camera's rays start all over its view plane.
        const std::optional<Bounds> b = m ? mesh_bounds(*m) : std::nullopt;
        f.may_be_wide.push_back(b && (f.camera.type == CameraType::orthographic ||
                                      may_be_wide(vec3(b->min), vec3(b->max), f.camera.eye)));
    }
    // A spectral frame lights its vertices per sample (shading/vertex_lighting.h).
    VertexCache vertex_cache(scene, lighting, f.camera,
                             {plan.vertex_lighting && !f.spectral, plan.shadows, plan.aov_lights});
    ShadeFrame& sf = f.shade;
    sf.scene = &scene;
    sf.camera = f.camera;
    sf.vertex_cache = &vertex_cache;
    sf.mesh_of = f.mesh_of;
    sf.may_be_wide = f.may_be_wide;
    sf.shadows = plan.shadows;
    sf.per_pixel_lighting = plan.per_pixel_lighting;
    sf.aovs = plan.aov_depth || plan.aov_normal || plan.aov_position || plan.aov_albedo || plan.aov_object ||
              plan.aov_window_depth || plan.aov_eye_normal || plan.aov_alpha;
    if (plan.aov_window_depth) f.depth_map = make_depth_map(scene.camera);
    sf.light_shares = plan.aov_lights ? scene.lights.size() : 0;
    const std::unique_ptr<DiffuseTextures> textures = options.textures ? nullptr : DiffuseTextures::make(scene, f.camera);
    sf.textures = options.textures ? options.textures : textures.get();

    const PixelWindow window = options.window.value_or(PixelWindow{0, 0, scene.image.width, scene.image.height});
    if (window.x0 < 0 || window.y0 < 0 || window.x1 > scene.image.width || window.y1 > scene.image.height ||
        window.width() <= 0 || window.height() <= 0)
        throw std::invalid_argument("render: the window is not a part of the image");
    f.window = window;
    Film film;
    film.x0 = window.x0;
    film.y0 = window.y0;
    film.width = window.width();
    film.height = window.height();
    film.full_width = scene.image.width;
    film.full_height = scene.image.height;
    const std::size_t n = std::size_t(film.width) * film.height;
    allocate_layer(film.color, n);  // every pixel is written by render_tile
    // Batches add to the display layer.
    if (f.display && f.batches) allocate_layer(film.display, n, Color(0.f));
    else if (f.display) allocate_layer(film.display, n);
    if (plan.aov_depth) allocate_layer(film.depth, n, 0.f);
    if (plan.aov_normal) allocate_layer(film.normal, n, vec3(0.f));
    if (plan.aov_position) allocate_layer(film.position, n, vec3(0.f));
    if (plan.aov_albedo) allocate_layer(film.albedo, n, Color(0.f));
    if (plan.aov_object) allocate_layer(film.object, n, -1.f);
    if (plan.aov_lights) film.lights.assign(scene.lights.size(), std::vector<Color>(n, Color(0.f)));
    if (plan.aov_window_depth) allocate_layer(film.window_depth, n, 1.f);
    if (plan.aov_eye_normal) allocate_layer(film.eye_normal, n, vec3(0.f));
    if (plan.aov_alpha) allocate_layer(film.coverage, n, 0.f);

    // The tiles of the image that meet the window: the same grid whatever
    // the window, though nothing but the pixel decides a pixel's value.
    const int tx0 = window.x0 / tile_size, ty0 = window.y0 / tile_size;
    const int tiles_x = (window.x1 + tile_size - 1) / tile_size - tx0;
    const int tiles_y = (window.y1 + tile_size - 1) / tile_size - ty0;
    const int tiles = tiles_x * tiles_y;
    std::atomic<std::uint64_t> primary{0}, packets{0}, shadow{0}, highlights{0}, vertices{0};
    const int channels = f.spectral ? f.spectral->count : 3;
    std::atomic<int> done{0};
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& r) {
        const RenderFpMode fp_mode;
        RayCounts counts;
        const std::unique_ptr<TileSums> sums = std::make_unique<TileSums>();  // 30 KB and more: not on the stack
        for (int t = r.begin(); t != r.end(); ++t) {
            if (options.cancel && options.cancel->load(std::memory_order_relaxed)) break;
            const int tx = tx0 + t % tiles_x, ty = ty0 + t / tiles_x;
            switch (channels) {
            case 4: render_tile<4>(f, window, film, tx, ty, *sums, counts); break;
            case 8: render_tile<8>(f, window, film, tx, ty, *sums, counts); break;
            case 16: render_tile<16>(f, window, film, tx, ty, *sums, counts); break;
            default: render_tile<3>(f, window, film, tx, ty, *sums, counts); break;
            }
            const int d = ++done;
            if (options.progress) options.progress(double(d) / tiles);
        }
        primary += counts.primary;
        packets += counts.packets;
        shadow += counts.lighting.shadow_rays;
        highlights += counts.lighting.highlights;
        vertices += counts.lighting.vertex_evaluations;
    });
    stats.primary_rays += primary;
    stats.primary_packets += packets;
    stats.shadow_rays += shadow + vertex_cache.shadow_rays();
    stats.vertex_evaluations += vertex_cache.evaluations() + vertices;
    stats.highlights += highlights + vertex_cache.highlights();
    stats.film_bytes += film_bytes(film);
    return film;
}

}  // namespace glanz
