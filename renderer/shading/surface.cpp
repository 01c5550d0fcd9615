#include "shading/surface.h"


namespace glanz {

bool orient_to_viewer(bool two_sided, const vec3& view, vec3& ng, vec3& n) {
    if (glm::dot(ng, view) >= 0) return false;
    if (two_sided) {
        ng = -ng;
        n = -n;
    }
    return true;
}

namespace {

// Hanika, "Hacking the shadow terminator" (Ray Tracing Gems II, 2021):
// project p onto each vertex's tangent plane where it lies below it, and
// interpolate the projections with the barycentrics:
// p' = p − Σ bₖ·min(0, (p − vₖ)·nₖ)·nₖ. The normals face the side the
// shading normal faces. From the triangle's vertices v and normals n,
// without branches: make_mesh_lanes runs it as a loop over the lanes.
[[gnu::always_inline]] inline vec3 lift_shadow_origin(const vec3* v, const vec3* n, float u, float w, const vec3& p,
                                                      bool flipped) {
    const float b[3] = {1.f - u - w, u, w};
    const float side = flipped ? -1.f : 1.f;
    vec3 lift(0.f);
    for (int k = 0; k < 3; ++k) {
        const vec3 nv = side * n[k];
        lift -= b[k] * std::min(0.f, glm::dot(p - v[k], nv)) * nv;
    }
    return p + lift;
}

vec3 lift_shadow_origin(const Mesh& m, const uvec3& t, float u, float v, const vec3& p, bool flipped) {
    const vec3 vs[3] = {m.positions[t.x], m.positions[t.y], m.positions[t.z]};
    const vec3 ns[3] = {m.normals[t.x], m.normals[t.y], m.normals[t.z]};
    return lift_shadow_origin(vs, ns, u, v, p, flipped);
}

}  // namespace

void make_shade_point_on_mesh(const Mesh& m, const uvec3& t, float u, float v, const vec3& d, const Material& mat,
                              bool normalize_normal, ShadePoint& sp, bool& back_face) {
    sp = eval_mesh_hit(m.positions[t.x], m.positions[t.y], m.positions[t.z], m.normals[t.x], m.normals[t.y],
                       m.normals[t.z], u, v, d, normalize_normal, m.two_sided);
    back_face = sp.back != 0;
    sp.material = &mat;  // the caller names the pixel sample
    sp.lifted = m.terminator_offset;
    if (m.terminator_offset) sp.p_shadow = lift_shadow_origin(m, t, u, v, sp.p, back_face && m.two_sided);
}

namespace {

// The distinct triangles of a packet's mesh hits, in lane order, and each
// lane's index among them (a lane without a hit takes the first).
struct PacketTriangles {
    static constexpr int most = 4;  // more are rare in a coherent packet: lane by lane
    const Mesh* mesh[most];
    unsigned prim[most];
    int slot[packet_width];
    int count = 0;
};

// Whether the packet's hits lie on at most PacketTriangles::most triangles,
// as a coherent packet's mostly do; if so `out` lists them.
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

// out[i] = table[slot[i]] for every lane, as one select over the packet per
// table entry: vector stores. Scalar stores lane by lane make the vector
// loads of the loop that reads them wait.
template <class T>
[[gnu::always_inline]] inline void spread(const T* table, const int* slot, int count, T* out) {
    for (int i = 0; i < packet_width; ++i) out[i] = table[0];
    for (int j = 1; j < count; ++j)
        for (int i = 0; i < packet_width; ++i) out[i] = slot[i] == j ? table[j] : out[i];
}

}  // namespace

template <int N>
void make_mesh_lanes(const MeshHit* hits, const RayHitPacket& rh, ShadeLanesN<N>& lanes) {
    constexpr int W = packet_width;
    const Mesh* first = nullptr;
    for (int i = W - 1; i >= 0; --i) first = hits[i].mesh ? hits[i].mesh : first;
    if (!first) return clear_lanes(lanes);

    // The vertices and normals of each lane's triangle, then one loop that
    // computes every lane's frame with SIMD instructions. A lane without a
    // mesh hit takes some triangle of the packet at u = v = 1/4: a finite
    // frame, and no branch in the loop.
    Vec3Lanes v0, v1, v2, n0, n1, n2, d;
    float u[W], v[W];
    int normalize[W], two_sided[W], lift[W];
    PacketTriangles tris;
    if (find_triangles(hits, tris)) {
        // Each distinct triangle's numbers once, spread to its lanes.
        constexpr int K = PacketTriangles::most;
        float c[18][K];
        int sided[K], lifted[K];
        for (int j = 0; j < tris.count; ++j) {
            const Mesh& m = *tris.mesh[j];
            const uvec3 t = m.triangles[tris.prim[j]];
            const vec3 a[6] = {m.positions[t.x], m.positions[t.y], m.positions[t.z],
                               m.normals[t.x],   m.normals[t.y],   m.normals[t.z]};
            for (int k = 0; k < 6; ++k)
                for (int x = 0; x < 3; ++x) c[3 * k + x][j] = a[k][x];
            sided[j] = m.two_sided;
            lifted[j] = m.terminator_offset;
        }
        Vec3Lanes* const fields[6] = {&v0, &v1, &v2, &n0, &n1, &n2};
        for (int k = 0; k < 6; ++k) {
            spread(c[3 * k], tris.slot, tris.count, fields[k]->x);
            spread(c[3 * k + 1], tris.slot, tris.count, fields[k]->y);
            spread(c[3 * k + 2], tris.slot, tris.count, fields[k]->z);
        }
        spread(sided, tris.slot, tris.count, two_sided);
        spread(lifted, tris.slot, tris.count, lift);
    } else {
        for (int i = 0; i < W; ++i) {
            const Mesh& m = hits[i].mesh ? *hits[i].mesh : *first;
            const uvec3 t = m.triangles[hits[i].mesh ? hits[i].prim : 0u];
            v0.set(i, m.positions[t.x]);
            v1.set(i, m.positions[t.y]);
            v2.set(i, m.positions[t.z]);
            n0.set(i, m.normals[t.x]);
            n1.set(i, m.normals[t.y]);
            n2.set(i, m.normals[t.z]);
            two_sided[i] = m.two_sided;
            lift[i] = m.terminator_offset;
        }
    }
    for (int i = 0; i < W; ++i) {
        const bool hit = hits[i].mesh != nullptr;
        d.set(i, rh.ray.direction(i));
        u[i] = hit ? rh.hit.u[i] : 0.25f;
        v[i] = hit ? rh.hit.v[i] : 0.25f;
        normalize[i] = hit & hits[i].normalize_normal;
        two_sided[i] &= int(hit);
        lift[i] &= int(hit);
    }
    bool any_lift = false;
    for (int i = 0; i < W; ++i) any_lift |= lift[i] != 0;
    for (int i = 0; i < W; ++i) {
        set_lane_point(lanes, i,
                       eval_mesh_hit(v0[i], v1[i], v2[i], n0[i], n1[i], n2[i], u[i], v[i], d[i], normalize[i],
                                     two_sided[i]));
    }
    if (!any_lift) return;
    // From the gathered vertices, every lane, kept where the mesh lifts.
    for (int i = 0; i < W; ++i) {
        const vec3 vs[3] = {v0[i], v1[i], v2[i]}, ns[3] = {n0[i], n1[i], n2[i]};
        const vec3 p = lanes.p[i];
        const vec3 lifted = lift_shadow_origin(vs, ns, u[i], v[i], p, (lanes.back[i] != 0) & (two_sided[i] != 0));
        lanes.p_shadow.set(i, select(lift[i] != 0, lifted, p));
        lanes.lifted[i] = lift[i];
    }
}

void make_mesh_sides(const MeshHit* hits, const RayHitPacket& rh, ShadeLanes& lanes) {
    constexpr int W = packet_width;
    const Mesh* first = nullptr;
    for (int i = W - 1; i >= 0; --i) first = hits[i].mesh ? hits[i].mesh : first;
    if (!first) return;
    bool uniform = true;
    for (int i = 0; i < W; ++i) uniform &= !hits[i].mesh | (hits[i].mesh == first);
    // As make_mesh_lanes: gathered lane by lane, then one loop over the lanes.
    Vec3Lanes v0, v1, v2, d;
    auto gather = [&](auto mesh_of) {
        for (int i = 0; i < W; ++i) {
            const Mesh& m = mesh_of(i);
            const uvec3 t = m.triangles[hits[i].mesh ? hits[i].prim : 0u];
            v0.set(i, m.positions[t.x]);
            v1.set(i, m.positions[t.y]);
            v2.set(i, m.positions[t.z]);
            d.set(i, rh.ray.direction(i));
        }
    };
    if (uniform) gather([&](int) -> const Mesh& { return *first; });
    else gather([&](int i) -> const Mesh& { return hits[i].mesh ? *hits[i].mesh : *first; });
    for (int i = 0; i < W; ++i) lanes.back[i] = mesh_facing(v0[i], v1[i], v2[i], d[i]).back;
}

#define GLANZ_INSTANTIATE(N) template void make_mesh_lanes<N>(const MeshHit*, const RayHitPacket&, ShadeLanesN<N>&);
GLANZ_FOR_CHANNEL_COUNTS(GLANZ_INSTANTIATE)
#undef GLANZ_INSTANTIATE

ShadePoint shade_point_on_sphere(const Sphere& s, const vec3& o, const vec3& d, float t, const Material& mat) {
    ShadePoint sp;
    const dvec3 c(s.center);
    const dvec3 hit = dvec3(o) + double(t) * dvec3(d);
    const dvec3 radial = glm::normalize(hit - c);
    sp.p = vec3(c + double(s.radius) * radial);
    // Reprojection leaves the float point within a few roundings of the sphere
    // (pbrt-v4 uses γ(5)·|p|); the sphere's centre and radius add their own.
    sp.p_error = gamma_bound(5) * (glm::abs(sp.p) + glm::abs(s.center) + vec3(s.radius));
    sp.ng = vec3(radial);
    sp.n = sp.ng;
    sp.e = normalize_or(-d, vec3(0, 0, 1));
    sp.back = orient_to_viewer(s.two_sided, sp.e, sp.ng, sp.n);
    sp.material = &mat;  // the caller names the pixel sample
    sp.p_shadow = sp.p;
    return sp;
}

}  // namespace glanz
