#include "render/render.h"

#include "core/fp_mode.h"
#include "core/sequence.h"
#include "lighting/shade_lanes.h"
#include "scene/camera.h"
#include "shading/gouraud.h"
#include "shading/phong_shading.h"
#include "shading/surface.h"
#include "shading/vertex_lighting.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <sys/mman.h>
#include <chrono>
#include <cmath>

namespace glanz {

namespace {

constexpr int tile_size = 16;
// Samples queue in blocks of 4 × (packet_width / 4) pixels: neighbours, so
// that a packet's rays are coherent.
constexpr int block_w = 4, block_h = packet_width / block_w;

struct Frame {
    const Scene& scene;
    const Accel& accel;
    const Plan& plan;
    CameraFrame camera;
    LightingContext lighting;
    VertexCache* vertex_cache = nullptr;
    std::vector<const Mesh*> mesh_of;  // by Embree geometry id; null for the spheres
    int strata = 1;  // n, with spp = n·n
    int sets = 1, set = 0;  // RenderOptions::sample_sets, sample_set
    std::uint32_t set_seed = 0;
    bool jitter = false;
    bool aovs = false;  // any per-pixel AOV besides the lights layers
};

// Position of sample s of pixel (x, y) on the image plane, in pixels.
vec2 sample_position(const Frame& f, int x, int y, int s) {
    if (f.strata == 1) return {x + 0.5f, y + 0.5f};
    const int sx = s % f.strata, sy = s / f.strata;
    float jx = 0.5f, jy = 0.5f;
    if (f.jitter) {
        const std::uint32_t pixel = std::uint32_t(y) * std::uint32_t(f.camera.width) + std::uint32_t(x);
        jx = rng_uniform(pixel, std::uint32_t(s), 0);
        jy = rng_uniform(pixel, std::uint32_t(s), 1);
    }
    return {x + (sx + jx) / f.strata, y + (sy + jy) / f.strata};
}

// Accumulators for one pixel sample.
// Only color and hit are always set; the AOV fields are written (and read)
// only when the plan has AOVs, so arrays of these need no zeroing.
struct SampleResult {
    Color color;
    bool hit;
    float depth, object;
    vec3 normal, position;
    Color albedo;
};

void clear_aovs(SampleResult& r) {
    r.depth = 0;
    r.object = -1;
    r.normal = r.position = vec3(0.f);
    r.albedo = Color(0.f);
}

void shade_packet(const Frame& f, const RayHitPacket& rh, const int* valid, const vec2* pix, const std::uint32_t* pixel,
                  const std::uint32_t* sample, SampleResult* res, Color* shares, std::uint64_t& shadow_rays) {
    constexpr int W = packet_width;
    const Scene& scene = f.scene;
    const bool specular = f.lighting.specular;
    const std::size_t nl = f.plan.aov_lights ? scene.lights.size() : 0;

    // The mesh hits first, all lanes at once.
    MeshHit hits[W];
    bool any_mesh = false;
    for (int i = 0; i < W; ++i) {
        const unsigned g = rh.hit.geomID[i];
        const Mesh* m = valid[i] && g != invalid_id ? f.mesh_of[g] : nullptr;
        hits[i] = {m, rh.hit.primID[i], m && (m->shading.algorithm != ShadingAlgorithm::phong || m->shading.normalize)};
        any_mesh |= m != nullptr;
    }
    ShadeLanes lanes;  // lanes[i] active: lit per pixel (Phong shading, spheres)
    int back[W] = {};
    if (any_mesh) {
        // The mesh frames fill every lane's geometry; the rest is cleared.
        clear_lane_materials(lanes);
        make_mesh_lanes(hits, rh, lanes, back);
    } else {
        clear_lanes(lanes);
    }
    bool centroid[W] = {}, any_centroid = false;  // flat shading at the centroid

    for (int i = 0; i < W; ++i) {
        res[i].color = Color(0.f);
        res[i].hit = false;
        if (f.aovs) clear_aovs(res[i]);
        if (!valid[i]) continue;
        if (rh.hit.geomID[i] == invalid_id) {
            res[i].color = scene.image.background;
            continue;
        }
        const vec3 d = rh.ray.direction(i);
        res[i].hit = true;
        if (f.aovs) res[i].depth = rh.ray.tfar[i] * glm::dot(d, f.camera.forward);
        const Material* material = nullptr;
        if (!hits[i].mesh) {
            const Sphere& s = scene.spheres[rh.hit.primID[i]];
            material = &scene.materials[s.material];
            ShadePoint sp = shade_point_on_sphere(s, rh.ray.origin(i), d, rh.ray.tfar[i], *material);
            sp.pixel = pixel[i];
            sp.sample = sample[i];
            set_lane(lanes, i, sp, specular);
            if (f.aovs) res[i].object = float(s.object);
        } else {
            const Mesh& m = *hits[i].mesh;
            const int mi = int(&m - scene.meshes.data());
            material = &scene.materials[m.material];
            set_lane_material(lanes, i, *material, specular);
            lanes.pixel[i] = pixel[i];
            lanes.sample[i] = sample[i];
            if (f.aovs) res[i].object = float(m.object);
            const Shading& sh = m.shading;
            if (m.emitter >= 0) {
                // The camera sees an area light's emitting side with its radiance.
                const AreaLight& al = std::get<AreaLight>(scene.lights[m.emitter]);
                res[i].color = !back[i] || al.two_sided ? saturate_finite(al.radiance) : Color(0.f);
                // The emitter's own layer holds what the camera sees of it.
                for (std::size_t j = 0; j < nl; ++j) shares[j * W + i] = j == std::size_t(m.emitter) ? res[i].color : Color(0.f);
                material = nullptr;  // an emitter has no albedo
            } else if (sh.algorithm == ShadingAlgorithm::phong) {
                lanes.active[i] = 1;
            } else if (sh.algorithm == ShadingAlgorithm::gouraud) {
                const uvec3 tri = m.triangles[hits[i].prim];
                vec3 b = barycentrics(rh.hit.u[i], rh.hit.v[i]);
                if (sh.interpolation == Interpolation::screen)
                    b = screen_barycentrics(f.camera, m.positions[tri.x], m.positions[tri.y], m.positions[tri.z],
                                            pix[i].x, pix[i].y, b);
                VertexCache& vc = *f.vertex_cache;
                const bool bk = back[i] != 0;
                res[i].color = saturate_finite(vc.color(mi, tri.x, bk) * b.x + vc.color(mi, tri.y, bk) * b.y +
                                               vc.color(mi, tri.z, bk) * b.z);
                for (std::size_t j = 0; j < nl; ++j)
                    shares[j * W + i] = vc.share(mi, tri.x, bk, j) * b.x + vc.share(mi, tri.y, bk, j) * b.y +
                                        vc.share(mi, tri.z, bk, j) * b.z;
            } else if (sh.flat_at == FlatAt::centroid) {
                // The model at the centroid with the face normal (set below,
                // in a copy of the lanes, after the AOVs took the hit's own).
                centroid[i] = any_centroid = true;
            } else {
                // OpenGL's provoking vertex: the last one by default.
                const uvec3 tri = m.triangles[hits[i].prim];
                const unsigned v = sh.flat_at == FlatAt::last ? tri.z : tri.x;
                res[i].color = f.vertex_cache->color(mi, v, back[i] != 0);
                for (std::size_t j = 0; j < nl; ++j) shares[j * W + i] = f.vertex_cache->share(mi, v, back[i] != 0, j);
            }
        }
        if (f.aovs) {
            res[i].normal = lanes.n[i];
            res[i].position = lanes.p[i];
            res[i].albedo = material ? material->diffuse : Color(0.f);
        }
    }

    auto light = [&](const ShadeLanes& s, bool shadows) {
        ColorLanes col;
        // Per-light shares go straight to the packet's share buffer, whose
        // lanes that are not lit here stay as they are.
        std::vector<Color> lane_shares(nl ? nl * W : 0);
        eval_lighting(f.lighting, s, shadows, col, nl ? lane_shares.data() : nullptr, shadow_rays);
        for (int i = 0; i < W; ++i) {
            if (!s.active[i]) continue;
            res[i].color = col[i];
            for (std::size_t j = 0; j < nl; ++j) shares[j * W + i] = lane_shares[j * W + i];
        }
    };
    bool any_lit = false;
    for (int i = 0; i < W; ++i) any_lit = any_lit || lanes.active[i];
    if (any_lit && f.plan.per_pixel_lighting) light(lanes, f.plan.shadows);
    if (any_centroid) {
        ShadeLanes c = lanes;
        for (int i = 0; i < W; ++i) {
            c.active[i] = centroid[i];
            if (!centroid[i]) continue;
            const Mesh& m = *hits[i].mesh;
            const uvec3 tri = m.triangles[hits[i].prim];
            const vec3 p = (m.positions[tri.x] + m.positions[tri.y] + m.positions[tri.z]) / 3.f;
            c.p.set(i, p);
            c.p_shadow.set(i, p);
            c.lifted[i] = 0;
            c.n.set(i, c.ng[i]);
            c.e.set(i, view_vector(f.camera, p));
        }
        light(c, false);
    }
}

// The pixel samples of one tile that wait for a packet, as arrays.
struct SampleQueue {
    int x[packet_width], y[packet_width], s[packet_width];
    int n = 0;
};

// One tile's sums over each pixel's samples (the AOV sums only when the
// plan has AOVs), indexed by the pixel's place in the tile.
struct TileSums {
    static constexpr int pixels = tile_size * tile_size;
    Color color[pixels];
    int samples[pixels] = {}, hits[pixels] = {};
    SampleResult aov[pixels];
    std::vector<Color> lights;  // [j · pixels + k], for the `lights` AOV
};

void render_tile(const Frame& f, Film& film, int tx, int ty, std::uint64_t& primary, std::uint64_t& packets,
                 std::uint64_t& shadow) {
    constexpr int W = packet_width;
    const int x0 = tx * tile_size, y0 = ty * tile_size;
    const int x1 = std::min(x0 + tile_size, film.width), y1 = std::min(y0 + tile_size, film.height);
    const int spp = f.strata * f.strata;
    const float inv_spp = 1.f / float(spp);
    const std::size_t nl = f.plan.aov_lights ? f.scene.lights.size() : 0;
    std::vector<Color> shares(nl * W);
    TileSums sums;
    sums.lights.assign(nl * TileSums::pixels, Color(0.f));
    if (f.aovs)
        for (SampleResult& a : sums.aov) clear_aovs(a);

    // Traces the queued samples as one packet and adds each to its pixel's
    // sums, in the order of the pixel's samples (so the sums do not depend
    // on how samples are packed).
    SampleQueue q;
    auto trace = [&] {
        RayHitPacket rh;
        alignas(64) int valid[W];
        vec2 pix[W];
        std::uint32_t pixel[W], sample[W];
        for (int i = 0; i < W; ++i) {
            // Lanes past the queue repeat its first sample, inactive.
            const bool on = i < q.n;
            const int x = on ? q.x[i] : q.x[0], y = on ? q.y[i] : q.y[0], s = on ? q.s[i] : q.s[0];
            valid[i] = on ? -1 : 0;
            pixel[i] = std::uint32_t(y) * std::uint32_t(film.width) + std::uint32_t(x);
            sample[i] = std::uint32_t(s);
            pix[i] = sample_position(f, x, y, s);
        }
        primary += std::uint64_t(q.n);
        ++packets;
        make_camera_rays(f.camera, pix, valid, rh.ray);
        f.accel.intersect(valid, rh, true);
        SampleResult res[W];
        std::fill(shares.begin(), shares.end(), Color(0.f));
        shade_packet(f, rh, valid, pix, pixel, sample, res, shares.data(), shadow);
        for (int i = 0; i < q.n; ++i) {
            const int k = (q.y[i] - y0) * tile_size + (q.x[i] - x0);
            // Every sample's colour is finite (shade_packet saturates its
            // sums); only the sum over samples can overflow.
            const bool first = sums.samples[k]++ == 0;
            sums.color[k] = first ? res[i].color : saturate_finite(sums.color[k] + res[i].color);
            for (std::size_t j = 0; j < nl; ++j) sums.lights[j * TileSums::pixels + k] += shares[j * W + i];
            if (!f.aovs) continue;
            SampleResult& a = sums.aov[k];
            if (res[i].hit) {
                ++sums.hits[k];
                a.depth += res[i].depth;
                a.normal += res[i].normal;
                a.position += res[i].position;
                a.albedo += res[i].albedo;
            }
            if (first) a.object = res[i].object;
        }
        q.n = 0;
    };

    // Samples queue block by block (4×4 neighbours: coherent packets), and
    // within a block round by round. Pixel p takes samples first + j·sets:
    // all of them (sets = 1), or those of set f.set, which the queue packs
    // into full packets although each block holds only some of them.
    const int rounds = (spp + f.sets - 1) / f.sets;
    for (int by = y0; by < y1; by += block_h) {
        for (int bx = x0; bx < x1; bx += block_w) {
            int first[W];
            for (int i = 0; i < W; ++i) {
                const int x = bx + i % block_w, y = by + i / block_w;
                const std::uint32_t p = std::uint32_t(y) * std::uint32_t(film.width) + std::uint32_t(x);
                first[i] = f.sets == 1 ? 0 : ((f.set - sample_set_of(p, 0, f.sets, f.set_seed)) % f.sets + f.sets) % f.sets;
            }
            for (int j = 0; j < rounds; ++j) {
                for (int i = 0; i < W; ++i) {
                    const int x = bx + i % block_w, y = by + i / block_w, s = first[i] + j * f.sets;
                    // Written at the queue's end either way; counted only when valid.
                    q.x[q.n] = x;
                    q.y[q.n] = y;
                    q.s[q.n] = s;
                    q.n += (x < x1) & (y < y1) & (s < spp);
                    if (q.n == W) trace();
                }
            }
        }
    }
    if (q.n > 0) trace();

    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const int i = (y - y0) * tile_size + (x - x0);
            const std::size_t k = film.index(x, y);
            // A pixel without samples in this pass (another set's) stays black.
            const Color c = sums.samples[i] ? sums.color[i] : Color(0.f);
            film.color[k] = spp == 1 ? c : c * inv_spp;  // finite times ≤ 1
            for (std::size_t j = 0; j < nl; ++j) film.lights[j][k] = sums.lights[j * TileSums::pixels + i] * inv_spp;
            if (!f.aovs) continue;
            const SampleResult& a = sums.aov[i];
            const float inv_hits = sums.hits[i] ? 1.f / float(sums.hits[i]) : 0.f;
            if (!film.depth.empty()) film.depth[k] = a.depth * inv_hits;
            if (!film.normal.empty()) film.normal[k] = normalize_or(a.normal, vec3(0.f));
            if (!film.position.empty()) film.position[k] = a.position * inv_hits;
            if (!film.albedo.empty()) film.albedo[k] = a.albedo * inv_hits;
            if (!film.object.empty()) film.object[k] = a.object;
        }
    }
}

}  // namespace

int sample_set_of(std::uint32_t pixel, int s, int sets, std::uint32_t seed) {
    return int((hash_combine(hash_u32(pixel), seed) + std::uint32_t(s)) % std::uint32_t(sets));
}

void advise_huge_pages(void* data, std::size_t bytes) {
    constexpr std::uintptr_t huge = 2u << 20;
    const auto begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
}

Film render(const Scene& scene, const Accel& accel, const Plan& plan, const RenderOptions& options, RenderStats& stats) {
    const RenderFpMode fp_mode;
    Frame f{scene, accel, plan, make_camera_frame(scene.camera, scene.image.width, scene.image.height), {}, {}, {}};
    f.lighting.lights = scene.lights;
    f.lighting.accel = &accel;
    f.lighting.ambient = plan.ambient;
    f.lighting.specular = plan.specular;
    if (options.constant_half_vectors && f.camera.type == CameraType::orthographic)
        f.lighting.constant_half = make_constant_half_vectors(scene.lights, -f.camera.forward);
    f.strata = int(std::lround(std::sqrt(double(scene.image.spp))));
    f.jitter = scene.image.jitter && f.strata > 1;
    f.sets = std::max(1, options.sample_sets);
    f.set = options.sample_set;
    f.set_seed = options.sample_set_seed;
    f.aovs = plan.aov_depth || plan.aov_normal || plan.aov_position || plan.aov_albedo || plan.aov_object;

    for (unsigned g = 0; g < accel.geometry_count(); ++g) {
        const GeometryRef& ref = accel.geometry(g);
        f.mesh_of.push_back(ref.kind == GeometryRef::Kind::mesh ? &scene.meshes[ref.index] : nullptr);
    }

    VertexCache vertex_cache(scene, f.lighting, f.camera, {plan.vertex_lighting, plan.shadows, plan.aov_lights});
    f.vertex_cache = &vertex_cache;

    Film film;
    film.width = scene.image.width;
    film.height = scene.image.height;
    const std::size_t n = std::size_t(film.width) * film.height;
    allocate_layer(film.color, n);  // every pixel is written by render_tile
    if (plan.aov_depth) allocate_layer(film.depth, n, 0.f);
    if (plan.aov_normal) allocate_layer(film.normal, n, vec3(0.f));
    if (plan.aov_position) allocate_layer(film.position, n, vec3(0.f));
    if (plan.aov_albedo) allocate_layer(film.albedo, n, Color(0.f));
    if (plan.aov_object) allocate_layer(film.object, n, -1.f);
    if (plan.aov_lights) film.lights.assign(scene.lights.size(), std::vector<Color>(n, Color(0.f)));

    const int tiles_x = (film.width + tile_size - 1) / tile_size;
    const int tiles_y = (film.height + tile_size - 1) / tile_size;
    const int tiles = tiles_x * tiles_y;
    std::atomic<std::uint64_t> primary{0}, packets{0}, shadow{0};
    std::atomic<int> done{0};
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& r) {
        const RenderFpMode fp_mode;
        std::uint64_t p = 0, k = 0, s = 0;
        for (int t = r.begin(); t != r.end(); ++t) {
            render_tile(f, film, t % tiles_x, t / tiles_x, p, k, s);
            const int d = ++done;
            if (options.progress) options.progress(double(d) / tiles);
        }
        primary += p;
        packets += k;
        shadow += s;
    });
    stats.primary_rays += primary;
    stats.primary_packets += packets;
    stats.shadow_rays += shadow + vertex_cache.shadow_rays();
    stats.vertex_evaluations += vertex_cache.evaluations();
    return film;
}

}  // namespace glanz
