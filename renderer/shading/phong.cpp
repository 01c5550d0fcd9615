#include "shading/phong.h"

#include "lighting/shade_lanes.h"

namespace glanz {

void shade_phong(const ShadeFrame& frame, const ShadeLanes& lanes, bool shadows, ShadedSample* out, Color* shares,
                 LightingCounts& counts) {
    constexpr int W = packet_width;
    const std::size_t nl = frame.light_shares;
    ColorLanes col;
    // The shares of the lit lanes only: the other lanes' entries in the
    // packet's share buffer belong to other algorithms.
    std::vector<Color> lane_shares(nl * W);
    eval_lighting(frame.lighting, lanes, shadows, col, nl ? lane_shares.data() : nullptr, counts);
    for (int i = 0; i < W; ++i) {
        if (!lanes.active[i]) continue;
        out[i].color = col[i];
        for (std::size_t j = 0; j < nl; ++j) shares[j * W + i] = lane_shares[j * W + i];
    }
}

}  // namespace glanz
