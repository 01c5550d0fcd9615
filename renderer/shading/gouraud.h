#pragma once
// Gouraud shading: the lighting model at the triangle's three vertices (from
// the vertex cache), the colours interpolated across the triangle,
// perspective-correct as OpenGL's default or linear in window coordinates
// (`noperspective`).
#include "shading/shade.h"

namespace glanz {

// Barycentrics that are linear in window coordinates (OpenGL's
// `noperspective`): of the pixel-plane point (px, py) with respect to the
// projected vertices. Falls back to `fallback` for a triangle seen edge-on.
vec3 screen_barycentrics(const CameraFrame& f, const vec3& v0, const vec3& v1, const vec3& v2, float px, float py,
                         const vec3& fallback);

// Lane `lane` of a packet: a hit on triangle `prim` of mesh `mesh` (index
// mi) at Embree's (u, v), image-plane point `pix`, seen from the back side
// when `back`. Writes out.color and the lane's shares.
void shade_gouraud(const ShadeFrame& frame, const Mesh& mesh, int mi, unsigned prim, float u, float v, vec2 pix,
                   bool back, ShadedSample& out, Color* shares, int lane);

}  // namespace glanz
