#pragma once
// The distinct triangles of a packet's mesh hits. A coherent packet lies on
// one to three; what is per triangle (vertices, normals, vertex colours) is
// then read once per triangle and spread to the lanes with whole-packet
// selects, instead of a gather lane by lane.
#include "core/packet.h"
#include "shading/surface.h"

namespace glanz {

// The distinct triangles of a packet's mesh hits, in lane order, and each
// lane's index among them (a lane without a hit takes the first).
struct PacketTriangles {
    static constexpr int most = 4;  // more are rare in a coherent packet: lane by lane
    const Mesh* mesh[most];
    unsigned prim[most];
    int slot[packet_width];
    int count = 0;
};

// Whether the packet's hits (at least one) lie on at most
// PacketTriangles::most triangles; if so `out` lists them.
bool find_triangles(const MeshHit* hits, PacketTriangles& out);

// out[i] = table[slot[i]] for every lane, as one select over the packet per
// table entry: vector stores. Scalar stores lane by lane make the vector
// loads of the loop that reads them wait.
template <class T>
[[gnu::always_inline]] inline void spread(const T* table, const int* slot, int count, T* out) {
    for (int i = 0; i < packet_width; ++i) out[i] = table[0];
    for (int j = 1; j < count; ++j)
        for (int i = 0; i < packet_width; ++i) out[i] = slot[i] == j ? table[j] : out[i];
}

}  // namespace glanz
