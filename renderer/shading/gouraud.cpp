#include "shading/gouraud.h"

#include "shading/surface.h"

#include <cmath>

namespace glanz {

vec3 screen_barycentrics(const CameraFrame& f, const vec3& v0, const vec3& v1, const vec3& v2, float px, float py,
                         const vec3& fallback) {
    const vec3 a = project(f, v0), b = project(f, v1), c = project(f, v2);
    const double area = (double(b.x) - a.x) * (double(c.y) - a.y) - (double(c.x) - a.x) * (double(b.y) - a.y);
    if (!(std::abs(area) > 0)) return fallback;
    const double w1 = ((double(px) - a.x) * (double(c.y) - a.y) - (double(c.x) - a.x) * (double(py) - a.y)) / area;
    const double w2 = ((double(b.x) - a.x) * (double(py) - a.y) - (double(px) - a.x) * (double(b.y) - a.y)) / area;
    return {float(1 - w1 - w2), float(w1), float(w2)};
}

void shade_gouraud(const ShadeFrame& frame, const Mesh& m, int mi, unsigned prim, float u, float v, vec2 pix,
                   bool back, ShadedSample& out, Color* shares, int lane) {
    constexpr int W = packet_width;
    const uvec3 tri = m.triangles[prim];
    vec3 b = barycentrics(u, v);
    if (m.shading.interpolation == Interpolation::screen)
        b = screen_barycentrics(frame.camera, m.positions[tri.x], m.positions[tri.y], m.positions[tri.z], pix.x, pix.y,
                                b);
    VertexCache& vc = *frame.vertex_cache;
    out.color = saturate_finite(vc.color(mi, tri.x, back) * b.x + vc.color(mi, tri.y, back) * b.y +
                                vc.color(mi, tri.z, back) * b.z);
    for (std::size_t j = 0; j < frame.light_shares; ++j)
        shares[j * W + lane] = vc.share(mi, tri.x, back, j) * b.x + vc.share(mi, tri.y, back, j) * b.y +
                               vc.share(mi, tri.z, back, j) * b.z;
}

}  // namespace glanz
