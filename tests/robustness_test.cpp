// Numerical hard cases and inputs that must not break the renderer: shadow
// rays at any scale and distance from the origin, coplanar and touching
// geometry, the shadow terminator, degenerate lights, bad normals and bad
// mesh files, watertightness, edge-case scenes and resource limits.
//
// Every test states the correct result; where glanz's policy decides it (the
// docs/conventions.md and docs/robustness.md), the comment says which policy.
#include "ci_skip.h"
#include "test_util.h"

#include "core/fp_mode.h"
#include "core/sequence.h"
#include "core/ray_offset.h"
#include "lighting/direct_lighting.h"
#include "lighting/light_sample.h"
#include "lighting/lighting_model.h"
#include "scene/mesh_import.h"
#include "scene/normals.h"
#include "scene/shapes.h"
#include "shading/surface.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <set>

extern char** environ;

namespace glanz::test {
namespace {

constexpr int W = packet_width;
const float inf = std::numeric_limits<float>::infinity();
const float qnan = std::numeric_limits<float>::quiet_NaN();

// A shadowing point light of intensity 9 at `p`.
PointLight point_light(const vec3& p) {
    PointLight l;
    l.position = p;
    l.intensity = Color(9.f);
    return l;
}

// Spacing of floats at magnitude x (the ulp of the float nearest x).
double float_spacing(double x) {
    const float f = float(std::abs(x));
    return double(std::nextafter(f, inf)) - double(f);
}

Json vec_json(const dvec3& v) { return Json::array({v.x, v.y, v.z}); }

bool finite_nonnegative(const Color& c) { return is_finite(c) && min_channel(c) >= 0.f; }

// Counts the values of `film` that are NaN or Inf in any layer, or negative
// in a colour layer (the image, its display, the light shares, the albedo,
// the error): every layer is floats (render/film.h).
int bad_pixels(const Film& film) {
    int n = 0;
    for_each_layer(film, [&](const std::string& aov, const std::string&, auto, const auto& layer) {
        const bool colour = aov.empty() || aov == "albedo" || aov == "error" || aov.rfind("light", 0) == 0;
        for (const auto& pixel : layer) {
            const float* v = reinterpret_cast<const float*>(&pixel);
            for (std::size_t c = 0; c < sizeof(pixel) / sizeof(float); ++c)
                n += !std::isfinite(v[c]) || (colour && v[c] < 0.f);
        }
    });
    return n;
}

void set_shadows(Scene& s, bool on) {
    for (Light& l : s.lights)
        std::visit([&](auto& x) {
            if constexpr (requires { x.shadows; }) x.shadows = on;
        }, l);
}

// Renders `s` twice, with and without shadow rays, with per-light AOVs.
struct ShadowPair {
    Film lit, unshadowed;
};

ShadowPair render_with_and_without_shadows(Scene s) {
    s.output.aovs = {Aov::lights, Aov::object};
    ShadowPair r;
    set_shadows(s, true);
    r.lit = render_scene(s);
    set_shadows(s, false);
    r.unshadowed = render_scene(s);
    return r;
}

// Per light: pixels on a surface where the light's share with shadows is
// below its share without them (for a scene that cannot shadow itself, each
// one is a falsely occluded shadow ray).
int occluded_pixels(const ShadowPair& p, std::size_t light) {
    int n = 0;
    for (std::size_t k = 0; k < p.lit.color.size(); ++k)
        if (p.lit.object[k] >= 0 && max_channel(p.lit.lights[light][k]) < max_channel(p.unshadowed.lights[light][k])) ++n;
    return n;
}

// The shade point of the first hit along o + t·d in `scene` (whose BVH is
// `accel`), exactly as the render loop makes it; false on a miss.
bool first_hit(const Scene& scene, const Accel& accel, const vec3& o, const vec3& d, ShadePoint& sp) {
    RayHitPacket rh;
    alignas(64) int valid[W] = {-1, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < W; ++i) rh.ray.set(i, o, d, 0.f, i == 0 ? inf : 0.f);
    accel.intersect(valid, rh, false);
    if (rh.hit.geomID[0] == invalid_id) return false;
    const GeometryRef& g = accel.geometry(rh.hit.geomID[0]);
    if (g.kind == GeometryRef::Kind::spheres) {
        const Sphere& s = scene.spheres[rh.hit.primID[0]];
        sp = shade_point_on_sphere(s, o, d, rh.ray.tfar[0], scene.materials[s.material]);
        return true;
    }
    const Mesh& m = scene.meshes[g.index];
    bool back = false;
    sp = shade_point_on_mesh(m, m.triangles[rh.hit.primID[0]], rh.hit.u[0], rh.hit.v[0], o, d,
                             scene.materials[m.material], true, back);
    return true;
}

// The lighting model at many points, in packets, with the scene's lights and
// its BVH for the shadow rays; flush-to-zero as in the render threads.
std::vector<Color> light_points(const Scene& scene, const Accel& accel, const std::vector<ShadePoint>& pts, bool shadows) {
    const RenderFpMode fp;
    LightingContext ctx;
    ctx.lights = scene.lights;
    ctx.accel = &accel;
    for (const Light& l : scene.lights)
        if (const auto* a = std::get_if<AmbientLight>(&l)) ctx.ambient += a->intensity;
    std::vector<Color> out(pts.size());
    LightingCounts counts;
    for (std::size_t b = 0; b < pts.size(); b += W) {
        ShadePoint p[W]{};
        bool active[W] = {};
        Color col[W];
        for (int i = 0; i < W && b + i < pts.size(); ++i) {
            p[i] = pts[b + i];
            active[i] = true;
        }
        eval_lighting_rgb(ctx, p, active, shadows, col, nullptr, counts);
        for (int i = 0; i < W && b + i < pts.size(); ++i) out[b + i] = col[i];
    }
    return out;
}

Scene scene_with(std::vector<Mesh> meshes, std::vector<Light> lights) {
    Scene s;
    s.materials.push_back(Material{});
    s.materials[0].ambient = Color(0.f);
    for (Mesh& m : meshes) {
        m.object = s.object_count++;
        s.meshes.push_back(std::move(m));
    }
    s.lights = std::move(lights);
    return s;
}

// ---- 1. a lit plane at any offset and scale ------------------------------------

// The plane, camera and lights of the offset/scale tests: a plane of half
// size 10·s around c = (o, o, o), optionally tilted, seen from above, a
// point light above it and a grazing directional light (80° from the normal).
Scene lit_plane(double o, double s, bool tilted) {
    const dvec3 c(o);
    Json j = {
        {"camera", {{"eye", vec_json(c + s * dvec3(0.3, 3, 2))}, {"target", vec_json(c)}, {"fovy", 30}}},
        {"image", {{"width", 48}, {"height", 48}}},
        {"materials", {{"m", {{"diffuse", 0.7}, {"ambient", 0}, {"specular", 0.3}, {"shininess", 20}}}}},
        {"objects", Json::array({{{"shape", "quad"},
                                  {"corner", Json::array({-10, 0, 10})},
                                  {"edge1", Json::array({20, 0, 0})},
                                  {"edge2", Json::array({0, 0, -20})},
                                  {"scale", s},
                                  {"rotate", tilted ? Json::array({20, 0, 15}) : Json::array({0, 0, 0})},
                                  {"translate", vec_json(c)},
                                  {"material", "m"}}})},
        {"lights", Json::array({{{"type", "point"}, {"position", vec_json(c + s * dvec3(0.5, 2, 0.5))},
                                 {"falloff", "none"}, {"intensity", 1}}})},
    };
    Scene scene = load_scene_json(j, "plane.json", fs::temp_directory_path());
    // The grazing light, 80° from the plane's own (rounded) normal.
    const Mesh& m = scene.meshes.at(0);
    const vec3 n = glm::normalize(face_normal_raw(m, m.triangles[0]));
    const vec3 t = glm::normalize(glm::cross(n, vec3(0, 0, 1)));
    DirectionalLight dl;
    dl.direction = -glm::normalize(std::cos(radians(80.f)) * n + std::sin(radians(80.f)) * t);
    scene.lights.push_back(dl);
    return scene;
}

TEST(PlaneShadowRays, NeverFalselyOccludedAtAnyOffsetAndScale) {
    int cases = 0;
    for (double o : {0.0, 1e3, 1e5, 1e7})
        for (double s : {1e-5, 1.0, 1e4})
            for (bool tilted : {false, true}) {
                // A plane narrower than 16 float steps at its offset is not
                // representable as a plane at all.
                if (s < 16 * float_spacing(o + 10 * s)) continue;
                ++cases;
                const ShadowPair p = render_with_and_without_shadows(lit_plane(o, s, tilted));
                int on_plane = 0;
                for (float obj : p.lit.object) on_plane += obj >= 0 ? 1 : 0;
                EXPECT_EQ(on_plane, 48 * 48) << "o=" << o << " s=" << s;
                // Both lights reach every pixel when unshadowed, so every pixel is a test.
                int reached = 0;
                for (std::size_t k = 0; k < p.unshadowed.color.size(); ++k)
                    reached += max_channel(p.unshadowed.lights[0][k]) > 0 && max_channel(p.unshadowed.lights[1][k]) > 0;
                EXPECT_EQ(reached, 48 * 48) << "o=" << o << " s=" << s;
                EXPECT_EQ(occluded_pixels(p, 0), 0) << "point light, o=" << o << " s=" << s << " tilted=" << tilted;
                EXPECT_EQ(occluded_pixels(p, 1), 0) << "grazing light, o=" << o << " s=" << s << " tilted=" << tilted;
                int differ = 0;
                for (std::size_t k = 0; k < p.lit.color.size(); ++k) differ += p.lit.color[k] == p.unshadowed.color[k] ? 0 : 1;
                EXPECT_EQ(differ, 0) << "o=" << o << " s=" << s << " tilted=" << tilted;
                EXPECT_EQ(bad_pixels(p.lit), 0);
            }
    EXPECT_EQ(cases, 16);  // (1e3, 1e-5), (1e5, 1e-5), (1e7, 1e-5), (1e7, 1) are not representable
}

// A plane with a box on it, lit by a point light: every input coordinate is a
// multiple of 2⁻⁷, the float spacing at 1e5 (2¹⁶ ≤ 1e5 < 2¹⁷), so the scene
// translated by 1e5 in every axis is represented exactly and only the
// renderer's own arithmetic at large magnitude can change the image.
Scene box_on_plane(double o) {
    const dvec3 c(o);
    Json j = {
        {"camera", {{"eye", vec_json(c + dvec3(0.5, 3, 4))}, {"target", vec_json(c + dvec3(0, 0.5, 0))}, {"fovy", 40}}},
        {"image", {{"width", 64}, {"height", 48}}},
        {"output", {{"aovs", {"position", "normal", "lights", "object"}}}},
        {"materials", {{"m", {{"diffuse", 0.8}, {"ambient", 0}}}}},
        {"objects", Json::array({{{"shape", "quad"}, {"corner", vec_json(c + dvec3(-5, 0, 5))},
                                  {"edge1", Json::array({10, 0, 0})}, {"edge2", Json::array({0, 0, -10})}, {"material", "m"}},
                                 {{"shape", "box"}, {"min", vec_json(c + dvec3(-0.5, 0, -0.5))},
                                  {"max", vec_json(c + dvec3(0.5, 1, 0.5))}, {"material", "m"}}})},
        {"lights", Json::array({{{"type", "point"}, {"position", vec_json(c + dvec3(1.5, 3, 1))}, {"intensity", 8}}})},
    };
    return load_scene_json(j, "box.json", fs::temp_directory_path());
}

TEST(PlaneShadowRays, TranslatedBy1e5MatchesUntranslatedWithinFloatSpacing) {
    const double o = 1e5, ulp = float_spacing(o);
    ASSERT_EQ(ulp, 1.0 / 128);
    const Scene a_scene = box_on_plane(0), b_scene = box_on_plane(o);
    const Film a = render_scene(a_scene), b = render_scene(b_scene);
    const vec3 light(1.5f, 3.f, 1.f);
    // Tolerance per pixel. The hit point at 1e5 is off by about one spacing
    // per axis (δ = √3·ulp), which moves l by δ/d in angle and d by δ: the
    // diffuse value I·cosθ/d² changes relatively by at most
    // δ/d·(tanθ + 2), doubled for the camera ray's hit moving along the surface.
    int compared = 0, edge = 0;
    double worst = 0;
    for (std::size_t k = 0; k < a.color.size(); ++k) {
        const bool a_lit = max_channel(a.lights[0][k]) > 0, b_lit = max_channel(b.lights[0][k]) > 0;
        if (a.object[k] != b.object[k] || a_lit != b_lit) {
            ++edge;  // silhouette or shadow boundary moved by a fraction of a pixel
            continue;
        }
        if (!a_lit) {
            EXPECT_EQ(a.color[k], b.color[k]);
            continue;
        }
        const vec3 to_light = light - a.position[k];
        const double d = glm::length(to_light), cos_t = glm::dot(a.normal[k], to_light) / d;
        const double delta = std::sqrt(3.0) * ulp;
        const double rel = 2 * delta / d * (std::sqrt(1 - cos_t * cos_t) / cos_t + 2);
        const double diff = std::abs(double(a.color[k].g) - double(b.color[k].g));
        worst = std::max(worst, diff / a.color[k].g);
        EXPECT_LE(diff, rel * a.color[k].g + 1e-7) << "pixel " << k;
        ++compared;
    }
    EXPECT_GT(compared, int(a.color.size()) / 2);
    EXPECT_LE(edge, int(a.color.size()) / 50);  // boundaries only: ≤ 2 % of the pixels
    RecordProperty("worst_relative_difference", std::to_string(worst));
    RecordProperty("boundary_pixels", edge);
}

// A vertex exactly at the world origin has a rounding bound of zero, so its
// shadow ray starts one step off 0 along the normal. Under flush-to-zero that
// step must survive the ray test's products with edge lengths and normal
// components: a step to the smallest normal float (2⁻¹²⁶) underflowed to no
// step, and the fan of triangles around the vertex shadowed it.
TEST(PlaneShadowRays, VertexAtTheOriginIsNotShadowedByItsFan) {
    // Eight triangles around (0, 0, 0) in the plane y = 0, facing up.
    std::ostringstream obj;
    obj << "v 0 0 0\n";
    const int rim[8][2] = {{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (const auto& r : rim) obj << "v " << r[0] << " 0 " << r[1] << "\n";
    for (int k = 0; k < 8; ++k) obj << "f 1 " << 2 + k << " " << 2 + (k + 1) % 8 << "\n";
    TempDir dir;
    write_text(dir / "fan.obj", obj.str());
    // Seen from straight above (orthographic, 9×9): the middle pixel's centre
    // is on the view axis, which goes through the vertex.
    Scene s = scene_from_json(R"({
      "camera": {"type": "orthographic", "eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "height": 1},
      "image": {"width": 9, "height": 9},
      "output": {"aovs": ["position", "lights", "object"]},
      "materials": {"m": {"diffuse": 1, "ambient": 0, "specular": 0}},
      "objects": [{"shape": "mesh", "file": "fan.obj", "material": "m"}],
      "lights": [{"type": "directional", "direction": [0, -1, 0], "intensity": 1}]
    })",
                              {}, dir.path());
    ASSERT_EQ(s.meshes.size(), 1u);
    ASSERT_EQ(s.meshes[0].triangles.size(), 8u);
    const Film f = render_scene(s);
    const std::size_t mid = f.index(4, 4);
    ASSERT_EQ(f.object[mid], 0.f);
    ASSERT_EQ(f.position[mid], vec3(0.f)) << "the pixel must hit the vertex itself";
    // n·l = 1 with rd = 1: fully lit, at the vertex and everywhere else.
    for (std::size_t k = 0; k < f.color.size(); ++k) EXPECT_EQ(f.color[k], Color(1.f)) << "pixel " << k;
}

// ---- 2. a coplanar tessellated grid ------------------------------------------

// n×n quads as 2n² triangles spanning corner + [0,1]·a + [0,1]·b, its
// vertices slightly jittered within the plane.
Mesh grid(int n, const vec3& corner, const vec3& a, const vec3& b) {
    Mesh m;
    const vec3 nrm = glm::normalize(glm::cross(a, b));
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const bool inner = i > 0 && j > 0 && i < n && j < n;
            const float ji = inner ? 0.3f * rng_uniform(unsigned(j * (n + 1) + i), 0, 0) - 0.15f : 0.f;
            const float jj = inner ? 0.3f * rng_uniform(unsigned(j * (n + 1) + i), 0, 1) - 0.15f : 0.f;
            m.positions.push_back(corner + ((i + ji) / n) * a + ((j + jj) / n) * b);
            m.normals.push_back(nrm);
        }
    auto id = [&](int i, int j) { return unsigned(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

TEST(CoplanarGrid, NoOcclusionByNeighboursNearSharedEdges) {
    struct Case {
        vec3 corner;
        float size;
    };
    for (const Case& c : {Case{{-1, 0, -1}, 2}, Case{{1000, 1000, 1000}, 2}, Case{{-1e-5f, 0, -1e-5f}, 2e-5f}}) {
        // A tilted plane, so that no coordinate of the hits is exact.
        const vec3 a = c.size * glm::normalize(vec3(1, 0.2f, 0.1f));
        const vec3 b = c.size * glm::normalize(glm::cross(vec3(0, 1, 0.3f), a));
        Mesh g = grid(64, c.corner, a, b);  // a × b points up
        const vec3 n = glm::normalize(glm::cross(a, b));
        ASSERT_GT(n.y, 0.9f);
        const vec3 t1 = glm::normalize(a), t2 = glm::normalize(b), diag = glm::normalize(a + b);
        std::vector<Light> lights;
        // Grazing directional lights along an edge direction, the diagonal
        // and across, 1° and 5° above the plane, and a point light just above
        // the middle of the grid (grazing towards the rim).
        for (const vec3& t : {t1, t2, diag, -diag, glm::normalize(a - b)})
            for (float elev : {1.f, 5.f}) {
                DirectionalLight dl;
                dl.direction = -glm::normalize(std::cos(radians(elev)) * t + std::sin(radians(elev)) * n);
                lights.push_back(dl);
            }
        PointLight pl;
        pl.position = c.corner + 0.5f * (a + b) + 0.005f * c.size * n;
        pl.falloff.kind = Falloff::Kind::none;
        lights.push_back(pl);
        const Scene scene = scene_with({g}, lights);
        const Accel accel(scene);
        const Mesh& m = scene.meshes[0];
        // Points on every triangle: its vertices, edge midpoints, points a
        // hair inside its edges and the centroid, with the (u, v) Embree
        // reports for a ray from c.size above.
        const float h = 1e-6f;
        const vec2 uvs[] = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 0}, {0.5f, 0.5f}, {0, 0.5f},
                            {0.5f, h}, {h, 0.5f}, {0.5f - h, 0.5f - h}, {1.f / 3, 1.f / 3}};
        std::vector<ShadePoint> pts;
        const vec3 view = -n;  // looking down on the front face
        for (const uvec3& t : m.triangles)
            for (const vec2& uv : uvs) {
                bool back = false;
                const vec3 p = (1 - uv.x - uv.y) * m.positions[t.x] + uv.x * m.positions[t.y] + uv.y * m.positions[t.z];
                pts.push_back(
                    shade_point_on_mesh(m, t, uv.x, uv.y, p + c.size * n, view, scene.materials[0], true, back));
                ASSERT_FALSE(back);
            }
        const std::vector<Color> with = light_points(scene, accel, pts, true);
        const std::vector<Color> without = light_points(scene, accel, pts, false);
        int occluded = 0, dark = 0;
        for (std::size_t k = 0; k < pts.size(); ++k) {
            occluded += with[k] == without[k] ? 0 : 1;
            dark += max_channel(without[k]) > 0 ? 0 : 1;
        }
        EXPECT_EQ(dark, 0);
        EXPECT_EQ(occluded, 0) << "grid at " << c.corner.x << ", size " << c.size << ", of " << pts.size() << " points";
    }
}

// ---- 3. contact shadows ---------------------------------------------------------

// The points of `plane_only` hit by rays straight down at (x, z) in plane
// coordinates (origin `c`, scale s).
std::vector<ShadePoint> plane_points(const Scene& plane_only, const Accel& acc, const dvec3& c, double s,
                                     const std::vector<vec2>& xz) {
    std::vector<ShadePoint> out;
    for (const vec2& q : xz) {
        ShadePoint sp{};
        const vec3 o(c + s * dvec3(q.x, 3, q.y));
        EXPECT_TRUE(first_hit(plane_only, acc, o, vec3(0, -1, 0), sp));
        out.push_back(sp);
    }
    return out;
}

// Does the point light at (0, 2s) above the plane reach points under a
// quad floating at 1e-4·s above the plane? It must not: the region under the
// occluder is in its shadow (contact shadows are kept, not leaked).
int leaks_under_occluder(double o, double s) {
    const dvec3 c(o);
    const vec3 cf(c);
    const float sf = float(s);
    Mesh plane = make_quad(vec3(c + s * dvec3(-4, 0, 4)), vec3(8 * sf, 0, 0), vec3(0, 0, -8 * sf));
    Mesh occluder = make_quad(vec3(c + s * dvec3(-0.5, 1e-4, 0.5)), vec3(sf, 0, 0), vec3(0, 0, -sf));
    PointLight pl;
    pl.position = cf + vec3(0, 2 * sf, 0);
    pl.falloff.kind = Falloff::Kind::none;
    const Scene full = scene_with({plane, occluder}, {pl});
    const Scene plane_only = scene_with({plane}, {});
    const Accel full_acc(full), plane_acc(plane_only);
    std::vector<vec2> under, outside;
    for (int i = 0; i < 12; ++i)
        for (int k = 0; k < 12; ++k) {
            under.push_back({-0.45f + 0.9f * i / 11, -0.45f + 0.9f * k / 11});
            outside.push_back({0.6f + 0.2f * i / 11, -0.45f + 0.9f * k / 11});
        }
    const std::vector<Color> u = light_points(full, full_acc, plane_points(plane_only, plane_acc, c, s, under), true);
    const std::vector<Color> out = light_points(full, full_acc, plane_points(plane_only, plane_acc, c, s, outside), true);
    int leaks = 0;
    for (const Color& col : u) leaks += is_black(col) ? 0 : 1;
    for (const Color& col : out) EXPECT_GT(col.g, 0.5f) << "outside the shadow must be lit, o=" << o << " s=" << s;
    return leaks;
}

TEST(ContactShadows, OccluderAHairAboveTheSurfaceShadowsIt) {
    for (double o : {0.0, 1e3, 1e5})
        for (double s : {1e-5, 1.0, 1e4}) {
            // The gap must be representable with room to spare: 64 float steps.
            if (1e-4 * s < 64 * float_spacing(o + 4 * s)) continue;
            EXPECT_EQ(leaks_under_occluder(o, s), 0) << "of 144 points, o=" << o << " s=" << s;
        }
}

// The same at 16 float steps: a hit point's true rounding error is a few
// steps, so a gap of 16 can be resolved. glanz's offset (γ₇·Σ|bᵢvᵢ| summed
// over all three axes, about 18 steps at (900, 900, 900)) is larger.
TEST(ContactShadows, GapOfSixteenFloatStepsAtOffset900) {
    const double o = 900, s = 10;
    ASSERT_NEAR(1e-4 * s / float_spacing(o + 4 * s), 16.4, 0.1);
    EXPECT_EQ(leaks_under_occluder(o, s), 0) << "of 144 points";
}

TEST(ContactShadows, BoxRestingOnAPlaneKeepsItsContactShadow) {
    for (double o : {0.0, 1e3})
        for (double s : {1e-5, 1.0, 1e4}) {
            if (1e-4 * s < 64 * float_spacing(o + 4 * s)) continue;
            const dvec3 c(o);
            const float sf = float(s);
            Mesh plane = make_quad(vec3(c + s * dvec3(-4, 0, 4)), vec3(8 * sf, 0, 0), vec3(0, 0, -8 * sf));
            Mesh box = make_box(vec3(c + s * dvec3(-0.5, 0, -0.5)), vec3(c + s * dvec3(0.5, 1, 0.5)));
            DirectionalLight dl;  // from +x, 45° up: the shadow covers x in [−1.5, −0.5]·s
            dl.direction = glm::normalize(vec3(-1, -1, 0));
            const Scene full = scene_with({plane, box}, {dl});
            const Scene plane_only = scene_with({plane}, {});
            const Accel full_acc(full), plane_acc(plane_only);
            std::vector<vec2> behind, front;
            for (int k = 1; k <= 10; ++k)
                for (float z : {-0.4f, 0.f, 0.3f}) {
                    behind.push_back({-0.5f - 1e-4f * k, z});
                    front.push_back({0.5f + 1e-4f * k, z});
                }
            const auto b = light_points(full, full_acc, plane_points(plane_only, plane_acc, c, s, behind), true);
            const auto f = light_points(full, full_acc, plane_points(plane_only, plane_acc, c, s, front), true);
            for (const Color& col : b) EXPECT_TRUE(is_black(col)) << "contact shadow leaked, o=" << o << " s=" << s;
            for (const Color& col : f) EXPECT_NEAR(col.g, 0.8 * std::sqrt(0.5), 1e-5) << "o=" << o << " s=" << s;
            // The box's lit wall just above the floor: not shadowed by the floor.
            std::vector<ShadePoint> wall;
            for (int k = 1; k <= 10; ++k) {
                ShadePoint sp{};
                const vec3 org(c + s * dvec3(2, 1e-4 * k, 0.1));
                ASSERT_TRUE(first_hit(full, full_acc, org, vec3(-1, 0, 0), sp));
                wall.push_back(sp);
            }
            for (const Color& col : light_points(full, full_acc, wall, true))
                EXPECT_NEAR(col.g, 0.8 * std::sqrt(0.5), 1e-5) << "wall, o=" << o << " s=" << s;
        }
}

// ---- 4. the shadow terminator on a coarse smooth sphere ----------------------

// An 8×6 UV sphere, Phong shaded, seen from +z (orthographic). Its facets
// span 45° of azimuth from +z towards +x; the light comes from azimuth −75°,
// so the terminator crosses the facet whose middle is at 22.5° (ng·l =
// cos 97.5° < 0) while that facet's vertex at azimuth 0 has n·l = cos 75°.
// Counts sphere pixels that are black with shadows but whose shading-normal
// value without shadows is at least `visible`: the faceted step.
struct TerminatorStep {
    int pixels = 0;
    float largest = 0;  // the largest unshadowed value blacked out
};

TerminatorStep terminator_step(const std::vector<std::string>& overrides, float visible) {
    const std::string text = R"({
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.4},
      "image": {"width": 96, "height": 96},
      "materials": {"m": {"diffuse": 1, "ambient": 0}},
      "objects": [{"shape": "sphere", "radius": 1, "segments": [8, 6], "material": "m"}],
      "lights": [{"type": "directional", "direction": [0.96592583, 0, -0.25881905]}]
    })";
    LoadOptions opt;
    opt.overrides = overrides;
    const ShadowPair p = render_with_and_without_shadows(scene_from_json(text, opt));
    TerminatorStep r;
    for (std::size_t k = 0; k < p.lit.color.size(); ++k) {
        if (p.lit.object[k] < 0 || !is_black(p.lit.color[k])) continue;
        const float v = p.unshadowed.color[k].g;
        if (v >= visible) ++r.pixels;
        r.largest = std::max(r.largest, v);
    }
    return r;
}

// Without the offset ("terminator": "none", docs/conventions.md, "Surfaces"):
// a light behind the geometric normal is blocked, so each facet's terminator
// edge is a hard step from the smooth value to black.
TEST(Terminator, CoarseSmoothSphereShowsTheFacetedStep) {
    const TerminatorStep st = terminator_step({"objects.0.terminator=none"}, 1.f / 255);
    // 564 pixels (docs/robustness.md): a band along the facet edges the terminator
    // crosses; 400 leaves room for rounding to move a few of them.
    EXPECT_GE(st.pixels, 400);
    // The step is as high as n·l gets where the face turns away: at most
    // cos 75° ≈ 0.26 at that vertex (less off the equator).
    EXPECT_GT(st.largest, 0.1f);
    EXPECT_LT(st.largest, 0.26f);
    RecordProperty("step_pixels", st.pixels);
    RecordProperty("largest_step", std::to_string(st.largest));
    // Without shadows only the shading normal counts: no step at all.
}

// With a terminator offset (Hanika, "Hacking the Shadow Terminator", Ray
// Tracing Gems II, ch. 4) the shadow ray starts from the point lifted onto the
// surface the vertex normals describe and the geometric-normal test goes; the
// terminator then follows the smooth normals: no black pixel whose unshadowed
// value is clearly visible (0.05). The object option is "terminator": "offset",
// the default of a smooth-shaded mesh.
TEST(Terminator, TerminatorOffsetRemovesTheStep) {
    // Not one black pixel whose smooth value would show in an 8-bit image
    // (1/255), where the same scene without the offset has hundreds.
    const TerminatorStep st = terminator_step({"objects.0.terminator=offset"}, 1.f / 255);
    EXPECT_EQ(st.pixels, 0) << "largest blacked-out value " << st.largest;
    EXPECT_EQ(terminator_step({}, 1.f / 255).pixels, 0) << "the default";
    const TerminatorStep without = terminator_step({"objects.0.terminator=none"}, 1.f / 255);
    EXPECT_GE(without.pixels, 400);
    RecordProperty("largest_step_with_offset", std::to_string(st.largest));
}

// ---- 5. a light at (almost) zero distance ---------------------------------------

TEST(DegenerateLights, ZeroAndTinyDistancesGiveFiniteResults) {
    // A one-sided plane y = 0 with rd = 0.8, rs = 1 and ambient 0.1, and
    // point lights at distances down to 0 above a point on it.
    Material mat;
    mat.diffuse = Color(0.8f);
    mat.ambient = Color(1.f);
    mat.specular = Color(1.f);
    mat.shininess = 10;
    const vec3 p(0.f);
    int evaluated = 0, failed = 0;
    std::string failures;
    for (bool ftz : {true, false})
        for (double d : {0.0, 1e-20, 1e-19, 1.1e-19, 2e-19, 1e-18, 1e-15, 1e-10})
            for (float intensity : {1.f, 10.f, 3e38f})
                for (auto fk : {Falloff::Kind::inverse_square, Falloff::Kind::none}) {
                    Scene scene = scene_with({make_quad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2})}, {});
                    scene.materials[0] = mat;
                    PointLight pl;
                    pl.position = vec3(0, float(d), 0);
                    pl.intensity = Color(intensity);
                    pl.falloff.kind = fk;
                    scene.lights = {AmbientLight{Color(0.1f)}, pl, pl};  // two: their sum must stay finite too
                    const Accel accel(scene);
                    ShadePoint sp{};
                    sp.p = sp.p_shadow = p;
                    sp.lifted = false;
                    sp.ng = sp.n = vec3(0, 1, 0);
                    sp.e = glm::normalize(vec3(0.2f, 1, 0));
                    sp.material = &scene.materials[0];
                    LightingContext ctx;
                    ctx.lights = scene.lights;
                    ctx.accel = &accel;
                    ctx.ambient = Color(0.1f);
                    bool active[W] = {true};
                    ShadePoint pts[W];
                    pts[0] = sp;
                    for (int i = 1; i < W; ++i) pts[i] = sp;
                    Color out[W];
                    LightingCounts counts;
                    const unsigned saved = _mm_getcsr();
                    if (ftz) _mm_setcsr(saved | 0x8040);  // FTZ | DAZ
                    else _mm_setcsr(saved & ~0x8040u);
                    for (bool shadows : {true, false}) {
                        eval_lighting_rgb(ctx, pts, active, shadows, out, nullptr, counts);
                        ++evaluated;
                        if (!finite_nonnegative(out[0]) || !(out[0].r >= 0.1f)) {  // ambient is always there
                            if (failed < 6) {
                                char line[160];
                                std::snprintf(line, sizeof line, "\n  d=%g I=%g ftz=%d falloff=%s shadows=%d: %g", d,
                                              double(intensity), int(ftz),
                                              fk == Falloff::Kind::none ? "none" : "inverse-square", int(shadows),
                                              double(out[0].r));
                                failures += line;
                            }
                            ++failed;
                        }
                    }
                    _mm_setcsr(saved);
                }
    EXPECT_EQ(failed, 0) << "of " << evaluated << " evaluations, e.g." << failures;
}

// ---- 6. the spot cone's edge ------------------------------------------------------

TEST(DegenerateLights, SpotConeEdgeIsDeterministicAndFinite) {
    // The cone (Θ = 30°, and Θ = 90° whose edge is the plane through the
    // spot) cuts the floor inside the image; jittered 4 spp puts samples
    // everywhere along the edge.
    for (const char* cutoff : {"30", "90"})
        for (const char* exponent : {"0", "0.5", "8"}) {
            const std::string text = std::string(R"({
              "camera": {"eye": [0, 4, 6], "target": [0, 0, 0]},
              "image": {"width": 48, "height": 32, "spp": 4},
              "objects": [{"shape": "quad", "corner": [-6, 0, 6], "edge1": [12, 0, 0], "edge2": [0, 0, -12]},
                          {"shape": "quad", "corner": [-6, 1, -3], "edge1": [12, 0, 0], "edge2": [0, 3, 0]}],
              "lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0.5],
                          "cutoff": )") + cutoff + R"(, "exponent": )" + exponent + R"(, "intensity": 3}]
            })";
            const Scene scene = scene_from_json(text);
            Film one, two, again;
            {
                tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                one = render_scene(scene);
            }
            {
                tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
                two = render_scene(scene);
                again = render_scene(scene);
            }
            EXPECT_EQ(bad_pixels(one), 0) << cutoff << " " << exponent;
            EXPECT_TRUE(std::memcmp(one.color.data(), two.color.data(), one.color.size() * sizeof(Color)) == 0);
            EXPECT_TRUE(std::memcmp(two.color.data(), again.color.data(), two.color.size() * sizeof(Color)) == 0);
        }
    // Exactly on the edge of the 90° cone: cos α = ±0.
    for (float z : {0.f, -0.f})
        for (float n : {0.f, 0.5f, 8.f}) {
            SpotLight s;
            s.position = vec3(0.f);
            s.direction = {0, 1, 0};
            s.cutoff_versine = 1;
            s.exponent = n;
            LightSample ls;
            const bool lit = sample_light(s, vec3(2, z, 0), ls);
            if (lit) {
                EXPECT_TRUE(finite_nonnegative(ls.intensity));
            }
            EXPECT_EQ(lit, n == 0.f) << "edge of the hemisphere: 1 for n = 0, 0ⁿ = 0 otherwise";
        }
}

// ---- 8. the light exactly opposite the viewer ---------------------------------

TEST(DegenerateLights, LightOppositeTheViewerHasNoHighlight) {
    // A one-sided quad seen from behind (its normal points away from the
    // orthographic camera) and a directional light from behind it, towards
    // the camera: l = −e exactly at every pixel. n·l = 1, so each pixel is
    // rd·I, and the highlight, with no half vector, is 0 (docs/robustness.md).
    for (const char* hl : {"blinn", "phong"}) {
        const std::string text = std::string(R"({
          "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 1},
          "image": {"width": 8, "height": 8},
          "materials": {"m": {"diffuse": 0.5, "ambient": 0, "specular": 1, "shininess": 50, "highlight": ")") + hl + R"("}},
          "objects": [{"shape": "quad", "corner": [-2, -2, 0], "edge1": [0, 4, 0], "edge2": [4, 0, 0],
                       "two_sided": false, "material": "m"}],
          "lights": [{"type": "directional", "direction": [0, 0, 1], "intensity": 2}]
        })";
        const Film f = render_scene(scene_from_json(text));
        for (const Color& c : f.color) EXPECT_EQ(c, Color(1.f)) << hl;
    }
}

// ---- 9. normals from a file that cannot be used ----------------------------------

struct LoadedMesh {
    Scene scene;
    std::string warnings;
};

LoadedMesh load_mesh_text(const std::string& name, const std::string& text, const std::string& extra = "") {
    TempDir dir;
    write_text(dir / name, text);
    LoadedMesh r;
    r.scene = scene_from_json(R"({"objects": [{"shape": "mesh", "file": ")" + name + "\"" + extra + "}]}", {}, dir.path());
    for (const std::string& w : r.scene.warnings) r.warnings += w + "\n";
    return r;
}

void expect_usable_mesh(const Scene& s) {
    for (const Mesh& m : s.meshes) {
        ASSERT_EQ(m.normals.size(), m.positions.size());
        for (const uvec3& t : m.triangles)
            for (int k = 0; k < 3; ++k) {
                ASSERT_LT(t[k], m.positions.size());
                EXPECT_TRUE(is_finite(m.positions[t[k]]));
                const vec3 n = m.normals[t[k]];
                EXPECT_TRUE(is_finite(n));
                EXPECT_NEAR(glm::length(n), 1.0, 1e-5);
            }
    }
}

TEST(BadNormals, ZeroAndNaNFileNormalsFallBackToTheAveragedNormal) {
    // Two triangles in the plane z = 0 (face normal +z); vertex 1 has a zero
    // normal, vertex 2 a NaN normal, the others a valid tilted one.
    const LoadedMesh lm = load_mesh_text("bad_vn.obj",
                                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                         "vn 0 0 0\nvn nan nan nan\nvn 0 0.6 0.8\n"
                                         "f 1//3 2//1 3//2\nf 1//3 3//2 4//3\n");
    ASSERT_EQ(lm.scene.meshes.size(), 1u);
    const Mesh& m = lm.scene.meshes[0];
    expect_usable_mesh(lm.scene);
    EXPECT_NE(lm.warnings.find("zero or non-finite normals"), std::string::npos) << lm.warnings;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const vec3 p = to_world(lm.scene, m.positions[i]);
        const bool bad = p == vec3(1, 0, 0) || p == vec3(1, 1, 0);
        const vec3 expect = bad ? vec3(0, 0, 1) : vec3(0, 0.6f, 0.8f);
        EXPECT_NEAR(glm::distance(m.normals[i], expect), 0, 1e-6) << "vertex at " << m.positions[i].x << ", " << m.positions[i].y;
    }
}

TEST(BadNormals, AveragedNormalsThatCancelFallBackToTheFaceNormal) {
    // A sheet made of the same triangle twice, once per winding: the face
    // normals at every vertex cancel exactly. The fallback is the first
    // non-degenerate face's normal (docs/robustness.md), here +z.
    const LoadedMesh lm = load_mesh_text("cancel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n",
                                         R"(, "normals": "average")");
    expect_usable_mesh(lm.scene);
    for (const Mesh& m : lm.scene.meshes)
        for (const vec3& n : m.normals) EXPECT_EQ(n, vec3(0, 0, 1));
}

// ---- 10. bad vertices and indices in a mesh file -------------------------------

TEST(BadMeshes, NonFiniteVerticesAndDegenerateTrianglesAreSkippedOrHandled) {
    // One good triangle, one with a NaN vertex, one with an Inf vertex, one
    // of zero area (three collinear points), one sliver, one whose vertices
    // are the same point.
    const LoadedMesh lm = load_mesh_text("bad_v.obj",
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                         "v nan 0 0\nv 0 inf 0\n"
                                         "v 2 0 0\nv 3 0 0\nv 4 0 0\n"
                                         "v 0 0 1\nv 1e-7 1e7 1\nv 2e-7 0 1\n"
                                         "f 1 2 3\nf 1 2 4\nf 1 5 3\nf 6 7 8\nf 9 10 11\nf 1 1 1\n");
    expect_usable_mesh(lm.scene);
    std::size_t tris = 0;
    for (const Mesh& m : lm.scene.meshes) tris += m.triangles.size();
    EXPECT_LE(tris, 4u);  // the NaN and Inf triangles are gone
    EXPECT_NE(lm.warnings.find("skipped 2 triangles with NaN or Inf vertices"), std::string::npos) << lm.warnings;
    // And it renders: finite, non-negative, with the good triangle visible.
    Scene s = lm.scene;
    s.camera.eye = {0.3f, 0.3f, 3};
    s.camera.target = {0.3f, 0.3f, 0};
    s.image.width = s.image.height = 16;
    s.lights = {point_light(vec3(0, 0, 3))};
    const Film f = render_scene(s);
    EXPECT_EQ(bad_pixels(f), 0);
    EXPECT_GT(max_channel(f.color[f.index(8, 8)]), 0.f);
}

TEST(BadMeshes, OutOfRangeIndicesRejectTheFile) {
    TempDir dir;
    // A PLY states its indices directly, so no reader can drop the face
    // before glanz sees it.
    write_text(dir / "oob.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    const std::string e = input_error_of([&] { import_mesh_file(dir / "oob.ply", "s.json: objects[0].file"); });
    EXPECT_NE(e.find("s.json: objects[0].file"), std::string::npos) << e;
    write_text(dir / "oob.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    const std::string e2 = input_error_of([&] { import_mesh_file(dir / "oob.obj", "s.json: objects[0].file"); });
    EXPECT_NE(e2.find("s.json: objects[0].file"), std::string::npos) << e2;
}

// Debian's assimp-testmodels: files that are broken on purpose. Each has its
// outcome here: it loads and renders (finite, non-negative), or it is an
// InputError whose message names the file and says why. Never a crash.
TEST(BadMeshes, AssimpsBrokenTestModels) {
    const fs::path root = "/usr/share/assimp/models";
    if (!fs::exists(root / "invalid")) SKIP_WITHOUT("assimp-testmodels", root / "invalid");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(root / "invalid"))
        // OutOfMemory.off states 353535235358 faces; it has a test of its own.
        if (e.path().extension() != ".txt" && e.path().filename() != "OutOfMemory.off") files.push_back(e.path());
    files.push_back(root / "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb");
    files.push_back(root / "glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb");
    files.push_back(root / "glTF2/IndexOutOfRange/IndexOutOfRange.gltf");
    files.push_back(root / "glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf");
    // nullptr: renders; otherwise a fragment of the InputError's message.
    const std::map<std::string, const char*> expected = {
        {"empty.3ds", "StreamReader: File is empty or EOF is already reached"},
        {"empty.ase", "File is empty"},
        {"empty.lwo", "LWO: The file is too small to contain the IFF header"},
        {"empty.md5mesh", "Failed to read valid contents out of this MD5* file"},
        {"empty.obj", "OBJ-file is too small."},
        {"empty.off", "File is empty"},
        {"empty.ply", "is empty."},
        {"empty.raw", "File is empty"},
        {"empty.smd", "File is empty"},
        {"empty.x", "XFile is too small."},
        {"emptyIrrMesh.xml", "IRRMESH: Unable to read a mesh from this file"},
        {"malformed.obj", "OBJ: Invalid face index."},
        {"malformed2.obj", nullptr},
        // Every triangle has a non-finite vertex; they are dropped.
        {"BoxWithInfinites.glb", "contains no usable triangles"},
        // Its normals are replaced by the loader (see BadNormals).
        {"BoxBadNormals.glb", nullptr},
        // glanz's own index check (scene/gltf_check.h), before Assimp reads them.
        {"IndexOutOfRange.gltf", "index 255 in accessors[0] is out of range: the primitive has 24 vertices"},
        {"AllIndicesOutOfRange.gltf", "index 65535 in accessors[0] is out of range: the primitive has 24 vertices"},
    };
    EXPECT_EQ(files.size(), expected.size());
    for (const fs::path& f : files) {
        SCOPED_TRACE(f.string());
        const auto it = expected.find(f.filename().string());
        if (it == expected.end()) {
            ADD_FAILURE() << "no expected outcome for " << f.filename();
            continue;
        }
        const char* error = it->second;
        std::string got;
        try {
            Scene s = scene_from_json(R"({"objects": [{"shape": "mesh", "file": ")" + f.string() + "\"}]}", {}, "/");
            expect_usable_mesh(s);
            s.image.width = s.image.height = 16;
            s.lights = {point_light(s.camera.eye)};
            EXPECT_EQ(bad_pixels(render_scene(s)), 0);
        } catch (const InputError& e) {
            got = e.what();
        }
        if (!error) {
            EXPECT_EQ(got, "") << "expected to render";
            continue;
        }
        EXPECT_NE(got.find(f.filename().string()), std::string::npos) << got;
        EXPECT_NE(got.find(error), std::string::npos) << "expected \"" << error << "\", got: " << got;
    }
}

// Assimp's OFF reader reserves memory for the face count the header states
// before reading a face (16 GB and half a minute for this 310-byte file);
// glanz checks the counts against the file size first.
TEST(BadMeshes, OffWithAbsurdFaceCountIsAnInputError) {
    const fs::path f = "/usr/share/assimp/models/invalid/OutOfMemory.off";
    if (!fs::exists(f)) SKIP_WITHOUT("assimp-testmodels", f);
    const auto start = std::chrono::steady_clock::now();
    const std::string e = input_error_of([&] { import_mesh_file(f, "s.json: objects[0].file"); });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(e, "s.json: objects[0].file: mesh " + f.string() +
                     ": its header promises more vertices and faces than its " + std::to_string(fs::file_size(f)) +
                     " bytes can hold");
    // A hang guard, not a timing: the check reads the header only, where
    // Assimp itself takes half a minute.
    EXPECT_LT(seconds, 10.0);
}

// The file has a face with an index past the vertex count; Assimp's glTF
// reader would drop that face with only a log warning, so glanz checks the
// index accessors itself before Assimp reads the file (scene/gltf_check.h).
// The policy (docs/robustness.md, "Meshes with bad data") is to reject the file.
TEST(BadMeshes, IndexOutOfRangeGltfIsAnInputError) {
    const fs::path f = "/usr/share/assimp/models/glTF2/IndexOutOfRange/IndexOutOfRange.gltf";
    if (!fs::exists(f)) SKIP_WITHOUT("assimp-testmodels", f);
    const std::string e = input_error_of([&] { import_mesh_file(f, "s.json: objects[0].file"); });
    EXPECT_EQ(e.rfind("s.json: objects[0].file: glTF " + f.string() + ": meshes[0].primitives[0].indices: index ", 0), 0u) << e;
    EXPECT_NE(e.find("is out of range: the primitive has 24 vertices"), std::string::npos) << e;
}

// ---- 11. watertightness: rays from inside a closed sphere --------------------------

struct HoleCount {
    std::size_t rays = 0, holes = 0;
    std::size_t vertex_rays = 0, vertex_holes = 0;  // the part aimed at vertices
};

// Rays from points inside a closed UV sphere aimed exactly at its vertices
// and edge midpoints, where a non-watertight test lets rays slip between
// neighbouring triangles.
HoleCount sphere_holes(const Accel::Options& options, const vec3& center, float radius) {
    const Scene scene = scene_with({make_uv_sphere(center, radius, 64, 32)}, {});
    const Accel accel(scene, options);
    const Mesh& m = scene.meshes[0];
    std::vector<vec3> targets = m.positions;
    std::set<std::pair<unsigned, unsigned>> edges;
    for (const uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    for (const auto& [a, b] : edges) targets.push_back(0.5f * (m.positions[a] + m.positions[b]));
    const vec3 origins[] = {{0, 0, 0}, {0.3f, 0.2f, -0.1f}, {-0.5f, 0.1f, 0.4f}, {0.1f, -0.7f, 0.2f}, {0.6f, 0.6f, 0.1f}};
    HoleCount hc;
    const RenderFpMode fp;
    for (const vec3& o0 : origins) {
        const vec3 o = center + radius * o0;
        for (std::size_t b = 0; b < targets.size(); b += W) {
            RayHitPacket rh;
            alignas(64) int valid[W];
            for (int i = 0; i < W; ++i) {
                valid[i] = b + i < targets.size() ? -1 : 0;
                const vec3 d = valid[i] ? targets[b + i] - o : vec3(0, 0, 1);
                rh.ray.set(i, o, d, 0.f, valid[i] ? inf : 0.f);
            }
            accel.intersect(valid, rh, false);
            for (int i = 0; i < W; ++i)
                if (valid[i]) {
                    const bool hole = rh.hit.geomID[i] == invalid_id, vertex = b + i < m.positions.size();
                    ++hc.rays;
                    hc.holes += hole;
                    hc.vertex_rays += vertex;
                    hc.vertex_holes += hole && vertex;
                }
        }
    }
    return hc;
}

TEST(Watertight, RobustTestLetsNoRayThroughAnEdgeMidpoint) {
    for (const auto& [c, r] : {std::pair{vec3(0.f), 1.f}, std::pair{vec3(1e3f, -2e3f, 5e2f), 3.f},
                               std::pair{vec3(0.f), 1e-4f}}) {
        const HoleCount robust = sphere_holes(Accel::Options{true, false}, c, r);
        const HoleCount fast = sphere_holes(Accel::Options{false, false}, c, r);
        EXPECT_GT(robust.rays, 39000u);
        // Watertight at shared edges: no ray aimed at an edge midpoint escapes.
        EXPECT_EQ(robust.holes - robust.vertex_holes, 0u) << "edge midpoints, centre " << c.x << ", radius " << r;
        // Rays aimed exactly at a vertex still slip through Embree 3.13's
        // robust test, at about 3e-3 of such rays (docs/robustness.md, Watertightness):
        // measured, not judged; the test below judges glanz's own test.
        RecordProperty("holes_robust_r" + std::to_string(r), int(robust.holes));
        RecordProperty("holes_fast_r" + std::to_string(r), int(fast.holes));
    }
}

// The bound of 2e-5 of all rays, counting the rays aimed at vertices. With
// about 40 000 rays per sphere that allows no hole at all; Embree's robust
// test leaves 17 to 36 (the figures above), glanz's watertight test none.
TEST(Watertight, RaysAimedAtVerticesStayUnder2e5) {
    for (const auto& [c, r] : {std::pair{vec3(0.f), 1.f}, std::pair{vec3(1e3f, -2e3f, 5e2f), 3.f},
                               std::pair{vec3(0.f), 1e-4f}}) {
        const HoleCount exact = sphere_holes(Accel::Options{true, true}, c, r);
        EXPECT_GT(exact.vertex_rays, 9900u);
        EXPECT_LE(double(exact.holes), 2e-5 * double(exact.rays))
            << exact.vertex_holes << " of " << exact.vertex_rays << " rays aimed at vertices escape";
    }
}

// glanz's test must find what Embree's finds: the same triangle, the same
// distance and barycentrics up to rounding, away from edges (where either
// neighbour is right).
TEST(Watertight, GlanzTestAgreesWithEmbreeAwayFromEdges) {
    const Scene scene = scene_with({make_uv_sphere(vec3(0.2f, 0.1f, 0), 1, 64, 32), make_box(vec3(-3), vec3(3, -2, 3))}, {});
    const Accel embree(scene, Accel::Options{true, false}), exact(scene, Accel::Options{true, true});
    const RenderFpMode fp;
    std::uint32_t state = 12345;
    auto uniform = [&] { state = state * 1664525u + 1013904223u; return float(state >> 8) / float(1u << 24) * 2 - 1; };
    int hits = 0, compared = 0;
    double worst = 0;  // the largest normal angle, as a fraction of its bound
    for (int k = 0; k < 200; ++k) {
        RayHitPacket a, b;
        alignas(64) int valid[W];
        for (int i = 0; i < W; ++i) {
            valid[i] = -1;
            const vec3 o(5 * uniform(), 5 * uniform(), 4 + uniform());
            a.ray.set(i, o, 0.3f * vec3(uniform(), uniform(), uniform()) - o, 0.f, inf);
        }
        b.ray = a.ray;
        embree.intersect(valid, a, false);
        exact.intersect(valid, b, false);
        for (int i = 0; i < W; ++i) {
            ASSERT_EQ(a.hit.geomID[i] == invalid_id, b.hit.geomID[i] == invalid_id);
            if (a.hit.geomID[i] == invalid_id) continue;
            ++hits;
            const float u = a.hit.u[i], v = a.hit.v[i];
            if (std::min({u, v, 1 - u - v}) < 1e-3f) continue;  // near an edge
            ++compared;
            EXPECT_EQ(a.hit.geomID[i], b.hit.geomID[i]);
            EXPECT_EQ(a.hit.primID[i], b.hit.primID[i]);
            EXPECT_NEAR(a.ray.tfar[i], b.ray.tfar[i], 1e-4f * a.ray.tfar[i]);
            EXPECT_NEAR(u, b.hit.u[i], 1e-4f);
            EXPECT_NEAR(v, b.hit.v[i], 1e-4f);
            // The normals: cross products of edges. Each edge is the
            // difference of two vertices, rounded after the test moves them
            // by the ray origin (magnitude ≤ M), so it is off by at most
            // 4u·M (u = 2⁻²⁴), which turns the normal by at most
            // 4u·M·(|e1| + |e2|)/|e1 × e2|; the two normals differ by twice that.
            const Mesh& m = scene.meshes[embree.geometry(a.hit.geomID[i]).index];
            const uvec3 t = m.triangles[a.hit.primID[i]];
            const dvec3 o(a.ray.origin(i));
            const dvec3 p0(m.positions[t.x]), p1(m.positions[t.y]), p2(m.positions[t.z]);
            const double big = std::max({glm::length(p0 - o), glm::length(p1 - o), glm::length(p2 - o),
                                         glm::length(p0), glm::length(p1), glm::length(p2)});
            const dvec3 e1 = p1 - p0, e2 = p2 - p0;
            const double bound = 8 * std::ldexp(1.0, -24) * big * (glm::length(e1) + glm::length(e2)) /
                                 glm::length(glm::cross(e1, e2));
            const dvec3 na(a.hit.Ng_x[i], a.hit.Ng_y[i], a.hit.Ng_z[i]), nb(b.hit.Ng_x[i], b.hit.Ng_y[i], b.hit.Ng_z[i]);
            const double angle = std::atan2(glm::length(glm::cross(na, nb)), glm::dot(na, nb));
            EXPECT_LE(angle, bound) << "ray " << k << "." << i;
            worst = std::max(worst, angle / bound);
        }
    }
    RecordProperty("largest_normal_angle_of_bound_x1000", int(std::lround(worst * 1000)));
    EXPECT_GT(hits, 3000);
    EXPECT_GT(compared, 2500);
}

// ---- 12. edge-case scenes --------------------------------------------------------

TEST(EdgeScenes, EmptySceneIsBackground) {
    const Film f = render_scene(scene_from_json(R"({"image": {"width": 5, "height": 3, "background": [0.1, 0.2, 0.3]}})"));
    ASSERT_EQ(f.color.size(), 15u);
    for (const Color& c : f.color) EXPECT_EQ(c, Color(0.1f, 0.2f, 0.3f));
}

TEST(EdgeScenes, NoLightsGiveBlackSurfaces) {
    const Film f = render_scene(scene_from_json(R"({
      "image": {"width": 8, "height": 8, "background": 0.5},
      "objects": [{"shape": "sphere", "radius": 1}, {"shape": "sphere", "center": [0, 0, -3], "radius": 10, "exact": true}]
    })"));
    for (const Color& c : f.color) EXPECT_EQ(c, Color(0.f));  // every pixel hits a sphere
}

TEST(EdgeScenes, OnePixelImageSamplesThroughTheTarget) {
    // 1×1: the single ray goes through the pixel centre, the view axis, and
    // hits the quad z = 0 head on at distance 2 from the point light at the eye.
    const Film f = render_scene(scene_from_json(R"({
      "camera": {"eye": [0, 0, 2], "target": [0, 0, 0]},
      "image": {"width": 1, "height": 1},
      "materials": {"m": {"diffuse": 0.5, "ambient": 0.2}},
      "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
      "lights": [{"type": "ambient", "intensity": 0.5}, {"type": "point", "position": [0, 0, 2], "intensity": 8}]
    })"));
    ASSERT_EQ(f.color.size(), 1u);
    EXPECT_NEAR(f.color[0].g, 0.2 * 0.5 + 0.5 * 8 / 4.0, 1e-6);
}

TEST(EdgeScenes, CameraInsideAClosedBox) {
    // The eye at the centre of a two-sided box of half size 1, the point
    // light beside it: the pixel on the view axis sees the wall z = −1 head
    // on, at distance 1 from the light: rd·I/1.
    const Film f = render_scene(scene_from_json(R"({
      "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "fovy": 60},
      "image": {"width": 9, "height": 9},
      "materials": {"m": {"diffuse": 0.5, "ambient": 0}},
      "objects": [{"shape": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "m"}],
      "lights": [{"type": "point", "position": [0, 0, 0], "intensity": 3}]
    })"));
    EXPECT_EQ(bad_pixels(f), 0);
    EXPECT_NEAR(f.color[f.index(4, 4)].g, 1.5, 1e-5);
    for (const Color& c : f.color) EXPECT_GT(c.g, 0.f);  // every wall is lit from inside
}

TEST(EdgeScenes, LightInsideAClosedBoxLeavesTheOutsideAmbient) {
    // The outside faces see only ra·Ia; the light is shut in.
    const Film f = render_scene(scene_from_json(R"({
      "camera": {"eye": [3, 2, 4], "target": [0, 0, 0]},
      "image": {"width": 24, "height": 24, "background": 0},
      "materials": {"m": {"diffuse": 0.6, "ambient": 0.5}},
      "objects": [{"shape": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "m"},
                  {"shape": "sphere", "center": [0.2, -0.3, 0.1], "radius": 0.3, "exact": true, "material": "m"}],
      "lights": [{"type": "ambient", "intensity": 0.2}, {"type": "point", "position": [0, 0.5, 0], "intensity": 50},
                 {"type": "spot", "position": [0, 0, 0], "direction": [1, 1, 1], "cutoff": 90, "intensity": 50}]
    })"));
    int box = 0;
    for (const Color& c : f.color) {
        if (is_black(c)) continue;  // background
        ++box;
        EXPECT_NEAR(c.g, 0.5 * 0.2, 1e-7);
    }
    EXPECT_GT(box, 100);
}

// ---- 13. invariants over every shipped scene and the hard cases --------------------

TEST(Invariants, ShippedScenesHaveNoNaNInfOrNegativePixels) {
    int scenes = 0;
    for (const auto& e : fs::directory_iterator(fs::path(GLANZ_SOURCE_DIR) / "scenes")) {
        if (e.path().extension() != ".json") continue;
        for (const char* alg : {"phong", "gouraud", "flat"}) {
            LoadOptions opt;
            opt.overrides = {"image.width=40", "image.height=30", "image.spp=4"};
            opt.shading = ShadingAlgorithm(std::string(alg) == "flat" ? 0 : std::string(alg) == "gouraud" ? 1 : 2);
            const Scene s = load_scene(e.path(), opt);
            const Film f = render_scene(s);
            EXPECT_EQ(bad_pixels(f), 0) << e.path().filename() << " " << alg;
        }
        ++scenes;
    }
    EXPECT_GE(scenes, 8);
}

TEST(Invariants, HardCaseScenesHaveNoNaNInfOrNegativePixels) {
    std::vector<Scene> cases;
    for (double o : {0.0, 1e5, 1e7}) cases.push_back(lit_plane(o, 1e4, true));
    cases.push_back(lit_plane(0, 1e-5, false));
    cases.push_back(box_on_plane(1e5));
    for (Scene& s : cases) {
        for (const ShadingAlgorithm alg : {ShadingAlgorithm::phong, ShadingAlgorithm::gouraud, ShadingAlgorithm::flat}) {
            for (Mesh& m : s.meshes) m.shading.algorithm = alg;
            EXPECT_EQ(bad_pixels(render_scene(s)), 0);
        }
    }
}

// The largest colours and intensities the format accepts (3e38) must not
// overflow to Inf or NaN in the image or an AOV: sums of lights, ambient
// times ra, Gouraud's interpolation of unclamped vertex colours (Inf·0 =
// NaN), and the sums of a pixel's samples of the colour, the light shares
// and the albedo.
TEST(Invariants, LargestAcceptedIntensitiesStayFinite) {
    for (const char* shading : {R"("phong")", R"({"algorithm": "gouraud", "clamp_vertex_colors": false})",
                                R"({"algorithm": "flat", "flat_at": "centroid"})"}) {
        const std::string text = std::string(R"({
          "camera": {"eye": [0, 2, 4], "target": [0, 0, 0]},
          "image": {"width": 16, "height": 16, "background": 3e38, "spp": 4},
          "output": {"aovs": ["albedo", "lights", "depth", "normal", "position"]},
          "shading": )") + shading + R"(,
          "materials": {"m": {"diffuse": 3e38, "ambient": 3e38, "specular": 3e38, "shininess": 1}},
          "objects": [{"shape": "sphere", "radius": 1, "segments": [12, 6], "material": "m"}],
          "lights": [{"type": "ambient", "intensity": 3e38}, {"type": "point", "position": [1, 3, 2], "intensity": 3e38},
                     {"type": "directional", "direction": [0, -1, 0], "intensity": 3e38}]
        })";
        const Film f = render_scene(scene_from_json(text));
        EXPECT_EQ(bad_pixels(f), 0) << shading;
    }
}

// Accepted values whose product passes the float range (3e38 over a
// millimetre, a goniometric scale of 3e38 times 100 cd, kc = 1e-39, which
// flush-to-zero makes 0) saturate the light, as the sums saturate: the lit
// point is as bright as a light can be, never black. The point under each
// light is seen by a 1×1 orthographic camera from straight above, so
// n·l = 1 and rd = 0.8 with no specular and no ambient: the pixel is
// 0.8 · FLT_MAX, up to the rounding of n·l (a few float steps of 1).
TEST(Invariants, OverflowingLightIntensitiesSaturateInsteadOfGoingBlack) {
    const TempDir dir;
    write_text(dir / "flat.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0.1 0.1 0\n1 1 10\n0 90\n0\n100 100\n");
    write_text(dir / "max.csv", "380 3e38\n780 3e38\n");
    const std::string lights[] = {
        R"({"type": "point", "position": [0, 1e-3, 0], "intensity": 3e38})",
        R"({"type": "point", "position": [0, 1, 0], "falloff": [1e-39, 0, 0]})",
        R"({"type": "spot", "position": [0, 1e-3, 0], "direction": [0, -1, 0], "cutoff": 90, "intensity": 3e38})",
        R"({"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "cutoff": 90, "falloff": [1e-39, 0, 0]})",
        R"({"type": "goniometric", "position": [0, 1, 0], "ies": "flat.ies", "scale": 3e38})",
        R"({"type": "point", "position": [0, 1, 0], "intensity": {"file": "max.csv", "scale": 1e30}})",
    };
    for (const std::string& light : lights) {
        const std::string text = R"({
          "camera": {"type": "orthographic", "eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "height": 1},
          "image": {"width": 1, "height": 1},
          "materials": {"m": {"diffuse": 0.8, "ambient": 0, "specular": 0}},
          "objects": [{"shape": "quad", "corner": [-1, 0, 1], "edge1": [2, 0, 0], "edge2": [0, 0, -2], "material": "m"}],
          "lights": [)" + light + "]}";
        const Film f = render_scene(scene_from_json(text, {}, dir.path()));
        const double expected = 0.8 * double(std::numeric_limits<float>::max());
        EXPECT_NEAR(f.color[0].r / expected, 1.0, 1e-6) << light << ": " << f.color[0].r;
    }
}

// A spectrum beyond the float range once scaled (3e38 · 1e30) gives the RGB
// colour the largest float, not Inf, which a later 0·Inf would make NaN.
TEST(Invariants, SpectrumColourBeyondTheFloatRangeSaturates) {
    const TempDir dir;
    write_text(dir / "max.csv", "380 3e38\n780 3e38\n");
    const Scene s = scene_from_json(R"({"lights": [{"type": "ambient", "intensity": {"file": "max.csv", "scale": 1e30}}]})",
                                    {}, dir.path());
    const Color c = std::get<AmbientLight>(s.lights[0]).intensity;
    for (float x : {c.r, c.g, c.b}) EXPECT_EQ(x, std::numeric_limits<float>::max());
}

// ---- resource limits: clear errors before any allocation ---------------------------

// "Before any allocation" is checked by memory: the scene is loaded in a
// fresh process (this binary, running the probe below) and its peak
// resident size compared with that of a process loading a trivial scene.
// Each rejected input below would take 64 MiB or more if it were allocated
// before the check; the bound allows 16 MiB for the loader's own work.
struct ProbeResult {
    std::string error;  // the InputError's message, "" if the scene loaded
    long peak_kib = 0;  // ru_maxrss of the probe process
};

ProbeResult probe_load(const std::string& scene, std::size_t max_triangles = max_scene_triangles,
                       const fs::path& file = {}) {
    TempDir dir;
    const fs::path message = dir / "message.txt";
    std::vector<std::string> env = {"GLANZ_PROBE_SCENE=" + scene, "GLANZ_PROBE_FILE=" + file.string(),
                                    "GLANZ_PROBE_MESSAGE=" + message.string(),
                                    "GLANZ_PROBE_MAX_TRIANGLES=" + std::to_string(max_triangles)};
    std::vector<char*> envp;
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, "GLANZ_PROBE_", 12) != 0) envp.push_back(*e);
    for (std::string& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    std::string exe = "/proc/self/exe", filter = "--gtest_filter=LimitsProbe.DISABLED_LoadScene",
                also = "--gtest_also_run_disabled_tests", quiet = "--gtest_brief=1";
    char* argv[] = {exe.data(), filter.data(), also.data(), quiet.data(), nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    ProbeResult r;
    const int spawned = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv, envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) {
        ADD_FAILURE() << "cannot run the probe";
        return r;
    }
    int status = 0;
    rusage usage{};
    EXPECT_EQ(wait4(pid, &status, 0, &usage), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "probe status " << status;
    r.error = read_bytes(message);
    r.peak_kib = usage.ru_maxrss;
    return r;
}

// Run only by probe_load, in its own process.
TEST(LimitsProbe, DISABLED_LoadScene) {
    const char* message = std::getenv("GLANZ_PROBE_MESSAGE");
    if (!message) GTEST_SKIP() << "run by the Limits tests";
    LoadOptions opt;
    opt.max_triangles = std::stoull(std::getenv("GLANZ_PROBE_MAX_TRIANGLES"));
    const std::string file = std::getenv("GLANZ_PROBE_FILE");
    std::string error;
    try {
        if (file.empty()) scene_from_json(std::getenv("GLANZ_PROBE_SCENE"), opt);
        else load_scene(file, opt);
    } catch (const InputError& e) {
        error = e.what();
    }
    write_text(message, error);
}

void expect_rejected_unallocated(const ProbeResult& r, const ProbeResult& baseline, const std::string& part) {
    EXPECT_NE(r.error.find(part), std::string::npos) << r.error;
    testing::Test::RecordProperty("peak_kib_over_baseline: " + part, int(r.peak_kib - baseline.peak_kib));
    EXPECT_LT(r.peak_kib - baseline.peak_kib, 16 * 1024) << "peak " << r.peak_kib << " KiB, a trivial scene "
                                                          << baseline.peak_kib << " KiB";
}

TEST(Limits, RejectedSizesAllocateNothing) {
    const ProbeResult baseline = probe_load(R"({"objects": [{"shape": "sphere", "segments": [8, 4]}]})");
    ASSERT_EQ(baseline.error, "");
    ASSERT_GT(baseline.peak_kib, 0);
    // 4096×2048 segments: 2²⁴ triangles, 200 MB of indices alone.
    expect_rejected_unallocated(probe_load(R"({"objects": [{"shape": "sphere", "segments": [4096, 2048]}]})"),
                                baseline, "exceeds the limit of 4194304");
    // The largest accepted sphere (2²³ triangles, some 300 MB) against a
    // scene limit of 2²⁰: refused before it is made.
    expect_rejected_unallocated(probe_load(R"({"objects": [{"shape": "sphere", "segments": [2048, 2048]}]})", 1 << 20),
                                baseline, "more than the limit of 1048576");
    // A scene file of 64 MiB + 1 (sparse), refused unread.
    TempDir dir;
    const fs::path huge = dir / "huge.json";
    write_text(huge, "{}");
    fs::resize_file(huge, max_scene_file_bytes + 1);
    expect_rejected_unallocated(probe_load("", max_scene_triangles, huge), baseline, "64 MiB");
}


TEST(Limits, AbsurdSizesAreInputErrorsNamingTheKey) {
    const std::string base = R"({"objects": [{"shape": "sphere"}]})";
    struct Case {
        std::string set, key;
    };
    const Case cases[] = {
        {"image.width=32769", "image.width"},
        {"image.height=1e9", "image.height"},
        {"image.width=-1", "image.width"},
        {"image.spp=4097", "image.spp"},
        {"image.spp=5", "image.spp"},
        {"image.spp=0", "image.spp"},
        {"objects.0.segments=[65537,2]", "segments"},
        {"objects.0.segments=[4096,2048]", "segments"},
        {"objects.0.segments=[2,2]", "segments"},
        {"objects.0.radius=1e16", "radius"},
        {"objects.0.center=[1e16,0,0]", "center"},
        {"materials={\"m\":{\"shininess\":1e8}}", "shininess"},
    };
    for (const Case& c : cases) {
        LoadOptions opt;
        opt.overrides = {c.set};
        const std::string e = input_error_of([&] { scene_from_json(base, opt); });
        EXPECT_NE(e.find(c.key), std::string::npos) << c.set << ": " << e;
    }
    // width and height each allowed, their product not (2²⁶ pixels).
    LoadOptions opt;
    opt.overrides = {"image.width=32768", "image.height=4096"};
    const std::string e = input_error_of([&] { scene_from_json(base, opt); });
    EXPECT_NE(e.find("exceeds the limit"), std::string::npos) << e;
    // The largest accepted tessellation passes the check (an exact sphere
    // reads its segments but allocates none of them).
    opt.overrides = {"objects.0.segments=[2048,2048]", "objects.0.exact=true"};
    EXPECT_EQ(scene_from_json(base, opt).spheres.size(), 1u);
}

// The scene's triangles together are bounded (2²⁶ by default) before a
// tessellated sphere is made: with the limit lowered to 10 000, the third
// 64×32 sphere (at most 2·64·32 triangles each) is rejected, named, while
// exact spheres count nothing.
TEST(Limits, TotalTriangleCountIsBoundedBeforeAllocation) {
    const std::string three = R"({"objects": [{"shape": "sphere"}, {"shape": "sphere"}, {"shape": "sphere"}]})";
    LoadOptions opt;
    opt.max_triangles = 10000;
    const std::string e = input_error_of([&] { scene_from_json(three, opt); });
    EXPECT_NE(e.find("objects[2]"), std::string::npos) << e;
    EXPECT_NE(e.find("12288 triangles, more than the limit of 10000"), std::string::npos) << e;
    opt.overrides = {"objects.2.exact=true"};
    EXPECT_EQ(scene_from_json(three, opt).meshes.size(), 2u);
    // The default: 2²⁶, eight of the largest spheres.
    EXPECT_EQ(max_scene_triangles, std::size_t(8) * 2 * std::size_t(max_sphere_segments));
}

// Each sphere is within its own limit, together they are not: nine of the
// largest (2²³ triangles each, 2²⁶ for eight) are refused at the ninth
// before any is made (the first eight took 1.8 GB when the count ran
// object by object).
TEST(Limits, SpheresTogetherOverTheLimitAreRefusedBeforeAnyIsMade) {
    const ProbeResult baseline = probe_load(R"({"objects": [{"shape": "sphere", "segments": [8, 4]}]})");
    ASSERT_EQ(baseline.error, "");
    std::string nine = R"({"objects": [)";
    for (int i = 0; i < 9; ++i) nine += std::string(i ? ", " : "") + R"({"shape": "sphere", "segments": [2048, 2048]})";
    nine += "]}";
    const ProbeResult r = probe_load(nine);
    expect_rejected_unallocated(r, baseline, "objects[8]: the scene would have 75497472 triangles, more than the limit of 67108864");
}

// A mesh file is counted against the same limit right after it is read (its
// size bounds what the reader can allocate). One 14-sided polygon in a PLY
// file becomes a fan of 12 triangles: a limit of 12 takes it, 11 does not.
TEST(Limits, MeshFileWithMoreTrianglesThanTheLimitIsAnInputError) {
    TempDir dir;
    std::ostringstream ply;
    ply << "ply\nformat ascii 1.0\nelement vertex 14\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (int k = 0; k < 14; ++k) ply << std::cos(k * 2 * M_PI / 14) << " " << std::sin(k * 2 * M_PI / 14) << " 0\n";
    ply << "14";
    for (int k = 0; k < 14; ++k) ply << " " << k;
    ply << "\n";
    write_text(dir / "polygon.ply", ply.str());
    const std::string text = R"({"objects": [{"shape": "sphere", "exact": true}, {"shape": "mesh", "file": "polygon.ply"}]})";
    LoadOptions opt;
    opt.max_triangles = 12;
    const Scene s = scene_from_json(text, opt, dir.path());
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].triangles.size(), 12u);
    opt.max_triangles = 11;
    EXPECT_EQ(input_error_of([&] { scene_from_json(text, opt, dir.path()); }),
              "test.json: objects[1]: the scene would have 12 triangles, more than the limit of 11");
}

// Found by fuzzing: an override whose key or value is not UTF-8 made the
// loader throw the JSON library's own exception (exit 1, "internal error").
TEST(Limits, OverrideThatIsNotUtf8IsAnInputError) {
    for (const char* set : {"s\x98ng=flat", "shading=fl\x98t", "image.background=\xff"}) {
        LoadOptions opt;
        opt.overrides = {set};
        try {
            scene_from_json(R"({"objects": [{"shape": "sphere"}]})", opt);
            ADD_FAILURE() << "accepted";
        } catch (const InputError&) {
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not an InputError: " << e.what();
        }
    }
}

TEST(Limits, SceneFileLargerThan64MiBIsRejectedUnread) {
    TempDir dir;
    const fs::path f = dir / "huge.json";
    write_text(f, "{}");
    fs::resize_file(f, max_scene_file_bytes + 1);  // sparse: costs no disk
    const std::string e = input_error_of([&] { load_scene(f); });
    EXPECT_NE(e.find("64 MiB"), std::string::npos) << e;
}

}  // namespace
}  // namespace glanz::test
