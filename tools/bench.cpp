// bench: how close glanz's render comes to raw Embree on the same rays.
//
// The scene is scenes/bench_sphere_plane.json (a tessellated sphere on a
// plane, one point light with shadows, Phong shading, 1 spp). For each image
// size it times glanz::render() and then a minimal loop that calls Embree
// directly: the same camera rays (glanz's camera_ray), and for each hit the
// same shadow ray glanz builds (same hit point, same offset, same skip rule),
// with no shading at all. The raw loop runs per ray, in 8-wide and in 16-wide
// packets, parallelised as glanz is (TBB over 16×16 tiles, FTZ/DAZ in every
// worker). The ratio raw/glanz says how much of raw speed glanz keeps. A
// minimal loop (raw_minimal: the plain ceiling, without glanz's shadow-ray
// construction) gets its own ratio.
//
//   bench [--runs N] [--threads T] [--size WxH]... [--scene FILE] [--csv FILE]
//         [--shadow-rule glanz|ng]
#include "accel/accel.h"
#include "core/error.h"
#include "core/fp_mode.h"
#include "core/hit_point.h"
#include "scene/camera.h"
#include "render/plan.h"
#include "render/render.h"
#include "scene/load_scene.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace glanz;

constexpr float inf = std::numeric_limits<float>::infinity();

// Which hits get a shadow ray.
enum class ShadowRule {
    glanz,  // as glanz: n·l > 0 with the interpolated normal and ng·l > 0
    ng,     // every hit whose geometric normal (viewer side) faces the light
};

struct Counts {
    std::uint64_t primary = 0, shadow = 0, blocked = 0;
};

// What the raw loop needs of the scene, flattened once.
struct RawScene {
    RTCScene scene = nullptr;
    const Scene* src = nullptr;
    const Accel* accel = nullptr;
    CameraFrame camera;
    vec3 light{0.f};
    ShadowRule rule = ShadowRule::glanz;
};

// The shadow ray glanz traces from a hit on a mesh, or false where glanz
// traces none. This mirrors shade_point_on_mesh + eval_lighting for a point
// light: the barycentric point and its error bound, the viewer-side normals,
// the origin moved into the triangle and offset, and tfar just short of the
// light.
bool shadow_ray(const RawScene& rs, unsigned geom_id, unsigned prim_id, float u, float v, const vec3& o,
                const vec3& d, vec3& org, vec3& dir, float& tfar) {
    const Mesh& m = rs.src->meshes[rs.accel->geometry(geom_id).index];
    const uvec3 t = m.triangles[prim_id];
    const vec3& v0 = m.positions[t.x];
    const vec3& v1 = m.positions[t.y];
    const vec3& v2 = m.positions[t.z];
    const float b0 = 1.f - u - v;
    HitPoint hp = barycentric_hit_point(v0, v1, v2, u, v);
    if (is_wide(v0, v1, v2, hp.p, o)) hp = plane_hit_point(triangle_plane(v0, v1, v2), hp, o, d);
    const vec3 p = hp.p, p_error = hp.p_error;
    vec3 ng = normalize_or(glm::cross(v1 - v0, v2 - v0), -glm::normalize(d));
    vec3 n = normalize_or(b0 * m.normals[t.x] + u * m.normals[t.y] + v * m.normals[t.z], ng);
    const vec3 e = normalize_or(-d, vec3(0, 0, 1));
    if (m.two_sided && glm::dot(ng, e) < 0) {
        ng = -ng;
        n = -n;
    }
    const vec3 to_light = rs.light - p;
    const float dist = std::sqrt(glm::dot(to_light, to_light));
    const vec3 l = to_light / dist;
    if (!(glm::dot(ng, l) > 0)) return false;
    if (rs.rule == ShadowRule::glanz && !(glm::dot(n, l) > 0)) return false;
    org = offset_ray_origin(into_triangle(p, p_error, v0, v1, v2), p_error, ng, l);
    dir = l;
    tfar = glm::length(p + l * dist - org) * (1 - 1e-6f);
    return true;
}

RTCIntersectContext coherent_context() {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    return ctx;
}

// Runs body(tx, ty, counts) over all tiles as glanz does, and sums the counts.
Counts for_tiles(const RawScene& rs, const std::function<void(int, int, Counts&)>& body) {
    const int tiles_x = (rs.camera.width + tile_size - 1) / tile_size;
    const int tiles_y = (rs.camera.height + tile_size - 1) / tile_size;
    std::atomic<std::uint64_t> primary{0}, shadow{0}, blocked{0};
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<int>& r) {
        const RenderFpMode fp_mode;
        Counts c;
        for (int t = r.begin(); t != r.end(); ++t) body(t % tiles_x, t / tiles_x, c);
        primary += c.primary;
        shadow += c.shadow;
        blocked += c.blocked;
    });
    return {primary, shadow, blocked};
}

// ---- one ray at a time ------------------------------------------------------

Counts raw_single(const RawScene& rs) {
    return for_tiles(rs, [&](int tx, int ty, Counts& c) {
        RTCIntersectContext ctx = coherent_context();
        const int x0 = tx * tile_size, y0 = ty * tile_size;
        const int x1 = std::min(x0 + tile_size, rs.camera.width), y1 = std::min(y0 + tile_size, rs.camera.height);
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                vec3 o, d;
                camera_ray(rs.camera, x + 0.5f, y + 0.5f, o, d);
                RTCRayHit rh;
                rh.ray.org_x = o.x; rh.ray.org_y = o.y; rh.ray.org_z = o.z; rh.ray.tnear = 0;
                rh.ray.dir_x = d.x; rh.ray.dir_y = d.y; rh.ray.dir_z = d.z; rh.ray.time = 0;
                rh.ray.tfar = inf; rh.ray.mask = ~0u; rh.ray.id = 0; rh.ray.flags = 0;
                rh.hit.geomID = rh.hit.primID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(rs.scene, &ctx, &rh);
                ++c.primary;
                if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
                vec3 so, sd;
                float tfar;
                if (!shadow_ray(rs, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, o, d, so, sd, tfar)) continue;
                RTCRay r;
                r.org_x = so.x; r.org_y = so.y; r.org_z = so.z; r.tnear = 0;
                r.dir_x = sd.x; r.dir_y = sd.y; r.dir_z = sd.z; r.time = 0;
                r.tfar = tfar; r.mask = ~0u; r.id = 0; r.flags = 0;
                rtcOccluded1(rs.scene, &ctx, &r);
                ++c.shadow;
                if (r.tfar < 0) ++c.blocked;
            }
        }
    });
}

// ---- packets of W = BW×BH neighbouring pixels ----------------------------------

template <int W> struct Packet;
template <> struct Packet<8> {
    using RayHit = RTCRayHit8;
    using Ray = RTCRay8;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* rh) { rtcIntersect8(valid, s, c, rh); }
    static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded8(valid, s, c, r); }
};
template <> struct Packet<16> {
    using RayHit = RTCRayHit16;
    using Ray = RTCRay16;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* rh) { rtcIntersect16(valid, s, c, rh); }
    static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded16(valid, s, c, r); }
};

template <class R>
void set_lane(R& r, int i, const vec3& o, const vec3& d, float tfar) {
    r.org_x[i] = o.x; r.org_y[i] = o.y; r.org_z[i] = o.z; r.tnear[i] = 0;
    r.dir_x[i] = d.x; r.dir_y[i] = d.y; r.dir_z[i] = d.z; r.time[i] = 0;
    r.tfar[i] = tfar; r.mask[i] = ~0u; r.id[i] = unsigned(i); r.flags[i] = 0;
}

template <int W, int BW>
Counts raw_packets(const RawScene& rs) {
    constexpr int BH = W / BW;
    using P = Packet<W>;
    return for_tiles(rs, [&](int tx, int ty, Counts& c) {
        RTCIntersectContext ctx = coherent_context();
        const int x0 = tx * tile_size, y0 = ty * tile_size;
        const int x1 = std::min(x0 + tile_size, rs.camera.width), y1 = std::min(y0 + tile_size, rs.camera.height);
        for (int by = y0; by < y1; by += BH) {
            for (int bx = x0; bx < x1; bx += BW) {
                alignas(64) typename P::RayHit rh;
                alignas(64) int valid[W];
                for (int i = 0; i < W; ++i) {
                    const int x = bx + i % BW, y = by + i / BW;
                    valid[i] = (x < x1 && y < y1) ? -1 : 0;
                    vec3 o(0.f), d(0, 0, 1);
                    if (valid[i]) {
                        camera_ray(rs.camera, x + 0.5f, y + 0.5f, o, d);
                        ++c.primary;
                    }
                    set_lane(rh.ray, i, o, d, valid[i] ? inf : 0.f);
                    rh.hit.geomID[i] = rh.hit.primID[i] = rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
                }
                P::intersect(valid, rs.scene, &ctx, &rh);

                alignas(64) typename P::Ray sr;
                alignas(64) int svalid[W];
                bool any = false;
                for (int i = 0; i < W; ++i) {
                    svalid[i] = 0;
                    vec3 so(0.f), sd(0, 0, 1);
                    float tfar = 0;
                    if (valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
                        const vec3 o(rh.ray.org_x[i], rh.ray.org_y[i], rh.ray.org_z[i]);
                        const vec3 d(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
                        if (shadow_ray(rs, rh.hit.geomID[i], rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i], o, d, so, sd,
                                       tfar)) {
                            svalid[i] = -1;
                            any = true;
                        }
                    }
                    set_lane(sr, i, so, sd, svalid[i] ? tfar : 0.f);
                }
                if (!any) continue;
                P::occluded(svalid, rs.scene, &ctx, &sr);
                for (int i = 0; i < W; ++i) {
                    if (!svalid[i]) continue;
                    ++c.shadow;
                    if (sr.tfar[i] < 0) ++c.blocked;
                }
            }
        }
    });
}

// ---- the minimal loop ---------------------------------------------------------

// A minimal Embree loop on glanz's camera rays, as the plain ceiling of a
// local-illumination frame is measured: rows of 8 pixels as one coherent
// packet over 8×8 blocks, and for each hit one shadow ray from the hit point
// pushed along the unit geometric normal by 1e-4·(1 + |p|₁), to the light.
// Nothing else: no mesh lookup, no barycentric point, no skip rule.
Counts raw_minimal(const RawScene& rs) {
    const int w = rs.camera.width, h = rs.camera.height;
    std::atomic<std::uint64_t> primary{0}, shadow{0}, blocked{0};
    tbb::parallel_for(tbb::blocked_range2d<int>(0, h, 8, 0, w, 8), [&](const tbb::blocked_range2d<int>& b) {
        const RenderFpMode fp_mode;
        RTCIntersectContext ctx = coherent_context();
        Counts c;
        for (int y = b.rows().begin(); y < b.rows().end(); ++y)
            for (int x0 = b.cols().begin(); x0 < b.cols().end(); x0 += 8) {
                alignas(32) RTCRayHit8 rh;
                alignas(32) int valid[8];
                for (int i = 0; i < 8; ++i) {
                    const int x = x0 + i;
                    valid[i] = x < b.cols().end() ? -1 : 0;
                    vec3 o, d;
                    camera_ray(rs.camera, std::min(x, w - 1) + 0.5f, y + 0.5f, o, d);
                    set_lane(rh.ray, i, o, d, inf);
                    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                }
                rtcIntersect8(valid, rs.scene, &ctx, &rh);
                alignas(32) RTCRay8 sr;
                alignas(32) int sv[8];
                for (int i = 0; i < 8; ++i) {
                    sv[i] = 0;
                    if (!valid[i]) continue;
                    ++c.primary;
                    if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
                    sv[i] = -1;
                    const vec3 d(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
                    const vec3 o(rh.ray.org_x[i], rh.ray.org_y[i], rh.ray.org_z[i]);
                    const vec3 p = o + rh.ray.tfar[i] * d;
                    const vec3 n = glm::normalize(vec3(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]));
                    const vec3 so = p + n * (1e-4f * (1.f + std::fabs(p.x) + std::fabs(p.y) + std::fabs(p.z)));
                    vec3 l = rs.light - so;
                    const float dist = glm::length(l);
                    set_lane(sr, i, so, l / dist, dist);
                }
                rtcOccluded8(sv, rs.scene, &ctx, &sr);
                for (int i = 0; i < 8; ++i) {
                    if (!sv[i]) continue;
                    ++c.shadow;
                    if (sr.tfar[i] < 0) ++c.blocked;
                }
            }
        primary += c.primary;
        shadow += c.shadow;
        blocked += c.blocked;
    });
    return {primary, shadow, blocked};
}

// ---- timing -----------------------------------------------------------------

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Result {
    std::string size, variant;
    double median_s = 0, min_s = 0;
    Counts counts;
    double mrays() const { return double(counts.primary + counts.shadow) / median_s * 1e-6; }
};

struct Variant {
    std::string name;
    std::function<Counts()> run;  // one render or raw pass; returns its ray counts
};

// One warm-up of each variant, then `runs` rounds that time every variant
// once, in turn: a load that comes and goes on a shared machine then slows
// all variants alike instead of one block of runs.
std::vector<Result> time_variants(const std::string& size, const std::vector<Variant>& variants, int runs) {
    std::vector<Result> rows;
    std::vector<std::vector<double>> t(variants.size());
    for (const Variant& v : variants) rows.push_back({size, v.name, 0, 0, v.run()});
    for (int k = 0; k < runs; ++k) {
        for (std::size_t i = 0; i < variants.size(); ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            rows[i].counts = variants[i].run();
            t[i].push_back(seconds_since(t0));
        }
    }
    for (std::size_t i = 0; i < variants.size(); ++i) {
        rows[i].median_s = median(t[i]);
        rows[i].min_s = *std::min_element(t[i].begin(), t[i].end());
    }
    return rows;
}

struct Args {
    int runs = 7;
    int threads = 0;
    std::vector<std::pair<int, int>> sizes;
    std::string scene = std::string(GLANZ_SOURCE_DIR) + "/scenes/bench_sphere_plane.json";
    std::string csv;
    ShadowRule rule = ShadowRule::glanz;
    int profile = 0;  // > 0: one variant only, this many times (for a profiler)
    int profile_variant = 0;  // glanz, raw1, raw8, raw16, gouraud, flat, minimal
};

constexpr const char* usage =
    "usage: bench [--runs N] [--threads T] [--size WxH]... [--scene FILE] [--csv FILE] "
    "[--shadow-rule glanz|ng] [--profile N [--variant glanz|raw1|raw8|raw16|gouraud|flat|minimal]]\n";

[[noreturn]] void usage_error(const std::string& what) {
    std::fprintf(stderr, "bench: %s\n%s", what.c_str(), usage);
    std::exit(2);
}

Args parse_args(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage_error(flag + " needs a value");
            return argv[++i];
        };
        if (flag == "--runs") {
            a.runs = std::atoi(value().c_str());
            if (a.runs < 1 || a.runs > 1000) usage_error("--runs: expected an integer in [1, 1000]");
        } else if (flag == "--threads") {
            a.threads = std::atoi(value().c_str());
            if (a.threads < 1 || a.threads > 1024) usage_error("--threads: expected an integer in [1, 1024]");
        } else if (flag == "--size") {
            const std::string v = value();
            int w = 0, h = 0;
            if (std::sscanf(v.c_str(), "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > max_image_side || h > max_image_side)
                usage_error("--size: expected WxH, got \"" + v + "\"");
            a.sizes.emplace_back(w, h);
        } else if (flag == "--scene") {
            a.scene = value();
        } else if (flag == "--csv") {
            a.csv = value();
        } else if (flag == "--shadow-rule") {
            const std::string v = value();
            if (v == "glanz") a.rule = ShadowRule::glanz;
            else if (v == "ng") a.rule = ShadowRule::ng;
            else usage_error("--shadow-rule: expected glanz or ng, got \"" + v + "\"");
        } else if (flag == "--profile") {
            a.profile = std::atoi(value().c_str());
            if (a.profile < 1 || a.profile > 100000) usage_error("--profile: expected an integer in [1, 100000]");
        } else if (flag == "--variant") {
            const std::string v = value();
            const char* names[] = {"glanz", "raw1", "raw8", "raw16", "gouraud", "flat", "minimal"};
            a.profile_variant = -1;
            for (int k = 0; k < 7; ++k)
                if (v == names[k]) a.profile_variant = k;
            if (a.profile_variant < 0)
                usage_error("--variant: expected glanz, raw1, raw8, raw16, gouraud, flat or minimal, got \"" + v + "\"");
        } else if (flag == "--help" || flag == "-h") {
            std::fputs(usage, stdout);
            std::printf("\nTimes glanz's render against raw Embree calls on the same rays, per image size\n"
                        "(default 640x480 and 1920x1080), %d runs each by default.\n", Args{}.runs);
            std::exit(0);
        } else {
            usage_error("unknown argument \"" + flag + "\"");
        }
    }
    if (a.sizes.empty()) a.sizes = {{640, 480}, {1920, 1080}};
    return a;
}

int run(const Args& a) {
    std::unique_ptr<tbb::global_control> limit;
    if (a.threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, a.threads);
    const int threads = a.threads > 0 ? a.threads : tbb::info::default_concurrency();
    const unsigned cores = std::thread::hardware_concurrency();

    std::printf("bench: %s\n", a.scene.c_str());
    std::printf("threads %d, cores %u, runs %d (median; one warm-up, variants interleaved), shadow rule: %s\n", threads, cores, a.runs,
                a.rule == ShadowRule::glanz ? "as glanz (n.l > 0 and ng.l > 0)" : "every hit with ng.l > 0");
    std::printf("%-10s %-22s %10s %10s %10s %10s %10s %9s\n", "size", "variant", "median_ms", "min_ms", "primary",
                "shadow", "blocked", "Mrays/s");

    std::vector<Result> all;
    for (const auto& [w, h] : a.sizes) {
        LoadOptions lo;
        lo.overrides = {"image.width=" + std::to_string(w), "image.height=" + std::to_string(h), "image.spp=1"};
        const Scene scene = load_scene(a.scene, lo);
        const Plan plan = make_plan(scene);
        const Accel accel(scene, accel_options(scene));
        const std::string size = std::to_string(w) + "x" + std::to_string(h);

        RawScene rs;
        rs.scene = static_cast<RTCScene>(accel.native_scene());
        rs.src = &scene;
        rs.accel = &accel;
        rs.camera = make_camera_frame(scene.camera, w, h);
        rs.rule = a.rule;
        int point_lights = 0;
        for (const Light& l : scene.lights) {
            if (const auto* pl = std::get_if<PointLight>(&l)) {
                rs.light = pl->position;
                ++point_lights;
            } else if (!std::holds_alternative<AmbientLight>(l)) {
                throw InputError(a.scene + ": bench needs a scene with point and ambient lights only");
            }
        }
        if (point_lights != 1 || !scene.spheres.empty())
            throw InputError(a.scene + ": bench needs exactly one point light and meshes only (no exact spheres)");

        const std::vector<Variant> variants = {
            {"glanz",
             [&] {
                 RenderStats st;
                 const Film film = render(scene, accel, plan, RenderOptions{}, st);
                 return Counts{st.primary_rays, st.shadow_rays, 0};
             }},
            {"raw 1 (rtcX1)", [&] { return raw_single(rs); }},
            {"raw 8 (4x2 packets)", [&] { return raw_packets<8, 4>(rs); }},
            {"raw 16 (4x4 packets)", [&] { return raw_packets<16, 4>(rs); }},
            {"minimal 8 (1x8 rows)", [&] { return raw_minimal(rs); }},
        };
        const std::size_t minimal = variants.size() - 1;  // not a mirror of glanz's rays: its own ratio
        if (a.profile > 0) {
            // One variant alone, so that a profiler sees only its work.
            // gouraud and flat: glanz on the same scene with that shading.
            LoadOptions so = lo;
            so.shading = a.profile_variant == 4 ? ShadingAlgorithm::gouraud : ShadingAlgorithm::flat;
            const bool shading = a.profile_variant == 4 || a.profile_variant == 5;
            const Scene shaded = shading ? load_scene(a.scene, so) : Scene{};
            const Plan shaded_plan = make_plan(shaded);
            const Variant alg{a.profile_variant == 4 ? "shading gouraud" : "shading flat", [&] {
                                  RenderStats st;
                                  const Film film = render(shaded, accel, shaded_plan, RenderOptions{}, st);
                                  return Counts{st.primary_rays, st.shadow_rays, 0};
                              }};
            const Variant& v = shading ? alg : variants[a.profile_variant == 6 ? minimal : std::size_t(a.profile_variant)];
            const std::vector<Result> rows = time_variants(size, {v}, a.profile);
            std::printf("%-10s %-22s %10.2f %10.2f\n", size.c_str(), v.name.c_str(), rows[0].median_s * 1e3, rows[0].min_s * 1e3);
            continue;
        }
        const std::vector<Result> rows = time_variants(size, variants, a.runs);

        const Result* best = &rows[1];
        for (std::size_t k = 2; k < minimal; ++k)
            if (rows[k].median_s < best->median_s) best = &rows[k];
        for (const Result& r : rows) {
            char blocked[32];
            if (r.variant == "glanz") std::snprintf(blocked, sizeof blocked, "-");
            else std::snprintf(blocked, sizeof blocked, "%llu", (unsigned long long)r.counts.blocked);
            std::printf("%-10s %-22s %10.2f %10.2f %10llu %10llu %10s %9.1f\n", r.size.c_str(), r.variant.c_str(),
                        r.median_s * 1e3, r.min_s * 1e3, (unsigned long long)r.counts.primary,
                        (unsigned long long)r.counts.shadow, blocked, r.mrays());
        }
        const Result& g = rows[0];
        const long long dp = (long long)best->counts.primary - (long long)g.counts.primary;
        const long long ds = (long long)best->counts.shadow - (long long)g.counts.shadow;
        // On a shared machine the minima are the steadier estimate: load
        // only ever adds time.
        const Result* best_min = &rows[1];
        for (std::size_t k = 2; k < minimal; ++k)
            if (rows[k].min_s < best_min->min_s) best_min = &rows[k];
        std::printf("%-10s fastest raw: %s; raw_time/glanz_time = %.3f by medians, %.3f by minima (%s); target >= 0.8\n",
                    size.c_str(), best->variant.c_str(), best->median_s / g.median_s, best_min->min_s / g.min_s,
                    best_min->variant.c_str());
        std::printf("%-10s minimal Embree loop: minimal_time/glanz_time = %.3f by medians, %.3f by minima; target >= 0.8\n",
                    size.c_str(), rows[minimal].median_s / g.median_s, rows[minimal].min_s / g.min_s);
        std::printf("%-10s rays raw - glanz: primary %+lld, shadow %+lld\n\n", size.c_str(), dp, ds);
        all.insert(all.end(), rows.begin(), rows.end());

        // The shading algorithms on the same scene: flat and Gouraud light
        // each vertex once per frame (no shadows, as a rasterizer), Phong
        // lights every pixel with shadow rays.
        std::vector<Scene> shaded;
        for (ShadingAlgorithm alg : {ShadingAlgorithm::phong, ShadingAlgorithm::gouraud, ShadingAlgorithm::flat}) {
            LoadOptions so = lo;
            so.shading = alg;
            shaded.push_back(load_scene(a.scene, so));
        }
        std::vector<Plan> plans;
        for (const Scene& sc : shaded) plans.push_back(make_plan(sc));
        const Accel shaded_accel(shaded[0]);  // the geometry is the same for all three
        const char* names[] = {"phong", "gouraud", "flat"};
        std::vector<Variant> algs;
        for (int k = 0; k < 3; ++k)
            algs.push_back({std::string("shading ") + names[k], [&, k] {
                                RenderStats st;
                                const Film film = render(shaded[k], shaded_accel, plans[k], RenderOptions{}, st);
                                return Counts{st.primary_rays, st.shadow_rays, 0};
                            }});
        const std::vector<Result> alg_rows = time_variants(size, algs, a.runs);
        for (const Result& r : alg_rows)
            std::printf("%-10s %-22s %10.2f %10.2f %10llu %10llu %10s %9.1f   %.2f x phong\n", r.size.c_str(),
                        r.variant.c_str(), r.median_s * 1e3, r.min_s * 1e3, (unsigned long long)r.counts.primary,
                        (unsigned long long)r.counts.shadow, "-", r.mrays(), r.median_s / alg_rows[0].median_s);

        // The lecture's precomputation: a directional light seen by an
        // orthographic camera has one half vector for the whole frame.
        LoadOptions ho;
        ho.overrides = lo.overrides;
        const Scene hs = load_scene(std::string(GLANZ_SOURCE_DIR) + "/scenes/bench_blinn_ortho.json", ho);
        const Plan hp = make_plan(hs);
        const Accel ha(hs);
        std::vector<Variant> halves;
        for (bool constant : {true, false})
            halves.push_back({constant ? "h once per frame" : "h per point", [&, constant] {
                                  RenderOptions ro;
                                  ro.constant_half_vectors = constant;
                                  RenderStats st;
                                  const Film film = render(hs, ha, hp, ro, st);
                                  return Counts{st.primary_rays, st.shadow_rays, 0};
                              }});
        const std::vector<Result> h_rows = time_variants(size, halves, a.runs);
        for (const Result& r : h_rows)
            std::printf("%-10s %-22s %10.2f %10.2f %10llu %10llu %10s %9.1f\n", r.size.c_str(), r.variant.c_str(),
                        r.median_s * 1e3, r.min_s * 1e3, (unsigned long long)r.counts.primary,
                        (unsigned long long)r.counts.shadow, "-", r.mrays());
        std::printf("%-10s half vector once per frame saves %.1f %% of the render (medians)\n\n", size.c_str(),
                    100.0 * (1.0 - h_rows[0].median_s / h_rows[1].median_s));
        all.insert(all.end(), alg_rows.begin(), alg_rows.end());
        all.insert(all.end(), h_rows.begin(), h_rows.end());
    }

    if (!a.csv.empty()) {
        std::ofstream out(a.csv);
        if (!out) throw InputError(a.csv + ": cannot open for writing");
        out << "size,variant,threads,cores,runs,median_ms,min_ms,primary_rays,shadow_rays,blocked_rays,mrays_per_s,"
               "raw_over_glanz,raw_over_glanz_min\n";
        for (const Result& r : all) {
            const Result* g = nullptr;
            for (const Result& x : all)
                if (x.size == r.size && x.variant == "glanz") g = &x;
            out << r.size << ',' << r.variant << ',' << threads << ',' << cores << ',' << a.runs << ','
                << r.median_s * 1e3 << ',' << r.min_s * 1e3 << ',' << r.counts.primary << ',' << r.counts.shadow << ','
                << (r.variant == "glanz" ? std::string("") : std::to_string(r.counts.blocked)) << ',' << r.mrays()
                << ',' << (g ? r.median_s / g->median_s : 0.0) << ','
                << (g ? r.min_s / g->min_s : 0.0) << '\n';
        }
        if (!out) throw InputError(a.csv + ": write failed");
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(parse_args(argc, argv));
    } catch (const glanz::InputError& e) {
        std::fprintf(stderr, "bench: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench: internal error: %s\n", e.what());
        return 1;
    }
}
