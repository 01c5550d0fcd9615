#include "shading/flat.h"

#include "lighting/shade_lanes.h"
#include "shading/phong.h"
#include "shading/surface.h"

namespace glanz {

template <int N>
void shade_flat_centroid(const ShadeFrame& frame, const ShadeLanesN<N>& lanes, const MeshHit* hits,
                         const bool* centroid, ShadedSampleN<N>* out, Channels<N>* shares, LightingCounts& counts) {
    ShadeLanesN<N> c = lanes;
    for (int i = 0; i < packet_width; ++i) {
        c.active[i] = centroid[i];
        if (!centroid[i]) continue;
        const Mesh& m = *hits[i].mesh;
        const uvec3 tri = m.triangles[hits[i].prim];
        const vec3 p = (m.positions[tri.x] + m.positions[tri.y] + m.positions[tri.z]) / 3.f;
        c.p.set(i, p);
        c.p_shadow.set(i, p);
        c.lifted[i] = 0;
        c.n.set(i, c.ng[i]);
        c.e.set(i, view_vector(frame.camera, p));
    }
    // The same evaluation as a Phong-shaded point, at the centroid's.
    shade_phong(frame, c, false, out, shares, counts);
}

#define GLANZ_INSTANTIATE(N)                                                                                  \
    template void shade_flat_centroid<N>(const ShadeFrame&, const ShadeLanesN<N>&, const MeshHit*, const bool*,    \
                                         ShadedSampleN<N>*, Channels<N>*, LightingCounts&);
GLANZ_FOR_CHANNEL_COUNTS(GLANZ_INSTANTIATE)
#undef GLANZ_INSTANTIATE

}  // namespace glanz
