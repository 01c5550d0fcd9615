// Camera rays against OpenGL's definition: the ray through the centre of pixel
// (x, y) is what gluUnProject gives for that window point at depths 0 and 1,
// with gluLookAt and gluPerspective (or glOrtho), window y flipped.
#include "scene/camera.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <vector>

using namespace glanz;
using glanz::test::gl_ray;

namespace {

struct Case {
    Camera camera;
    int width, height;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    Camera a;
    a.eye = {1, 2, 5};
    a.target = {0, 0.5f, 0};
    a.up = {0, 1, 0};
    a.fovy = 40;
    out.push_back({a, 64, 48});
    Camera b;
    b.eye = {-3, 1, -2};
    b.target = {1, 0, 1};
    b.up = {0.2f, 1, 0.1f};  // not orthogonal to the view, not unit
    b.fovy = 75;
    out.push_back({b, 37, 101});  // taller than wide
    Camera o;
    o.type = CameraType::orthographic;
    o.eye = {0.5f, 5, 0.25f};
    o.target = {0, 0, 0};
    o.up = {0, 0, -1};
    o.height = 3;
    out.push_back({o, 80, 30});
    Camera p;
    p.type = CameraType::orthographic;
    p.eye = {2, 1, 3};
    p.target = {-1, 0.5f, 0};
    p.up = {0, 1, 0};
    p.height = 0.75f;
    out.push_back({p, 33, 65});
    return out;
}

std::vector<std::pair<int, int>> pixels(int w, int h) {
    return {{0, 0}, {w - 1, 0}, {0, h - 1}, {w - 1, h - 1}, {w / 2, h / 2}, {w / 3, 2 * h / 3}, {7, 3}, {w - 5, h / 4}};
}

}  // namespace

TEST(Camera, PixelCentreRayMatchesGluUnProject) {
    for (const Case& c : cases()) {
        const CameraFrame f = make_camera_frame(c.camera, c.width, c.height);
        for (const auto& [x, y] : pixels(c.width, c.height)) {
            SCOPED_TRACE(::testing::Message() << c.width << "x" << c.height << " pixel " << x << "," << y
                                              << (c.camera.type == CameraType::orthographic ? " ortho" : " persp"));
            vec3 o, d;
            camera_ray(f, x + 0.5f, y + 0.5f, o, d);
            const auto gl = gl_ray(c.camera, c.width, c.height, x + 0.5, y + 0.5);
            const glm::dvec3 du = glm::normalize(glm::dvec3(d));
            EXPECT_NEAR(du.x, gl.dir.x, 1e-5);
            EXPECT_NEAR(du.y, gl.dir.y, 1e-5);
            EXPECT_NEAR(du.z, gl.dir.z, 1e-5);
            if (c.camera.type == CameraType::perspective) {
                EXPECT_EQ(o, c.camera.eye);
                // Perspective directions are scaled so that t is eye-space depth.
                EXPECT_NEAR(glm::dot(glm::dvec3(d), glm::dvec3(f.forward)), 1.0, 1e-6);
                // The unprojected near-plane point lies on the ray.
                const glm::dvec3 v = gl.near_point - glm::dvec3(o);
                EXPECT_LT(glm::length(v - glm::dot(v, du) * du), 1e-5 * glm::length(v));
            } else {
                const double scale = 1 + glm::length(glm::dvec3(c.camera.eye));
                EXPECT_NEAR(o.x, gl.origin.x, 1e-5 * scale);
                EXPECT_NEAR(o.y, gl.origin.y, 1e-5 * scale);
                EXPECT_NEAR(o.z, gl.origin.z, 1e-5 * scale);
            }
        }
    }
}

TEST(Camera, ImageCornersMatchTheFrustumEdges) {
    // The window point (0, 0) is the top-left corner of the image: the ray
    // through it lies on the frustum's left and top planes.
    for (const Case& c : cases()) {
        const CameraFrame f = make_camera_frame(c.camera, c.width, c.height);
        for (const auto& [px, py] : std::vector<std::pair<double, double>>{
                 {0, 0}, {c.width, 0}, {0, c.height}, {c.width, c.height}}) {
            vec3 o, d;
            camera_ray(f, float(px), float(py), o, d);
            const auto gl = gl_ray(c.camera, c.width, c.height, px, py);
            const glm::dvec3 du = glm::normalize(glm::dvec3(d));
            EXPECT_NEAR(glm::length(du - gl.dir), 0.0, 1e-5) << px << "," << py;
        }
    }
}

TEST(Camera, TopRowLooksUpAndLeftColumnLooksLeft) {
    Camera c;
    c.eye = {0, 0, 0};
    c.target = {0, 0, -1};
    c.fovy = 90;
    const CameraFrame f = make_camera_frame(c, 64, 48);
    vec3 o, d;
    camera_ray(f, 0.5f, 0.5f, o, d);  // top-left pixel
    EXPECT_LT(d.x, 0);
    EXPECT_GT(d.y, 0);
    // fovy 90: the top edge of the image is at 45° above the axis, aspect 4/3.
    camera_ray(f, 32, 0, o, d);
    EXPECT_NEAR(d.y / -d.z, 1.0, 1e-6);
    camera_ray(f, 0, 24, o, d);
    EXPECT_NEAR(d.x / -d.z, -4.0 / 3.0, 1e-6);
}

TEST(Camera, ProjectInvertsCameraRay) {
    for (const Case& c : cases()) {
        const CameraFrame f = make_camera_frame(c.camera, c.width, c.height);
        for (const auto& [x, y] : pixels(c.width, c.height)) {
            vec3 o, d;
            camera_ray(f, x + 0.5f, y + 0.5f, o, d);
            const vec3 p = o + 3.f * d;
            const vec3 w = project(f, p);
            EXPECT_NEAR(w.x, x + 0.5, 1e-3);
            EXPECT_NEAR(w.y, y + 0.5, 1e-3);
            if (c.camera.type == CameraType::perspective) {
                EXPECT_NEAR(w.z, 3.0, 1e-5);
            }
        }
    }
}

TEST(Camera, ViewVectorPointsToTheViewer) {
    const Case c = cases()[0];
    const CameraFrame f = make_camera_frame(c.camera, c.width, c.height);
    const vec3 p(0.3f, -0.2f, 0.1f);
    const vec3 e = view_vector(f, p);
    const glm::dvec3 want = glm::normalize(glm::dvec3(c.camera.eye) - glm::dvec3(p));
    EXPECT_NEAR(glm::length(glm::dvec3(e) - want), 0.0, 1e-6);
    const Case oc = cases()[2];
    const CameraFrame fo = make_camera_frame(oc.camera, oc.width, oc.height);
    EXPECT_EQ(view_vector(fo, p), -fo.forward);
}
