#pragma once
// Camera rays with OpenGL's conventions: gluLookAt + gluPerspective (fovy
// vertical, aspect = width/height) or glOrtho with a view height. Pixel
// coordinates have row 0 at the top; (x + 0.5, y + 0.5) is the centre of
// pixel (x, y), where a rasterizer samples.
#include "core/packet.h"

#include <limits>
#include <type_traits>

namespace glanz {

enum class CameraType { perspective, orthographic };

// Where the highlight's view vector points from (OpenGL's
// GL_LIGHT_MODEL_LOCAL_VIEWER): `local`, from the point to the eye; `infinite`,
// −forward everywhere (eye space (0, 0, 1)). `automatic` is local for a
// perspective camera and infinite for an orthographic one, as the rays are.
enum class Viewer { automatic, local, infinite };

// gluLookAt(eye, target, up) with gluPerspective(fovy, aspect) or, for the
// orthographic camera, glOrtho with a view `height` and the image's aspect.
struct Camera {
    CameraType type = CameraType::perspective;
    vec3 eye{0, 0, 5};
    vec3 target{0, 0, 0};
    vec3 up{0, 1, 0};
    float fovy = 45;    // degrees, vertical
    float height = 2;   // world units, orthographic only
    Viewer viewer = Viewer::automatic;
    // The clip planes of the window_depth AOV, distances along the view
    // axis; only that AOV reads them (glanz clips nothing). 0: not given.
    float near = 0;
    float far = std::numeric_limits<float>::infinity();  // perspective: the infinite projection
};

// The camera as the renderer uses it: the gluLookAt basis and the image
// plane's extents, derived once per frame.
struct CameraFrame {
    CameraType type = CameraType::perspective;
    vec3 eye{0.f}, forward{0, 0, -1}, right{1, 0, 0}, up{0, 1, 0};
    float half_w = 1, half_h = 1;  // tan(fovy/2)·aspect and tan(fovy/2), or half the view extents
    int width = 1, height = 1;
    float ndc_x = 2, ndc_y = 2;    // 2/width and 2/height: pixels to normalised device units
};

CameraFrame make_camera_frame(const Camera& c, int width, int height);

// The GL depth buffer's value (glDepthRange(0, 1)) of eye-space depth d > 0
// for the camera's clip planes: a + b/d for glFrustum (and for the infinite
// projection when far is infinite), a + b·d for glOrtho; see camera.cpp.
struct DepthMap {
    bool perspective = true;
    float a = 1, b = 0;
};

DepthMap make_depth_map(const Camera& c);

inline float window_depth(const DepthMap& m, float d) { return m.perspective ? m.a + m.b / d : m.a + m.b * d; }

// A world-space vector in eye space (gluLookAt's: x right, y up, z towards the eye).
inline vec3 eye_vector(const CameraFrame& f, const vec3& v) {
    return {glm::dot(v, f.right), glm::dot(v, f.up), -glm::dot(v, f.forward)};
}

// Normalised device coordinates of pixel position (px, py); y flips because
// row 0 is the top.
inline vec2 ndc_of(const CameraFrame& f, float px, float py) { return {px * f.ndc_x - 1.f, 1.f - py * f.ndc_y}; }

inline void camera_ray_perspective(const CameraFrame& f, float px, float py, vec3& origin, vec3& dir) {
    const vec2 q = ndc_of(f, px, py);
    origin = f.eye;
    dir = f.forward + (q.x * f.half_w) * f.right + (q.y * f.half_h) * f.up;
}

inline void camera_ray_orthographic(const CameraFrame& f, float px, float py, vec3& origin, vec3& dir) {
    const vec2 q = ndc_of(f, px, py);
    origin = f.eye + (q.x * f.half_w) * f.right + (q.y * f.half_h) * f.up;
    dir = f.forward;
}

// The ray through the point (px, py) of the image plane, in pixel units.
// Perspective rays start at the eye with forward·d = 1 (so t is eye-space
// depth); orthographic rays start on the eye plane with d = forward.
inline void camera_ray(const CameraFrame& f, float px, float py, vec3& origin, vec3& dir) {
    if (f.type == CameraType::perspective) camera_ray_perspective(f, px, py, origin, dir);
    else camera_ray_orthographic(f, px, py, origin, dir);
}

namespace detail {
// The frame by value: the compiler cannot tell that the packet's stores
// leave a caller's frame alone, and would keep the loop scalar.
template <bool perspective>
void camera_ray_lanes(const CameraFrame f, const vec2* pix, const int* valid, RayPacket& ray) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    for (int i = 0; i < packet_width; ++i) {
        vec3 o, d;
        if constexpr (perspective) camera_ray_perspective(f, pix[i].x, pix[i].y, o, d);
        else camera_ray_orthographic(f, pix[i].x, pix[i].y, o, d);
        ray.org_x[i] = o.x;
        ray.org_y[i] = o.y;
        ray.org_z[i] = o.z;
        ray.dir_x[i] = d.x;
        ray.dir_y[i] = d.y;
        ray.dir_z[i] = d.z;
        ray.tnear[i] = 0.f;
        ray.time[i] = 0.f;
        ray.tfar[i] = valid[i] ? inf : 0.f;
        ray.mask[i] = ~0u;
        ray.id[i] = unsigned(i);
        ray.flags[i] = 0;
    }
}
}  // namespace detail

// The camera rays through the image-plane points pix[i] (in pixels) into a
// packet, with tfar = inf on the lanes whose valid[i] is set and an empty
// ray (tfar = 0) elsewhere. One loop per camera type, without branches, so
// that it compiles to SIMD code.
inline void make_camera_rays(const CameraFrame& f, const vec2* pix, const int* valid, RayPacket& ray) {
    if (f.type == CameraType::perspective) detail::camera_ray_lanes<true>(f, pix, valid, ray);
    else detail::camera_ray_lanes<false>(f, pix, valid, ray);
}

// Whether the viewer of `c` is at infinity.
inline bool infinite_viewer(const Camera& c) {
    return c.viewer == Viewer::infinite || (c.viewer == Viewer::automatic && c.type == CameraType::orthographic);
}

inline vec3 view_vector(const CameraFrame& f, const vec3& p) {
    if (f.type == CameraType::orthographic) return -f.forward;
    return normalize_or(f.eye - p, -f.forward);
}

// Window coordinates (px, py, eye depth) of a world point: the inverse of camera_ray.
vec3 project(const CameraFrame& f, const vec3& p);

}  // namespace glanz
