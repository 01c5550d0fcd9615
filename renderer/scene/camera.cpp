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
