#pragma once
// A packet of shade points as a structure of arrays: one array per
// coordinate, so that a loop over the lanes compiles to SIMD instructions.
// The point-like lights evaluate whole packets this way, applying the same
// inline functions as the one-point code (light_sample.h, lighting_model.h)
// lane by lane.
#include "lighting/direct_lighting.h"
#include "lighting/shade_point.h"

#include <array>
#include <cstring>
#include <type_traits>

namespace glanz {

// Lanes whose default construction writes nothing: a packet's geometry is
// written in full, every lane, by make_mesh_lanes or clear_lanes, and
// zeroing it first costs a measurable share of a frame.
struct Vec3Lanes {
    float x[packet_width], y[packet_width], z[packet_width];

    Vec3Lanes() {}

    vec3 operator[](int i) const { return {x[i], y[i], z[i]}; }
    void set(int i, const vec3& v) {
        x[i] = v.x;
        y[i] = v.y;
        z[i] = v.z;
    }
};

struct ColorLanes {
    float r[packet_width], g[packet_width], b[packet_width];

    Color operator[](int i) const { return {r[i], g[i], b[i]}; }
    void set(int i, const Color& c) {
        r[i] = c.r;
        g[i] = c.g;
        b[i] = c.b;
    }
};

template <class T>
struct LaneArray {
    T v[packet_width];

    LaneArray() {}
    T& operator[](int i) { return v[i]; }
    const T& operator[](int i) const { return v[i]; }
};

// The lanes of one field: Vec3Lanes for vectors, an array for the rest.
template <class T>
struct LanesOf {
    using type = LaneArray<T>;
};
template <>
struct LanesOf<vec3> {
    using type = Vec3Lanes;
};
template <class T>
using Lanes = typename LanesOf<T>::type;

// Each lane's material as numbers, and whether the lane is lit: zero (all
// lanes inactive) until set_lane_material and the shading algorithm say
// otherwise. Flags are ints (0 or 1): they mix with float lanes in vector code.
struct LaneMaterials {
    ColorLanes ambient{}, diffuse{}, specular{};  // ra, rd and rs of each lane's material
    std::array<float, packet_width> shininess{};
    std::array<int, packet_width> active{};
    std::array<int, packet_width> blinn{};         // Blinn-Phong highlight, else Phong
    std::array<int, packet_width> has_specular{};  // the plan has specular and this rs > 0
};

// A packet of shade points (written in full before use: see Vec3Lanes)
// with their materials (zero by default).
struct ShadeLanes : ShadeFields<Lanes>, LaneMaterials {};
static_assert(std::is_trivially_copyable_v<ShadeLanes>, "clear_lanes zeroes ShadeLanes bytewise");

// The material's part of lane i. `specular` false (the plan has no
// highlight) clears has_specular; without a highlight rs is stored as 0, so
// that rd·n·l + rs·0 is rd·n·l exactly.
inline void set_lane_material(ShadeLanes& s, int i, const Material& m, bool specular) {
    s.material[i] = &m;
    s.ambient.set(i, m.ambient);
    s.diffuse.set(i, m.diffuse);
    s.has_specular[i] = specular && !is_black(m.specular);
    s.specular.set(i, s.has_specular[i] ? m.specular : Color(0.f));
    s.shininess[i] = m.shininess;
    s.blinn[i] = m.highlight == Highlight::blinn;
}

// Lane i's fields become those of sp (not its activity or material numbers).
[[gnu::always_inline]] inline void set_lane_point(ShadeLanes& s, int i, const ShadePoint& sp) {
    zip_fields(s, sp, [i](auto& lanes, const auto& value) {
        if constexpr (requires { lanes.set(i, value); }) lanes.set(i, value);
        else lanes[i] = value;
    });
}

// Lane i becomes the point sp, active.
inline void set_lane(ShadeLanes& s, int i, const ShadePoint& sp, bool specular) {
    set_lane_point(s, i, sp);
    s.active[i] = 1;
    set_lane_material(s, i, *sp.material, specular);
}

// Lane i as one point, for the code that works point by point.
inline ShadePoint lane_point(const ShadeLanes& s, int i) {
    ShadePoint sp;
    zip_fields(sp, s, [i](auto& value, const auto& lanes) { value = lanes[i]; });
    return sp;
}

// All lanes inactive, with every number a finite one (zeros), so that
// vector loops over all lanes compute nothing undefined.
inline void clear_lanes(ShadeLanes& s) { std::memset(static_cast<void*>(&s), 0, sizeof s); }

}  // namespace glanz
