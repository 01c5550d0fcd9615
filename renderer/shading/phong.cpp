#include "shading/phong.h"

#include "lighting/shade_lanes.h"

namespace glanz {

template <int N>
void shade_phong(const ShadeFrame& frame, const ShadeLanesN<N>& lanes, bool shadows, ShadedSampleN<N>* out,
                 Channels<N>* shares, LightingCounts& counts) {
    constexpr int W = packet_width;
    const std::size_t nl = frame.light_shares;
    ChannelLanes<N> col;
    // The shares of the lit lanes only: the other lanes' entries in the
    // packet's share buffer belong to other algorithms.
    std::vector<Channels<N>> lane_shares(nl * W);
    eval_lighting(frame.lighting, lanes, shadows, col, nl ? lane_shares.data() : nullptr, counts);
    for (int i = 0; i < W; ++i) {
        if (!lanes.active[i]) continue;
        out[i].color = col[i];
        for (std::size_t j = 0; j < nl; ++j) shares[j * W + i] = lane_shares[j * W + i];
    }
}

#define GLANZ_INSTANTIATE(N)                                                                               \
    template void shade_phong<N>(const ShadeFrame&, const ShadeLanesN<N>&, bool, ShadedSampleN<N>*, Channels<N>*, \
                                 LightingCounts&);
GLANZ_FOR_CHANNEL_COUNTS(GLANZ_INSTANTIATE)
#undef GLANZ_INSTANTIATE

}  // namespace glanz
