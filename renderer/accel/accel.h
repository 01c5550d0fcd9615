#pragma once
// The ray-tracing seam: Embree behind a small interface (build, intersect,
// occluded), so nothing outside renderer/accel/ includes Embree's headers.
//
// Rays travel in packets of packet_width lanes, laid out exactly as Embree's
// RTCRayHitN (checked at compile time in accel.cpp), because coherent packets
// are what makes primary and point-light shadow rays fast.
#include "scene/scene.h"

#include <cstdint>
#include <memory>
#include <string>

namespace glanz {

constexpr int packet_width = 16;
constexpr unsigned invalid_id = 0xffffffffu;

struct alignas(64) RayPacket {
    float org_x[packet_width], org_y[packet_width], org_z[packet_width], tnear[packet_width];
    float dir_x[packet_width], dir_y[packet_width], dir_z[packet_width], time[packet_width];
    float tfar[packet_width];
    unsigned mask[packet_width], id[packet_width], flags[packet_width];

    void set(int i, const vec3& o, const vec3& d, float t_near, float t_far) {
        org_x[i] = o.x; org_y[i] = o.y; org_z[i] = o.z; tnear[i] = t_near;
        dir_x[i] = d.x; dir_y[i] = d.y; dir_z[i] = d.z; time[i] = 0;
        tfar[i] = t_far; mask[i] = ~0u; id[i] = unsigned(i); flags[i] = 0;
    }
    vec3 origin(int i) const { return {org_x[i], org_y[i], org_z[i]}; }
    vec3 direction(int i) const { return {dir_x[i], dir_y[i], dir_z[i]}; }
};

struct alignas(64) HitPacket {
    float Ng_x[packet_width], Ng_y[packet_width], Ng_z[packet_width];
    float u[packet_width], v[packet_width];
    unsigned primID[packet_width], geomID[packet_width], instID[1][packet_width];
};

struct alignas(64) RayHitPacket {
    RayPacket ray;
    HitPacket hit;
};

// Which scene primitive a geomID names.
struct GeometryRef {
    enum class Kind { mesh, spheres } kind;
    int index;  // into Scene::meshes (kind mesh)
};

class Accel {
public:
    struct Options {
        // Embree's robust mode (RTC_SCENE_FLAG_ROBUST): watertight along shared
        // edges; a ray aimed exactly at a vertex still slips through at times.
        bool robust = true;
        // glanz's own triangle test instead of Embree's (accel.cpp), watertight
        // at vertices too, at about 1.45 times the render time (README,
        // Watertightness). Scenes choose with "triangles" (render/plan.h).
        bool watertight = false;
    };
    // Builds the BVH over all meshes and exact spheres of `scene`, which must
    // outlive the Accel (the spheres are read during traversal).
    Accel(const Scene& scene, Options options);
    explicit Accel(const Scene& scene) : Accel(scene, Options{}) {}
    ~Accel();
    Accel(const Accel&) = delete;
    Accel& operator=(const Accel&) = delete;

    // valid[i] = -1 for an active lane, 0 for an inactive one (Embree's mask).
    // After intersect, hit.geomID[i] is invalid_id on a miss, else ray.tfar[i]
    // is the distance along the (unnormalised) direction.
    void intersect(const int* valid, RayHitPacket& p, bool coherent) const;
    // After occluded, ray.tfar[i] is -inf for each lane that is blocked.
    void occluded(const int* valid, RayPacket& p, bool coherent) const;

    const GeometryRef& geometry(unsigned geom_id) const;
    unsigned geometry_count() const;  // ids are 0 .. geometry_count() − 1
    // For benchmarks that compare against raw Embree calls: the RTCScene.
    void* native_scene() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace glanz
