#pragma once
// A quad light's samples (sample(QuadSampler), emitter_shapes.h) for a
// packet's lanes at once: sample k of every lane as lane loops, which the
// compiler turns into vector code, where sample takes one lane at a time.
// Each lane keeps its own map, the spherical rectangle or the area, and
// each value has exactly sample's bits.
#include "core/packet.h"
#include "lighting/emitter_shapes.h"

namespace glanz {

// The lanes' samplers (make_sampler) as one array per value, made once per
// packet. A lane that is not used has zeros and any results it gets are
// not read.
struct QuadSamplerLanes {
    const QuadEmitter* quad = nullptr;
    const QuadSampler* samplers = nullptr;  // the lanes' own, for the lanes taken one at a time
    glm::dvec3 front{0.0};  // the same for every lane, as the area
    double area = 0.0;
    // 1: the spherical rectangle (rect_ok), 0: by area; as wide as a
    // double, which keeps the loops in vectors of doubles
    double by_rect[packet_width];
    double ox[packet_width], oy[packet_width], oz[packet_width];
    // SphericalRectangle's frame and constants
    double xx[packet_width], xy[packet_width], xz[packet_width];
    double yx[packet_width], yy[packet_width], yz[packet_width];
    double zx[packet_width], zy[packet_width], zz[packet_width];
    double x0[packet_width], x1[packet_width], y0[packet_width], y1[packet_width], z0[packet_width];
    double b0[packet_width], b1[packet_width], k[packet_width], angle_sum[packet_width], c0_sq[packet_width];
    double solid_angle[packet_width];
};

QuadSamplerLanes make_sampler_lanes(const QuadEmitter& q, const QuadSampler (&s)[packet_width],
                                    const bool (&use)[packet_width]);

// out[i] = sample(s[i], u1[i], u2[i]) for every lane with want[i], the same
// bits; the other lanes' out is left as it was. The spherical rectangles
// and the points by area each as a lane loop where enough lanes take that
// map, else one lane at a time.
void sample_lanes(const QuadSamplerLanes& s, const double (&u1)[packet_width], const double (&u2)[packet_width],
                  const bool* want, Direction (&out)[packet_width]);

}  // namespace glanz
