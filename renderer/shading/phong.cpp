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

template void shade_phong<3>(const ShadeFrame&, const ShadeLanesN<3>&, bool, ShadedSampleN<3>*, Channels<3>*,
                             LightingCounts&);

}  // namespace glanz
