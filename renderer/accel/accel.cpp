#include "accel/accel.h"

#include "accel/sphere_intersect.h"

#include <embree3/rtcore.h>

#include <cstddef>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

namespace glanz {

// Our packets must be bit-compatible with Embree's, since they are passed as such.
using EmbreeRayHit = RTCRayHitNt<packet_width>;
static_assert(RTC_MAX_INSTANCE_LEVEL_COUNT == 1);
static_assert(sizeof(RayPacket) == sizeof(RTCRayNt<packet_width>));
static_assert(sizeof(HitPacket) == sizeof(RTCHitNt<packet_width>));
static_assert(offsetof(RayHitPacket, hit) == offsetof(EmbreeRayHit, hit));
static_assert(offsetof(RayPacket, tfar) == offsetof(RTCRayNt<packet_width>, tfar));
static_assert(offsetof(RayPacket, flags) == offsetof(RTCRayNt<packet_width>, flags));
static_assert(offsetof(HitPacket, geomID) == offsetof(RTCHitNt<packet_width>, geomID));
static_assert(offsetof(HitPacket, instID) == offsetof(RTCHitNt<packet_width>, instID));

namespace {

// Embree reports errors through a callback; the API boundary below turns the
// first recorded one into an exception.
struct ErrorLog {
    std::mutex mutex;
    std::string first;
};

void on_error(void* user, RTCError code, const char* message) {
    auto* log = static_cast<ErrorLog*>(user);
    std::lock_guard<std::mutex> lock(log->mutex);
    if (log->first.empty()) log->first = "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
}

// ---- exact spheres as Embree user geometry ----------------------------------

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
    const auto& spheres = *static_cast<const std::vector<Sphere>*>(args->geometryUserPtr);
    const Sphere& s = spheres[args->primID];
    // Pad by a few ulps so rounding in the box never clips the sphere.
    const float r = s.radius * (1 + 1e-6f) + 1e-30f;
    const vec3 pad = glm::abs(s.center) * 1e-6f;
    RTCBounds* b = args->bounds_o;
    b->lower_x = s.center.x - r - pad.x; b->lower_y = s.center.y - r - pad.y; b->lower_z = s.center.z - r - pad.z;
    b->upper_x = s.center.x + r + pad.x; b->upper_y = s.center.y + r + pad.y; b->upper_z = s.center.z + r + pad.z;
}

// Embree's callbacks for user geometry, lane by lane: test(o, d, tnear, tfar,
// hit) returns the distance of a hit in [tnear, tfar] (filling its normal and
// barycentrics) or a negative number.
struct UserHit {
    vec3 ng{0.f};
    float u = 0, v = 0;
};

template <class Test>
void intersect_lanes(const RTCIntersectFunctionNArguments* args, const Test& test) {
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const vec3 o(RTCRayN_org_x(ray, args->N, i), RTCRayN_org_y(ray, args->N, i), RTCRayN_org_z(ray, args->N, i));
        const vec3 d(RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i), RTCRayN_dir_z(ray, args->N, i));
        float& tfar = RTCRayN_tfar(ray, args->N, i);
        UserHit h;
        const float t = test(o, d, RTCRayN_tnear(ray, args->N, i), tfar, h);
        if (!(t >= 0)) continue;
        tfar = t;
        RTCHitN_Ng_x(hit, args->N, i) = h.ng.x;
        RTCHitN_Ng_y(hit, args->N, i) = h.ng.y;
        RTCHitN_Ng_z(hit, args->N, i) = h.ng.z;
        RTCHitN_u(hit, args->N, i) = h.u;
        RTCHitN_v(hit, args->N, i) = h.v;
        RTCHitN_primID(hit, args->N, i) = args->primID;
        RTCHitN_geomID(hit, args->N, i) = args->geomID;
        RTCHitN_instID(hit, args->N, i, 0) = args->context->instID[0];
    }
}

template <class Test>
void occluded_lanes(const RTCOccludedFunctionNArguments* args, const Test& test) {
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const vec3 o(RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i), RTCRayN_org_z(args->ray, args->N, i));
        const vec3 d(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i));
        float& tfar = RTCRayN_tfar(args->ray, args->N, i);
        UserHit h;
        if (test(o, d, RTCRayN_tnear(args->ray, args->N, i), tfar, h) >= 0) tfar = -std::numeric_limits<float>::infinity();
    }
}

float sphere_test(const Sphere& s, const vec3& o, const vec3& d, float tnear, float tfar, UserHit& h) {
    return intersect_sphere(s, o, d, tnear, tfar, h.ng);
}

void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
    const Sphere& s = (*static_cast<const std::vector<Sphere>*>(args->geometryUserPtr))[args->primID];
    intersect_lanes(args, [&](const vec3& o, const vec3& d, float tn, float tf, UserHit& h) { return sphere_test(s, o, d, tn, tf, h); });
}

// Shadow rays need no normal: occludes_sphere decides as sphere_test does.
void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
    const Sphere& s = (*static_cast<const std::vector<Sphere>*>(args->geometryUserPtr))[args->primID];
    occluded_lanes(args, [&](const vec3& o, const vec3& d, float tn, float tf, UserHit&) {
        return occludes_sphere(s, o, d, tn, tf) ? 0.f : -1.f;
    });
}

// ---- watertight triangles as Embree user geometry ----------------------------
//
// Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection" (JCGT 2013):
// the vertices are moved into a space where the ray runs along +z from the
// origin, and the edge functions are 2D orientations of the moved vertices.
// A vertex moves the same way for every triangle it belongs to, and each
// orientation is formed in double from float products, which are exact there,
// so its sign is exact. The triangles of a closed mesh then cover the ray's
// point (0, 0) without a gap, at edges and at vertices alike.

struct RaySpace {
    int kx, ky, kz;  // kz: the axis along which |d| is largest
    float sx, sy, sz;
};

RaySpace make_ray_space(const vec3& d) {
    const vec3 a = glm::abs(d);
    const int kz = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
    int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
    if (d[kz] < 0) std::swap(kx, ky);  // keeps the winding, so U, V, W keep their sign convention
    const float sz = 1.0f / d[kz];
    return {kx, ky, kz, d[kx] * sz, d[ky] * sz, sz};
}

// The hit distance t in [tnear, tfar] and Embree's barycentrics (u for p1,
// v for p2), or t = -1.
float intersect_triangle(const RaySpace& r, const vec3& o, const vec3& p0, const vec3& p1, const vec3& p2,
                         float tnear, float tfar, float& u, float& v) {
    const vec3 a = p0 - o, b = p1 - o, c = p2 - o;
    const float ax = a[r.kx] - r.sx * a[r.kz], ay = a[r.ky] - r.sy * a[r.kz];
    const float bx = b[r.kx] - r.sx * b[r.kz], by = b[r.ky] - r.sy * b[r.kz];
    const float cx = c[r.kx] - r.sx * c[r.kz], cy = c[r.ky] - r.sy * c[r.kz];
    const double U = double(cx) * by - double(cy) * bx;
    const double V = double(ax) * cy - double(ay) * cx;
    const double W = double(bx) * ay - double(by) * ax;
    // On an edge or a vertex (a zero) both sides count, so nothing slips through.
    if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return -1;
    const double det = U + V + W;
    if (det == 0) return -1;  // seen edge-on
    const double T = U * double(r.sz * a[r.kz]) + V * double(r.sz * b[r.kz]) + W * double(r.sz * c[r.kz]);
    const double t = T / det;
    if (!(t >= tnear && t <= tfar)) return -1;
    u = float(V / det);
    v = float(W / det);
    return float(t);
}

void triangle_bounds(const RTCBoundsFunctionArguments* args) {
    const Mesh& m = *static_cast<const Mesh*>(args->geometryUserPtr);
    const uvec3 t = m.triangles[args->primID];
    const vec3 p0 = m.positions[t[0]], p1 = m.positions[t[1]], p2 = m.positions[t[2]];
    // Embree's traversal of user geometry is not conservative: a few ulps of
    // padding keep a ray through a shared vertex or edge inside every box.
    const vec3 lo = glm::min(p0, glm::min(p1, p2)), hi = glm::max(p0, glm::max(p1, p2));
    const vec3 pad = glm::max(glm::abs(lo), glm::abs(hi)) * 1e-6f + 1e-30f;
    RTCBounds* b = args->bounds_o;
    b->lower_x = lo.x - pad.x; b->lower_y = lo.y - pad.y; b->lower_z = lo.z - pad.z;
    b->upper_x = hi.x + pad.x; b->upper_y = hi.y + pad.y; b->upper_z = hi.z + pad.z;
}

// The triangle primID of the mesh behind args, with glanz's watertight test.
template <class Args>
auto triangle_test(const Args* args) {
    const Mesh& m = *static_cast<const Mesh*>(args->geometryUserPtr);
    const uvec3 tri = m.triangles[args->primID];
    const vec3 p0 = m.positions[tri[0]], p1 = m.positions[tri[1]], p2 = m.positions[tri[2]];
    return [p0, p1, p2](const vec3& o, const vec3& d, float tnear, float tfar, UserHit& h) {
        const float t = intersect_triangle(make_ray_space(d), o, p0, p1, p2, tnear, tfar, h.u, h.v);
        if (t >= 0) h.ng = glm::cross(p1 - p0, p2 - p0);
        return t;
    };
}

void triangle_intersect(const RTCIntersectFunctionNArguments* args) { intersect_lanes(args, triangle_test(args)); }

void triangle_occluded(const RTCOccludedFunctionNArguments* args) { occluded_lanes(args, triangle_test(args)); }

}  // namespace

struct Accel::Impl {
    ErrorLog log;
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<GeometryRef> geometries;
    bool robust_compact = false;  // RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT: see Accel::occluded

    void check(const char* what) {
        std::lock_guard<std::mutex> lock(log.mutex);
        if (!log.first.empty()) throw std::runtime_error(std::string(what) + ": " + log.first);
    }
    // Commits g, attaches it to the scene as geometry `ref` and releases it.
    void attach(RTCGeometry g, GeometryRef ref) {
        rtcCommitGeometry(g);
        const unsigned id = rtcAttachGeometry(scene, g);
        rtcReleaseGeometry(g);
        if (id != geometries.size()) throw std::runtime_error("unexpected Embree geometry id");
        geometries.push_back(ref);
    }
    // A user geometry of `count` primitives whose callbacks read `data`.
    template <class Data>
    void attach_user(unsigned count, const Data* data, RTCBoundsFunction bounds, RTCIntersectFunctionN intersect,
                     RTCOccludedFunctionN occluded, GeometryRef ref) {
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(g, count);
        rtcSetGeometryUserData(g, const_cast<Data*>(data));
        rtcSetGeometryBoundsFunction(g, bounds, nullptr);
        rtcSetGeometryIntersectFunction(g, intersect);
        rtcSetGeometryOccludedFunction(g, occluded);
        attach(g, ref);
    }
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

Accel::Accel(const Scene& s, Options options) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.device = rtcNewDevice("verbose=0");
    if (!m.device) throw std::runtime_error("cannot create the Embree device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(m.device, on_error, &m.log);
    m.scene = rtcNewScene(m.device);
    // Compact leaves index the vertex buffer instead of holding copies of
    // the vertices: 52 instead of about 117 bytes a triangle for BVH and
    // mesh together on a 1 M-triangle mesh, for about 13 % more render time
    // (docs/performance.md, Large meshes); worth it only for large scenes.
    std::size_t triangles = 0;
    for (const Mesh& mesh : s.meshes) triangles += mesh.triangles.size();
    const bool compact = triangles >= compact_bvh_triangles;
    m.robust_compact = compact && options.robust;
    rtcSetSceneFlags(m.scene, RTCSceneFlags((options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE) |
                                            (compact ? RTC_SCENE_FLAG_COMPACT : RTC_SCENE_FLAG_NONE)));
    rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);

    for (std::size_t mi = 0; mi < s.meshes.size(); ++mi) {
        const Mesh& mesh = s.meshes[mi];
        const GeometryRef ref{GeometryRef::Kind::mesh, int(mi)};
        if (options.watertight) {
            m.attach_user(unsigned(mesh.triangles.size()), &mesh, triangle_bounds, triangle_intersect, triangle_occluded, ref);
            continue;
        }
        RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        // The scene's own arrays, not copies (the scene outlives the Accel):
        // 12 bytes a triangle less. Embree reads a vertex 16 bytes at a
        // time, so the last one needs 4 readable bytes after it: shared when
        // the vector's storage has room past its end, else copied into a
        // buffer that Embree pads itself.
        if (mesh.triangles.empty()) {
            // No storage to share; the geometry keeps the mesh's id.
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, sizeof(vec3), 0);
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, sizeof(uvec3), 0);
            m.check("allocating mesh buffers");
            m.attach(g, ref);
            continue;
        }
        if (mesh.positions.capacity() > mesh.positions.size()) {
            rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.positions.data(), 0,
                                       sizeof(vec3), mesh.positions.size());
        } else {
            void* v = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, sizeof(vec3),
                                              mesh.positions.size());
            m.check("allocating mesh buffers");
            std::memcpy(v, mesh.positions.data(), mesh.positions.size() * sizeof(vec3));
        }
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.triangles.data(), 0,
                                   sizeof(uvec3), mesh.triangles.size());
        m.check("setting mesh buffers");
        m.attach(g, ref);
    }
    if (!s.spheres.empty())
        m.attach_user(unsigned(s.spheres.size()), &s.spheres, sphere_bounds, sphere_intersect, sphere_occluded,
                      {GeometryRef::Kind::spheres, 0});
    rtcCommitScene(m.scene);
    m.check("building the BVH");
}

Accel::~Accel() = default;

const GeometryRef& Accel::geometry(unsigned geom_id) const { return impl_->geometries[geom_id]; }
unsigned Accel::geometry_count() const { return unsigned(impl_->geometries.size()); }

void* Accel::native_scene() const { return impl_->scene; }

void Accel::intersect(const int* valid, RayHitPacket& p, bool coherent) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    for (int i = 0; i < packet_width; ++i) {
        p.hit.geomID[i] = invalid_id;
        p.hit.primID[i] = invalid_id;
        p.hit.instID[0][i] = invalid_id;
    }
    auto* e = reinterpret_cast<EmbreeRayHit*>(&p);
    if constexpr (packet_width == 4) rtcIntersect4(valid, impl_->scene, &ctx, reinterpret_cast<RTCRayHit4*>(e));
    else if constexpr (packet_width == 8) rtcIntersect8(valid, impl_->scene, &ctx, reinterpret_cast<RTCRayHit8*>(e));
    else rtcIntersect16(valid, impl_->scene, &ctx, reinterpret_cast<RTCRayHit16*>(e));
}

namespace {

// Embree 3.13's 16-wide occlusion test on a robust compact BVH can loop
// forever on rays it answers at once elsewhere: on a 512 × 512-segment
// sphere its answer to the same packet depended on how deep the caller's
// stack was (docs/performance.md, Point lights, 2026-12-24); its 8-wide
// test answered at every depth tried. Such scenes trace their packets as
// two halves of 8.
void occluded_in_halves(const int* valid, RTCScene scene, RTCIntersectContext& ctx, RayPacket& p) {
    // Both are 12 arrays of 4-byte fields in the same order, 16 lanes and 8.
    constexpr int H = 8, fields = 12;
    static_assert(packet_width == 2 * H && sizeof(RayPacket) == fields * packet_width * 4 &&
                  sizeof(RTCRay8) == fields * H * 4);
    auto* const whole = reinterpret_cast<unsigned char*>(&p);
    for (int h = 0; h < packet_width; h += H) {
        alignas(32) RTCRay8 r;
        alignas(32) int v[H];
        auto* const half = reinterpret_cast<unsigned char*>(&r);
        std::memcpy(v, valid + h, sizeof v);
        for (int f = 0; f < fields; ++f) std::memcpy(half + f * H * 4, whole + (f * packet_width + h) * 4, H * 4);
        rtcOccluded8(v, scene, &ctx, &r);
        std::memcpy(p.tfar + h, r.tfar, sizeof r.tfar);
    }
}

}  // namespace

void Accel::occluded(const int* valid, RayPacket& p, bool coherent) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    if constexpr (packet_width == 16)
        if (impl_->robust_compact) return occluded_in_halves(valid, impl_->scene, ctx, p);
    if constexpr (packet_width == 4) rtcOccluded4(valid, impl_->scene, &ctx, reinterpret_cast<RTCRay4*>(&p));
    else if constexpr (packet_width == 8) rtcOccluded8(valid, impl_->scene, &ctx, reinterpret_cast<RTCRay8*>(&p));
    else rtcOccluded16(valid, impl_->scene, &ctx, reinterpret_cast<RTCRay16*>(&p));
}

}  // namespace glanz
