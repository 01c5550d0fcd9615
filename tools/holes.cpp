// holes: how many rays slip through a closed mesh, and what watertightness
// costs. Rays start at points inside a closed UV sphere and aim exactly at
// its vertices and edge midpoints, where a triangle test that is not
// watertight lets rays pass between neighbouring triangles. Each ray must hit.
//
// Measured with glanz's Accel (packets, as the renderer traces) with three
// triangle tests: Embree's robust mode (RTC_SCENE_FLAG_ROBUST, the default),
// Embree's fast mode, and glanz's own watertight test (Options::watertight);
// and with single rays (rtcIntersect1) on the same Embree scene, so a
// packet-only effect shows.
//
//   holes [--segments U V] [--origins N] [--repeat R]
#include "accel/accel.h"
#include "core/fp_mode.h"
#include "scene/shapes.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace glanz;

struct Rays {
    std::vector<vec3> org, dir;
    std::vector<char> at_vertex;  // aimed at a vertex (else at an edge midpoint)
};

Rays make_rays(const Mesh& m, const vec3& center, float radius, int origins) {
    std::vector<vec3> targets = m.positions;
    std::set<std::pair<unsigned, unsigned>> edges;
    for (const uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    for (const auto& [a, b] : edges) targets.push_back(0.5f * (m.positions[a] + m.positions[b]));
    Rays r;
    // Origins on a fixed spiral inside the sphere (radius up to 0.7).
    for (int i = 0; i < origins; ++i) {
        const float f = (i + 0.5f) / origins;
        const float z = 1 - 2 * f, s = std::sqrt(1 - z * z), phi = 2.39996323f * i;
        const vec3 o = center + radius * 0.7f * f * vec3(s * std::cos(phi), z, s * std::sin(phi));
        for (const vec3& t : targets) {
            r.org.push_back(o);
            r.dir.push_back(t - o);
            r.at_vertex.push_back(&t - targets.data() < std::ptrdiff_t(m.positions.size()));
        }
    }
    return r;
}

struct Result {
    std::size_t holes = 0, vertex_holes = 0;
    double seconds = 0;
};

Result trace_packets(const Accel& accel, const Rays& r) {
    Result res;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t b = 0; b < r.org.size(); b += packet_width) {
        RayHitPacket rh;
        alignas(64) int valid[packet_width];
        for (int i = 0; i < packet_width; ++i) {
            const bool on = b + i < r.org.size();
            valid[i] = on ? -1 : 0;
            rh.ray.set(i, on ? r.org[b + i] : vec3(0.f), on ? r.dir[b + i] : vec3(0, 0, 1), 0.f,
                       on ? std::numeric_limits<float>::infinity() : 0.f);
        }
        accel.intersect(valid, rh, false);
        for (int i = 0; i < packet_width; ++i)
            if (valid[i] && rh.hit.geomID[i] == invalid_id) {
                ++res.holes;
                res.vertex_holes += r.at_vertex[b + i];
            }
    }
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

Result trace_single(const Accel& accel, const Rays& r) {
    Result res;
    auto* scene = static_cast<RTCScene>(accel.native_scene());
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < r.org.size(); ++i) {
        RTCRayHit rh;
        std::memset(&rh, 0, sizeof rh);
        rh.ray.org_x = r.org[i].x; rh.ray.org_y = r.org[i].y; rh.ray.org_z = r.org[i].z;
        rh.ray.dir_x = r.dir[i].x; rh.ray.dir_y = r.dir[i].y; rh.ray.dir_z = r.dir[i].z;
        rh.ray.tnear = 0;
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = ~0u;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
            ++res.holes;
            res.vertex_holes += r.at_vertex[i];
        }
    }
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

}  // namespace

int main(int argc, char** argv) {
    int u = 64, v = 32, origins = 64, repeat = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--segments" && i + 2 < argc) {
            u = std::atoi(argv[++i]);
            v = std::atoi(argv[++i]);
        } else if (a == "--origins" && i + 1 < argc) {
            origins = std::atoi(argv[++i]);
        } else if (a == "--repeat" && i + 1 < argc) {
            repeat = std::atoi(argv[++i]);
        } else {
            std::fprintf(stderr, "usage: holes [--segments U V] [--origins N] [--repeat R]\n");
            return 2;
        }
    }
    const RenderFpMode fp;
    struct Placement {
        const char* name;
        vec3 center;
        float radius;
    };
    const Placement placements[] = {{"unit sphere at the origin", vec3(0.f), 1.f},
                                    {"radius 3 at (1e3, -2e3, 5e2)", {1e3f, -2e3f, 5e2f}, 3.f},
                                    {"radius 1e-4 at the origin", vec3(0.f), 1e-4f}};
    std::printf("sphere %dx%d, %d origins, rays aimed at every vertex and edge midpoint, best of %d runs\n", u, v,
                origins, repeat);
    std::printf("%-30s %-7s %-7s %8s %16s %14s %8s\n", "placement", "test", "query", "rays", "holes", "at vertices",
                "Mrays/s");
    for (const Placement& p : placements) {
        Scene scene;
        scene.materials.push_back(Material{});
        scene.meshes.push_back(make_uv_sphere(p.center, p.radius, u, v));
        const Rays rays = make_rays(scene.meshes[0], p.center, p.radius, origins);
        for (const Accel::Options& options : {Accel::Options{true, false}, Accel::Options{false, false},
                                              Accel::Options{true, true}}) {
            const Accel accel(scene, options);
            const char* test = options.watertight ? "glanz" : options.robust ? "robust" : "fast";
            for (int single = 0; single < 2; ++single) {
                Result best;
                best.seconds = 1e30;
                for (int k = 0; k < repeat; ++k) {
                    const Result r = single ? trace_single(accel, rays) : trace_packets(accel, rays);
                    if (r.seconds < best.seconds) best = r;
                }
                std::printf("%-30s %-7s %-7s %8zu %6zu (%.1e) %14zu %8.2f\n", p.name, test,
                            single ? "1-wide" : (std::to_string(packet_width) + "-wide").c_str(), rays.org.size(),
                            best.holes, double(best.holes) / double(rays.org.size()), best.vertex_holes,
                            double(rays.org.size()) / best.seconds * 1e-6);
            }
        }
    }
    return 0;
}
