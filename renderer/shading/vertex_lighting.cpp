#include "shading/vertex_lighting.h"

#include "lighting/shade_lanes.h"

#include <algorithm>
#include <vector>

namespace glanz {

template <int N>
Channels<N> light_vertices(const ShadeFrame& f, int mesh, const unsigned* v, const float* w, int count, bool back,
                           const LaneWavelengths<N>& wavelengths, int lane, Channels<N>* shares, std::size_t light_shares,
                           LightingCounts& counts) {
    constexpr int W = packet_width;
    const Mesh& m = f.scene->meshes[mesh];
    ShadeLanesN<N> lanes;
    clear_lanes(lanes);
    // Every lane at the sample's wavelengths (the loops read all lanes).
    LaneWavelengths<N>& lw = lanes;
    lw.colors = wavelengths.colors;
    lw.pass = wavelengths.pass;
    if (!lw.pass->fixed)
        for (int i = 0; i < W; ++i) {
            lw.row[i] = wavelengths.row[lane];
            lw.frac[i] = wavelengths.frac[lane];
        }
    for (int i = 0; i < count; ++i)
        set_lane(lanes, i, vertex_point(*f.scene, f.camera, mesh, v[i], back && m.two_sided), f.lighting.specular);
    ChannelLanes<N> col, spec;
    std::vector<Channels<N>> per_light(light_shares * W);
    const bool separate = m.shading.separate_specular;
    eval_lighting(f.lighting, lanes, vertex_shadows(m, f.shadows), col, light_shares ? per_light.data() : nullptr,
                  counts, separate ? &spec : nullptr);
    auto clamped = [&](Channels<N> c) {
        if (m.shading.clamp_vertex_colors)
            for (int k = 0; k < N; ++k) c.c[k] = std::clamp(c.c[k], 0.f, 1.f);
        return c;
    };
    Channels<N> out(0.f);
    for (int i = 0; i < count; ++i) out += (separate ? clamped(col[i]) + clamped(spec[i]) : clamped(col[i])) * w[i];
    for (std::size_t j = 0; j < light_shares; ++j) {
        Channels<N> sum(0.f);
        for (int i = 0; i < count; ++i) sum += per_light[j * W + std::size_t(i)] * w[i];
        shares[j * W + std::size_t(lane)] = sum;
    }
    counts.vertex_evaluations += std::uint64_t(count);
    return saturate_finite(out);
}

#define GLANZ_INSTANTIATE(N)                                                                                       \
    template Channels<N> light_vertices<N>(const ShadeFrame&, int, const unsigned*, const float*, int, bool,  \
                                           const LaneWavelengths<N>&, int, Channels<N>*, std::size_t,             \
                                           LightingCounts&);
GLANZ_INSTANTIATE(4)
GLANZ_INSTANTIATE(8)
GLANZ_INSTANTIATE(16)
#undef GLANZ_INSTANTIATE

}  // namespace glanz
