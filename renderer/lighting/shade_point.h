#pragma once
// A point where the lighting model is evaluated, with its fields listed
// once: ShadePoint holds one point, ShadeLanes (shade_lanes.h) a packet's
// points with one array per coordinate. Both layouts are made from
// ShadeFields, and zip_fields visits the fields of two layouts in pairs, so
// a new field is added here and nowhere else. Every field has a default
// (zero, null), so none is ever read uninitialised.
#include "core/math.h"
#include "core/packet.h"
#include "scene/material.h"

#include <array>
#include <cstdint>

namespace glanz {

template <template <class> class Slot>
struct ShadeFields {
    Slot<vec3> p{};         // position
    Slot<vec3> p_error{};   // bound on the rounding error of p (see core/ray_offset.h)
    Slot<vec3> ng{};        // geometric normal, on the viewer's side for two-sided surfaces
    Slot<vec3> n{};         // shading normal (unit)
    Slot<vec3> e{};         // unit vector towards the viewer
    Slot<vec3> p_shadow{};  // where shadow rays start (p, or p lifted by the terminator offset)
    Slot<int> lifted{};     // p_shadow is lifted: let the shadow ray, not ng, decide the light's side
    Slot<int> back{};       // the viewer sees the surface's back side
    Slot<int> raw_normal{}; // n is not unit (a file's normals kept as given): no cap on the highlight's cosine
    Slot<const Material*> material{};
    // Which pixel (or vertex) and sample this point is: the seed of area-light
    // sampling, so random numbers depend on these alone.
    Slot<std::uint32_t> pixel{}, sample{};
};

// f(a.field, b.field) for every field of ShadeFields, in declaration order.
// Always inlined: set_lane_point runs it in lane loops, which a call keeps
// scalar.
template <class A, class B, class F>
[[gnu::always_inline]] inline void zip_fields(A& a, B& b, F&& f) {
    f(a.p, b.p);
    f(a.p_error, b.p_error);
    f(a.ng, b.ng);
    f(a.n, b.n);
    f(a.e, b.e);
    f(a.p_shadow, b.p_shadow);
    f(a.lifted, b.lifted);
    f(a.back, b.back);
    f(a.raw_normal, b.raw_normal);
    f(a.material, b.material);
    f(a.pixel, b.pixel);
    f(a.sample, b.sample);
}

template <class T>
using One = T;
using ShadePoint = ShadeFields<One>;

}  // namespace glanz
