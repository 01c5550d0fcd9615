#pragma once
// The visible surface of an area light: the camera sees its emitting side
// with its radiance, and the back of a one-sided emitter as black. Nothing
// lights it.
#include "shading/shade.h"

namespace glanz {

inline void shade_emitter(const ShadeFrame& frame, const Mesh& m, bool back, ShadedSample& out, Color* shares,
                          int lane) {
    const AreaLight& al = std::get<AreaLight>(frame.scene->lights[m.emitter]);
    out.color = !back || al.two_sided ? saturate_finite(al.radiance) : Color(0.f);
    // The emitter's own layer holds what the camera sees of it.
    for (std::size_t j = 0; j < frame.light_shares; ++j)
        shares[j * packet_width + lane] = j == std::size_t(m.emitter) ? out.color : Color(0.f);
}

}  // namespace glanz
