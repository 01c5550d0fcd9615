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
// shading normal faces.
vec3 lift_shadow_origin(const Mesh& m, const uvec3& t, float u, float v, const vec3& p, bool flipped) {
    const float b[3] = {1.f - u - v, u, v};
    const float side = flipped ? -1.f : 1.f;
    vec3 lift(0.f);
    for (int k = 0; k < 3; ++k) {
        const vec3 nv = side * m.normals[t[k]];
        lift -= b[k] * std::min(0.f, glm::dot(p - m.positions[t[k]], nv)) * nv;
    }
    return p + lift;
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

template <int N>
void make_mesh_lanes(const MeshHit* hits, const RayHitPacket& rh, ShadeLanesN<N>& lanes) {
    constexpr int W = packet_width;
    // A lane without a mesh hit takes triangle 0 of the packet's first mesh
    // at u = v = 1/4: some finite frame, and no branch in the gather.
    const Mesh* first = nullptr;
    for (int i = W - 1; i >= 0; --i) first = hits[i].mesh ? hits[i].mesh : first;
    if (!first) return clear_lanes(lanes);
    bool uniform = true;  // every hit on one mesh, as in most coherent packets
    for (int i = 0; i < W; ++i) uniform &= !hits[i].mesh | (hits[i].mesh == first);

    // Gathered one lane at a time, then one loop that computes every lane's
    // frame with SIMD instructions. With one mesh its arrays are loaded once
    // for the packet, not per lane.
    Vec3Lanes v0, v1, v2, n0, n1, n2, d;
    float u[W], v[W];
    int normalize[W], two_sided[W], lift[W];
    auto gather = [&](auto mesh_of) {
        for (int i = 0; i < W; ++i) {
            const bool hit = hits[i].mesh != nullptr;
            const Mesh& m = mesh_of(i);
            const uvec3 t = m.triangles[hit ? hits[i].prim : 0u];
            v0.set(i, m.positions[t.x]);
            v1.set(i, m.positions[t.y]);
            v2.set(i, m.positions[t.z]);
            n0.set(i, m.normals[t.x]);
            n1.set(i, m.normals[t.y]);
            n2.set(i, m.normals[t.z]);
            d.set(i, rh.ray.direction(i));
            u[i] = hit ? rh.hit.u[i] : 0.25f;
            v[i] = hit ? rh.hit.v[i] : 0.25f;
            normalize[i] = hit & hits[i].normalize_normal;
            two_sided[i] = hit & m.two_sided;
            lift[i] = hit & m.terminator_offset;
        }
    };
    if (uniform) gather([&](int) -> const Mesh& { return *first; });
    else gather([&](int i) -> const Mesh& { return hits[i].mesh ? *hits[i].mesh : *first; });
    bool any_lift = false;
    for (int i = 0; i < W; ++i) any_lift |= lift[i] != 0;
    for (int i = 0; i < W; ++i) {
        set_lane_point(lanes, i,
                       eval_mesh_hit(v0[i], v1[i], v2[i], n0[i], n1[i], n2[i], u[i], v[i], d[i], normalize[i],
                                     two_sided[i]));
    }
    if (!any_lift) return;
    for (int i = 0; i < W; ++i) {
        if (!lift[i]) continue;
        const Mesh& m = *hits[i].mesh;
        lanes.p_shadow.set(i, lift_shadow_origin(m, m.triangles[hits[i].prim], rh.hit.u[i], rh.hit.v[i], lanes.p[i],
                                                 lanes.back[i] && m.two_sided));
        lanes.lifted[i] = 1;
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
