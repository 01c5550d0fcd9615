#include "lighting/visibility.h"

#include <algorithm>
#include <cmath>

namespace glanz {

ShadowSegment segment_to_area_point(const glm::dvec3& point, const glm::dvec3& light_normal, const vec3& o) {
    const glm::dvec3 v = point - glm::dvec3(o);
    const double dist = glm::length(v);
    if (!(dist > 0.0)) return {vec3(0.f), 0.f};
    const double cos_light = std::abs(glm::dot(light_normal, v / dist));
    const double extent = std::max({std::abs(point.x), std::abs(point.y), std::abs(point.z)});
    const double gap = 1e-4 * dist + (cos_light > 0.0 ? 0x1p-18 * extent / cos_light : dist);
    return {vec3(v / dist), float(dist - gap)};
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
