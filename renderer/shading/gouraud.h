#pragma once
// Gouraud shading: the lighting model at the triangle's three vertices (from
// the vertex cache), the colours interpolated across the triangle,
// perspective-correct as OpenGL's default or linear in window coordinates
// (`noperspective`). RGB only, as the vertex cache.
#include "shading/shade.h"
#include "shading/surface.h"

namespace glanz {

// Barycentrics that are linear in window coordinates (OpenGL's
// `noperspective`): of the pixel-plane point (px, py) with respect to the
// projected vertices. Falls back to `fallback` for a triangle seen edge-on.
vec3 screen_barycentrics(const CameraFrame& f, const vec3& v0, const vec3& v1, const vec3& v2, float px, float py,
                         const vec3& fallback);

// The weights of the triangle's vertex colours at Embree's (u, v), image-plane
// point `pix`: perspective-correct or in window coordinates.
inline vec3 gouraud_weights(const ShadeFrame& frame, const Mesh& m, const uvec3& tri, float u, float v, vec2 pix) {
    const vec3 b = barycentrics(u, v);
    if (m.shading.interpolation != Interpolation::screen) return b;
    return screen_barycentrics(frame.camera, m.positions[tri.x], m.positions[tri.y], m.positions[tri.z], pix.x, pix.y, b);
}

// Lane `lane` of a packet: a hit on triangle `prim` of mesh `mesh` (index
// mi) at Embree's (u, v), image-plane point `pix`, seen from the back side
// when `back`. Writes out.color and the lane's shares. With a `texel`
// (GL_MODULATE): the interpolated primary colour times the texel, plus the
// interpolated secondary colour (OpenGL's colour sum).
inline void shade_gouraud(const ShadeFrame& frame, const Mesh& m, int mi, unsigned prim, float u, float v, vec2 pix,
                   bool back, ShadedSample& out, Channels<3>* shares, int lane, const Color* texel = nullptr) {
    constexpr int W = packet_width;
    const uvec3 tri = m.triangles[prim];
    const vec3 b = gouraud_weights(frame, m, tri, u, v, pix);
    VertexCache& vc = *frame.vertex_cache;
    if (texel) {
        const Color p = vc.color(mi, tri.x, back) * b.x + vc.color(mi, tri.y, back) * b.y + vc.color(mi, tri.z, back) * b.z;
        const Color s = vc.secondary(mi, tri.x, back) * b.x + vc.secondary(mi, tri.y, back) * b.y +
                        vc.secondary(mi, tri.z, back) * b.z;
        out.color = to_channels(saturate_finite(saturate_finite(p) * *texel + s));
        for (std::size_t j = 0; j < frame.light_shares; ++j) {
            const Color sp = vc.share(mi, tri.x, back, j) * b.x + vc.share(mi, tri.y, back, j) * b.y +
                             vc.share(mi, tri.z, back, j) * b.z;
            const Color ss = vc.secondary_share(mi, tri.x, back, j) * b.x +
                             vc.secondary_share(mi, tri.y, back, j) * b.y + vc.secondary_share(mi, tri.z, back, j) * b.z;
            shares[j * W + lane] = to_channels(sp * *texel + ss);
        }
        return;
    }
    out.color = to_channels(saturate_finite(vc.color(mi, tri.x, back) * b.x + vc.color(mi, tri.y, back) * b.y +
                                            vc.color(mi, tri.z, back) * b.z));
    for (std::size_t j = 0; j < frame.light_shares; ++j)
        shares[j * W + lane] = to_channels(vc.share(mi, tri.x, back, j) * b.x + vc.share(mi, tri.y, back, j) * b.y +
                                           vc.share(mi, tri.z, back, j) * b.z);
}

}  // namespace glanz
