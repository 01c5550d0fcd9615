#include "shading/shade.h"

#include "lighting/shade_lanes.h"
#include "shading/emitter.h"
#include "shading/flat.h"
#include "shading/gouraud.h"
#include "shading/packet_triangles.h"
#include "shading/phong.h"
#include "shading/surface.h"
#include "shading/vertex_lighting.h"

namespace glanz {

template <int N>
void prepare_packet(const ShadeFrame& f, const PacketHits& h, PacketGeometry<N>& out) {
    constexpr int W = packet_width;
    const RayHitPacket& rh = *h.rh;
    // The mesh hits first, all lanes at once.
    bool any_mesh = false, wide = false;
    // Whether a lane reads its hit's geometry: lit per pixel, flat at the
    // centroid, an AOV or a texel. Else (vertex colours, emitters, the
    // background) the lanes need only their side, in RGB.
    bool geometry = N != 3 || f.per_pixel_lighting || f.aovs || f.textures;
    for (int i = 0; i < W; ++i) {
        const unsigned g = rh.hit.geomID[i];
        const Mesh* m = h.valid[i] && g != invalid_id ? f.mesh_of[g] : nullptr;
        out.hits[i] = {m, rh.hit.primID[i], m && (m->shading.algorithm != ShadingAlgorithm::phong || m->shading.normalize)};
        any_mesh |= m != nullptr;
        wide |= m && f.may_be_wide[g];
        geometry |= m && m->shading.algorithm == ShadingAlgorithm::flat && m->shading.flat_at == FlatAt::centroid;
    }
    // The hits' distinct triangles once, for the geometry and the shading.
    out.few = any_mesh && find_triangles(out.hits, out.triangles);
    if constexpr (N == 3) {
        if (!geometry) {
            // The lanes' materials and flags are zero from construction.
            if (any_mesh) make_mesh_sides(out.hits, out.few_triangles(), rh, out.lanes);
            return;
        }
    }
    // The mesh frames fill every lane's geometry, else it is cleared.
    if (any_mesh) make_mesh_lanes(out.hits, out.few_triangles(), rh, wide, out.lanes);
    else clear_lanes(out.lanes);
}

namespace {

// Whether lane i's material is textured; if so, `albedo` gets the texel
// at its hit.
template <int N>
bool texel_lane(const ShadeFrame& f, const Mesh& m, unsigned prim, const Material& material, const RayHitPacket& rh,
                int i, const ShadeLanesN<N>& lanes, Color& albedo) {
    const int mi = int(&material - f.scene->materials.data());
    if (!f.textures || !f.textures->textured(mi)) return false;
    albedo = f.textures->lookup(mi, m, prim, rh.hit.u[i], rh.hit.v[i], lanes.p[i], rh.ray.origin(i), rh.ray.direction(i));
    return true;
}

// The texel at lane i scales its rd (and its ra where that follows rd);
// `albedo` gets the texel.
template <int N>
void texture_lane(const ShadeFrame& f, const Mesh& m, unsigned prim, const Material& material, const RayHitPacket& rh,
                  int i, ShadeLanesN<N>& lanes, Color& albedo) {
    if (!texel_lane(f, m, prim, material, rh, i, lanes, albedo)) return;
    const int mi = int(&material - f.scene->materials.data());
    const float t[3] = {albedo.r, albedo.g, albedo.b};
    const bool ambient = f.textures->scales_ambient(mi);
    for (int k = 0; k < 3; ++k) {
        lanes.diffuse.c[k][i] *= t[k];
        if (ambient) lanes.ambient.c[k][i] *= t[k];
    }
}

// The lanes lane[0 … n) take their colours from the vertex cache (flat at
// a vertex, Gouraud): first their vertices are lit, those of a run of lanes
// on one mesh and side together, then each lane reads them; a lane with
// textured[i] is modulated by its texel (texel[0 … 3)[i], by channel).
void shade_vertex_lanes(const ShadeFrame& f, const PacketHits& h, const MeshHit* hits, const ShadeLanes& lanes,
                        const int* lane, int n, const float (*texel)[packet_width], const bool* textured,
                        ShadedSample* res, Channels<3>* shares) {
    const Mesh* const meshes = f.scene->meshes.data();
    VertexCache& vc = *f.vertex_cache;
    unsigned v[3 * packet_width];
    int nv = 0;
    const Mesh* run = hits[lane[0]].mesh;
    bool run_back = lanes.back[lane[0]] != 0;
    for (int k = 0; k < n; ++k) {
        const int i = lane[k];
        const Mesh& m = *hits[i].mesh;
        const bool back = lanes.back[i] != 0;
        if (&m != run || back != run_back) {
            vc.light_vertices(int(run - meshes), v, nv, run_back);
            nv = 0;
            run = &m;
            run_back = back;
        }
        const uvec3 tri = m.triangles[hits[i].prim];
        if (m.shading.algorithm == ShadingAlgorithm::gouraud) {
            v[nv++] = tri.x;
            v[nv++] = tri.y;
            v[nv++] = tri.z;
        } else {
            v[nv++] = provoking_vertex(m, tri);
        }
    }
    vc.light_vertices(int(run - meshes), v, nv, run_back);

    const RayHitPacket& rh = *h.rh;
    for (int k = 0; k < n; ++k) {
        const int i = lane[k];
        const Mesh& m = *hits[i].mesh;
        const int mi = int(&m - meshes);
        const unsigned prim = hits[i].prim;
        const bool back = lanes.back[i] != 0;
        const bool gouraud = m.shading.algorithm == ShadingAlgorithm::gouraud;
        if (!textured[i] && !f.light_shares) {
            res[i].color = gouraud ? gouraud_color(f, m, mi, prim, rh.hit.u[i], rh.hit.v[i], h.pix[i], back)
                                   : flat_vertex_color(f, m, mi, prim, back);
        } else {
            const Color texel_i(texel[0][i], texel[1][i], texel[2][i]);
            const Color* t = textured[i] ? &texel_i : nullptr;
            if (gouraud)
                shade_gouraud(f, m, mi, prim, rh.hit.u[i], rh.hit.v[i], h.pix[i], back, res[i], shares, i, t);
            else
                shade_flat_vertex(f, m, mi, prim, back, res[i], shares, i, t);
        }
    }
}

// Whether every mesh hit of the packet lies on one mesh, seen from one
// side, and no lane hit an exact sphere; if so `mesh` is that mesh (null:
// no hit at all) and `back` its side. On the way it writes each lane's hit
// flag and the colour of the lanes without a hit: the background, or
// nothing where the lane is not valid (where it fails, the dispatch lane by
// lane writes every lane again).
bool one_mesh_and_side(const ShadeFrame& f, const PacketHits& h, const MeshHit* hits, const ShadeLanes& lanes,
                       ShadedSample* res, const Mesh*& mesh, int& back) {
    const Channels<3> background = to_channels(f.scene->image.background);
    mesh = nullptr;
    back = 0;
    for (int i = 0; i < packet_width; ++i) {
        res[i].hit = hits[i].mesh != nullptr;
        if (!hits[i].mesh) {
            if (h.valid[i] && h.rh->hit.geomID[i] != invalid_id) return false;  // an exact sphere
            res[i].color = h.valid[i] ? background : Channels<3>(0.f);
            continue;
        }
        if (!mesh) {
            mesh = hits[i].mesh;
            back = lanes.back[i];
        }
        if (hits[i].mesh != mesh || lanes.back[i] != back) return false;
    }
    return true;
}

// A packet whose every hit takes a vertex colour, on one mesh and side,
// without textures, AOVs or light shares (as a frame of flat or Gouraud
// shading mostly has): its lanes in plain loops, without the dispatch lane
// by lane. Returns false for any other packet, whose every lane the
// dispatch then writes anew.
bool shade_vertex_packet(const ShadeFrame& f, const PacketHits& h, const MeshHit* hits, const PacketTriangles* few_tris,
                         const ShadeLanes& lanes, ShadedSample* res) {
    constexpr int W = packet_width;
    const Mesh* m;
    int back;
    if (!one_mesh_and_side(f, h, hits, lanes, res, m, back)) return false;
    if (m) {
        const Shading& sh = m->shading;
        if (m->emitter >= 0 || (sh.algorithm == ShadingAlgorithm::flat && sh.flat_at == FlatAt::centroid)) return false;
        // The packet's vertices lit first, together: under Gouraud shading
        // those of its few distinct triangles, else lane by lane, where a
        // lane on the triangle of the lane before adds none.
        const bool gouraud = sh.algorithm == ShadingAlgorithm::gouraud;
        unsigned v[3 * W], provoking[W];
        int nv = 0;
        const bool few = gouraud && few_tris;
        if (few) {
            for (int j = 0; j < few_tris->count; ++j) {
                const uvec3 tri = m->triangles[few_tris->prim[j]];
                v[nv++] = tri.x;
                v[nv++] = tri.y;
                v[nv++] = tri.z;
            }
        } else {
            unsigned last = invalid_id, last_provoking = 0;
            for (int i = 0; i < W; ++i) {
                if (!hits[i].mesh) continue;
                if (hits[i].prim != last) {
                    last = hits[i].prim;
                    const uvec3 tri = m->triangles[last];
                    if (gouraud) {
                        v[nv++] = tri.x;
                        v[nv++] = tri.y;
                        v[nv++] = tri.z;
                    } else {
                        v[nv++] = last_provoking = provoking_vertex(*m, tri);
                    }
                }
                provoking[i] = last_provoking;
            }
        }
        const int mi = int(m - f.scene->meshes.data());
        f.vertex_cache->light_vertices(mi, v, nv, back != 0);
        const Color* colors = f.vertex_cache->colors(mi, back != 0);
        const RayHitPacket& rh = *h.rh;
        if (gouraud) {
            // The vertex colours and weights gathered into arrays, then
            // mixed in one loop over the lanes (SIMD); lanes without a hit
            // mix zeros.
            float c[3][3][W], b[3][W];
            int hit[W];
            for (int i = 0; i < W; ++i) hit[i] = hits[i].mesh != nullptr;
            if (few) {
                // Each distinct triangle's colours once, spread to its lanes.
                float table[3][3][PacketTriangles::most];
                for (int j = 0; j < few_tris->count; ++j) {
                    const uvec3 tri = m->triangles[few_tris->prim[j]];
                    for (int k = 0; k < 3; ++k) {
                        const Color& ck = colors[tri[k]];
                        table[k][0][j] = ck.r;
                        table[k][1][j] = ck.g;
                        table[k][2][j] = ck.b;
                    }
                }
                for (int k = 0; k < 3; ++k)
                    for (int ch = 0; ch < 3; ++ch) spread(table[k][ch], few_tris->slot, few_tris->count, c[k][ch]);
            } else {
                for (int i = 0; i < W; ++i) {
                    // A lane without a hit reads triangle 0: finite numbers, no branch.
                    const uvec3 tri = m->triangles[hit[i] ? hits[i].prim : 0u];
                    for (int k = 0; k < 3; ++k) {
                        const Color& ck = colors[tri[k]];
                        c[k][0][i] = ck.r;
                        c[k][1][i] = ck.g;
                        c[k][2][i] = ck.b;
                    }
                }
            }
            if (m->shading.interpolation == Interpolation::screen) {
                for (int i = 0; i < W; ++i) {
                    const vec3 w = hit[i] ? gouraud_weights(f, *m, m->triangles[hits[i].prim], rh.hit.u[i],
                                                            rh.hit.v[i], h.pix[i])
                                          : vec3(0.f);
                    for (int k = 0; k < 3; ++k) b[k][i] = w[k];
                }
            } else {
                for (int i = 0; i < W; ++i) {
                    const vec3 w = barycentrics(hit[i] ? rh.hit.u[i] : 0.f, hit[i] ? rh.hit.v[i] : 0.f);
                    for (int k = 0; k < 3; ++k) b[k][i] = w[k];
                }
            }
            float out[3][W];
            for (int i = 0; i < W; ++i) {
                const Color x = gouraud_mix({c[0][0][i], c[0][1][i], c[0][2][i]}, {c[1][0][i], c[1][1][i], c[1][2][i]},
                                            {c[2][0][i], c[2][1][i], c[2][2][i]}, {b[0][i], b[1][i], b[2][i]});
                out[0][i] = x.r;
                out[1][i] = x.g;
                out[2][i] = x.b;
            }
            for (int i = 0; i < W; ++i)
                if (hits[i].mesh) res[i].color = to_channels(Color(out[0][i], out[1][i], out[2][i]));
        } else {
            for (int i = 0; i < W; ++i)
                if (hits[i].mesh) res[i].color = to_channels(colors[provoking[i]]);
        }
    }
    return true;
}

// A packet whose every hit is lit per pixel on one mesh and side (Phong
// shading), in a frame without textures, AOVs or light shares (as a frame
// of Phong shading mostly has): every lane takes the one material in loops
// over the whole packet (vector stores, which the lighting model's vector
// loads need not wait for), and the hits are lit. Returns false for any
// other packet, which the dispatch then shades.
bool phong_packet(const ShadeFrame& f, const PacketHits& h, const MeshHit* hits, ShadeLanes& lanes,
                  ShadedSample* res) {
    constexpr int W = packet_width;
    const Mesh* m;
    int back;
    if (!one_mesh_and_side(f, h, hits, lanes, res, m, back) || !m || m->emitter >= 0 ||
        m->shading.algorithm != ShadingAlgorithm::phong)
        return false;
    set_lanes_material(lanes, f.scene->materials[side_material(m->material, m->back_material, m->two_sided, back != 0)],
                       f.lighting.specular);
    int hit[W];
    for (int i = 0; i < W; ++i) hit[i] = hits[i].mesh != nullptr;
    for (int i = 0; i < W; ++i) {
        lanes.pixel[i] = h.pixel[i];
        lanes.sample[i] = h.sample[i];
        lanes.active[i] = hit[i];
    }
    return true;  // shade_phong writes the hits' colours
}

}  // namespace

template <int N>
void shade(const ShadeFrame& f, const PacketHits& h, const MeshHit* hits, const PacketTriangles* few, ShadeLanesN<N>& lanes,
           const LaneWavelengths<N>& wavelengths, ShadedSampleN<N>* res, Channels<N>* shares, LightingCounts& counts) {
    constexpr int W = packet_width;
    const Scene& scene = *f.scene;
    const RayHitPacket& rh = *h.rh;
    const bool specular = f.lighting.specular;
    // lanes[i] active: lit per pixel (Phong shading, spheres).
    if constexpr (N != 3) static_cast<LaneWavelengths<N>&>(lanes) = wavelengths;
    // Most packets of a frame without textures, AOVs or light shares at
    // once: of Phong shading alone, or of flat and Gouraud shading alone.
    if constexpr (N == 3)
        if (!f.aovs && !f.textures && !f.light_shares) {
            if (f.per_pixel_lighting && phong_packet(f, h, hits, lanes, res))
                return shade_phong(f, lanes, f.shadows, res, shares, counts);
            if (!f.per_pixel_lighting && shade_vertex_packet(f, h, hits, few, lanes, res)) return;
        }
    bool centroid[W] = {}, any_centroid = false;
    // The lanes that read the vertex cache (RGB), shaded after this loop.
    int vertex_lane[W];
    int vertex_lanes = 0;
    bool textured[W];
    float texel[3][W];  // by channel (a Color array would be zeroed per packet)

    // Each lane to its algorithm; those that read the vertex cache or show
    // an emitter are done here, lane by lane.
    for (int i = 0; i < W; ++i) {
        res[i].color = Channels<N>(0.f);
        res[i].hit = false;
        if (f.aovs) clear_aovs(res[i]);
        if (!h.valid[i]) continue;
        if (rh.hit.geomID[i] == invalid_id) {
            res[i].color = light_channels(scene.image.background, background_source, 1.f, lanes, i);
            continue;
        }
        const vec3 d = rh.ray.direction(i);
        res[i].hit = true;
        const Material* material = nullptr;
        Color albedo(1.f);  // the texture's share of the albedo
        if (!hits[i].mesh) {
            const Sphere& s = scene.spheres[rh.hit.primID[i]];
            ShadePoint sp = shade_point_on_sphere(s, rh.ray.origin(i), d, rh.ray.tfar[i], scene.materials[s.material]);
            material = &scene.materials[side_material(s.material, s.back_material, s.two_sided, sp.back != 0)];
            sp.material = material;
            sp.pixel = h.pixel[i];
            sp.sample = h.sample[i];
            set_lane(lanes, i, sp, specular);
            if (f.aovs) res[i].object = float(s.object);
        } else {
            const Mesh& m = *hits[i].mesh;
            const int mi = int(&m - scene.meshes.data());
            material = &scene.materials[side_material(m.material, m.back_material, m.two_sided, lanes.back[i] != 0)];
            if (f.aovs) res[i].object = float(m.object);
            const Shading& sh = m.shading;
            // What the lighting model reads of a lane lit per pixel (Phong,
            // flat at the centroid); the other lanes do without. One call
            // site: it stays inlined.
            if (m.emitter < 0 && (sh.algorithm == ShadingAlgorithm::phong ||
                                  (sh.algorithm == ShadingAlgorithm::flat && sh.flat_at == FlatAt::centroid))) {
                set_lane_material(lanes, i, *material, specular);
                lanes.pixel[i] = h.pixel[i];
                lanes.sample[i] = h.sample[i];
            }
            if (m.emitter >= 0) {
                shade_emitter(f, m, lanes.back[i] != 0, lanes, res[i], shares, i);
                material = nullptr;  // an emitter has no albedo
            } else if (sh.algorithm == ShadingAlgorithm::phong) {
                lanes.active[i] = 1;
                // Textures are RGB only (the loader refuses them in spectral mode).
                if constexpr (N == 3)
                    if (f.textures) texture_lane(f, m, hits[i].prim, *material, rh, i, lanes, albedo);
            } else if constexpr (N != 3) {
                // Flat at a vertex or Gouraud, at this sample's wavelengths.
                const uvec3 tri = m.triangles[hits[i].prim];
                if (sh.algorithm == ShadingAlgorithm::gouraud) {
                    const vec3 b = gouraud_weights(f, m, tri, rh.hit.u[i], rh.hit.v[i], h.pix[i]);
                    const unsigned v[3] = {tri.x, tri.y, tri.z};
                    const float w[3] = {b.x, b.y, b.z};
                    res[i].color = light_vertices(f, mi, v, w, 3, lanes.back[i] != 0, wavelengths, i, shares,
                                                  f.light_shares, counts);
                } else if (sh.flat_at == FlatAt::centroid) {
                    centroid[i] = any_centroid = true;
                } else {
                    const unsigned v = provoking_vertex(m, tri);
                    const float w = 1.f;
                    res[i].color = light_vertices(f, mi, &v, &w, 1, lanes.back[i] != 0, wavelengths, i, shares,
                                                  f.light_shares, counts);
                }
            } else if (sh.algorithm == ShadingAlgorithm::flat && sh.flat_at == FlatAt::centroid) {
                // Lit below, in a copy of the lanes, after the AOVs took the
                // hit's own geometry; a texel scales rd as under Phong, at
                // the hit's own point.
                centroid[i] = any_centroid = true;
                if (f.textures) texture_lane(f, m, hits[i].prim, *material, rh, i, lanes, albedo);
            } else {
                // The vertex colours from the cache, below; a texel
                // modulates them per pixel (GL_MODULATE).
                textured[i] = f.textures && texel_lane(f, m, hits[i].prim, *material, rh, i, lanes, albedo);
                texel[0][i] = albedo.r;
                texel[1][i] = albedo.g;
                texel[2][i] = albedo.b;
                vertex_lane[vertex_lanes++] = i;
            }
        }
        if (f.aovs) {
            // From the point, not Embree's t: on a large triangle the point
            // is the better of the two (core/hit_point.h).
            res[i].depth = glm::dot(lanes.p[i] - rh.ray.origin(i), f.camera.forward);
            res[i].normal = lanes.n[i];
            res[i].position = lanes.p[i];
            res[i].albedo = material ? (f.textures ? material->diffuse * albedo : material->diffuse) : Color(0.f);
        }
    }

    if constexpr (N == 3)
        if (vertex_lanes)
            shade_vertex_lanes(f, h, hits, lanes, vertex_lane, vertex_lanes, texel, textured, res, shares);

    bool any_lit = false;
    for (int i = 0; i < W; ++i) any_lit = any_lit || lanes.active[i];
    if (any_lit && f.per_pixel_lighting) shade_phong(f, lanes, f.shadows, res, shares, counts);
    if (any_centroid) shade_flat_centroid(f, lanes, hits, centroid, res, shares, counts);
}

#define GLANZ_INSTANTIATE(N)                                                                               \
    template void prepare_packet<N>(const ShadeFrame&, const PacketHits&, PacketGeometry<N>&);               \
    template void shade<N>(const ShadeFrame&, const PacketHits&, const MeshHit*, const PacketTriangles*,     \
                           ShadeLanesN<N>&, const LaneWavelengths<N>&, ShadedSampleN<N>*, Channels<N>*,          \
                           LightingCounts&);
GLANZ_FOR_CHANNEL_COUNTS(GLANZ_INSTANTIATE)
#undef GLANZ_INSTANTIATE

}  // namespace glanz
