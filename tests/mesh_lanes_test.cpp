// The packet path of mesh hits (make_mesh_lanes and make_mesh_sides, with
// their tables of a packet's few distinct triangles and their lane-by-lane
// gather) against the point-by-point path
// (make_shade_point_on_mesh): the same function on the same inputs, so
// every lane must agree bit for bit.
#include "shading/packet_triangles.h"
#include "shading/surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace glanz {
namespace {

constexpr int W = packet_width;

// A mesh of random triangles over random vertices with random unit normals.
Mesh random_mesh(std::mt19937& rng, bool two_sided, bool terminator_offset) {
    std::uniform_real_distribution<float> x(-2.f, 2.f);
    Mesh m;
    for (int k = 0; k < 12; ++k) {
        m.positions.push_back({x(rng), x(rng), x(rng)});
        m.normals.push_back(glm::normalize(vec3(x(rng), x(rng), x(rng))));
    }
    std::uniform_int_distribution<unsigned> v(0, 11);
    for (int k = 0; k < 20; ++k) m.triangles.push_back({v(rng), v(rng), v(rng)});  // some degenerate
    m.two_sided = two_sided;
    m.terminator_offset = terminator_offset;
    return m;
}

bool same_bits(const vec3& a, const vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Lane i of `hits` on packet `rh` through both paths.
void expect_lanes_match_points(const MeshHit* hits, const RayHitPacket& rh) {
    ShadeLanes lanes, sides;
    // With the distinct triangles where there are few, as prepare_packet
    // passes them, and without them (lane by lane): the same bits.
    PacketTriangles tris;
    const PacketTriangles* few = find_triangles(hits, tris) ? &tris : nullptr;
    make_mesh_lanes(hits, few, rh, true, lanes);
    make_mesh_sides(hits, few, rh, sides);  // only the sides, for vertex colours
    ShadeLanes lane_by_lane, sides_by_lane;
    make_mesh_lanes(hits, nullptr, rh, true, lane_by_lane);
    make_mesh_sides(hits, nullptr, rh, sides_by_lane);
    for (int i = 0; i < W; ++i) {
        if (!hits[i].mesh) continue;
        EXPECT_TRUE(same_bits(lanes.p[i], lane_by_lane.p[i]) && same_bits(lanes.n[i], lane_by_lane.n[i]) &&
                    same_bits(lanes.ng[i], lane_by_lane.ng[i]) && same_bits(lanes.p_shadow[i], lane_by_lane.p_shadow[i]))
            << "lane " << i;
        EXPECT_EQ(sides.back[i], sides_by_lane.back[i]) << "lane " << i;
    }
    const Material mat;
    for (int i = 0; i < W; ++i) {
        if (!hits[i].mesh) {
            // Some finite frame, which the caller overwrites or leaves inactive.
            for (const Vec3Lanes* a : {&lanes.p, &lanes.p_error, &lanes.ng, &lanes.n, &lanes.e, &lanes.p_shadow})
                EXPECT_TRUE(is_finite((*a)[i])) << "lane " << i;
            continue;
        }
        const Mesh& m = *hits[i].mesh;
        ShadePoint sp;
        bool bk = false;
        make_shade_point_on_mesh(m, m.triangles[hits[i].prim], rh.hit.u[i], rh.hit.v[i], rh.ray.origin(i), rh.ray.direction(i), mat,
                                 hits[i].normalize_normal, sp, bk);
        EXPECT_TRUE(same_bits(lanes.p[i], sp.p)) << "lane " << i;
        EXPECT_TRUE(same_bits(lanes.p_error[i], sp.p_error)) << "lane " << i;
        EXPECT_TRUE(same_bits(lanes.ng[i], sp.ng)) << "lane " << i;
        EXPECT_TRUE(same_bits(lanes.n[i], sp.n)) << "lane " << i;
        EXPECT_TRUE(same_bits(lanes.e[i], sp.e)) << "lane " << i;
        EXPECT_TRUE(same_bits(lanes.p_shadow[i], sp.p_shadow)) << "lane " << i;
        EXPECT_EQ(lanes.lifted[i], sp.lifted) << "lane " << i;
        EXPECT_EQ(lanes.back[i] != 0, bk) << "lane " << i;
        EXPECT_EQ(sides.back[i], lanes.back[i]) << "lane " << i;
        EXPECT_EQ(sp.back != 0, bk) << "lane " << i;
    }
}

// Random hits on the packet: lane i on meshes[pick(i)] (null for a miss),
// on a random triangle of the first `triangles` of its mesh.
template <class Pick>
void random_packet(std::mt19937& rng, const Mesh* const* meshes, Pick pick, MeshHit* hits, RayHitPacket& rh,
                   unsigned triangles = ~0u) {
    std::uniform_real_distribution<float> x(-1.f, 1.f), b(0.f, 1.f);
    std::memset(&rh, 0, sizeof rh);
    for (int i = 0; i < W; ++i) {
        const Mesh* m = meshes[pick(i)];
        const unsigned prim = m ? unsigned(rng() % std::min<std::size_t>(triangles, m->triangles.size())) : 0u;
        hits[i] = {m, prim, (rng() & 1) != 0};
        rh.hit.geomID[i] = m ? 0u : invalid_id;
        rh.hit.primID[i] = prim;
        float u = b(rng), v = b(rng);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        rh.hit.u[i] = m ? u : std::nanf("");  // Embree leaves a miss's u, v alone
        rh.hit.v[i] = m ? v : std::nanf("");
        rh.ray.set(i, vec3(0.f), vec3(x(rng), x(rng), x(rng) - 2.f), 0.f, 1.f);
    }
}

TEST(MeshLanes, OneMeshPacketEqualsPointByPoint) {
    std::mt19937 rng(7);
    const Mesh a = random_mesh(rng, true, false);
    const Mesh* meshes[] = {&a};
    for (int trial = 0; trial < 200; ++trial) {
        MeshHit hits[W];
        RayHitPacket rh;
        random_packet(rng, meshes, [](int) { return 0; }, hits, rh);
        expect_lanes_match_points(hits, rh);
    }
}

TEST(MeshLanes, MixedPacketsWithMissesEqualPointByPoint) {
    std::mt19937 rng(11);
    const Mesh a = random_mesh(rng, true, false);
    const Mesh b = random_mesh(rng, false, true);  // one-sided, lifted shadow origins
    const Mesh c = random_mesh(rng, true, true);
    const Mesh* meshes[] = {&a, &b, &c, nullptr};
    for (int trial = 0; trial < 200; ++trial) {
        MeshHit hits[W];
        RayHitPacket rh;
        // Every third packet has one mesh and misses only: the one-mesh
        // gather with lanes that take the fallback triangle.
        const bool one_mesh = trial % 3 == 0;
        random_packet(rng, meshes, [&](int) { return one_mesh ? (rng() % 2 ? 1 : 3) : int(rng() % 4); }, hits, rh);
        expect_lanes_match_points(hits, rh);
    }
}

// Packets on one to five distinct triangles: the tables of up to four
// (one triangle, with misses; two meshes; one mesh and side flags that
// differ), and five, which takes the lane-by-lane gather.
TEST(MeshLanes, PacketsOnFewTrianglesEqualPointByPoint) {
    std::mt19937 rng(13);
    const Mesh a = random_mesh(rng, true, false);
    const Mesh b = random_mesh(rng, false, true);
    const Mesh* meshes[] = {&a, &b, nullptr};
    int seen[6] = {};
    for (int trial = 0; trial < 400; ++trial) {
        MeshHit hits[W];
        RayHitPacket rh;
        // Triangles 0 … k−1 of a (and of b in every other packet); a few misses.
        const unsigned k = 1 + unsigned(trial % 3);
        const bool two = trial % 2 == 1;
        random_packet(rng, meshes, [&](int) { return rng() % 8 == 0 ? 2 : two && rng() % 2 ? 1 : 0; }, hits, rh, k);
        int distinct = 0;
        for (int i = 0; i < W; ++i) {
            bool first = hits[i].mesh != nullptr;
            for (int j = 0; j < i && first; ++j) first = !(hits[j].mesh == hits[i].mesh && hits[j].prim == hits[i].prim);
            distinct += first;
        }
        ++seen[std::min(distinct, 5)];
        expect_lanes_match_points(hits, rh);
    }
    for (int d = 1; d <= 5; ++d) EXPECT_GT(seen[d], 0) << d << " distinct triangles never drawn";
}

// Rays that start just short of their hit, so that the triangles are wide
// for them and the hit is found again on the triangle's plane
// (core/hit_point.h): on few triangles (planes per triangle) and on many
// (per lane), with misses.
TEST(MeshLanes, WideTrianglesEqualPointByPoint) {
    std::mt19937 rng(17);
    const Mesh a = random_mesh(rng, true, true);
    const Mesh* meshes[] = {&a, nullptr};
    int wide = 0;
    for (int trial = 0; trial < 200; ++trial) {
        MeshHit hits[W];
        RayHitPacket rh;
        random_packet(rng, meshes, [&](int) { return rng() % 6 == 0 ? 1 : 0; }, hits, rh, trial % 2 ? 2u : ~0u);
        for (int i = 0; i < W; ++i) {
            if (!hits[i].mesh) continue;
            const uvec3 t = a.triangles[hits[i].prim];
            const float u = rh.hit.u[i], v = rh.hit.v[i];
            const vec3 p = (1 - u - v) * a.positions[t.x] + u * a.positions[t.y] + v * a.positions[t.z];
            const vec3 d = rh.ray.direction(i);
            const vec3 o = p - 0.05f * d;
            rh.ray.set(i, o, d, 0.f, 1.f);
            wide += is_wide(a.positions[t.x], a.positions[t.y], a.positions[t.z], p, o);
        }
        expect_lanes_match_points(hits, rh);
    }
    EXPECT_GT(wide, 200 * W / 2);
}

}  // namespace
}  // namespace glanz
