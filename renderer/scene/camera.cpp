#include "scene/camera.h"

#include <cmath>

namespace glanz {

CameraFrame make_camera_frame(const Camera& c, int width, int height) {
    CameraFrame f;
    f.type = c.type;
    f.width = width;
    f.height = height;
    f.ndc_x = 2.f / float(width);
    f.ndc_y = 2.f / float(height);
    f.eye = c.eye;
    // gluLookAt's basis: f = normalize(target − eye), s = normalize(f × up), u = s × f.
    f.forward = glm::normalize(c.target - c.eye);
    f.right = glm::normalize(glm::cross(f.forward, c.up));
    f.up = glm::cross(f.right, f.forward);
    const float aspect = float(width) / float(height);
    if (c.type == CameraType::perspective) {
        f.half_h = float(std::tan(double(c.fovy) * M_PI / 360.0));
        f.half_w = f.half_h * aspect;
    } else {
        f.half_h = 0.5f * c.height;
        f.half_w = f.half_h * aspect;
    }
    return f;
}

// With d = −z_eye, GL's window depth is (z_ndc + 1)/2 where
//   glFrustum: z_ndc = (f + n)/(f − n) − 2fn/((f − n)·d), so a = f/(f − n), b = −fn/(f − n);
//   f → ∞:     z_ndc = 1 − 2n/d,                            so a = 1,          b = −n;
//   glOrtho:   z_ndc = (2d − f − n)/(f − n),                so a = −n/(f − n), b = 1/(f − n).
// Both give 0 at d = n and 1 at d = f. The coefficients are formed in double.
DepthMap make_depth_map(const Camera& c) {
    const double n = c.near, f = c.far;
    DepthMap m;
    m.perspective = c.type == CameraType::perspective;
    if (!m.perspective) {
        m.a = float(-n / (f - n));
        m.b = float(1 / (f - n));
    } else if (std::isinf(f)) {
        m.a = 1;
        m.b = float(-n);
    } else {
        m.a = float(f / (f - n));
        m.b = float(-f * n / (f - n));
    }
    return m;
}

vec3 project(const CameraFrame& f, const vec3& p) {
    const vec3 v = p - f.eye;
    const float depth = glm::dot(v, f.forward);
    float x = glm::dot(v, f.right), y = glm::dot(v, f.up);
    if (f.type == CameraType::perspective) {
        x /= depth;
        y /= depth;
    }
    const float ndc_x = x / f.half_w, ndc_y = y / f.half_h;
    return {(ndc_x + 1.f) * 0.5f * float(f.width), (1.f - ndc_y) * 0.5f * float(f.height), depth};
}

}  // namespace glanz
