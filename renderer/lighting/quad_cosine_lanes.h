#pragma once
// The exact unshadowed diffuse integral of a quad light (exact_cosine,
// emitter_shapes.h) at the points of a packet's lanes at once: Lambert's sum
// over the quad's four edges as lane loops, which the compiler turns into
// vector code, where exact_cosine takes one point at a time.
#include "core/packet.h"
#include "scene/area_light.h"

#include <glm/vec3.hpp>

namespace glanz {

// out[i] = exact_cosine(q, two_sided, p[i], n[i]) for every lane with
// want[i], and 0 for the others; n[i] unit. A lane whose polygon must be
// clipped by its tangent plane, or is degenerate seen from its point,
// takes exact_cosine itself. The others follow its steps in the same
// order, so that a result differs from it only by the arc lengths'
// arctangent, taken for all lanes at once (core/atan2_lanes.h): by at most
// 4·π·2⁻⁵², far below a float's resolution of the value.
void exact_cosine_lanes(const QuadEmitter& q, bool two_sided, const glm::dvec3 (&p)[packet_width],
                        const glm::dvec3 (&n)[packet_width], const bool (&want)[packet_width],
                        double (&out)[packet_width]);

}  // namespace glanz
