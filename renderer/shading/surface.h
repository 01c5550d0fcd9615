#pragma once
// From a ray hit to the point the lighting model needs: position (with its
// error bound), geometric and shading normals, viewer direction.
#include "core/hit_point.h"
#include "lighting/direct_lighting.h"
#include "lighting/shade_lanes.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace glanz {

// Two-sided surfaces face the viewer: when the viewer is behind the geometric
// normal, both normals flip. A one-sided surface seen from behind keeps its
// normals, so it is lit only by lights on its front, as OpenGL does with
// two-sided lighting off. Returns true when the viewer sees the back face.
bool orient_to_viewer(bool two_sided, const vec3& view, vec3& ng, vec3& n);

// The viewer direction e of ray direction d, the unit geometric normal ng of
// the triangle (v0, v1, v2) (e for a sliver whose normal is lost), and
// whether the viewer sees its back (ng·e < 0), before any flip. Shared by
// eval_mesh_hit and the lanes that need only the side (vertex colours):
// one computation, so both agree to the bit.
struct MeshFacing {
    vec3 e, ng;
    bool back;
};
// The triangle's part, which a packet on few triangles makes once per
// triangle (make_mesh_sides): its unit normal where it has one (`n` is
// then meaningless otherwise).
struct TriangleNormal {
    vec3 n;
    bool has;
};
[[gnu::always_inline]] inline TriangleNormal triangle_normal(const vec3& v0, const vec3& v1, const vec3& v2) {
    const vec3 c = squarable(glm::cross(v1 - v0, v2 - v0));  // edges past 4e9 overflow c·c
    const float c2 = glm::dot(c, c);
    return {c * (1.f / std::sqrt(c2)), c2 > std::numeric_limits<float>::min() && c2 <= std::numeric_limits<float>::max()};
}
[[gnu::always_inline]] inline MeshFacing mesh_facing(const TriangleNormal& t, const vec3& d) {
    MeshFacing f;
    // The viewer direction: camera rays always have a usable direction.
    f.e = -d * (1.f / std::sqrt(glm::dot(d, d)));
    f.ng = select(t.has, t.n, f.e);
    f.back = glm::dot(f.ng, f.e) < 0;
    return f;
}
[[gnu::always_inline]] inline MeshFacing mesh_facing(const vec3& v0, const vec3& v1, const vec3& v2, const vec3& d) {
    return mesh_facing(triangle_normal(v0, v1, v2), d);
}

// The geometry of a hit on the triangle (v0, v1, v2) with vertex normals
// (n0, n1, n2) at Embree's (u, v), seen along ray direction d: the
// barycentric point and its error bound (a wide triangle's callers find it
// again: core/hit_point.h), the viewer direction, the geometric
// normal (the viewer direction for a sliver whose normal is lost) and the
// interpolated shading normal, both flipped towards the viewer on a
// two-sided surface seen from behind (`back`); shadow rays start at p moved
// into the triangle (into_triangle). The
// material and the pixel sample are the caller's. Selects, no branches: one
// function for the point-by-point path and the lane loop of make_mesh_lanes
// (always inlined: a call in that loop would keep it scalar).
[[gnu::always_inline]] inline ShadePoint eval_mesh_hit(const vec3& v0, const vec3& v1, const vec3& v2, const vec3& n0,
                                                        const vec3& n1, const vec3& n2, float u, float v,
                                                        const vec3& d, bool normalize_normal, bool two_sided) {
    ShadePoint f;
    const float b0 = 1.f - u - v;
    const HitPoint hp = barycentric_hit_point(v0, v1, v2, u, v);
    f.p = hp.p;
    f.p_error = hp.p_error;
    const MeshFacing facing = mesh_facing(v0, v1, v2, d);
    f.e = facing.e;
    const vec3 ng = facing.ng;
    // Phong shading: the vertex normals interpolated, renormalised unless
    // asked not to (the shortened normal is what the lecture warns about: it
    // darkens the middle of every triangle). A zero, NaN or cancelled normal
    // falls back to ng.
    const vec3 ni = b0 * n0 + u * n1 + v * n2;
    const vec3 n = normalize_normal ? normalize_or(ni, ng) : select(is_finite(ni), ni, ng);
    const bool back = facing.back;
    f.back = back;
    const bool flip = back & two_sided;
    f.ng = select(flip, -ng, ng);
    f.n = select(flip, -n, n);
    f.p_shadow = into_triangle(f.p, f.p_error, v0, v1, v2);
    return f;
}

// Barycentrics of Embree's (u, v): p = (1−u−v)·v0 + u·v1 + v·v2.
inline vec3 barycentrics(float u, float v) { return {1.f - u - v, u, v}; }

// One lane's mesh hit, or mesh null for a lane without one.
struct MeshHit {
    const Mesh* mesh;
    unsigned prim;
    bool normalize_normal;
};

struct PacketTriangles;  // packet_triangles.h

// The mesh hits of packet rh into `lanes` (the fields eval_mesh_hit sets;
// with Hanika's terminator offset where the mesh asks for it). Every lane is
// written, those without a mesh hit with a harmless finite frame that the
// caller overwrites or leaves inactive; materials, pixels and the active
// flags are the caller's. `few`: the packet's distinct triangles where it
// has few (find_triangles, packet_triangles.h), else null. `may_be_wide`:
// some hit's mesh may have a wide triangle (core/hit_point.h), else no hit
// is tested. Instantiated for every GLANZ_FOR_CHANNEL_COUNTS.
template <int N>
void make_mesh_lanes(const MeshHit* hits, const PacketTriangles* few, const RayHitPacket& rh, bool may_be_wide,
                     ShadeLanesN<N>& lanes);

// Only lanes.back of the mesh hits (as make_mesh_lanes computes it), for a
// packet whose hits read nothing else of their geometry: vertex colours
// (flat at a vertex, Gouraud) without AOVs or textures. The other fields are
// left unwritten. RGB frames (the vertex cache is RGB only).
void make_mesh_sides(const MeshHit* hits, const PacketTriangles* few, const RayHitPacket& rh, ShadeLanes& lanes);

// A hit of the ray o + t·d on triangle t of mesh m at Embree's (u, v),
// written into `sp` (in place: this is the hot path of every pixel).
void make_shade_point_on_mesh(const Mesh& m, const uvec3& t, float u, float v, const vec3& o, const vec3& d,
                              const Material& mat, bool normalize_normal, ShadePoint& sp, bool& back_face);

// The same, returned by value, for callers off the hot path.
inline ShadePoint shade_point_on_mesh(const Mesh& m, const uvec3& t, float u, float v, const vec3& o, const vec3& d,
                                      const Material& mat, bool normalize_normal, bool& back_face) {
    ShadePoint sp;
    make_shade_point_on_mesh(m, t, u, v, o, d, mat, normalize_normal, sp, back_face);
    return sp;
}

// A hit on an exact sphere at o + t·d: the point is projected back onto the
// sphere and the normal is the exact radial direction.
ShadePoint shade_point_on_sphere(const Sphere& s, const vec3& o, const vec3& d, float t, const Material& mat);

}  // namespace glanz
