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

}  // namespace glanz
