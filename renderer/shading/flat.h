#pragma once
// Flat shading: the lighting model once per triangle, at its provoking
// vertex (OpenGL's: the last by default, or the first), from the vertex
// cache; or at the centroid with the face normal, as the lecture defines it.
#include "shading/shade.h"

namespace glanz {

struct MeshHit;  // shading/surface.h

// OpenGL's provoking vertex of triangle tri.
inline unsigned provoking_vertex(const Mesh& m, const uvec3& tri) {
    return m.shading.flat_at == FlatAt::last ? tri.z : tri.x;
}

// The colour of a hit on triangle `prim` of mesh `mesh` (index mi), seen
// from the back side when `back`, whose provoking vertex is lit
// (VertexCache::light_vertices). No texel, no shares.
inline Channels<3> flat_vertex_color(const ShadeFrame& frame, const Mesh& m, int mi, unsigned prim, bool back) {
    return to_channels(frame.vertex_cache->colors(mi, back)[provoking_vertex(m, m.triangles[prim])]);
}

// Lane `lane`: a hit on triangle `prim` of mesh `mesh` (index mi), seen
// from the back side when `back`, takes its provoking vertex's colour;
// with a `texel`, its primary colour times the texel plus its secondary
// colour (GL_MODULATE and the colour sum). Inline: it runs per lane. RGB
// only, as the vertex cache.
inline void shade_flat_vertex(const ShadeFrame& frame, const Mesh& m, int mi, unsigned prim, bool back, ShadedSample& out,
                       Channels<3>* shares, int lane, const Color* texel = nullptr) {
    const uvec3 tri = m.triangles[prim];
    const unsigned v = provoking_vertex(m, tri);
    VertexCache& vc = *frame.vertex_cache;
    if (texel) {
        const Color p = vc.color(mi, v, back);  // lights the vertex: before secondary()
        out.color = to_channels(saturate_finite(p * *texel + vc.secondary(mi, v, back)));
        for (std::size_t j = 0; j < frame.light_shares; ++j)
            shares[j * packet_width + lane] =
                to_channels(vc.share(mi, v, back, j) * *texel + vc.secondary_share(mi, v, back, j));
        return;
    }
    out.color = to_channels(vc.color(mi, v, back));
    for (std::size_t j = 0; j < frame.light_shares; ++j)
        shares[j * packet_width + lane] = to_channels(vc.share(mi, v, back, j));
}

// The lanes whose centroid[i] is set: the model at the triangle's centroid
// with its geometric normal, viewed from the centroid, unshadowed. `lanes`
// holds the hits' own geometry and materials (left unchanged).
// Instantiated for every GLANZ_FOR_CHANNEL_COUNTS.
template <int N>
void shade_flat_centroid(const ShadeFrame& frame, const ShadeLanesN<N>& lanes, const MeshHit* hits,
                         const bool* centroid, ShadedSampleN<N>* out, Channels<N>* shares, LightingCounts& counts);

}  // namespace glanz
