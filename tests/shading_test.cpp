// Shading algorithms against values computed here by hand: Gouraud is the
// barycentric mix of the vertex colours, flat is the provoking vertex's
// colour, Phong with face normals is flat, unnormalised Phong is darker, Phong
// converges to the exact sphere, and Gouraud lights each vertex once. Also the
// crease angle of averaged normals.
#include "render/plan.h"
#include "scene/normals.h"
#include "shading/vertex_cache.h"
#include "test_util.h"

#include <tbb/global_control.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <optional>

namespace glanz::test {
namespace {

using glm::dvec3;

// ---- helpers ---------------------------------------------------------------

// The closest hit of a ray with a mesh, in double precision.
struct MeshHit {
    std::size_t triangle = 0;
    dvec3 b{0.0};  // barycentrics for (t.x, t.y, t.z)
    double t = 0;
};

std::optional<MeshHit> intersect_mesh(const Mesh& m, const dvec3& o, const dvec3& d) {
    std::optional<MeshHit> best;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        const uvec3 tr = m.triangles[i];
        const dvec3 a(m.positions[tr.x]), b(m.positions[tr.y]), c(m.positions[tr.z]);
        // Möller–Trumbore in double.
        const dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
        const double det = glm::dot(e1, p);
        if (std::abs(det) < 1e-15) continue;
        const dvec3 s = o - a;
        const double u = glm::dot(s, p) / det;
        const dvec3 q = glm::cross(s, e1);
        const double v = glm::dot(d, q) / det;
        const double t = glm::dot(e2, q) / det;
        if (u < 0 || v < 0 || u + v > 1 || t <= 0) continue;
        if (!best || t < best->t) best = MeshHit{i, {1 - u - v, u, v}, t};
    }
    return best;
}

double min3(const dvec3& b) { return std::min(b.x, std::min(b.y, b.z)); }

dvec3 rgb(const Color& c) { return {c.r, c.g, c.b}; }

double max_abs(const dvec3& a) { return std::max(std::abs(a.x), std::max(std::abs(a.y), std::abs(a.z))); }

// A one-triangle OBJ with a normal per vertex.
std::string triangle_obj(const vec3 p[3], const vec3 n[3]) {
    std::ostringstream s;
    for (int i = 0; i < 3; ++i) s << "v " << p[i].x << ' ' << p[i].y << ' ' << p[i].z << '\n';
    for (int i = 0; i < 3; ++i) s << "vn " << n[i].x << ' ' << n[i].y << ' ' << n[i].z << '\n';
    s << "f 1//1 2//2 3//3\n";
    return s.str();
}

// ---- crease angle ------------------------------------------------------------

// A cube with 8 shared vertices and no normals, so that the loader averages them.
constexpr const char* cube_obj = R"(v -1 -1 -1
v 1 -1 -1
v 1 1 -1
v -1 1 -1
v -1 -1 1
v 1 -1 1
v 1 1 1
v -1 1 1
f 1 4 3
f 1 3 2
f 5 6 7
f 5 7 8
f 1 5 8
f 1 8 4
f 2 3 7
f 2 7 6
f 1 2 6
f 1 6 5
f 4 8 7
f 4 7 3
)";

Mesh load_cube(const TempDir& dir, const std::string& extra) {
    write_text(dir / "cube.obj", cube_obj);
    // The eye at the world origin: the mesh keeps the file's coordinates.
    const Scene s = scene_from_json(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, -1]},
        "objects": [{"shape": "mesh", "file": "cube.obj", "normals": "average")" + extra +
                                        "}]}",
                                    {}, dir.path());
    EXPECT_EQ(s.meshes.size(), 1u);
    return s.meshes.at(0);
}

TEST(Crease, CubeBelowItsDihedralAngleGetsExactFaceNormals) {
    TempDir dir;
    for (const char* w : {"uniform", "area", "angle"}) {
        const Mesh m = load_cube(dir, std::string(R"(, "crease": 60, "weighting": ")") + w + "\"");
        ASSERT_EQ(m.triangles.size(), 12u);
        // Each corner is split into one vertex per face: 6 faces × 4 corners.
        EXPECT_EQ(m.positions.size(), 24u) << w;
        for (const uvec3& t : m.triangles) {
            const vec3 fn = glm::normalize(face_normal_raw(m, t));
            for (int k = 0; k < 3; ++k) EXPECT_EQ(m.normals[t[k]], fn) << w;
        }
    }
}

TEST(Crease, CubeAt180OrWithoutCreaseAveragesTheThreeFaces) {
    TempDir dir;
    // Angle weighting gives each face 90° at every corner whichever diagonal
    // splits it, so the corner normal is exactly along (±1, ±1, ±1).
    for (const char* extra : {"", R"(, "crease": 180)"}) {
        const Mesh m = load_cube(dir, extra);
        ASSERT_EQ(m.positions.size(), 8u) << extra;
        for (std::size_t i = 0; i < 8; ++i) {
            const vec3 want = glm::normalize(glm::sign(m.positions[i]));
            EXPECT_LT(glm::length(m.normals[i] - want), 1e-6f) << extra << " vertex " << i;
        }
    }
}

TEST(Crease, SmoothSphereStaysSmoothAndACoarseOneSplits) {
    // 32×16: neighbouring faces differ by at most ~11°, so a crease of 30°
    // changes nothing, bit for bit.
    const std::string sphere = R"({"objects": [{"shape": "sphere", "segments": [32, 16], "normals": "average")";
    const Scene plain = scene_from_json(sphere + "}]}");
    const Scene creased = scene_from_json(sphere + R"(, "crease": 30}]})");
    EXPECT_EQ(creased.meshes[0].positions.size(), plain.meshes[0].positions.size());
    EXPECT_EQ(creased.meshes[0].normals, plain.meshes[0].normals);
    EXPECT_EQ(creased.meshes[0].triangles, plain.meshes[0].triangles);
    // 4×2 (an octahedron): faces meet at 109.5° (dihedral 70.5°): split into face normals.
    const Scene coarse = scene_from_json(R"({"objects": [{"shape": "sphere", "segments": [4, 2], "normals": "average",
        "crease": 30}]})");
    const Mesh& m = coarse.meshes[0];
    EXPECT_EQ(m.positions.size(), 3 * m.triangles.size());
    for (const uvec3& t : m.triangles) {
        const vec3 fn = glm::normalize(face_normal_raw(m, t));
        for (int k = 0; k < 3; ++k) EXPECT_LT(glm::length(m.normals[t[k]] - fn), 1e-6f);
    }
}

TEST(Crease, ZeroSumFallsBackToTheFaceNormal) {
    // Three fins around the z axis share the axis edge; their unit normals
    // (1, 0, 0), (−½, ±√3/2, 0) sum to zero exactly at the shared vertices.
    const float s = std::sqrt(3.f) / 2;
    Mesh m;
    m.positions = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0.5f}, {-s, -0.5f, 0.5f}, {s, -0.5f, 0.5f}};
    m.triangles = {{0, 2, 1}, {0, 3, 1}, {0, 4, 1}};
    for (NormalWeighting w : {NormalWeighting::uniform, NormalWeighting::area, NormalWeighting::angle}) {
        Mesh c = m;
        average_normals(c, w, 150);  // 120° apart: every fin is within the crease of the others
        ASSERT_EQ(c.triangles.size(), 3u);
        for (const uvec3& t : c.triangles) {
            const vec3 fn = glm::normalize(face_normal_raw(c, t));
            for (int k = 0; k < 3; ++k) EXPECT_LT(glm::length(c.normals[t[k]] - fn), 1e-6f);
        }
        EXPECT_EQ(c.positions.size(), 5u + 4u);  // both axis vertices split into three
        // Without a crease a vertex has one normal: its first face's.
        Mesh d = m;
        average_normals(d, w);
        EXPECT_EQ(d.positions.size(), 5u);
        EXPECT_LT(glm::length(d.normals[0] - glm::normalize(face_normal_raw(d, d.triangles[0]))), 1e-6f);
    }
}

TEST(Crease, BadValuesAreInputErrors) {
    auto load = [](const std::string& obj) {
        return input_error_of([&] { scene_from_json(R"({"objects": [{"shape": "sphere", )" + obj + "}]}"); });
    };
    EXPECT_NE(load(R"("normals": "average", "crease": 0)").find("objects[0].crease"), std::string::npos);
    EXPECT_NE(load(R"("normals": "average", "crease": 181)").find("objects[0].crease"), std::string::npos);
    EXPECT_NE(load(R"("normals": "face", "crease": 45)").find("averaged normals only"), std::string::npos);
    const Scene s = scene_from_json(R"({"objects": [{"shape": "sphere", "crease": 45}]})");
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("crease is unused"), std::string::npos);
}

// ---- Gouraud: the barycentric mix of the vertex colours -------------------------

// A triangle tilted in depth (so the two interpolations differ) with a
// different normal at each vertex, under a directional light and ambient.
struct GouraudSetup {
    TempDir dir;
    Scene scene;
    dvec3 l = glm::normalize(dvec3(0.3, 0.4, 1));
    dvec3 rd{0.9, 0.6, 0.3};
    double ia = 0.1, intensity = 0.8;

    explicit GouraudSetup(const std::string& shading) {
        const vec3 p[3] = {{-1, -1, 0}, {1.2f, -0.8f, -3}, {0, 1, -1}};
        const vec3 n[3] = {{0, 0, 1}, {0.8f, 0, 0.6f}, {-0.3f, 0.9f, 0.3f}};
        write_text(dir / "tri.obj", triangle_obj(p, n));
        scene = scene_from_json(R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, -1], "fovy": 60},
            "image": {"width": 96, "height": 80}, "output": {"aovs": ["object"]},
            "shading": )" + shading + R"(, "materials": {"m": {"diffuse": [0.9, 0.6, 0.3]}},
            "objects": [{"shape": "mesh", "file": "tri.obj", "material": "m"}],
            "lights": [{"type": "ambient", "intensity": 0.1},
                       {"type": "directional", "direction": [-0.3, -0.4, -1], "intensity": 0.8}]})",
                                {}, dir.path());
    }
    // ra·Ia + rd·max(0, n·l)·I with ra = rd; all below 1, so clamping is moot.
    dvec3 vertex_color(unsigned v) const {
        const dvec3 nv = glm::normalize(dvec3(scene.meshes[0].normals[v]));
        return rd * ia + rd * std::max(0.0, glm::dot(nv, l)) * intensity;
    }
};

TEST(Gouraud, PerspectiveInterpolationIsTheMixWithTheHitsBarycentrics) {
    GouraudSetup g(R"("gouraud")");
    const Mesh& m = g.scene.meshes[0];
    const uvec3 t = m.triangles[0];
    const Film f = render_scene(g.scene);
    int checked = 0;
    double worst = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const GlRay r = gl_ray(g.scene.camera, f.width, f.height, x + 0.5, y + 0.5);
            const auto hit = intersect_mesh(m, r.origin, r.dir);
            if (!hit || min3(hit->b) < 1e-4) continue;  // away from the edges, where coverage may differ
            ASSERT_EQ(f.object[f.index(x, y)], 0.f) << x << "," << y;
            const dvec3 want = hit->b.x * g.vertex_color(t.x) + hit->b.y * g.vertex_color(t.y) + hit->b.z * g.vertex_color(t.z);
            worst = std::max(worst, max_abs(rgb(f.color[f.index(x, y)]) - want));
            ++checked;
        }
    EXPECT_GT(checked, 500);
    EXPECT_LT(worst, 2e-6);
}

TEST(Gouraud, ScreenInterpolationIsTheMixWithTheProjectedBarycentrics) {
    GouraudSetup g(R"({"algorithm": "gouraud", "interpolation": "screen"})");
    const Mesh& m = g.scene.meshes[0];
    const uvec3 t = m.triangles[0];
    const Camera& c = g.scene.camera;
    const Film f = render_scene(g.scene);
    // Window coordinates of the vertices as OpenGL computes them, row 0 at the top.
    const glm::dmat4 view = glm::lookAt(dvec3(c.eye), dvec3(c.target), dvec3(c.up));
    const glm::dmat4 proj = glm::perspective(glm::radians(double(c.fovy)), double(f.width) / f.height, 0.1, 100.0);
    glm::dvec2 w[3];
    for (int k = 0; k < 3; ++k) {
        const dvec3 p = glm::project(dvec3(m.positions[t[k]]), view, proj, glm::dvec4(0, 0, f.width, f.height));
        w[k] = {p.x, f.height - p.y};
    }
    const double area = (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[2].x - w[0].x) * (w[1].y - w[0].y);
    int checked = 0;
    double worst = 0, largest_gap = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const double px = x + 0.5, py = y + 0.5;
            const double b1 = ((px - w[0].x) * (w[2].y - w[0].y) - (w[2].x - w[0].x) * (py - w[0].y)) / area;
            const double b2 = ((w[1].x - w[0].x) * (py - w[0].y) - (px - w[0].x) * (w[1].y - w[0].y)) / area;
            const dvec3 b(1 - b1 - b2, b1, b2);
            if (min3(b) < 1e-4) continue;
            ASSERT_EQ(f.object[f.index(x, y)], 0.f) << x << "," << y;
            const dvec3 want = b.x * g.vertex_color(t.x) + b.y * g.vertex_color(t.y) + b.z * g.vertex_color(t.z);
            worst = std::max(worst, max_abs(rgb(f.color[f.index(x, y)]) - want));
            // How far this is from the perspective-correct mix: the test must tell them apart.
            const GlRay r = gl_ray(c, f.width, f.height, px, py);
            if (const auto hit = intersect_mesh(m, r.origin, r.dir)) {
                const dvec3 persp = hit->b.x * g.vertex_color(t.x) + hit->b.y * g.vertex_color(t.y) + hit->b.z * g.vertex_color(t.z);
                largest_gap = std::max(largest_gap, max_abs(persp - want));
            }
            ++checked;
        }
    EXPECT_GT(checked, 500);
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(largest_gap, 0.01);
}

// ---- flat: the provoking vertex's colour ----------------------------------------

// The full model at a vertex, computed here: ambient plus a point light with
// inverse-square falloff, Blinn-Phong highlight, local viewer, clamped to [0, 1].
dvec3 point_light_model(const dvec3& p, const dvec3& n, const dvec3& eye) {
    const dvec3 light(2, 3, 4), rd(0.7, 0.5, 0.2), rs(0.4);
    const double ia = 0.05, intensity = 30, q = 40;
    const dvec3 to_l = light - p;
    const dvec3 l = glm::normalize(to_l), e = glm::normalize(eye - p);
    const double ndotl = glm::dot(n, l);
    dvec3 c = rd * ia;
    if (ndotl > 0) {
        const dvec3 h = glm::normalize(l + e);
        c += (rd * ndotl + rs * std::pow(std::max(0.0, glm::dot(n, h)), q)) * intensity / glm::dot(to_l, to_l);
    }
    return glm::clamp(c, 0.0, 1.0);
}

Film render_flat(const std::string& flat_at, Scene& scene) {
    scene = scene_from_json(R"({"camera": {"eye": [0.5, 1, 4], "target": [0, 0, 0], "fovy": 45},
        "image": {"width": 40, "height": 40}, "output": {"aovs": ["object"]},
        "shading": {"algorithm": "flat", "flat_at": ")" + flat_at + R"("},
        "materials": {"m": {"diffuse": [0.7, 0.5, 0.2], "specular": 0.4, "shininess": 40, "highlight": "blinn"}},
        "objects": [{"shape": "sphere", "segments": [10, 6], "material": "m"}],
        "lights": [{"type": "ambient", "intensity": 0.05},
                   {"type": "point", "position": [2, 3, 4], "intensity": 30}]})");
    return render_scene(scene);
}

TEST(Flat, EachTriangleTakesItsProvokingVertexsModel) {
    int differ = 0;
    for (const char* which : {"last", "first"}) {
        Scene s;
        const Film f = render_flat(which, s);
        const Mesh& m = s.meshes[0];
        const dvec3 eye(world_camera(s).eye);  // the model's light is in world coordinates
        int checked = 0;
        double worst = 0;
        for (int y = 0; y < f.height; ++y)
            for (int x = 0; x < f.width; ++x) {
                const GlRay r = gl_ray(s.camera, f.width, f.height, x + 0.5, y + 0.5);
                const auto hit = intersect_mesh(m, r.origin, r.dir);
                if (!hit || min3(hit->b) < 1e-4) continue;
                const uvec3 t = m.triangles[hit->triangle];
                const unsigned v = std::string(which) == "last" ? t.z : t.x;
                const dvec3 want = point_light_model(dvec3(to_world(s, m.positions[v])), dvec3(m.normals[v]), eye);
                worst = std::max(worst, max_abs(rgb(f.color[f.index(x, y)]) - want));
                const unsigned other = std::string(which) == "last" ? t.x : t.z;
                if (max_abs(point_light_model(dvec3(to_world(s, m.positions[other])), dvec3(m.normals[other]), eye) - want) > 0.01)
                    ++differ;
                ++checked;
            }
        EXPECT_GT(checked, 400) << which;
        EXPECT_LT(worst, 2e-6) << which;
    }
    EXPECT_GT(differ, 100);  // the two conventions give visibly different images
}

// ---- Phong with face normals = flat at the centroid ---------------------------------

TEST(Phong, FaceNormalsUnderADirectionalLightAndOrthographicViewAreFlat) {
    // n, l and e are the same all over a face, so the per-pixel model is the
    // centroid's: Phong and flat-at-centroid must agree to rounding. The
    // shininess is low because the exponent multiplies the relative rounding
    // of n·r (a few 1e-7) into the result.
    const std::string base = R"({"camera": {"type": "orthographic", "eye": [1, 2, 5], "target": [0, 0, 0], "height": 2.6},
        "image": {"width": 48, "height": 48}, "output": {"aovs": ["object"]},
        "materials": {"m": {"diffuse": [0.6, 0.7, 0.8], "specular": 0.5, "shininess": 4}},
        "objects": [{"shape": "sphere", "segments": [12, 6], "normals": "face", "material": "m"}],
        "lights": [{"type": "ambient", "intensity": 0.1},
                   {"type": "directional", "direction": [-1, -2, -1.5], "intensity": 0.9, "shadows": false}],
        "shading": )";
    const Film phong = render_scene(scene_from_json(base + R"("phong"})"));
    const Film flat = render_scene(scene_from_json(base + R"({"algorithm": "flat", "flat_at": "centroid"}})"));
    int hits = 0;
    double worst = 0, brightest = 0;
    for (std::size_t i = 0; i < phong.color.size(); ++i) {
        if (phong.object[i] < 0 || flat.object[i] < 0) continue;
        ++hits;
        worst = std::max(worst, max_abs(rgb(phong.color[i]) - rgb(flat.color[i])));
        brightest = std::max(brightest, double(max_channel(phong.color[i])));
    }
    EXPECT_GT(hits, 1000);
    EXPECT_GT(brightest, 0.5);  // lit, highlights included
    EXPECT_LE(worst, 1e-6);
}

// ---- Phong without renormalisation ---------------------------------------------------

TEST(Phong, UnnormalisedNormalsDarkenEverywhereButAtTheVertices) {
    // A 3×3-vertex grid over [−1, 1]² in z = 0 with a dome of normals, seen
    // head-on by an orthographic camera whose pixel centres fall on a
    // 0.125 grid (pixel 8 is x = 0, the centre vertex). Light along +z, no
    // ambient, rd = 1: the pixel is n_z of the interpolated normal, which
    // without renormalisation is the normalised value times its length (< 1
    // between vertices whose normals differ).
    TempDir dir;
    std::ostringstream obj;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            const float x = float(i - 1), y = float(j - 1);
            const vec3 n = glm::normalize(vec3(0.5f * x, 0.5f * y, 1));
            obj << "v " << x << ' ' << y << " 0\nvn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
        }
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const int a = 1 + j * 3 + i, b = a + 1, c = a + 4, d = a + 3;
            obj << "f " << a << "//" << a << ' ' << b << "//" << b << ' ' << c << "//" << c << '\n';
            obj << "f " << a << "//" << a << ' ' << c << "//" << c << ' ' << d << "//" << d << '\n';
        }
    write_text(dir / "grid.obj", obj.str());
    auto scene = [&](const char* normalize) {
        return scene_from_json(R"({"camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.125},
            "image": {"width": 17, "height": 17}, "output": {"aovs": ["object"]},
            "shading": {"algorithm": "phong", "normalize": )" + std::string(normalize) + R"(},
            "materials": {"m": {"diffuse": 1, "ambient": 0}},
            "objects": [{"shape": "mesh", "file": "grid.obj", "material": "m"}],
            "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 1}]})",
                               {}, dir.path());
    };
    const Scene on_scene = scene("true");
    const Film on = render_scene(on_scene), off = render_scene(scene("false"));
    const Mesh& m = on_scene.meshes[0];
    int interior = 0;
    for (int y = 0; y < 17; ++y)
        for (int x = 0; x < 17; ++x) {
            const std::size_t i = on.index(x, y);
            if (on.object[i] < 0) continue;
            const dvec3 o(-1 + 0.125 * x, 1 - 0.125 * y, 5);
            const auto hit = intersect_mesh(m, o, dvec3(0, 0, -1));
            ASSERT_TRUE(hit) << x << "," << y;
            const uvec3 t = m.triangles[hit->triangle];
            const dvec3 n = hit->b.x * dvec3(m.normals[t.x]) + hit->b.y * dvec3(m.normals[t.y]) + hit->b.z * dvec3(m.normals[t.z]);
            EXPECT_NEAR(on.color[i].g, glm::normalize(n).z, 2e-6) << x << "," << y;
            EXPECT_NEAR(off.color[i].g, n.z, 2e-6) << x << "," << y;
            if (x == 8 && y == 8) {
                EXPECT_NEAR(off.color[i].g, on.color[i].g, 1e-6);  // the centre vertex: nothing to shorten
                EXPECT_NEAR(on.color[i].g, 1.0, 1e-6);
            } else if (std::abs(x - 8) < 8 && std::abs(y - 8) < 8) {
                // Between vertices the interpolated normal is shorter by at
                // least this much here (the smallest gap on this grid).
                EXPECT_LT(off.color[i].g, on.color[i].g - 1e-4) << x << "," << y;
                ++interior;
            }
        }
    EXPECT_EQ(interior, 15 * 15 - 1);
}

// ---- Phong converges to the exact sphere -------------------------------------------

TEST(Phong, ErrorAgainstTheExactSphereFallsWithTessellation) {
    auto sphere = [](const std::string& extra) {
        return render_scene(scene_from_json(R"({"camera": {"eye": [0, 0, 3.2], "target": [0, 0, 0], "fovy": 45},
            "image": {"width": 64, "height": 64}, "output": {"aovs": ["object"]},
            "materials": {"m": {"diffuse": [0.7, 0.4, 0.3], "specular": 0.6, "shininess": 60}},
            "objects": [{"shape": "sphere", "material": "m", )" + extra + R"(}],
            "lights": [{"type": "ambient", "intensity": 0.05}, {"type": "point", "position": [2, 2, 3], "intensity": 14}]})"));
    };
    const Film exact = sphere(R"("exact": true)");
    double previous = 1e30;
    std::vector<double> errors;
    for (int s : {8, 16, 32, 64}) {
        const Film f = sphere(R"("segments": [)" + std::to_string(s) + ", " + std::to_string(s / 2) + "]");
        double sum = 0;
        int n = 0;
        for (std::size_t i = 0; i < f.color.size(); ++i) {
            if (f.object[i] < 0 || exact.object[i] < 0) continue;
            const dvec3 d = rgb(f.color[i]) - rgb(exact.color[i]);
            sum += glm::dot(d, d) / 3;
            ++n;
        }
        ASSERT_GT(n, 1500);
        const double rmse = std::sqrt(sum / n);
        errors.push_back(rmse);
        EXPECT_LT(rmse, previous) << "segments " << s;
        previous = rmse;
    }
    // Normal interpolation error is O(h²): each doubling should cut the error
    // well beyond a factor of 2 overall.
    EXPECT_LT(errors.back(), errors.front() / 8) << errors.front() << " → " << errors.back();
}

// ---- Gouraud lights each vertex once --------------------------------------------------

TEST(Gouraud, LightsEachNeededVertexOncePerFrame) {
    auto sphere = [](int size, int spp, bool two_sided) {
        return scene_from_json(R"({"image": {"width": )" + std::to_string(size) + R"(, "height": )" +
                               std::to_string(size) + R"(, "spp": )" + std::to_string(spp) +
                               R"(}, "shading": "gouraud", "camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
            "objects": [{"shape": "sphere", "segments": [16, 8], "two_sided": )" +
                               (two_sided ? "true" : "false") + R"(}],
            "lights": [{"type": "point", "position": [1, 2, 3], "intensity": 10}]})");
    };
    ASSERT_EQ(vertex_count(sphere(16, 1, true)), 16u * 7 + 2);
    std::uint64_t previous = 0;
    for (const auto& [size, spp] : {std::pair{16, 1}, std::pair{40, 4}, std::pair{64, 9}}) {
        RenderStats one, two;
        render_scene(sphere(size, spp, false), &one);
        render_scene(sphere(size, spp, true), &two);
        // At most once per vertex, though thousands of pixels read each one.
        EXPECT_LE(one.vertex_evaluations, vertex_count(sphere(size, spp, false))) << size;
        EXPECT_GT(one.vertex_evaluations, 0u);
        // A closed sphere seen from outside never shows a back face, so a
        // two-sided one lights no back side: only what the image needs.
        EXPECT_EQ(two.vertex_evaluations, one.vertex_evaluations) << size;
        // The visible half needs about half the vertices; more pixels reach
        // more of the small triangles near the outline, never fewer.
        EXPECT_LT(one.vertex_evaluations, vertex_count(sphere(size, spp, false)) * 3 / 4) << size;
        EXPECT_GE(one.vertex_evaluations, previous);
        previous = one.vertex_evaluations;
    }
    // A quad that fills the view: its 4 vertices, each lit once, at 1 or 2 threads.
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        RenderStats st;
        render_scene(scene_from_json(R"({"image": {"width": 48, "height": 48, "spp": 4}, "shading": "gouraud",
            "camera": {"eye": [0, 0, 2], "target": [0, 0, 0]},
            "objects": [{"shape": "quad", "corner": [-3, -3, 0], "edge1": [6, 0, 0], "edge2": [0, 6, 0]}],
            "lights": [{"type": "point", "position": [1, 2, 3], "intensity": 10}]})"),
                     &st);
        EXPECT_EQ(st.vertex_evaluations, 4u) << threads;
    }
    // Phong lights pixels, not vertices.
    RenderStats stats;
    render_scene(scene_from_json(R"({"image": {"width": 16, "height": 16}, "objects": [{"shape": "sphere"}],
        "lights": [{"type": "point", "position": [1, 2, 3]}]})"),
                 &stats);
    EXPECT_EQ(stats.vertex_evaluations, 0u);
}

// The cache lights up to a packet's width of vertices in one evaluation of
// the model; each lane must give what that vertex gives lit alone, or the
// image would depend on which pixels asked for which vertices first.
TEST(Gouraud, VerticesLitTogetherEqualVerticesLitAlone) {
    const Scene scene = scene_from_json(R"({"image": {"width": 32, "height": 32}, "shading": "gouraud",
        "camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
        "materials": {"m": {"diffuse": [0.7, 0.5, 0.3], "specular": 0.6, "shininess": 30}},
        "objects": [{"shape": "sphere", "segments": [12, 6], "material": "m"}],
        "lights": [{"type": "ambient", "intensity": 0.1},
                   {"type": "point", "position": [1, 2, 3], "intensity": 10},
                   {"type": "directional", "direction": [-1, -0.5, -1], "intensity": 0.5}]})");
    const Plan plan = make_plan(scene);
    LightingContext ctx;
    ctx.lights = scene.lights;
    ctx.ambient = plan.ambient;
    ctx.specular = plan.specular;
    const CameraFrame camera = make_camera_frame(scene.camera, scene.image.width, scene.image.height);
    const VertexCacheOptions options{true, false, true};
    VertexCache alone(scene, ctx, camera, options), together(scene, ctx, camera, options);
    const unsigned n = unsigned(scene.meshes[0].positions.size());
    ASSERT_GT(n, 2u * packet_width);
    // Together: every vertex in one call, in an order that puts each in
    // another lane than its index would, with repeats.
    std::vector<unsigned> order;
    for (unsigned k = 0; k < n; ++k) order.push_back((k * 7 + 3) % n);
    order.push_back(order[5]);
    together.light_vertices(0, order.data(), int(order.size()), false);
    EXPECT_EQ(together.evaluations(), n);
    const Color* batch = together.colors(0, false);
    for (int side = 0; side < 2; ++side)
        for (unsigned v = 0; v < n; ++v) {
            if (side == 1) together.light_vertices(0, &v, 1, true);
            const Color& one = alone.color(0, v, side == 1);
            const Color& many = side == 0 ? batch[v] : together.colors(0, true)[v];
            EXPECT_EQ(one.r, many.r) << v;
            EXPECT_EQ(one.g, many.g) << v;
            EXPECT_EQ(one.b, many.b) << v;
            for (std::size_t j = 0; j < scene.lights.size(); ++j) {
                const Color a = alone.share(0, v, side == 1, j), b = together.share(0, v, side == 1, j);
                EXPECT_EQ(a.r, b.r) << v << " light " << j;
                EXPECT_EQ(a.g, b.g) << v << " light " << j;
                EXPECT_EQ(a.b, b.b) << v << " light " << j;
            }
        }
    // Some vertices face the point light with a highlight: real values.
    float brightest = 0;
    for (unsigned v = 0; v < n; ++v) brightest = std::max(brightest, batch[v].r);
    EXPECT_GT(brightest, 0.5f);
    EXPECT_EQ(together.evaluations(), 2u * n);
}

// A Gouraud box standing on a floor, with vertex_shadows: the bottom
// corners of its faces lie on the floor, and a shadow ray from the corner
// itself met the floor at t = 0 (scene/vertex_shadow_starts.h). With the
// light above, every pixel of the face towards the camera lies between its
// four corners' unshadowed closed forms (before, its bottom corners counted
// as shadowed and the face darkened towards them: 1066 failed checks); with
// the light below the floor, the floor shadows all four and the face is
// black.
TEST(Gouraud, VertexShadowsOfABoxOnAFloorAreThoseOfItsFaces) {
    for (const double light_y : {3.0, -3.0}) {
        SCOPED_TRACE(light_y);
        Json j = Json::parse(R"({"image": {"width": 64, "height": 64},
            "camera": {"type": "orthographic", "eye": [0, 0.5, 5], "target": [0, 0.5, 0], "height": 1.2},
            "materials": {"m": {"diffuse": 0.8}},
            "objects": [
              {"shape": "box", "min": [-0.5, 0, -0.5], "max": [0.5, 1, 0.5], "material": "m",
               "shading": {"algorithm": "gouraud", "vertex_shadows": true}},
              {"shape": "quad", "corner": [-5, 0, 5], "edge1": [10, 0, 0], "edge2": [0, 0, -10], "material": "m",
               "two_sided": false}]})");
        j["lights"] = {{{"type", "point"}, {"position", {0.3, light_y, 2}}, {"intensity", 10}}};
        const Film f = render_scene(scene_from_json(j.dump()));
        const dvec3 L(0.3, light_y, 2);
        double lo = 1e30, hi = 0;
        for (double x : {-0.5, 0.5})
            for (double y : {0.0, 1.0}) {
                const dvec3 v = L - dvec3(x, y, 0.5);
                const double d = glm::length(v), lit = 0.8 * 10 * (v.z / d) / (d * d);
                lo = std::min(lo, lit);
                hi = std::max(hi, lit);
            }
        ASSERT_GT(lo, 0.1);
        int checked = 0;
        for (int py = 0; py < f.height; ++py)
            for (int px = 0; px < f.width; ++px) {
                const double x = (px + 0.5 - 32) / 64 * 1.2, y = 0.5 + (32 - py - 0.5) / 64 * 1.2;
                if (std::abs(x) > 0.48 || y < 0.02 || y > 0.98) continue;  // the face, away from its edges
                const float c = f.color[f.index(px, py)].r;
                ++checked;
                if (light_y > 0) {
                    EXPECT_GE(c, lo * (1 - 1e-5)) << px << "," << py;
                    EXPECT_LE(c, hi * (1 + 1e-5)) << px << "," << py;
                } else {
                    EXPECT_EQ(c, 0.f) << px << "," << py;
                }
            }
        EXPECT_GT(checked, 2000);
    }
}

}  // namespace
}  // namespace glanz::test
