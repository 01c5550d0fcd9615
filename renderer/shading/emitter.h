#pragma once
// The visible surface of an area light: the camera sees its emitting side
// with its radiance, and the back of a one-sided emitter as black. Nothing
// lights it.
#include "lighting/shade_lanes.h"
#include "shading/shade.h"

namespace glanz {

// Lane `lane` of `lanes` shows the emitter of mesh m.
template <int N>
void shade_emitter(const ShadeFrame& frame, const Mesh& m, bool back, const ShadeLanesN<N>& lanes,
                   ShadedSampleN<N>& out, Channels<N>* shares, int lane) {
    const AreaLight& al = std::get<AreaLight>(frame.scene->lights[m.emitter]);
    out.color = !back || al.two_sided ? saturate_finite(light_channels(al.radiance, m.emitter, 1.f, lanes, lane)) : Channels<N>(0.f);
    // The emitter's own layer holds what the camera sees of it.
    for (std::size_t j = 0; j < frame.light_shares; ++j)
        shares[j * packet_width + lane] = j == std::size_t(m.emitter) ? out.color : Channels<N>(0.f);
}

}  // namespace glanz
