#pragma once
// A packet of shade points as a structure of arrays: one array per
// coordinate, so that a loop over the lanes compiles to SIMD instructions.
// The point-like lights evaluate whole packets this way, applying the same
// inline functions as the one-point code (light_sample.h, lighting_model.h)
// lane by lane.
#include "core/channels.h"
#include "lighting/direct_lighting.h"
#include "lighting/shade_point.h"
#include "lighting/spectral_colors.h"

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

// N colour channels per lane, one array per channel.
template <int N>
struct ChannelLanes {
    float c[N][packet_width];

    Channels<N> operator[](int i) const {
        Channels<N> out;
        for (int k = 0; k < N; ++k) out.c[k] = c[k][i];
        return out;
    }
    void set(int i, const Channels<N>& v) {
        for (int k = 0; k < N; ++k) c[k][i] = v.c[k];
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
template <int N>
struct LaneMaterials {
    ChannelLanes<N> ambient{}, diffuse{}, specular{};  // ra, rd and rs of each lane's material
    ChannelLanes<N> emission{};  // GL_EMISSION (RGB only: 0 in a spectral frame)
    std::array<float, packet_width> shininess{};
    std::array<int, packet_width> active{};
    std::array<int, packet_width> blinn{};         // Blinn-Phong highlight, else Phong
    std::array<int, packet_width> has_specular{};  // the plan has specular and this rs > 0
};

// A packet of shade points (written in full before use: see Vec3Lanes)
// with their materials in N channels (zero by default) and, in a spectral
// frame, their wavelengths.
template <int N>
struct ShadeLanesN : ShadeFields<Lanes>, LaneMaterials<N>, LaneWavelengths<N> {};
static_assert(std::is_trivially_copyable_v<ShadeLanes>, "clear_lanes zeroes ShadeLanes bytewise");

// Where the lanes' colours come from: a material's ra, rd or rs (`rgb`, the
// coefficient `term` of m) and an emitted colour at lane i's channels. For
// RGB (N = 3) these are the scene's colours; a spectral frame reads the
// spectra at the lane's wavelengths here, and nowhere else. One coefficient
// per call: at N = 3 each becomes three plain copies.
template <int N>
Channels<N> material_channels(const Material& m, const Color& rgb, MaterialTerm term, const ShadeLanesN<N>& s,
                              int i) {
    if constexpr (N == 3) {
        return to_channels(rgb);
    } else {
        Channels<N> out;
        material_values(s, m, term, i, out.c);
        return out;
    }
}

// Which emitted colour: light j (j >= 0), the background, or Σ Ia.
constexpr int background_source = -1, ambient_source = -2;

// `rgb` is an emitted colour of `source`: what a light delivers (its colour
// times `factor`, the spot factor and falloff of LightSample), an area
// light's radiance, the ambient Ia, or the background.
template <int N>
Channels<N> light_channels(const Color& rgb, int source, float factor, const ShadeLanesN<N>& s, int i) {
    if constexpr (N == 3) {
        return to_channels(rgb);
    } else {
        const SpectralColors& c = *s.colors;
        const int t = source >= 0 ? c.light0 + source : source == background_source ? c.background : c.ambient;
        return saturate_finite(spectral_channels<N>(s, t, i) * factor);
    }
}

// The material's part of lane i. `specular` false (the plan has no
// highlight) clears has_specular; without a highlight rs is stored as 0, so
// that rd·n·l + rs·0 is rd·n·l exactly.
template <int N>
void set_lane_material(ShadeLanesN<N>& s, int i, const Material& m, bool specular) {
    s.material[i] = &m;
    s.has_specular[i] = has_highlight(m, specular);
    s.shininess[i] = m.shininess;
    s.blinn[i] = m.highlight == Highlight::blinn;
    if constexpr (N != 3) {
        float a[N], d[N], r[N] = {};
        material_values(s, m, MaterialTerm::ambient, i, a);
        material_values(s, m, MaterialTerm::diffuse, i, d);
        if (s.has_specular[i]) material_values(s, m, MaterialTerm::specular, i, r);
        for (int k = 0; k < N; ++k) {
            s.ambient.c[k][i] = a[k];
            s.diffuse.c[k][i] = d[k];
            s.specular.c[k][i] = r[k];
        }
        return;
    }
    if constexpr (N == 3) s.emission.set(i, to_channels(m.emission));
    s.ambient.set(i, material_channels(m, m.ambient, MaterialTerm::ambient, s, i));
    s.diffuse.set(i, material_channels(m, m.diffuse, MaterialTerm::diffuse, s, i));
    s.specular.set(i, s.has_specular[i] ? material_channels(m, m.specular, MaterialTerm::specular, s, i)
                                        : Channels<N>(0.f));
}

// Every lane takes material m, as set_lane_material would lane by lane:
// for a packet on one material, in loops over the whole packet (vector
// stores). RGB. Whether a lane is lit stays the caller's (active).
inline void set_lanes_material(ShadeLanesN<3>& s, const Material& m, bool specular) {
    constexpr int W = packet_width;
    const int has_specular = has_highlight(m, specular);
    const int blinn = m.highlight == Highlight::blinn;
    for (int i = 0; i < W; ++i) {
        s.material[i] = &m;
        s.has_specular[i] = has_specular;
        s.shininess[i] = m.shininess;
        s.blinn[i] = blinn;
    }
    const Color none(0.f);
    const Color* colors[4] = {&m.emission, &m.ambient, &m.diffuse, has_specular ? &m.specular : &none};
    ChannelLanes<3>* lanes[4] = {&s.emission, &s.ambient, &s.diffuse, &s.specular};
    for (int t = 0; t < 4; ++t) {
        const float c[3] = {colors[t]->r, colors[t]->g, colors[t]->b};
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < W; ++i) lanes[t]->c[k][i] = c[k];
    }
}

// Lane i's fields become those of sp (not its activity or material numbers).
template <int N>
[[gnu::always_inline]] inline void set_lane_point(ShadeLanesN<N>& s, int i, const ShadePoint& sp) {
    zip_fields(s, sp, [i](auto& lanes, const auto& value) {
        if constexpr (requires { lanes.set(i, value); }) lanes.set(i, value);
        else lanes[i] = value;
    });
}

// Lane i becomes the point sp, active.
template <int N>
void set_lane(ShadeLanesN<N>& s, int i, const ShadePoint& sp, bool specular) {
    set_lane_point(s, i, sp);
    s.active[i] = 1;
    set_lane_material(s, i, *sp.material, specular);
}

// Lane i as one point, for the code that works point by point.
template <int N>
ShadePoint lane_point(const ShadeLanesN<N>& s, int i) {
    ShadePoint sp;
    zip_fields(sp, s, [i](auto& value, const auto& lanes) { value = lanes[i]; });
    return sp;
}

// All lanes inactive, with every number a finite one (zeros), so that
// vector loops over all lanes compute nothing undefined. The wavelengths
// are not touched.
template <int N>
void clear_lanes(ShadeLanesN<N>& s) {
    if constexpr (N == 3) {
        std::memset(static_cast<void*>(&s), 0, sizeof s);
        return;
    }
    std::memset(static_cast<void*>(static_cast<ShadeFields<Lanes>*>(&s)), 0, sizeof(ShadeFields<Lanes>));
    std::memset(static_cast<void*>(static_cast<LaneMaterials<N>*>(&s)), 0, sizeof(LaneMaterials<N>));
}

}  // namespace glanz
