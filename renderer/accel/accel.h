#pragma once
// The ray-tracing seam: Embree behind a small interface (build, intersect,
// occluded), so nothing outside renderer/accel/ includes Embree's headers.
//
// Rays travel in packets (core/packet.h).
#include "core/packet.h"
#include "scene/scene.h"

#include <cstdint>
#include <memory>
#include <string>

namespace glanz {

// Which scene primitive a geomID names.
struct GeometryRef {
    enum class Kind { mesh, spheres } kind;
    int index;  // into Scene::meshes (kind mesh)
};

// From this many triangles in a scene the BVH is compact (Embree's
// RTC_SCENE_FLAG_COMPACT): below it the saving (about 65 bytes a triangle)
// is under 17 MB, small against what glanz occupies before it loads a
// scene (about 147 MB), and not worth the slower traversal.
constexpr std::size_t compact_bvh_triangles = std::size_t(1) << 18;

class Accel {
public:
    struct Options {
        // Embree's robust mode (RTC_SCENE_FLAG_ROBUST): watertight along shared
        // edges; a ray aimed exactly at a vertex still slips through at times.
        bool robust = true;
        // glanz's own triangle test instead of Embree's (accel.cpp), watertight
        // at vertices too, and slower (docs/robustness.md, Watertightness;
        // docs/performance.md). Scenes choose with "triangles" (render/plan.h).
        bool watertight = false;
    };
    // Builds the BVH over all meshes and exact spheres of `scene`, which must
    // outlive the Accel unchanged (the spheres are read during traversal;
    // Embree reads the meshes' triangles, and often their positions, in place).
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
