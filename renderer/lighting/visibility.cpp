#include "lighting/visibility.h"

namespace glanz {

void AreaSegments::make(int n) {
    for (int i = 0; i < n; ++i) {
        const double vx = px[i] - double(ox[i]), vy = py[i] - double(oy[i]), vz = pz[i] - double(oz[i]);
        const double dist = std::sqrt((vx * vx + vy * vy) + vz * vz);
        const double ux = vx / dist, uy = vy / dist, uz = vz / dist;
        const double cos_light = std::abs((nx[i] * ux + ny[i] * uy) + nz[i] * uz);
        // std::max({|x|, |y|, |z|}), the first of the largest.
        double extent = std::abs(px[i]);
        extent = extent < std::abs(py[i]) ? std::abs(py[i]) : extent;
        extent = extent < std::abs(pz[i]) ? std::abs(pz[i]) : extent;
        const double gap = 1e-4 * dist + (cos_light > 0.0 ? 0x1p-18 * extent / cos_light : dist);
        const bool apart = dist > 0.0;
        dx[i] = apart ? float(ux) : 0.f;
        dy[i] = apart ? float(uy) : 0.f;
        dz[i] = apart ? float(uz) : 0.f;
        tfar[i] = apart ? float(dist - gap) : 0.f;
    }
}

bool ShadowPacket::trace(const Accel& accel, bool coherent, std::uint64_t& rays) {
    int any = 0;
    for (int i = 0; i < packet_width; ++i) any |= valid[i];
    if (!any) return false;
    accel.occluded(valid, ray, coherent);
    for (int i = 0; i < packet_width; ++i) rays += valid[i] != 0;
    return true;
}

}  // namespace glanz
