#include "shading/vertex_cache.h"

#include "core/ray_offset.h"

#include <thread>

namespace glanz {

namespace {

bool needs_vertex_colors(const Mesh& m) {
    return m.shading.algorithm == ShadingAlgorithm::gouraud ||
           (m.shading.algorithm == ShadingAlgorithm::flat && m.shading.flat_at != FlatAt::centroid);
}

int side_count(const Mesh& m) { return m.two_sided ? 2 : 1; }

// Side s of mesh m keeps its secondary colour apart (see secondary()).
bool keeps_secondary(const Scene& scene, const Mesh& m, int s) {
    const Material& mat = scene.materials[side_material(m.material, m.back_material, m.two_sided, s == 1)];
    return m.shading.separate_specular && !mat.diffuse_texture.empty();
}

}  // namespace

std::size_t vertex_cache_bytes(const Scene& scene, bool light_shares) {
    const std::size_t colors = 1 + (light_shares ? scene.lights.size() : 0);
    std::size_t bytes = 0;
    for (const Mesh& m : scene.meshes) {
        if (!needs_vertex_colors(m)) continue;
        for (int s = 0; s < side_count(m); ++s)
            bytes += m.positions.size() * (colors * sizeof(Color) * (keeps_secondary(scene, m, s) ? 2 : 1) +
                                           sizeof(std::atomic<std::uint8_t>));
    }
    return bytes;
}

VertexCache::VertexCache(const Scene& scene, const LightingContext& ctx, const CameraFrame& camera,
                         VertexCacheOptions options)
    : scene_(scene), ctx_(ctx), camera_(camera), meshes_(scene.meshes.size()) {
    if (!options.enabled) return;
    lights_ = options.light_shares ? scene.lights.size() : 0;
    for (std::size_t mi = 0; mi < scene.meshes.size(); ++mi) {
        const Mesh& m = scene.meshes[mi];
        if (!needs_vertex_colors(m)) continue;
        MeshEntry& e = meshes_[mi];
        e.shadows = vertex_shadows(m, options.shadows);
        e.clamp = m.shading.clamp_vertex_colors;
        e.separate_specular = m.shading.separate_specular;
        const std::size_t nv = m.positions.size();
        for (int s = 0; s < side_count(m); ++s) {
            Side& side = e.side[s];
            side.color.resize(nv);
            side.shares.resize(nv * lights_);
            if (keeps_secondary(scene, m, s)) {
                side.secondary.resize(nv);
                side.secondary_shares.resize(nv * lights_);
                if (lights_ && !unspecular_) {
                    unspecular_ = ctx;
                    unspecular_->specular = false;
                }
            }
            side.state = std::make_unique<std::atomic<std::uint8_t>[]>(nv);
            for (std::size_t v = 0; v < nv; ++v) side.state[v].store(0, std::memory_order_relaxed);
        }
    }
}

VertexCache::Ref VertexCache::entry(int mesh, unsigned v, bool back) {
    MeshEntry& e = meshes_[mesh];
    const int s = back && e.side[1].state ? 1 : 0;
    std::atomic<std::uint8_t>& state = e.side[s].state[v];
    if (state.load(std::memory_order_acquire) != 2) {
        std::uint8_t expected = 0;
        if (state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
            light(mesh, &v, 1, s);
            state.store(2, std::memory_order_release);
        } else {
            // Another thread is lighting this vertex: a few hundred
            // nanoseconds at most.
            while (state.load(std::memory_order_acquire) != 2) std::this_thread::yield();
        }
    }
    return {e.side[s].color[v]};
}

void VertexCache::light_vertices(int mesh, const unsigned* v, int count, bool back) {
    MeshEntry& e = meshes_[mesh];
    const int s = back && e.side[1].state ? 1 : 0;
    std::atomic<std::uint8_t>* state = e.side[s].state.get();
    // Most calls find every vertex lit: loads only.
    int k = 0;
    while (k < count && state[v[k]].load(std::memory_order_acquire) == 2) ++k;
    if (k == count) return;
    // Claim the unlit ones and light them in packets; wait for the rest
    // (lit by another thread, or repeats of a vertex claimed here) only
    // after lighting every claimed vertex, so that no two threads wait on
    // each other.
    unsigned mine[packet_width];
    int n = 0;
    bool wait = false;
    const auto flush = [&] {
        light(mesh, mine, n, s);
        for (int i = 0; i < n; ++i) state[mine[i]].store(2, std::memory_order_release);
        n = 0;
    };
    for (; k < count; ++k) {
        std::atomic<std::uint8_t>& st = state[v[k]];
        if (st.load(std::memory_order_acquire) == 2) continue;
        std::uint8_t expected = 0;
        if (!st.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
            wait = true;
            continue;
        }
        mine[n++] = v[k];
        if (n == packet_width) flush();
    }
    if (n) flush();
    if (!wait) return;
    for (k = 0; k < count; ++k)
        while (state[v[k]].load(std::memory_order_acquire) != 2) std::this_thread::yield();
}

const Color& VertexCache::share(int mesh, unsigned v, bool back, std::size_t j) const {
    const MeshEntry& e = meshes_[mesh];
    const int s = back && e.side[1].state ? 1 : 0;
    return e.side[s].shares[v * lights_ + j];
}

Color VertexCache::secondary(int mesh, unsigned v, bool back) const {
    const MeshEntry& e = meshes_[mesh];
    const Side& side = e.side[back && e.side[1].state ? 1 : 0];
    return side.secondary.empty() ? Color(0.f) : side.secondary[v];
}

Color VertexCache::secondary_share(int mesh, unsigned v, bool back, std::size_t j) const {
    const MeshEntry& e = meshes_[mesh];
    const Side& side = e.side[back && e.side[1].state ? 1 : 0];
    return side.secondary_shares.empty() ? Color(0.f) : side.secondary_shares[v * lights_ + j];
}

ShadePoint vertex_point(const Scene& scene, const CameraFrame& camera, int mesh, unsigned v, bool back) {
    const Mesh& m = scene.meshes[mesh];
    ShadePoint sp;
    sp.p = m.positions[v];
    sp.p_error = gamma_bound(1) * glm::abs(sp.p);  // a vertex is exact; only the offset rounds
    sp.n = back ? -m.normals[v] : m.normals[v];
    sp.ng = sp.n;
    sp.e = view_vector(camera, sp.p);
    sp.p_shadow = m.shadow_starts.empty() ? sp.p : m.shadow_starts[v];
    sp.lifted = false;
    sp.raw_normal = !m.normalize;
    sp.material = &scene.materials[side_material(m.material, m.back_material, m.two_sided, back)];
    sp.pixel = v;  // area lights sample per vertex, the same at every frame
    sp.sample = std::uint32_t(mesh);
    return sp;
}

bool vertex_shadows(const Mesh& m, bool frame_shadows) {
    return traces_vertex_shadows(m.shading) && frame_shadows;
}

void VertexCache::light(int mesh, const unsigned* v, int count, int s) {
    constexpr int W = packet_width;
    MeshEntry& e = meshes_[mesh];
    ShadePoint pts[W];
    bool active[W] = {};
    for (int i = 0; i < count; ++i) {
        active[i] = true;
        pts[i] = vertex_point(scene_, camera_, mesh, v[i], s == 1);
    }
    Channels<3> col[W], spec[W];
    std::vector<Channels<3>> shares(lights_ * W);
    LightingCounts counts;
    eval_lighting(ctx_, pts, active, e.shadows, col, lights_ ? shares.data() : nullptr, counts,
                  e.separate_specular ? spec : nullptr);
    Side& side = e.side[s];
    const bool split = !side.secondary.empty();
    for (int i = 0; i < count; ++i) {
        const unsigned x = v[i];
        const Color c = to_color(col[i]);
        // With the specular colour apart, each colour is clamped on its own
        // and the two are added: interpolating the sum is interpolating
        // each. Under a texture they stay apart, as the texel multiplies the
        // primary only.
        if (split) {
            const Color h = to_color(spec[i]);
            side.color[x] = e.clamp ? clamp01(c) : c;
            side.secondary[x] = e.clamp ? clamp01(h) : h;
        } else if (e.separate_specular) {
            const Color h = to_color(spec[i]);
            side.color[x] = saturate_finite(e.clamp ? clamp01(c) + clamp01(h) : c + h);
        } else {
            side.color[x] = e.clamp ? clamp01(c) : c;
        }
        for (std::size_t j = 0; j < lights_; ++j) side.shares[x * lights_ + j] = to_color(shares[j * W + std::size_t(i)]);
    }
    if (split && lights_) {
        // The shares' primary parts: the model once more without highlights,
        // whose terms are the same numbers (the stats count one evaluation).
        // An area light's highlight is in the primary colour, as all of its
        // share.
        Channels<3> unlit[W];
        std::vector<Channels<3>> primary(lights_ * W);
        LightingCounts again;
        eval_lighting(*unspecular_, pts, active, e.shadows, col, primary.data(), again, unlit);
        for (int i = 0; i < count; ++i)
            for (std::size_t j = 0; j < lights_; ++j) {
                if (std::holds_alternative<AreaLight>(ctx_.lights[j])) continue;
                Color& share = side.shares[v[i] * lights_ + j];
                const Color p = to_color(primary[j * W + std::size_t(i)]);
                side.secondary_shares[v[i] * lights_ + j] = share - p;
                share = p;
            }
    }
    evaluations_ += std::uint64_t(count);
    if (counts.shadow_rays) shadow_rays_ += counts.shadow_rays;
    if (counts.highlights) highlights_ += counts.highlights;
}

}  // namespace glanz
