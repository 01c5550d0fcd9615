#include "lighting/quad_sample_lanes.h"

#include <algorithm>
#include <cmath>

namespace glanz {

constexpr int W = packet_width;
constexpr int min_loop_lanes = 4;

QuadSamplerLanes make_sampler_lanes(const QuadEmitter& q, const QuadSampler (&s)[W], const bool (&use)[W]) {
    QuadSamplerLanes l;
    l.quad = &q;
    l.samplers = s;
    const QuadSampler none;
    for (int i = 0; i < W; ++i) {
        const QuadSampler& si = use[i] ? s[i] : none;
        if (use[i]) l.front = si.front, l.area = si.area;  // from the quad alone: every lane's are the same
        const SphericalRectangle& r = si.rect;
        l.by_rect[i] = si.rect_ok ? 1.0 : 0.0;
        l.ox[i] = si.origin.x, l.oy[i] = si.origin.y, l.oz[i] = si.origin.z;
        l.xx[i] = r.x.x, l.xy[i] = r.x.y, l.xz[i] = r.x.z;
        l.yx[i] = r.y.x, l.yy[i] = r.y.y, l.yz[i] = r.y.z;
        l.zx[i] = r.z.x, l.zy[i] = r.z.y, l.zz[i] = r.z.z;
        l.x0[i] = r.x0, l.x1[i] = r.x1, l.y0[i] = r.y0, l.y1[i] = r.y1, l.z0[i] = r.z0;
        l.b0[i] = r.b0, l.b1[i] = r.b1, l.k[i] = r.k, l.angle_sum[i] = r.angle_sum, l.c0_sq[i] = r.c0_sq;
        l.solid_angle[i] = r.solid_angle;
    }
    return l;
}

namespace {

// The spherical rectangles of the lanes with rect[i], as sample takes them
// (sample_spherical_rectangle, spherical_sampling.cpp).
void sample_rectangles(const QuadSamplerLanes& s, const double (&u1)[W], const double (&u2)[W], const bool (&rect)[W],
                       Direction (&out)[W]) {
    double sin_au[W], cos_au[W];
    for (int i = 0; i < W; ++i) sin_au[i] = u1[i] * s.angle_sum[i] + s.k[i];
    // The sine and cosine one lane at a time: the scalar functions' bits.
    for (int i = 0; i < W; ++i) {
        const double au = sin_au[i];
        sin_au[i] = rect[i] ? std::sin(au) : 0.0;
        cos_au[i] = rect[i] ? std::cos(au) : 0.0;
    }
    double px[W], py[W], pz[W], dx[W], dy[W], dz[W], weight[W];
    for (int i = 0; i < W; ++i) {
        const double z0 = s.z0[i], sn = sin_au[i];
        const double g = cos_au[i] * s.b0[i] - s.b1[i];
        const double arg = g * g - s.c0_sq[i] * sn * sn;
        const double root = std::copysign(std::sqrt(0.0 < arg ? arg : 0.0), g);
        const double xu = std::clamp(-z0 * sn / root, s.x0[i], s.x1[i]);
        const double d2 = xu * xu + z0 * z0;
        const double y0 = s.y0[i], y1 = s.y1[i];
        const double h0 = y0 / std::sqrt(d2 + y0 * y0);
        const double h1 = y1 / std::sqrt(d2 + y1 * y1);
        const double hv = h0 + u2[i] * (h1 - h0);
        const double hv2 = hv * hv;
        const double yv = std::clamp(hv2 < 1.0 - 1e-14 ? hv * std::sqrt(d2 / (1.0 - hv2)) : y1, y0, y1);
        const double vx = (xu * s.xx[i] + yv * s.yx[i]) + z0 * s.zx[i];
        const double vy = (xu * s.xy[i] + yv * s.yy[i]) + z0 * s.zy[i];
        const double vz = (xu * s.xz[i] + yv * s.yz[i]) + z0 * s.zz[i];
        const double len = std::sqrt((vx * vx + vy * vy) + vz * vz);
        const double inv = 1.0 / len;
        px[i] = s.ox[i] + vx, py[i] = s.oy[i] + vy, pz[i] = s.oz[i] + vz;
        dx[i] = vx * inv, dy[i] = vy * inv, dz[i] = vz * inv;
        // Its and sample's tests, one select each (1 / Ω > 0 holds exactly
        // for a finite Ω > 0).
        const double sa = s.solid_angle[i];
        double w = 1.0 / sa > 0.0 ? sa : 0.0;
        w = z0 != 0.0 ? w : 0.0;
        weight[i] = len > 0.0 ? w : 0.0;
    }
    for (int i = 0; i < W; ++i)
        if (rect[i]) out[i] = weight[i] > 0.0 ? Direction{{px[i], py[i], pz[i]}, {dx[i], dy[i], dz[i]}, s.front, weight[i]}
                                              : Direction{};
}

// The points by area of the lanes with on[i], as sample takes them
// (by_area, emitter_shapes.cpp).
void sample_areas(const QuadSamplerLanes& s, const double (&u1)[W], const double (&u2)[W], const bool (&on)[W],
                  Direction (&out)[W]) {
    const QuadEmitter& q = *s.quad;
    double px[W], py[W], pz[W], dx[W], dy[W], dz[W], weight[W];
    for (int i = 0; i < W; ++i) {
        px[i] = (q.corner.x + u1[i] * q.edge1.x) + u2[i] * q.edge2.x;
        py[i] = (q.corner.y + u1[i] * q.edge1.y) + u2[i] * q.edge2.y;
        pz[i] = (q.corner.z + u1[i] * q.edge1.z) + u2[i] * q.edge2.z;
        dx[i] = px[i] - s.ox[i], dy[i] = py[i] - s.oy[i], dz[i] = pz[i] - s.oz[i];
        const double dist2 = (dx[i] * dx[i] + dy[i] * dy[i]) + dz[i] * dz[i];
        const double cos_light = (s.front.x * dx[i] + s.front.y * dy[i]) + s.front.z * dz[i];
        const double w = s.area * std::abs(cos_light) / (dist2 * dist2);
        weight[i] = dist2 > 0.0 ? w : 0.0;
    }
    for (int i = 0; i < W; ++i)
        if (on[i]) out[i] = weight[i] > 0.0 ? Direction{{px[i], py[i], pz[i]}, {dx[i], dy[i], dz[i]}, s.front, weight[i]}
                                            : Direction{};
}

}  // namespace

void sample_lanes(const QuadSamplerLanes& s, const double (&u1)[W], const double (&u2)[W], const bool* want,
                  Direction (&out)[W]) {
    bool rect[W], area[W];
    int rects = 0, areas = 0;
    for (int i = 0; i < W; ++i) {
        rect[i] = want[i] && s.by_rect[i] != 0.0;
        area[i] = want[i] && s.by_rect[i] == 0.0;
        rects += rect[i];
        areas += area[i];
    }
    // A lane loop computes all the lanes, wanted or not: for fewer than
    // min_loop_lanes, taking them one at a time is the cheaper.
    if (rects >= min_loop_lanes) sample_rectangles(s, u1, u2, rect, out);
    if (areas >= min_loop_lanes) sample_areas(s, u1, u2, area, out);
    for (int i = 0; i < W; ++i)
        if ((rect[i] && rects < min_loop_lanes) || (area[i] && areas < min_loop_lanes))
            out[i] = sample(s.samplers[i], u1[i], u2[i]);
}

}  // namespace glanz
