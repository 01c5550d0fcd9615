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

// The colour at weights b of a triangle whose vertices have the colours c0,
// c1, c2: one formula for the lane-by-lane and the packet paths, so that
// they agree to the bit.
[[gnu::always_inline]] inline Color gouraud_mix(const Color& c0, const Color& c1, const Color& c2, const vec3& b) {
    return saturate_finite(c0 * b.x + c1 * b.y + c2 * b.z);
}

// The colour of a hit on triangle `prim` of mesh `mesh` (index mi), seen from
// the back side when `back`, whose vertices are lit (VertexCache::
// light_vertices): the vertex colours weighted at Embree's (u, v),
// image-plane point `pix`. No texel, no shares: the common case, read
// straight from the cache's arrays.
inline Channels<3> gouraud_color(const ShadeFrame& frame, const Mesh& m, int mi, unsigned prim, float u, float v,
                                 vec2 pix, bool back) {
    const uvec3 tri = m.triangles[prim];
    const vec3 b = gouraud_weights(frame, m, tri, u, v, pix);
    const Color* c = frame.vertex_cache->colors(mi, back);
    return to_channels(gouraud_mix(c[tri.x], c[tri.y], c[tri.z], b));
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
    // A value of the triangle's vertices, weighted by b.
    const auto mix = [&](auto at) { return at(tri.x) * b.x + at(tri.y) * b.y + at(tri.z) * b.z; };
    if (texel) {
        const Color p = mix([&](unsigned k) { return vc.color(mi, k, back); });  // lights the vertices: first
        const Color s = mix([&](unsigned k) { return vc.secondary(mi, k, back); });
        out.color = to_channels(saturate_finite(saturate_finite(p) * *texel + s));
        for (std::size_t j = 0; j < frame.light_shares; ++j)
            shares[j * W + lane] = to_channels(mix([&](unsigned k) { return vc.share(mi, k, back, j); }) * *texel +
                                               mix([&](unsigned k) { return vc.secondary_share(mi, k, back, j); }));
        return;
    }
    out.color = to_channels(gouraud_mix(vc.color(mi, tri.x, back), vc.color(mi, tri.y, back), vc.color(mi, tri.z, back), b));
    for (std::size_t j = 0; j < frame.light_shares; ++j)
        shares[j * W + lane] = to_channels(mix([&](unsigned k) { return vc.share(mi, k, back, j); }));
}

}  // namespace glanz
