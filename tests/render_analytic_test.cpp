// Whole renders against closed-form images. Each expected pixel is computed
// here, independently of the renderer: the camera ray from gluUnProject (see
// test_util.h), the hit by our own ray-sphere, ray-plane and ray-box tests in
// double precision, and the lighting model written out by hand.
#include "test_util.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_scheduler_observer.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

using namespace glanz;
using namespace glanz::test;
using glm::dvec3;

namespace {

double channel(const Color& c, int k) { return k == 0 ? c.r : (k == 1 ? c.g : c.b); }

// Nearest t > 0 of the ray on the sphere, or nothing; `margin` receives the
// distance of the line from the silhouette (|distance to centre − r|).
std::optional<double> hit_sphere(const GlRay& r, const dvec3& c, double radius, double& margin) {
    const dvec3 f = r.origin - c;
    const double b = glm::dot(f, r.dir);
    const dvec3 closest = f - b * r.dir;
    const double dist = glm::length(closest);
    margin = std::abs(dist - radius);
    if (dist >= radius) return std::nullopt;
    const double t = -b - std::sqrt(radius * radius - dist * dist);
    if (t <= 0) return std::nullopt;
    return t;
}

// Slab test of the segment o + t·d, t in (t0, t1), against the box [lo, hi].
bool segment_hits_box(const dvec3& o, const dvec3& d, double t0, double t1, const dvec3& lo, const dvec3& hi) {
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {
            if (o[a] < lo[a] || o[a] > hi[a]) return false;
            continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return false;
    }
    return true;
}

// |got − want| ≤ rel·want + abs_floor for every channel.
void expect_pixel(const Color& got, const dvec3& want, double rel, double abs_floor, int x, int y) {
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(channel(got, k), want[k], rel * std::abs(want[k]) + abs_floor)
            << "pixel " << x << "," << y << " channel " << k;
}

const char* sphere_scene = R"({
  "camera": {"type": "orthographic", "eye": [1, 2, 5], "target": [0.2, -0.1, 0.3], "up": [0, 1, 0], "height": 2.5},
  "image": {"width": 64, "height": 48},
  "materials": {"m": {"diffuse": [0.8, 0.5, 0.3]}},
  "objects": [{"shape": "sphere", "center": [0.2, -0.1, 0.3], "radius": 0.9, "exact": true, "material": "m"}],
  "lights": [{"type": "directional", "direction": [-1, -0.5, -2], "intensity": [1, 2, 3]}]
})";

// Renders the sphere scene (with `overrides`) and compares every pixel with
// rd·max(0, n·l)·I at the exact sphere's hit. Pixels whose ray passes within
// `silhouette` of the outline are skipped (a tessellated outline differs).
// Returns the number of pixels on the sphere and the largest error of a pixel
// as a fraction of rd·I.
struct SphereCheck {
    int on_sphere = 0;
    double max_error = 0;
};

// Pixels with |n·l| < `terminator` only have to lie in [0, rd·I·2·terminator].
SphereCheck check_directional_sphere(const std::vector<std::string>& overrides, double rel, double abs_floor,
                                     double silhouette, double terminator = 0) {
    LoadOptions lo;
    lo.overrides = overrides;
    const Scene scene = scene_from_json(sphere_scene, lo);
    const Film film = render_scene(scene);
    const dvec3 c(0.2, -0.1, 0.3);
    const double radius = 0.9;
    const dvec3 l = -glm::normalize(dvec3(-1, -0.5, -2));
    const dvec3 rd(0.8, 0.5, 0.3), I(1, 2, 3);
    SphereCheck out;
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            const GlRay ray = gl_ray(world_camera(scene), film.width, film.height, x + 0.5, y + 0.5);
            double margin = 0;
            const auto t = hit_sphere(ray, c, radius, margin);
            if (margin < silhouette) continue;
            const Color got = film.color[film.index(x, y)];
            if (!t) {
                EXPECT_EQ(got, Color(0.f)) << "background pixel " << x << "," << y;
                continue;
            }
            ++out.on_sphere;
            const dvec3 n = (ray.origin + *t * ray.dir - c) / radius;
            const double cos_theta = std::max(0.0, glm::dot(n, l));
            const dvec3 want = rd * I * cos_theta;
            if (std::abs(glm::dot(n, l)) < terminator) {
                for (int k = 0; k < 3; ++k) {
                    EXPECT_GE(channel(got, k), 0) << x << "," << y;
                    EXPECT_LE(channel(got, k), rd[k] * I[k] * 2 * terminator) << x << "," << y;
                }
                continue;
            }
            expect_pixel(got, want, rel, abs_floor, x, y);
            for (int k = 0; k < 3; ++k)
                out.max_error = std::max(out.max_error, std::abs(channel(got, k) - want[k]) / (rd[k] * I[k]));
        }
    return out;
}

}  // namespace

TEST(RenderAnalytic, DirectionalLightOnExactSphereOrthographic) {
    // 1e-5 relative; near the terminator, where n·l → 0, the float normal's
    // own rounding (~1e-7) dominates, hence an absolute floor of 1e-6.
    const SphereCheck r = check_directional_sphere({}, 1e-5, 1e-6, 1e-4);
    EXPECT_GT(r.on_sphere, 800);  // the disc covers about 30% of the 64×48 image
}

TEST(RenderAnalytic, DirectionalLightOnTessellatedSphere) {
    // 256×128 segments, file normals, Phong shading. The triangles lie inside
    // the sphere by up to s = r(1 − cos(π/128)) ≈ 2.7e-4; a ray that meets the
    // surface at grazing angle γ hits the facet s/tan γ further along, which
    // turns the normal by s/(r·tan γ). With pixels within 1% of r from the
    // outline skipped, γ ≥ 8.1°, so the normal (and n·l) is off by at most
    // ≈ 2.1e-3: every pixel must be within 3e-3 of rd·I of the exact image.
    // Near the terminator a light below the facet's own plane is blocked
    // whatever the smooth normal says; a facet's normal is up to half a
    // segment (π/256 ≈ 0.0123) off the sphere's, so where |n·l| < 0.015 a
    // pixel may be dark and is only checked to be in [0, 0.03·rd·I].
    const SphereCheck r = check_directional_sphere({"objects.0.exact=false", "objects.0.segments=[256,128]"}, 0,
                                                   3e-3 * 0.8, 0.009, 0.015);
    EXPECT_GT(r.on_sphere, 800);
    EXPECT_LT(r.max_error, 3e-3);
}

namespace {

const char* plane_scene = R"({
  "camera": {"eye": [0.3, 4, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 40},
  "image": {"width": 64, "height": 48},
  "materials": {"floor": {"diffuse": [0.7, 0.6, 0.5]}},
  "objects": [{"shape": "quad", "corner": [-10, 0, 10], "edge1": [20, 0, 0], "edge2": [0, 0, -20], "material": "floor"}],
  "lights": [{"type": "point", "position": [0.5, 2, -0.3], "intensity": [10, 20, 30]}]
})";

// Calls f(x, y, p) for every pixel with p the hit of its ray on the plane y = 0.
template <class F>
void for_each_plane_hit(const Scene& scene, const Film& film, F&& f) {
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            const GlRay ray = gl_ray(world_camera(scene), film.width, film.height, x + 0.5, y + 0.5);
            ASSERT_LT(ray.dir.y, 0);
            const double t = -ray.origin.y / ray.dir.y;
            const dvec3 p = ray.origin + t * ray.dir;
            ASSERT_LT(std::max(std::abs(p.x), std::abs(p.z)), 10) << "the plane must fill the image";
            f(x, y, p);
        }
}

}  // namespace

TEST(RenderAnalytic, PointLightAbovePlaneInverseSquare) {
    const Scene scene = scene_from_json(plane_scene);
    const Film film = render_scene(scene);
    const dvec3 L(0.5, 2, -0.3), I(10, 20, 30), rd(0.7, 0.6, 0.5);
    for_each_plane_hit(scene, film, [&](int x, int y, const dvec3& p) {
        const dvec3 v = L - p;
        const double d = glm::length(v), cos_theta = v.y / d;
        expect_pixel(film.color[film.index(x, y)], rd * I * cos_theta / (d * d), 1e-5, 0, x, y);
    });
}

// A floor whose edges pass 4.3e9, where the squared length of their cross
// product passes the float range: its normal is still found, so a light
// from behind the view plane lights every pixel of it, with its shadow
// rays on. Before, the floor fell back to the viewer's direction as its
// normal, and such a light left it black.
TEST(RenderAnalytic, HugeTrianglesKeepTheirNormal) {
    for (double edge : {4e9, 4.4e9, 1e12, 1e15}) {
        Json j = Json::parse(R"({"camera": {"eye": [0, 1, 3], "target": [0, 0, 0], "fovy": 40},
            "image": {"width": 32, "height": 24}, "materials": {"m": {"diffuse": 1}},
            "lights": [{"type": "directional", "direction": [0, -1, 3]}]})");
        j["objects"] = {{{"shape", "quad"}, {"corner", {-edge / 2, 0, edge / 2}}, {"edge1", {edge, 0, 0}},
                         {"edge2", {0, 0, -edge}}, {"material", "m"}}};
        const Film film = render_scene(scene_from_json(j.dump()));
        int lit = 0;
        for (int y = 0; y < film.height; ++y)
            for (int x = 0; x < film.width; ++x) {
                const Color c = film.color[film.index(x, y)];
                if (c.r == 0) continue;  // the sky above the horizon
                ++lit;
                EXPECT_NEAR(c.r, 1 / std::sqrt(10.0), 1e-6) << edge << " at " << x << ", " << y;
            }
        EXPECT_GT(lit, 32 * 24 / 2) << edge;
    }
}

// plane_scene's floor made ±half wide about the origin and tilted by `slope`
// in x and z, with the AOVs of the hit.
Scene wide_floor_scene(double half, double slope) {
    Json j = Json::parse(plane_scene);
    const dvec3 e1 = 2 * half * dvec3(1, slope, 0), e2 = 2 * half * dvec3(0, slope, -1), corner = -(e1 + e2) / 2.0;
    j["objects"][0]["corner"] = {corner.x, corner.y, corner.z};
    j["objects"][0]["edge1"] = {e1.x, e1.y, e1.z};
    j["objects"][0]["edge2"] = {e2.x, e2.y, e2.z};
    j["output"]["aovs"] = {"position", "depth"};
    return scene_from_json(j.dump());
}

// A floor far larger than its distance from the eye is lit at the ray's
// hit: the point, its light and its depth are those of the closed form at
// every size and tilt, as for the floor of ±10. Before, the point was
// Embree's barycentric one, which moves within the plane by ε times the
// vertices' magnitude: 0.14 % of the light at ±1e4, 10 % at ±1e6, 165 % at
// ±1e7. The closed form is that of the plane of the vertices the renderer
// holds, in double.
TEST(RenderAnalytic, WideFloorsAreLitAtTheRaysHit) {
    struct Case {
        double half, slope;
    };
    for (const Case c : {Case{10, 0}, Case{1e4, 0}, Case{1e6, 0}, Case{1e7, 0}, Case{1e9, 0}, Case{1e12, 0},
                         Case{10, 0.1}, Case{1e4, 0.1}, Case{1e6, 0.1}}) {
        const Scene scene = wide_floor_scene(c.half, c.slope);
        const Film film = render_scene(scene);
        const dvec3 L(0.5, 2, -0.3), I(10, 20, 30), rd(0.7, 0.6, 0.5);
        const Camera cam = world_camera(scene);
        const dvec3 eye(cam.eye), forward = glm::normalize(dvec3(cam.target) - eye);
        const Mesh& m = scene.meshes[0];
        const dvec3 v0 = scene.origin + dvec3(m.positions[m.triangles[0].x]),
                    v1 = scene.origin + dvec3(m.positions[m.triangles[0].y]),
                    v2 = scene.origin + dvec3(m.positions[m.triangles[0].z]);
        dvec3 n = glm::normalize(glm::cross(v1 - v0, v2 - v0));
        if (glm::dot(n, eye - v0) < 0) n = -n;
        ASSERT_GT(glm::dot(n, L - v0), 0);
        double worst = 0;
        for (int y = 0; y < film.height; ++y)
            for (int x = 0; x < film.width; ++x) {
                const GlRay ray = gl_ray(cam, film.width, film.height, x + 0.5, y + 0.5);
                const double t = glm::dot(n, v0 - ray.origin) / glm::dot(n, ray.dir);
                const dvec3 p = ray.origin + t * ray.dir;
                ASSERT_GT(t, 0);
                ASSERT_LT(glm::length(p), 20) << "the floor must fill the image";
                const std::size_t k = film.index(x, y);
                const dvec3 v = L - p;
                const double d = glm::length(v);
                expect_pixel(film.color[k], rd * I * glm::dot(n, v) / (d * d * d), 1e-5, 0, x, y);
                worst = std::max(worst, glm::length(dvec3(film.position[k]) - p));
                EXPECT_NEAR(film.depth[k], glm::dot(p - eye, forward), 1e-5) << c.half << " at " << x << ", " << y;
            }
        // The floor's points are within 20 of the eye: a few float roundings.
        EXPECT_LT(worst, 1e-5) << c.half << ", slope " << c.slope;
    }
}

// A room's wall meeting its ceiling, seen from a camera centred on the
// room: the rays of the diagonal pixels pass through the edge itself
// (exactly, in real numbers). A hit there may lie past the edge by its
// rounding, and a shadow ray from it met the ceiling at t ≈ 0: before, 84
// of these pixels were dark. With the light in the room each is the closed
// form of the surface it hit (its normal AOV says which); with the light
// above the ceiling each is dark, so the edge leaks no light either.
TEST(RenderAnalytic, ConcaveEdgesAreLitFromInsideOnly) {
    for (const double light_y : {1.8, 2.5}) {
        SCOPED_TRACE(light_y);
        Json j = Json::parse(R"({"camera": {"eye": [0, 1, 3.9], "target": [0, 1, 0], "fovy": 39},
            "image": {"width": 512, "height": 512}, "materials": {"m": {"diffuse": [0.7, 0.6, 0.5]}},
            "objects": [
              {"shape": "quad", "corner": [-1, 0, 1], "edge1": [0, 0, -2], "edge2": [0, 2, 0], "material": "m", "two_sided": false},
              {"shape": "quad", "corner": [-1, 2, -1], "edge1": [2, 0, 0], "edge2": [0, 0, 2], "material": "m", "two_sided": false}],
            "output": {"aovs": ["normal"]}})");
        j["lights"] = {{{"type", "point"}, {"position", {0, light_y, 0}}, {"intensity", {10, 20, 30}}}};
        const Scene scene = scene_from_json(j.dump());
        const Film film = render_scene(scene);
        const Camera cam = world_camera(scene);
        const dvec3 L(0, light_y, 0), I(10, 20, 30), rd(0.7, 0.6, 0.5);
        int on_edge = 0;
        for (int x = 0; x < film.width / 2; ++x) {
            const GlRay ray = gl_ray(cam, film.width, film.height, x + 0.5, x + 0.5);
            const double t = (-1 - ray.origin.x) / ray.dir.x;  // where it meets x = −1, and y = 2
            const dvec3 p = ray.origin + t * ray.dir;
            ASSERT_NEAR(p.y, 2, 1e-12) << x;
            if (p.z < -1 || p.z > 1) continue;  // past the room's front or back
            ++on_edge;
            const std::size_t k = film.index(x, x);
            const dvec3 n(film.normal[k]);
            ASSERT_NEAR(std::max(n.x, -n.y), 1, 1e-6) << "the wall's or the ceiling's normal at " << x;
            const dvec3 v = L - p;
            const double d = glm::length(v);
            const dvec3 want = light_y < 2 ? rd * I * std::max(0.0, glm::dot(n, v)) / (d * d * d) : dvec3(0.0);
            expect_pixel(film.color[k], want, 1e-5, 0, x, x);
        }
        EXPECT_GT(on_edge, 90);
    }
}

TEST(RenderAnalytic, StratifiedSamplesAreBoxFiltered) {
    // spp 4 without jitter: the pixel is the mean of the 2×2 strata centres,
    // (x + 1/4 or 3/4, y + 1/4 or 3/4).
    LoadOptions lo;
    lo.overrides = {"image.spp=4", "image.jitter=false"};
    const Scene scene = scene_from_json(plane_scene, lo);
    const Film film = render_scene(scene);
    const dvec3 L(0.5, 2, -0.3), I(10, 20, 30), rd(0.7, 0.6, 0.5);
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            dvec3 sum(0.0);
            for (double sy : {0.25, 0.75})
                for (double sx : {0.25, 0.75}) {
                    const GlRay ray = gl_ray(world_camera(scene), film.width, film.height, x + sx, y + sy);
                    const dvec3 p = ray.origin - ray.origin.y / ray.dir.y * ray.dir;
                    const dvec3 v = L - p;
                    const double d = glm::length(v);
                    sum += rd * I * (v.y / d) / (d * d);
                }
            expect_pixel(film.color[film.index(x, y)], sum / 4.0, 1e-5, 0, x, y);
        }
}

TEST(RenderAnalytic, PointLightAbovePlanePolynomialFalloff) {
    LoadOptions lo;
    lo.overrides = {"lights.0.falloff=[1, 0.5, 0.25]"};
    const Scene scene = scene_from_json(plane_scene, lo);
    const Film film = render_scene(scene);
    const dvec3 L(0.5, 2, -0.3), I(10, 20, 30), rd(0.7, 0.6, 0.5);
    for_each_plane_hit(scene, film, [&](int x, int y, const dvec3& p) {
        const dvec3 v = L - p;
        const double d = glm::length(v), cos_theta = v.y / d;
        expect_pixel(film.color[film.index(x, y)], rd * I * cos_theta / (1 + 0.5 * d + 0.25 * d * d), 1e-5, 0, x, y);
    });
}

namespace {

// I·cosⁿα·cosθ/d² inside a 35° cone, 0 outside; pixels within 0.2° of the
// cone's edge are skipped (the image samples it at pixel centres).
void check_spot_above_plane(double exponent) {
    LoadOptions lo;
    lo.overrides = {R"(lights.0={"type": "spot", "position": [0.2, 2, 0.1], "direction": [0.1, -1, 0], "cutoff": 35, "exponent": )" +
                    std::to_string(exponent) + R"(, "intensity": [10, 20, 30]})"};
    const Scene scene = scene_from_json(plane_scene, lo);
    ASSERT_EQ(std::get<SpotLight>(scene.lights[0]).exponent, float(exponent));
    const Film film = render_scene(scene);
    const dvec3 L(0.2, 2, 0.1), axis = glm::normalize(dvec3(0.1, -1, 0)), I(10, 20, 30), rd(0.7, 0.6, 0.5);
    const double cos_cut = std::cos(35 * M_PI / 180);
    int inside = 0, outside = 0;
    for_each_plane_hit(scene, film, [&](int x, int y, const dvec3& p) {
        const dvec3 v = L - p;
        const double d = glm::length(v), cos_theta = v.y / d;
        const double cos_alpha = glm::dot(-v / d, axis);
        const double alpha = std::acos(std::min(1.0, cos_alpha)) * 180 / M_PI;
        if (std::abs(alpha - 35) < 0.2) return;
        const Color got = film.color[film.index(x, y)];
        if (cos_alpha < cos_cut) {
            ++outside;
            EXPECT_EQ(got, Color(0.f)) << x << "," << y;
        } else {
            ++inside;
            expect_pixel(got, rd * I * std::pow(cos_alpha, exponent) * cos_theta / (d * d), 1e-5, 0, x, y);
        }
    });
    EXPECT_GT(inside, 200);
    EXPECT_GT(outside, 200);
}

}  // namespace

TEST(RenderAnalytic, SpotLightAbovePlane) { check_spot_above_plane(4); }

TEST(RenderAnalytic, SpotLightWithFractionalExponents) {
    // cos^0.5 and cos^2.5: std::pow, not a product of cosines.
    for (double n : {0.5, 2.5}) {
        SCOPED_TRACE(n);
        check_spot_above_plane(n);
    }
}

namespace {

const char* shadow_scene = R"({
  "camera": {"eye": [0, 6, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 50},
  "image": {"width": 64, "height": 48},
  "materials": {"floor": {"diffuse": 0.8, "ambient": 0.5}, "block": {"diffuse": 0.2}},
  "objects": [
    {"shape": "quad", "corner": [-10, 0, 10], "edge1": [20, 0, 0], "edge2": [0, 0, -20], "material": "floor"},
    {"shape": "box", "min": [-0.3, 1, -0.3], "max": [0.3, 1.4, 0.3], "material": "block"}
  ],
  "lights": [
    {"type": "ambient", "intensity": [0.1, 0.2, 0.3]},
    {"type": "point", "position": [0, 3, 0], "intensity": 10}
  ]
})";

struct ShadowCounts {
    int shadowed = 0, lit = 0;
};

ShadowCounts check_shadow_image(bool shadows) {
    LoadOptions lo;
    if (!shadows) lo.overrides = {"lights.1.shadows=false"};
    const Scene scene = scene_from_json(shadow_scene, lo);
    const Film film = render_scene(scene);
    const dvec3 L(0, 3, 0), lo_box(-0.3, 1, -0.3), hi_box(0.3, 1.4, 0.3), grow(1e-3);
    const Color ambient_only = Color(0.5f) * Color(0.1f, 0.2f, 0.3f);  // ra·Ia, as the renderer forms it
    ShadowCounts n;
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            const GlRay ray = gl_ray(world_camera(scene), film.width, film.height, x + 0.5, y + 0.5);
            const double t = -ray.origin.y / ray.dir.y;
            // Pixels that see the box (or nearly) are not about the floor.
            if (segment_hits_box(ray.origin, ray.dir, 0, t, lo_box - grow, hi_box + grow)) continue;
            const dvec3 p = ray.origin + t * ray.dir;
            const dvec3 v = L - p;
            const bool in_big = segment_hits_box(p, v, 0, 1, lo_box - grow, hi_box + grow);
            const bool in_small = segment_hits_box(p, v, 0, 1, lo_box + grow, hi_box - grow);
            if (in_big != in_small) continue;  // at the shadow's edge
            const Color got = film.color[film.index(x, y)];
            const double d = glm::length(v), cos_theta = v.y / d;
            const dvec3 lit = dvec3(ambient_only.r, ambient_only.g, ambient_only.b) + dvec3(0.8 * 10 * cos_theta / (d * d));
            if (in_small && shadows) {
                ++n.shadowed;
                EXPECT_EQ(got, ambient_only) << "shadowed pixel " << x << "," << y;
            } else {
                ++n.lit;
                expect_pixel(got, lit, 1e-5, 0, x, y);
            }
            if (in_small && !shadows) ++n.shadowed;
        }
    return n;
}

}  // namespace

TEST(RenderAnalytic, ShadowOfABoxIsExactlyAmbient) {
    const ShadowCounts n = check_shadow_image(true);
    EXPECT_GT(n.shadowed, 30);
    EXPECT_GT(n.lit, 1000);
}

TEST(RenderAnalytic, ShadowsOffLightsTheSamePixels) {
    const ShadowCounts n = check_shadow_image(false);
    EXPECT_GT(n.shadowed, 30);  // pixels in the geometric shadow, checked as lit
}

namespace {

const char* busy_scene = R"({
  "camera": {"eye": [0.5, 2.5, 6], "target": [0, 0.6, 0], "fovy": 45},
  "image": {"width": 64, "height": 48, "spp": 4, "jitter": true},
  "materials": {
    "shiny": {"diffuse": [0.6, 0.3, 0.2], "specular": 0.6, "shininess": 40},
    "blinn": {"diffuse": [0.2, 0.5, 0.7], "specular": [0.5, 0.4, 0.3], "shininess": 80, "highlight": "blinn"},
    "floor": {"diffuse": 0.7}
  },
  "objects": [
    {"shape": "sphere", "center": [-0.8, 0.7, 0], "radius": 0.7, "exact": true, "material": "shiny"},
    {"shape": "sphere", "center": [0.9, 0.6, 0.2], "radius": 0.6, "segments": [24, 12], "material": "blinn"},
    {"shape": "box", "min": [-0.3, 0, 0.8], "max": [0.3, 0.5, 1.4], "material": "shiny"},
    {"shape": "quad", "corner": [-5, 0, 5], "edge1": [10, 0, 0], "edge2": [0, 0, -10], "material": "floor"}
  ],
  "lights": [
    {"type": "ambient", "intensity": 0.05},
    {"type": "point", "position": [2, 4, 3], "intensity": 20},
    {"type": "spot", "position": [-1, 3, 1], "direction": [0.3, -1, -0.3], "cutoff": 30, "exponent": 8, "intensity": 15},
    {"type": "directional", "direction": [-1, -2, -0.5], "intensity": 0.4}
  ]
})";

// Counts the threads that enter an arena.
class ThreadCounter : public tbb::task_scheduler_observer {
public:
    explicit ThreadCounter(tbb::task_arena& arena) : tbb::task_scheduler_observer(arena) { observe(true); }
    ~ThreadCounter() override { observe(false); }
    void on_scheduler_entry(bool) override {
        const std::lock_guard<std::mutex> lock(mutex_);
        ids_.insert(std::this_thread::get_id());
    }
    int count() {
        const std::lock_guard<std::mutex> lock(mutex_);
        return int(ids_.size());
    }

private:
    std::mutex mutex_;
    std::set<std::thread::id> ids_;
};

// Renders in an arena of `threads` slots; global_control lets TBB run more
// threads than the machine has cores. On a busy machine workers wake late and
// a short render can be over before they join, so the arena's threads first
// meet at a barrier (given up after 5 s, a hang guard), which leaves them in
// the arena, looking for work, when the render starts. `used` receives how
// many threads entered the arena.
Film render_with_threads(const Scene& scene, int threads, int* used = nullptr) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    tbb::task_arena arena(threads);
    arena.initialize();
    ThreadCounter counter(arena);
    Film film;
    arena.execute([&] {
        std::atomic<int> arrived{0};
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        tbb::parallel_for(0, threads, [&](int) {
            ++arrived;
            while (arrived < threads && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
        }, tbb::simple_partitioner());
        film = render_scene(scene);
    });
    if (used) *used = counter.count();
    return film;
}

}  // namespace

TEST(RenderAnalytic, BitIdenticalForOneAndTwoThreads) {
    const Scene scene = scene_from_json(busy_scene);
    const Film one = render_with_threads(scene, 1);
    const Film two = render_with_threads(scene, 2);
    const Film two_again = render_with_threads(scene, 2);
    ASSERT_EQ(one.color.size(), two.color.size());
    EXPECT_EQ(0, std::memcmp(one.color.data(), two.color.data(), one.color.size() * sizeof(Color)));
    EXPECT_EQ(0, std::memcmp(two.color.data(), two_again.color.data(), two.color.size() * sizeof(Color)));
    // The image is not trivial: lit, shadowed and highlighted pixels differ,
    // and jitter moves the samples (so the comparison covers jittered sampling).
    float lo = 1e30f, hi = 0;
    for (const Color& c : one.color) {
        EXPECT_TRUE(is_finite(c));
        lo = std::min(lo, min_channel(c));
        hi = std::max(hi, max_channel(c));
    }
    EXPECT_LT(lo, 0.05f);
    EXPECT_GT(hi, 0.8f);
    LoadOptions lo_opts;
    lo_opts.overrides = {"image.jitter=false"};
    const Film fixed = render_with_threads(scene_from_json(busy_scene, lo_opts), 2);
    EXPECT_NE(0, std::memcmp(one.color.data(), fixed.color.data(), one.color.size() * sizeof(Color)));
}

TEST(RenderAnalytic, VertexLightingBitIdenticalForOneAndTwoThreads) {
    for (const char* shading : {"shading=gouraud", "shading=flat"}) {
        LoadOptions lo;
        lo.overrides = {shading, "objects.1.segments=[48,24]"};
        const Scene scene = scene_from_json(busy_scene, lo);
        const Film one = render_with_threads(scene, 1);
        const Film two = render_with_threads(scene, 2);
        ASSERT_EQ(one.color.size(), two.color.size());
        EXPECT_EQ(0, std::memcmp(one.color.data(), two.color.data(), one.color.size() * sizeof(Color))) << shading;
    }
}

// ---- the n·l clamp with shadows off -----------------------------------------------

namespace {

// A floor up to a wall at z = −2 that faces the camera, and a point light
// 0.2 behind the wall, low: the floor sees it above, the wall has it behind
// (n·l < 0), and above the light's height the wall's lobes still point to
// the viewer (r·e > 0, n·h > 0). With shadows off nothing but the clamp and
// the n·l > 0 rule keeps the wall at ra·Ia.
const char* horizon_scene = R"({
  "camera": {"eye": [0.2, 4, 5], "target": [0, 1, -1], "up": [0, 1, 0], "fovy": 50},
  "image": {"width": 64, "height": 48},
  "materials": {"floor": {"diffuse": [0.7, 0.6, 0.5], "ambient": 0.5},
                "wall": {"diffuse": [0.3, 0.5, 0.7], "ambient": [0.4, 0.3, 0.2], "specular": 0.8, "shininess": 2}},
  "objects": [
    {"shape": "quad", "corner": [-20, 0, 10], "edge1": [40, 0, 0], "edge2": [0, 0, -12], "material": "floor"},
    {"shape": "quad", "corner": [-20, 0, -2], "edge1": [40, 0, 0], "edge2": [0, 30, 0], "material": "wall"}
  ],
  "lights": [
    {"type": "ambient", "intensity": [0.1, 0.2, 0.3]},
    {"type": "point", "position": [0.3, 0.5, -2.2], "intensity": [10, 20, 30], "shadows": false}
  ]
})";

}  // namespace

TEST(RenderAnalytic, LightBehindAWallWithShadowsOffIsClampedToAmbient) {
    for (const char* highlight : {"phong", "blinn"}) {
        SCOPED_TRACE(highlight);
        LoadOptions lo;
        lo.overrides = {std::string("materials.wall.highlight=") + highlight};
        const Scene scene = scene_from_json(horizon_scene, lo);
        const Film film = render_scene(scene);
        const dvec3 L(0.3, 0.5, -2.2), I(10, 20, 30), rd(0.7, 0.6, 0.5), Ia(0.1, 0.2, 0.3);
        const Color wall_ambient = Color(0.4f, 0.3f, 0.2f) * Color(0.1f, 0.2f, 0.3f);  // ra·Ia as the renderer forms it
        int wall = 0, wall_with_lobe = 0, floor = 0;
        for (int y = 0; y < film.height; ++y)
            for (int x = 0; x < film.width; ++x) {
                const GlRay ray = gl_ray(world_camera(scene), film.width, film.height, x + 0.5, y + 0.5);
                const Color got = film.color[film.index(x, y)];
                const double t_wall = (-2 - ray.origin.z) / ray.dir.z;
                const dvec3 pw = ray.origin + t_wall * ray.dir;
                ASSERT_GT(t_wall, 0);
                ASSERT_LT(std::abs(pw.x), 20);
                ASSERT_LT(pw.y, 30) << "the wall must fill the image above the floor";
                if (pw.y > 1e-3) {
                    ++wall;
                    EXPECT_EQ(got, wall_ambient) << "wall pixel " << x << "," << y;
                    // Would the highlight show without the n·l > 0 rule?
                    const dvec3 n(0, 0, 1), l = glm::normalize(L - pw), e = -ray.dir;
                    const double lobe = std::string(highlight) == "blinn" ? glm::dot(n, glm::normalize(l + e))
                                                                          : glm::dot(2 * glm::dot(n, l) * n - l, e);
                    if (lobe > 0.05) ++wall_with_lobe;
                } else if (pw.y < -1e-3) {
                    ++floor;
                    const dvec3 p = ray.origin - ray.origin.y / ray.dir.y * ray.dir;
                    const dvec3 v = L - p;
                    const double d = glm::length(v);
                    expect_pixel(got, 0.5 * Ia + rd * I * (v.y / d) / (d * d), 1e-5, 0, x, y);
                }
            }
        EXPECT_GT(wall, 600);
        EXPECT_GT(wall_with_lobe, 100);
        EXPECT_GT(floor, 600);
    }
}

// ---- highlights on an exact sphere -------------------------------------------------

namespace {

// The sphere scene with a highlight; every pixel against
// (rd·max(0, n·l) + rs·spec)·I with n the exact sphere's normal at the
// pixel's hit, e = −d (orthographic: the same for every pixel) and
// spec = max(0, r·e)^p or max(0, n·h)^q.
// Rounding: the float normal and l are within a few ulps (~2e-7 with the
// sphere's reprojection) of the exact ones, so each cosine c is within
// δ = 1e-6 of its double value; the power turns that into at most
// p·c^(p−1)·δ, and the products and sums add ~1e-6 relative. Bound per
// channel: 1e-5·value + (rd + rs·p·c^(p−1))·I·δ.
// Returns the number of pixels where the highlight exceeds half its peak.
int check_sphere_highlight(const char* highlight, double shininess, double& worst) {
    LoadOptions lo;
    lo.overrides = {R"(materials.m={"diffuse": [0.5, 0.3, 0.2], "specular": [0.4, 0.5, 0.6], "shininess": )" +
                        std::to_string(shininess) + R"(, "highlight": ")" + highlight + "\"}"};
    const Scene scene = scene_from_json(sphere_scene, lo);
    const Film film = render_scene(scene);
    const dvec3 c(0.2, -0.1, 0.3);
    const double radius = 0.9, delta = 1e-6;
    const dvec3 l = -glm::normalize(dvec3(-1, -0.5, -2));
    const dvec3 rd(0.5, 0.3, 0.2), rs(0.4, 0.5, 0.6), I(1, 2, 3);
    const bool blinn = std::string(highlight) == "blinn";
    int bright = 0;
    worst = 0;
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            const GlRay ray = gl_ray(world_camera(scene), film.width, film.height, x + 0.5, y + 0.5);
            double margin = 0;
            const auto t = hit_sphere(ray, c, radius, margin);
            if (margin < 1e-4) continue;
            const Color got = film.color[film.index(x, y)];
            if (!t) {
                EXPECT_EQ(got, Color(0.f)) << "background pixel " << x << "," << y;
                continue;
            }
            const dvec3 n = (ray.origin + *t * ray.dir - c) / radius, e = -ray.dir;
            const double ndotl = glm::dot(n, l);
            if (std::abs(ndotl) < delta) continue;  // the terminator: either side is right
            const double cs = blinn ? glm::dot(n, glm::normalize(l + e)) : glm::dot(2 * ndotl * n - l, e);
            const double spec = ndotl > 0 && cs > 0 ? std::pow(cs, shininess) : 0.0;
            const double slope = cs > 0 ? shininess * std::pow(cs, shininess - 1) : 0.0;
            const dvec3 want = (rd * std::max(0.0, ndotl) + rs * spec) * I;
            if (spec > 0.5) ++bright;
            for (int k = 0; k < 3; ++k) {
                const double tol = 1e-5 * want[k] + (rd[k] + rs[k] * slope) * I[k] * delta;
                EXPECT_NEAR(channel(got, k), want[k], tol) << "pixel " << x << "," << y << " channel " << k;
                worst = std::max(worst, std::abs(channel(got, k) - want[k]) / tol);
            }
        }
    return bright;
}

}  // namespace

TEST(RenderAnalytic, PhongHighlightOnExactSphere) {
    double worst = 0;
    EXPECT_GT(check_sphere_highlight("phong", 20, worst), 10);
    std::printf("Phong highlight: largest error %.3g of the bound\n", worst);
}

TEST(RenderAnalytic, BlinnHighlightOnExactSphere) {
    // With an orthographic camera and a directional light the half vector is
    // the same at every pixel: the renderer computes it once per frame.
    double worst = 0;
    EXPECT_GT(check_sphere_highlight("blinn", 60, worst), 10);
    std::printf("Blinn highlight: largest error %.3g of the bound\n", worst);
}

// ---- a light at the shaded point, a light on a surface ------------------------------

TEST(RenderAnalytic, LightAtTheShadedPointGivesAmbientOnly) {
    // The renderer's own hit point of one pixel (its position AOV) becomes the
    // position of a point light with inverse-square falloff, one with
    // 1/(kc + kl·d + kq·d²) at kc = 0 and a spot: at that pixel each light is at
    // distance 0 and has no direction, so the pixel is exactly ra·Ia. With
    // shadows on and off: with them, a light behind the surface is also
    // dropped by the shadow test, which would hide a NaN direction.
    const char* text = R"({
      "camera": {"eye": [0.3, 4, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 40},
      "image": {"width": 32, "height": 24},
      "output": {"aovs": ["position"]},
      "materials": {"floor": {"diffuse": [0.7, 0.6, 0.5], "ambient": 0.5, "specular": 0.3, "shininess": 4}},
      "objects": [{"shape": "quad", "corner": [-10, 0, 10], "edge1": [20, 0, 0], "edge2": [0, 0, -20], "material": "floor"}],
      "lights": [
        {"type": "ambient", "intensity": [0.1, 0.2, 0.3]},
        {"type": "point", "position": [0, 0, 0], "intensity": [10, 20, 30]},
        {"type": "point", "position": [0, 0, 0], "intensity": [1, 2, 3], "falloff": [0, 0.5, 1]},
        {"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0], "cutoff": 90, "intensity": [3, 2, 1]}
      ]
    })";
    for (bool shadows : {true, false}) {
        SCOPED_TRACE(shadows);
        LoadOptions lo;
        for (int j = 1; j <= 3; ++j)
            lo.overrides.push_back("lights." + std::to_string(j) + ".shadows=" + (shadows ? "true" : "false"));
        Scene scene = scene_from_json(text, lo);
        const int px = 13, py = 9;
        const vec3 q = render_scene(scene).position[std::size_t(py) * 32 + px];
        // On the quad (its vertices have y = 0), to a rounding of the eye's
        // height: scenes are centred on the eye, and this floor is wide
        // for it, so q is the ray's point on its plane (core/hit_point.h).
        ASSERT_NEAR(q.y, 0.f, 4 * 0x1p-23f);
        auto place_lights = [&](const vec3& at) {
            for (int j = 1; j <= 3; ++j)
                std::visit([&](auto& l) {
                    if constexpr (requires { l.position; }) l.position = at;
                }, scene.lights[j]);
        };
        place_lights(to_scene(scene, q));  // the AOV is in world coordinates, the lights in the scene's
        // Without the highlight, which a light a rounding above the tangent plane would switch on.
        Scene diffuse = scene;
        diffuse.materials[0].specular = Color(0.f);
        const Film film = render_scene(diffuse);
        ASSERT_EQ(film.position[film.index(px, py)], q);  // the same hit
        const Color ambient_only = Color(0.5f) * Color(0.1f, 0.2f, 0.3f);
        EXPECT_EQ(film.color[film.index(px, py)], ambient_only);
        // Every other pixel is on the plane through the lights. The scene's
        // coordinates are relative to the eye, where the plane is at y = −4 and
        // a hit's y is off by up to γ₇·4 < 2e-6 = δ (from its barycentrics), so
        // n·l ≤ δ/d instead of exactly 0: at most rd·Σ I·f(d)·δ/d over ra·Ia.
        const double delta = 2e-6;
        const dvec3 rd0(0.7, 0.6, 0.5), I1(10, 20, 30), I2(1, 2, 3), I3(3, 2, 1);  // as in the file
        for (int y = 0; y < film.height; ++y)
            for (int x = 0; x < film.width; ++x) {
                if (x == px && y == py) continue;
                const double d = glm::distance(dvec3(film.position[film.index(x, y)]), dvec3(q));
                const dvec3 excess = rd0 * (I1 / (d * d) + I2 / (0.5 * d + d * d) + I3 / (d * d)) * (delta / d);
                for (int k = 0; k < 3; ++k) {
                    const double got = channel(film.color[film.index(x, y)], k), amb = channel(ambient_only, k);
                    EXPECT_GE(got, amb) << x << "," << y;
                    EXPECT_LE(got, amb + excess[k] + 1e-7) << x << "," << y;  // 1e-7: the float sum
                }
            }

        // The same lights 0.5 above the point light it: n·l = 1, r = n, and
        // I·(1/d² + 1/(0.5·d + d²)) + the spot's I/d² on the axis.
        const double h = 0.5;
        place_lights(to_scene(scene, q + vec3(0, float(h), 0)));
        const Film lit = render_scene(scene);
        const dvec3 e = glm::normalize(dvec3(world_camera(scene).eye) - dvec3(q));
        const dvec3& rd = rd0;
        const dvec3 want = 0.5 * dvec3(0.1, 0.2, 0.3) +
                           (rd + dvec3(0.3 * std::pow(e.y, 4))) * (I1 / (h * h) + I2 / (0.5 * h + h * h) + I3 / (h * h));
        expect_pixel(lit.color[lit.index(px, py)], want, 1e-5, 0, px, py);
    }
}

TEST(RenderAnalytic, PointLightOnAWallDoesNotShadowThroughIt) {
    // A point light exactly on a wall (the plane x = 0) above a floor, shadows
    // on. Every shadow ray from the floor ends at the light, where it meets the
    // wall; the wall must not count as an occluder there, so the whole floor,
    // on both sides of the wall, is lit: rd·I·cosθ/d² + ra·Ia. The eye is in
    // the wall's plane, so the wall is seen edge-on and hides nothing.
    const char* text = R"({
      "camera": {"eye": [0, 6, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 50},
      "image": {"width": 64, "height": 48},
      "materials": {"m": {"diffuse": [0.7, 0.6, 0.5], "ambient": 0.5}},
      "objects": [
        {"shape": "quad", "corner": [-10, 0, 10], "edge1": [20, 0, 0], "edge2": [0, 0, -20], "material": "m"},
        {"shape": "quad", "corner": [0, 0, 5], "edge1": [0, 0, -10], "edge2": [0, 3, 0], "material": "m"}
      ],
      "lights": [
        {"type": "ambient", "intensity": [0.1, 0.2, 0.3]},
        {"type": "point", "position": [0, 2, 0.25], "intensity": [10, 20, 30]}
      ]
    })";
    const Scene scene = scene_from_json(text);
    RenderStats stats;
    const Film film = render_scene(scene, &stats);
    EXPECT_EQ(stats.shadow_rays, std::uint64_t(film.width) * film.height);  // one per pixel: shadows are on
    const dvec3 L(0, 2, 0.25), I(10, 20, 30), rd(0.7, 0.6, 0.5), Ia(0.1, 0.2, 0.3);
    int left = 0, right = 0;
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            const GlRay ray = gl_ray(world_camera(scene), film.width, film.height, x + 0.5, y + 0.5);
            const dvec3 p = ray.origin - ray.origin.y / ray.dir.y * ray.dir;
            ASSERT_LT(std::max(std::abs(p.x), std::abs(p.z)), 10) << "the floor must fill the image";
            const dvec3 v = L - p;
            const double d = glm::length(v);
            ++(p.x < 0 ? left : right);
            expect_pixel(film.color[film.index(x, y)], 0.5 * Ia + rd * I * (v.y / d) / (d * d), 1e-5, 0, x, y);
        }
    EXPECT_GT(left, 1000);
    EXPECT_GT(right, 1000);
}

// ---- the depth AOV -------------------------------------------------------------------

TEST(RenderAnalytic, PerspectiveDepthIsDistanceAlongTheViewAxis) {
    // A tilted plane seen by a perspective camera: depth is (p − eye)·f, the
    // eye-space distance along the view axis f, not the ray length |p − eye|
    // (which is larger by 1/cos of the ray's angle to f, up to 8% here).
    // The float hit distance is within a few ulps, hence 1e-5 relative.
    const char* text = R"({
      "camera": {"eye": [0.5, 3, 4], "target": [0, 0.2, -0.5], "up": [0, 1, 0], "fovy": 45},
      "image": {"width": 64, "height": 48},
      "output": {"aovs": ["depth"]},
      "objects": [{"shape": "quad", "corner": [-10, -1, 10], "edge1": [20, 4, 0], "edge2": [0, 2, -20]}],
      "lights": [{"type": "ambient", "intensity": 1}]
    })";
    const Scene scene = scene_from_json(text);
    const Film film = render_scene(scene);
    ASSERT_EQ(film.depth.size(), film.color.size());
    const dvec3 corner(-10, -1, 10), n = glm::normalize(glm::cross(dvec3(20, 4, 0), dvec3(0, 2, -20)));
    const dvec3 eye(world_camera(scene).eye), f = glm::normalize(dvec3(world_camera(scene).target) - eye);
    double largest_ratio = 1;
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            const GlRay ray = gl_ray(world_camera(scene), film.width, film.height, x + 0.5, y + 0.5);
            const double t = glm::dot(n, corner - ray.origin) / glm::dot(n, ray.dir);
            ASSERT_GT(t, 0) << "the plane must fill the image";
            const dvec3 p = ray.origin + t * ray.dir;
            ASSERT_LT(std::max(std::abs(p.x), std::abs(p.z - 0.5)), 9.5) << "the plane must fill the image";
            const double want = glm::dot(p - eye, f);
            EXPECT_NEAR(film.depth[film.index(x, y)], want, 1e-5 * want) << x << "," << y;
            largest_ratio = std::max(largest_ratio, t / want);
        }
    EXPECT_GT(largest_ratio, 1.05);  // the ray length would fail the check
}

TEST(RenderAnalytic, BitIdenticalForOneTwoThreeAndSevenThreads) {
    // Tiles are claimed in whatever order the threads get to them; each
    // pixel's value must depend on the pixel alone. 7 threads oversubscribe
    // the machine, so tiles also migrate between threads mid-render.
    const std::vector<std::pair<const char*, std::vector<std::string>>> cases = {
        {"phong", {}},
        {"gouraud", {"shading=gouraud", "objects.1.segments=[48,24]"}},
        {"area light", {R"(lights.3={"type": "quad", "corner": [-0.6, 3, -0.4], "edge1": [1.2, 0, 0], "edge2": [0, 0, 0.8], "intensity": 12, "samples": 4})"}},
    };
    for (const auto& [name, overrides] : cases) {
        SCOPED_TRACE(name);
        LoadOptions lo;
        lo.overrides = overrides;
        // 48 tiles, so that every thread finds work.
        lo.overrides.insert(lo.overrides.end(), {"image.width=128", "image.height=96"});
        const Scene scene = scene_from_json(busy_scene, lo);
        int used = 0;
        const Film one = render_with_threads(scene, 1, &used);
        EXPECT_EQ(used, 1);
        float hi = 0;
        for (const Color& c : one.color) hi = std::max(hi, max_channel(c));
        EXPECT_GT(hi, 0.5f);  // a lit image, not a blank one
        for (int threads : {2, 3, 7}) {
            const Film many = render_with_threads(scene, threads, &used);
            EXPECT_EQ(used, threads);
            ASSERT_EQ(one.color.size(), many.color.size());
            EXPECT_EQ(0, std::memcmp(one.color.data(), many.color.data(), one.color.size() * sizeof(Color)))
                << threads << " threads";
        }
    }
}
