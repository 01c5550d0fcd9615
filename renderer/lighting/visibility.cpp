#include "lighting/visibility.h"

namespace glanz {

bool ShadowPacket::trace(const Accel& accel, bool coherent, std::uint64_t& rays) {
    int any = 0;
    for (int i = 0; i < packet_width; ++i) any |= valid[i];
    if (!any) return false;
    accel.occluded(valid, ray, coherent);
    for (int i = 0; i < packet_width; ++i) rays += valid[i] != 0;
    return true;
}

}  // namespace glanz
