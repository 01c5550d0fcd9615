#pragma once
// Rays in packets of packet_width lanes, one array per field, laid out
// exactly as Embree's RTCRayHitN (checked at compile time in accel.cpp):
// coherent packets are what makes primary and point-light shadow rays fast,
// and arrays let the loops over the lanes compile to SIMD code. Plain data,
// so that the camera (scene/) can write rays and shading can read hits
// without knowing the accelerator.
#include "core/math.h"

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

}  // namespace glanz
