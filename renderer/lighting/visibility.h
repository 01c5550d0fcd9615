#pragma once
// Visibility V(p, ω) for every light kind: where a shadow ray starts, when
// the surface itself blocks the light, where the ray ends, and the packet in
// which shadow rays are traced through Accel::occluded.
//
// The per-lane parts are inline and free of branches, so that the lane loops
// of the point-like lights (direct_lighting.cpp) stay SIMD code.
#include "accel/accel.h"
#include "core/packet.h"
#include "core/ray_offset.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace glanz {

// A light in direction w behind the geometric surface (normal ng) is
// blocked by the surface itself, whatever the interpolated normal says;
// unless the shadow ray starts from a lifted point (ShadePoint::lifted),
// which sees past the facet: then the ray decides.
inline bool blocked_by_surface(const vec3& ng, const vec3& w, bool lifted) {
    return !(glm::dot(ng, w) > 0) & !lifted;
}

// Where the shadow ray towards w starts. From a lifted point too the origin
// is pushed past the error of p (the lift itself adds only a few roundings
// of a small vector).
inline vec3 shadow_origin(const vec3& p_shadow, const vec3& p_error, const vec3& ng, const vec3& w) {
    return offset_ray_origin(p_shadow, p_error, ng, w);
}

// The segment of a shadow ray from its origin: unit direction and length.
struct ShadowSegment {
    vec3 dir;
    float tfar;  // ≤ 0: nothing to trace
};

// Towards a point-like light at p + distance·l (distance +inf: a directional
// light, the ray follows l). Stops just short of the light so that a surface
// through the light's position does not count as an occluder of itself: it
// aims from the (offset, perhaps lifted) origin o at the light itself.
inline ShadowSegment segment_to_light(const vec3& p, const vec3& l, float distance, const vec3& o) {
    const bool finite = distance <= std::numeric_limits<float>::max();
    const vec3 to_light = p + l * (finite ? distance : 0.f) - o;
    const float len = glm::length(to_light);
    const vec3 aim = to_light / len;
    const bool aimed = finite & (len > 0);
    ShadowSegment s;
    s.dir.x = aimed ? aim.x : l.x;
    s.dir.y = aimed ? aim.y : l.y;
    s.dir.z = aimed ? aim.z : l.z;
    s.tfar = finite ? len * (1 - 1e-6f) : distance;
    return s;
}

// Segments towards sampled points of an area light, up to packet_width at
// once. Each ray, from o towards a point with the light's normal there, stops
// short of it by 1e-4 of its distance plus 2^-18 of the point's largest
// coordinate divided by |cos θ_light|, a bound on where the emitter's own
// float triangles can lie along the ray: so a planar emitter that is in the
// Accel (to be seen) never shadows itself, and occluders closer to the
// emitter than that gap are ignored. Seen edge-on, or from the point
// itself, there is nothing to trace (tfar ≤ 0). The roots and divisions in
// double are most of a segment's time: make() is a loop the compiler turns
// into vector code.
struct AreaSegments {
    double px[packet_width], py[packet_width], pz[packet_width];  // the points on the light
    double nx[packet_width], ny[packet_width], nz[packet_width];  // the light's normal at them
    float ox[packet_width], oy[packet_width], oz[packet_width];   // the rays' origins
    // The segments, from make().
    float dx[packet_width], dy[packet_width], dz[packet_width], tfar[packet_width];

    void set(int i, const glm::dvec3& point, const glm::dvec3& light_normal, const vec3& o) {
        px[i] = point.x, py[i] = point.y, pz[i] = point.z;
        nx[i] = light_normal.x, ny[i] = light_normal.y, nz[i] = light_normal.z;
        ox[i] = o.x, oy[i] = o.y, oz[i] = o.z;
    }
    // The segments of entries 0 … n - 1.
    void make(int n);
    ShadowSegment segment(int i) const { return {vec3(dx[i], dy[i], dz[i]), tfar[i]}; }
    vec3 origin(int i) const { return vec3(ox[i], oy[i], oz[i]); }
};

// Up to packet_width shadow rays, traced as one packet.
struct ShadowPacket {
    RayPacket ray;
    alignas(64) int valid[packet_width];  // Embree wants the mask aligned to the packet

    // Lane i: the ray o + t·s.dir, t in [0, s.tfar], when `traced`; else no
    // ray (with finite zeros in every field).
    void set(int i, bool traced, const vec3& o, const ShadowSegment& s) {
        valid[i] = traced ? -1 : 0;
        ray.org_x[i] = traced ? o.x : 0.f;
        ray.org_y[i] = traced ? o.y : 0.f;
        ray.org_z[i] = traced ? o.z : 0.f;
        ray.dir_x[i] = traced ? s.dir.x : 0.f;
        ray.dir_y[i] = traced ? s.dir.y : 0.f;
        ray.dir_z[i] = traced ? s.dir.z : 1.f;
        ray.tnear[i] = 0.f;
        ray.time[i] = 0.f;
        ray.tfar[i] = traced ? s.tfar : 0.f;
        ray.mask[i] = ~0u;
        ray.id[i] = unsigned(i);
        ray.flags[i] = 0;
    }

    // Lanes from `first` on carry no ray.
    void clear(int first) {
        for (int i = first; i < packet_width; ++i) set(i, false, vec3(0.f), ShadowSegment{vec3(0.f), 0.f});
    }

    // Traces the lanes that carry a ray, if any, and adds their count to
    // `rays`. Returns whether it traced; after it, blocked(i) holds.
    bool trace(const Accel& accel, bool coherent, std::uint64_t& rays);

    bool blocked(int i) const { return valid[i] && ray.tfar[i] < 0; }
};

}  // namespace glanz
