#include "shading/packet_triangles.h"

namespace glanz {

bool find_triangles(const MeshHit* hits, PacketTriangles& out) {
    // One triangle, the common case, tested without branches.
    int i0 = 0;
    while (!hits[i0].mesh) ++i0;
    const Mesh* m0 = hits[i0].mesh;
    const unsigned p0 = hits[i0].prim;
    int one = 1;
    for (int i = 0; i < packet_width; ++i) one &= int(!hits[i].mesh) | (int(hits[i].mesh == m0) & int(hits[i].prim == p0));
    if (one) {
        out.mesh[0] = m0;
        out.prim[0] = p0;
        out.count = 1;
        for (int i = 0; i < packet_width; ++i) out.slot[i] = 0;
        return true;
    }
    int last = -1;
    for (int i = 0; i < packet_width; ++i) {
        const Mesh* m = hits[i].mesh;
        if (!m) {
            out.slot[i] = 0;
            continue;
        }
        const unsigned prim = hits[i].prim;
        if (last >= 0 && out.mesh[last] == m && out.prim[last] == prim) {
            out.slot[i] = last;
            continue;
        }
        last = -1;
        for (int j = 0; j < out.count; ++j)
            if (out.mesh[j] == m && out.prim[j] == prim) last = j;
        if (last < 0) {
            if (out.count == PacketTriangles::most) return false;
            last = out.count++;
            out.mesh[last] = m;
            out.prim[last] = prim;
        }
        out.slot[i] = last;
    }
    return true;
}

}  // namespace glanz
