#include "shading/surface.h"

#include "shading/packet_triangles.h"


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

void make_shade_point_on_mesh(const Mesh& m, const uvec3& t, float u, float v, const vec3& o, const vec3& d,
                              const Material& mat, bool normalize_normal, ShadePoint& sp, bool& back_face) {
    const vec3 &v0 = m.positions[t.x], &v1 = m.positions[t.y], &v2 = m.positions[t.z];
    sp = eval_mesh_hit(v0, v1, v2, m.normals[t.x], m.normals[t.y], m.normals[t.z], u, v, d, normalize_normal,
                       m.two_sided);
    if (is_wide(v0, v1, v2, sp.p, o)) {
        const HitPoint hp = plane_hit_point(triangle_plane(v0, v1, v2), {sp.p, sp.p_error}, o, d);
        sp.p = hp.p;
        sp.p_error = hp.p_error;
        sp.p_shadow = into_triangle(hp.p, hp.p_error, v0, v1, v2);
    }
    back_face = sp.back != 0;
    sp.material = &mat;  // the caller names the pixel sample
    sp.lifted = m.terminator_offset;
    if (m.terminator_offset) sp.p_shadow = lift_shadow_origin(m, t, u, v, sp.p_shadow, back_face && m.two_sided);
}

namespace {

// Each lane's triangle: its vertices v[0 … 3) and, with `n`, its vertex
// normals n[0 … 3) and its mesh's two_sided and terminator_offset flags.
// A lane without a mesh hit takes some triangle of the packet (hits has at
// least one). A packet on a few distinct triangles (`few`), as a coherent
// one mostly is, reads each once and spreads it to its lanes.
void gather_triangles(const MeshHit* hits, const PacketTriangles* few, Vec3Lanes* v, Vec3Lanes* n, int* two_sided,
                      int* lift) {
    constexpr int W = packet_width;
    if (few) {
        const PacketTriangles& tris = *few;
        constexpr int K = PacketTriangles::most;
        float c[18][K];
        int sided[K], lifted[K];
        const int fields = n ? 6 : 3;
        for (int j = 0; j < tris.count; ++j) {
            const Mesh& m = *tris.mesh[j];
            const uvec3 t = m.triangles[tris.prim[j]];
            for (int k = 0; k < 3; ++k) {
                const vec3 p = m.positions[t[k]];
                for (int x = 0; x < 3; ++x) c[3 * k + x][j] = p[x];
            }
            if (n)
                for (int k = 0; k < 3; ++k) {
                    const vec3 q = m.normals[t[k]];
                    for (int x = 0; x < 3; ++x) c[9 + 3 * k + x][j] = q[x];
                }
            sided[j] = m.two_sided;
            lifted[j] = m.terminator_offset;
        }
        for (int k = 0; k < fields; ++k) {
            Vec3Lanes& out = k < 3 ? v[k] : n[k - 3];
            spread(c[3 * k], tris.slot, tris.count, out.x);
            spread(c[3 * k + 1], tris.slot, tris.count, out.y);
            spread(c[3 * k + 2], tris.slot, tris.count, out.z);
        }
        if (n) {
            spread(sided, tris.slot, tris.count, two_sided);
            spread(lifted, tris.slot, tris.count, lift);
        }
        return;
    }
    const Mesh* first = nullptr;
    for (int i = W - 1; i >= 0; --i) first = hits[i].mesh ? hits[i].mesh : first;
    for (int i = 0; i < W; ++i) {
        const Mesh& m = hits[i].mesh ? *hits[i].mesh : *first;
        const uvec3 t = m.triangles[hits[i].mesh ? hits[i].prim : 0u];
        for (int k = 0; k < 3; ++k) v[k].set(i, m.positions[t[k]]);
        if (!n) continue;
        for (int k = 0; k < 3; ++k) n[k].set(i, m.normals[t[k]]);
        two_sided[i] = m.two_sided;
        lift[i] = m.terminator_offset;
    }
}

// Each lane's triangle_plane, one array per field.
struct PlaneLanes {
    Vec3Lanes n;
    float c[packet_width];
    int has[packet_width];

    TrianglePlane operator[](int i) const { return {n[i], c[i], has[i] != 0}; }
};

// The plane of the triangle (a0, a1, a2). The packets of a frame that need
// planes mostly lie on the same few wide triangles: the last ones found,
// by their vertices (a plane is a function of them alone, whatever scene
// they belong to), keyed by the primitive's index.
struct CachedPlane {
    vec3 v[3];
    TrianglePlane plane;
};
// A miss, out of line: inlined, the compiler computes the plane before the
// test, on every call.
[[gnu::noinline, gnu::cold]] void find_plane(CachedPlane& e, const vec3& a0, const vec3& a1, const vec3& a2) {
    e = {{a0, a1, a2}, triangle_plane(a0, a1, a2)};
}
const TrianglePlane& cached_plane(unsigned prim, const vec3& a0, const vec3& a1, const vec3& a2) {
    // Zeros: the plane of the zero triangle, which has none (has false).
    thread_local CachedPlane cache[8] = {};
    CachedPlane& e = cache[prim & 7];
    if (e.v[0] != a0 || e.v[1] != a1 || e.v[2] != a2) find_plane(e, a0, a1, a2);
    return e.plane;
}

// Each lane's triangle_plane, from the gathered vertices v: once per
// distinct triangle where the packet has few (it is found in double).
void triangle_planes(const PacketTriangles* few, const Vec3Lanes* v, PlaneLanes& out) {
    if (!few) {
        for (int i = 0; i < packet_width; ++i) {
            const TrianglePlane pl = triangle_plane(v[0][i], v[1][i], v[2][i]);
            out.n.set(i, pl.n);
            out.c[i] = pl.c;
            out.has[i] = pl.has;
        }
        return;
    }
    const PacketTriangles& tris = *few;
    constexpr int K = PacketTriangles::most;
    float nx[K] = {}, ny[K] = {}, nz[K] = {}, c[K] = {};  // count ≥ 1, which the compiler cannot see
    int has[K] = {};
    for (int j = 0; j < tris.count; ++j) {
        const Mesh& m = *tris.mesh[j];
        const uvec3 t = m.triangles[tris.prim[j]];
        const TrianglePlane& pl = cached_plane(tris.prim[j], m.positions[t.x], m.positions[t.y], m.positions[t.z]);
        nx[j] = pl.n.x, ny[j] = pl.n.y, nz[j] = pl.n.z, c[j] = pl.c;
        has[j] = pl.has;
    }
    spread(nx, tris.slot, tris.count, out.n.x);
    spread(ny, tris.slot, tris.count, out.n.y);
    spread(nz, tris.slot, tris.count, out.n.z);
    spread(c, tris.slot, tris.count, out.c);
    spread(has, tris.slot, tris.count, out.has);
}

// Whether some lane of the packet has a mesh hit.
bool any_mesh_hit(const MeshHit* hits) {
    bool any = false;
    for (int i = 0; i < packet_width; ++i) any |= hits[i].mesh != nullptr;
    return any;
}

// The lanes' triangles, gathered lane by lane (gather_triangles): v[k][i]
// and n[k][i], vertex k and its normal at lane i.
struct LaneTriangles {
    Vec3Lanes v[3], n[3];
    void fill(const MeshHit* hits, const PacketTriangles* few, int* two_sided, int* lift) {
        gather_triangles(hits, few, v, n, two_sided, lift);
    }
    void planes(const PacketTriangles* few, PlaneLanes& out) const { triangle_planes(few, v, out); }
};

// The same vector at every lane.
struct SameLanes {
    float x, y, z;  // floats, not a vec3: a lane loop reads them as scalars (a vec3 copy keeps it scalar)
    [[gnu::always_inline]] vec3 operator[](int) const { return vec3(x, y, z); }
};

// One triangle for every lane, a packet on one triangle as most coherent
// packets are: the lane loops see the same vertices in every lane, and the
// compiler computes what is per triangle (its normal) once, outside them.
struct OneTriangle {
    SameLanes v[3], n[3];
    // From few, which lists one triangle.
    void fill(const MeshHit*, const PacketTriangles* few, int* two_sided, int* lift) {
        const Mesh& m = *few->mesh[0];
        const uvec3 t = m.triangles[few->prim[0]];
        for (int k = 0; k < 3; ++k) {
            const vec3 p = m.positions[t[k]], q = m.normals[t[k]];
            v[k] = {p.x, p.y, p.z};
            n[k] = {q.x, q.y, q.z};
        }
        for (int i = 0; i < packet_width; ++i) {
            two_sided[i] = m.two_sided;
            lift[i] = m.terminator_offset;
        }
    }
    // triangle_planes reads a packet's triangles from `few` alone.
    void planes(const PacketTriangles* few, PlaneLanes& out) const { triangle_planes(few, nullptr, out); }
};

// make_mesh_lanes with the lanes' triangles as Triangles (LaneTriangles or
// OneTriangle) holds them. Locals only: the loops' stores into `lanes`
// cannot alias what they read, or they would not vectorise.
template <int N, class Triangles>
void mesh_lanes(const MeshHit* hits, const PacketTriangles* few, const RayHitPacket& rh, bool may_be_wide,
                ShadeLanesN<N>& lanes) {
    constexpr int W = packet_width;
    Triangles tri;
    int two_sided[W], lift[W];
    tri.fill(hits, few, two_sided, lift);
    // One loop that computes every lane's frame with SIMD instructions. A
    // lane without a mesh hit takes some triangle of the packet at
    // u = v = 1/4: a finite frame, and no branch in the loop.
    Vec3Lanes d;
    float u[W], v[W];
    int normalize[W];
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
                       eval_mesh_hit(tri.v[0][i], tri.v[1][i], tri.v[2][i], tri.n[0][i],
                                     tri.n[1][i], tri.n[2][i], u[i], v[i], d[i], normalize[i], two_sided[i]));
    }
    // A wide triangle's hit found again (core/hit_point.h): a test a lane
    // where some hit's mesh may have one, and a second loop only for a
    // packet with a wide hit. The same as make_shade_point_on_mesh, which
    // tests every hit: may_be_wide only skips meshes where none can be.
    int wide[W];
    bool any_wide = false;
    if (may_be_wide) {
        for (int i = 0; i < W; ++i)
            wide[i] = is_wide(tri.v[0][i], tri.v[1][i], tri.v[2][i], lanes.p[i], rh.ray.origin(i));
        for (int i = 0; i < W; ++i) any_wide |= wide[i] != 0;
    }
    if (any_wide) {
        PlaneLanes planes;
        tri.planes(few, planes);
        for (int i = 0; i < W; ++i) {
            const HitPoint hp = plane_hit_point(planes[i], {lanes.p[i], lanes.p_error[i]}, rh.ray.origin(i), d[i]);
            const bool w = wide[i] != 0;
            lanes.p.set(i, select(w, hp.p, lanes.p[i]));
            lanes.p_shadow.set(
                i, select(w, into_triangle(hp.p, hp.p_error, tri.v[0][i], tri.v[1][i], tri.v[2][i]),
                          lanes.p_shadow[i]));
            lanes.p_error.set(i, select(w, hp.p_error, lanes.p_error[i]));
        }
    }
    if (!any_lift) return;
    // Every lane, kept where the mesh lifts.
    for (int i = 0; i < W; ++i) {
        const vec3 vi[3] = {tri.v[0][i], tri.v[1][i], tri.v[2][i]};
        const vec3 ni[3] = {tri.n[0][i], tri.n[1][i], tri.n[2][i]};
        const vec3 p = lanes.p_shadow[i];
        const vec3 lifted = lift_shadow_origin(vi, ni, u[i], v[i], p, (lanes.back[i] != 0) & (two_sided[i] != 0));
        lanes.p_shadow.set(i, select(lift[i] != 0, lifted, p));
        lanes.lifted[i] = lift[i];
    }
}

}  // namespace

template <int N>
void make_mesh_lanes(const MeshHit* hits, const PacketTriangles* few, const RayHitPacket& rh, bool may_be_wide,
                     ShadeLanesN<N>& lanes) {
    if (!any_mesh_hit(hits)) return clear_lanes(lanes);
    if (few && few->count == 1) return mesh_lanes<N, OneTriangle>(hits, few, rh, may_be_wide, lanes);
    mesh_lanes<N, LaneTriangles>(hits, few, rh, may_be_wide, lanes);
}

void make_mesh_sides(const MeshHit* hits, const PacketTriangles* few, const RayHitPacket& rh, ShadeLanes& lanes) {
    constexpr int W = packet_width;
    if (!any_mesh_hit(hits)) return;
    Vec3Lanes d;
    for (int i = 0; i < W; ++i) d.set(i, rh.ray.direction(i));
    if (few) {
        const PacketTriangles& tris = *few;
        // Each distinct triangle's normal once (mesh_facing's part of it),
        // spread to the lanes: 3 values a lane instead of 9.
        constexpr int K = PacketTriangles::most;
        float nx[K] = {}, ny[K] = {}, nz[K] = {};  // count ≥ 1, which the compiler cannot see
        int has[K] = {};
        for (int j = 0; j < tris.count; ++j) {
            const Mesh& m = *tris.mesh[j];
            const uvec3 t = m.triangles[tris.prim[j]];
            const TriangleNormal tn = triangle_normal(m.positions[t.x], m.positions[t.y], m.positions[t.z]);
            nx[j] = tn.n.x, ny[j] = tn.n.y, nz[j] = tn.n.z;
            has[j] = tn.has;
        }
        Vec3Lanes ng;
        int has_normal[W];
        spread(nx, tris.slot, tris.count, ng.x);
        spread(ny, tris.slot, tris.count, ng.y);
        spread(nz, tris.slot, tris.count, ng.z);
        spread(has, tris.slot, tris.count, has_normal);
        for (int i = 0; i < W; ++i) lanes.back[i] = mesh_facing(TriangleNormal{ng[i], has_normal[i] != 0}, d[i]).back;
        return;
    }
    // As make_mesh_lanes: the triangles gathered, then one loop over the lanes.
    Vec3Lanes v[3];
    gather_triangles(hits, nullptr, v, nullptr, nullptr, nullptr);
    for (int i = 0; i < W; ++i) lanes.back[i] = mesh_facing(v[0][i], v[1][i], v[2][i], d[i]).back;
}

#define GLANZ_INSTANTIATE(N) \
    template void make_mesh_lanes<N>(const MeshHit*, const PacketTriangles*, const RayHitPacket&, bool, \
                                     ShadeLanesN<N>&);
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
