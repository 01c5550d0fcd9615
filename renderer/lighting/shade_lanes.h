#pragma once
// A packet of shade points as a structure of arrays: one array per
// coordinate, so that a loop over the lanes compiles to SIMD instructions.
// The point-like lights evaluate whole packets this way, applying the same
// inline functions as the one-point code (light_sample.h, lighting_model.h)
// lane by lane.
#include "lighting/direct_lighting.h"

namespace glanz {

struct Vec3Lanes {
    float x[packet_width], y[packet_width], z[packet_width];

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

struct ShadeLanes {
    Vec3Lanes p, p_error, ng, n, e, p_shadow;  // as in ShadePoint
    ColorLanes ambient, diffuse, specular;     // ra, rd and rs of each lane's material
    float shininess[packet_width];
    // Flags as ints (0 or 1): they mix with float lanes in vector code.
    int active[packet_width];
    int lifted[packet_width];
    int blinn[packet_width];         // Blinn-Phong highlight, else Phong
    int has_specular[packet_width];  // the plan has specular and this rs > 0
    const Material* material[packet_width];
    std::uint32_t pixel[packet_width], sample[packet_width];
};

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

// Lane i becomes the point sp, active.
inline void set_lane(ShadeLanes& s, int i, const ShadePoint& sp, bool specular) {
    s.active[i] = 1;
    s.p.set(i, sp.p);
    s.p_error.set(i, sp.p_error);
    s.ng.set(i, sp.ng);
    s.n.set(i, sp.n);
    s.e.set(i, sp.e);
    s.p_shadow.set(i, sp.p_shadow);
    s.lifted[i] = sp.lifted;
    s.pixel[i] = sp.pixel;
    s.sample[i] = sp.sample;
    set_lane_material(s, i, *sp.material, specular);
}

// Lane i as one point, for the code that works point by point.
inline ShadePoint lane_point(const ShadeLanes& s, int i) {
    ShadePoint sp;
    sp.p = s.p[i];
    sp.p_error = s.p_error[i];
    sp.ng = s.ng[i];
    sp.n = s.n[i];
    sp.e = s.e[i];
    sp.p_shadow = s.p_shadow[i];
    sp.lifted = s.lifted[i] != 0;
    sp.material = s.material[i];
    sp.pixel = s.pixel[i];
    sp.sample = s.sample[i];
    return sp;
}

// All lanes inactive, with every number a finite one (zeros), so that
// vector loops over all lanes compute nothing undefined.
inline void clear_lanes(ShadeLanes& s) { s = ShadeLanes{}; }

// The same for all but the geometry (p, p_error, ng, n, e, p_shadow,
// lifted), for a caller that writes every lane of those itself.
inline void clear_lane_materials(ShadeLanes& s) {
    s.ambient = s.diffuse = s.specular = ColorLanes{};
    for (int i = 0; i < packet_width; ++i) {
        s.shininess[i] = 0;
        s.active[i] = s.blinn[i] = s.has_specular[i] = 0;
        s.material[i] = nullptr;
        s.pixel[i] = s.sample[i] = 0;
    }
}

}  // namespace glanz
